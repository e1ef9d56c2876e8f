#pragma once
// Fixtures built in code for libhair tests: tiny meshes, heads and styles with known answers.

#include <cmath>
#include <map>
#include <vector>

#include <glm/geometric.hpp>

#include "hair/head/head.h"
#include "hair/geometry/mesh.h"
#include "hair/style/style_document.h"

namespace hair::test {

//! Icosphere of radius `r` centred at the origin, `levels` midpoint subdivisions (20 * 4^levels
//! triangles), counter-clockwise outward. Symmetric under x -> -x.
inline TriangleMesh make_icosphere(double r, int levels)
{
    const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
    TriangleMesh m;
    m.positions = {{-1, phi, 0}, {1, phi, 0}, {-1, -phi, 0}, {1, -phi, 0},
                   {0, -1, phi}, {0, 1, phi}, {0, -1, -phi}, {0, 1, -phi},
                   {phi, 0, -1}, {phi, 0, 1}, {-phi, 0, -1}, {-phi, 0, 1}};
    m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                   {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                   {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                   {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    for (int l = 0; l < levels; ++l)
    {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
        auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
            const auto key = std::minmax(a, b);
            const auto it = mid.find(key);
            if (it != mid.end())
                return it->second;
            m.positions.push_back(0.5 * (m.positions[a] + m.positions[b]));
            const auto idx = static_cast<std::uint32_t>(m.positions.size() - 1);
            mid.emplace(key, idx);
            return idx;
        };
        std::vector<Triangle> next;
        for (const Triangle& t : m.triangles)
        {
            const std::uint32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]),
                                ca = midpoint(t[2], t[0]);
            next.push_back({t[0], ab, ca});
            next.push_back({t[1], bc, ab});
            next.push_back({t[2], ca, bc});
            next.push_back({ab, bc, ca});
        }
        m.triangles = std::move(next);
    }
    for (glm::dvec3& p : m.positions)
        p = r * glm::normalize(p);
    return m;
}

//! Triangles of `mesh` whose centroid has y > y_min: a "scalp" cap on a sphere.
inline std::vector<std::uint32_t> triangles_above(const TriangleMesh& mesh, double y_min)
{
    std::vector<std::uint32_t> out;
    for (std::uint32_t t = 0; t < mesh.triangle_count(); ++t)
        if (triangle_centroid(mesh, t).y > y_min)
            out.push_back(t);
    return out;
}

//! A sphere head of radius 9 cm with its upper cap (y > 2 cm) as scalp.
inline Head make_sphere_head(int levels = 3)
{
    TriangleMesh mesh = make_icosphere(9.0, levels);
    auto scalp = triangles_above(mesh, 2.0);
    return Head(std::move(mesh), LengthUnit{"cm", 1.0}, std::move(scalp));
}

//! A wisp on `triangles` with a straight-up-then-bent key strand of `n` control points.
inline Wisp make_wisp(const Head& head, std::uint32_t id, std::vector<std::uint32_t> triangles,
                      int n = 5, double step = 1.5)
{
    Wisp w;
    w.id = id;
    w.name = "w" + std::to_string(id);
    w.triangles = std::move(triangles);
    const glm::dvec3 root = triangle_centroid(head.mesh(), w.triangles[0]);
    const glm::dvec3 normal = glm::normalize(root);
    glm::dvec3 side = glm::normalize(glm::cross(normal, glm::dvec3(0.0, 0.0, 1.0)));
    if (!std::isfinite(side.x))
        side = {1.0, 0.0, 0.0};
    for (int i = 0; i < n; ++i)
    {
        const double s = step * i;
        w.control_points.push_back(
            ControlPoint{root + s * normal + 0.08 * s * s * side, {1.0, 0.0, 0.0, 0.0}});
    }
    return w;
}

} // namespace hair::test
