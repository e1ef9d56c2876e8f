#pragma once

#include <cmath>
#include <cstdint>

#include <glm/vec3.hpp>

#include "hair/base/deterministic_math.h"

namespace hair {

//! SplitMix64 finaliser: a bijective 64-bit mix used to derive independent stream seeds.
constexpr std::uint64_t mix64(std::uint64_t z)
{
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

//! Domains keep the streams of different uses apart even for equal indices.
enum class StreamDomain : std::uint64_t
{
    Strand = 1,
    WispCount = 2,
    BlueNoiseCandidate = 3,
    ShapeVariation = 4,
    //! Shape operators (issue 13), one domain each so that turning one on changes no other draw.
    //! Index: the member, or shape_wisp_index for what a whole wisp shares.
    Curl = 5,
    Wave = 6,
    Frizz = 7
};

//! The stream index of a wisp's shared shape draws (member indices are 32-bit, so never this).
constexpr std::uint64_t shape_wisp_index = ~std::uint64_t{0};

//! The seed of one random stream: style seed, wisp id, wisp seed, domain and index all matter,
//! and a change in one wisp never changes another wisp's streams.
constexpr std::uint64_t stream_seed(std::uint64_t style_seed, std::uint32_t wisp_id,
                                    std::uint64_t wisp_seed, StreamDomain domain,
                                    std::uint64_t index)
{
    std::uint64_t h = mix64(style_seed);
    h = mix64(h ^ wisp_id);
    h = mix64(h ^ wisp_seed);
    h = mix64(h ^ static_cast<std::uint64_t>(domain));
    return mix64(h ^ index);
}

//! xoshiro256** (Blackman & Vigna), seeded through SplitMix64. Fully specified, so the same seed
//! gives the same numbers everywhere; every distribution below is ours for the same reason.
class Random
{
public:
    explicit Random(std::uint64_t seed)
    {
        for (auto& word : s_)
        {
            seed += 0x9e3779b97f4a7c15ull;
            std::uint64_t z = seed;
            z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
            z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
            word = z ^ (z >> 31);
        }
    }

    std::uint64_t next_u64()
    {
        const std::uint64_t result = rotl_(s_[1] * 5, 7) * 9;
        const std::uint64_t t = s_[1] << 17;
        s_[2] ^= s_[0];
        s_[3] ^= s_[1];
        s_[1] ^= s_[2];
        s_[0] ^= s_[3];
        s_[2] ^= t;
        s_[3] = rotl_(s_[3], 45);
        return result;
    }

    //! Uniform in [0, 1), 53 random bits.
    double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
    //! Uniform in [a, b).
    double uniform(double a, double b) { return a + (b - a) * uniform(); }

    //! Standard normal by Marsaglia's polar method with our own logarithm.
    double normal()
    {
        for (;;)
        {
            const double u = 2.0 * uniform() - 1.0;
            const double v = 2.0 * uniform() - 1.0;
            const double s = u * u + v * v;
            if (s > 0.0 && s < 1.0)
                return u * std::sqrt(-2.0 * deterministic_log(s) / s); // sqrt is exact in IEEE
        }
    }

    //! Normal with mean `mean` and deviation `sd` truncated to [mean - half_width,
    //! mean + half_width] (exact truncated distribution, by rejection). sd == 0 gives `mean`.
    double truncated_normal(double mean, double sd, double half_width)
    {
        if (sd <= 0.0 || half_width <= 0.0)
            return mean;
        const double a = half_width / sd; // truncation point in standard units
        if (a >= 1.0)
        {
            // Plain rejection accepts with probability erf(a / sqrt 2) >= 0.68.
            for (;;)
            {
                const double z = normal();
                if (z >= -a && z <= a)
                    return mean + sd * z;
            }
        }
        // Narrow window: uniform proposal, accept with exp(-z^2/2) <=> -2 log(u) >= z^2
        // (acceptance >= exp(-1/2) = 0.61).
        for (;;)
        {
            const double z = uniform(-a, a);
            const double u = 1.0 - uniform(); // (0, 1]
            if (-2.0 * deterministic_log(u) >= z * z)
                return mean + sd * z;
        }
    }

    //! Uniform in the unit ball, by rejection from the cube (no transcendental functions).
    glm::dvec3 in_unit_ball()
    {
        for (;;)
        {
            const glm::dvec3 p{2.0 * uniform() - 1.0, 2.0 * uniform() - 1.0, 2.0 * uniform() - 1.0};
            const double r2 = p.x * p.x + p.y * p.y + p.z * p.z;
            if (r2 <= 1.0 && r2 > 0.0)
                return p;
        }
    }

private:
    static constexpr std::uint64_t rotl_(std::uint64_t x, int k)
    {
        return (x << k) | (x >> (64 - k));
    }
    std::uint64_t s_[4];
};

//! The identity of one wisp's random streams.
struct WispStreams
{
    std::uint64_t style_seed{0};
    std::uint32_t wisp_id{0};
    std::uint64_t wisp_seed{0};

    Random stream(StreamDomain domain, std::uint64_t index) const
    {
        return Random(stream_seed(style_seed, wisp_id, wisp_seed, domain, index));
    }
};

} // namespace hair
