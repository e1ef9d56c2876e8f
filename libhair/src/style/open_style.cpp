#include "hair/style/open_style.h"

#include <system_error>
#include <utility>

#include "hair/base/errors.h"
#include "hair/style/style_json.h"

namespace fs = std::filesystem;

namespace hair {

namespace {

bool same_file(const fs::path& a, const fs::path& b)
{
    std::error_code ec;
    const bool same = fs::equivalent(a, b, ec);
    return !ec && same;
}

std::string absolute_path(const fs::path& path)
{
    std::error_code ec;
    const fs::path absolute = fs::absolute(path, ec);
    return (ec ? path : absolute).lexically_normal().string();
}

// `head_file` relative to the folder of `style_path` when the two share a folder below the
// file system's root (a folder of styles and heads that can move together), and the relative path
// leads to the same file; else empty.
std::string relative_head_path(const fs::path& style_path, const std::string& head_file)
{
    if (style_path.empty())
        return {};
    const fs::path head = absolute_path(head_file);
    const fs::path folder = fs::path(absolute_path(style_path)).parent_path();
    if (head.root_path() != folder.root_path())
        return {};
    std::size_t root_parts = 0, shared = 0;
    const fs::path root = head.root_path();
    for (auto it = root.begin(); it != root.end(); ++it)
        ++root_parts;
    for (auto h = head.begin(), f = folder.begin();
         h != head.end() && f != folder.end() && *h == *f; ++h, ++f)
        ++shared;
    if (shared <= root_parts)
        return {}; // only the root in common: the absolute path says more
    const fs::path relative = head.lexically_relative(folder);
    if (relative.empty() || !same_file(folder / relative, head))
        return {};
    return relative.generic_string();
}

// The style in messages: its file, or parse_style's name for a style without one.
std::string style_label(const fs::path& style_path)
{
    return style_path.empty() ? std::string("<memory>") : style_path.string();
}

// The file the head is loaded from (StyleHeadOptions::head_path, the style's, the default).
fs::path head_file_of(const fs::path& style_path, const StyleDocument& doc,
                      const StyleHeadOptions& options)
{
    if (!options.head_path.empty())
        return fs::path(options.head_path).lexically_normal();
    if (!doc.head.path.empty())
    {
        const fs::path file = resolve_head_path(style_path, doc.head.path);
        std::error_code ec;
        // A symlink loop is there but unreadable: load_mesh names it as a loop.
        if (!fs::exists(file, ec) && ec != std::errc::too_many_symbolic_link_levels)
            throw HeadNotFoundException(style_label(style_path) + ": its head " + file.string() +
                                            " was not found (moved, renamed or deleted?)",
                                        file.string());
        return file;
    }
    if (options.default_head_path.empty())
        throw InvalidInputException(style_label(style_path) + ": names no head; give one");
    return fs::path(options.default_head_path).lexically_normal();
}

} // namespace

fs::path resolve_head_path(const fs::path& style_path, const std::string& head_path)
{
    if (head_path.empty())
        return {};
    const fs::path head = head_path;
    return (head.is_relative() ? style_path.parent_path() / head : head).lexically_normal();
}

std::string head_path_to_save(const fs::path& style_path, const std::string& recorded,
                              const std::string& head_file)
{
    if (head_file.empty())
        return recorded;
    const fs::path recorded_path = recorded;
    if (!recorded.empty() && recorded_path.is_relative() &&
        same_file(resolve_head_path(style_path, recorded), head_file))
        return recorded;
    if (const std::string relative = relative_head_path(style_path, head_file); !relative.empty())
        return relative;
    if (!recorded.empty() && same_file(resolve_head_path(style_path, recorded), head_file))
        return recorded;
    return absolute_path(head_file);
}

Head load_style_head(const fs::path& style_path, const StyleDocument& doc,
                     const StyleHeadOptions& options)
{
    const fs::path file = head_file_of(style_path, doc, options);
    return with_error_context(style_label(style_path) + " on head " + file.string() + ": ", [&] {
        return Head::load(file.string(), options.units ? *options.units : doc.units,
                          options.scalp_path);
    });
}

void fit_head_to_style(const StyleDocument& doc, Head& head)
{
    validate_against_head(doc, head);
    if (!doc.scalp.empty() && doc.scalp != head.scalp_triangles())
        head.set_scalp(doc.scalp);
}

StyleOnHead open_style(const fs::path& style_path, const StyleHeadOptions& options)
{
    StyleDocument doc = load_style(style_path.string());
    Head head = load_style_head(style_path, doc, options);
    const std::string context = style_path.string() + " on head " + head.source_path() + ": ";

    const bool hash_differs = !doc.head.sha256.empty() && !head.content_hash().empty() &&
                              doc.head.sha256 != head.content_hash();
    if (hash_differs && !options.accept_changed_head)
        throw HeadChangedException(style_path.string() + ": its head " + head.source_path() +
                                       " has changed since the style was made (its SHA-256 is " +
                                       head.content_hash() + ", the style recorded " +
                                       doc.head.sha256 + ")",
                                   head.source_path());
    bool rewritten = false;
    if (!options.head_path.empty() || hash_differs)
    {
        // The document now refers to the head in use; the wisps stay as they are.
        const std::string path = absolute_path(head.source_path());
        rewritten = path != doc.head.path || doc.head.sha256 != head.content_hash();
        doc.head.path = path;
        doc.head.sha256 = head.content_hash();
    }
    // A scalp file given for the head is the scalp the style grows on.
    if (options.scalp_path)
        doc.scalp = head.scalp_triangles();
    with_error_context(context, [&] { fit_head_to_style(doc, head); });
    return StyleOnHead{std::move(doc), std::move(head), rewritten};
}

} // namespace hair
