#include "hair_info_command.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

#include <nlohmann/json.hpp>

#include "libhair/hair_import.h"

namespace hairgen {

CLI::App* add_hair_info_command(CLI::App& app, HairInfoOptions& options)
{
    CLI::App* cmd = app.add_subcommand(
        "hair-info",
        "describe a hair file (.hair, .data, .tfx, .obj, .usda): counts, bounds, lengths");
    cmd->add_option("--hair", options.path, "hair file")->required();
    cmd->add_flag("--json", options.json, "print JSON");
    cmd->add_flag("--keep-single-points", options.keep_single_point_strands,
                  "keep 1-point strands (dropped by default)");
    return cmd;
}

int run_hair_info(const HairInfoOptions& options)
{
    hair::HairImportOptions import;
    import.keep_single_point_strands = options.keep_single_point_strands;
    const hair::ImportedHair hair = hair::read_hair(options.path, import);
    const hair::HairStrands& s = hair.strands;

    std::array<double, 3> lo{}, hi{};
    lo.fill(std::numeric_limits<double>::infinity());
    hi.fill(-std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < s.points.size(); ++i)
    {
        lo[i % 3] = std::min(lo[i % 3], double{s.points[i]});
        hi[i % 3] = std::max(hi[i % 3], double{s.points[i]});
    }
    // Readers refuse files without strands, so every statistic below has at least one sample.
    double sum = 0.0;
    for (float l : s.lengths)
        sum += l;
    const double n = static_cast<double>(s.lengths.size());
    const double mean = sum / n;
    double squares = 0.0;
    for (float l : s.lengths)
        squares += (l - mean) * (l - mean);
    const auto [min_length, max_length] = std::minmax_element(s.lengths.begin(), s.lengths.end());
    std::uint32_t min_points = std::numeric_limits<std::uint32_t>::max(), max_points = 0;
    for (std::size_t k = 0; k < s.strand_count(); ++k)
    {
        min_points = std::min(min_points, s.strand_size(k));
        max_points = std::max(max_points, s.strand_size(k));
    }

    nlohmann::ordered_json j = {
        {"path", options.path},
        {"format", hair::hair_file_format_name(hair.format)},
        {"strands", s.strand_count()},
        {"points", s.point_count()},
        {"groups", s.wisps.size()},
        {"file_strands", hair.file_strands},
        {"dropped_strands", hair.dropped_strands},
        {"points_per_strand", {{"min", min_points}, {"max", max_points}}},
        {"bbox_min", lo},
        {"bbox_max", hi},
        {"length", {{"min", *min_length}, {"max", *max_length}, {"mean", mean},
                    {"sd", std::sqrt(squares / n)}}},
        {"point_colours", !hair.point_colours.empty()},
    };
    if (hair.units)
        j["units"] = {{"name", hair.units->name}, {"cm_per_unit", hair.units->cm_per_unit}};
    if (!hair.up_axis.empty())
        j["up_axis"] = hair.up_axis;
    if (!hair.info.empty())
        j["info"] = hair.info;
    j["notes"] = hair.notes;
    if (options.json)
    {
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    for (const auto& [key, value] : j.items())
        if (key != "notes")
            std::cout << key << ": " << value.dump() << "\n";
    for (const std::string& note : hair.notes)
        std::cout << "note: " << note << "\n";
    return 0;
}

} // namespace hairgen
