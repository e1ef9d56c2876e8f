#include "hair/geometry/rotation_minimizing_frames.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "hair/base/errors.h"

namespace hair {

glm::dvec3 any_perpendicular(const glm::dvec3& v)
{
    // Cross with the world axis least aligned with v: never near-parallel.
    const glm::dvec3 a = std::abs(v.x) <= std::abs(v.y) && std::abs(v.x) <= std::abs(v.z)
                             ? glm::dvec3(1.0, 0.0, 0.0)
                             : (std::abs(v.y) <= std::abs(v.z) ? glm::dvec3(0.0, 1.0, 0.0)
                                                               : glm::dvec3(0.0, 0.0, 1.0));
    return glm::normalize(glm::cross(v, a));
}

std::vector<Frame> rotation_minimizing_frames(const std::vector<glm::dvec3>& points,
                                              const std::vector<glm::dvec3>& tangents,
                                              const glm::dvec3& initial_normal)
{
    if (points.empty() || points.size() != tangents.size())
        throw InvalidInputException("rotation-minimising frames need as many tangents as points (" +
                                    std::to_string(points.size()) + " points, " +
                                    std::to_string(tangents.size()) + " tangents)");
    std::vector<Frame> frames(points.size());
    Frame& f0 = frames[0];
    f0.tangent = tangents[0];
    glm::dvec3 r = initial_normal - glm::dot(initial_normal, f0.tangent) * f0.tangent;
    const double rl = glm::length(r);
    f0.normal = rl > 1e-12 ? r / rl : any_perpendicular(f0.tangent);
    f0.binormal = glm::cross(f0.tangent, f0.normal);

    for (std::size_t i = 0; i + 1 < points.size(); ++i)
    {
        const Frame& f = frames[i];
        Frame& g = frames[i + 1];
        g.tangent = tangents[i + 1];
        // First reflection across the plane bisecting x_i x_{i+1}, then a second one that maps
        // the reflected tangent onto t_{i+1}.
        const glm::dvec3 v1 = points[i + 1] - points[i];
        const double c1 = glm::dot(v1, v1);
        glm::dvec3 r_l = f.normal, t_l = f.tangent;
        if (c1 > 0.0)
        {
            r_l = f.normal - (2.0 / c1) * glm::dot(v1, f.normal) * v1;
            t_l = f.tangent - (2.0 / c1) * glm::dot(v1, f.tangent) * v1;
        }
        const glm::dvec3 v2 = g.tangent - t_l;
        const double c2 = glm::dot(v2, v2);
        glm::dvec3 n = c2 > 0.0 ? r_l - (2.0 / c2) * glm::dot(v2, r_l) * v2 : r_l;
        // Re-orthonormalise against round-off drift over long strands.
        n -= glm::dot(n, g.tangent) * g.tangent;
        const double nl = glm::length(n);
        g.normal = nl > 1e-12 ? n / nl : any_perpendicular(g.tangent);
        g.binormal = glm::cross(g.tangent, g.normal);
    }
    return frames;
}

} // namespace hair
