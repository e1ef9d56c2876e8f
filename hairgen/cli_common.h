#pragma once
// What hairgen's subcommands share: the data folder, head options and loading, a style loaded on
// its head, error context, output checks.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "hair/base/errors.h"
#include "hair/base/text.h"
#include "hair/head/head.h"
#include "hair/io/hair_transform.h"
#include "hair/experiments/provenance.h"
#include "hair/style/style_document.h"

namespace hairgen {

//! Exit codes: 0 success, 2 usage error, 3 bad input, 1 anything unexpected.
constexpr int exit_usage = 2;
constexpr int exit_bad_input = 3;

//! The data folder: hair::data_folder() ($HAIR_STUDIO_DATA, else the build tree's or the
//! installation's share/hairstudio/data).
std::filesystem::path data_dir();
std::filesystem::path default_head_path();
std::filesystem::path default_style_path();

//! --head, --units, --scale, --scalp.
struct HeadOptions
{
    std::string path;
    std::string units; // empty = from the style, else cm
    double scale{1.0}; // cm per unit for "unitless"
    std::string scalp;
};

void add_head_options(CLI::App& cmd, HeadOptions& h, const char* head_help);

//! The head a style is generated on, as hair::load_style_head finds it (--head, else the style's
//! own head path relative to the style file, else the built-in default head), in --units, else the
//! style's. `doc` may be null (no style): --head, else the built-in head, in --units, else cm.
hair::Head load_head_for(const HeadOptions& opt, const hair::StyleDocument* doc,
                         const std::filesystem::path& style_path);

//! A style opened on its head by hair::open_style (--head, --units, --scalp as its
//! StyleHeadOptions): validated, the head's scalp set to the document's (--scalp replaces the
//! document's), as generation needs it.
struct StyleOnHead
{
    std::filesystem::path style_path;
    hair::StyleDocument doc;
    hair::Head head;
    std::string
        context; //!< "<style> on <head>", for messages (hair::with_error_context puts it before errors)
};
//! `style` empty = the smooth demo style.
StyleOnHead load_style_on_head(const HeadOptions& head_options, const std::string& style);

//! --memory-budget SIZE (hair::parse_byte_size) into `bytes`, which holds the default until given;
//! a bad SIZE is a usage error.
void add_memory_budget_option(CLI::App& cmd, std::uint64_t& bytes);

using hair::lower_extension;

//! One output of a command: its path, the option that names it in messages ("--out"), and its
//! kind: a summary (.json or .csv) or a hair file (.hair, .obj, .usda).
struct Output
{
    std::filesystem::path path;
    std::string option;
    bool summary{false};
};

//! Whether `a` and `b` are one file: the same path once `..` and symbolic links are resolved as
//! far as it exists (std::filesystem::weakly_canonical), or, for existing files, the same file
//! (hard links, std::filesystem::equivalent).
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

//! Every output of a command is checked before any work: a known extension; never one of the
//! inputs; never the same file as another of its outputs, nor as the provenance sidecar another
//! one gets (`<output>.provenance.json`, for .hair and .csv outputs), nor a sidecar that would
//! overwrite an input. \throw hair::InvalidInputException naming the options (or the input).
void check_outputs(const std::vector<Output>& outputs,
                   const std::vector<std::filesystem::path>& inputs);

//! check_outputs for a command with one output (and its sidecar).
void check_output(const std::filesystem::path& out, const char* what,
                  const std::vector<std::filesystem::path>& inputs, bool summary);

using hair::format_number;

//! The transform of a --hair-transform option: empty, or scale qw qx qy qz tx ty tz (identity for
//! empty; hair::check_similarity checks it where it is applied).
hair::SimilarityTransform similarity_transform(const std::vector<double>& values);

//! The format name of an output path: its lower-case extension without the dot ("obj", "csv").
std::string output_format(const std::filesystem::path& out);

//! hairgen itself, for provenance records: name, project version, git commit (build_info.h).
hair::ProgramInfo program_info();

//! The head options that load `loaded`'s head again, explicitly: --head H --units U [--scale S]
//! [--scalp F] (the canonical form provenance records give).
std::vector<std::string> canonical_head_arguments(const StyleOnHead& loaded,
                                                  const HeadOptions& options);

//! A provenance record with what every output of `loaded` shares filled in: the program, the
//! style and head files (paths as given or resolved, lexically normalised, and their SHA-256), the
//! head's units, the --scalp file, the style's seed. The caller sets the command, the output, the
//! seed override and the parameters.
hair::Provenance base_provenance(const StyleOnHead& loaded, const HeadOptions& options);

} // namespace hairgen
