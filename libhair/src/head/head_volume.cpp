// STAND-IN for the lead's HeadVolume (see head_volume.h): the closest point of the whole mesh
// (the scalp query's AABB tree over every triangle) and the sign from the smooth normal there.

#include "hair/head/head_volume.h"

#include <cstdint>
#include <numeric>
#include <vector>

#include <glm/geometric.hpp>

#include "hair/geometry/scalp_query.h"

namespace hair {

namespace {
std::vector<std::uint32_t> solid_triangles(const TriangleMesh& mesh)
{
    std::vector<std::uint32_t> out;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        if (triangle_area(mesh, t) > 0.0)
            out.push_back(static_cast<std::uint32_t>(t));
    return out;
}
} // namespace

HeadVolume::HeadVolume(const TriangleMesh& mesh)
    : query_(std::make_unique<ScalpQuery>(mesh, vertex_normals(mesh), solid_triangles(mesh)))
{}

HeadVolume::~HeadVolume() = default;

HeadDistance HeadVolume::query(const glm::dvec3& p) const
{
    const SurfacePoint s = query_->closest(p);
    HeadDistance out;
    out.closest = s.position;
    out.normal = s.normal;
    const double d = glm::length(p - s.position);
    out.signed_distance = glm::dot(p - s.position, s.normal) < 0.0 ? -d : d;
    return out;
}

double HeadVolume::signed_distance(const glm::dvec3& p) const
{
    return query(p).signed_distance;
}

bool HeadVolume::inside(const glm::dvec3& p) const
{
    return signed_distance(p) < 0.0;
}

glm::dvec3 HeadVolume::push_out(const glm::dvec3& p, double margin) const
{
    const HeadDistance d = query(p);
    if (d.signed_distance >= margin)
        return p;
    return d.closest + margin * d.normal;
}

} // namespace hair
