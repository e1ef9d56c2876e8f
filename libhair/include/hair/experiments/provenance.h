#pragma once
// Provenance records: what produced an output file, with enough detail to produce it again bit
// for bit: the program and its build, the command, the input files and their SHA-256, the seeds,
// every parameter that changes the output, the thread count. Every output of hairgen carries one
// (in the file where the format has room, else in a sidecar `<file>.provenance.json`:
// provenance_embedding.h), and
// `hairgen reproduce` re-runs what a record describes. docs/experiments.md lists the fields.
//
// A record holds nothing that changes from one run of the same command to the next on the same
// build (no time, no host name, no absolute path that was not given), so the outputs stay
// byte-for-byte reproducible.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hair/analysis/compared_source.h"
#include "hair/analysis/point_match_options.h"
#include "hair/experiments/parameter_sweep.h"
#include "hair/base/units.h"
#include "hair/io/hair_export_options.h"

namespace hair {

//! The program that wrote an output.
struct ProgramInfo
{
    std::string name;       //!< e.g. "hairgen"
    std::string version;    //!< the project version, e.g. "0.1.0" (build_info.h)
    std::string git_commit; //!< `git describe --always --dirty` at build time, or "unknown"

    bool operator==(const ProgramInfo&) const = default;
};

//! An input file: its path as the command was given it (or as resolved from the style, e.g. the
//! style's head; relative paths are relative to the working directory of the command) and the
//! SHA-256 of its bytes.
struct InputFile
{
    std::string path;
    std::string sha256; //!< 64 lowercase hex digits

    bool operator==(const InputFile&) const = default;
};

//! What a record's output is.
enum class OutputKind
{
    Hair,       //!< the generated strands (formats "hair", "obj", "usda")
    Keys,       //!< the key strands (generate --keys; same formats)
    Summary,    //!< the per-wisp summary (generate --stats; "json", "csv")
    Statistics, //!< hairgen stats ("json", "csv")
    SweepRow,   //!< one run's row of a sweep ("csv")
    Compare,    //!< hairgen compare ("json", "csv")
};

//! "hair", "keys", "summary", "statistics", "sweep_row", "compare".
const char* to_string(OutputKind kind);

//! The statistics options that change a statistics output or a sweep row.
struct StatisticsSettings
{
    int bins{20};
    double min_expected{5.0};
    double off_scalp_tolerance_cm{0.01};

    bool operator==(const StatisticsSettings&) const = default;
};

//! The run of a sweep an output belongs to.
struct SweepRunSettings
{
    std::uint64_t run{0};                   //!< its index
    std::uint64_t runs{1};                  //!< the sweep's run count
    std::vector<ParameterSetting> settings; //!< applied to the style in this order

    bool operator==(const SweepRunSettings&) const = default;
};

//! What a compare output compared, and how (hairgen compare's options).
struct CompareSettings
{
    //! Set A and the reference B: a hair file (kind "hair": path, SHA-256, format, the file unit
    //! when one was given, the transform) or a style generated on the record's head (kind
    //! "style": path, SHA-256, format "style", seed, preview, the transform).
    ComparedSource a;
    ComparedSource b;
    int samples{16};                     //!< CompareOptions::samples
    double off_scalp_tolerance_cm{0.01}; //!< CompareOptions::off_scalp_tolerance_cm
    //! CompareOptions::point_match: none when the point match was left out, and in records
    //! written before it existed (JSON: no "point_match" key).
    std::optional<PointMatchOptions> point_match;

    bool operator==(const CompareSettings&) const = default;
};

//! A provenance record. JSON layout (`"format":"hair-studio-provenance","version":2`) in
//! docs/experiments.md.
struct Provenance
{
    static constexpr const char* format_name = "hair-studio-provenance";
    //! Version 2: sweep settings of length parameters in cm (style format version 3). A version 1
    //! record is read as it is on a cm head, where the numbers mean the same, and refused on
    //! another head when it sets a length (its numbers were that head's units).
    static constexpr int format_version = 2;

    ProgramInfo program;
    //! The command in canonical form: the subcommand, then every option that was in effect with its
    //! value, in a fixed order (so the same run always gives the same list), e.g. {"generate",
    //! "--style", "s.json", "--head", "h.obj", "--units", "cm", "--out", "s.obj", "--threads", "0",
    //! "--preview", "1"}. For people; reproduce works from the fields below.
    std::vector<std::string> command;
    OutputKind output{OutputKind::Hair};
    std::string output_format; //!< "hair", "obj", "usda" (hair, keys); "json", "csv"

    InputFile style; //!< empty (JSON null) for a compare output
    InputFile head;
    LengthUnit units;               //!< the head's, as it was loaded
    std::optional<InputFile> scalp; //!< a --scalp file, when one replaced the style's scalp

    std::uint64_t style_seed{0};                //!< the style document's seed (0 for compare)
    std::optional<std::uint64_t> seed_override; //!< --seed (a sweep run's seed)

    double preview{1.0}; //!< GenerationOptions::strand_fraction (1 for compare)
    std::optional<StatisticsSettings> statistics; //!< for Statistics and SweepRow outputs
    std::optional<SweepRunSettings> sweep;        //!< for the outputs of a sweep run
    //! For compare outputs, and only for them: both sets and the comparison options. The
    //! record's style is then empty, its seeds and preview unused (JSON null): each set has its
    //! own.
    std::optional<CompareSettings> compare;
    //! The layout of an OBJ hair or keys output (JSON `parameters.export.obj_lines`), and only of
    //! one. None in records written before the option existed: those files are polylines.
    std::optional<ObjLines> obj_lines;
    //! The wisp grouping of a USDA hair or keys output (`parameters.export.usd_wisp_groups`), and
    //! only of one. None in records written before the option existed: one prim per wisp.
    std::optional<UsdWispGroups> usd_wisp_groups;
    int threads{0}; //!< as requested (0 = all); never changes the output

    //! The seed the strands were generated with.
    std::uint64_t seed() const { return seed_override.value_or(style_seed); }

    bool operator==(const Provenance&) const = default;
};

//! The record `hairgen stats` writes with the statistics of `style` (its path as given, or as
//! resolved, lexically normalised, and SHA-256) generated on `head` (the same) in `units`, with
//! `scalp` (--scalp, if given), the document's `style_seed` or the `seed` override, the
//! statistics `settings` and `threads`, at `out` (the format from its extension, .json or .csv):
//! its canonical command `stats --style S --head H --units U [--scale C] [--scalp F] --out OUT
//! --bins B [--seed N] --threads T`. hairgen, the app's CSV export and the Python module make
//! their records with it, so that they are the same bytes.
//! \throw InvalidInputException as validate_provenance (e.g. another extension).
Provenance statistics_provenance(const ProgramInfo& program, const InputFile& style,
                                 const InputFile& head, const LengthUnit& units,
                                 const std::optional<InputFile>& scalp, std::uint64_t style_seed,
                                 std::optional<std::uint64_t> seed,
                                 const StatisticsSettings& settings, int threads,
                                 const std::string& out);

//! Sets the layout field of the record's output format (obj_lines for "obj", usd_wisp_groups for
//! "usda", of a hair or keys output) from `options`, and clears the other; nothing for others.
void record_export_options(Provenance& record, const HairExportOptions& options);

//! The layouts a record's hair or keys output was written with: its fields, and where one is
//! absent (a record written before the options existed) the only layout of that time
//! (ObjLines::Polylines, UsdWispGroups::Prims).
HairExportOptions recorded_export_options(const Provenance& record);

//! The output formats a kind allows ("hair", "obj", "usda" / "json", "csv" / "csv" for sweep
//! rows / "json", "csv" for compare).
bool output_format_allowed(OutputKind kind, const std::string& format);

//! Checks what parse_provenance checks (formats of the kind, hashes of 64 hex digits, statistics
//! present exactly for Statistics and SweepRow outputs, sweep present for SweepRow, compare
//! present exactly for Compare outputs (with no style, seed override, preview < 1, statistics or
//! sweep; each set a "hair" or "style" set with its fields, samples and tolerance in range),
//! obj_lines only for an OBJ and usd_wisp_groups only for a USDA hair or keys output,
//! preview in (0, 1], bins in range, threads >= 0, a non-empty command).
//! \throw InvalidInputException naming the field.
void validate_provenance(const Provenance& record);

//! The record as JSON, 2-space indented, ending in a newline (a sidecar file's bytes).
//! \throw InvalidInputException as validate_provenance.
std::string serialize_provenance(const Provenance& record);
//! The same JSON on one line, no newline (embedded in OBJ comments and USDA metadata).
std::string provenance_json_line(const Provenance& record);

//! Parses and validates a record. `source` names it in messages.
//! \throw DocumentException naming the JSON path of the first problem
//! (`r.json: inputs.head.sha256: must be 64 lowercase hex digits (a SHA-256), got ...`).
Provenance parse_provenance(const std::string& json_text, const std::string& source = "<memory>");

//! Checks that the file at `path` is the recorded one: its SHA-256 equals `recorded.sha256`.
//! \throw InvalidInputException naming `what` ("style", "head", "scalp"), the file and both hashes
//! when they differ; IOException when the file cannot be read.
void check_input_file(const InputFile& recorded, const std::string& path, const std::string& what);

} // namespace hair
