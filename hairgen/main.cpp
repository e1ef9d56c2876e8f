// hairgen: generate, validate, inspect and measure hairstyles from the command line.
// Exit codes: 0 success, 2 usage error, 3 bad input (a file that cannot be read, parsed or
// written, or that does not fit the head), 1 anything unexpected.

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "compare_command.h"
#include "fill_command.h"
#include "fit_command.h"
#include "hair_info_command.h"
#include "reproduce_command.h"
#include "stats_command.h"
#include "sweep_command.h"
#include "hair/base/errors.h"
#include "hair/base/file_transaction.h"
#include "hair/io/hair_export.h"
#include "hair/head/head.h"
#include "hair/style/style_document.h"
#include "hair/style/style_json.h"
#include "hair/head/symmetry_plane.h"
#include "hair/generation/wisp_generator.h"

namespace fs = std::filesystem;

namespace {

using namespace hairgen;

struct GenerateOptions
{
    HeadOptions head;
    std::string style;
    std::string out;
    std::optional<std::uint64_t> seed;
    int threads{0};
    std::string stats;
    std::string keys;
    double preview{1.0};
    std::uint64_t memory_budget{hair::default_memory_budget_bytes};
    std::string obj_lines{hair::to_string(hair::ObjLines::Segments)};
    std::string usd_wisp_groups{hair::to_string(hair::UsdWispGroups::Prims)};
};

int run_generate(const GenerateOptions& opt)
{
    const StyleOnHead loaded = load_style_on_head(opt.head, opt.style);
    const fs::path& style_path = loaded.style_path;
    const hair::StyleDocument& doc = loaded.doc;
    const hair::Head& head = loaded.head;
    const std::string& context = loaded.context;

    fs::path out = opt.out;
    if (out.empty())
        out = (doc.name.empty() ? std::string("hair") : doc.name) + ".hair";
    const std::vector<fs::path> inputs = {style_path, head.source_path()};
    std::vector<Output> outputs = {{out, "--out", false}};
    if (!opt.stats.empty())
        outputs.push_back({opt.stats, "--stats", true});
    if (!opt.keys.empty())
        outputs.push_back({opt.keys, "--keys", false});
    check_outputs(outputs, inputs);
    // All of them or none: staged now (a missing or read-only folder fails before the work),
    // put in place together at the end.
    hair::FileTransaction files;
    for (const Output& o : outputs)
        files.stage(o.path.string());

    // One record for every output of this command; only the output it describes differs.
    hair::Provenance record = base_provenance(loaded, opt.head);
    record.command = {"generate", "--style", record.style.path};
    const std::vector<std::string> head_args = canonical_head_arguments(loaded, opt.head);
    record.command.insert(record.command.end(), head_args.begin(), head_args.end());
    record.command.insert(record.command.end(), {"--out", out.lexically_normal().string()});
    if (opt.seed)
        record.command.insert(record.command.end(), {"--seed", std::to_string(*opt.seed)});
    record.command.insert(record.command.end(), {"--threads", std::to_string(opt.threads),
                                                 "--preview", format_number(opt.preview)});
    // The layout options of the formats written, and only those (--out and --keys share them).
    hair::HairExportOptions layout;
    layout.obj_lines = hair::parse_obj_lines(opt.obj_lines, "--obj-lines");
    layout.usd_wisp_groups = hair::parse_usd_wisp_groups(opt.usd_wisp_groups, "--usd-wisp-groups");
    const auto writes = [&](const char* format) {
        return output_format(out) == format ||
               (!opt.keys.empty() && output_format(opt.keys) == format);
    };
    if (writes("obj"))
        record.command.insert(record.command.end(), {"--obj-lines", opt.obj_lines});
    if (writes("usda"))
        record.command.insert(record.command.end(), {"--usd-wisp-groups", opt.usd_wisp_groups});
    if (!opt.stats.empty())
        record.command.insert(record.command.end(),
                              {"--stats", fs::path(opt.stats).lexically_normal().string()});
    if (!opt.keys.empty())
        record.command.insert(record.command.end(),
                              {"--keys", fs::path(opt.keys).lexically_normal().string()});
    record.seed_override = opt.seed;
    record.preview = opt.preview;
    record.threads = opt.threads;
    const auto record_for = [&](hair::OutputKind kind, const fs::path& path) {
        hair::Provenance r = record;
        r.output = kind;
        r.output_format = output_format(path);
        hair::record_export_options(r, layout);
        return r;
    };

    hair::GenerationOptions gen;
    gen.threads = opt.threads;
    gen.strand_fraction = opt.preview;
    gen.memory_budget_bytes = opt.memory_budget;
    if (opt.seed)
    {
        gen.override_seed = true;
        gen.seed = *opt.seed;
    }
    hair::HairStrands strands;
    const auto t0 = std::chrono::steady_clock::now();
    hair::with_error_context(context + ": ",
                             [&] { hair::generate_style(doc, head, strands, gen); });
    const auto t1 = std::chrono::steady_clock::now();
    const hair::Provenance hair_record = record_for(hair::OutputKind::Hair, out);
    files.write(out.string(), [&](const std::string& path) {
        hair::write_hair(strands, head.units(), path, &hair_record, layout);
    });
    if (!opt.stats.empty())
    {
        const hair::Provenance summary_record = record_for(hair::OutputKind::Summary, opt.stats);
        files.write(opt.stats, [&](const std::string& path) {
            hair::write_summary(strands, head.units(), path, &summary_record);
        });
    }
    if (!opt.keys.empty())
    {
        hair::HairStrands keys;
        hair::key_strands(doc, head, keys);
        const hair::Provenance keys_record = record_for(hair::OutputKind::Keys, opt.keys);
        files.write(opt.keys, [&](const std::string& path) {
            hair::write_hair(keys, head.units(), path, &keys_record, layout);
        });
    }
    files.commit();
    const double ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    std::printf("hairgen: wrote %s: %zu wisps, %zu strands, %zu points (generated in %.1f ms)\n",
                out.string().c_str(), strands.wisps.size(), strands.strand_count(),
                strands.point_count(), ms);
    return 0;
}

int run_validate(const HeadOptions& head_opt, const std::string& style)
{
    const StyleOnHead loaded = load_style_on_head(head_opt, style);
    const hair::StyleDocument& doc = loaded.doc;
    const hair::Head& head = loaded.head;
    std::size_t triangles = 0;
    for (const hair::Wisp& w : doc.wisps)
        triangles += w.triangles.size();
    std::printf("%s: valid (format %s version %d, %zu wisps on %zu scalp triangles of %s)\n",
                style.c_str(), hair::StyleDocument::format_name,
                hair::StyleDocument::format_version, doc.wisps.size(), triangles,
                head.source_path().c_str());
    return 0;
}

int run_info(const HeadOptions& head_opt, bool as_json)
{
    const hair::Head head = load_head_for(head_opt, nullptr, {});
    const hair::TriangleMesh& m = head.mesh();
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
    for (const glm::dvec3& p : m.positions)
    {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    const hair::MeshLoadReport& r = head.load_report();
    const hair::SymmetryFit fit = hair::fit_symmetry_plane(head);
    const hair::Plane& plane = fit.plane;
    nlohmann::ordered_json j = {
        {"path", head.source_path()},
        {"sha256", head.content_hash()},
        {"units", {{"name", head.units().name}, {"cm_per_unit", head.units().cm_per_unit}}},
        {"vertices", m.vertex_count()},
        {"triangles", m.triangle_count()},
        {"file_vertices", r.file_vertices},
        {"file_polygons", r.file_polygons},
        {"merged_vertices", r.merged_vertices},
        {"dropped_degenerate", r.dropped_degenerate},
        {"flipped_triangles", r.flipped_triangles},
        {"bbox_min", {lo.x, lo.y, lo.z}},
        {"bbox_max", {hi.x, hi.y, hi.z}},
        {"scalp_triangles", head.scalp_triangles().size()},
        {"scalp_area_cm2", head.scalp_area_cm2()},
        {"symmetry_plane",
         {{"point", {plane.point.x, plane.point.y, plane.point.z}},
          {"normal", {plane.normal.x, plane.normal.y, plane.normal.z}},
          {"rms_residual", fit.rms_residual}}},
    };
    if (as_json)
    {
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    for (const auto& [key, value] : j.items())
        std::cout << key << ": " << value.dump() << "\n";
    return 0;
}

} // namespace

int main(int argc, char** argv)
{
    // A file size limit (ulimit -f) makes a write fail with EFBIG, as a full disk fails with
    // ENOSPC, instead of killing the process half-way: the outputs are then refused as a whole,
    // with a message, and nothing is left behind.
    std::signal(SIGXFSZ, SIG_IGN);
    CLI::App app{
        "hairgen: generate hair from a Hair Studio style on a head mesh.\n"
        "With no subcommand it runs `generate` on the built-in default head and demo style."};
    app.set_version_flag("--version", std::string("hairgen ") + HAIR_VERSION);

    GenerateOptions gen;
    CLI::App* generate =
        app.add_subcommand("generate", "generate all strands of a style and write them");
    add_head_options(*generate, gen.head,
                     "head mesh (OBJ, PLY, STL, OFF); default: the style's head");
    generate->add_option("--style", gen.style,
                         "style document (JSON); default: the smooth demo style");
    generate->add_option("--out", gen.out,
                         "output .hair, .obj or .usda; default: <style name>.hair");
    generate->add_option("--seed", gen.seed, "use this seed instead of the style's");
    generate
        ->add_option("--threads", gen.threads,
                     "worker threads (0 = all); output does not depend on it")
        ->check(CLI::NonNegativeNumber);
    generate->add_option("--stats", gen.stats, "also write a per-wisp summary (.json or .csv)");
    generate->add_option("--keys", gen.keys, "also write the key strands (.hair, .obj or .usda)");
    generate->add_option("--preview", gen.preview, "fraction of strands to generate, (0, 1]")
        ->check(CLI::Range(1e-6, 1.0));
    generate
        ->add_option("--obj-lines", gen.obj_lines,
                     "OBJ line elements: segments (one 'l' per segment, what Blender and MeshLab "
                     "read whole; default) or polylines (one 'l' per strand)")
        ->check(CLI::IsMember({"segments", "polylines"}));
    generate
        ->add_option("--usd-wisp-groups", gen.usd_wisp_groups,
                     "USDA wisps: prims (one BasisCurves prim per wisp; default) or primvar (one "
                     "prim, each curve's wisp in primvars:groom_group_id)")
        ->check(CLI::IsMember({"prims", "primvar"}));
    add_memory_budget_option(*generate, gen.memory_budget);

    HeadOptions validate_head;
    std::string validate_style;
    CLI::App* validate =
        app.add_subcommand("validate", "check a style document (and its fit to the head)");
    validate->add_option("--style", validate_style, "style document (JSON)")->required();
    add_head_options(*validate, validate_head, "head mesh; default: the style's head");

    HeadOptions info_head;
    bool info_json = false;
    CLI::App* info =
        app.add_subcommand("info", "describe a head mesh: counts, units, scalp, symmetry");
    add_head_options(*info, info_head,
                     "head mesh (OBJ, PLY, STL, OFF); default: the built-in head");
    info->add_flag("--json", info_json, "print JSON");

    StatsOptions stats;
    CLI::App* stats_command = add_stats_command(app, stats);
    HairInfoOptions hair_info_options;
    CLI::App* hair_info = add_hair_info_command(app, hair_info_options);
    CompareCommandOptions compare_options;
    CLI::App* compare = add_compare_command(app, compare_options);
    ReproduceOptions reproduce;
    CLI::App* reproduce_command = add_reproduce_command(app, reproduce);
    SweepOptions sweep;
    CLI::App* sweep_command = add_sweep_command(app, sweep);
    FillCommandOptions fill;
    CLI::App* fill_command = add_fill_command(app, fill);
    FitCommandOptions fit;
    CLI::App* fit_command = add_fit_command(app, fit);

    app.require_subcommand(0, 1);
    try
    {
        app.parse(argc, argv);
    }
    catch (const CLI::ParseError& e)
    {
        const int rc = app.exit(e);
        return rc == 0 ? 0 : exit_usage;
    }

    try
    {
        if (*validate)
            return run_validate(validate_head, validate_style);
        if (*info)
            return run_info(info_head, info_json);
        if (*stats_command)
            return run_stats(stats);
        if (*hair_info)
            return run_hair_info(hair_info_options);
        if (*compare)
            return run_compare(compare_options);
        if (*reproduce_command)
            return run_reproduce(reproduce);
        if (*sweep_command)
            return run_sweep(sweep, argv[0]);
        if (*fill_command)
            return run_fill(fill);
        if (*fit_command)
            return run_fit(fit);
        return run_generate(gen);
    }
    catch (const hair::HairError& e)
    {
        std::fprintf(stderr, "hairgen: error: %s\n", e.what());
        return exit_bad_input;
    }
    catch (const std::exception& e)
    {
        std::fprintf(stderr, "hairgen: unexpected error: %s\n", e.what());
        return 1;
    }
}
