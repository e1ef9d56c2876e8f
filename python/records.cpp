// The provenance records the module writes with its files, the same records (byte for byte)
// that hairgen writes with the same files, so that `hairgen reproduce` re-creates them.

#include "bindings.h"

#include <filesystem>

#include "hair/base/build_info.h"
#include "hair/base/errors.h"
#include "hair/base/text.h"

namespace hairpy {

namespace fs = std::filesystem;

namespace {

std::string format_of(const fs::path& out)
{
    const std::string ext = hair::lower_extension(out);
    return ext.empty() ? ext : ext.substr(1);
}

// --head H --units U [--scale C], as hairgen's canonical_head_arguments (never --scalp here).
void head_arguments(std::vector<std::string>& command, const hair::Provenance& base)
{
    command.insert(command.end(), {"--head", base.head.path, "--units", base.units.name});
    if (base.units.name == "unitless")
        command.insert(command.end(), {"--scale", hair::format_number(base.units.cm_per_unit)});
}

} // namespace

std::string style_record_problem(const Style& style)
{
    if (style.source_path.empty())
        return "style: a record names the style file, and this style was not loaded from one";
    if (!style.is_file_document())
        return "style: a record names the style file " + style.source_path +
               ", and this style has been edited since it was loaded from it (save it, load it "
               "again)";
    return {};
}

std::string head_record_problem(const hair::Head& head)
{
    if (head.source_path().empty())
        return "head: a record names the head file, and this head was not loaded from one";
    bool own_scalp = false;
    switch (head.scalp_source())
    {
    case hair::ScalpSource::SidecarTriangles:
    case hair::ScalpSource::DefaultRule:
        own_scalp = true;
        break;
    case hair::ScalpSource::VertexList:
    {
        // What Head::load finds beside the file without a scalp file: the vertex list only
        // when there are no sidecar triangles.
        const fs::path p(head.source_path());
        const std::string stem = (p.parent_path() / p.stem()).string();
        std::error_code ec;
        own_scalp =
            !fs::exists(stem + ".scalp.txt", ec) && fs::exists(stem + "_scalp_vertices.txt", ec);
        break;
    }
    case hair::ScalpSource::Explicit:
        own_scalp = false;
        break;
    }
    if (!own_scalp)
        return "head: its scalp was given (a scalp file or triangles), not the head file's own; a "
               "record of hairgen --scalp cannot be made here";
    return {};
}

GenerationRecord generation_record(const Style& style, const hair::Head& head,
                                   std::optional<std::uint64_t> seed, double fraction, int threads)
{
    GenerationRecord r;
    r.missing = style_record_problem(style);
    if (r.missing.empty())
        r.missing = head_record_problem(head);
    if (!r.missing.empty())
        return r;
    hair::Provenance p;
    p.program = hair::ProgramInfo{"hairgen", hair::build_version(), hair::build_git_commit()};
    p.style = {fs::path(style.source_path).lexically_normal().string(), style.loaded_sha256};
    p.head = {fs::path(head.source_path()).lexically_normal().string(), head.content_hash()};
    p.units = head.units();
    p.style_seed = style.doc.seed;
    p.seed_override = seed;
    p.preview = fraction;
    p.threads = threads;
    r.base = std::move(p);
    return r;
}

hair::Provenance generate_output_record(const hair::Provenance& base, hair::OutputKind kind,
                                        const fs::path& out, const hair::HairExportOptions& layout)
{
    hair::Provenance p = base;
    p.output = kind;
    p.output_format = format_of(out);
    p.command = {"generate", "--style", p.style.path};
    head_arguments(p.command, p);
    const std::string path = out.lexically_normal().string();
    if (kind == hair::OutputKind::Hair)
        p.command.insert(p.command.end(), {"--out", path});
    if (p.seed_override)
        p.command.insert(p.command.end(), {"--seed", std::to_string(*p.seed_override)});
    p.command.insert(p.command.end(), {"--threads", std::to_string(p.threads), "--preview",
                                       hair::format_number(p.preview)});
    // As hairgen generate: the layout option of the format written.
    if (p.output_format == "obj")
        p.command.insert(p.command.end(), {"--obj-lines", hair::to_string(layout.obj_lines)});
    if (p.output_format == "usda")
        p.command.insert(p.command.end(),
                         {"--usd-wisp-groups", hair::to_string(layout.usd_wisp_groups)});
    hair::record_export_options(p, layout);
    if (kind == hair::OutputKind::Summary)
        p.command.insert(p.command.end(), {"--stats", path});
    if (kind == hair::OutputKind::Keys)
        p.command.insert(p.command.end(), {"--keys", path});
    hair::validate_provenance(p);
    return p;
}

hair::Provenance stats_output_record(const hair::Provenance& base,
                                     const hair::StatisticsSettings& settings, const fs::path& out)
{
    hair::Provenance p = hair::statistics_provenance(
        base.program, base.style, base.head, base.units, base.scalp, base.style_seed,
        base.seed_override, settings, base.threads, out.string());
    // Statistics of a preview (generate's fraction): reproduce generates that fraction again.
    p.preview = base.preview;
    return p;
}

bool want_record(const std::optional<bool>& provenance, const std::string& missing,
                 const std::string& what)
{
    if (provenance && !*provenance)
        return false;
    if (missing.empty())
        return true;
    if (provenance)
        throw hair::InvalidInputException(
            what + ": provenance=True, but no record can be made: " + missing);
    return false;
}

} // namespace hairpy
