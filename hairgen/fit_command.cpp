#include "fit_command.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <set>

#include "hair/analysis/hair_compare.h"
#include "hair/base/atomic_file.h"
#include "hair/base/file_transaction.h"
#include "hair/fit/fit_export.h"
#include "hair/fit/style_fit.h"
#include "hair/generation/wisp_generator.h"
#include "hair/io/hair_import.h"
#include "hair/io/hair_transform.h"
#include "hair/style/open_style.h"

namespace fs = std::filesystem;

namespace hairgen {

namespace {

using hair::format_significant;

// Up to `most` indices of `list` for a message: "3, 17, 40 and 12 more".
std::string some_indices(const std::vector<std::uint32_t>& list, std::size_t most = 10)
{
    std::string out;
    for (std::size_t i = 0; i < list.size() && i < most; ++i)
        out += (i ? ", " : "") + std::to_string(list[i]);
    if (list.size() > most)
        out += " and " + std::to_string(list.size() - most) + " more";
    return out;
}

} // namespace

CLI::App* add_fit_command(CLI::App& app, FitCommandOptions& opt)
{
    CLI::App* cmd = app.add_subcommand(
        "fit", "fit a style of K wisps to captured hair on a head: strands clustered by root and "
               "shape into connected wisps, each wisp's key strand and distribution fitted");
    cmd->add_option("--hair", opt.hair, "reference hair file (.hair, .data, .tfx, .obj, .usda)")
        ->required();
    cmd->add_option("--hair-units", opt.hair_units,
                    "the hair file's unit (mm, cm, dm, m) when the format has none; converted to "
                    "the head's")
        ->check(CLI::IsMember({"mm", "cm", "dm", "m"}));
    cmd->add_option("--hair-transform", opt.transform,
                    "align the hair with the head: scale qw qx qy qz tx ty tz (a unit quaternion; "
                    "translation in head units), applied after the conversion to the head's unit")
        ->expected(8);
    add_head_options(*cmd, opt.head, "head mesh (OBJ, PLY, STL, OFF); default: the built-in head");
    cmd->add_option("--wisps", opt.wisps, "number of wisps K, or several: K1,K2,...")
        ->required()
        ->delimiter(',')
        ->check(CLI::PositiveNumber);
    cmd->add_option("--out", opt.out,
                    "output style (.json); with several K, <stem>_K<k>.json beside it for each")
        ->required();
    cmd->add_option("--table", opt.table,
                    "CSV table of each fit's figures; default: <stem>.csv beside --out");
    cmd->add_option("--name", opt.name, "style name; default: the name of each style file");
    cmd->add_option("--seed", opt.seed, "seed of the clustering and of the styles");
    cmd->add_option("--root-tolerance", opt.root_tolerance,
                    "a root farther than this from the scalp is off it (cm): left out, or snapped")
        ->check(CLI::NonNegativeNumber);
    cmd->add_flag("--snap-roots", opt.snap_roots,
                  "move strands whose root is off the scalp onto it instead of leaving them out");
    cmd->add_option("--key", opt.key,
                    "what each key strand follows: mean (of the wisp's strands at matched arc "
                    "lengths) or medoid (its most central strand)")
        ->check(CLI::IsMember({"mean", "medoid"}));
    cmd->add_option("--key-tolerance", opt.key_tolerance,
                    "RMS distance (cm) within which a key strand follows its wisp's central "
                    "strand, with the fewest control points")
        ->check(CLI::NonNegativeNumber);
    cmd->add_flag("!--no-compare", opt.compare,
                  "do not regenerate each style to compare it with the reference (the table's "
                  "distance columns stay empty)");
    cmd->add_option("--threads", opt.threads,
                    "worker threads (0 = all); output does not depend on it")
        ->check(CLI::NonNegativeNumber);
    return cmd;
}

std::vector<std::string> fit_style_paths(const FitCommandOptions& opt)
{
    if (opt.wisps.size() == 1)
        return {opt.out};
    const fs::path out = opt.out;
    std::vector<std::string> paths;
    for (int k : opt.wisps)
        paths.push_back(
            (out.parent_path() / (out.stem().string() + "_K" + std::to_string(k) + ".json"))
                .string());
    return paths;
}

int run_fit(const FitCommandOptions& opt)
{
    const fs::path out = opt.out;
    if (lower_extension(out) != ".json")
        throw hair::InvalidInputException("--out: a style document is written as .json, got " +
                                          out.string());
    {
        std::set<int> seen;
        for (int k : opt.wisps)
            if (!seen.insert(k).second)
                throw hair::InvalidInputException("--wisps: " + std::to_string(k) +
                                                  " is given twice");
    }
    hair::FitOptions base;
    base.seed = opt.seed;
    base.root_tolerance_cm = opt.root_tolerance;
    base.snap_roots = opt.snap_roots;
    base.key = hair::parse_key_estimate(opt.key);
    base.key_tolerance_cm = opt.key_tolerance;
    base.threads = opt.threads;
    for (int k : opt.wisps)
    {
        hair::FitOptions o = base;
        o.wisps = k;
        hair::validate_fit_options(o);
    }

    const hair::Head head = load_head_for(opt.head, nullptr, {});
    const std::vector<std::string> styles = fit_style_paths(opt);
    const std::string table = opt.table.empty()
                                  ? (out.parent_path() / (out.stem().string() + ".csv")).string()
                                  : opt.table;
    std::vector<Output> outputs;
    for (std::size_t i = 0; i < styles.size(); ++i)
        outputs.push_back(
            {styles[i],
             styles.size() == 1 ? "--out" : "--out (K " + std::to_string(opt.wisps[i]) + ")",
             true});
    if (lower_extension(table) != ".csv")
        throw hair::InvalidInputException("--table: the table is written as .csv, got " + table);
    outputs.push_back({table, "--table", true});
    std::vector<fs::path> inputs = {opt.hair, head.source_path()};
    if (!opt.head.scalp.empty())
        inputs.push_back(opt.head.scalp);
    check_outputs(outputs, inputs);
    hair::FileTransaction files;
    for (const Output& o : outputs)
        files.stage(o.path.string());

    // The reference, in the head's units and frame. 1-point strands are kept so that the fit
    // reports them (strand indices are the file's, but for 0-point strands the reader drops).
    hair::HairImportOptions import;
    import.keep_single_point_strands = true;
    import.target_units = head.units();
    if (!opt.hair_units.empty())
        import.file_units = hair::make_length_unit(opt.hair_units);
    hair::ImportedHair imported = hair::read_hair(opt.hair, import);
    hair::ComparedSource reference;
    reference.kind = "hair";
    reference.path = fs::path(opt.hair).lexically_normal().string();
    reference.sha256 = hair::sha256_file(opt.hair);
    reference.format = hair::hair_file_format_name(imported.format);
    if (!opt.hair_units.empty())
        reference.file_units = import.file_units;
    reference.transform = similarity_transform(opt.transform);
    hair::HairStrands& strands = imported.strands;
    if (!reference.transform.is_identity())
        hair::with_error_context(opt.hair + ": ",
                                 [&] { hair::transform_strands(strands, reference.transform); });

    hair::FitRecord record;
    record.program = program_info();
    record.reference = reference;
    record.head = {fs::path(head.source_path()).lexically_normal().string(), head.content_hash()};
    record.units = head.units();

    std::vector<hair::FitTableRow> rows;
    for (std::size_t i = 0; i < styles.size(); ++i)
    {
        hair::FitOptions o = base;
        o.wisps = opt.wisps[i];
        o.name = opt.name.empty() ? fs::path(styles[i]).stem().string() : opt.name;
        const auto t0 = std::chrono::steady_clock::now();
        hair::StyleFit fit = hair::with_error_context(
            opt.hair + " on " + head.source_path() + ", K = " + std::to_string(o.wisps) + ": ",
            [&] { return hair::fit_style(strands, head, o); });
        const auto t1 = std::chrono::steady_clock::now();
        fit.document.head.path = hair::head_path_to_save(styles[i], {}, head.source_path());

        record.options = o;
        record.command = {"fit", "--hair", reference.path};
        if (!opt.hair_units.empty())
            record.command.insert(record.command.end(), {"--hair-units", opt.hair_units});
        if (!reference.transform.is_identity())
        {
            record.command.push_back("--hair-transform");
            for (double v : opt.transform)
                record.command.push_back(format_number(v));
        }
        record.command.insert(record.command.end(),
                              {"--head", record.head.path, "--units", head.units().name});
        if (head.units().name == "unitless")
            record.command.insert(record.command.end(),
                                  {"--scale", format_number(head.units().cm_per_unit)});
        if (!opt.head.scalp.empty())
            record.command.insert(
                record.command.end(),
                {"--scalp", fs::path(opt.head.scalp).lexically_normal().string()});
        record.command.insert(record.command.end(),
                              {"--wisps", std::to_string(o.wisps), "--out",
                               fs::path(styles[i]).lexically_normal().string(), "--name", o.name,
                               "--seed", std::to_string(o.seed), "--root-tolerance",
                               format_number(o.root_tolerance_cm)});
        if (o.snap_roots)
            record.command.push_back("--snap-roots");
        record.command.insert(record.command.end(),
                              {"--key", hair::to_string(o.key), "--key-tolerance",
                               format_number(o.key_tolerance_cm), "--threads",
                               std::to_string(o.threads)});
        files.write(styles[i], [&](const std::string& path) {
            hair::save_fitted_style(fit.document, record, fit.report, path);
        });

        hair::FitTableRow row;
        row.style = styles[i];
        row.options = o;
        if (opt.compare)
        {
            hair::GenerationOptions gen;
            gen.threads = opt.threads;
            hair::HairStrands regenerated;
            hair::generate_style(fit.document, head, regenerated, gen);
            hair::CompareOptions compare;
            compare.threads = opt.threads;
            // The point match at its default spacing and thresholds: the table's point_* columns.
            row.comparison = hair::compare_hair(regenerated, strands, head, compare);
        }
        const auto t2 = std::chrono::steady_clock::now();
        const hair::FitReport& r = fit.report;
        const hair::RootAttachment& a = r.roots;
        using ms = std::chrono::duration<double, std::milli>;
        std::printf("hairgen: wrote %s: %zu wisps from %llu of %llu reference strands (fitted in "
                    "%.1f ms)\n",
                    styles[i].c_str(), r.wisps.size(),
                    static_cast<unsigned long long>(r.fitted_strands),
                    static_cast<unsigned long long>(r.reference_strands), ms(t1 - t0).count());
        std::printf("  roots: %zu off the scalp by more than %s cm (largest distance %s cm)%s%s\n",
                    a.off_scalp.size(), format_number(o.root_tolerance_cm).c_str(),
                    format_significant(a.max_root_distance_cm, 4).c_str(),
                    a.off_scalp.empty() ? ""
                    : o.snap_roots      ? ", snapped onto it: strands "
                                        : ", left out: strands ",
                    some_indices(a.off_scalp).c_str());
        if (!a.short_strands.empty() || !a.zero_length.empty() || !r.unreached.empty())
            std::printf("  left out: %zu of fewer than 2 points%s%s, %zu of length 0%s%s, %zu on a "
                        "piece of the scalp without a wisp%s%s\n",
                        a.short_strands.size(), a.short_strands.empty() ? "" : ": ",
                        some_indices(a.short_strands).c_str(), a.zero_length.size(),
                        a.zero_length.empty() ? "" : ": ", some_indices(a.zero_length).c_str(),
                        r.unreached.size(), r.unreached.empty() ? "" : ": ",
                        some_indices(r.unreached).c_str());
        std::printf("  key strands: RMS %s cm on average, %s cm at most (%zu over the tolerance of "
                    "%s cm)\n",
                    format_significant(r.key_rms_mean_cm, 4).c_str(),
                    format_significant(r.key_rms_max_cm, 4).c_str(), r.keys_over_tolerance,
                    format_number(o.key_tolerance_cm).c_str());
        if (row.comparison)
            std::printf(
                "  regenerated: mean nearest-strand distance %s cm, Hausdorff %s cm, "
                "lengths KS %s (compared in %.1f ms)\n",
                format_significant(row.comparison->distances.symmetric.mean, 4).c_str(),
                format_significant(row.comparison->distances.hausdorff, 4).c_str(),
                format_significant(row.comparison->lengths.absolute.ks_statistic, 4).c_str(),
                ms(t2 - t1).count());
        row.report = std::move(fit.report);
        rows.push_back(std::move(row));
    }
    const std::string csv = hair::fit_table_csv(rows);
    files.write(table, [&](const std::string& path) { hair::write_file_atomically(path, csv); });
    files.commit();
    std::printf("hairgen: wrote %s: figures of %zu fits\n", table.c_str(), rows.size());
    return 0;
}

} // namespace hairgen
