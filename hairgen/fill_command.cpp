#include "fill_command.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>

#include "hair/base/errors.h"
#include "hair/base/file_transaction.h"
#include "hair/geometry/mesh.h"
#include "hair/head/scalp_refine.h"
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
    cmd->add_option("--refine-scalp", opt.refine_scalp,
                    "refine the head's scalp triangles first (each level splits them in 4) and "
                    "fill the refined head, written beside the style: auto (enough for 16 "
                    "triangles a wisp) or a level count 0 to 4");
    cmd->add_option("--head-out", opt.head_out,
                    "with --refine-scalp: the refined head (.obj, its scalp in the .scalp.txt "
                    "sidecar); default <stem of --out>_head.obj");
    cmd->add_option("--seed", opt.seed, "seed of the partition and of the style");
    cmd->add_option("--name", opt.name, "style name; default: the name of --out");
    cmd->add_option("--out", opt.out, "output style document (.json)")->required();
    return cmd;
}

namespace {

// With --refine-scalp (and at least one level to do), the refined copy of `loaded`, written as an
// OBJ with its scalp sidecar and loaded back from there (so that the style names a file that opens
// as it was filled); else none, and `loaded` is filled.
std::optional<hair::Head> refined_head(const FillCommandOptions& opt, const hair::Head& loaded,
                                       const fs::path& out)
{
    if (opt.refine_scalp.empty())
        return std::nullopt;
    int levels = 0;
    if (opt.refine_scalp == "auto")
        levels = hair::scalp_refine_levels_for(loaded.scalp_triangles().size(), opt.wisps);
    else if (opt.refine_scalp.size() == 1 && opt.refine_scalp[0] >= '0' &&
             opt.refine_scalp[0] <= '0' + hair::max_scalp_refine_levels)
        levels = opt.refine_scalp[0] - '0';
    else
        throw hair::InvalidInputException("--refine-scalp: auto or a level count 0 to " +
                                          std::to_string(hair::max_scalp_refine_levels) +
                                          ", got '" + opt.refine_scalp + "'");
    if (levels == 0)
        return std::nullopt;
    const fs::path head_out = opt.head_out.empty()
                                  ? out.parent_path() / (out.stem().string() + "_head.obj")
                                  : fs::path(opt.head_out);
    if (lower_extension(head_out) != ".obj")
        throw hair::InvalidInputException("--head-out: the refined head is written as .obj, got " +
                                          head_out.string());
    if (same_file(head_out, loaded.source_path()) || same_file(head_out, out))
        throw hair::InvalidInputException("--head-out " + head_out.string() +
                                          " is the head or the style file");
    const hair::RefinedScalp r =
        hair::refine_scalp(loaded.mesh(), loaded.scalp_triangles(), levels);
    fs::path sidecar = head_out;
    sidecar.replace_extension(".scalp.txt");
    hair::FileTransaction files;
    files.stage(head_out.string());
    files.stage(sidecar.string());
    files.write(head_out.string(),
                [&](const std::string& path) { hair::save_mesh_obj(r.mesh, path); });
    files.write(sidecar.string(), [&](const std::string& path) {
        std::ofstream f(path, std::ios::binary);
        f << "# The scalp of " << head_out.filename().string() << ": " << loaded.source_path()
          << "'s scalp refined " << levels << " time(s) by hairgen fill --refine-scalp\n";
        for (std::uint32_t t : r.scalp)
            f << t << '\n';
        if (!f.flush())
            throw hair::IOException(path + ": could not write the scalp list");
    });
    files.commit();
    hair::Head head = hair::Head::load(head_out.string(), loaded.units());
    if (head.mesh().triangle_count() != r.mesh.triangle_count() ||
        head.scalp_triangles() != r.scalp)
        throw hair::IOException(head_out.string() +
                                ": the refined head did not load back as written");
    std::printf("hairgen: wrote %s: the scalp refined %d time(s), %zu to %zu triangles\n",
                head_out.string().c_str(), levels, loaded.scalp_triangles().size(),
                head.scalp_triangles().size());
    return head;
}

} // namespace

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
    const hair::Head loaded = load_head_for(opt.head, nullptr, {});
    if (same_file(out, loaded.source_path()))
        throw hair::InvalidInputException("--out " + out.string() + " is the head file");
    const std::optional<hair::Head> refined = refined_head(opt, loaded, out);
    const hair::Head& head = refined ? *refined : loaded;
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
