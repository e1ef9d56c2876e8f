#pragma once
// Internal to libhair's .cpp files: the JSON of figures shared by the statistics and comparison
// writers (statistics_export.cpp, comparison_export.cpp), so that both write them alike.

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "hair/analysis/hair_statistics.h"
#include "hair/base/errors.h"
#include "hair/base/text.h"
#include "hair/base/units.h"

namespace hair::detail {

//! NaN (a figure that does not exist) is null; nlohmann writes doubles so that they round-trip.
inline nlohmann::ordered_json figure_json(double v)
{
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

//! {"count", "mean", "sd", "min", "max"}, NaN as null; `unit` follows each name but "count"
//! ("_cm": "mean_cm", ...; "" for a figure without a unit).
inline nlohmann::ordered_json sample_statistics_json(const SampleStatistics& s,
                                                     const std::string& unit)
{
    return {{"count", s.count},
            {"mean" + unit, figure_json(s.mean)},
            {"sd" + unit, figure_json(s.sd)},
            {"min" + unit, figure_json(s.min)},
            {"max" + unit, figure_json(s.max)}};
}

//! The extension of a figures file (".json" or ".csv", lower case), which decides its format.
//! \throw InvalidInputException "<what> output '<path>': unknown extension (expected .json or
//! .csv)" for another.
inline std::string json_or_csv_extension(const std::string& path, const std::string& what)
{
    std::string ext = lower_extension(path);
    if (ext != ".json" && ext != ".csv")
        throw InvalidInputException(what + " output '" + path +
                                    "': unknown extension (expected .json or .csv)");
    return ext;
}

//! {"name", "cm_per_unit"}: a length unit as the files write it.
inline nlohmann::ordered_json length_unit_json(const LengthUnit& unit)
{
    return {{"name", unit.name}, {"cm_per_unit", unit.cm_per_unit}};
}

//! The "units" object of a statistics, comparison or summary file: the unit of its figures (every length
//! in cm, its name ending in "_cm"; areas in cm^2, densities in strands per cm^2) and the head's
//! unit, which they were measured in and converted from.
inline nlohmann::ordered_json figure_units_json(const LengthUnit& head)
{
    return {{"length", "cm"},
            {"area", "cm^2"},
            {"density", "strands per cm^2"},
            {"head", length_unit_json(head)}};
}

} // namespace hair::detail
