#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "hair/geometry/catmull_rom.h"
#include "hair/base/errors.h"

using namespace hair;

namespace {
const std::vector<glm::dvec3> kWavy = {{0, 0, 0},   {1, 2, 0}, {3, 2.5, 1},
                                       {4, 0.5, 2}, {6, 1, 2}, {6.5, 3, 3}};

double max_abs(const glm::dvec3& v)
{
    return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
}
} // namespace

TEST(CatmullRom, InterpolatesItsControlPointsExactly)
{
    for (Parameterization p : {Parameterization::Uniform, Parameterization::Centripetal})
    {
        const CatmullRomSpline s(kWavy, p);
        for (std::size_t i = 0; i + 1 < kWavy.size(); ++i)
        {
            EXPECT_EQ(s.evaluate(i, 0.0), kWavy[i]);
            EXPECT_EQ(s.evaluate(i, 1.0), kWavy[i + 1]);
        }
    }
}

TEST(CatmullRom, UniformMatchesThePaperFormulaWithTwoTimesP1)
{
    // P(t) = (2 P1 + (P2 - P0) t + (2 P0 - 5 P1 + 4 P2 - P3) t^2 + (-P0 + 3 P1 - 3 P2 + P3) t^3) / 2
    const CatmullRomSpline s(kWavy, Parameterization::Uniform);
    const auto& P = kWavy;
    for (double t : {0.1, 0.25, 0.5, 0.8})
    {
        const glm::dvec3 expected = (2.0 * P[2] + (P[3] - P[1]) * t +
                                     (2.0 * P[1] - 5.0 * P[2] + 4.0 * P[3] - P[4]) * t * t +
                                     (-P[1] + 3.0 * P[2] - 3.0 * P[3] + P[4]) * t * t * t) /
                                    2.0;
        EXPECT_LT(max_abs(s.evaluate(2, t) - expected), 1e-13) << "t=" << t;
    }
}

TEST(CatmullRom, IsC1ContinuousAtJoins)
{
    for (Parameterization p : {Parameterization::Uniform, Parameterization::Centripetal})
    {
        const CatmullRomSpline s(kWavy, p);
        for (std::size_t i = 0; i + 2 < kWavy.size(); ++i)
        {
            const glm::dvec3 left = s.knot_derivative(i, 1.0);
            const glm::dvec3 right = s.knot_derivative(i + 1, 0.0);
            EXPECT_LT(max_abs(left - right), 1e-12) << "join " << i + 1;
        }
    }
}

TEST(CatmullRom, DerivativeMatchesFiniteDifferences)
{
    const CatmullRomSpline s(kWavy, Parameterization::Centripetal);
    const double h = 1e-6;
    for (double t : {0.2, 0.5, 0.7})
    {
        const glm::dvec3 fd = (s.evaluate(1, t + h) - s.evaluate(1, t - h)) / (2 * h);
        EXPECT_LT(max_abs(fd - s.derivative(1, t)), 1e-6);
    }
}

TEST(CatmullRom, CentripetalHasNoCuspWhereUniformDoes)
{
    // Two close points between two far ones: the classic case where uniform Catmull-Rom loops
    // back on itself inside the short segment (its derivative reverses) and centripetal does not.
    const std::vector<glm::dvec3> pts = {{0, 0, 0}, {10, 0, 0}, {10.2, 0.05, 0}, {0.2, 0.1, 0}};
    auto reverses = [&](Parameterization p) {
        const CatmullRomSpline s(pts, p);
        const glm::dvec3 chord = pts[2] - pts[1];
        for (int k = 0; k <= 200; ++k)
            if (glm::dot(s.derivative(1, k / 200.0), chord) <= 0.0)
                return true;
        return false;
    };
    EXPECT_TRUE(reverses(Parameterization::Uniform));
    EXPECT_FALSE(reverses(Parameterization::Centripetal));
}

TEST(CatmullRom, SamplingGivesSegmentsTimesSamplesPlusOnePoints)
{
    const CatmullRomSpline s(kWavy, Parameterization::Uniform);
    const SampledCurve c = sample_curve(s, 4);
    ASSERT_EQ(c.positions.size(), 5u * 4u + 1u);
    EXPECT_EQ(c.positions.front(), kWavy.front());
    EXPECT_EQ(c.positions.back(), kWavy.back());
    EXPECT_EQ(c.positions[8], kWavy[2]); // every 4th sample is a control point
    EXPECT_DOUBLE_EQ(c.parameter[9], 2.25);
    for (const glm::dvec3& t : c.tangents)
        EXPECT_NEAR(glm::length(t), 1.0, 1e-12);
    EXPECT_THROW(sample_curve(s, 0), InvalidInputException);
}

TEST(CatmullRom, ArcLengthConvergesWithSamples)
{
    // First-order integration: chord sums increase monotonically towards the true length and the
    // error falls as 1/n^2 (each doubling divides it by about 4).
    const CatmullRomSpline s(kWavy, Parameterization::Uniform);
    const double reference = sample_curve(s, 4096).arc_length.back();
    double previous_error = 0.0;
    for (int n : {4, 8, 16, 32, 64})
    {
        const double length = sample_curve(s, n).arc_length.back();
        const double error = reference - length;
        EXPECT_GT(error, 0.0);
        if (previous_error > 0.0)
        {
            EXPECT_GT(previous_error / error, 3.5) << n;
            EXPECT_LT(previous_error / error, 4.5) << n;
        }
        previous_error = error;
    }
}

TEST(CatmullRom, TwoPointsGiveAStraightLineAtConstantSpeed)
{
    const CatmullRomSpline s({{0, 0, 0}, {0, 3, 0}}, Parameterization::Uniform);
    EXPECT_LT(max_abs(s.evaluate(0, 0.25) - glm::dvec3(0, 0.75, 0)), 1e-15);
    EXPECT_LT(max_abs(s.derivative(0, 0.6) - glm::dvec3(0, 3, 0)), 1e-14);
}

TEST(CatmullRom, RejectsTooFewOrNonFinitePoints)
{
    EXPECT_THROW(CatmullRomSpline({{0, 0, 0}}, Parameterization::Uniform), InvalidInputException);
    EXPECT_THROW(CatmullRomSpline({{0, 0, 0}, {NAN, 0, 0}}, Parameterization::Uniform),
                 InvalidInputException);
}
