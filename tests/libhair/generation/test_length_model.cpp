// The length model (section 3 of the paper): every member is as long as the length drawn for it,
// L ~ N(0.95 K, (length_sd K)^2) truncated to [0.90 K, 1.00 K], measured on its own polyline,
// whatever its offsets, curve type, sampling or shape variation; and the lengths of whole styles
// follow that distribution (chi-square and Kolmogorov-Smirnov, fixed seeds).

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "hair/analysis/hair_statistics.h"
#include "hair/generation/wisp_generator.h"
#include "hair/style/open_style.h"
#include "hair/style/style_editing.h"
#include "libhair/helpers.h"

using namespace hair;

namespace {

const std::string kData = HAIR_TEST_DATA_DIR;

// The arc length of strand `s` measured on its float32 points, in double.
double measured_length(const HairStrands& hair, std::size_t s)
{
    const float* p = hair.strand_points(s);
    double length = 0.0;
    for (std::size_t i = 1; i < hair.strand_size(s); ++i)
    {
        const glm::dvec3 a(p[3 * i - 3], p[3 * i - 2], p[3 * i - 1]);
        const glm::dvec3 b(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
        length += glm::length(b - a);
    }
    return length;
}

// Every member of every wisp: its own arc length is its recorded (drawn) length to 1e-4 relative,
// within [0.90 K, 1.00 K]. Returns the number of members checked.
std::size_t expect_exact_lengths(const HairStrands& hair, const std::string& what)
{
    std::size_t checked = 0;
    for (const HairStrands::WispRange& range : hair.wisps)
    {
        const double k = range.key_length;
        for (std::uint32_t s = range.first_strand; s < range.first_strand + range.strand_count; ++s)
        {
            const double drawn = hair.lengths[s];
            const double measured = measured_length(hair, s);
            EXPECT_NEAR(measured, drawn, 1e-4 * drawn)
                << what << ": wisp " << range.wisp_id << " strand " << s;
            // float32 rounding of a length inside [0.90 K, 1.00 K] stays within 2^-23 of it.
            EXPECT_GE(drawn, 0.90 * k * (1.0 - 1e-6)) << what << ": strand " << s;
            EXPECT_LE(drawn, 1.00 * k * (1.0 + 1e-6)) << what << ": strand " << s;
            if (std::abs(measured - drawn) > 1e-4 * drawn)
                return checked; // one failure says it; thousands would drown it
            ++checked;
        }
    }
    return checked;
}

void expect_style_follows_the_request(const StyleDocument& doc, const Head& head,
                                      const HairStrands& hair, const std::string& what)
{
    const StyleStatistics st = style_statistics(doc, head, hair);
    EXPECT_EQ(st.relative_length_histogram.below, 0u) << what;
    EXPECT_EQ(st.relative_length_histogram.above, 0u) << what;
    EXPECT_GT(st.relative_length_fit.degrees_of_freedom, 5) << what;
    EXPECT_GT(st.relative_length_fit.p_value, 0.001)
        << what << ": chi-square " << st.relative_length_fit.chi_square;
    EXPECT_EQ(st.relative_length_ks.count, hair.strand_count()) << what;
    EXPECT_GT(st.relative_length_ks.p_value, 0.001)
        << what << ": D = " << st.relative_length_ks.statistic;
}

// A wisp at one corner of the parameter space, on the sphere head: `sps` samples per segment,
// offsets and variation given as fractions of the key length K.
struct Corner
{
    double max_offset;      // x K
    double offset_growth;   // x K per control point
    double shape_variation; // x K
    int samples_per_segment;
    Parameterization parameterization;
    double length_sd;
};

std::string describe(const Corner& c)
{
    return "max_offset " + std::to_string(c.max_offset) + " K, growth " +
           std::to_string(c.offset_growth) + " K, variation " + std::to_string(c.shape_variation) +
           " K, " + std::to_string(c.samples_per_segment) + " samples/segment, curve " +
           std::to_string(static_cast<int>(c.parameterization)) + ", length_sd " +
           std::to_string(c.length_sd);
}

StyleDocument corner_style(const Head& head, const Corner& c, double density)
{
    StyleDocument doc;
    doc.units = head.units();
    doc.scalp = head.scalp_triangles();
    doc.seed = 2024;
    Wisp w = test::make_wisp(head, 1, head.scalp_triangles(), 7, 1.2);
    const double k = build_key_strand(w, head).length;
    w.params.density = density;
    w.params.max_offset = c.max_offset * k;
    w.params.offset_growth = c.offset_growth * k;
    w.params.shape_variation = c.shape_variation * k;
    w.params.samples_per_segment = c.samples_per_segment;
    w.params.parameterization = c.parameterization;
    w.params.length_sd = c.length_sd;
    doc.wisps.push_back(w);
    return doc;
}

} // namespace

TEST(LengthModel, EveryMemberOfTheDemoStylesIsAsLongAsDrawnAndTheLengthsFollowTheRequest)
{
    for (const char* name : {"smooth_medium", "curly_short"})
    {
        const StyleOnHead opened = open_style(kData + "/styles/" + name + ".json");
        HairStrands hair;
        generate_style(opened.doc, opened.head, hair);
        ASSERT_GT(hair.strand_count(), 90000u) << name;
        EXPECT_EQ(expect_exact_lengths(hair, name), hair.strand_count()) << name;
        expect_style_follows_the_request(opened.doc, opened.head, hair, name);
    }
}

TEST(LengthModel, AWispWithTheDefaultParametersFollowsTheRequest)
{
    const Head head = Head::load(kData + "/mannequin_head.obj", {"cm", 1.0});
    StyleDocument doc = edit::new_document(head, "defaults");
    doc.seed = 7;
    // About 2,600 strands at the default density: a fifth of the scalp.
    const auto& scalp = head.scalp_triangles();
    std::vector<std::uint32_t> triangles(scalp.begin(), scalp.begin() + scalp.size() / 5);
    const std::uint32_t id = edit::create_wisp(doc, head, triangles);
    EXPECT_EQ(doc.find_wisp(id)->params, DistributionParams{});
    HairStrands hair;
    generate_style(doc, head, hair);
    ASSERT_GT(hair.strand_count(), 1000u);
    EXPECT_EQ(expect_exact_lengths(hair, "default wisp"), hair.strand_count());
    const WispStatistics st = wisp_statistics(doc, head, hair, id);
    EXPECT_GT(st.length_fit.p_value, 0.001) << "chi-square " << st.length_fit.chi_square;
    EXPECT_GT(st.length_ks.p_value, 0.001) << "D = " << st.length_ks.statistic;
    expect_style_follows_the_request(doc, head, hair, "default wisp");
}

TEST(LengthModel, EveryMemberIsAsLongAsDrawnAtTheCornersOfTheParameterRanges)
{
    // Offsets up to the key length itself and growth and variation of a quarter of it per control
    // point: far fuzzier than any style, so that many members are shorter in full than drawn
    // (offsets inside the bend) and are continued, and many longer and cut.
    const Head head = test::make_sphere_head();
    std::size_t corners = 0;
    for (double max_offset : {0.0, 1.0})
        for (double growth : {0.0, 0.25})
            for (double variation : {0.0, 0.25})
                for (int sps : {1, 64})
                    for (Parameterization p :
                         {Parameterization::Uniform, Parameterization::Centripetal})
                        for (double sd : {0.0, 1.0})
                        {
                            const Corner c{max_offset, growth, variation, sps, p, sd};
                            const StyleDocument doc = corner_style(head, c, 1.0);
                            HairStrands hair;
                            generate_style(doc, head, hair);
                            ASSERT_GT(hair.strand_count(), 300u) << describe(c);
                            ASSERT_EQ(expect_exact_lengths(hair, describe(c)), hair.strand_count());
                            if (sd == 0.0)
                            {
                                for (float length : hair.lengths)
                                    ASSERT_EQ(length,
                                              static_cast<float>(0.95 * hair.wisps[0].key_length))
                                        << describe(c);
                            }
                            ++corners;
                        }
    EXPECT_EQ(corners, 64u);
}

TEST(LengthModel, LengthsFollowTheRequestAtTheCornersOfTheParameterRanges)
{
    // One statistical check per corner of offsets x variation x length spread (8 corners, 16
    // tests at p > 0.001: a correct generator fails one of them with probability 1.6%, fixed by
    // the seed once and for all).
    const Head head = test::make_sphere_head();
    for (double max_offset : {0.0, 1.0})
        for (double variation : {0.0, 0.25})
            for (double sd : {0.005, 1.0})
            {
                const Corner c{
                    max_offset, 0.25 * max_offset, variation, 8, Parameterization::Centripetal, sd};
                const StyleDocument doc = corner_style(head, c, 40.0);
                HairStrands hair;
                generate_style(doc, head, hair);
                ASSERT_GT(hair.strand_count(), 5000u) << describe(c);
                const WispStatistics st = wisp_statistics(doc, head, hair, doc.wisps[0].id);
                EXPECT_GT(st.length_fit.p_value, 0.001)
                    << describe(c) << ": chi-square " << st.length_fit.chi_square;
                EXPECT_GT(st.length_ks.p_value, 0.001)
                    << describe(c) << ": D = " << st.length_ks.statistic;
            }
}

TEST(LengthModel, KolmogorovSmirnovRejectsAShiftedSampleAndMatchesKnownTailValues)
{
    // Q_KS at the textbook critical values: 1.36 -> 0.049, 1.63 -> 0.0098 (Smirnov's table).
    EXPECT_NEAR(kolmogorov_upper_tail(1.36), 0.0494, 5e-4);
    EXPECT_NEAR(kolmogorov_upper_tail(1.63), 0.0098, 2e-4);
    EXPECT_DOUBLE_EQ(kolmogorov_upper_tail(0.1), 1.0);
    // Uniform grid points i / n against the uniform CDF: D = 1 / n; shifted down by 0.05: D = 0.05,
    // rejected at n = 10,000 (lambda = 5, p = 2 exp(-50)).
    std::vector<double> grid;
    for (int i = 1; i <= 10000; ++i)
        grid.push_back(i / 10000.0);
    const auto uniform = [](double x) { return std::clamp(x, 0.0, 1.0); };
    const KolmogorovSmirnovFit same = ks_fit(grid, uniform);
    EXPECT_EQ(same.count, 10000u);
    EXPECT_NEAR(same.statistic, 1e-4, 1e-12);
    EXPECT_DOUBLE_EQ(same.p_value, 1.0);
    for (double& x : grid)
        x -= 0.05;
    const KolmogorovSmirnovFit shifted = ks_fit(grid, uniform);
    EXPECT_NEAR(shifted.statistic, 0.05, 1e-9);
    EXPECT_LT(shifted.p_value, 1e-20);
    EXPECT_TRUE(std::isnan(ks_fit({}, uniform).p_value));
    EXPECT_THROW(ks_fit({0.5, std::nan("")}, uniform), InvalidInputException);
}
