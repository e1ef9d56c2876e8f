#include "compare_command.h"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "hair/analysis/comparison_export.h"
#include "hair/analysis/hair_compare.h"
#include "hair/base/file_transaction.h"
#include "hair/base/text.h"
#include "hair/io/hair_import.h"
#include "hair/io/hair_transform.h"
#include "hair/style/open_style.h"
#include "hair/generation/wisp_generator.h"
#include "hair/style/style_json.h"

namespace fs = std::filesystem;

namespace hairgen {

namespace {

// Adds one set's options: --<hair> FILE | --<style> FILE, --<seed>, --<units>, --<transform>.
void add_input_options(CLI::App& cmd, CompareInput& in, const std::string& hair,
                       const std::string& style, const std::string& seed,
                       const std::string& preview, const std::string& units,
                       const std::string& transform, const std::string& what)
{
    CLI::Option_group* group =
        cmd.add_option_group(what, what + ": a hair file or a style (exactly one)");
    CLI::Option* hair_option =
        group->add_option(hair, in.hair, what + ": hair file (.hair, .data, .tfx, .obj, .usda)");
    CLI::Option* style_option =
        group->add_option(style, in.style, what + ": style document (JSON), generated on the head");
    group->require_option(1);
    cmd.add_option(seed, in.seed, "generate " + what + "'s style with this seed instead of its own")
        ->needs(style_option);
    cmd.add_option(preview, in.preview,
                   "generate this fraction of " + what +
                       "'s strands, (0, 1], as generate --preview")
        ->check(CLI::Range(1e-6, 1.0))
        ->needs(style_option);
    cmd.add_option(units, in.units,
                   what + "'s file unit (mm, cm, dm, m) when the format has none; converted to "
                          "the head's")
        ->check(CLI::IsMember({"mm", "cm", "dm", "m"}))
        ->needs(hair_option);
    cmd.add_option(transform, in.transform,
                   "align " + what +
                       " with the head: scale qw qx qy qz tx ty tz (a unit "
                       "quaternion; translation in head units, the coordinates of the head "
                       "mesh: cm on a cm head), applied after the conversion to the head's unit")
        ->expected(8);
}

// `style` on a copy of `head`, as load_style_on_head sets it up.
StyleOnHead style_on_head(const HeadOptions& head_options, const std::string& style,
                          const hair::Head& head)
{
    StyleOnHead s{style, hair::load_style(style), head, style + " on " + head.source_path()};
    if (!head_options.scalp.empty())
        s.doc.scalp = s.head.scalp_triangles();
    hair::with_error_context(s.context + ": ", [&] { hair::fit_head_to_style(s.doc, s.head); });
    return s;
}

// A set loaded onto the comparison's head, with where it came from.
struct LoadedSet
{
    hair::HairStrands strands;
    hair::ComparedSource source;
};

LoadedSet load_set(const CompareInput& in, const char* name, const StyleOnHead* style,
                   const hair::Head& head, int threads)
{
    LoadedSet set;
    hair::ComparedSource& src = set.source;
    src.transform = similarity_transform(in.transform);
    if (style)
    {
        hair::GenerationOptions gen;
        gen.threads = threads;
        gen.strand_fraction = in.preview;
        if (in.seed)
        {
            gen.override_seed = true;
            gen.seed = *in.seed;
        }
        hair::with_error_context(style->context + ": ",
                                 [&] { hair::generate_style(style->doc, head, set.strands, gen); });
        src.kind = "style";
        src.path = in.style;
        src.format = "style";
        src.seed = in.seed.value_or(style->doc.seed);
        src.preview = in.preview;
        src.sha256 = hair::sha256_file(in.style);
    }
    else
    {
        hair::HairImportOptions import;
        import.target_units = head.units();
        if (!in.units.empty())
            import.file_units = hair::make_length_unit(in.units);
        const hair::ImportedHair imported = hair::read_hair(in.hair, import);
        set.strands = imported.strands;
        src.kind = "hair";
        src.path = in.hair;
        src.format = hair::hair_file_format_name(imported.format);
        if (!in.units.empty())
            src.file_units = import.file_units;
        src.sha256 = hair::sha256_file(in.hair);
    }
    if (!src.transform.is_identity())
        hair::with_error_context(std::string(name) + " (" + src.path + "): ",
                                 [&] { hair::transform_strands(set.strands, src.transform); });
    return set;
}

} // namespace

CLI::App* add_compare_command(CLI::App& app, CompareCommandOptions& opt)
{
    CLI::App* cmd = app.add_subcommand(
        "compare", "compare hair A (a hair file or a style) against a reference B on one head: "
                   "nearest-strand distances at matched arc lengths, length distributions "
                   "(Kolmogorov-Smirnov, Wasserstein), scalp coverage of the roots");
    add_input_options(*cmd, opt.a, "--hair", "--style", "--seed", "--preview", "--hair-units",
                      "--hair-transform", "A");
    add_input_options(*cmd, opt.b, "--reference", "--reference-style", "--reference-seed",
                      "--reference-preview", "--reference-units", "--reference-transform", "B");
    add_head_options(*cmd, opt.head,
                     "head mesh (OBJ, PLY, STL, OFF); default: a style's head, else the "
                     "built-in head");
    cmd->add_option("--samples", opt.samples, "arc-length samples per strand (K)")
        ->check(CLI::Range(hair::min_compare_samples, hair::max_compare_samples));
    cmd->add_option("--off-scalp-tolerance", opt.off_scalp_tolerance_cm,
                    "a root farther than this from the scalp is off it (cm)")
        ->check(CLI::NonNegativeNumber);
    CLI::Option* no_match =
        cmd->add_flag("--no-point-match", opt.no_point_match,
                      "leave out the point precision / recall / F1 (docs/compare.md)");
    cmd->add_option("--point-spacing", opt.point_spacing_cm,
                    "point match: points every this much arc length along each strand (cm; 0 = "
                    "the strands' own points)")
        ->check(CLI::NonNegativeNumber)
        ->excludes(no_match);
    CLI::Option* thresholds =
        cmd->add_option("--point-threshold", opt.point_thresholds,
                        "point match: a distance (cm) and an angle (degrees) a point may be off "
                        "and still match; repeat for several (default: 0.2 20, 0.3 30, 0.4 40)")
            ->type_size(2)
            ->excludes(no_match);
    // CLI11 drops the odd value of an odd count (`--point-threshold 0.1 10 0.2`) silently.
    cmd->parse_complete_callback([thresholds] {
        if (thresholds->results().size() % 2 != 0)
            throw CLI::ValidationError(
                "--point-threshold", "takes pairs: a distance (cm) and an angle (degrees), got " +
                                         std::to_string(thresholds->results().size()) + " numbers");
    });
    cmd->add_option("--threads", opt.threads,
                    "worker threads (0 = all); output does not depend on it")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--out", opt.out, "output .json or .csv")->required();
    return cmd;
}

hair::CompareOptions CompareCommandOptions::compare_options() const
{
    hair::CompareOptions options;
    options.samples = samples;
    options.off_scalp_tolerance_cm = off_scalp_tolerance_cm;
    options.threads = threads;
    if (no_point_match)
        options.point_match.reset();
    else
    {
        options.point_match->spacing_cm = point_spacing_cm;
        if (!point_thresholds.empty())
        {
            options.point_match->thresholds.clear();
            for (std::size_t i = 0; i + 1 < point_thresholds.size(); i += 2)
                options.point_match->thresholds.push_back(
                    {point_thresholds[i], point_thresholds[i + 1]});
        }
    }
    return options;
}

ComparisonRun compute_comparison(const CompareCommandOptions& opt)
{
    // The options are checked before any set is read or generated.
    const hair::CompareOptions options = opt.compare_options();
    hair::validate_compare_options(options);

    // A style loads on its head as `generate` loads it. The comparison's head is A's style's,
    // else B's, else --head or the built-in one; a second style is generated on a copy of that
    // head (with its own scalp), which its document must accept (validate_against_head: the same
    // units and file content).
    std::optional<StyleOnHead> style_a, style_b;
    if (!opt.a.style.empty())
        style_a = load_style_on_head(opt.head, opt.a.style);
    if (!opt.b.style.empty())
        style_b = style_a ? style_on_head(opt.head, opt.b.style, style_a->head)
                          : load_style_on_head(opt.head, opt.b.style);
    std::optional<hair::Head> plain_head;
    if (!style_a && !style_b)
        plain_head = load_head_for(opt.head, nullptr, {});
    const hair::Head& head = style_a ? style_a->head : style_b ? style_b->head : *plain_head;

    std::vector<fs::path> inputs = {head.source_path()};
    for (const CompareInput* in : {&opt.a, &opt.b})
        inputs.push_back(in->style.empty() ? in->hair : in->style);
    check_output(opt.out, "--out", inputs, true);

    const auto t0 = std::chrono::steady_clock::now();
    const LoadedSet a = load_set(opt.a, "A", style_a ? &*style_a : nullptr, head, opt.threads);
    const LoadedSet b = load_set(opt.b, "B", style_b ? &*style_b : nullptr, head, opt.threads);
    const auto t1 = std::chrono::steady_clock::now();

    ComparisonRun run;
    const std::string context = "comparing A = " + a.source.path + " with B = " + b.source.path +
                                " on " + head.source_path();
    hair::with_error_context(context + ": ", [&] {
        run.comparison = hair::compare_hair(a.strands, b.strands, head, options);
    });
    const auto t2 = std::chrono::steady_clock::now();

    run.sources = {a.source, b.source, head.source_path(), head.content_hash()};
    run.units = head.units();
    using ms = std::chrono::duration<double, std::milli>;
    run.load_ms = ms(t1 - t0).count();
    run.compare_ms = ms(t2 - t1).count();
    return run;
}

std::optional<hair::InputFile> scalp_input(const HeadOptions& options)
{
    if (options.scalp.empty())
        return std::nullopt;
    return hair::InputFile{fs::path(options.scalp).lexically_normal().string(),
                           hair::sha256_file(options.scalp)};
}

int run_compare(const CompareCommandOptions& opt)
{
    const ComparisonRun run = compute_comparison(opt);
    const hair::HairComparison& comparison = run.comparison;
    const hair::Provenance record = hair::comparison_provenance(
        program_info(), run.sources, run.units, scalp_input(opt.head), comparison.options, opt.out);
    // The comparison and its sidecar together or not at all.
    hair::FileTransaction files;
    files.write(opt.out, [&](const std::string& path) {
        hair::write_comparison(comparison, run.sources, path, &record);
    });
    files.commit();
    const hair::StrandDistances& d = comparison.distances;
    const char* unit = "cm"; // compare_hair reports every length in cm
    // Precision, recall and F1 at each threshold, e.g. "; point F1 0.999951 (P 0.999945,
    // R 0.999958) at 0.2 cm 20 deg, ...".
    std::string matched;
    if (comparison.point_match)
    {
        matched = "; point";
        const auto& scores = comparison.point_match->scores;
        for (std::size_t k = 0; k < scores.size(); ++k)
        {
            const hair::PointMatchScore& s = scores[k];
            matched += std::string(k == 0 ? "" : ",") + " F1 " + hair::format_significant(s.f1, 6) +
                       " (P " + hair::format_significant(s.precision, 6) + ", R " +
                       hair::format_significant(s.recall, 6) + ") at " +
                       hair::format_number(s.threshold.distance_cm) + " cm " +
                       hair::format_number(s.threshold.angle_deg) + " deg";
        }
    }
    std::printf("hairgen: wrote %s: A %llu strands, B %llu strands; mean nearest-strand distance "
                "A->B %.6g, B->A %.6g, Hausdorff %.6g %s%s; lengths KS %.4g (p %.3g), "
                "Wasserstein %.6g %s; scalp coverage Jaccard %.4g (read or generated in %.1f ms, "
                "compared in %.1f ms)\n",
                opt.out.c_str(), static_cast<unsigned long long>(comparison.strands_a),
                static_cast<unsigned long long>(comparison.strands_b), d.a_to_b.summary.mean,
                d.b_to_a.summary.mean, d.hausdorff, unit, matched.c_str(),
                comparison.lengths.absolute.ks_statistic, comparison.lengths.absolute.ks_p_value,
                comparison.lengths.absolute.wasserstein, unit, comparison.coverage.jaccard,
                run.load_ms, run.compare_ms);
    return 0;
}

} // namespace hairgen
