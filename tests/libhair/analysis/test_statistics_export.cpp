#include <algorithm>
#include <cmath>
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
#include "hair/base/units.h"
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
    EXPECT_EQ(j["version"], 2);
    EXPECT_EQ(j["style_name"], "export");
    EXPECT_EQ(j["seed"], 3);
    EXPECT_EQ(j["units"]["length"], "cm");
    EXPECT_EQ(j["units"]["head"]["name"], "cm");
    EXPECT_EQ(j["units"]["head"]["cm_per_unit"], 1.0);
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
        EXPECT_EQ(wj["key_length_cm"].get<double>(), ws.key_length);
        EXPECT_EQ(wj["length"]["mean_cm"].get<double>(), ws.length.mean);
        EXPECT_EQ(wj["length_histogram"]["lower_cm"].get<double>(), ws.length_histogram.lower);
        EXPECT_EQ(wj["requested"]["max_offset_cm"].get<double>(), ws.params.max_offset);
        EXPECT_FALSE(wj["density"].contains("area")); // head units^2: area_cm2 only
        EXPECT_EQ(wj["length_histogram"]["bins"].size(), 8u);
        EXPECT_EQ(wj["length_histogram"]["fit"]["degrees_of_freedom"],
                  ws.length_fit.degrees_of_freedom);
        EXPECT_EQ(wj["root_density"]["triangles"].size(), 2u);
        const auto& cps = wj["offsets"]["control_points"];
        ASSERT_EQ(cps.size(), 4u + w);
        // The tip control point is reached by no member: its mean is null, its count 0.
        EXPECT_EQ(cps.back()["offset"]["count"], 0);
        EXPECT_TRUE(cps.back()["offset"]["mean_cm"].is_null());
        EXPECT_EQ(cps[1]["offset"]["mean_cm"].get<double>(), ws.offsets.offset[1].mean);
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
    EXPECT_EQ(rows_of["wisp|8|offset_mean_cm"], 5);
    EXPECT_EQ(rows_of["style||root_density"], static_cast<int>(f.head.scalp_triangles().size()));
    EXPECT_EQ(std::stod(value["wisp|7|key_length_cm|"]),
              f.stats.wisps[0].key_length);          // round-trips
    EXPECT_EQ(value["wisp|7|offset_mean_cm|3"], ""); // NaN: the tip of a 4-point key strand
    EXPECT_EQ(value["wisp|7|offset_count|3"], "0");
    EXPECT_EQ(value["wisp|7|offset_mean_cm|0"], "0");
    // Every length figure names its unit; none is left in head units.
    for (const auto& [figure, rows] : rows_of)
    {
        for (const char* length : {"|length_mean", "|key_length_mean", "|offset_mean",
                                   "|key_distance_mean", "|length_histogram_lower"})
        {
            if (figure.find(length) != std::string::npos)
            {
                EXPECT_NE(figure.find("_cm"), std::string::npos) << figure;
            }
        }
    }
    EXPECT_EQ(rows_of.count("style||area"), 0u);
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

namespace {

// The Fixture's style as the same physical hair on a head in millimetres: the sphere and the key
// strands ten times the numbers, the parameters (cm) unchanged.
struct MillimetreFixture
{
    Head head;
    StyleDocument doc;
    HairStrands hair;
    StyleStatistics stats;

    explicit MillimetreFixture(const Fixture& cm) : head(scaled_head(cm.head)), doc(cm.doc)
    {
        doc.units = head.units();
        for (Wisp& w : doc.wisps)
            for (ControlPoint& c : w.control_points)
                c.position *= 10.0;
        generate_style(doc, head, hair);
        StatisticsOptions options;
        options.bins = 8;
        stats = style_statistics(doc, head, hair, options);
    }

    static Head scaled_head(const Head& cm)
    {
        TriangleMesh mesh = cm.mesh();
        for (glm::dvec3& p : mesh.positions)
            p *= 10.0;
        return Head(std::move(mesh), make_length_unit("mm"), cm.scalp_triangles());
    }
};

} // namespace

TEST(StatisticsExport, TheSameHairOnAMillimetreHeadWritesTheSameCentimetres)
{
    const Fixture cm;
    const MillimetreFixture mm(cm);
    ASSERT_EQ(mm.hair.strand_count(), cm.hair.strand_count());
    const nlohmann::json a = nlohmann::json::parse(statistics_json(cm.stats));
    const nlohmann::json b = nlohmann::json::parse(statistics_json(mm.stats));
    EXPECT_EQ(b["units"]["length"], "cm");
    EXPECT_EQ(b["units"]["head"]["name"], "mm");
    EXPECT_EQ(b["units"]["head"]["cm_per_unit"], 0.1);
    // The head-unit figures are ten times the numbers; the files hold the same cm (float32
    // points on either scale: a relative 1e-6).
    EXPECT_NEAR(mm.hair.lengths[0], 10.0 * cm.hair.lengths[0], 1e-5 * mm.hair.lengths[0]);
    const auto near = [](const nlohmann::json& x, const nlohmann::json& y, const char* what) {
        const double u = x.get<double>(), v = y.get<double>();
        EXPECT_NEAR(u, v, 1e-6 * std::max(1.0, std::abs(v))) << what;
        EXPECT_GT(std::abs(v), 0.0) << what;
    };
    near(b["style"]["length"]["mean_cm"], a["style"]["length"]["mean_cm"], "style mean length");
    near(b["style"]["length"]["max_cm"], a["style"]["length"]["max_cm"], "style max length");
    near(b["style"]["key_length"]["mean_cm"], a["style"]["key_length"]["mean_cm"], "key length");
    near(b["style"]["offsets"]["growth_fit"]["slope_cm_per_control_point"],
         a["style"]["offsets"]["growth_fit"]["slope_cm_per_control_point"], "offset growth");
    near(b["style"]["density"]["area_cm2"], a["style"]["density"]["area_cm2"], "area");
    for (std::size_t w = 0; w < 2; ++w)
    {
        const auto& wa = a["wisps"][w];
        const auto& wb = b["wisps"][w];
        near(wb["key_length_cm"], wa["key_length_cm"], "wisp key length");
        near(wb["length"]["mean_cm"], wa["length"]["mean_cm"], "wisp mean length");
        near(wb["length_histogram"]["upper_cm"], wa["length_histogram"]["upper_cm"], "bins");
        near(wb["offsets"]["control_points"][1]["offset"]["mean_cm"],
             wa["offsets"]["control_points"][1]["offset"]["mean_cm"], "offset at index 1");
        EXPECT_EQ(wb["length_histogram"]["bins"][3]["count"],
                  wa["length_histogram"]["bins"][3]["count"]);
    }
    // Dimensionless figures are the same numbers.
    near(b["style"]["relative_length"]["mean"], a["style"]["relative_length"]["mean"], "L / K");
    EXPECT_EQ(b["style"]["relative_length_histogram"]["fit"]["degrees_of_freedom"],
              a["style"]["relative_length_histogram"]["fit"]["degrees_of_freedom"]);
}
