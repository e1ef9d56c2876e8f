#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "libhair/helpers.h"
#include "hair/base/errors.h"
#include "hair/experiments/sweep_definition.h"
#include "hair/experiments/sweep_row.h"
#include "hair/generation/wisp_generator.h"

using namespace hair;

namespace {

struct Fixture
{
    Head head = test::make_sphere_head(2);
    StyleDocument doc;

    Fixture()
    {
        doc.units = head.units();
        doc.seed = 4;
        const auto& scalp = head.scalp_triangles();
        for (std::uint32_t k = 0; k < 3; ++k)
        {
            Wisp w =
                test::make_wisp(head, 20 + k, {scalp[3 * k], scalp[3 * k + 1], scalp[3 * k + 2]});
            w.params.density = 200.0;
            doc.wisps.push_back(w);
        }
    }
};

std::vector<std::string> split(const std::string& line)
{
    std::vector<std::string> out(1);
    for (const char c : line)
        if (c == ',')
            out.emplace_back();
        else if (c != '\n')
            out.back() += c;
    return out;
}

SweepDefinition definition()
{
    SweepDefinition d;
    d.style = {"styles/s.json", std::string(64, 'a')};
    d.head = {"heads/h.obj", std::string(64, 'b')};
    d.units = {"cm", 1.0};
    d.ranges = {parse_parameter_range("21.density=100:200:50"),
                parse_parameter_range("all.max_offset=0.1:0.2:0.05")};
    d.seeds = SeedRange{1, 3};
    d.statistics.bins = 12;
    d.hair_format = "obj";
    return d;
}

} // namespace

TEST(SweepRow, ColumnsAreRunSeedTheRangesTheStyleThenEachVariedWisp)
{
    const std::vector<std::string> columns =
        sweep_row_columns({ParameterTarget{21u, SweepParameter::Density},
                           ParameterTarget{std::nullopt, SweepParameter::LengthSd},
                           ParameterTarget{21u, SweepParameter::MaxOffset},
                           ParameterTarget{20u, SweepParameter::OffsetGrowth}});
    ASSERT_EQ(columns.size(), 2u + 4u + 13u + 2u * 11u);
    EXPECT_EQ(std::vector<std::string>(columns.begin(), columns.begin() + 7),
              (std::vector<std::string>{"run", "seed", "21.density", "all.length_sd",
                                        "21.max_offset", "20.offset_growth", "strand_count"}));
    EXPECT_EQ(columns[6 + 13], "wisp21_strand_count");
    EXPECT_EQ(columns[6 + 13 + 11], "wisp20_strand_count");
    EXPECT_EQ(columns.back(), "wisp20_offset_growth_intercept_cm");
    // Every length column names its unit (cm); the rest are counts, densities or no unit.
    for (const char* c :
         {"length_mean_cm", "length_sd_cm", "offset_growth_slope_cm_per_control_point",
          "wisp21_key_length_cm", "wisp20_length_mean_cm"})
        EXPECT_NE(std::find(columns.begin(), columns.end(), c), columns.end()) << c;
    EXPECT_EQ(std::find(columns.begin(), columns.end(), "length_mean"), columns.end());
    EXPECT_EQ(
        sweep_csv_header({ParameterTarget{std::nullopt, SweepParameter::Density}}).substr(0, 30),
        "run,seed,all.density,strand_co");
}

TEST(SweepRow, RowHoldsTheStatisticsOfTheRunsStrands)
{
    const Fixture f;
    const ParameterGrid grid({parse_parameter_range("21.density=100:300:100"),
                              parse_parameter_range("all.length_sd=0.01:0.03:0.02")},
                             SeedRange{7, 8});
    const SweepRun run = grid.run(9); // density 300, length_sd 0.01, seed 8
    ASSERT_EQ(run.seed, 8u);
    StatisticsOptions options;
    options.bins = 10;
    HairStrands strands;
    const SweepRow row = measure_sweep_run(f.doc, f.head, run, options, 1, strands);

    // The same figures as generating and measuring by hand.
    const StyleDocument varied = apply_settings(f.doc, run.settings);
    EXPECT_EQ(varied.find_wisp(21)->params.density, 300.0);
    GenerationOptions generation;
    generation.override_seed = true;
    generation.seed = 8;
    HairStrands expected;
    generate_style(varied, f.head, expected, generation);
    EXPECT_EQ(strands.points, expected.points);
    options.seed = 8;
    const StyleStatistics stats = style_statistics(varied, f.head, expected, options);
    EXPECT_EQ(row.run, 9u);
    EXPECT_EQ(row.seed, 8u);
    EXPECT_EQ(row.strand_count, expected.strand_count());
    EXPECT_EQ(row.point_count, expected.point_count());
    EXPECT_EQ(row.achieved_density, stats.density.achieved_density);
    EXPECT_EQ(row.relative_length_fit.p_value, stats.relative_length_fit.p_value);
    EXPECT_EQ(row.offset_growth_fit.slope, stats.offset_growth_fit.slope);
    ASSERT_EQ(row.wisps.size(), 1u);
    EXPECT_EQ(row.wisps[0].wisp_id, 21u);
    EXPECT_EQ(row.wisps[0].requested_density, 300.0);
    EXPECT_EQ(row.wisps[0].strand_count, stats.wisps[1].density.strand_count);
    EXPECT_EQ(row.wisps[0].length_fit.chi_square, stats.wisps[1].length_fit.chi_square);
    // Density is exact to one strand: |achieved - requested| <= 1 / area.
    EXPECT_LE(std::abs(row.wisps[0].achieved_density - 300.0),
              1.0 / stats.wisps[1].density.area_cm2);

    // The CSV line, in the header's order, numbers read back exactly.
    const std::string line = sweep_csv_line(row);
    const std::vector<std::string> cells = split(line);
    const std::vector<std::string> columns = sweep_row_columns(grid.targets());
    ASSERT_EQ(cells.size(), columns.size());
    EXPECT_EQ(line.back(), '\n');
    EXPECT_EQ(cells[0], "9");
    EXPECT_EQ(cells[1], "8");
    EXPECT_EQ(cells[2], "300");
    EXPECT_EQ(cells[3], "0.01");
    EXPECT_EQ(std::stod(cells[7]), row.achieved_density);
    EXPECT_EQ(std::stoull(cells[4]), row.strand_count);
}

TEST(SweepRow, TheRowDoesNotDependOnTheThreadCount)
{
    const Fixture f;
    const SweepRun run{3, 11, {ParameterSetting{{20u, SweepParameter::MaxOffset}, 0.3}}};
    HairStrands a, b;
    EXPECT_EQ(sweep_csv_line(measure_sweep_run(f.doc, f.head, run, {}, 1, a)),
              sweep_csv_line(measure_sweep_run(f.doc, f.head, run, {}, 3, b)));
    EXPECT_EQ(a.points, b.points);
}

TEST(SweepRow, MissingFiguresAreEmptyCells)
{
    const Fixture f;
    StyleDocument doc = f.doc;
    doc.wisps[0].params.density = 0.0; // no strands: no lengths, no fit
    const SweepRun run{0, 1, {ParameterSetting{{20u, SweepParameter::LengthSd}, 0.0}}};
    HairStrands strands;
    const SweepRow row = measure_sweep_run(doc, f.head, run, {}, 0, strands);
    ASSERT_EQ(row.wisps.size(), 1u);
    EXPECT_EQ(row.wisps[0].strand_count, 0u);
    const std::vector<std::string> cells = split(sweep_csv_line(row));
    const std::vector<std::string> columns = sweep_row_columns({run.settings[0].target});
    ASSERT_EQ(cells.size(), columns.size());
    for (std::size_t i = 0; i < columns.size(); ++i)
    {
        if (columns[i] == "wisp20_length_mean_cm" || columns[i] == "wisp20_length_chi_square" ||
            columns[i] == "wisp20_length_p" ||
            columns[i] == "wisp20_offset_growth_slope_cm_per_control_point")
        {
            EXPECT_EQ(cells[i], "") << columns[i];
        }
        else if (columns[i] == "wisp20_length_df" || columns[i] == "wisp20_strand_count")
        {
            EXPECT_EQ(cells[i], "0") << columns[i];
        }
    }
}

TEST(SweepRow, RefusesAWispTheStatisticsDoNotHave)
{
    const Fixture f;
    HairStrands strands;
    generate_style(f.doc, f.head, strands);
    const StyleStatistics stats = style_statistics(f.doc, f.head, strands);
    try
    {
        sweep_row(SweepRun{5, 4, {ParameterSetting{{77u, SweepParameter::Density}, 1.0}}}, stats);
        ADD_FAILURE() << "no exception";
    }
    catch (const InvalidInputException& e)
    {
        EXPECT_NE(std::string(e.what()).find("sweep run 5: the statistics have no wisp with id 77"),
                  std::string::npos)
            << e.what();
    }
}

TEST(SweepDefinition, RoundTripsAndListsRunsAndColumns)
{
    const SweepDefinition d = definition();
    const std::string text = serialize_sweep_definition(d);
    EXPECT_EQ(parse_sweep_definition(text), d);
    EXPECT_EQ(serialize_sweep_definition(parse_sweep_definition(text)), text);
    const nlohmann::json j = nlohmann::json::parse(text);
    EXPECT_EQ(j["format"], "hair-studio-sweep");
    EXPECT_EQ(j["runs"], 3 * 3 * 3);
    EXPECT_EQ(j["vary"][1], "all.max_offset=0.1:0.2:0.05");
    EXPECT_EQ(j["seeds"], "1:3");
    EXPECT_EQ(j["hair"], "obj");
    EXPECT_EQ(j["columns"][2], "21.density");

    nlohmann::json edited = j;
    edited["runs"] = 28;
    try
    {
        parse_sweep_definition(edited.dump(), "sweep.json");
        ADD_FAILURE() << "no exception";
    }
    catch (const DocumentException& e)
    {
        EXPECT_NE(std::string(e.what()).find("sweep.json: runs: must be 27"), std::string::npos)
            << e.what();
    }
    edited = j;
    edited["vary"][0] = "21.density=100:200:0";
    try
    {
        parse_sweep_definition(edited.dump(), "sweep.json");
        ADD_FAILURE() << "no exception";
    }
    catch (const DocumentException& e)
    {
        EXPECT_NE(
            std::string(e.what()).find("sweep.json: vary[0]: range 21.density=100:200:0: STEP"),
            std::string::npos)
            << e.what();
    }
}

TEST(SweepDefinition, AFolderWhoseRowsHaveOtherColumnsIsRefused)
{
    // A version 2 folder: its rows have the lengths in head units, named without "_cm".
    nlohmann::json j = nlohmann::json::parse(serialize_sweep_definition(definition()));
    j["version"] = 2;
    EXPECT_EQ(parse_sweep_definition(j.dump()), definition()); // the same columns: readable
    for (auto& c : j["columns"])
        if (c == "length_mean_cm")
            c = "length_mean";
    try
    {
        parse_sweep_definition(j.dump(), "sweep.json");
        ADD_FAILURE() << "no exception";
    }
    catch (const DocumentException& e)
    {
        EXPECT_NE(std::string(e.what()).find("sweep.json: columns: the rows in this folder have "
                                             "other columns than this build writes"),
                  std::string::npos)
            << e.what();
    }
}

TEST(SweepDefinition, AVersion1FolderThatVariesALengthIsReadOnlyOnACentimetreHead)
{
    // Version 1 had the lengths in head units: on a cm head that is the same sweep.
    nlohmann::json j = nlohmann::json::parse(serialize_sweep_definition(definition()));
    EXPECT_EQ(j["version"], 3);
    j["version"] = 1;
    EXPECT_EQ(parse_sweep_definition(j.dump()), definition());
    // On a dm head its 0.1:0.2 were decimetres: refused rather than read as centimetres.
    j["inputs"]["head"]["units"] = {{"name", "dm"}, {"cm_per_unit", 10.0}};
    try
    {
        parse_sweep_definition(j.dump(), "sweep.json");
        ADD_FAILURE() << "no exception";
    }
    catch (const DocumentException& e)
    {
        EXPECT_NE(std::string(e.what()).find("sweep.json: vary[1]: varies a length in the head's "
                                             "units (a version 1 sweep), here 10 cm per unit"),
                  std::string::npos)
            << e.what();
    }
    // Without a length among its ranges it means the same on any head.
    j["vary"].erase(1);
    j["runs"] = 9;
    j.erase("columns");
    SweepDefinition density_only = definition();
    density_only.units = {"dm", 10.0};
    density_only.ranges.pop_back();
    const nlohmann::json current = nlohmann::json::parse(serialize_sweep_definition(density_only));
    j["columns"] = current["columns"];
    EXPECT_EQ(parse_sweep_definition(j.dump()), density_only);
}

TEST(SweepDefinition, DifferenceNamesTheFirstFieldThatMakesAnotherSweepButNotPaths)
{
    const SweepDefinition d = definition();
    SweepDefinition moved = d;
    moved.style.path = "/mnt/elsewhere/s.json";
    moved.head.path = "/mnt/elsewhere/h.obj";
    EXPECT_FALSE(sweep_definition_difference(d, moved).has_value());

    SweepDefinition other = d;
    other.ranges[1] = parse_parameter_range("all.max_offset=0.1:0.3:0.05");
    ASSERT_TRUE(sweep_definition_difference(d, other).has_value());
    EXPECT_EQ(*sweep_definition_difference(d, other),
              "vary[1]: \"all.max_offset=0.1:0.2:0.05\" in the folder, "
              "\"all.max_offset=0.1:0.3:0.05\" now");
    other = d;
    other.style.sha256 = std::string(64, 'f');
    EXPECT_NE(sweep_definition_difference(d, other)->find("the style file's SHA-256"),
              std::string::npos);
    other = d;
    other.seeds = SeedRange{1, 4};
    EXPECT_EQ(*sweep_definition_difference(d, other), "seeds: \"1:3\" in the folder, \"1:4\" now");
    other = d;
    other.statistics.bins = 20;
    EXPECT_EQ(*sweep_definition_difference(d, other), "bins: 12 in the folder, 20 now");
    other = d;
    other.hair_format.clear();
    EXPECT_EQ(*sweep_definition_difference(d, other), "hair: \"obj\" in the folder, none now");
    other = d;
    other.ranges.pop_back();
    EXPECT_NE(sweep_definition_difference(d, other)->find("the number of --vary ranges"),
              std::string::npos);
}
