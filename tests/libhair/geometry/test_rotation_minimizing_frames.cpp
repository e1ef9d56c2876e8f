#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "hair/geometry/rotation_minimizing_frames.h"

using namespace hair;

namespace {
void expect_orthonormal(const Frame& f)
{
    EXPECT_NEAR(glm::length(f.tangent), 1.0, 1e-12);
    EXPECT_NEAR(glm::length(f.normal), 1.0, 1e-12);
    EXPECT_NEAR(glm::length(f.binormal), 1.0, 1e-12);
    EXPECT_NEAR(glm::dot(f.tangent, f.normal), 0.0, 1e-12);
    EXPECT_NEAR(glm::dot(f.tangent, f.binormal), 0.0, 1e-12);
    EXPECT_NEAR(glm::dot(f.normal, f.binormal), 0.0, 1e-12);
    EXPECT_NEAR(glm::dot(glm::cross(f.tangent, f.normal), f.binormal), 1.0, 1e-12);
}

struct Helix
{
    double a = 2.0, b = 0.7;
    glm::dvec3 point(double t) const { return {a * std::cos(t), a * std::sin(t), b * t}; }
    glm::dvec3 tangent(double t) const
    {
        return glm::normalize(glm::dvec3(-a * std::sin(t), a * std::cos(t), b));
    }
    glm::dvec3 principal_normal(double t) const { return {-std::cos(t), -std::sin(t), 0.0}; }
};

// Angle error at the end of a helix of `turns` turns sampled with n points, against the exact
// RMF: the Frenet frame turned by -tau * s (tau = b / (a^2 + b^2), s the arc length).
double helix_error(int n, double turns)
{
    const Helix h;
    const double t_end = 2.0 * M_PI * turns;
    std::vector<glm::dvec3> p, t;
    for (int i = 0; i < n; ++i)
    {
        const double ti = t_end * i / (n - 1);
        p.push_back(h.point(ti));
        t.push_back(h.tangent(ti));
    }
    const auto frames = rotation_minimizing_frames(p, t, h.principal_normal(0.0));
    const double c = std::sqrt(h.a * h.a + h.b * h.b);
    const double tau = h.b / (c * c);
    const double theta = -tau * c * t_end;
    const glm::dvec3 nf = h.principal_normal(t_end);
    const glm::dvec3 bf = glm::cross(h.tangent(t_end), nf);
    const glm::dvec3 expected = std::cos(theta) * nf + std::sin(theta) * bf;
    return std::acos(std::min(1.0, glm::dot(expected, frames.back().normal)));
}
} // namespace

TEST(RotationMinimizingFrames, AreOrthonormalAlongACurve)
{
    std::vector<glm::dvec3> p, t;
    for (int i = 0; i < 50; ++i)
    {
        const double s = i * 0.1;
        p.push_back({std::sin(s), s * s, std::cos(2 * s)});
        t.push_back(glm::normalize(glm::dvec3(std::cos(s), 2 * s, -2 * std::sin(2 * s))));
    }
    for (const Frame& f : rotation_minimizing_frames(p, t, {0, 0, 1}))
        expect_orthonormal(f);
}

TEST(RotationMinimizingFrames, HaveZeroTwistOnAPlanarCurve)
{
    // In the plane z = 0 the frame that starts with its normal along +Z keeps it there exactly.
    std::vector<glm::dvec3> p, t;
    for (int i = 0; i < 40; ++i)
    {
        const double s = i * 0.15;
        p.push_back({std::cos(s) * (1 + s), std::sin(s) * (1 + s), 0});
        t.push_back(glm::normalize(glm::dvec3(-std::sin(s) * (1 + s) + std::cos(s),
                                              std::cos(s) * (1 + s) + std::sin(s), 0)));
    }
    for (const Frame& f : rotation_minimizing_frames(p, t, {0, 0, 1}))
    {
        EXPECT_NEAR(f.normal.z, 1.0, 1e-12);
        EXPECT_NEAR(f.binormal.z, 0.0, 1e-12);
    }
}

TEST(RotationMinimizingFrames, MatchTheAnalyticHelixFrameToFourthOrder)
{
    const double e1 = helix_error(65, 2.0);
    const double e2 = helix_error(129, 2.0);
    EXPECT_LT(e1, 1e-4);
    // Fourth order: halving the step divides the error by about 16.
    EXPECT_GT(e1 / e2, 12.0);
    EXPECT_LT(e1 / e2, 20.0);
}

TEST(RotationMinimizingFrames, ProjectTheInitialNormalAndHandleParallelOnes)
{
    const std::vector<glm::dvec3> p = {{0, 0, 0}, {0, 0, 1}};
    const std::vector<glm::dvec3> t = {{0, 0, 1}, {0, 0, 1}};
    const auto tilted = rotation_minimizing_frames(p, t, {1, 0, 1});
    EXPECT_NEAR(tilted[0].normal.x, 1.0, 1e-15);
    const auto parallel = rotation_minimizing_frames(p, t, {0, 0, 1});
    expect_orthonormal(parallel[0]);
    expect_orthonormal(parallel[1]);
}
