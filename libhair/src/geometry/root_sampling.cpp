#include "hair/geometry/root_sampling.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <string>

#include <glm/geometric.hpp>
#include <nanoflann.hpp>

#include "hair/base/errors.h"

namespace hair {

TriangleSampler::TriangleSampler(const TriangleMesh& mesh,
                                 const std::vector<std::uint32_t>& triangles)
{
    if (triangles.empty())
        throw InvalidInputException("root sampling needs at least one triangle");
    tris_.reserve(triangles.size());
    std::vector<double> areas;
    areas.reserve(triangles.size());
    double acc = 0.0;
    for (std::uint32_t t : triangles)
    {
        if (t >= mesh.triangle_count())
            throw InvalidInputException("root sampling: triangle " + std::to_string(t) +
                                        " is out of range (mesh has " +
                                        std::to_string(mesh.triangle_count()) + " triangles)");
        const Triangle& tri = mesh.triangles[t];
        const glm::dvec3& a = mesh.positions[tri[0]];
        tris_.push_back(Tri{a, mesh.positions[tri[1]] - a, mesh.positions[tri[2]] - a, t});
        areas.push_back(triangle_area(mesh, t));
        acc += areas.back();
    }
    total_area_ = acc;
    if (!(total_area_ > 0.0))
        throw InvalidInputException("root sampling: the triangles have zero total area");

    // Vose: scaled probabilities p_i = n a_i / A; pair each column below 1 with one above.
    const std::size_t n = areas.size();
    keep_.assign(n, 1.0);
    alias_.resize(n);
    std::vector<double> p(n);
    std::vector<std::uint32_t> small, large;
    for (std::size_t i = 0; i < n; ++i)
    {
        p[i] = areas[i] * static_cast<double>(n) / total_area_;
        alias_[i] = static_cast<std::uint32_t>(i);
        (p[i] < 1.0 ? small : large).push_back(static_cast<std::uint32_t>(i));
    }
    while (!small.empty() && !large.empty())
    {
        const std::uint32_t l = small.back(), g = large.back();
        small.pop_back();
        keep_[l] = p[l];
        alias_[l] = g;
        p[g] = (p[g] + p[l]) - 1.0;
        if (p[g] < 1.0)
        {
            large.pop_back();
            small.push_back(g);
        }
    }
    // Whatever is left holds probability 1 up to rounding: keep_ stays 1.
}

RootSample TriangleSampler::sample(Random& rng) const
{
    // Alias method: the integer part of u n picks a column, the fraction tosses its coin.
    const double x = rng.uniform() * static_cast<double>(tris_.size());
    const auto column = std::min<std::size_t>(static_cast<std::size_t>(x), tris_.size() - 1);
    const std::size_t i = x - static_cast<double>(column) < keep_[column] ? column : alias_[column];
    double u = rng.uniform();
    double v = rng.uniform();
    if (u + v > 1.0)
    {
        // Fold the far half of the parallelogram back onto the triangle: still uniform.
        u = 1.0 - u;
        v = 1.0 - v;
    }
    const Tri& t = tris_[i];
    return RootSample{t.a + u * t.ab + v * t.ac, t.index};
}

namespace {

struct PointCloud
{
    const std::vector<RootSample>* samples;
    std::size_t kdtree_get_point_count() const { return samples->size(); }
    double kdtree_get_pt(std::size_t idx, std::size_t dim) const
    {
        return (*samples)[idx].position[static_cast<int>(dim)];
    }
    template <class BBox>
    bool kdtree_get_bbox(BBox&) const
    {
        return false;
    }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>,
                                                   PointCloud, 3, std::size_t>;

} // namespace

std::vector<RootSample> sample_blue_noise(const TriangleSampler& sampler, std::size_t count,
                                          const WispStreams& streams, int candidate_factor)
{
    if (count == 0)
        return {};
    const std::size_t m = count * static_cast<std::size_t>(std::max(candidate_factor, 2));
    std::vector<RootSample> candidates(m);
    for (std::size_t i = 0; i < m; ++i)
    {
        Random rng = streams.stream(StreamDomain::BlueNoiseCandidate, i);
        candidates[i] = sampler.sample(rng);
    }

    // Yuksel 2015: r_max is the Poisson-disk radius of `count` samples on this area (2-D
    // hexagonal packing); weights fall off as (1 - d / 2 r_max)^8, distances clamped below at
    // r_min so that candidates that are very close do not dominate.
    const double r_max =
        std::sqrt(sampler.total_area() / (2.0 * std::sqrt(3.0) * static_cast<double>(count)));
    const double d_max = 2.0 * r_max;
    const double ratio = static_cast<double>(count) / static_cast<double>(m);
    const double r_min = d_max * (1.0 - ratio * std::sqrt(ratio)) *
                         0.65; // (1 - ratio^1.5): sqrt is exact, pow is not
    auto weight = [&](double d) {
        const double dc = std::max(d, r_min);
        const double x = 1.0 - dc / d_max;
        const double x2 = x * x, x4 = x2 * x2;
        return x4 * x4;
    };

    PointCloud cloud{&candidates};
    KdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    tree.buildIndex();

    std::vector<std::vector<std::pair<std::size_t, double>>> neighbours(m);
    std::vector<double> w(m, 0.0);
    nanoflann::SearchParams params;
    params.sorted = false;
    for (std::size_t i = 0; i < m; ++i)
    {
        const double* q = &candidates[i].position.x;
        auto& nb = neighbours[i];
        tree.radiusSearch(q, d_max * d_max, nb, params);
        // Index order (unique, unlike distances) fixes the order of the weight sums everywhere.
        std::sort(nb.begin(), nb.end());
        for (auto& [j, d2] : nb)
        {
            if (j == i)
                continue;
            d2 = weight(std::sqrt(d2)); // keep the weight, not the distance
            w[i] += d2;
        }
    }

    // Remove the heaviest candidate until `count` remain; ties go to the higher index.
    std::priority_queue<std::pair<double, std::size_t>> heap;
    for (std::size_t i = 0; i < m; ++i)
        heap.emplace(w[i], i);
    std::vector<std::uint8_t> removed(m, 0);
    std::size_t alive = m;
    while (alive > count)
    {
        const auto [wi, i] = heap.top();
        heap.pop();
        if (removed[i] || wi != w[i])
            continue; // stale entry
        removed[i] = 1;
        --alive;
        for (const auto& [j, wij] : neighbours[i])
        {
            if (j == i || removed[j])
                continue;
            w[j] -= wij;
            heap.emplace(w[j], j);
        }
    }

    std::vector<RootSample> out;
    out.reserve(count);
    for (std::size_t i = 0; i < m; ++i)
        if (!removed[i])
            out.push_back(candidates[i]);
    return out;
}

} // namespace hair
