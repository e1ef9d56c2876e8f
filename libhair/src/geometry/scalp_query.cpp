#include "hair/geometry/scalp_query.h"

#include <array>
#include <cmath>
#include <string>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <glm/geometric.hpp>

#include "hair/base/errors.h"

namespace hair {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Triangle3 = Kernel::Triangle_3;
using TriangleIterator = std::vector<Triangle3>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Point to_cgal(const glm::dvec3& p)
{
    return {p.x, p.y, p.z};
}
} // namespace

struct ScalpQuery::Impl
{
    std::vector<Triangle3> triangles;         // the tree's primitives refer into this
    std::vector<std::uint32_t> mesh_triangle; // primitive index -> mesh triangle index
    std::vector<std::array<glm::dvec3, 3>> positions;
    std::vector<std::array<glm::dvec3, 3>> normals;
    std::vector<glm::dvec3> face_normal;
    Tree tree;
};

ScalpQuery::ScalpQuery(const TriangleMesh& mesh, const std::vector<glm::dvec3>& vertex_normals,
                       const std::vector<std::uint32_t>& triangles)
    : impl_(std::make_unique<Impl>())
{
    if (triangles.empty())
        throw InvalidInputException("scalp query: no triangles given");
    if (vertex_normals.size() != mesh.positions.size())
        throw InvalidInputException("scalp query: " + std::to_string(vertex_normals.size()) +
                                    " vertex normals for " + std::to_string(mesh.positions.size()) +
                                    " vertices");
    Impl& d = *impl_;
    d.triangles.reserve(triangles.size());
    d.mesh_triangle.reserve(triangles.size());
    d.positions.reserve(triangles.size());
    d.normals.reserve(triangles.size());
    d.face_normal.reserve(triangles.size());
    for (std::size_t i = 0; i < triangles.size(); ++i)
    {
        const std::uint32_t t = triangles[i];
        if (t >= mesh.triangles.size())
            throw InvalidInputException("scalp query: triangles[" + std::to_string(i) +
                                        "] = " + std::to_string(t) + " is out of range (" +
                                        std::to_string(mesh.triangles.size()) + " triangles)");
        const Triangle& tri = mesh.triangles[t];
        for (std::uint32_t v : tri)
            if (v >= mesh.positions.size())
                throw InvalidInputException("scalp query: triangle " + std::to_string(t) +
                                            " refers to vertex " + std::to_string(v) +
                                            ", out of range");
        const std::array<glm::dvec3, 3> p{mesh.positions[tri[0]], mesh.positions[tri[1]],
                                          mesh.positions[tri[2]]};
        d.triangles.emplace_back(to_cgal(p[0]), to_cgal(p[1]), to_cgal(p[2]));
        d.mesh_triangle.push_back(t);
        d.positions.push_back(p);
        d.normals.push_back(
            {vertex_normals[tri[0]], vertex_normals[tri[1]], vertex_normals[tri[2]]});
        d.face_normal.push_back(triangle_normal(mesh, t));
    }
    d.tree.insert(d.triangles.cbegin(), d.triangles.cend());
    d.tree.build();
    d.tree.accelerate_distance_queries();
}

ScalpQuery::~ScalpQuery() = default;

SurfacePoint ScalpQuery::closest(const glm::dvec3& p) const
{
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw InvalidInputException("scalp query: query point is not finite");
    const Impl& d = *impl_;
    const auto hit = d.tree.closest_point_and_primitive(to_cgal(p));
    const std::size_t i = static_cast<std::size_t>(hit.second - d.triangles.cbegin());

    SurfacePoint out;
    out.position = {hit.first.x(), hit.first.y(), hit.first.z()};
    out.triangle = d.mesh_triangle[i];

    // The normal interpolated at the closest point (it lies in the triangle, so its barycentric
    // weights are >= 0 up to rounding).
    glm::dvec3 n(0.0);
    if (const auto b = barycentric(d.positions[i], out.position))
        n = (*b)[0] * d.normals[i][0] + (*b)[1] * d.normals[i][1] + (*b)[2] * d.normals[i][2];
    const double len = glm::length(n);
    if (len > 0.0 && std::isfinite(len))
        out.normal = n / len;
    else if (glm::length(d.face_normal[i]) > 0.0)
        out.normal = d.face_normal[i];
    return out;
}

} // namespace hair
