#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "hair/base/deterministic_math.h"
#include "hair/base/random.h"

using namespace hair;

TEST(Random, SeedsLikeTheReferenceSplitMix64AndXoshiro256StarStar)
{
    // The reference SplitMix64 started at 0 yields 0xe220a8397b1dcdaf first, and mix64 is the
    // same finaliser.
    EXPECT_EQ(mix64(0), 0xe220a8397b1dcdafull);
    // Random(0) seeds its four words with SplitMix64 outputs 1-4 (0xe220a8397b1dcdaf,
    // 0x6e789e6aa1b965f4, 0x06c45d188009454f, 0xf88bb8a8724c81ec), so its first output is
    // rotl(s1 * 5, 7) * 9 of the reference xoshiro256**, computed here independently.
    const std::uint64_t s1 = 0x6e789e6aa1b965f4ull;
    const std::uint64_t x = s1 * 5;
    const std::uint64_t expected = ((x << 7) | (x >> 57)) * 9;
    Random rng(0);
    EXPECT_EQ(rng.next_u64(), expected);
}

TEST(Random, GoldenValuesPinTheStreams)
{
    // Any change here changes every generated strand: bump the style format version if so.
    Random rng(42);
    EXPECT_EQ(rng.next_u64(), 0x15780b2e0c2ec716ull);
    EXPECT_EQ(rng.next_u64(), 0x6104d9866d113a7eull);
    EXPECT_EQ(stream_seed(1, 2, 3, StreamDomain::Strand, 4), 0x68fbf3f1fa158f34ull);
}

TEST(Random, StreamsDifferByEveryKeyPart)
{
    const auto base = stream_seed(1, 2, 3, StreamDomain::Strand, 4);
    EXPECT_NE(base, stream_seed(9, 2, 3, StreamDomain::Strand, 4));
    EXPECT_NE(base, stream_seed(1, 9, 3, StreamDomain::Strand, 4));
    EXPECT_NE(base, stream_seed(1, 2, 9, StreamDomain::Strand, 4));
    EXPECT_NE(base, stream_seed(1, 2, 3, StreamDomain::WispCount, 4));
    EXPECT_NE(base, stream_seed(1, 2, 3, StreamDomain::Strand, 9));
}

TEST(DeterministicLog, AgreesWithStdLogToAFewUlp)
{
    Random rng(7);
    for (int i = 0; i < 100000; ++i)
    {
        const double x = std::ldexp(0.5 + rng.uniform(), static_cast<int>(rng.uniform(-60, 60)));
        const double ours = deterministic_log(x), ref = std::log(x);
        EXPECT_LE(std::abs(ours - ref),
                  4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(ref)))
            << x;
    }
    EXPECT_EQ(deterministic_log(1.0), 0.0);
}

TEST(Random, UniformIsInUnitIntervalWithMeanOneHalf)
{
    Random rng(1);
    const int n = 200000;
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
    {
        const double u = rng.uniform();
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
        sum += u;
    }
    // sd of the mean = sqrt(1/12 / n); allow 5 of them.
    EXPECT_NEAR(sum / n, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / n));
}

TEST(Random, NormalHasUnitVarianceAndZeroMean)
{
    Random rng(3);
    const int n = 200000;
    double s1 = 0.0, s2 = 0.0;
    for (int i = 0; i < n; ++i)
    {
        const double z = rng.normal();
        s1 += z;
        s2 += z * z;
    }
    EXPECT_NEAR(s1 / n, 0.0, 5.0 / std::sqrt(n));
    EXPECT_NEAR(s2 / n, 1.0, 5.0 * std::sqrt(2.0 / n)); // var of z^2 is 2
}

namespace {
// Variance of a standard normal truncated to [-a, a].
double truncated_variance(double a)
{
    const double phi = std::exp(-0.5 * a * a) / std::sqrt(2.0 * M_PI);
    const double mass = std::erf(a / std::sqrt(2.0));
    return 1.0 - 2.0 * a * phi / mass;
}
} // namespace

TEST(Random, TruncatedNormalStaysInItsWindowWithTheRightMoments)
{
    // Both branches: a = 2 (rejection from the normal) and a = 0.5 (uniform proposal).
    for (double sd : {0.5, 2.0})
    {
        Random rng(11);
        const double mean = 10.0, half = 1.0, a = half / sd;
        const int n = 200000;
        double s1 = 0.0, s2 = 0.0;
        for (int i = 0; i < n; ++i)
        {
            const double x = rng.truncated_normal(mean, sd, half);
            ASSERT_GE(x, mean - half);
            ASSERT_LE(x, mean + half);
            s1 += x - mean;
            s2 += (x - mean) * (x - mean);
        }
        const double var = sd * sd * truncated_variance(a);
        EXPECT_NEAR(s1 / n, 0.0, 5.0 * std::sqrt(var / n)) << "sd " << sd;
        // The fourth moment is bounded by half^4, which bounds the variance of the estimate.
        EXPECT_NEAR(s2 / n, var, 5.0 * std::sqrt(half * half * half * half / n)) << "sd " << sd;
    }
    Random rng(1);
    EXPECT_EQ(rng.truncated_normal(3.0, 0.0, 1.0), 3.0);
}

TEST(Random, BallSamplesAreUniformByVolume)
{
    Random rng(5);
    const int n = 200000;
    int inner = 0;
    double r2sum = 0.0;
    for (int i = 0; i < n; ++i)
    {
        const glm::dvec3 p = rng.in_unit_ball();
        const double r2 = p.x * p.x + p.y * p.y + p.z * p.z;
        ASSERT_LE(r2, 1.0);
        r2sum += r2;
        inner += r2 < 0.25 ? 1 : 0;
    }
    // P(r < 1/2) = 1/8 and E[r^2] = 3/5 for a uniform ball.
    EXPECT_NEAR(inner / static_cast<double>(n), 0.125, 5.0 * std::sqrt(0.125 * 0.875 / n));
    EXPECT_NEAR(r2sum / n, 0.6, 5.0 * std::sqrt((3.0 / 7.0 - 0.36) / n));
}
