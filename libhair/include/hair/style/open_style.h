#pragma once

// Opening a style file together with its head: the one rule the application, hairgen and the
// Python module follow (docs/style-format.md, "head"; docs/reliability.md, "a head that moved").
//
//  - The head is the one given instead of the style's own (a located head, `--head`), else the
//    file the style names, a relative path taken relative to the style file's folder, else (the
//    style names none) the caller's default head.
//  - A head the style names that is not there is a HeadNotFoundException naming the style file
//    and the path tried; a head whose SHA-256 differs from the recorded one is a
//    HeadChangedException unless accepted. Either way nothing is returned.
//  - The head is loaded in the style's units, and the style must fit it (validate_against_head);
//    the style's own scalp list, when it has one, replaces the head's.
//  - Any other error keeps its type and gets "<style> on head <head>: " in front of its message.

#include <filesystem>
#include <optional>
#include <string>

#include "hair/base/units.h"
#include "hair/head/head.h"
#include "hair/style/style_document.h"

namespace hair {

//! Where the head of a style file is: `head_path` as the style writes it (HeadReference::path),
//! a relative one taken relative to the folder of `style_path` (a style without a file, empty
//! `style_path`: relative to the working directory). Empty for an empty `head_path`.
std::filesystem::path resolve_head_path(const std::filesystem::path& style_path,
                                        const std::string& head_path);

//! The head path to write into a style saved as `style_path` whose head is the file `head_file`,
//! the inverse of resolve_head_path: `recorded` (the document's HeadReference::path) when it is
//! relative and still leads to that file from the style's folder; else the head's path relative
//! to the style's folder when the two share a folder below the file system's root (as a folder of
//! styles and heads does: it can then be moved or copied as a whole); else `recorded` when it is
//! an absolute path of that file; else `head_file`'s absolute path, lexically normalised.
//! `recorded` as it is for a head without a file (empty `head_file`).
std::string head_path_to_save(const std::filesystem::path& style_path, const std::string& recorded,
                              const std::string& head_file);

//! How a style is opened on its head.
struct StyleHeadOptions
{
    //! A head file to open the style on instead of the one it names (a head the user located,
    //! `--head`); empty: the style's own. Relative to the working directory.
    std::string head_path;
    //! The head of a style that names none (the built-in head, in the caller's data folder);
    //! empty: such a style is refused.
    std::string default_head_path;
    //! The head file's units when they are given apart from the style (`--units`). The style's
    //! must be the same (validate_against_head refuses others); none: the style's.
    std::optional<LengthUnit> units;
    //! A scalp file instead of the head's sidecar (Head::load); its triangles then replace the
    //! style's scalp list too.
    std::optional<std::string> scalp_path;
    //! Use a head whose SHA-256 differs from the one the style recorded, instead of throwing
    //! HeadChangedException: the document then refers to it (StyleOnHead::head_reference_changed).
    bool accept_changed_head{false};
};

//! A style and the head it is opened on, checked to fit each other.
struct StyleOnHead
{
    StyleDocument doc;
    Head head; //!< with the style's scalp when the style has its own
    //! The document's head reference was rewritten to the head used (a head given instead of the
    //! style's own, or a changed one accepted): path (absolute, lexically normalised) and
    //! SHA-256. The document then differs from its file, which a front end shows as an unsaved
    //! change; the wisps are as the file has them.
    bool head_reference_changed{false};
};

//! Loads the head of `doc` (read from `style_path`) as StyleHeadOptions say: which file (see the
//! top of this header), in the style's units (or `options.units`), with `options.scalp_path`.
//! Does not check that the style fits it, nor apply the style's scalp.
//! \throw HeadNotFoundException when the head the style names is not there (no
//! `options.head_path`); InvalidInputException when the style names no head and there is no
//! default; what Head::load throws, its type kept, with "<style> on head <head>: " in front.
Head load_style_head(const std::filesystem::path& style_path, const StyleDocument& doc,
                     const StyleHeadOptions& options = {});

//! Makes `head` carry the style's scalp: checks that `doc` fits `head` (validate_against_head),
//! then gives the head the style's own scalp list when it has one that differs.
//! \throw DocumentException as validate_against_head (without the files in front).
void fit_head_to_style(const StyleDocument& doc, Head& head);

//! Reads the style file `style_path` and opens it on its head (load_style_head), rewriting the
//! document's head reference for a head given instead or a changed head accepted, then checks that
//! they fit (fit_head_to_style). Thread-safe: touches nothing but its arguments.
//! A head given in `options.head_path` is checked against the recorded SHA-256 like the style's
//! own: a front end that takes a located head as it is sets `accept_changed_head` with it.
//! \throw IOException / DocumentException from load_style (naming the style file);
//! HeadNotFoundException as load_style_head; HeadChangedException when the head's SHA-256 differs
//! from the recorded one and `options.accept_changed_head` is not set; any other error of the
//! head or of the fit, its type kept, with "<style> on head <head>: " in front.
StyleOnHead open_style(const std::filesystem::path& style_path,
                       const StyleHeadOptions& options = {});

} // namespace hair
