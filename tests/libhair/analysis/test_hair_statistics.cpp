#include <cmath>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <tbb/task_arena.h>

#include "libhair/helpers.h"
#include "hair/base/errors.h"
#include "hair/analysis/hair_statistics.h"
#include "hair/analysis/statistics_export.h"
#include "hair/generation/wisp_generator.h"

using namespace hair;
using hair::test::make_sphere_head;
using hair::test::make_wisp;

namespace {

// Strands built in code: one polyline per entry, all in one wisp range with key length `key`.
HairStrands strands_from(const std::vector<std::vector<glm::dvec3>>& polylines,
                         const std::vector<float>& lengths, double key = 1.0)
{
    HairStrands h;
    h.strand_offsets.push_back(0);
    for (const auto& line : polylines)
    {
        for (const glm::dvec3& p : line)
            for (int a = 0; a < 3; ++a)
                h.points.push_back(static_cast<float>(p[a]));
        h.strand_offsets.push_back(static_cast<std::uint32_t>(h.points.size() / 3));
    }
    h.lengths = lengths;
    HairStrands::WispRange range;
    range.wisp_id = 1;
    range.strand_count = static_cast<std::uint32_t>(polylines.size());
    range.key_length = key;
    h.wisps.push_back(range);
    return h;
}

// One dense wisp on the top of the sphere head: 6 triangles, `n` control points.
StyleDocument one_wisp_style(const Head& head, double density, int n = 5)
{
    StyleDocument doc;
    doc.name = "stats test";
    doc.units = head.units();
    doc.scalp = head.scalp_triangles();
    doc.seed = 23;
    const auto& scalp = head.scalp_triangles();
    Wisp w = make_wisp(head, 4, std::vector<std::uint32_t>(scalp.begin(), scalp.begin() + 6), n);
    w.params.density = density;
    doc.wisps.push_back(w);
    return doc;
}

// Three wisps of different key lengths and parameters.
StyleDocument three_wisp_style(const Head& head)
{
    StyleDocument doc;
    doc.name = "three";
    doc.units = head.units();
    doc.scalp = head.scalp_triangles();
    doc.seed = 5;
    const auto& scalp = head.scalp_triangles();
    for (std::uint32_t k = 0; k < 3; ++k)
    {
        std::vector<std::uint32_t> tris(scalp.begin() + 10 * k, scalp.begin() + 10 * k + 6);
        Wisp w = make_wisp(head, 10 + k, tris, 5 + static_cast<int>(k), 1.0 + 0.5 * k);
        w.params.density = 500.0;
        w.params.length_sd = 0.01 + 0.01 * k;
        w.params.max_offset = 0.1 * (k + 1);
        w.params.offset_growth = 0.03 * k;
        doc.wisps.push_back(w);
    }
    // Blue noise is slow to make (and to replay) in a Debug build: fewer strands.
    doc.wisps[2].params.root_sampling = RootSampling::BlueNoise;
    doc.wisps[2].params.density = 200.0;
    return doc;
}

template <class F>
std::string error_of(F&& f)
{
    try
    {
        f();
    }
    catch (const InvalidInputException& e)
    {
        return e.what();
    }
    return "<no InvalidInputException>";
}

bool contains(const std::string& text, const std::string& part)
{
    return text.find(part) != std::string::npos;
}

} // namespace

// ---- building blocks, exact values ----

TEST(HairStatistics, LengthStatisticsOfHandBuiltStrandsAreExact)
{
    const HairStrands h = strands_from({{{0, 0, 0}, {0, 1, 0}},
                                        {{1, 0, 0}, {1, 2, 0}},
                                        {{2, 0, 0}, {2, 3, 0}},
                                        {{3, 0, 0}, {3, 4, 0}}},
                                       {1.0f, 2.0f, 3.0f, 4.0f});
    const SampleStatistics all = length_statistics(h, all_strands(h));
    EXPECT_EQ(all.count, 4u);
    EXPECT_DOUBLE_EQ(all.mean, 2.5);
    EXPECT_DOUBLE_EQ(all.sd, std::sqrt(1.25)); // population sd
    EXPECT_EQ(all.min, 1.0);
    EXPECT_EQ(all.max, 4.0);
    const SampleStatistics tail = length_statistics(h, {2, 2});
    EXPECT_EQ(tail.count, 2u);
    EXPECT_DOUBLE_EQ(tail.mean, 3.5);
    EXPECT_DOUBLE_EQ(tail.sd, 0.5);
    const SampleStatistics none = length_statistics(h, {1, 0});
    EXPECT_EQ(none.count, 0u);
    EXPECT_TRUE(std::isnan(none.mean) && std::isnan(none.sd) && std::isnan(none.min));
}

TEST(HairStatistics, HistogramBinsHaveExactEdgesCountsAndOutliers)
{
    Histogram h = make_histogram(1.0, 2.0, 4);
    EXPECT_DOUBLE_EQ(h.bin_lower(1), 1.25);
    EXPECT_DOUBLE_EQ(h.bin_upper(3), 2.0);
    for (double v : {1.0, 1.1, 1.25, 1.6, 1.99, 2.0, 0.5, 3.0, 2.1})
        h.add(v);
    EXPECT_EQ(h.counts, (std::vector<std::uint64_t>{2, 1, 1, 2}));
    EXPECT_EQ(h.below, 1u);
    EXPECT_EQ(h.above, 2u);
    // float32 rounding just outside the range stays in the end bins.
    EXPECT_EQ(h.bin_of(std::nextafter(2.0f, 3.0f)), 3);
    EXPECT_EQ(h.bin_of(std::nextafter(1.0f, 0.0f)), 0);
    EXPECT_EQ(h.bin_of(2.0 + 1e-4), 4);
    EXPECT_EQ(h.bin_of(1.0 - 1e-4), -1);

    const HairStrands s =
        strands_from({{{0, 0, 0}}, {{0, 0, 0}}, {{0, 0, 0}}}, {0.95f, 0.99f, 1.0f}, 2.0);
    const Histogram rel = relative_length_histogram(s, 0.4, 0.6, 2);
    EXPECT_EQ(rel.counts, (std::vector<std::uint64_t>{2, 1})); // 0.475, 0.495, 0.5
    // float(0.95) is just under 0.95, so it falls in the lower bin.
    const Histogram abs = length_histogram(s, all_strands(s), 0.9, 1.0, 2);
    EXPECT_EQ(abs.counts, (std::vector<std::uint64_t>{1, 2}));
    EXPECT_TRUE(abs.expected.empty());
}

TEST(HairStatistics, TruncatedNormalProbabilitiesMatchClosedForms)
{
    const TruncatedNormal t{10.0, 2.0, 6.0, 14.0}; // truncated at +-2 sd
    // P(|z| <= 1 | |z| <= 2) = erf(1/sqrt2) / erf(2/sqrt2), independently of erfc.
    EXPECT_NEAR(t.probability(8.0, 12.0), std::erf(1.0 / std::sqrt(2.0)) / std::erf(std::sqrt(2.0)),
                1e-15);
    EXPECT_NEAR(t.probability(0.0, 100.0), 1.0, 1e-15);
    EXPECT_NEAR(t.probability(10.0, 20.0), 0.5, 1e-15);
    EXPECT_EQ(t.probability(15.0, 20.0), 0.0);
    const TruncatedNormal point{3.0, 0.0, 2.0, 4.0};
    EXPECT_EQ(point.probability(2.5, 3.0), 1.0);
    EXPECT_EQ(point.probability(3.1, 4.0), 0.0);

    DistributionParams p;
    p.length_sd = 0.02;
    const TruncatedNormal r = requested_length_distribution(p, 20.0);
    EXPECT_DOUBLE_EQ(r.mean, 19.0);
    EXPECT_DOUBLE_EQ(r.sd, 0.4);
    EXPECT_DOUBLE_EQ(r.lower, 18.0);
    EXPECT_DOUBLE_EQ(r.upper, 20.0);
}

TEST(HairStatistics, ExpectedCountsSumToTheDrawsAndPoolAcrossScales)
{
    DistributionParams p;
    p.length_sd = 0.03;
    Histogram h = make_histogram(0.9, 1.0, 20);
    add_expected_counts(h, requested_length_distribution(p, 1.0), 1000.0, 1.0);
    EXPECT_NEAR(std::accumulate(h.expected.begin(), h.expected.end(), 0.0), 1000.0, 1e-9);
    // Symmetric about the mean, 0.95 being the edge between bins 9 and 10.
    for (int i = 0; i < 10; ++i)
        EXPECT_NEAR(h.expected[static_cast<std::size_t>(i)],
                    h.expected[static_cast<std::size_t>(19 - i)], 1e-9);
    // A second wisp with K = 7 in relative units adds the same shape.
    const std::vector<double> one = h.expected;
    add_expected_counts(h, requested_length_distribution(p, 7.0), 500.0, 7.0);
    for (std::size_t i = 0; i < one.size(); ++i)
        EXPECT_NEAR(h.expected[i], 1.5 * one[i], 1e-9);

    // sd 0: everything in the bin where the float32 length falls.
    p.length_sd = 0.0;
    Histogram point = make_histogram(0.9 * 3.0, 3.0, 20);
    add_expected_counts(point, requested_length_distribution(p, 3.0), 42.0);
    const int b = point.bin_of(static_cast<float>(0.95 * 3.0));
    EXPECT_EQ(point.expected[static_cast<std::size_t>(b)], 42.0);
    EXPECT_EQ(std::accumulate(point.expected.begin(), point.expected.end(), 0.0), 42.0);
}

TEST(HairStatistics, ChiSquareOfHandBuiltCountsIsPearsonsWithItsPValue)
{
    Histogram h = make_histogram(0.0, 4.0, 4);
    h.counts = {10, 20, 30, 40};
    h.expected = {25, 25, 25, 25};
    const GoodnessOfFit fit = chi_square_fit(h);
    EXPECT_DOUBLE_EQ(fit.chi_square, (225.0 + 25.0 + 25.0 + 225.0) / 25.0);
    EXPECT_EQ(fit.degrees_of_freedom, 3);
    EXPECT_EQ(fit.groups, 4);
    // Q(3/2, x) = erfc(sqrt x) + 2 sqrt(x / pi) e^-x, x = chi^2 / 2 = 10.
    EXPECT_NEAR(fit.p_value,
                std::erfc(std::sqrt(10.0)) +
                    2.0 * std::sqrt(10.0 / std::numbers::pi) * std::exp(-10.0),
                1e-12);

    // Bins merge from the left until each group expects 5; the short tail joins the last group;
    // below and above count in the end groups.
    Histogram m = make_histogram(0.0, 6.0, 6);
    m.counts = {1, 4, 12, 2, 1, 2};
    m.expected = {3, 3, 10, 2, 2, 1};
    m.below = 2;
    m.above = 1;
    const GoodnessOfFit merged = chi_square_fit(m);
    EXPECT_EQ(merged.groups, 3); // {3,3} {10} {2,2,1}
    EXPECT_EQ(merged.degrees_of_freedom, 2);
    // Observed per group: 1+4+2 (below), 12, 2+1+2+1 (above).
    EXPECT_DOUBLE_EQ(merged.chi_square, 1.0 / 6.0 + 4.0 / 10.0 + 1.0 / 5.0);

    Histogram single = make_histogram(0.0, 3.0, 3);
    single.counts = {0, 9, 0};
    single.expected = {0, 9, 0};
    const GoodnessOfFit none = chi_square_fit(single);
    EXPECT_EQ(none.groups, 1);
    EXPECT_EQ(none.degrees_of_freedom, 0);
    EXPECT_TRUE(std::isnan(none.p_value));
}

TEST(HairStatistics, OffsetGrowthFitOfAnExactLineIsExact)
{
    OffsetProfile p;
    for (int i = 0; i < 6; ++i)
    {
        SampleStatistics s;
        s.count = i == 5 ? 0 : 10 + static_cast<std::uint64_t>(i);
        s.mean = i == 0 ? 0.0 : 0.2 + 0.05 * (i - 1);
        p.offset.push_back(s);
        p.key_distance.push_back(s);
    }
    const LinearFit fit = fit_offset_growth(p);
    EXPECT_EQ(fit.points, 4);
    EXPECT_NEAR(fit.slope, 0.05, 1e-15);
    EXPECT_NEAR(fit.intercept, 0.2, 1e-15);
    p.offset.resize(2);
    EXPECT_TRUE(std::isnan(fit_offset_growth(p).slope));
}

TEST(HairStatistics, RootDensityMapOfHandBuiltRootsCountsPerTriangleAndFindsRootsOffTheScalp)
{
    const Head head = make_sphere_head();
    const std::uint32_t t0 = head.scalp_triangles()[3], t1 = head.scalp_triangles()[40];
    const TriangleMesh& m = head.mesh();
    auto inside = [&](std::uint32_t t, double a, double b) {
        const Triangle& tri = m.triangles[t];
        return (1 - a - b) * m.positions[tri[0]] + a * m.positions[tri[1]] +
               b * m.positions[tri[2]];
    };
    const glm::dvec3 above = triangle_centroid(m, t1) + 0.5 * triangle_normal(m, t1);
    const HairStrands h = strands_from({{inside(t0, 0.2, 0.3)},
                                        {inside(t0, 0.6, 0.1)},
                                        {inside(t1, 0.3, 0.3)},
                                        {inside(t0, 0.1, 0.1), {0, 20, 0}},
                                        {above}},
                                       {0, 0, 0, 0, 0});
    const RootDensityMap map = root_density_map(h, head, all_strands(h));
    EXPECT_EQ(map.roots, 5u);
    EXPECT_EQ(map.triangles.size(),
              head.scalp_triangles().size()); // the whole scalp, empty ones too
    EXPECT_EQ(map.root_triangle, (std::vector<std::uint32_t>{t0, t0, t1, t0, t1}));
    for (const TriangleRoots& t : map.triangles)
    {
        const std::uint32_t expected = t.triangle == t0 ? 3u : t.triangle == t1 ? 2u : 0u;
        ASSERT_EQ(t.roots, expected) << "triangle " << t.triangle;
        EXPECT_DOUBLE_EQ(t.area_cm2, head.triangle_areas()[t.triangle]);
        EXPECT_DOUBLE_EQ(t.density, expected / t.area_cm2);
    }
    EXPECT_NEAR(map.domain_area_cm2, head.scalp_area_cm2(), 1e-9);
    // The root 0.5 cm above the scalp is found and measured; the others lie on it.
    EXPECT_EQ(map.off_scalp_strands, (std::vector<std::uint32_t>{4}));
    EXPECT_NEAR(map.root_distance[4], 0.5, 1e-6);
    EXPECT_NEAR(map.max_root_distance, 0.5, 1e-6);
    for (std::size_t s = 0; s < 4; ++s)
        EXPECT_LT(map.root_distance[s], 1e-5);
    // Only a span: strand indices stay global.
    const RootDensityMap tail = root_density_map(h, head, {3, 2});
    EXPECT_EQ(tail.roots, 2u);
    EXPECT_EQ(tail.off_scalp_strands, (std::vector<std::uint32_t>{4}));
}

// ---- generated hair ----

TEST(HairStatistics, ExpectedLengthCountsSumToTheStrandCount)
{
    const Head head = make_sphere_head();
    const StyleDocument doc = three_wisp_style(head);
    HairStrands hair;
    generate_style(doc, head, hair);
    for (const Wisp& w : doc.wisps)
    {
        const Histogram h = wisp_length_histogram(doc, head, hair, w.id);
        const std::uint32_t n = hair.wisps[&w - doc.wisps.data()].strand_count;
        ASSERT_GT(n, 500u);
        EXPECT_NEAR(std::accumulate(h.expected.begin(), h.expected.end(), 0.0), n, 1e-9 * n);
        EXPECT_EQ(std::accumulate(h.counts.begin(), h.counts.end(), std::uint64_t{0}) + h.below +
                      h.above,
                  n);
    }
    const Histogram pooled = style_length_histogram(doc, head, hair);
    EXPECT_NEAR(std::accumulate(pooled.expected.begin(), pooled.expected.end(), 0.0),
                static_cast<double>(hair.strand_count()),
                1e-9 * static_cast<double>(hair.strand_count()));
}

TEST(HairStatistics, ChiSquareOfAGeneratedWispIsPlausibleAndAWrongModelIsRejected)
{
    const Head head = make_sphere_head();
    StyleDocument doc = one_wisp_style(head, 3000.0);
    doc.wisps[0].params.length_sd = 0.03;
    doc.wisps[0].params.max_offset = 0.0;
    doc.wisps[0].params.offset_growth = 0.0;
    HairStrands hair;
    generate_style(doc, head, hair);
    ASSERT_GT(hair.strand_count(), 10000u);
    StatisticsOptions options;
    options.bins = 25;
    const Histogram h = wisp_length_histogram(doc, head, hair, 4, options);
    const GoodnessOfFit fit = chi_square_fit(h);
    EXPECT_EQ(fit.degrees_of_freedom, 24); // every bin expects far more than 5
    // Fixed seed, so this is one fixed draw; 1e-3 is a level the right model passes 999 times in 1000.
    EXPECT_GT(fit.p_value, 1e-3) << "chi-square " << fit.chi_square;
    EXPECT_LT(fit.chi_square,
              fit.degrees_of_freedom + 5.0 * std::sqrt(2.0 * fit.degrees_of_freedom));

    // The same lengths against a model with a third of the spread: far outside.
    Histogram wrong = h;
    wrong.expected.clear();
    DistributionParams narrow = doc.wisps[0].params;
    narrow.length_sd = 0.01;
    add_expected_counts(wrong, requested_length_distribution(narrow, hair.wisps[0].key_length),
                        static_cast<double>(hair.strand_count()));
    EXPECT_LT(chi_square_fit(wrong).p_value, 1e-12);

    // sd 0: all members have one length, in the one bin expected; no test.
    doc.wisps[0].params.length_sd = 0.0;
    generate_style(doc, head, hair);
    const Histogram point = wisp_length_histogram(doc, head, hair, 4);
    const auto full = std::max_element(point.counts.begin(), point.counts.end());
    EXPECT_EQ(*full, hair.strand_count());
    EXPECT_EQ(point.expected[static_cast<std::size_t>(full - point.counts.begin())],
              static_cast<double>(hair.strand_count()));
    EXPECT_EQ(chi_square_fit(point).degrees_of_freedom, 0);
}

TEST(HairStatistics, TranslatedMembersHaveZeroOffsetAndTheirRootShiftAtEveryControlPoint)
{
    const Head head = make_sphere_head();
    StyleDocument doc = one_wisp_style(head, 300.0);
    doc.wisps[0].params.max_offset = 0.0;
    doc.wisps[0].params.offset_growth = 0.0;
    doc.wisps[0].params.length_sd = 0.0;
    HairStrands hair;
    generate_style(doc, head, hair);
    const OffsetProfile p = wisp_offset_profile(doc, head, hair, 4);
    ASSERT_EQ(p.offset.size(), 5u);
    const SampleStatistics& root = p.key_distance[0];
    EXPECT_EQ(root.count, hair.strand_count());
    EXPECT_GT(root.mean, 0.1); // roots spread over 6 triangles
    // Length 0.95 K: control points 0-3 reached by all, the tip by none.
    for (std::size_t i = 0; i < 4; ++i)
    {
        EXPECT_EQ(p.offset[i].count, hair.strand_count()) << i;
        EXPECT_LT(p.offset[i].max, 1e-5) << i;
        EXPECT_NEAR(p.key_distance[i].mean, root.mean, 1e-5) << i;
        EXPECT_NEAR(p.key_distance[i].sd, root.sd, 1e-5) << i;
    }
    EXPECT_EQ(p.offset[4].count, 0u);
    EXPECT_TRUE(std::isnan(p.offset[4].mean));

    // No initial offset, only growth: the offset at control point i is growth * (i - 1) exactly.
    doc.wisps[0].params.offset_growth = 0.2;
    generate_style(doc, head, hair);
    const OffsetProfile g = wisp_offset_profile(doc, head, hair, 4);
    for (std::size_t i = 1; i < 4; ++i)
        if (g.offset[i].count > 0)
        {
            EXPECT_NEAR(g.offset[i].min, 0.2 * static_cast<double>(i - 1), 1e-5) << i;
            EXPECT_NEAR(g.offset[i].max, 0.2 * static_cast<double>(i - 1), 1e-5) << i;
        }
}

TEST(HairStatistics, MeanOffsetGrowsLinearlyAfterControlPointOneAtTheRequestedRate)
{
    const Head head = make_sphere_head();
    StyleDocument doc = one_wisp_style(head, 2000.0, 8);
    Wisp& w = doc.wisps[0];
    w.params.max_offset = 0.3;
    w.params.offset_growth = 0.06;
    w.params.length_sd = 0.03;
    HairStrands hair;
    generate_style(doc, head, hair);
    const OffsetProfile p = wisp_offset_profile(doc, head, hair, w.id);
    const LinearFit fit = fit_offset_growth(p);
    ASSERT_GE(fit.points, 4);

    // |o0| of a point uniform in a ball of radius R: mean 3R/4, variance 3R^2/80. The mean at
    // index i is the mean of |o0| + g (i - 1) over the members reaching i; the fitted slope errs
    // by sum_i c_i (mean_i |o0| - E|o0|), c_i its least-squares coefficients, each term within
    // 5 sigma / sqrt(n_i).
    const double R = w.params.max_offset, sigma = R * std::sqrt(3.0 / 80.0);
    double sw = 0.0, sx = 0.0;
    for (std::size_t i = 1; i < p.offset.size(); ++i)
        if (p.offset[i].count > 0)
        {
            sw += static_cast<double>(p.offset[i].count);
            sx += static_cast<double>(p.offset[i].count) * static_cast<double>(i - 1);
        }
    const double mx = sx / sw;
    double sxx = 0.0;
    for (std::size_t i = 1; i < p.offset.size(); ++i)
        if (p.offset[i].count > 0)
            sxx += static_cast<double>(p.offset[i].count) * (static_cast<double>(i - 1) - mx) *
                   (static_cast<double>(i - 1) - mx);
    double tolerance = 0.0;
    for (std::size_t i = 1; i < p.offset.size(); ++i)
        if (p.offset[i].count > 0)
        {
            const double n = static_cast<double>(p.offset[i].count);
            const double c = n * (static_cast<double>(i - 1) - mx) / sxx;
            tolerance += std::abs(c) * 5.0 * sigma / std::sqrt(n);
        }
    EXPECT_NEAR(fit.slope, w.params.offset_growth, tolerance);
    EXPECT_LT(tolerance, 0.01); // the test has power: 1/6 of the growth
    const double n1 = static_cast<double>(p.offset[1].count);
    EXPECT_NEAR(p.offset[1].mean, 0.75 * R, 5.0 * sigma / std::sqrt(n1));
    EXPECT_NEAR(p.offset[1].sd, sigma, 5.0 * R * R / std::sqrt(n1) / (2.0 * sigma));
    // Index 0 is the root: no offset.
    EXPECT_EQ(p.offset[0].max, 0.0);
}

TEST(HairStatistics,
     ReplayedRootDensityMapIntegratesToTheStrandCountAndAgreesWithTheNearestTriangle)
{
    const Head head = make_sphere_head();
    const StyleDocument doc = three_wisp_style(head);
    HairStrands hair;
    generate_style(doc, head, hair);
    const RootDensityMap map = style_root_density_map(doc, head, hair);
    double integral = 0.0;
    std::uint64_t roots = 0;
    for (const TriangleRoots& t : map.triangles)
    {
        integral += t.density * t.area_cm2;
        roots += t.roots;
    }
    EXPECT_NEAR(integral, static_cast<double>(hair.strand_count()),
                1e-9 * static_cast<double>(hair.strand_count()));
    EXPECT_EQ(roots, hair.strand_count());
    EXPECT_EQ(map.roots, hair.strand_count());
    EXPECT_TRUE(map.off_scalp_strands.empty());
    EXPECT_LT(map.max_root_distance, 1e-5);
    EXPECT_EQ(map.triangles.size(), head.scalp_triangles().size());

    // Each wisp's map covers its own triangles; its density is close to the requested one.
    for (const Wisp& w : doc.wisps)
    {
        const RootDensityMap wm = wisp_root_density_map(doc, head, hair, w.id);
        EXPECT_EQ(wm.triangles.size(), w.triangles.size());
        std::uint64_t n = 0;
        for (const TriangleRoots& t : wm.triangles)
            n += t.roots;
        EXPECT_EQ(n, hair.wisps[&w - doc.wisps.data()].strand_count);
    }

    // The nearest-triangle route (for imported hair) finds the triangles the roots were drawn on,
    // except roots within rounding of a shared edge.
    const RootDensityMap nearest = root_density_map(hair, head, all_strands(hair));
    std::size_t same = 0;
    for (std::size_t s = 0; s < hair.strand_count(); ++s)
        same += nearest.root_triangle[s] == map.root_triangle[s] ? 1 : 0;
    EXPECT_GE(static_cast<double>(same), 0.999 * static_cast<double>(hair.strand_count()));
    EXPECT_LT(nearest.max_root_distance, 1e-5);
}

TEST(HairStatistics, DensitiesCompareRequestedAndAchieved)
{
    const Head head = make_sphere_head();
    const StyleDocument doc = three_wisp_style(head);
    HairStrands hair;
    generate_style(doc, head, hair);
    double area = 0.0, expected = 0.0;
    for (const Wisp& w : doc.wisps)
    {
        const DensityFigures d = wisp_density(doc, head, hair, w.id);
        double a = 0.0;
        for (std::uint32_t t : w.triangles)
            a += head.triangle_areas()[t];
        EXPECT_DOUBLE_EQ(d.area, a);
        EXPECT_DOUBLE_EQ(d.area_cm2, a); // a centimetre head
        EXPECT_EQ(d.requested_density, w.params.density);
        EXPECT_DOUBLE_EQ(d.expected_strand_count, w.params.density * a);
        EXPECT_EQ(d.strand_count, hair.wisps[&w - doc.wisps.data()].strand_count);
        EXPECT_DOUBLE_EQ(d.achieved_density, static_cast<double>(d.strand_count) / a);
        EXPECT_LE(std::abs(d.achieved_density - d.requested_density), 1.0 / a); // floor + Bernoulli
        area += a;
        expected += w.params.density * a;
    }
    const DensityFigures s = style_density(doc, head, hair);
    EXPECT_EQ(s.strand_count, hair.strand_count());
    EXPECT_NEAR(s.area_cm2, area, 1e-12);
    EXPECT_NEAR(s.requested_density, expected / area, 1e-9);
    EXPECT_NEAR(s.expected_strand_count, expected, 1e-9);
}

TEST(HairStatistics, StyleBundleMatchesTheSingleFigureFunctionsForAnyThreadCountAndPreview)
{
    const Head head = make_sphere_head();
    const StyleDocument doc = three_wisp_style(head);
    HairStrands hair;
    generate_style(doc, head, hair);
    const StyleStatistics st = style_statistics(doc, head, hair);
    ASSERT_EQ(st.wisps.size(), 3u);
    EXPECT_EQ(st.density.strand_count, hair.strand_count());
    EXPECT_EQ(st.relative_length_histogram.counts, style_length_histogram(doc, head, hair).counts);
    EXPECT_EQ(st.relative_length_histogram.expected,
              style_length_histogram(doc, head, hair).expected);
    const OffsetProfile pooled = style_offset_profile(doc, head, hair);
    ASSERT_EQ(st.offsets.offset.size(), 7u); // the longest key strand has 7 control points
    for (std::size_t i = 0; i < pooled.offset.size(); ++i)
    {
        EXPECT_EQ(st.offsets.offset[i].count, pooled.offset[i].count);
        if (pooled.offset[i].count > 0)
        {
            EXPECT_EQ(st.offsets.offset[i].mean, pooled.offset[i].mean);
        }
    }
    EXPECT_EQ(st.offsets.offset[0].count, hair.strand_count());
    EXPECT_EQ(st.offsets.offset[6].count, 0u);
    std::uint64_t per_wisp_5 = 0;
    for (const WispStatistics& w : st.wisps)
        per_wisp_5 += w.offsets.offset.size() > 5 ? w.offsets.offset[5].count : 0;
    EXPECT_EQ(st.offsets.offset[5].count, per_wisp_5);
    EXPECT_EQ(st.wisps[1].length.mean, wisp_statistics(doc, head, hair, 11).length.mean);
    EXPECT_EQ(st.key_length.count, 3u);
    EXPECT_DOUBLE_EQ(st.key_length.mean, key_length_statistics(doc, head).mean);

    std::string one_thread;
    tbb::task_arena(1).execute(
        [&] { one_thread = statistics_json(style_statistics(doc, head, hair)); });
    EXPECT_EQ(one_thread, statistics_json(st));

    // A preview (a prefix of every wisp, blue noise included) and another seed are still the
    // document's strands when the seed is given.
    HairStrands preview;
    GenerationOptions gen;
    gen.strand_fraction = 0.3;
    gen.override_seed = true;
    gen.seed = 77;
    generate_style(doc, head, preview, gen);
    StatisticsOptions options;
    options.seed = 77;
    const StyleStatistics ps = style_statistics(doc, head, preview, options);
    EXPECT_EQ(ps.root_density.roots, preview.strand_count());
    EXPECT_EQ(ps.seed, 77u);
}

TEST(HairStatistics, WispFunctionsWorkOnASingleGeneratedWisp)
{
    const Head head = make_sphere_head();
    const StyleDocument doc = three_wisp_style(head);
    HairStrands one;
    generate_wisp(doc, 11, head, one);
    const WispStatistics w = wisp_statistics(doc, head, one, 11);
    EXPECT_EQ(w.density.strand_count, one.strand_count());
    EXPECT_EQ(w.root_density.roots, one.strand_count());
    EXPECT_GT(w.length_fit.degrees_of_freedom, 10);
    // Style functions need every wisp.
    EXPECT_TRUE(contains(error_of([&] { style_statistics(doc, head, one); }),
                         "the strands hold 1 wisps, the document 3"));
}

// ---- bad input ----

TEST(HairStatistics, BadBuffersAndOptionsGiveTypedErrorsNamingTheProblem)
{
    HairStrands h = strands_from({{{0, 0, 0}, {0, 1, 0}}, {{1, 0, 0}}}, {1.0f, 0.0f});
    h.lengths.pop_back();
    EXPECT_TRUE(contains(error_of([&] { length_statistics(h, all_strands(h)); }),
                         "lengths holds 1 entries for 2 strands"));
    h.lengths.push_back(0.0f);
    EXPECT_TRUE(contains(error_of([&] { length_statistics(h, {1, 5}); }), "strand span [1, 6)"));
    h.strand_offsets[1] = 7;
    EXPECT_TRUE(
        contains(error_of([&] { length_statistics(h, all_strands(h)); }), "strand_offsets"));

    EXPECT_TRUE(contains(error_of([] { make_histogram(0.0, 1.0, 0); }), "bins must be in [1,"));
    EXPECT_TRUE(contains(error_of([] { make_histogram(0.0, 1.0, -3); }), "got -3"));
    EXPECT_TRUE(contains(error_of([] { make_histogram(1.0, 1.0, 4); }), "lower < upper"));
    StatisticsOptions bad;
    bad.bins = 0;
    EXPECT_TRUE(contains(error_of([&] { validate_statistics_options(bad); }), "bins"));
    bad = {};
    bad.min_expected = 0.0;
    EXPECT_TRUE(contains(error_of([&] { validate_statistics_options(bad); }), "min_expected"));
    bad = {};
    bad.off_scalp_tolerance_cm = -1.0;
    EXPECT_TRUE(
        contains(error_of([&] { validate_statistics_options(bad); }), "off_scalp_tolerance_cm"));

    Histogram no_model = make_histogram(0.0, 1.0, 3);
    EXPECT_TRUE(contains(error_of([&] { chi_square_fit(no_model); }), "3 bins but 0 expected"));
    EXPECT_TRUE(contains(error_of([&] {
                             add_expected_counts(no_model, {0.5, 0.1, 0.0, 1.0}, 10.0, 0.0);
                         }),
                         "scale"));
    EXPECT_TRUE(contains(error_of([&] {
                             add_expected_counts(no_model, {0.5, 0.1, 0.0, 1.0}, -1.0);
                         }),
                         "draws"));

    HairStrands zero_key = strands_from({{{0, 0, 0}}}, {1.0f}, 0.0);
    EXPECT_TRUE(contains(error_of([&] { relative_length_histogram(zero_key, 0.9, 1.0, 10); }),
                         "key_length 0"));
}

TEST(HairStatistics, StrandsThatAreNotTheDocumentsAreRefusedNamingTheWisp)
{
    const Head head = make_sphere_head();
    const StyleDocument doc = three_wisp_style(head);
    HairStrands hair;
    generate_style(doc, head, hair);

    StyleDocument fewer = doc;
    fewer.wisps.pop_back();
    EXPECT_TRUE(contains(error_of([&] { style_statistics(fewer, head, hair); }),
                         "the strands hold 3 wisps, the document 2"));
    EXPECT_TRUE(contains(error_of([&] { wisp_statistics(fewer, head, hair, 12); }),
                         "the document has no wisp with id 12"));

    StyleDocument reordered = doc;
    std::swap(reordered.wisps[0], reordered.wisps[1]);
    EXPECT_TRUE(contains(error_of([&] { style_density(reordered, head, hair); }),
                         "wisps[0] has id 10 where the document has wisp 11"));

    StyleDocument reshaped = doc;
    reshaped.wisps[1].control_points[2].position += glm::dvec3(0.4, 0.0, 0.0);
    EXPECT_TRUE(contains(error_of([&] { wisp_offset_profile(reshaped, head, hair, 11); }),
                         "wisp 11 \"w11\" has a key strand"));

    StyleDocument sparser = doc;
    sparser.wisps[0].params.density = 100.0;
    EXPECT_TRUE(
        contains(error_of([&] { wisp_density(sparser, head, hair, 10); }), "wisp 10 \"w10\" has "));

    // Another seed draws other roots (and counts): the replay finds the first strand that moved.
    StatisticsOptions other;
    other.seed = doc.seed + 1;
    const std::string moved = error_of([&] { wisp_root_density_map(doc, head, hair, 10, other); });
    EXPECT_TRUE(contains(moved, "strands do not match the document")) << moved;
    EXPECT_TRUE(contains(moved, "wisp 10")) << moved;

    HairStrands not_generated = hair;
    not_generated.wisps[2].wisp_id = 99;
    EXPECT_TRUE(contains(error_of([&] { wisp_statistics(doc, head, not_generated, 12); }),
                         "the strands have no wisp with id 12"));
}
