#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "libhair/helpers.h"
#include "libhair/mesh_fixtures.h"
#include "hair/base/errors.h"
#include "hair/analysis/statistics_export.h"
#include "hair/generation/wisp_generator.h"

using namespace hair;

namespace {

struct Fixture
{
    Head head = test::make_sphere_head(2);
    StyleDocument doc;
    HairStrands hair;
    StyleStatistics stats;

    Fixture()
    {
        doc.name = "export";
        doc.units = head.units();
        doc.scalp = head.scalp_triangles();
        doc.seed = 3;
        const auto& scalp = head.scalp_triangles();
        for (std::uint32_t k = 0; k < 2; ++k)
        {
            Wisp w = test::make_wisp(head, 7 + k, {scalp[3 * k], scalp[3 * k + 1]},
                                     4 + static_cast<int>(k));
            w.params.density = 150.0;
            doc.wisps.push_back(w);
        }
        generate_style(doc, head, hair);
        StatisticsOptions options;
        options.bins = 8;
        stats = style_statistics(doc, head, hair, options);
    }
};

std::string read_file(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<std::string> split(const std::string& line, char sep)
{
    std::vector<std::string> out(1);
    for (char c : line)
        if (c == sep)
            out.emplace_back();
        else
            out.back() += c;
    return out;
}

} // namespace

TEST(StatisticsExport, JsonHoldsEveryFigureNestedWithNullForMissingValues)
{
    const Fixture f;
    const nlohmann::json j = nlohmann::json::parse(statistics_json(f.stats));
    EXPECT_EQ(j["format"], "hair-studio-stats");
    EXPECT_EQ(j["version"], 1);
    EXPECT_EQ(j["style_name"], "export");
    EXPECT_EQ(j["seed"], 3);
    EXPECT_EQ(j["units"]["name"], "cm");
    EXPECT_EQ(j["options"]["bins"], 8);
    const auto& style = j["style"];
    EXPECT_EQ(style["density"]["strand_count"], f.hair.strand_count());
    EXPECT_EQ(style["point_count"], f.hair.point_count());
    EXPECT_EQ(style["wisp_count"], 2);
    EXPECT_EQ(style["relative_length_histogram"]["bins"].size(), 8u);
    EXPECT_EQ(style["relative_length_histogram"]["bins"][0]["lower"], 0.9);
    EXPECT_EQ(style["root_density"]["triangles"].size(), f.head.scalp_triangles().size());
    EXPECT_EQ(style["root_density"]["roots"], f.hair.strand_count());
    ASSERT_EQ(j["wisps"].size(), 2u);
    std::uint64_t counted = 0;
    for (std::size_t w = 0; w < 2; ++w)
    {
        const auto& wj = j["wisps"][w];
        const WispStatistics& ws = f.stats.wisps[w];
        EXPECT_EQ(wj["id"], ws.wisp_id);
        EXPECT_EQ(wj["requested"]["density"], 150.0);
        EXPECT_EQ(wj["density"]["achieved_density"].get<double>(),
                  ws.density.achieved_density); // exact
        EXPECT_EQ(wj["key_length"].get<double>(), ws.key_length);
        EXPECT_EQ(wj["length_histogram"]["bins"].size(), 8u);
        EXPECT_EQ(wj["length_histogram"]["fit"]["degrees_of_freedom"],
                  ws.length_fit.degrees_of_freedom);
        EXPECT_EQ(wj["root_density"]["triangles"].size(), 2u);
        const auto& cps = wj["offsets"]["control_points"];
        ASSERT_EQ(cps.size(), 4u + w);
        // The tip control point is reached by no member: its mean is null, its count 0.
        EXPECT_EQ(cps.back()["offset"]["count"], 0);
        EXPECT_TRUE(cps.back()["offset"]["mean"].is_null());
        EXPECT_EQ(cps[1]["offset"]["mean"].get<double>(), ws.offsets.offset[1].mean);
        counted += wj["density"]["strand_count"].get<std::uint64_t>();
    }
    EXPECT_EQ(counted, f.hair.strand_count());
}

TEST(StatisticsExport, CsvIsOneTidyTableOfTheSameFigures)
{
    const Fixture f;
    const std::string csv = statistics_csv(f.stats);
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "scope,wisp_id,figure,index,value");
    std::map<std::string, std::string> value; // "scope|wisp|figure|index" -> value
    std::map<std::string, int> rows_of;       // "scope|wisp|figure" -> rows
    while (std::getline(in, line))
    {
        const std::vector<std::string> cells = split(line, ',');
        ASSERT_EQ(cells.size(), 5u) << line;
        ASSERT_TRUE(cells[0] == "style" || cells[0] == "wisp") << line;
        EXPECT_EQ(cells[0] == "style", cells[1].empty()) << line;
        value[cells[0] + "|" + cells[1] + "|" + cells[2] + "|" + cells[3]] = cells[4];
        ++rows_of[cells[0] + "|" + cells[1] + "|" + cells[2]];
    }
    EXPECT_EQ(value["style||strand_count|"], std::to_string(f.hair.strand_count()));
    EXPECT_EQ(value["wisp|7|strand_count|"], std::to_string(f.stats.wisps[0].density.strand_count));
    EXPECT_EQ(rows_of["style||relative_length_histogram_count"], 8);
    EXPECT_EQ(rows_of["wisp|8|length_histogram_expected"], 8);
    EXPECT_EQ(rows_of["wisp|8|offset_mean"], 5);
    EXPECT_EQ(rows_of["style||root_density"], static_cast<int>(f.head.scalp_triangles().size()));
    EXPECT_EQ(std::stod(value["wisp|7|key_length|"]), f.stats.wisps[0].key_length); // round-trips
    EXPECT_EQ(value["wisp|7|offset_mean|3"], ""); // NaN: the tip of a 4-point key strand
    EXPECT_EQ(value["wisp|7|offset_count|3"], "0");
    EXPECT_EQ(value["wisp|7|offset_mean|0"], "0");
}

TEST(StatisticsExport, WriteStatisticsPicksTheFormatByExtensionAndRefusesOthers)
{
    const Fixture f;
    const test::TempDir dir;
    write_statistics(f.stats, dir.file("s.JSON"));
    EXPECT_EQ(read_file(dir.file("s.JSON")), statistics_json(f.stats));
    write_statistics(f.stats, dir.file("s.csv"));
    EXPECT_EQ(read_file(dir.file("s.csv")), statistics_csv(f.stats));
    try
    {
        write_statistics(f.stats, dir.file("s.txt"));
        FAIL() << "no error for .txt";
    }
    catch (const InvalidInputException& e)
    {
        EXPECT_NE(std::string(e.what()).find("s.txt"), std::string::npos) << e.what();
    }
    EXPECT_THROW(write_statistics(f.stats, dir.file("no/such/dir/s.json")), IOException);
}

TEST(StatisticsExport, WispCsvIsTheHeaderAndThatWispsRowsOfTheStyleCsv)
{
    const Fixture f;
    const std::string style = statistics_csv(f.stats);
    for (const WispStatistics& w : f.stats.wisps)
    {
        std::string expected = "scope,wisp_id,figure,index,value\n";
        std::istringstream in(style);
        const std::string prefix = "wisp," + std::to_string(w.wisp_id) + ",";
        for (std::string line; std::getline(in, line);)
            if (line.rfind(prefix, 0) == 0)
                expected += line + "\n";
        EXPECT_GT(expected.size(), 1000u);
        EXPECT_EQ(wisp_statistics_csv(w), expected) << "wisp " << w.wisp_id;
    }
}

TEST(StatisticsExport, WriteWispStatisticsCsvWritesCsvOnlyAndReportsFailures)
{
    const Fixture f;
    const test::TempDir dir;
    const WispStatistics& w = f.stats.wisps[1];
    write_wisp_statistics_csv(w, dir.file("w.CSV"));
    EXPECT_EQ(read_file(dir.file("w.CSV")), wisp_statistics_csv(w));
    try
    {
        write_wisp_statistics_csv(w, dir.file("w.json"));
        FAIL() << "no error for .json";
    }
    catch (const InvalidInputException& e)
    {
        EXPECT_NE(std::string(e.what()).find("w.json"), std::string::npos) << e.what();
    }
    try
    {
        write_wisp_statistics_csv(w, dir.file("no/such/dir/w.csv"));
        FAIL() << "no error for a missing folder";
    }
    catch (const IOException& e)
    {
        EXPECT_NE(std::string(e.what()).find("no/such/dir/w.csv"), std::string::npos) << e.what();
    }
}
