#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "libhair/helpers.h"
#include "hair/analysis/comparison_export.h"
#include "hair/base/errors.h"
#include "hair/analysis/hair_compare.h"
#include "hair/io/hair_transform.h"
#include "hair/base/random.h"
#include "hair/generation/wisp_generator.h"

using namespace hair;
using hair::test::make_sphere_head;
using hair::test::make_wisp;

namespace {

// One polyline per entry, in one wisp range; lengths = the polylines' arc lengths.
HairStrands strands_from(const std::vector<std::vector<glm::dvec3>>& polylines)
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
    HairStrands::WispRange range;
    range.strand_count = static_cast<std::uint32_t>(polylines.size());
    h.wisps.push_back(range);
    compute_strand_lengths(h);
    return h;
}

// Strands of the given lengths (straight, along +Y from distinct roots).
HairStrands strands_of_lengths(const std::vector<double>& lengths)
{
    std::vector<std::vector<glm::dvec3>> lines;
    for (std::size_t s = 0; s < lengths.size(); ++s)
    {
        const glm::dvec3 root(static_cast<double>(s), 0.0, 0.0);
        lines.push_back({root, root + glm::dvec3(0.0, lengths[s], 0.0)});
    }
    return strands_from(lines);
}

// Two dense wisps on the top of the sphere head.
StyleDocument two_wisp_style(const Head& head, std::uint64_t seed, double density = 300.0)
{
    StyleDocument doc;
    doc.name = "compare test";
    doc.units = head.units();
    doc.scalp = head.scalp_triangles();
    doc.seed = seed;
    const auto& scalp = head.scalp_triangles();
    for (std::uint32_t k = 0; k < 2; ++k)
    {
        std::vector<std::uint32_t> triangles(scalp.begin() + 12 * k, scalp.begin() + 12 * k + 5);
        Wisp w = make_wisp(head, 7 + k, std::move(triangles), 5 + static_cast<int>(k));
        w.params.density = density;
        w.params.max_offset = 0.2;
        w.params.offset_growth = 0.05;
        doc.wisps.push_back(w);
    }
    return doc;
}

HairStrands generated(const Head& head, std::uint64_t seed, double density = 300.0)
{
    HairStrands h;
    generate_style(two_wisp_style(head, seed, density), head, h);
    return h;
}

// Brute force: for each strand of `from`, the strand of `to` with the least squared distance,
// the first one of equal distances.
void brute_force(const ResampledStrands& from, const ResampledStrands& to,
                 std::vector<std::uint32_t>& nearest, std::vector<double>& distance)
{
    nearest.assign(from.strand_count(), 0);
    distance.assign(from.strand_count(), 0.0);
    for (std::size_t s = 0; s < from.strand_count(); ++s)
    {
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t t = 0; t < to.strand_count(); ++t)
        {
            const double d = matched_squared_distance(from.strand(s), to.strand(t), from.samples);
            if (d < best)
            {
                best = d;
                nearest[s] = static_cast<std::uint32_t>(t);
            }
        }
        distance[s] = std::sqrt(best / from.samples);
    }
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

// ---- resampling and distances ----

TEST(HairCompare, ResamplingPlacesSamplesAtMatchedArcLengthFractions)
{
    // Length 4: chords of 1 and 3; K = 5 puts samples every unit of arc length.
    const HairStrands h =
        strands_from({{{0, 0, 0}, {1, 0, 0}, {1, 3, 0}}, {{2, 5, 1}}, {{3, 3, 3}, {3, 3, 3}}});
    const ResampledStrands r = resample_strands(h, 5);
    ASSERT_EQ(r.strand_count(), 3u);
    const std::vector<double> first = {0, 0, 0, 1, 0, 0, 1, 1, 0, 1, 2, 0, 1, 3, 0};
    EXPECT_EQ(std::vector<double>(r.strand(0), r.strand(0) + 15), first);
    // A single point and a strand of length 0 have every sample there.
    for (int i = 0; i < 5; ++i)
    {
        EXPECT_EQ(r.strand(1)[3 * i], 2.0);
        EXPECT_EQ(r.strand(1)[3 * i + 1], 5.0);
        EXPECT_EQ(r.strand(2)[3 * i + 2], 3.0);
    }
    EXPECT_DOUBLE_EQ(matched_rms_distance(r.strand(0), r.strand(0), 5), 0.0);
    // K = 2 is root and tip only.
    const ResampledStrands ends = resample_strands(h, 2);
    EXPECT_EQ(std::vector<double>(ends.strand(0), ends.strand(0) + 6),
              (std::vector<double>{0, 0, 0, 1, 3, 0}));
}

TEST(HairCompare, ASetComparedWithItselfIsZeroEverywhereWithFullCoverage)
{
    const Head head = make_sphere_head();
    const HairStrands h = generated(head, 23);
    ASSERT_GT(h.strand_count(), 500u);
    const HairComparison c = compare_hair(h, h, head);
    EXPECT_EQ(c.strands_a, h.strand_count());
    for (std::size_t s = 0; s < h.strand_count(); ++s)
    {
        ASSERT_EQ(c.distances.a_to_b.nearest[s], s);
        ASSERT_EQ(c.distances.a_to_b.distance[s], 0.0);
        ASSERT_EQ(c.distances.b_to_a.nearest[s], s);
    }
    EXPECT_EQ(c.distances.symmetric.count, 2 * h.strand_count());
    EXPECT_EQ(c.distances.symmetric.max, 0.0);
    EXPECT_EQ(c.distances.hausdorff, 0.0);
    EXPECT_EQ(c.lengths.absolute.ks_statistic, 0.0);
    EXPECT_EQ(c.lengths.absolute.ks_p_value, 1.0);
    EXPECT_EQ(c.lengths.absolute.wasserstein, 0.0);
    EXPECT_EQ(c.lengths.relative.ks_statistic, 0.0);
    EXPECT_EQ(c.lengths.relative.wasserstein, 0.0);
    EXPECT_EQ(c.coverage.jaccard, 1.0);
    EXPECT_GT(c.coverage.fraction_a, 0.0);
    EXPECT_EQ(c.coverage.fraction_a, c.coverage.fraction_b);
    EXPECT_EQ(c.coverage.fraction_both, c.coverage.fraction_a);
    EXPECT_EQ(c.coverage.off_scalp_a, 0u);
    EXPECT_EQ(c.coverage.triangles.size(), head.scalp_triangles().size());
    for (const TriangleCoverage& t : c.coverage.triangles)
    {
        EXPECT_EQ(t.roots_a, t.roots_b);
        EXPECT_EQ(t.density_difference, 0.0);
    }
}

TEST(HairCompare, ARigidShiftOfStraightStrandsIsAtDistanceExactlyTheShift)
{
    // Straight strands of several unevenly spaced points on a grid of spacing 2, with various
    // directions and lengths; every coordinate, and every coordinate moved by d, is a multiple of
    // 1/16 below 64, exact in float32. B is A moved by d, |d| < 1, so each strand's nearest is
    // its own copy.
    std::vector<std::vector<glm::dvec3>> lines;
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 5; ++j)
        {
            const glm::dvec3 root(2.0 * i, 0.5 * j, 2.0 * j);
            const glm::dvec3 dir(0.25 * (i % 3), 1.0, -0.125 * j);
            const int points = 2 + (i + j) % 5;
            std::vector<glm::dvec3> line;
            for (int k = 0; k < points; ++k)
                line.push_back(root + (0.25 * k * (k + 1) + 0.5 * i) * dir);
            lines.push_back(line);
        }
    const HairStrands a = strands_from(lines);
    HairStrands b = a;
    SimilarityTransform shift;
    shift.translation = {0.25, -0.125, 0.375};
    transform_strands(b, shift);
    const double d = glm::length(shift.translation);
    for (int k : {2, 7, 16})
    {
        CompareOptions options;
        options.samples = k;
        const StrandDistances r = strand_distances(a, b, options);
        for (std::size_t s = 0; s < a.strand_count(); ++s)
        {
            ASSERT_EQ(r.a_to_b.nearest[s], s) << "K " << k << " strand " << s;
            ASSERT_EQ(r.b_to_a.nearest[s], s);
            EXPECT_NEAR(r.a_to_b.distance[s], d, 1e-6 * d);
            EXPECT_NEAR(r.b_to_a.distance[s], d, 1e-6 * d);
        }
        EXPECT_NEAR(r.hausdorff, d, 1e-6 * d);
        EXPECT_NEAR(r.symmetric.median, d, 1e-6 * d);
    }
    // The lengths did not change.
    const LengthComparison l = length_comparison(a, b);
    EXPECT_LT(l.absolute.ks_statistic, 1e-12 + 1.0 / static_cast<double>(a.strand_count()));
    EXPECT_NEAR(l.absolute.wasserstein, 0.0, 1e-5);
}

TEST(HairCompare, NearestStrandsEqualBruteForceOnRandomSetsWithTiesToTheSmallerIndex)
{
    Random rng(20240611);
    auto random_set = [&](int count) {
        std::vector<std::vector<glm::dvec3>> lines;
        for (int s = 0; s < count; ++s)
        {
            glm::dvec3 p(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5));
            std::vector<glm::dvec3> line{p};
            const int points = 1 + static_cast<int>(rng.uniform() * 7.0);
            for (int k = 1; k < points; ++k)
            {
                p += glm::dvec3(rng.uniform(-1, 1), rng.uniform(0, 2), rng.uniform(-1, 1));
                line.push_back(p);
            }
            lines.push_back(line);
        }
        return lines;
    };
    auto lines_a = random_set(150);
    auto lines_b = random_set(120);
    // Ties: B holds copies of its strand 10 at 40 and 90, A holds copies of B's strand 10 and of
    // A's own strand 3.
    lines_b[40] = lines_b[10];
    lines_b[90] = lines_b[10];
    lines_a[77] = lines_b[10];
    lines_a[120] = lines_a[3];
    const HairStrands a = strands_from(lines_a), b = strands_from(lines_b);
    for (int k : {2, 5, 16})
    {
        const ResampledStrands ra = resample_strands(a, k), rb = resample_strands(b, k);
        std::vector<std::uint32_t> expected_nearest;
        std::vector<double> expected_distance;
        brute_force(ra, rb, expected_nearest, expected_distance);
        const NearestStrands ab = nearest_strands(ra, rb);
        EXPECT_EQ(ab.nearest, expected_nearest) << "K " << k;
        EXPECT_EQ(ab.distance, expected_distance) << "K " << k;
        EXPECT_EQ(ab.nearest[77], 10u);
        EXPECT_EQ(ab.distance[77], 0.0);
        brute_force(rb, ra, expected_nearest, expected_distance);
        const NearestStrands ba = nearest_strands(rb, ra, 1);
        EXPECT_EQ(ba.nearest, expected_nearest) << "K " << k;
        EXPECT_EQ(ba.distance, expected_distance) << "K " << k;
        for (std::uint32_t s : {10u, 40u, 90u})
            EXPECT_EQ(ba.nearest[s], 77u);
        // A against itself: its own index, and the duplicate finds the first copy.
        const NearestStrands aa = nearest_strands(ra, ra, 3);
        EXPECT_EQ(aa.nearest[120], 3u);
        EXPECT_EQ(aa.nearest[3], 3u);
        EXPECT_EQ(aa.nearest[50], 50u);
    }
}

TEST(HairCompare, NearestStrandsOfTwoGeneratedSeedsEqualBruteForceForAnyThreadCount)
{
    // Hair is far from uniform in 3K dimensions (wisps, neighbouring roots): the tree prunes a
    // lot here, and must still give the brute-force answer.
    const Head head = make_sphere_head();
    const HairStrands a = generated(head, 23), b = generated(head, 24);
    const ResampledStrands ra = resample_strands(a, 16), rb = resample_strands(b, 16);
    std::vector<std::uint32_t> expected_nearest;
    std::vector<double> expected_distance;
    brute_force(ra, rb, expected_nearest, expected_distance);
    for (int threads : {1, 2, 5})
    {
        const NearestStrands ab = nearest_strands(ra, rb, threads);
        EXPECT_EQ(ab.nearest, expected_nearest) << threads << " threads";
        EXPECT_EQ(ab.distance, expected_distance) << threads << " threads";
    }
    // Another seed: the same wisps, other roots and offsets: near, but not at 0.
    const NearestStrands ab = nearest_strands(ra, rb);
    EXPECT_GT(ab.summary.mean, 0.01);
    EXPECT_LT(ab.summary.mean, 0.5);
}

TEST(HairCompare, DistanceSummaryQuantilesInterpolateBetweenSortedValues)
{
    const DistanceSummary s = summarize_distances({7, 3, 10, 1, 5, 9, 2, 8, 4, 6});
    EXPECT_EQ(s.count, 10u);
    EXPECT_DOUBLE_EQ(s.mean, 5.5);
    EXPECT_DOUBLE_EQ(s.median, 5.5);
    EXPECT_DOUBLE_EQ(s.p90, 9.1);
    EXPECT_DOUBLE_EQ(s.p95, 9.55);
    EXPECT_EQ(s.max, 10.0);
    const DistanceSummary one = summarize_distances({0.25});
    EXPECT_EQ(one.median, 0.25);
    EXPECT_EQ(one.p95, 0.25);
    const DistanceSummary none = summarize_distances({});
    EXPECT_EQ(none.count, 0u);
    EXPECT_TRUE(std::isnan(none.mean));
    EXPECT_TRUE(std::isnan(none.max));
}

// ---- length distributions ----

TEST(HairCompare, KolmogorovSmirnovAndWassersteinOfTinySamplesAreTheHandComputedValues)
{
    // F_A steps 1/3 at 1, 2, 3; F_B 1/2 at 2, 4: |F_A - F_B| = 1/3 on [1, 2), 1/6 on [2, 3),
    // 1/2 on [3, 4): D = 1/2, W = 1/3 + 1/6 + 1/2 = 1.
    const DistributionDistance d = distribution_distance({3, 1, 2}, {4, 2});
    EXPECT_EQ(d.count_a, 3u);
    EXPECT_EQ(d.count_b, 2u);
    EXPECT_DOUBLE_EQ(d.ks_statistic, 0.5);
    EXPECT_DOUBLE_EQ(d.wasserstein, 1.0);
    // lambda = sqrt(3 * 2 / 5) / 2; Q by the alternating series summed to 400 terms.
    EXPECT_NEAR(d.ks_p_value, 0.925085680994174, 1e-12);
    // Ties step together: F_A = 2/3, F_B = 1/3 at 1, both 1 at 2.
    const DistributionDistance ties = distribution_distance({1, 1, 2}, {2, 1, 2});
    EXPECT_DOUBLE_EQ(ties.ks_statistic, 1.0 / 3.0);
    EXPECT_DOUBLE_EQ(ties.wasserstein, 1.0 / 3.0);
    // A shift by c moves the earth by c.
    const DistributionDistance shifted = distribution_distance({0, 1, 2, 3}, {0.5, 1.5, 2.5, 3.5});
    EXPECT_DOUBLE_EQ(shifted.ks_statistic, 0.25);
    EXPECT_DOUBLE_EQ(shifted.wasserstein, 0.5);
    const DistributionDistance same = distribution_distance({2, 1, 2}, {1, 2, 2});
    EXPECT_EQ(same.ks_statistic, 0.0);
    EXPECT_EQ(same.ks_p_value, 1.0);
    EXPECT_EQ(same.wasserstein, 0.0);
    // Disjoint samples: D = 1.
    EXPECT_EQ(distribution_distance({1, 2}, {3, 4, 5}).ks_statistic, 1.0);
}

TEST(HairCompare, KolmogorovSurvivalMatchesItsSeriesOnBothSidesOfTheSwitch)
{
    // Reference: 2 sum_{k=1}^{399} (-1)^(k-1) exp(-2 k^2 lambda^2) in double.
    const std::vector<std::pair<double, double>> reference = {
        {0.3, 0.9999906941986655},
        {0.5, 0.9639452436648751},
        {1.0, 0.26999967167735456},
        {1.17, 0.12939004218561884},
        {1.19, 0.11774229287977167},
        {1.36, 0.049485876755377876},
        {2.0, 0.0006709252557796953},
        {3.0, 3.045995948942526e-08},
        // At the switch between the two series, and just below it.
        {1.18, 0.1234538094297657},
        {1.179999999, 0.1234538100120561}};
    for (const auto& [lambda, q] : reference)
        EXPECT_NEAR(kolmogorov_survival(lambda), q, 1e-14) << "lambda " << lambda;
    EXPECT_EQ(kolmogorov_survival(0.0), 1.0);
    EXPECT_EQ(kolmogorov_survival(-1.0), 1.0);
    EXPECT_EQ(kolmogorov_survival(40.0), 0.0);
}

TEST(HairCompare, LengthComparisonOfHandBuiltStrandsInHeadUnitsAndRelativeToEachMean)
{
    const HairStrands a = strands_of_lengths({1, 2, 3}), b = strands_of_lengths({2, 4});
    const LengthComparison l = length_comparison(a, b);
    EXPECT_DOUBLE_EQ(l.a.mean, 2.0);
    EXPECT_DOUBLE_EQ(l.b.mean, 3.0);
    EXPECT_DOUBLE_EQ(l.b.sd, 1.0);
    EXPECT_DOUBLE_EQ(l.absolute.ks_statistic, 0.5);
    EXPECT_DOUBLE_EQ(l.absolute.wasserstein, 1.0);
    // Relative: {1/2, 1, 3/2} against {2/3, 4/3}: gaps 1/3, 1/6, 1/6, 1/3 over widths 1/6, 1/3,
    // 1/3, 1/6: D = 1/3, W = 4/18.
    EXPECT_DOUBLE_EQ(l.relative.ks_statistic, 1.0 / 3.0);
    EXPECT_NEAR(l.relative.wasserstein, 2.0 / 9.0, 1e-15);
    // A scaled copy has the same relative distribution.
    const LengthComparison scaled = length_comparison(a, strands_of_lengths({2, 4, 6}));
    EXPECT_DOUBLE_EQ(scaled.absolute.wasserstein, 2.0);
    EXPECT_EQ(scaled.relative.ks_statistic, 0.0);
    EXPECT_EQ(scaled.relative.wasserstein, 0.0);
    // Zero lengths have no relative distribution.
    const HairStrands points = strands_from({{{0, 0, 0}}, {{1, 0, 0}}});
    const LengthComparison none = length_comparison(a, points);
    EXPECT_DOUBLE_EQ(none.absolute.wasserstein, 2.0);
    EXPECT_TRUE(std::isnan(none.relative.ks_statistic));
    EXPECT_TRUE(std::isnan(none.relative.wasserstein));
}

// ---- root coverage ----

TEST(HairCompare, TwoDisjointHalvesOfTheScalpCoverHalfEachAndNothingInCommon)
{
    const Head head = make_sphere_head();
    const TriangleMesh& m = head.mesh();
    std::vector<std::vector<glm::dvec3>> left, right;
    double left_area = 0.0, right_area = 0.0;
    std::uint32_t above = 0;
    for (std::uint32_t t : head.scalp_triangles())
    {
        const glm::dvec3 c = triangle_centroid(m, t);
        const std::vector<glm::dvec3> line{c, c + glm::normalize(c)};
        if (c.x < 0.0)
        {
            left.push_back(line);
            left_area += head.triangle_areas()[t];
            above = t;
        }
        else
        {
            right.push_back(line);
            right.push_back(line); // two roots a triangle
            right_area += head.triangle_areas()[t];
        }
    }
    // One more root of A, 1 cm above one of its triangles: off the scalp, still counted there.
    const glm::dvec3 c = triangle_centroid(m, above);
    left.push_back({c + glm::normalize(c), c + 2.0 * glm::normalize(c)});
    const HairStrands a = strands_from(left), b = strands_from(right);
    const RootCoverage r = root_coverage(a, b, head);
    const double scalp = head.scalp_area_cm2();
    EXPECT_NEAR(r.scalp_area_cm2, scalp, 1e-9 * scalp);
    EXPECT_NEAR(r.covered_a_cm2, left_area, 1e-9 * scalp);
    EXPECT_NEAR(r.covered_b_cm2, right_area, 1e-9 * scalp);
    EXPECT_EQ(r.covered_both_cm2, 0.0);
    EXPECT_NEAR(r.covered_either_cm2, scalp, 1e-9 * scalp);
    EXPECT_NEAR(r.fraction_a + r.fraction_b, 1.0, 1e-12);
    EXPECT_GT(r.fraction_a, 0.3);
    EXPECT_GT(r.fraction_b, 0.3);
    EXPECT_EQ(r.fraction_both, 0.0);
    EXPECT_EQ(r.jaccard, 0.0);
    EXPECT_EQ(r.roots_a, a.strand_count());
    EXPECT_EQ(r.roots_b, b.strand_count());
    EXPECT_EQ(r.off_scalp_a, 1u);
    EXPECT_EQ(r.off_scalp_b, 0u);
    EXPECT_NEAR(r.max_root_distance_a, 1.0, 1e-5);
    ASSERT_EQ(r.triangles.size(), head.scalp_triangles().size());
    for (const TriangleCoverage& t : r.triangles)
    {
        const bool is_left = triangle_centroid(m, t.triangle).x < 0.0;
        ASSERT_EQ(t.roots_a, is_left ? (t.triangle == above ? 2u : 1u) : 0u) << t.triangle;
        ASSERT_EQ(t.roots_b, is_left ? 0u : 2u);
        EXPECT_DOUBLE_EQ(t.density_a, t.roots_a / t.area_cm2);
        const double difference = static_cast<double>(t.roots_a) - static_cast<double>(t.roots_b);
        EXPECT_DOUBLE_EQ(t.density_difference, difference / t.area_cm2);
    }
    // A against all of it: the Jaccard index is A's share of the scalp.
    HairStrands all = strands_from([&] {
        auto lines = left;
        lines.insert(lines.end(), right.begin(), right.end());
        return lines;
    }());
    const RootCoverage half = root_coverage(a, all, head);
    EXPECT_NEAR(half.jaccard, left_area / scalp, 1e-12);
    EXPECT_NEAR(half.fraction_both, half.fraction_a, 1e-15);
}

// ---- point match ----

namespace {

// Straight strands along +Y of `length`, from roots 10 cm apart along X (far beyond any threshold
// from each other), each with `points` evenly spaced points, moved by `shift`.
HairStrands parallel_strands(int count, double length, int points, glm::dvec3 shift = {})
{
    std::vector<std::vector<glm::dvec3>> lines;
    for (int s = 0; s < count; ++s)
    {
        std::vector<glm::dvec3> line;
        for (int k = 0; k < points; ++k)
            line.push_back(glm::dvec3(10.0 * s, length * k / (points - 1), 0.0) + shift);
        lines.push_back(line);
    }
    return strands_from(lines);
}

CompareOptions
match_options(double spacing_cm,
              std::vector<PointMatchThreshold> thresholds = default_point_match_thresholds())
{
    CompareOptions options;
    options.point_match = PointMatchOptions{spacing_cm, std::move(thresholds)};
    return options;
}

const LengthUnit cm{"cm", 1.0};

// The counts by brute force, with the test of the header: |a - b|^2 <= d^2 in double (summed
// x, y, then z) and t_a . t_b >= cos(theta), any direction where one is 0 0 0.
std::vector<std::uint64_t> brute_force_matches(const DirectedPoints& from, const DirectedPoints& to,
                                               const std::vector<PointMatchThreshold>& thresholds)
{
    std::vector<std::uint64_t> counts(thresholds.size(), 0);
    for (std::size_t i = 0; i < from.size(); ++i)
    {
        const float* p = from.positions.data() + 3 * i;
        const float* t = from.directions.data() + 3 * i;
        std::vector<bool> matched(thresholds.size(), false);
        for (std::size_t j = 0; j < to.size(); ++j)
        {
            const float* q = to.positions.data() + 3 * j;
            const float* u = to.directions.data() + 3 * j;
            const double dx = double{p[0]} - q[0], dy = double{p[1]} - q[1],
                         dz = double{p[2]} - q[2];
            const double d2 = (dx * dx + dy * dy) + dz * dz;
            const bool none =
                (t[0] == 0 && t[1] == 0 && t[2] == 0) || (u[0] == 0 && u[1] == 0 && u[2] == 0);
            const double dot = (double{t[0]} * u[0] + double{t[1]} * u[1]) + double{t[2]} * u[2];
            for (std::size_t k = 0; k < thresholds.size(); ++k)
            {
                const double d = thresholds[k].distance_cm;
                if (d2 <= d * d &&
                    (none || thresholds[k].angle_deg >= 180.0 ||
                     dot >= std::cos(thresholds[k].angle_deg * std::numbers::pi / 180.0)))
                    matched[k] = true;
            }
        }
        for (std::size_t k = 0; k < thresholds.size(); ++k)
            counts[k] += matched[k] ? 1 : 0;
    }
    return counts;
}

void expect_direction(const DirectedPoints& p, std::size_t i, glm::dvec3 expected)
{
    const glm::dvec3 unit = glm::length(expected) > 0.0 ? glm::normalize(expected) : expected;
    for (int a = 0; a < 3; ++a)
        EXPECT_FLOAT_EQ(p.directions[3 * i + a], static_cast<float>(unit[a]))
            << "point " << i << " axis " << a;
}

} // namespace

TEST(HairCompare, DirectedPointsLieAtFixedArcLengthsWithCentralDifferenceTangents)
{
    // Length 4: chords of 1 (along X) and 3 (along Y); one lone point; a strand of length 0.
    const HairStrands h =
        strands_from({{{0, 0, 0}, {1, 0, 0}, {1, 3, 0}}, {{2, 5, 1}}, {{3, 3, 3}, {3, 3, 3}}});
    // Spacing 1: x_j = p(j), j = 0 .. 4 (4 divides evenly: the tip is the last point).
    const DirectedPoints one = directed_points(h, 1.0);
    ASSERT_EQ(one.size(), 5u + 1u + 1u);
    EXPECT_EQ(std::vector<float>(one.positions.begin(), one.positions.begin() + 15),
              (std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 1, 2, 0, 1, 3, 0}));
    expect_direction(one, 0, {1, 0, 0}); // x_1 - x_0
    expect_direction(one, 1, {1, 1, 0}); // x_2 - x_0, round the corner
    expect_direction(one, 2, {0, 2, 0}); // x_3 - x_1
    expect_direction(one, 4, {0, 1, 0}); // the tip - x_3
    expect_direction(one, 5, {0, 0, 0}); // one point: no direction
    expect_direction(one, 6, {0, 0, 0}); // length 0: one point, no direction
    EXPECT_EQ(std::vector<float>(one.positions.begin() + 15, one.positions.end()),
              (std::vector<float>{2, 5, 1, 3, 3, 3}));
    // Spacing 1.5: floor(4 / 1.5) + 1 = 3 points at 0, 1.5, 3; the tip only ends the last
    // difference.
    const DirectedPoints wide = directed_points(h, 1.5);
    ASSERT_EQ(wide.size(), 3u + 1u + 1u);
    EXPECT_EQ(std::vector<float>(wide.positions.begin(), wide.positions.begin() + 9),
              (std::vector<float>{0, 0, 0, 1, 0.5f, 0, 1, 2, 0}));
    expect_direction(wide, 0, {1, 0.5, 0});
    expect_direction(wide, 1, {1, 2, 0});
    expect_direction(wide, 2, {0, 2.5, 0}); // tip (1, 3, 0) - x_1
    // Spacing 0: the strands' own points, differences of the neighbouring points.
    const DirectedPoints own = directed_points(h, 0.0);
    ASSERT_EQ(own.size(), 3u + 1u + 2u);
    EXPECT_EQ(std::vector<float>(own.positions.begin(), own.positions.begin() + 9),
              (std::vector<float>{0, 0, 0, 1, 0, 0, 1, 3, 0}));
    expect_direction(own, 0, {1, 0, 0});
    expect_direction(own, 1, {1, 3, 0});
    expect_direction(own, 2, {0, 3, 0});
    expect_direction(own, 4, {0, 0, 0});
    expect_direction(own, 5, {0, 0, 0});
    // A spacing longer than the strand: the root alone, pointing at the tip.
    const DirectedPoints sparse = directed_points(h, 10.0);
    ASSERT_EQ(sparse.size(), 3u);
    expect_direction(sparse, 0, {1, 3, 0});
}

TEST(HairCompare, PointMatchOfASetWithItselfIsOneAtEveryThreshold)
{
    const Head head = make_sphere_head();
    const HairStrands h = generated(head, 23);
    for (const double spacing : {0.2, 0.0})
    {
        const PointMatch m = point_match(h, h, head.units(), match_options(spacing));
        EXPECT_EQ(m.points_a, m.points_b);
        if (spacing == 0.0)
        {
            EXPECT_EQ(m.points_a, h.point_count());
        }
        ASSERT_EQ(m.scores.size(), 3u);
        for (const PointMatchScore& s : m.scores)
        {
            EXPECT_EQ(s.matched_a, m.points_a);
            EXPECT_EQ(s.matched_b, m.points_b);
            EXPECT_EQ(s.precision, 1.0);
            EXPECT_EQ(s.recall, 1.0);
            EXPECT_EQ(s.f1, 1.0);
        }
        EXPECT_EQ(m.scores[1].threshold, (PointMatchThreshold{0.3, 30.0}));
    }
}

TEST(HairCompare, PointMatchOfAShiftedSetIsZeroBeyondTheDistanceAndOneWithinIt)
{
    // 12 straight strands of length 6, at spacing 0.2 cm 31 points each; B is A moved sideways
    // (along Z, across the strands), so each point's nearest point of B is its own copy, exactly
    // the shift away, in the same direction.
    const HairStrands a = parallel_strands(12, 6.0, 7);
    const auto scores_for = [&](double dz) {
        const HairStrands b = parallel_strands(12, 6.0, 7, {0.0, 0.0, dz});
        return point_match(a, b, cm, match_options(0.2)).scores;
    };
    // d / 2 of the smallest distance: every point matches at every threshold.
    for (const PointMatchScore& s : scores_for(0.1))
    {
        EXPECT_EQ(s.precision, 1.0);
        EXPECT_EQ(s.recall, 1.0);
        EXPECT_EQ(s.f1, 1.0);
    }
    // Beyond the largest distance (0.4 cm): nothing matches.
    for (const PointMatchScore& s : scores_for(0.45))
    {
        EXPECT_EQ(s.matched_a, 0u);
        EXPECT_EQ(s.matched_b, 0u);
        EXPECT_EQ(s.f1, 0.0);
    }
    // 0.25 cm: beyond 2 mm, within 3 and 4 mm.
    const std::vector<PointMatchScore> between = scores_for(0.25);
    EXPECT_EQ(between[0].f1, 0.0);
    EXPECT_EQ(between[1].f1, 1.0);
    EXPECT_EQ(between[2].f1, 1.0);
    // Along the strands instead, by half the spacing: every point of either set is 0.1 cm from a
    // point of the other (B's last point, at y = 6.1, from A's tip), in the same direction.
    const HairStrands along = parallel_strands(12, 6.0, 7, {0.0, 0.1, 0.0});
    for (const PointMatchScore& s : point_match(a, along, cm, match_options(0.2)).scores)
        EXPECT_EQ(s.f1, 1.0);
}

TEST(HairCompare, PointMatchRefusesDirectionsTurnedBeyondTheAngleEvenWhenThePointsCoincide)
{
    // The same polylines traced from the other end: every point of B lies on A (the spacing
    // divides the length, so the points coincide), but every direction is reversed.
    const HairStrands a = parallel_strands(5, 4.0, 9);
    std::vector<std::vector<glm::dvec3>> reversed;
    for (int s = 0; s < 5; ++s)
        reversed.push_back({{10.0 * s, 4.0, 0.0}, {10.0 * s, 0.0, 0.0}});
    const HairStrands b = strands_from(reversed);
    const PointMatch m = point_match(a, b, cm, match_options(0.25));
    EXPECT_EQ(m.points_a, 5u * 17u);
    EXPECT_EQ(m.points_b, 5u * 17u);
    for (const PointMatchScore& s : m.scores)
    {
        EXPECT_EQ(s.matched_a, 0u);
        EXPECT_EQ(s.matched_b, 0u);
    }
    // With theta = 180 degrees the directions do not matter: all match.
    const PointMatch any = point_match(a, b, cm, match_options(0.25, {{0.2, 180.0}}));
    EXPECT_EQ(any.scores[0].f1, 1.0);

    // B turned 35 degrees about each root, within the X-Y plane: its points near the root are
    // within d of A's but 35 degrees off, so they match at 40 degrees and not at 20 or 30.
    std::vector<std::vector<glm::dvec3>> turned;
    const double angle = 35.0 * std::numbers::pi / 180.0;
    for (int s = 0; s < 5; ++s)
        turned.push_back(
            {{10.0 * s, 0.0, 0.0}, {10.0 * s + 4.0 * std::sin(angle), 4.0 * std::cos(angle), 0.0}});
    const PointMatch t = point_match(a, strands_from(turned), cm, match_options(0.25));
    EXPECT_EQ(t.scores[0].matched_a, 0u);
    EXPECT_EQ(t.scores[1].matched_a, 0u);
    EXPECT_EQ(t.scores[0].matched_b, 0u);
    EXPECT_EQ(t.scores[1].matched_b, 0u);
    // At 40 degrees and 4 mm the points j = 0, 1, 2 (0, 0.25 and 0.5 cm from the root) of each
    // strand are 0, 0.150 and 0.301 cm from the other's nearest point, j = 3 already 0.445: 3 a
    // strand, both ways (the two strands mirror each other).
    EXPECT_EQ(t.scores[2].matched_a, 5u * 3u);
    EXPECT_EQ(t.scores[2].matched_b, 5u * 3u);
}

TEST(HairCompare, PointMatchOfAHalfSubsetHasPrecisionOneAndRecallOneHalf)
{
    // B: 40 straight strands of the same length; A: every other one of them.
    const HairStrands b = parallel_strands(40, 5.0, 6);
    std::vector<std::vector<glm::dvec3>> half;
    for (int s = 0; s < 40; s += 2)
        half.push_back({{10.0 * s, 0.0, 0.0}, {10.0 * s, 5.0, 0.0}});
    const HairStrands a = strands_from(half);
    const PointMatch m = point_match(a, b, cm, match_options(0.2));
    EXPECT_EQ(m.points_b, 2 * m.points_a);
    EXPECT_EQ(m.points_a, 20u * 26u); // floor(5 / 0.2) + 1 = 26 a strand
    for (const PointMatchScore& s : m.scores)
    {
        EXPECT_EQ(s.matched_a, m.points_a);
        EXPECT_EQ(s.matched_b, m.points_a);
        EXPECT_EQ(s.precision, 1.0);
        EXPECT_EQ(s.recall, 0.5);
        EXPECT_DOUBLE_EQ(s.f1, 2.0 / 3.0);
    }
}

TEST(HairCompare, PointMatchOfAStrandAndAShorterNeighbourIsTheClosedForm)
{
    // A: one strand of length 10 along Y; B: one of length 4, 0.1 cm beside it. At spacing 1, A
    // has 11 points and B 5; A's points y = 0 .. 4 are 0.1 from B's, y = 5 is sqrt(1.01) away.
    // P = 5 / 11, R = 1, F1 = 2 P / (P + 1) = 10 / 16.
    const HairStrands a = strands_from({{{0, 0, 0}, {0, 10, 0}}});
    const HairStrands b = strands_from({{{0, 0, 0.1}, {0, 4, 0.1}}});
    const PointMatch m = point_match(a, b, cm, match_options(1.0, {{0.2, 20.0}, {1.5, 1.0}}));
    EXPECT_EQ(m.spacing_cm, 1.0);
    EXPECT_EQ(m.points_a, 11u);
    EXPECT_EQ(m.points_b, 5u);
    EXPECT_EQ(m.scores[0].matched_a, 5u);
    EXPECT_EQ(m.scores[0].matched_b, 5u);
    EXPECT_EQ(m.scores[0].precision, 5.0 / 11.0);
    EXPECT_EQ(m.scores[0].recall, 1.0);
    EXPECT_DOUBLE_EQ(m.scores[0].f1, 10.0 / 16.0);
    // d = 1.5: A's y = 5 (sqrt(1.01) from B's tip) matches too, y = 6 (sqrt(4.01)) does not.
    EXPECT_EQ(m.scores[1].matched_a, 6u);
    EXPECT_DOUBLE_EQ(m.scores[1].f1, 2.0 * (6.0 / 11.0) / (6.0 / 11.0 + 1.0));
}

TEST(HairCompare, PointsWithoutADirectionMatchByDistanceAlone)
{
    // B: a lone point (no direction) 0.1 cm beside A's point y = 2, and a strand of length 0 far
    // away. At spacing 1, A's 5 points: only y = 2 is within 0.2 cm of B's lone point.
    const HairStrands a = strands_from({{{0, 0, 0}, {0, 4, 0}}});
    const HairStrands b = strands_from({{{0.1, 2, 0}}, {{50, 0, 0}, {50, 0, 0}}});
    for (const double angle : {20.0, 0.0})
    {
        const PointMatch m = point_match(a, b, cm, match_options(1.0, {{0.2, angle}}));
        EXPECT_EQ(m.points_a, 5u);
        EXPECT_EQ(m.points_b, 2u);
        EXPECT_EQ(m.scores[0].matched_a, 1u) << angle;
        EXPECT_EQ(m.scores[0].matched_b, 1u) << angle;
        // Both ways round.
        const PointMatch r = point_match(b, a, cm, match_options(1.0, {{0.2, angle}}));
        EXPECT_EQ(r.scores[0].matched_a, 1u) << angle;
        EXPECT_EQ(r.scores[0].matched_b, 1u) << angle;
    }
}

TEST(HairCompare, PointMatchCountsEqualBruteForceForAnyThreadCountAndInAnyUnit)
{
    const Head head = make_sphere_head();
    const HairStrands a = generated(head, 23, 8.0), b = generated(head, 99, 8.0);
    ASSERT_GT(a.strand_count(), 10u);
    // Thresholds about the offsets between two seeds (max_offset 0.2 cm), so that the counts are
    // neither 0 nor all.
    const std::vector<PointMatchThreshold> thresholds = {
        {0.05, 10.0}, {0.1, 5.0}, {0.2, 20.0}, {0.3, 180.0}};
    CompareOptions options = match_options(0.2, thresholds);
    const PointMatch m = point_match(a, b, head.units(), options);
    const DirectedPoints pa = directed_points(a, 0.2), pb = directed_points(b, 0.2);
    EXPECT_EQ(m.points_a, pa.size());
    const std::vector<std::uint64_t> ma = brute_force_matches(pa, pb, thresholds);
    const std::vector<std::uint64_t> mb = brute_force_matches(pb, pa, thresholds);
    bool between = false;
    for (std::size_t k = 0; k < thresholds.size(); ++k)
    {
        EXPECT_EQ(m.scores[k].matched_a, ma[k]) << k;
        EXPECT_EQ(m.scores[k].matched_b, mb[k]) << k;
        between = between || (ma[k] > 0 && ma[k] < pa.size());
    }
    EXPECT_TRUE(between) << "the thresholds should leave some points unmatched";
    for (const int threads : {1, 3})
    {
        options.threads = threads;
        const PointMatch t = point_match(a, b, head.units(), options);
        for (std::size_t k = 0; k < thresholds.size(); ++k)
        {
            EXPECT_EQ(t.scores[k].matched_a, m.scores[k].matched_a);
            EXPECT_EQ(t.scores[k].matched_b, m.scores[k].matched_b);
        }
    }
    // Parallel strands in mm with the thresholds in cm: 0.25 cm = 2.5 mm apart matches at 3 mm
    // and 4 mm, not at 2 mm, as in cm.
    const HairStrands ma_mm = parallel_strands(6, 60.0, 7);
    const HairStrands mb_mm = parallel_strands(6, 60.0, 7, {0.0, 0.0, 2.5});
    const PointMatch mm = point_match(ma_mm, mb_mm, make_length_unit("mm"), match_options(0.2));
    EXPECT_EQ(mm.points_a, 6u * 31u); // 60 mm every 2 mm
    EXPECT_EQ(mm.scores[0].f1, 0.0);
    EXPECT_EQ(mm.scores[1].f1, 1.0);
    EXPECT_EQ(mm.scores[2].f1, 1.0);
}

TEST(HairCompare, PointMatchOptionsAreCheckedAndNameWhatIsWrong)
{
    const HairStrands good = parallel_strands(2, 1.0, 2);
    const auto error = [&](const PointMatchOptions& o) {
        CompareOptions options;
        options.point_match = o;
        return error_of([&] { point_match(good, good, cm, options); });
    };
    EXPECT_TRUE(contains(error({-0.1, default_point_match_thresholds()}),
                         "point_match.spacing_cm must be finite and >= 0"));
    EXPECT_TRUE(
        contains(error({std::numeric_limits<double>::infinity(), {{0.2, 20.0}}}), "spacing_cm"));
    EXPECT_TRUE(contains(error({0.2, {}}), "thresholds must hold 1 to 16"));
    EXPECT_TRUE(contains(error({0.2, std::vector<PointMatchThreshold>(17)}), "got 17"));
    EXPECT_TRUE(contains(error({0.2, {{0.2, 20.0}, {0.0, 20.0}}}),
                         "thresholds[1].distance_cm must be finite and > 0, got 0"));
    EXPECT_TRUE(contains(error({0.2, {{0.2, 181.0}}}),
                         "thresholds[0].angle_deg must be in [0, 180], got 181"));
    EXPECT_TRUE(contains(error({0.2, {{0.2, std::nan("")}}}), "angle_deg"));
    CompareOptions none;
    none.point_match.reset();
    EXPECT_TRUE(contains(error_of([&] { point_match(good, good, cm, none); }),
                         "options.point_match is empty"));
    // compare_hair checks them with the other options.
    const Head head = make_sphere_head();
    CompareOptions bad;
    bad.point_match->thresholds[2].angle_deg = -1.0;
    EXPECT_TRUE(contains(error_of([&] { compare_hair(good, good, head, bad); }),
                         "thresholds[2].angle_deg"));
    // Too fine a spacing is refused before anything is allocated, naming the set and the count.
    const HairStrands long_hair = parallel_strands(2, 1000.0, 2);
    CompareOptions fine = match_options(1e-5);
    const std::string too_many = error_of([&] { point_match(long_hair, good, cm, fine); });
    EXPECT_TRUE(contains(too_many, "A: the point match's spacing of 1e-05 cm makes more than "
                                   "100000000 points"))
        << too_many;
    EXPECT_TRUE(contains(too_many, "choose a larger spacing"));
    EXPECT_TRUE(contains(error_of([&] { directed_points(good, -1.0); }),
                         "spacing must be finite and >= 0"));
    EXPECT_TRUE(contains(error_of([&] {
                             point_match(good, good, LengthUnit{"odd", 0.0});
                         }),
                         "cm_per_unit"));
    const HairStrands empty;
    EXPECT_TRUE(contains(error_of([&] { point_match(good, empty, cm); }), "B: has no strands"));
}

// ---- the bundle, files, determinism, errors ----

TEST(HairCompare, BundleEqualsTheSingleFiguresAndIsTheSameForAnyThreadCount)
{
    const Head head = make_sphere_head();
    const HairStrands a = generated(head, 23), b = generated(head, 99, 200.0);
    CompareOptions one;
    one.threads = 1;
    one.samples = 8;
    CompareOptions three = one;
    three.threads = 3;
    const HairComparison c1 = compare_hair(a, b, head, one);
    const HairComparison c3 = compare_hair(a, b, head, three);
    const ComparisonSources sources;
    // Thread counts are not written; every figure is.
    EXPECT_EQ(comparison_json(c1, sources), comparison_json(c3, sources));
    EXPECT_EQ(comparison_csv(c1), comparison_csv(c3));
    const StrandDistances d = strand_distances(a, b, one);
    EXPECT_EQ(c1.distances.a_to_b.nearest, d.a_to_b.nearest);
    EXPECT_EQ(c1.distances.b_to_a.distance, d.b_to_a.distance);
    EXPECT_EQ(c1.distances.hausdorff, std::max(d.a_to_b.summary.max, d.b_to_a.summary.max));
    EXPECT_EQ(c1.lengths.absolute.ks_statistic, length_comparison(a, b).absolute.ks_statistic);
    EXPECT_EQ(c1.coverage.jaccard, root_coverage(a, b, head).jaccard);
    EXPECT_EQ(c1.units, head.units());
    EXPECT_EQ(c1.strands_b, b.strand_count());
    EXPECT_EQ(c1.points_a, a.point_count());
    // B is sparser, but both cover every triangle of the two wisps (over 100 roots each).
    double wisp_area = 0.0;
    for (std::size_t k = 0; k < 5; ++k)
        wisp_area += head.triangle_areas()[head.scalp_triangles()[k]] +
                     head.triangle_areas()[head.scalp_triangles()[12 + k]];
    EXPECT_NEAR(c1.coverage.covered_both_cm2, wisp_area, 1e-12 * wisp_area);
    EXPECT_EQ(c1.coverage.jaccard, 1.0);
}

TEST(HairCompare, ProgressRisesToOneCancelStopsWithATypedErrorAndTheFiguresDoNotDependOnIt)
{
    const Head head = make_sphere_head();
    // Enough strands for several blocks of nearest-strand queries in each direction.
    const HairStrands a = generated(head, 23, 200.0), b = generated(head, 99, 150.0);
    ASSERT_GT(b.strand_count(), 2u * 256u);
    CompareOptions plain;
    plain.samples = 8;
    const HairComparison without = compare_hair(a, b, head, plain);

    std::vector<double> reported;
    CompareOptions watched = plain;
    watched.progress = [&](double f) {
        reported.push_back(f);
        return true;
    };
    const HairComparison with = compare_hair(a, b, head, watched);
    const ComparisonSources sources;
    EXPECT_EQ(comparison_json(with, sources), comparison_json(without, sources));
    EXPECT_EQ(comparison_csv(with), comparison_csv(without));
    EXPECT_FALSE(with.options.progress); // not kept past the call
    const auto rises_to_one = [](const std::vector<double>& fractions) {
        ASSERT_GE(fractions.size(), 6u);
        EXPECT_EQ(fractions.front(), 0.0);
        EXPECT_EQ(fractions.back(), 1.0);
        EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
    };
    rises_to_one(reported);
    // The searches report block by block, not only between the figures.
    const auto inside = std::count_if(reported.begin(), reported.end(),
                                      [](double f) { return f > 0.06 && f < 0.85; });
    EXPECT_GE(inside, 4);

    // A cancel at the start, in the nearest-strand searches, in the point match, in the
    // coverage: a typed error, and no call after the one that said stop.
    for (const double stop_at : {0.0, 0.2, 0.5, 0.9})
    {
        int calls_after = 0;
        bool stopped = false;
        CompareOptions cancelling = plain;
        cancelling.progress = [&](double f) {
            if (stopped)
                ++calls_after;
            stopped = stopped || f >= stop_at;
            return !stopped;
        };
        EXPECT_THROW(compare_hair(a, b, head, cancelling), ComparisonCancelled) << stop_at;
        EXPECT_TRUE(stopped);
        EXPECT_EQ(calls_after, 0);
    }
    CompareOptions refuse = plain;
    refuse.progress = [](double) { return false; };
    EXPECT_THROW(compare_hair(a, b, head, refuse), HairError);

    // The single figures that take options report their own work from 0 to 1 as well.
    reported.clear();
    const StrandDistances d = strand_distances(a, b, watched);
    rises_to_one(reported);
    EXPECT_EQ(d.a_to_b.nearest, without.distances.a_to_b.nearest);
    EXPECT_EQ(d.b_to_a.distance, without.distances.b_to_a.distance);
    reported.clear();
    const RootCoverage r = root_coverage(a, b, head, watched);
    EXPECT_EQ(reported.front(), 0.0);
    EXPECT_EQ(reported.back(), 1.0);
    EXPECT_TRUE(std::is_sorted(reported.begin(), reported.end()));
    EXPECT_EQ(r.jaccard, without.coverage.jaccard);
    reported.clear();
    const PointMatch m = point_match(a, b, head.units(), watched);
    rises_to_one(reported);
    EXPECT_EQ(m.scores[0].matched_a, without.point_match->scores[0].matched_a);
    EXPECT_THROW(strand_distances(a, b, refuse), ComparisonCancelled);
    EXPECT_THROW(root_coverage(a, b, head, refuse), ComparisonCancelled);
    EXPECT_THROW(point_match(a, b, head.units(), refuse), ComparisonCancelled);
}

TEST(HairCompare, ComparisonFilesHoldEveryFigureAsJsonAndTidyCsv)
{
    const Head head = make_sphere_head();
    const HairStrands a = strands_of_lengths({1, 2, 3}), b = strands_of_lengths({2, 4});
    CompareOptions options;
    options.samples = 4;
    const HairComparison c = compare_hair(a, b, head, options);
    ComparisonSources sources;
    sources.a.kind = "hair";
    sources.a.path = "a.obj";
    sources.a.format = "OBJ";
    sources.b.kind = "style";
    sources.b.path = "b.json";
    sources.b.format = "style";
    sources.b.seed = 7;
    sources.head_path = "head.obj";
    const nlohmann::json j = nlohmann::json::parse(comparison_json(c, sources));
    EXPECT_EQ(j["format"], "hair-studio-compare");
    EXPECT_EQ(j["version"], 2);
    EXPECT_EQ(j["units"]["length"], "cm");
    EXPECT_EQ(j["units"]["head"]["name"], "cm");
    EXPECT_EQ(j["inputs"]["b"]["seed"], 7);
    EXPECT_FALSE(j["inputs"]["a"].contains("seed"));
    EXPECT_EQ(j["inputs"]["a"]["transform"]["scale"], 1.0);
    EXPECT_EQ(j["options"]["samples"], 4);
    EXPECT_EQ(j["a"]["strands"], 3);
    EXPECT_EQ(j["b"]["length"]["mean_cm"], 3.0);
    EXPECT_EQ(j["strand_distance"]["a_to_b"]["nearest"].size(), 3u);
    EXPECT_EQ(j["strand_distance"]["b_to_a"]["distance_cm"].size(), 2u);
    EXPECT_EQ(j["strand_distance"]["hausdorff_cm"], c.distances.hausdorff);
    EXPECT_EQ(j["strand_distance"]["symmetric"]["count"], 5);
    EXPECT_EQ(j["strand_distance"]["symmetric"]["mean_cm"], c.distances.symmetric.mean);
    EXPECT_EQ(j["length"]["absolute"]["ks_statistic"], 0.5);
    EXPECT_EQ(j["length"]["absolute"]["wasserstein_cm"], 1.0);
    EXPECT_EQ(j["length"]["relative"]["wasserstein"], c.lengths.relative.wasserstein);
    EXPECT_TRUE(j["root_coverage"].contains("max_root_distance_a_cm"));
    EXPECT_EQ(j["root_coverage"]["triangles"].size(), head.scalp_triangles().size());
    EXPECT_EQ(j["root_coverage"]["jaccard"], c.coverage.jaccard);

    const std::string csv = comparison_csv(c);
    EXPECT_EQ(csv.substr(0, csv.find('\n')), "scope,figure,index,value");
    EXPECT_TRUE(contains(csv, "\na,strand_count,,3\n"));
    EXPECT_TRUE(contains(csv, "\nb,length_mean_cm,,3\n"));
    EXPECT_TRUE(contains(csv, "\nlength,ks_statistic,,0.5\n"));
    EXPECT_TRUE(contains(csv, "\nlength,wasserstein_cm,,1\n"));
    EXPECT_TRUE(contains(csv, "\nrelative_length,wasserstein,,"));
    EXPECT_TRUE(contains(csv, "\nsymmetric,hausdorff_cm,,"));
    EXPECT_TRUE(contains(csv, "\na_to_b,distance_cm,0,"));
    EXPECT_TRUE(contains(csv, "\nsymmetric,samples,,4\n"));
    EXPECT_TRUE(contains(csv, "\nb_to_a,nearest,1,"));
    EXPECT_TRUE(contains(csv, "\ncoverage,jaccard,,"));
    const std::uint32_t t0 = c.coverage.triangles.front().triangle;
    EXPECT_TRUE(contains(csv, "\ntriangle,density_difference," + std::to_string(t0) + ","));
    // NaN is null in JSON and empty in CSV.
    const HairStrands points = strands_from({{{0, 0, 0}}, {{1, 0, 0}}});
    const HairComparison flat = compare_hair(a, points, head, options);
    const nlohmann::json flat_json = nlohmann::json::parse(comparison_json(flat, sources));
    EXPECT_TRUE(flat_json["length"]["relative"]["ks_statistic"].is_null());
    EXPECT_TRUE(contains(comparison_csv(flat), "\nrelative_length,ks_statistic,,\n"));
    EXPECT_TRUE(contains(error_of([&] { write_comparison(c, sources, "out.txt"); }), "out.txt"));
}

TEST(HairCompare, ComparisonFilesHoldThePointMatchOnlyWhenItWasComputed)
{
    const Head head = make_sphere_head();
    // B is A moved 0.25 cm sideways: beyond 2 mm, within 3 and 4 mm.
    const HairStrands a = parallel_strands(3, 2.0, 3),
                      b = parallel_strands(3, 2.0, 3, {0, 0, 0.25});
    CompareOptions options;
    options.samples = 4;
    const HairComparison c = compare_hair(a, b, head, options);
    ASSERT_TRUE(c.point_match.has_value());
    const PointMatch single = point_match(a, b, head.units(), options);
    EXPECT_EQ(c.point_match->points_a, single.points_a);
    EXPECT_EQ(c.point_match->points_a, 3u * 11u);
    EXPECT_EQ(c.point_match->scores[1].matched_b, single.scores[1].matched_b);
    const nlohmann::json j = nlohmann::json::parse(comparison_json(c, {}));
    EXPECT_EQ(j["options"]["point_match"]["spacing_cm"], 0.2);
    EXPECT_EQ(j["options"]["point_match"]["thresholds"].size(), 3u);
    EXPECT_EQ(j["options"]["point_match"]["thresholds"][1]["distance_cm"], 0.3);
    EXPECT_EQ(j["point_match"]["points_a"], 33);
    EXPECT_EQ(j["point_match"]["points_b"], 33);
    EXPECT_EQ(j["point_match"]["scores"].size(), 3u);
    EXPECT_EQ(j["point_match"]["scores"][0]["f1"], 0.0);
    EXPECT_EQ(j["point_match"]["scores"][0]["matched_a"], 0);
    EXPECT_EQ(j["point_match"]["scores"][2]["angle_deg"], 40.0);
    EXPECT_EQ(j["point_match"]["scores"][2]["precision"], 1.0);
    EXPECT_EQ(j["point_match"]["scores"][2]["recall"], 1.0);
    EXPECT_EQ(j["point_match"]["scores"][2]["matched_b"], 33);
    const std::string csv = comparison_csv(c);
    EXPECT_TRUE(contains(csv, "\npoint_match,spacing_cm,,0.2\n"));
    EXPECT_TRUE(contains(csv, "\npoint_match,points_a,,33\n"));
    EXPECT_TRUE(contains(csv, "\npoint_match,distance_cm,1,0.3\n"));
    EXPECT_TRUE(contains(csv, "\npoint_match,angle_deg,2,40\n"));
    EXPECT_TRUE(contains(csv, "\npoint_match,f1,0,0\n"));
    EXPECT_TRUE(contains(csv, "\npoint_match,f1,1,1\n"));
    EXPECT_TRUE(contains(csv, "\npoint_match,matched_b,2,33\n"));
    // Left out: no point-match key or row at all (the files of before it existed).
    options.point_match.reset();
    const HairComparison without = compare_hair(a, b, head, options);
    EXPECT_FALSE(without.point_match.has_value());
    const nlohmann::json wj = nlohmann::json::parse(comparison_json(without, {}));
    EXPECT_FALSE(wj.contains("point_match"));
    EXPECT_FALSE(wj["options"].contains("point_match"));
    EXPECT_FALSE(contains(comparison_csv(without), "point_match"));
    // The other figures do not change.
    EXPECT_EQ(without.distances.a_to_b.distance, c.distances.a_to_b.distance);
    EXPECT_EQ(without.coverage.jaccard, c.coverage.jaccard);
}

TEST(HairCompare, TheBundleReportsEveryLengthInCentimetresOnAHeadInAnyUnit)
{
    // A millimetre head: the figures measure in mm, compare_hair reports cm.
    const Head cm_head = make_sphere_head();
    TriangleMesh mesh = cm_head.mesh();
    for (glm::dvec3& p : mesh.positions)
        p *= 10.0;
    const Head head(std::move(mesh), make_length_unit("mm"), cm_head.scalp_triangles());
    const HairStrands a = strands_of_lengths({10, 20, 30}), b = strands_of_lengths({20, 40});
    CompareOptions options;
    options.samples = 4;
    const HairComparison c = compare_hair(a, b, head, options);
    const StrandDistances d = strand_distances(a, b, options);
    const LengthComparison l = length_comparison(a, b);
    const RootCoverage r = root_coverage(a, b, head, options);
    ASSERT_GT(d.hausdorff, 0.0);
    EXPECT_EQ(c.distances.hausdorff, d.hausdorff * 0.1);
    EXPECT_EQ(c.distances.symmetric.mean, d.symmetric.mean * 0.1);
    EXPECT_EQ(c.distances.a_to_b.summary.p95, d.a_to_b.summary.p95 * 0.1);
    EXPECT_EQ(c.distances.b_to_a.distance[1], d.b_to_a.distance[1] * 0.1);
    EXPECT_EQ(c.distances.a_to_b.nearest, d.a_to_b.nearest);
    EXPECT_DOUBLE_EQ(c.lengths.b.mean, 3.0); // 30 mm
    EXPECT_DOUBLE_EQ(c.lengths.a.max, 3.0);
    EXPECT_EQ(c.lengths.absolute.wasserstein, l.absolute.wasserstein * 0.1);
    EXPECT_EQ(c.coverage.max_root_distance_a, r.max_root_distance_a * 0.1);
    // No unit: the same numbers.
    EXPECT_EQ(c.lengths.absolute.ks_statistic, l.absolute.ks_statistic);
    EXPECT_EQ(c.lengths.relative.wasserstein, l.relative.wasserstein);
    EXPECT_EQ(c.coverage.jaccard, r.jaccard);
    const nlohmann::json j = nlohmann::json::parse(comparison_json(c, {}));
    EXPECT_EQ(j["units"]["head"]["name"], "mm");
    EXPECT_DOUBLE_EQ(j["b"]["length"]["mean_cm"].get<double>(), 3.0);
}

TEST(HairCompare, BadInputGivesTypedErrorsNamingWhatIsWrong)
{
    const Head head = make_sphere_head();
    const HairStrands good = strands_of_lengths({1, 2});
    const HairStrands empty;
    EXPECT_TRUE(contains(error_of([&] { compare_hair(empty, good, head); }), "A: has no strands"));
    EXPECT_TRUE(contains(error_of([&] { strand_distances(good, empty); }), "B: has no strands"));

    HairStrands nan = good;
    nan.points[7] = std::numeric_limits<float>::quiet_NaN(); // strand 1, point 0, y
    EXPECT_TRUE(contains(error_of([&] { compare_hair(good, nan, head); }),
                         "B: strand 1 point 0 is not finite"));
    HairStrands lengths = good;
    lengths.lengths.pop_back();
    EXPECT_TRUE(contains(error_of([&] { length_comparison(lengths, good); }),
                         "A: lengths holds 1 entries for 2 strands"));
    HairStrands negative = good;
    negative.lengths[0] = -1.0f;
    EXPECT_TRUE(contains(error_of([&] { root_coverage(good, negative, head); }),
                         "B: strand 0 has length -1"));
    HairStrands offsets = good;
    offsets.strand_offsets.back() = 7;
    EXPECT_TRUE(contains(error_of([&] { compare_hair(offsets, good, head); }), "A: hair strands:"));
    HairStrands hollow = good;
    hollow.strand_offsets = {0, 0, 4};
    EXPECT_TRUE(
        contains(error_of([&] { compare_hair(hollow, good, head); }), "A: strand 0 has no points"));

    CompareOptions options;
    options.samples = 1;
    EXPECT_TRUE(contains(error_of([&] { compare_hair(good, good, head, options); }),
                         "samples must be in [2, 1024], got 1"));
    options.samples = 1025;
    EXPECT_TRUE(contains(error_of([&] { strand_distances(good, good, options); }), "got 1025"));
    EXPECT_TRUE(contains(error_of([&] { resample_strands(good, 0); }), "samples must be in"));
    options = {};
    options.off_scalp_tolerance_cm = -1.0;
    EXPECT_TRUE(contains(error_of([&] { root_coverage(good, good, head, options); }),
                         "off_scalp_tolerance_cm"));
    options = {};
    options.threads = -2;
    EXPECT_TRUE(contains(error_of([&] { compare_hair(good, good, head, options); }),
                         "threads must be >= 0"));
    const ResampledStrands r4 = resample_strands(good, 4), r5 = resample_strands(good, 5);
    EXPECT_TRUE(contains(error_of([&] { nearest_strands(r4, r5); }), "4 and 5 samples"));
    EXPECT_TRUE(contains(error_of([&] {
                             nearest_strands(r4, ResampledStrands{4, {}});
                         }),
                         "second set has no strands"));
    EXPECT_TRUE(contains(error_of([&] { distribution_distance({}, {1.0}); }), "sample A is empty"));
    EXPECT_TRUE(contains(error_of([&] {
                             distribution_distance({1.0}, {2.0, std::nan("")});
                         }),
                         "sample B value 1 is not finite"));
    EXPECT_TRUE(contains(error_of([&] {
                             summarize_distances({1.0, -0.5});
                         }),
                         "distance 1 is -0.5"));
    const ResampledStrands ragged{4, std::vector<double>(13)};
    EXPECT_TRUE(contains(error_of([&] { nearest_strands(ragged, r4); }),
                         "first set's coordinates are not a whole number of strands of 3 x 4"));
}
