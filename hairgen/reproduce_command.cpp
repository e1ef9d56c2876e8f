#include "reproduce_command.h"

#include <cstdio>

#include "compare_command.h"
#include "sweep_command.h"
#include "hair/base/file_transaction.h"
#include "hair/io/hair_export.h"
#include "hair/analysis/hair_statistics.h"
#include "hair/experiments/parameter_sweep.h"
#include "hair/analysis/statistics_export.h"
#include "hair/experiments/sweep_row.h"
#include "hair/generation/wisp_generator.h"
#include "hair/experiments/provenance_embedding.h"

namespace fs = std::filesystem;

namespace hairgen {

CLI::App* add_reproduce_command(CLI::App& app, ReproduceOptions& opt)
{
    CLI::App* cmd = app.add_subcommand(
        "reproduce", "re-run what a provenance record describes and write the same output, bit for "
                     "bit (after checking the input files' SHA-256)");
    cmd->add_option("record", opt.record,
                    "a provenance record (.provenance.json), or an output that carries one "
                    "(.obj, .usda, .json; .hair and .csv through their sidecar)")
        ->required();
    cmd->add_option("--out", opt.out, "the output to write (the record's format)")->required();
    cmd->add_option("--style", opt.style, "the style file, instead of the record's path");
    cmd->add_option("--head", opt.head, "the head file, instead of the record's path");
    cmd->add_option("--scalp", opt.scalp, "the scalp file, instead of the record's path");
    cmd->add_option("--a", opt.a,
                    "compare records: set A's file (hair or style), instead of the "
                    "record's path");
    cmd->add_option("--b", opt.b,
                    "compare records: the reference B's file (hair or style), "
                    "instead of the record's path");
    return cmd;
}

namespace {

// `check_input_file`, with the option that points reproduce at the file where it is now.
void check_recorded(const hair::InputFile& recorded, const std::string& path, const char* what,
                    const char* option)
{
    try
    {
        hair::check_input_file(recorded, path, what);
    }
    catch (const hair::IOException& e)
    {
        throw hair::IOException(std::string(e.what()) + " (the record's " + what + " file; give " +
                                option + " FILE where it is now)");
    }
}

std::vector<double> transform_arguments(const hair::SimilarityTransform& t)
{
    if (t.is_identity())
        return {};
    return {t.scale,      t.rotation.w,    t.rotation.x,    t.rotation.y,
            t.rotation.z, t.translation.x, t.translation.y, t.translation.z};
}

// The set a compare record describes, as compare's options give it, read from `path`.
CompareInput compare_input(const hair::ComparedSource& s, const std::string& path)
{
    CompareInput in;
    if (s.kind == "style")
    {
        in.style = path;
        in.seed = s.seed;
        in.preview = s.preview.value_or(1.0);
    }
    else
    {
        in.hair = path;
        if (s.file_units)
            in.units = s.file_units->name;
    }
    in.transform = transform_arguments(s.transform);
    return in;
}

int reproduce_compare(const ReproduceOptions& opt, const hair::Provenance& record)
{
    if (!opt.style.empty())
        throw hair::InvalidInputException(opt.style + ": --style given, but the record (" +
                                          opt.record + ") is of a comparison: give --a or --b");
    const hair::CompareSettings& c = *record.compare;
    CompareCommandOptions compare;
    compare.head.path = opt.head.empty() ? record.head.path : opt.head;
    check_recorded(record.head, compare.head.path, "head", "--head");
    compare.head.units = record.units.name;
    compare.head.scale = record.units.cm_per_unit;
    if (record.scalp)
    {
        compare.head.scalp = opt.scalp.empty() ? record.scalp->path : opt.scalp;
        check_recorded(*record.scalp, compare.head.scalp, "scalp", "--scalp");
    }
    const std::string a_path = opt.a.empty() ? c.a.path : opt.a;
    const std::string b_path = opt.b.empty() ? c.b.path : opt.b;
    check_recorded({c.a.path, c.a.sha256}, a_path, "A", "--a");
    check_recorded({c.b.path, c.b.sha256}, b_path, "B", "--b");
    compare.a = compare_input(c.a, a_path);
    compare.b = compare_input(c.b, b_path);
    compare.samples = c.samples;
    compare.off_scalp_tolerance_cm = c.off_scalp_tolerance_cm;
    // A record without point-match settings (also every record written before it existed)
    // compared without it.
    compare.no_point_match = !c.point_match;
    if (c.point_match)
    {
        compare.point_spacing_cm = c.point_match->spacing_cm;
        for (const hair::PointMatchThreshold& t : c.point_match->thresholds)
            compare.point_thresholds.insert(compare.point_thresholds.end(),
                                            {t.distance_cm, t.angle_deg});
    }
    compare.threads = record.threads;
    compare.out = opt.out;
    // The record is an input too: reproducing an output over itself, or over the sidecar the
    // record is read from, is refused like any output that would overwrite an input.
    check_output(opt.out, "--out", {opt.record, a_path, b_path, compare.head.path}, true);

    ComparisonRun run = compute_comparison(compare);
    // The output names the files as the record does, wherever they were found this time (their
    // bytes are the recorded ones).
    run.sources.a.path = c.a.path;
    run.sources.b.path = c.b.path;
    run.sources.head_path = record.head.path;
    if (run.sources.a != c.a || run.sources.b != c.b)
        throw hair::InvalidInputException(
            opt.record + ": the sets read again are not the recorded ones (their format or "
                         "origin differs from inputs.a / inputs.b)");
    hair::FileTransaction files;
    files.write(opt.out, [&](const std::string& path) {
        hair::write_comparison(run.comparison, run.sources, path, &record);
    });
    files.commit();
    std::printf("hairgen: reproduced %s (%s compare output of `hairgen compare`): A %llu "
                "strands, B %llu strands\n",
                opt.out.c_str(), record.output_format.c_str(),
                static_cast<unsigned long long>(run.comparison.strands_a),
                static_cast<unsigned long long>(run.comparison.strands_b));
    return 0;
}

} // namespace

int run_reproduce(const ReproduceOptions& opt)
{
    const hair::Provenance record = hair::read_provenance(opt.record);
    const std::string wanted = "." + record.output_format;
    if (lower_extension(opt.out) != wanted)
        throw hair::InvalidInputException(opt.out + ": --out must end in " + wanted +
                                          ": the record (" + opt.record + ") describes a " +
                                          record.output_format + " " +
                                          hair::to_string(record.output) + " output");
    if (!opt.scalp.empty() && !record.scalp)
        throw hair::InvalidInputException(opt.scalp + ": --scalp given, but the record (" +
                                          opt.record + ") was made with the style's own scalp");
    if (record.output == hair::OutputKind::Compare)
        return reproduce_compare(opt, record);
    if (!opt.a.empty() || !opt.b.empty())
        throw hair::InvalidInputException(
            (opt.a.empty() ? opt.b : opt.a) +
            ": --a and --b are for compare records, and the record (" + opt.record + ") is of a " +
            hair::to_string(record.output) + " output");

    // The inputs must be the recorded files, wherever they are now.
    const auto check = [](const hair::InputFile& recorded, const std::string& path,
                          const char* what) {
        check_recorded(recorded, path, what, (std::string("--") + what).c_str());
    };
    const std::string style_path = opt.style.empty() ? record.style.path : opt.style;
    const std::string head_path = opt.head.empty() ? record.head.path : opt.head;
    check(record.style, style_path, "style");
    check(record.head, head_path, "head");
    HeadOptions head;
    head.path = head_path;
    head.units = record.units.name;
    head.scale = record.units.cm_per_unit;
    if (record.scalp)
    {
        head.scalp = opt.scalp.empty() ? record.scalp->path : opt.scalp;
        check(*record.scalp, head.scalp, "scalp");
    }
    const StyleOnHead loaded = load_style_on_head(head, style_path);
    check_output(opt.out, "--out", {loaded.style_path, loaded.head.source_path(), opt.record},
                 record.output != hair::OutputKind::Hair &&
                     record.output != hair::OutputKind::Keys);
    // The output and its sidecar together or not at all.
    hair::FileTransaction files;
    files.stage(opt.out);

    hair::StyleDocument doc = loaded.doc;
    if (record.sweep)
        hair::with_error_context(loaded.context + ": ",
                                 [&] { doc = hair::apply_settings(doc, record.sweep->settings); });
    hair::GenerationOptions gen;
    gen.threads = record.threads;
    gen.strand_fraction = record.preview;
    gen.override_seed = record.seed_override.has_value();
    gen.seed = record.seed();
    hair::HairStrands strands;
    const auto generate = [&] {
        hair::with_error_context(loaded.context + ": ",
                                 [&] { hair::generate_style(doc, loaded.head, strands, gen); });
    };
    // The layout the file was written with (records made before the options existed: the layout
    // of that time).
    const hair::HairExportOptions layout = hair::recorded_export_options(record);
    hair::StatisticsOptions options;
    if (record.statistics)
    {
        options.bins = record.statistics->bins;
        options.min_expected = record.statistics->min_expected;
        options.off_scalp_tolerance_cm = record.statistics->off_scalp_tolerance_cm;
    }
    options.seed = record.seed_override;

    switch (record.output)
    {
    case hair::OutputKind::Hair:
        generate();
        files.write(opt.out, [&](const std::string& path) {
            hair::write_hair(strands, loaded.head.units(), path, &record, layout);
        });
        break;
    case hair::OutputKind::Keys:
        hair::with_error_context(loaded.context + ": ",
                                 [&] { hair::key_strands(doc, loaded.head, strands); });
        files.write(opt.out, [&](const std::string& path) {
            hair::write_hair(strands, loaded.head.units(), path, &record, layout);
        });
        break;
    case hair::OutputKind::Summary:
        generate();
        files.write(opt.out, [&](const std::string& path) {
            hair::write_summary(strands, loaded.head.units(), path, &record);
        });
        break;
    case hair::OutputKind::Statistics:
    {
        generate();
        hair::StyleStatistics stats;
        hair::with_error_context(loaded.context + ": ", [&] {
            stats = hair::style_statistics(doc, loaded.head, strands, options);
        });
        files.write(opt.out,
                    [&](const std::string& path) { hair::write_statistics(stats, path, &record); });
        break;
    }
    case hair::OutputKind::SweepRow:
    {
        const hair::SweepRun run{record.sweep->run, record.seed(), record.sweep->settings};
        hair::SweepRow row;
        // measure_sweep_run applies the settings itself, to the style as loaded.
        hair::with_error_context(loaded.context + ": ", [&] {
            row = hair::measure_sweep_run(loaded.doc, loaded.head, run, options, record.threads,
                                          strands);
        });
        files.write(opt.out, [&](const std::string& path) { write_sweep_row(path, row, record); });
        break;
    }
    case hair::OutputKind::Compare:
        break; // reproduce_compare
    }
    files.commit();
    std::printf("hairgen: reproduced %s (%s %s output of `hairgen %s`, seed %llu): %zu strands\n",
                opt.out.c_str(), record.output_format.c_str(), hair::to_string(record.output),
                record.command.front().c_str(), static_cast<unsigned long long>(record.seed()),
                strands.strand_count());
    return 0;
}

} // namespace hairgen
