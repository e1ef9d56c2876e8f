#include "hair/head/head_volume.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <unordered_map>
#include <vector>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Intersections_3/Segment_3_Triangle_3.h>
#include <CGAL/Intersections_3/Sphere_3_Triangle_3.h>
#include <CGAL/Simple_cartesian.h>

#include <glm/geometric.hpp>

#include "hair/base/errors.h"

namespace hair {

namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Triangle3 = Kernel::Triangle_3;
using TriangleIterator = std::vector<Triangle3>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Point to_cgal(const glm::dvec3& p)
{
    return {p.x, p.y, p.z};
}

glm::dvec3 unit_or(const glm::dvec3& v, const glm::dvec3& fallback)
{
    const double len = glm::length(v);
    return len > 0.0 && std::isfinite(len) ? v / len : fallback;
}

// The interior angle of triangle (a, b, c) at a.
double angle_at(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c)
{
    const glm::dvec3 u = b - a;
    const glm::dvec3 v = c - a;
    return std::atan2(glm::length(glm::cross(u, v)), glm::dot(u, v));
}
} // namespace

struct HeadVolume::Impl
{
    std::vector<Triangle3> triangles; // the tree's primitives refer into this
    std::vector<std::array<glm::dvec3, 3>> positions;
    std::vector<glm::dvec3> face_normal;
    // Per primitive: the pseudo-normals of its vertices and of its edges (edge k is opposite
    // vertex k).
    std::vector<std::array<glm::dvec3, 3>> vertex_normal;
    std::vector<std::array<glm::dvec3, 3>> edge_normal;
    std::vector<std::uint32_t> mesh_triangle; // primitive -> mesh triangle
    std::vector<std::uint32_t> primitive;     // mesh triangle -> primitive (or none)
    Tree tree;

    HeadDistance answer(const glm::dvec3& p, const Tree::Point_and_primitive_id& hit) const;
};

HeadVolume::HeadVolume(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>())
{
    Impl& d = *impl_;
    const std::size_t nv = mesh.positions.size();
    std::vector<glm::dvec3> vertex_sum(nv, glm::dvec3(0.0));
    std::unordered_map<std::uint64_t, glm::dvec3> edge_sum;
    std::vector<std::array<std::uint32_t, 3>> kept;
    kept.reserve(mesh.triangles.size());
    auto edge_key = [](std::uint32_t a, std::uint32_t b) {
        return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
    };
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    {
        const Triangle& tri = mesh.triangles[t];
        for (std::uint32_t v : tri)
            if (v >= nv)
                throw InvalidInputException("head volume: triangle " + std::to_string(t) +
                                            " refers to vertex " + std::to_string(v) +
                                            ", out of range (" + std::to_string(nv) + " vertices)");
        const std::array<glm::dvec3, 3> p{mesh.positions[tri[0]], mesh.positions[tri[1]],
                                          mesh.positions[tri[2]]};
        const glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
        const double len = glm::length(n);
        if (!(len > 0.0) || !std::isfinite(len))
            continue;
        const glm::dvec3 unit = n / len;
        for (int k = 0; k < 3; ++k)
        {
            vertex_sum[tri[k]] += angle_at(p[k], p[(k + 1) % 3], p[(k + 2) % 3]) * unit;
            edge_sum[edge_key(tri[(k + 1) % 3], tri[(k + 2) % 3])] += unit;
        }
        kept.push_back(tri);
        d.mesh_triangle.push_back(static_cast<std::uint32_t>(t));
        d.positions.push_back(p);
        d.face_normal.push_back(unit);
    }
    if (kept.empty())
        throw InvalidInputException("head volume: the mesh has no triangle of positive area");

    d.primitive.assign(mesh.triangles.size(), 0);
    for (std::size_t i = 0; i < kept.size(); ++i)
        d.primitive[d.mesh_triangle[i]] = static_cast<std::uint32_t>(i);
    d.triangles.reserve(kept.size());
    d.vertex_normal.reserve(kept.size());
    d.edge_normal.reserve(kept.size());
    for (std::size_t i = 0; i < kept.size(); ++i)
    {
        const auto& tri = kept[i];
        const auto& p = d.positions[i];
        d.triangles.emplace_back(to_cgal(p[0]), to_cgal(p[1]), to_cgal(p[2]));
        std::array<glm::dvec3, 3> vn;
        std::array<glm::dvec3, 3> en;
        for (int k = 0; k < 3; ++k)
        {
            vn[k] = unit_or(vertex_sum[tri[k]], d.face_normal[i]);
            en[k] =
                unit_or(edge_sum[edge_key(tri[(k + 1) % 3], tri[(k + 2) % 3])], d.face_normal[i]);
        }
        d.vertex_normal.push_back(vn);
        d.edge_normal.push_back(en);
    }
    d.tree.insert(d.triangles.cbegin(), d.triangles.cend());
    d.tree.build();
    d.tree.accelerate_distance_queries();
}

HeadVolume::~HeadVolume() = default;

namespace {
void check_finite(const glm::dvec3& p)
{
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw InvalidInputException("head volume: query point is not finite");
}
} // namespace

HeadDistance HeadVolume::query(const glm::dvec3& p) const
{
    check_finite(p);
    return impl_->answer(p, impl_->tree.closest_point_and_primitive(to_cgal(p)));
}

HeadDistance HeadVolume::query(const glm::dvec3& p, const HeadDistance& near) const
{
    check_finite(p);
    const Impl& d = *impl_;
    const std::uint32_t primitive =
        near.triangle < d.primitive.size() ? d.primitive[near.triangle] : 0;
    const Tree::Point_and_primitive_id hint(to_cgal(near.closest),
                                            d.triangles.cbegin() + primitive);
    return d.answer(p, d.tree.closest_point_and_primitive(to_cgal(p), hint));
}

HeadDistance HeadVolume::Impl::answer(const glm::dvec3& p,
                                      const Tree::Point_and_primitive_id& hit) const
{
    const Impl& d = *this;
    const std::size_t i = static_cast<std::size_t>(hit.second - d.triangles.cbegin());
    HeadDistance out;
    out.closest = {hit.first.x(), hit.first.y(), hit.first.z()};
    out.triangle = d.mesh_triangle[i];

    // Which feature of the triangle the closest point lies on, from its barycentric weights:
    // the interior (face normal), an edge (its two faces' mean) or a vertex (angle-weighted).
    // (Positive area: zero-area triangles are not in the tree.)
    const std::array<double, 3> b =
        barycentric(d.positions[i], out.closest).value_or(std::array<double, 3>{1.0, 0.0, 0.0});
    constexpr double on_boundary = 1e-9;
    int zeros = 0;
    int zero = -1;
    int nonzero = -1;
    for (int k = 0; k < 3; ++k)
    {
        if (b[k] <= on_boundary)
        {
            ++zeros;
            zero = k;
        }
        else
            nonzero = k;
    }
    if (zeros == 0)
        out.normal = d.face_normal[i];
    else if (zeros == 1)
        out.normal = d.edge_normal[i][zero];
    else
        out.normal = d.vertex_normal[i][nonzero >= 0 ? nonzero : 0];

    const glm::dvec3 delta = p - out.closest;
    const double distance = glm::length(delta);
    out.signed_distance = glm::dot(delta, out.normal) < 0.0 ? -distance : distance;
    return out;
}

bool HeadVolume::clear_of_surface(const glm::dvec3& from, const glm::dvec3& p, double margin) const
{
    check_finite(from);
    check_finite(p);
    const Impl& d = *impl_;
    if (d.tree.do_intersect(Kernel::Sphere_3(to_cgal(p), margin * margin)))
        return false;
    return from == p || !d.tree.do_intersect(Kernel::Segment_3(to_cgal(from), to_cgal(p)));
}

glm::dvec3 HeadVolume::push_out(const glm::dvec3& p, double margin) const
{
    const HeadDistance h = query(p);
    if (h.signed_distance >= margin)
        return p;
    return h.closest + margin * h.normal;
}

} // namespace hair
