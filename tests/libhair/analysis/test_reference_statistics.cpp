// The figures of reference hair (hair/analysis/reference_statistics.h) and their CSV table
// (reference_statistics_csv, statistics_export.h).

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "libhair/helpers.h"
#include "libhair/mesh_fixtures.h"
#include "hair/analysis/reference_statistics.h"
#include "hair/analysis/statistics_export.h"
#include "hair/base/errors.h"
#include "hair/generation/wisp_generator.h"
#include "hair/io/hair_transform.h"

using namespace hair;

namespace {

// Hair generated on the sphere head and then taken without its style, as imported hair is.
struct Reference
{
    Head head = test::make_sphere_head(2);
    HairStrands hair;

    Reference()
    {
        StyleDocument doc;
        doc.units = head.units();
        doc.scalp = head.scalp_triangles();
        doc.seed = 5;
        const auto& scalp = head.scalp_triangles();
        Wisp w = test::make_wisp(head, 1, {scalp[0], scalp[1], scalp[2]}, 5);
        w.params.density = 120.0;
        w.params.length_sd = 0.05;
        doc.wisps.push_back(w);
        generate_style(doc, head, hair);
    }
};

// A hand-made set of two strands of the same length, one root far off the head.
HairStrands two_equal_strands(const Head& head)
{
    const glm::dvec3 a = triangle_centroid(head.mesh(), head.scalp_triangles()[0]);
    const auto f = [](double v) { return static_cast<float>(v); };
    HairStrands s;
    s.points = {f(a.x), f(a.y), f(a.z), f(a.x), f(a.y + 2.0), f(a.z),
                0.0f,   30.0f,  0.0f,   0.0f,   32.0f,        0.0f};
    s.strand_offsets = {0, 2, 4};
    s.lengths = {2.0f, 2.0f};
    s.wisps = {HairStrands::WispRange{0, 0, 2}};
    return s;
}

// "figure,index" -> value text, for the rows of scope reference.
std::map<std::string, std::string> rows_of(const std::string& csv)
{
    std::map<std::string, std::string> rows;
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "scope,wisp_id,figure,index,value");
    while (std::getline(in, line))
    {
        std::vector<std::string> cells(1);
        for (char c : line)
            if (c == ',')
                cells.emplace_back();
            else
                cells.back() += c;
        EXPECT_EQ(cells.size(), 5u) << line;
        EXPECT_EQ(cells[0], "reference") << line;
        EXPECT_EQ(cells[1], "") << line;
        EXPECT_TRUE(rows.emplace(cells[2] + "," + cells[3], cells[4]).second) << "twice: " << line;
    }
    return rows;
}

} // namespace

TEST(ReferenceStatistics, AreTheFiguresOfAnyHairOverEveryStrand)
{
    const Reference r;
    StatisticsOptions options;
    options.bins = 7;
    const ReferenceStatistics s = reference_statistics(r.hair, r.head, options);
    ASSERT_GT(r.hair.strand_count(), 10u);
    EXPECT_EQ(s.strand_count, r.hair.strand_count());
    EXPECT_EQ(s.point_count, r.hair.point_count());
    EXPECT_EQ(s.units, r.head.units());

    const StrandSpan all = all_strands(r.hair);
    const SampleStatistics length = length_statistics(r.hair, all);
    EXPECT_EQ(s.length.count, length.count);
    EXPECT_EQ(s.length.mean, length.mean);
    EXPECT_EQ(s.length.sd, length.sd);
    ASSERT_LT(length.min, length.max);

    // Over [min, max]: every strand in a bin.
    EXPECT_EQ(s.length_histogram.bins(), 7);
    EXPECT_EQ(s.length_histogram.lower, length.min);
    EXPECT_EQ(s.length_histogram.upper, length.max);
    EXPECT_EQ(s.length_histogram.counts,
              length_histogram(r.hair, all, length.min, length.max, 7).counts);
    EXPECT_EQ(s.length_histogram.below + s.length_histogram.above, 0u);

    const RootDensityMap map = root_density_map(r.hair, r.head, all, options);
    EXPECT_EQ(s.root_density.roots, map.roots);
    EXPECT_EQ(s.root_density.domain_area_cm2, map.domain_area_cm2);
    EXPECT_EQ(s.root_density.root_triangle, map.root_triangle);
    EXPECT_TRUE(s.root_density.off_scalp_strands.empty());
}

TEST(ReferenceStatistics, OneLengthGetsARangeCentredOnItAndAFarRootIsOffTheScalp)
{
    const Head head = test::make_sphere_head(2);
    const ReferenceStatistics s = reference_statistics(two_equal_strands(head), head);
    EXPECT_EQ(s.length.min, s.length.max);
    // 1 % of 2 is below a unit: one unit wide.
    EXPECT_DOUBLE_EQ(s.length_histogram.lower, 1.5);
    EXPECT_DOUBLE_EQ(s.length_histogram.upper, 2.5);
    EXPECT_EQ(s.length_histogram.bins(), StatisticsOptions{}.bins);
    EXPECT_EQ(s.length_histogram.below + s.length_histogram.above, 0u);
    ASSERT_EQ(s.root_density.off_scalp_strands, std::vector<std::uint32_t>{1});
    EXPECT_GT(s.root_density.max_root_distance, 15.0);
}

TEST(ReferenceStatistics, OptionsOutOfRangeAreRefused)
{
    const Reference r;
    StatisticsOptions options;
    options.bins = 0;
    EXPECT_THROW(reference_statistics(r.hair, r.head, options), InvalidInputException);
}

TEST(ReferenceStatisticsCsv, HasEveryFigureOnceWithShortestRoundTripNumbers)
{
    const Reference r;
    StatisticsOptions options;
    options.bins = 4;
    const ReferenceStatistics s = reference_statistics(r.hair, r.head, options);
    const std::string csv = reference_statistics_csv(s);
    const auto rows = rows_of(csv);

    EXPECT_EQ(rows.at("strand_count,"), std::to_string(s.strand_count));
    EXPECT_EQ(rows.at("point_count,"), std::to_string(s.point_count));
    EXPECT_EQ(rows.at("cm_per_unit,"), "1");
    EXPECT_EQ(rows.at("length_count,"), std::to_string(s.length.count));
    for (const char* figure : {"length_mean_cm", "length_sd_cm", "length_min_cm", "length_max_cm"})
    {
        const double expected = std::string(figure) == "length_mean_cm"  ? s.length.mean
                                : std::string(figure) == "length_sd_cm"  ? s.length.sd
                                : std::string(figure) == "length_min_cm" ? s.length.min
                                                                         : s.length.max;
        EXPECT_EQ(std::stod(rows.at(std::string(figure) + ",")), expected) << figure;
    }
    for (int i = 0; i < 4; ++i)
    {
        const std::string k = "," + std::to_string(i);
        EXPECT_EQ(std::stod(rows.at("length_bin_lower_cm" + k)), s.length_histogram.bin_lower(i));
        EXPECT_EQ(std::stod(rows.at("length_bin_upper_cm" + k)), s.length_histogram.bin_upper(i));
        EXPECT_EQ(rows.at("length_bin_count" + k),
                  std::to_string(s.length_histogram.counts[static_cast<std::size_t>(i)]));
    }
    EXPECT_EQ(rows.count("length_bin_count,4"), 0u);
    EXPECT_EQ(rows.at("length_below,"), "0");
    EXPECT_EQ(rows.at("length_above,"), "0");
    EXPECT_EQ(std::stod(rows.at("scalp_area_cm2,")), s.root_density.domain_area_cm2);
    EXPECT_EQ(rows.at("roots,"), std::to_string(s.root_density.roots));
    EXPECT_EQ(rows.at("off_scalp_roots,"), "0");
    EXPECT_EQ(std::stod(rows.at("max_root_distance_cm,")), s.root_density.max_root_distance);
    ASSERT_FALSE(s.root_density.triangles.empty());
    for (const TriangleRoots& t : s.root_density.triangles)
    {
        const std::string k = "," + std::to_string(t.triangle);
        EXPECT_EQ(rows.at("triangle_roots" + k), std::to_string(t.roots));
        EXPECT_EQ(std::stod(rows.at("triangle_area_cm2" + k)), t.area_cm2);
        EXPECT_EQ(std::stod(rows.at("triangle_density" + k)), t.density);
    }
    EXPECT_EQ(rows.size(), 14u + 3u * 4u + 3u * s.root_density.triangles.size());
    // The order of docs/statistics.md: size, lengths, bins, roots, triangles.
    EXPECT_LT(csv.find("point_count"), csv.find("length_count"));
    EXPECT_LT(csv.find("length_max_cm"), csv.find("length_bin_lower_cm"));
    EXPECT_LT(csv.find("length_above"), csv.find("scalp_area_cm2"));
    EXPECT_LT(csv.find("max_root_distance"), csv.find("triangle_roots"));
}

TEST(ReferenceStatistics, ReportsLengthsInCentimetresOnAHeadInAnyUnit)
{
    // The reference on a millimetre head: the strands and the head ten times the numbers.
    const Reference r;
    TriangleMesh mesh = r.head.mesh();
    for (glm::dvec3& p : mesh.positions)
        p *= 10.0;
    const Head head(std::move(mesh), make_length_unit("mm"), r.head.scalp_triangles());
    HairStrands hair = r.hair;
    for (float& v : hair.points)
        v *= 10.0f;
    compute_strand_lengths(hair);
    const ReferenceStatistics cm = reference_statistics(r.hair, r.head);
    const ReferenceStatistics mm = reference_statistics(hair, head);
    EXPECT_EQ(mm.units.name, "mm");
    // The head-unit lengths are ten times the numbers; the figures the same cm (float32).
    EXPECT_NEAR(length_statistics(hair, all_strands(hair)).mean, 10.0 * cm.length.mean,
                1e-5 * cm.length.mean);
    EXPECT_NEAR(mm.length.mean, cm.length.mean, 1e-6 * cm.length.mean);
    EXPECT_NEAR(mm.length.max, cm.length.max, 1e-6 * cm.length.max);
    EXPECT_NEAR(mm.length_histogram.lower, cm.length_histogram.lower, 1e-6 * cm.length.mean);
    EXPECT_NEAR(mm.length_histogram.upper, cm.length_histogram.upper, 1e-6 * cm.length.mean);
    EXPECT_NEAR(mm.root_density.domain_area_cm2, cm.root_density.domain_area_cm2,
                1e-9 * cm.root_density.domain_area_cm2);
    EXPECT_LT(mm.root_density.max_root_distance, 1e-4); // cm: on the scalp
    const auto rows = rows_of(reference_statistics_csv(mm));
    EXPECT_EQ(rows.at("cm_per_unit,"), "0.1");
    EXPECT_EQ(std::stod(rows.at("length_mean_cm,")), mm.length.mean);
}

TEST(ReferenceStatisticsCsv, IsWrittenAsCsvOnly)
{
    const Reference r;
    const ReferenceStatistics s = reference_statistics(r.hair, r.head);
    test::TempDir dir;
    write_reference_statistics_csv(s, dir.file("reference.CSV"));
    std::ifstream in(dir.file("reference.CSV"), std::ios::binary);
    std::stringstream written;
    written << in.rdbuf();
    EXPECT_EQ(written.str(), reference_statistics_csv(s));
    EXPECT_THROW(write_reference_statistics_csv(s, dir.file("reference.json")),
                 InvalidInputException);
    EXPECT_THROW(write_reference_statistics_csv(s, dir.file("no/such/folder/r.csv")), IOException);
}
