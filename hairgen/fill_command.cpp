#include "fill_command.h"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "hair/base/file_transaction.h"
#include "hair/style/open_style.h"
#include "hair/style/scalp_fill.h"
#include "hair/style/style_editing.h"
#include "hair/style/style_json.h"

namespace fs = std::filesystem;

namespace hairgen {

CLI::App* add_fill_command(CLI::App& app, FillCommandOptions& opt)
{
    CLI::App* cmd = app.add_subcommand(
        "fill", "make a style whose wisps fill the scalp: N contiguous wisps of near-equal area, "
                "key strands combed by gravity, a parting and a flow, outside the head");
    add_head_options(*cmd, opt.head, "head mesh (OBJ, PLY, STL, OFF); default: the built-in head");
    cmd->add_option("--wisps", opt.wisps, "number of wisps")->check(CLI::PositiveNumber);
    cmd->add_option("--length", opt.length, "key strand length, cm")
        ->check(CLI::Range(1e-6, 1000.0));
    cmd->add_option("--part", opt.part, "parting: centre, left, right or none");
    cmd->add_option("--part-along", opt.part_along,
                    "parting drawn as a strip of triangles: a file of triangle indices (as "
                    "--scalp files), followed in order along its length; replaces --part");
    cmd->add_option("--flow", opt.flow, "overall flow: back, forward, down or a vector X,Y,Z");
    cmd->add_option("--seed", opt.seed, "seed of the partition and of the style");
    cmd->add_option("--name", opt.name, "style name; default: the name of --out");
    cmd->add_option("--out", opt.out, "output style document (.json)")->required();
    return cmd;
}

int run_fill(const FillCommandOptions& opt)
{
    hair::FillOptions fill;
    fill.wisps = opt.wisps;
    fill.length_cm = opt.length;
    fill.parting = hair::parse_parting_preset(opt.part);
    fill.flow = hair::parse_flow(opt.flow);
    fill.seed = opt.seed;
    hair::validate_fill_options(fill);

    const fs::path out = opt.out;
    if (lower_extension(out) != ".json")
        throw hair::InvalidInputException("--out: a style document is written as .json, got " +
                                          out.string());
    const hair::Head head = load_head_for(opt.head, nullptr, {});
    if (same_file(out, head.source_path()))
        throw hair::InvalidInputException("--out " + out.string() + " is the head file");
    if (!opt.part_along.empty())
        hair::with_error_context("--part-along " + opt.part_along + ": ", [&] {
            fill.parting_line =
                hair::parting_line_from_triangles(head, hair::read_index_list(opt.part_along));
        });
    hair::FileTransaction files;
    files.stage(out.string());

    hair::StyleDocument doc =
        hair::edit::new_document(head, opt.name.empty() ? out.stem().string() : opt.name);
    doc.seed = opt.seed;
    doc.defaults.new_wisp_length = opt.length;
    doc.head.path = hair::head_path_to_save(out, {}, head.source_path());
    const auto t0 = std::chrono::steady_clock::now();
    hair::with_error_context(head.source_path() + ": ", [&] {
        hair::fill_document(doc, head, fill, hair::FillMode::ReplaceAll);
    });
    const auto t1 = std::chrono::steady_clock::now();
    hair::validate_against_head(doc, head);
    const hair::FillReport report = hair::measure_fill(head, doc.scalp, doc.wisps);
    files.write(out.string(), [&](const std::string& path) { hair::save_style(doc, path); });
    files.commit();
    std::printf("hairgen: wrote %s: %zu wisps of %s cm on %s (%.1f%% of %s cm^2 of scalp; wisp "
                "areas %.2f to %.2f of their mean; filled in %.1f ms)\n",
                out.string().c_str(), doc.wisps.size(), format_number(opt.length).c_str(),
                head.source_path().c_str(),
                report.scalp_area > 0.0 ? 100.0 * report.covered_area / report.scalp_area : 0.0,
                format_number(head.scalp_area_cm2()).c_str(), report.min_area_ratio,
                report.max_area_ratio, std::chrono::duration<double, std::milli>(t1 - t0).count());
    return 0;
}

} // namespace hairgen
