#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace hair {

using Triangle = std::array<std::uint32_t, 3>;

//! An indexed triangle mesh in head units. Triangles are counter-clockwise seen from outside.
struct TriangleMesh
{
    std::vector<glm::dvec3> positions;
    std::vector<Triangle> triangles;

    std::size_t vertex_count() const { return positions.size(); }
    std::size_t triangle_count() const { return triangles.size(); }
};

//! Area of triangle `t` (head units squared).
double triangle_area(const TriangleMesh& mesh, std::size_t t);

//! Unit normal of triangle `t` (zero vector for a degenerate triangle).
glm::dvec3 triangle_normal(const TriangleMesh& mesh, std::size_t t);

//! Barycentric weights (w0, w1, w2), summing to 1, of point `q` in the plane of triangle
//! `v`, from the Gram matrix of its edges (stable for thin triangles): for a point in the triangle
//! they are >= 0 up to rounding. Nullopt for a degenerate triangle. Inline: the closest-point
//! queries of the head and the scalp call it once per query.
inline std::optional<std::array<double, 3>> barycentric(const std::array<glm::dvec3, 3>& v,
                                                        const glm::dvec3& q)
{
    const glm::dvec3 e0 = v[1] - v[0];
    const glm::dvec3 e1 = v[2] - v[0];
    const glm::dvec3 r = q - v[0];
    const double d00 = glm::dot(e0, e0);
    const double d01 = glm::dot(e0, e1);
    const double d11 = glm::dot(e1, e1);
    const double denom = d00 * d11 - d01 * d01;
    if (!(denom > 0.0))
        return std::nullopt;
    const double d20 = glm::dot(r, e0);
    const double d21 = glm::dot(r, e1);
    const double b1 = (d11 * d20 - d01 * d21) / denom;
    const double b2 = (d00 * d21 - d01 * d20) / denom;
    return std::array<double, 3>{1.0 - b1 - b2, b1, b2};
}

//! Centroid of triangle `t`.
glm::dvec3 triangle_centroid(const TriangleMesh& mesh, std::size_t t);

//! Area-weighted vertex normals, unit length (zero for isolated vertices).
std::vector<glm::dvec3> vertex_normals(const TriangleMesh& mesh);

//! Writes an OBJ (`v` and `f` lines, 17 significant digits so positions round-trip).
//! \throw IOException when the file cannot be written.
void save_mesh_obj(const TriangleMesh& mesh, const std::string& path);

} // namespace hair
