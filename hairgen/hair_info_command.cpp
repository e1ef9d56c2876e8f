#include "hair_info_command.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

#include <nlohmann/json.hpp>

#include "hair/io/hair_import.h"
#include "hair/analysis/hair_statistics.h"
#include "hair/analysis/reference_statistics.h"
#include "hair/base/units.h"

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
    add_head_options(*cmd, options.head,
                     "head mesh (OBJ, PLY, STL, OFF): attribute each root to its nearest scalp "
                     "triangle and print the root density per triangle (the hair is read into "
                     "the head's units)");
    cmd->add_option("--hair-units", options.hair_units,
                    "the hair file's unit (mm, cm, dm, m) when its format has none (with --head)")
        ->check(CLI::IsMember({"mm", "cm", "dm", "m"}));
    cmd->add_option("--off-scalp-tolerance", options.off_scalp_tolerance_cm,
                    "with --head: a root farther than this from its triangle is off the scalp (cm)")
        ->check(CLI::NonNegativeNumber);
    return cmd;
}

int run_hair_info(const HairInfoOptions& options)
{
    if (options.head.path.empty() &&
        (!options.hair_units.empty() || !options.head.units.empty() || !options.head.scalp.empty()))
        throw hair::InvalidInputException("--units, --scalp and --hair-units need --head");
    std::optional<hair::Head> head;
    if (!options.head.path.empty())
        head = load_head_for(options.head, nullptr, {});
    hair::HairImportOptions import;
    import.keep_single_point_strands = options.keep_single_point_strands;
    if (head)
        import.target_units = head->units();
    if (!options.hair_units.empty())
        import.file_units = hair::make_length_unit(options.hair_units);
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
    // On a head, the figures of reference hair, as the application's reference scope has them.
    std::optional<hair::ReferenceStatistics> reference;
    if (head)
    {
        hair::StatisticsOptions statistics;
        statistics.off_scalp_tolerance_cm = options.off_scalp_tolerance_cm;
        reference = hair::reference_statistics(s, *head, statistics);
    }
    // Lengths in cm where the unit is known: on a head (reference_statistics reports cm), or in a
    // file that states its unit; else in the file's own, unknown unit, and "length_unit" says so.
    hair::SampleStatistics length =
        reference ? reference->length : hair::length_statistics(s, hair::all_strands(s));
    const bool length_in_cm = reference || hair.units;
    if (!reference && hair.units)
        for (double* v : {&length.mean, &length.sd, &length.min, &length.max})
            *v = hair::to_cm(*v, *hair.units);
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
        {"length",
         {{"min", length.min}, {"max", length.max}, {"mean", length.mean}, {"sd", length.sd}}},
        {"length_unit", length_in_cm ? "cm" : "the file's (it states none)"},
        {"point_colours", !hair.point_colours.empty()},
    };
    if (hair.units)
        j["units"] = {{"name", hair.units->name}, {"cm_per_unit", hair.units->cm_per_unit}};
    if (!hair.up_axis.empty())
        j["up_axis"] = hair.up_axis;
    if (!hair.info.empty())
        j["info"] = hair.info;
    if (reference)
    {
        const hair::RootDensityMap& map = reference->root_density;
        nlohmann::ordered_json triangles = nlohmann::ordered_json::array();
        for (const hair::TriangleRoots& t : map.triangles)
            triangles.push_back({{"triangle", t.triangle},
                                 {"roots", t.roots},
                                 {"area_cm2", t.area_cm2},
                                 {"density", t.density}});
        j["root_density"] = {{"head", head->source_path()},
                             {"domain_area_cm2", map.domain_area_cm2},
                             {"roots", map.roots},
                             {"off_scalp", map.off_scalp_strands.size()},
                             {"max_root_distance_cm", map.max_root_distance},
                             {"triangles", std::move(triangles)}};
    }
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
