#pragma once
// A fitted style as a file: the style document as style_json.h writes it, with the fit's record
// (what was fitted, how, and what came of it) in the top-level extension key "x-fit". A style
// file's "x-" keys are read and ignored (docs/style-format.md), so Hair Studio and `hairgen
// generate` open it as any style; saving it again from the application drops the record. And the
// table of figures of fits with several K, one row per fit, as CSV.

#include <optional>
#include <string>
#include <vector>

#include "hair/analysis/compared_source.h"
#include "hair/analysis/hair_compare.h"
#include "hair/experiments/provenance.h"
#include "hair/fit/style_fit.h"
#include "hair/style/style_document.h"

namespace hair {

//! Where a fit came from: enough to run it again.
struct FitRecord
{
    static constexpr const char* format_name = "hair-studio-fit";
    static constexpr int format_version = 1;

    ProgramInfo program;
    //! The command in canonical form (every option in effect, in a fixed order), for people.
    std::vector<std::string> command;
    //! The reference hair: kind "hair", its path as given, SHA-256, format, the file unit when
    //! one was given, the transform that aligned it with the head.
    ComparedSource reference;
    InputFile head;   //!< path as given or resolved, SHA-256 (empty for a head without a file)
    LengthUnit units; //!< the head's
    FitOptions options;
};

//! The "x-fit" value: {"format": "hair-studio-fit", "version": 1, "program", "command",
//! "reference", "head": {"path", "sha256", "units"}, "parameters": every FitOptions field but the
//! name, "result": the report's totals (strands used, left out by reason, off the scalp, largest
//! root distance, energy, key strand RMS) without the per-strand lists}, 2-space indented, no
//! newline at the end.
std::string fit_record_json(const FitRecord& record, const FitReport& report);

//! serialize_style(doc) with "x-fit" (fit_record_json) added as its last top-level key; the
//! same 2-space layout, ending in a newline. parse_style reads it back to `doc`.
std::string serialize_fitted_style(const StyleDocument& doc, const FitRecord& record,
                                   const FitReport& report);

//! Writes serialize_fitted_style atomically. \throw IOException naming the file.
void save_fitted_style(const StyleDocument& doc, const FitRecord& record, const FitReport& report,
                       const std::string& path);

//! One fit of a table: its K and report, the style file written, and the comparison of the style's
//! regenerated hair (A) with the reference (B), when one was made.
struct FitTableRow
{
    std::string style;
    FitOptions options;
    FitReport report;
    std::optional<HairComparison> comparison;
};

//! One header line, then a line per row: wisps, style, seed, reference_strands, used_strands,
//! fitted_strands, short_strands, zero_length_strands, off_scalp_strands, snapped_strands,
//! unreached_strands, max_root_distance_cm, energy_cm2, control_points_mean, key_rms_mean_cm,
//! key_rms_max_cm, keys_over_tolerance, density_mean, density_min, density_max,
//! densities_clamped, length_sd_mean, max_offset_mean_cm, offset_growth_mean_cm,
//! lateral_rms_mean_cm, connecting_triangles, and of the comparison (empty cells without one)
//! distance_mean_cm, distance_median_cm, distance_p95_cm, hausdorff_cm, length_ks,
//! length_wasserstein_cm, coverage_jaccard (HairComparison's symmetric distances, Hausdorff
//! distance, absolute length distributions and root coverage), then for each of
//! default_point_match_thresholds() point_precision_<d>mm_<theta>deg, point_recall_... and
//! point_f1_... (point_precision_2mm_20deg, ...; empty where the comparison did not measure that
//! threshold). Means are over wisps. A style
//! path with a comma, quote or line break is quoted (RFC 4180).
std::string fit_table_csv(const std::vector<FitTableRow>& rows);

} // namespace hair
