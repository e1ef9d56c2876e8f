#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "hair/base/errors.h"
#include "hair/geometry/root_sampling.h"

using namespace hair;

namespace {
// Four triangles of very different areas in the plane z = 0 (areas 0.5, 2, 4.5, 12.5).
TriangleMesh unequal_triangles()
{
    TriangleMesh m;
    const double sizes[] = {1.0, 2.0, 3.0, 5.0};
    double x = 0.0;
    for (double s : sizes)
    {
        const auto base = static_cast<std::uint32_t>(m.positions.size());
        m.positions.push_back({x, 0, 0});
        m.positions.push_back({x + s, 0, 0});
        m.positions.push_back({x, s, 0});
        m.triangles.push_back({base, base + 1, base + 2});
        x += s + 1.0;
    }
    return m;
}

bool inside(const TriangleMesh& m, std::uint32_t t, const glm::dvec3& p)
{
    const auto& tri = m.triangles[t];
    const glm::dvec3 a = m.positions[tri[0]], b = m.positions[tri[1]], c = m.positions[tri[2]];
    const glm::dvec3 n = glm::cross(b - a, c - a);
    const double tol = -1e-12 * glm::dot(n, n);
    return std::abs(glm::dot(p - a, n)) < 1e-12 && glm::dot(glm::cross(b - a, p - a), n) >= tol &&
           glm::dot(glm::cross(c - b, p - b), n) >= tol &&
           glm::dot(glm::cross(a - c, p - c), n) >= tol;
}
} // namespace

TEST(RootSampling, RootsLieInsideTheirTriangles)
{
    const TriangleMesh m = unequal_triangles();
    const TriangleSampler sampler(m, {0, 1, 2, 3});
    Random rng(9);
    for (int i = 0; i < 20000; ++i)
    {
        const RootSample r = sampler.sample(rng);
        ASSERT_TRUE(inside(m, r.triangle, r.position)) << i;
    }
}

TEST(RootSampling, PicksTrianglesInProportionToAreaChiSquare)
{
    const TriangleMesh m = unequal_triangles();
    const TriangleSampler sampler(m, {0, 1, 2, 3});
    EXPECT_DOUBLE_EQ(sampler.total_area(), 19.5);
    Random rng(2024);
    const int n = 100000;
    int counts[4] = {0, 0, 0, 0};
    for (int i = 0; i < n; ++i)
        ++counts[sampler.sample(rng).triangle];
    const double areas[] = {0.5, 2.0, 4.5, 12.5};
    double chi2 = 0.0;
    for (int t = 0; t < 4; ++t)
    {
        const double expected = n * areas[t] / 19.5;
        chi2 += (counts[t] - expected) * (counts[t] - expected) / expected;
    }
    // 3 degrees of freedom: the 99.9% quantile is 16.27.
    EXPECT_LT(chi2, 16.27);
}

TEST(RootSampling, IsUniformInsideATriangle)
{
    // Split the big triangle into its 4 midpoint sub-triangles: each gets a quarter.
    const TriangleMesh m = unequal_triangles();
    const TriangleSampler sampler(m, {3});
    Random rng(77);
    const int n = 80000;
    int counts[4] = {0, 0, 0, 0};
    for (int i = 0; i < n; ++i)
    {
        const glm::dvec3 p = sampler.sample(rng).position - glm::dvec3(9, 0, 0);
        const double u = p.x / 5.0, v = p.y / 5.0;
        counts[u > 0.5 ? 1 : v > 0.5 ? 2 : (u + v < 0.5 ? 0 : 3)]++;
    }
    double chi2 = 0.0;
    for (int c : counts)
        chi2 += (c - n / 4.0) * (c - n / 4.0) / (n / 4.0);
    EXPECT_LT(chi2, 16.27);
}

TEST(RootSampling, RejectsEmptyOrOutOfRangeTriangles)
{
    const TriangleMesh m = unequal_triangles();
    EXPECT_THROW(TriangleSampler(m, {}), InvalidInputException);
    EXPECT_THROW(TriangleSampler(m, {4}), InvalidInputException);
}

namespace {
double min_distance(const std::vector<RootSample>& s)
{
    double best = 1e300;
    for (std::size_t i = 0; i < s.size(); ++i)
        for (std::size_t j = i + 1; j < s.size(); ++j)
            best = std::min(best, glm::length(s[i].position - s[j].position));
    return best;
}
} // namespace

TEST(RootSampling, BlueNoiseGivesExactCountsAndSpreadsRootsEvenly)
{
    const TriangleMesh m = unequal_triangles();
    const TriangleSampler sampler(m, {3});
    const WispStreams streams{1, 2, 3};
    const auto blue = sample_blue_noise(sampler, 400, streams);
    ASSERT_EQ(blue.size(), 400u);
    std::vector<RootSample> uniform;
    Random rng(5);
    for (int i = 0; i < 400; ++i)
        uniform.push_back(sampler.sample(rng));
    // Poisson-disk radius for 400 points on 12.5 units^2 is sqrt(12.5 / (2 sqrt 3 400)) = 0.095;
    // elimination keeps a good fraction of it, uniform points come much closer.
    const double r_max = std::sqrt(12.5 / (2.0 * std::sqrt(3.0) * 400.0));
    EXPECT_GT(min_distance(blue), 0.5 * r_max);
    EXPECT_LT(min_distance(uniform), 0.2 * r_max);
    for (const RootSample& r : blue)
        EXPECT_TRUE(inside(m, r.triangle, r.position));
    // Deterministic for the same streams.
    const auto again = sample_blue_noise(sampler, 400, streams);
    for (std::size_t i = 0; i < blue.size(); ++i)
        ASSERT_EQ(blue[i].position, again[i].position);
}
