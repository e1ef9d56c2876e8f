#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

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

//! Centroid of triangle `t`.
glm::dvec3 triangle_centroid(const TriangleMesh& mesh, std::size_t t);

//! Area-weighted vertex normals, unit length (zero for isolated vertices).
std::vector<glm::dvec3> vertex_normals(const TriangleMesh& mesh);

//! Writes an OBJ (`v` and `f` lines, 17 significant digits so positions round-trip).
//! \throw IOException when the file cannot be written.
void save_mesh_obj(const TriangleMesh& mesh, const std::string& path);

} // namespace hair
