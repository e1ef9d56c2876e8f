#pragma once
// One run of a parameter sweep, measured: the fixed set of figures `hairgen sweep` writes as one
// CSV row per run (the columns are listed in docs/experiments.md), computed with the statistics
// of hair_statistics.h, and the run itself (the style with the run's settings, generated with the
// run's seed, then measured).

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "hair/analysis/hair_statistics.h"
#include "hair/generation/hair_strands.h"
#include "hair/head/head.h"
#include "hair/experiments/parameter_sweep.h"
#include "hair/style/style_document.h"

namespace hair {

//! The figures of one varied wisp in a row.
struct SweepWispFigures
{
    std::uint32_t wisp_id{0};
    std::uint64_t strand_count{0};
    double requested_density{0.0};      //!< strands per cm^2, as the run set it
    double achieved_density{0.0};       //!< strand_count / area_cm2
    double key_length{0.0};             //!< cm
    double length_mean{statistics_nan}; //!< cm
    double length_sd{statistics_nan};   //!< cm
    GoodnessOfFit length_fit;           //!< member lengths against the requested truncated Gaussian
    LinearFit offset_growth_fit;        //!< slope: fitted offset growth per control point, cm
};

//! The figures of one run.
struct SweepRow
{
    std::uint64_t run{0};
    std::uint64_t seed{0};
    std::vector<ParameterSetting> settings; //!< the run's value of each range, in range order
    std::uint64_t strand_count{0};
    std::uint64_t point_count{0};
    double requested_density{0.0}; //!< of the style: area-weighted over its wisps
    double achieved_density{0.0};
    double length_mean{statistics_nan};          //!< cm
    double length_sd{statistics_nan};            //!< cm
    double relative_length_mean{statistics_nan}; //!< L / K pooled over wisps
    double relative_length_sd{statistics_nan};
    GoodnessOfFit relative_length_fit;
    LinearFit offset_growth_fit;         //!< cm per control point, cm
    std::vector<SweepWispFigures> wisps; //!< varied_wisps of the settings' targets, in order
};

//! The row of `run` from the statistics of its strands.
//! \throw InvalidInputException naming a varied wisp the statistics do not have.
SweepRow sweep_row(const SweepRun& run, const StyleStatistics& stats);

//! Generates and measures one run: apply_settings(doc, run.settings), generate_style with run.seed
//! (GenerationOptions::override_seed) and `threads` (the strands go to `strands`, e.g. to be
//! written), style_statistics with `options` (its seed set to run.seed), sweep_row. The same row
//! for any thread count.
//! \throw InvalidInputException as apply_settings, generate_style and style_statistics.
SweepRow measure_sweep_run(const StyleDocument& doc, const Head& head, const SweepRun& run,
                           StatisticsOptions options, int threads, HairStrands& strands);

//! The column names of the rows of a sweep with these range targets: run, seed, one column per
//! range named to_string(target) ("100.density"), the style's figures, then per varied wisp W its
//! figures prefixed `wispW_`. docs/experiments.md defines each.
std::vector<std::string> sweep_row_columns(const std::vector<ParameterTarget>& targets);

//! One cell of a sweep row: an integer column (run, seed, counts, degrees of freedom) or a figure
//! (NaN where it does not exist).
using SweepValue = std::variant<std::uint64_t, double>;

//! The row's values in sweep_row_columns' order: the one definition of the schema, which
//! sweep_csv_line writes and the Python module turns into a dict.
std::vector<SweepValue> sweep_row_values(const SweepRow& row);

//! The CSV header line of sweep_row_columns, with its newline.
std::string sweep_csv_header(const std::vector<ParameterTarget>& targets);

//! The row as one CSV line with its newline, in sweep_row_columns' order: integers in decimal,
//! doubles in shortest round-trip form, NaN (a figure that does not exist) as an empty field.
std::string sweep_csv_line(const SweepRow& row);

} // namespace hair
