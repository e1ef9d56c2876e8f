#include "hair/experiments/sweep_row.h"

#include <algorithm>
#include <cmath>

#include "hair/base/errors.h"
#include "hair/base/text.h"
#include "hair/generation/wisp_generator.h"

namespace hair {

namespace {

constexpr const char* style_columns[] = {
    "strand_count",
    "point_count",
    "requested_density",
    "achieved_density",
    "length_mean_cm",
    "length_sd_cm",
    "relative_length_mean",
    "relative_length_sd",
    "relative_length_chi_square",
    "relative_length_df",
    "relative_length_p",
    "offset_growth_slope_cm_per_control_point",
    "offset_growth_intercept_cm",
};

constexpr const char* wisp_columns[] = {
    "strand_count",
    "requested_density",
    "achieved_density",
    "key_length_cm",
    "length_mean_cm",
    "length_sd_cm",
    "length_chi_square",
    "length_df",
    "length_p",
    "offset_growth_slope_cm_per_control_point",
    "offset_growth_intercept_cm",
};

// A chi-square statistic without a test (fewer than two groups) is not a figure either.
double chi_square_of(const GoodnessOfFit& fit)
{
    return fit.degrees_of_freedom > 0 ? fit.chi_square : statistics_nan;
}

std::vector<ParameterTarget> targets_of(const std::vector<ParameterSetting>& settings)
{
    std::vector<ParameterTarget> targets;
    for (const ParameterSetting& s : settings)
        targets.push_back(s.target);
    return targets;
}

} // namespace

SweepRow sweep_row(const SweepRun& run, const StyleStatistics& stats)
{
    SweepRow row;
    row.run = run.index;
    row.seed = run.seed;
    row.settings = run.settings;
    row.strand_count = stats.density.strand_count;
    row.point_count = stats.point_count;
    row.requested_density = stats.density.requested_density;
    row.achieved_density = stats.density.achieved_density;
    row.length_mean = stats.length.mean;
    row.length_sd = stats.length.sd;
    row.relative_length_mean = stats.relative_length.mean;
    row.relative_length_sd = stats.relative_length.sd;
    row.relative_length_fit = stats.relative_length_fit;
    row.offset_growth_fit = stats.offset_growth_fit;
    for (const std::uint32_t id : varied_wisps(targets_of(run.settings)))
    {
        const auto it = std::find_if(stats.wisps.begin(), stats.wisps.end(),
                                     [id](const WispStatistics& w) { return w.wisp_id == id; });
        if (it == stats.wisps.end())
            throw InvalidInputException("sweep run " + std::to_string(run.index) +
                                        ": the statistics have no wisp with id " +
                                        std::to_string(id));
        SweepWispFigures w;
        w.wisp_id = id;
        w.strand_count = it->density.strand_count;
        w.requested_density = it->density.requested_density;
        w.achieved_density = it->density.achieved_density;
        w.key_length = it->key_length;
        w.length_mean = it->length.mean;
        w.length_sd = it->length.sd;
        w.length_fit = it->length_fit;
        w.offset_growth_fit = it->offset_growth_fit;
        row.wisps.push_back(w);
    }
    return row;
}

SweepRow measure_sweep_run(const StyleDocument& doc, const Head& head, const SweepRun& run,
                           StatisticsOptions options, int threads, HairStrands& strands)
{
    const StyleDocument varied = apply_settings(doc, run.settings);
    GenerationOptions generation;
    generation.threads = threads;
    generation.override_seed = true;
    generation.seed = run.seed;
    generate_style(varied, head, strands, generation);
    options.seed = run.seed;
    return sweep_row(run, style_statistics(varied, head, strands, options));
}

std::vector<std::string> sweep_row_columns(const std::vector<ParameterTarget>& targets)
{
    std::vector<std::string> columns = {"run", "seed"};
    for (const ParameterTarget& t : targets)
        columns.push_back(to_string(t));
    for (const char* c : style_columns)
        columns.emplace_back(c);
    for (const std::uint32_t id : varied_wisps(targets))
        for (const char* c : wisp_columns)
            columns.push_back("wisp" + std::to_string(id) + "_" + c);
    return columns;
}

std::string sweep_csv_header(const std::vector<ParameterTarget>& targets)
{
    std::string line;
    for (const std::string& c : sweep_row_columns(targets))
        line += (line.empty() ? "" : ",") + c;
    return line + "\n";
}

std::vector<SweepValue> sweep_row_values(const SweepRow& row)
{
    const auto count = [](auto n) { return SweepValue(static_cast<std::uint64_t>(n)); };
    std::vector<SweepValue> v = {count(row.run), count(row.seed)};
    for (const ParameterSetting& s : row.settings)
        v.emplace_back(s.value);
    v.insert(v.end(),
             {count(row.strand_count), count(row.point_count), row.requested_density,
              row.achieved_density, row.length_mean, row.length_sd, row.relative_length_mean,
              row.relative_length_sd, chi_square_of(row.relative_length_fit),
              count(row.relative_length_fit.degrees_of_freedom), row.relative_length_fit.p_value,
              row.offset_growth_fit.slope, row.offset_growth_fit.intercept});
    for (const SweepWispFigures& w : row.wisps)
        v.insert(v.end(), {count(w.strand_count), w.requested_density, w.achieved_density,
                           w.key_length, w.length_mean, w.length_sd, chi_square_of(w.length_fit),
                           count(w.length_fit.degrees_of_freedom), w.length_fit.p_value,
                           w.offset_growth_fit.slope, w.offset_growth_fit.intercept});
    return v;
}

std::string sweep_csv_line(const SweepRow& row)
{
    std::string line;
    for (const SweepValue& value : sweep_row_values(row))
    {
        if (!line.empty())
            line += ',';
        if (const auto* n = std::get_if<std::uint64_t>(&value))
            line += std::to_string(*n);
        else
            line += format_csv_number(std::get<double>(value));
    }
    return line + "\n";
}

} // namespace hair
