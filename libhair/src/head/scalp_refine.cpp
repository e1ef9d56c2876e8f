#include "hair/head/scalp_refine.h"

#include <algorithm>
#include <array>
#include <limits>
#include <string>
#include <unordered_map>

#include <glm/geometric.hpp>

#include "hair/base/errors.h"

namespace hair {

namespace {

constexpr std::uint64_t kMaxIndex = std::numeric_limits<std::uint32_t>::max();

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b)
{
    return (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b);
}

// One round: scalp triangles 1 -> 4, their neighbours across split edges 1 -> 2, 3 or 4.
RefinedScalp refine_once(const TriangleMesh& mesh, const std::vector<std::uint8_t>& on_scalp)
{
    // The split edges: every edge of a scalp triangle, its midpoint numbered in order of meeting.
    std::unordered_map<std::uint64_t, std::uint32_t> midpoint;
    RefinedScalp out;
    out.mesh.positions = mesh.positions;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        if (on_scalp[t])
            for (int e = 0; e < 3; ++e)
            {
                const std::uint32_t a = mesh.triangles[t][static_cast<std::size_t>(e)];
                const std::uint32_t b = mesh.triangles[t][static_cast<std::size_t>((e + 1) % 3)];
                const auto [it, added] = midpoint.emplace(
                    edge_key(a, b), static_cast<std::uint32_t>(out.mesh.positions.size()));
                if (added)
                {
                    if (out.mesh.positions.size() >= kMaxIndex)
                        throw InvalidInputException("refine scalp: over 2^32 - 1 vertices");
                    out.mesh.positions.push_back(0.5 * (mesh.positions[a] + mesh.positions[b]));
                }
            }
    const auto mid = [&](std::uint32_t a, std::uint32_t b) -> std::int64_t {
        const auto it = midpoint.find(edge_key(a, b));
        return it == midpoint.end() ? -1 : std::int64_t{it->second};
    };
    // The triangles in order, each replaced by its pieces.
    out.mesh.triangles.reserve(mesh.triangles.size() * 2);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    {
        const Triangle& v = mesh.triangles[t];
        std::array<std::int64_t, 3> m{};
        int split = 0;
        for (std::size_t e = 0; e < 3; ++e)
        {
            m[e] = mid(v[e], v[(e + 1) % 3]); // the midpoint of edge e (v[e], v[e + 1])
            split += m[e] >= 0;
        }
        std::vector<Triangle> pieces;
        const auto u = [](std::int64_t i) { return static_cast<std::uint32_t>(i); };
        if (split == 0)
            pieces.push_back(v);
        else if (split == 3)
        {
            pieces.push_back({v[0], u(m[0]), u(m[2])});
            pieces.push_back({u(m[0]), v[1], u(m[1])});
            pieces.push_back({u(m[2]), u(m[1]), v[2]});
            pieces.push_back({u(m[0]), u(m[1]), u(m[2])});
        }
        else if (split == 1)
        {
            // Rotate so that the split edge is (p0, p1): halves (p0, m, p2) and (m, p1, p2).
            std::size_t e = 0;
            while (m[e] < 0)
                ++e;
            const std::uint32_t p0 = v[e], p1 = v[(e + 1) % 3], p2 = v[(e + 2) % 3];
            pieces.push_back({p0, u(m[e]), p2});
            pieces.push_back({u(m[e]), p1, p2});
        }
        else
        {
            // Two split edges: rotate so that edge (p0, p1) is not split; (p1, p2) and (p2, p0)
            // are. The corner at p2 is cut off, the quad left split along its shorter diagonal
            // (ties to p0's diagonal).
            std::size_t e = 0;
            while (m[e] >= 0)
                ++e;
            const std::uint32_t p0 = v[e], p1 = v[(e + 1) % 3], p2 = v[(e + 2) % 3];
            const std::uint32_t a = u(m[(e + 1) % 3]); // on (p1, p2)
            const std::uint32_t b = u(m[(e + 2) % 3]); // on (p2, p0)
            pieces.push_back({b, a, p2});
            const auto& x = out.mesh.positions;
            if (glm::length(x[p0] - x[a]) <= glm::length(x[p1] - x[b]))
            {
                pieces.push_back({p0, p1, a});
                pieces.push_back({p0, a, b});
            }
            else
            {
                pieces.push_back({p0, p1, b});
                pieces.push_back({p1, a, b});
            }
        }
        for (const Triangle& p : pieces)
        {
            if (out.mesh.triangles.size() >= kMaxIndex)
                throw InvalidInputException("refine scalp: over 2^32 - 1 triangles");
            if (on_scalp[t])
                out.scalp.push_back(static_cast<std::uint32_t>(out.mesh.triangles.size()));
            out.mesh.triangles.push_back(p);
        }
    }
    return out;
}

} // namespace

RefinedScalp refine_scalp(const TriangleMesh& mesh, const std::vector<std::uint32_t>& scalp,
                          int levels)
{
    if (levels < 0 || levels > max_scalp_refine_levels)
        throw InvalidInputException("refine scalp: the levels must be in [0, " +
                                    std::to_string(max_scalp_refine_levels) + "], got " +
                                    std::to_string(levels));
    std::vector<std::uint8_t> on_scalp(mesh.triangles.size(), 0);
    for (std::uint32_t t : scalp)
    {
        if (t >= mesh.triangles.size())
            throw InvalidInputException("refine scalp: scalp triangle " + std::to_string(t) +
                                        " is out of range (the mesh has " +
                                        std::to_string(mesh.triangles.size()) + " triangles)");
        on_scalp[t] = 1;
    }
    RefinedScalp out;
    out.mesh = mesh;
    for (std::size_t t = 0; t < on_scalp.size(); ++t)
        if (on_scalp[t])
            out.scalp.push_back(static_cast<std::uint32_t>(t));
    for (int level = 0; level < levels; ++level)
    {
        std::vector<std::uint8_t> flags(out.mesh.triangles.size(), 0);
        for (std::uint32_t t : out.scalp)
            flags[t] = 1;
        out = refine_once(out.mesh, flags);
    }
    out.levels = levels;
    return out;
}

int scalp_refine_levels_for(std::size_t triangles, int wisps, int per_wisp)
{
    const double want = static_cast<double>(std::max(wisps, 1)) * std::max(per_wisp, 1);
    int levels = 0;
    double have = static_cast<double>(triangles);
    while (have < want && levels < max_scalp_refine_levels)
    {
        have *= 4.0;
        ++levels;
    }
    return levels;
}

} // namespace hair
