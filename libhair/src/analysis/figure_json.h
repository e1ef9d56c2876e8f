#pragma once
// Internal to libhair's .cpp files: the JSON of figures shared by the statistics and comparison
// writers (statistics_export.cpp, comparison_export.cpp), so that both write them alike.

#include <cmath>

#include <nlohmann/json.hpp>

#include "hair/analysis/hair_statistics.h"

namespace hair::detail {

//! NaN (a figure that does not exist) is null; nlohmann writes doubles so that they round-trip.
inline nlohmann::ordered_json figure_json(double v)
{
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

//! {"count", "mean", "sd", "min", "max"}, NaN as null.
inline nlohmann::ordered_json sample_statistics_json(const SampleStatistics& s)
{
    return {{"count", s.count},
            {"mean", figure_json(s.mean)},
            {"sd", figure_json(s.sd)},
            {"min", figure_json(s.min)},
            {"max", figure_json(s.max)}};
}

} // namespace hair::detail
