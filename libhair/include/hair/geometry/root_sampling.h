#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "hair/geometry/mesh.h"
#include "hair/base/random.h"

namespace hair {

//! A strand root on the scalp.
struct RootSample
{
    glm::dvec3 position{0.0};
    std::uint32_t triangle{0};
};

//! Area-weighted sampling over a set of triangles: a triangle is chosen with probability
//! proportional to its area (Walker's alias method, built with Vose's algorithm: one uniform gives
//! the column and the coin), then a point uniform in it (two uniforms folded into the triangle). Our own code rather than CGAL's generators: CGAL 5.5
//! draws the in-triangle point from a clock-seeded global generator and its distributions are
//! not ours, and the product needs the same bits on every machine.
class TriangleSampler
{
public:
    //! \throw InvalidInputException when `triangles` is empty, holds an index out of range or has
    //! zero total area.
    TriangleSampler(const TriangleMesh& mesh, const std::vector<std::uint32_t>& triangles);

    double total_area() const { return total_area_; }
    RootSample sample(Random& rng) const;

private:
    struct Tri
    {
        glm::dvec3 a, ab, ac;
        std::uint32_t index;
    };
    std::vector<Tri> tris_;
    std::vector<double> keep_;         // alias table: probability of keeping column i
    std::vector<std::uint32_t> alias_; // and the triangle it gives otherwise
    double total_area_{0.0};
};

//! Evenly spread ("blue-noise") roots: `candidate_factor * count` uniform candidates (stream
//! BlueNoiseCandidate, one per candidate index), reduced to exactly `count` by weighted sample
//! elimination (Yuksel, "Sample Elimination for Generating Poisson Disk Sample Sets", EG 2015),
//! with nanoflann radius queries. Deterministic; survivors keep candidate order.
std::vector<RootSample> sample_blue_noise(const TriangleSampler& sampler, std::size_t count,
                                          const WispStreams& streams, int candidate_factor = 5);

} // namespace hair
