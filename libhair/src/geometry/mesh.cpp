#include "hair/geometry/mesh.h"

#include <cstdio>
#include <fstream>

#include <glm/geometric.hpp>

#include "hair/base/errors.h"

namespace hair {

namespace {
glm::dvec3 cross_of(const TriangleMesh& mesh, std::size_t t)
{
    const Triangle& tri = mesh.triangles[t];
    const glm::dvec3& a = mesh.positions[tri[0]];
    return glm::cross(mesh.positions[tri[1]] - a, mesh.positions[tri[2]] - a);
}
} // namespace

double triangle_area(const TriangleMesh& mesh, std::size_t t)
{
    return 0.5 * glm::length(cross_of(mesh, t));
}

glm::dvec3 triangle_normal(const TriangleMesh& mesh, std::size_t t)
{
    const glm::dvec3 c = cross_of(mesh, t);
    const double len = glm::length(c);
    return len > 0.0 ? c / len : glm::dvec3(0.0);
}

glm::dvec3 triangle_centroid(const TriangleMesh& mesh, std::size_t t)
{
    const Triangle& tri = mesh.triangles[t];
    return (mesh.positions[tri[0]] + mesh.positions[tri[1]] + mesh.positions[tri[2]]) / 3.0;
}

std::vector<glm::dvec3> vertex_normals(const TriangleMesh& mesh)
{
    std::vector<glm::dvec3> normals(mesh.positions.size(), glm::dvec3(0.0));
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    {
        // The unnormalised cross product weights each face normal by twice its area.
        const glm::dvec3 c = cross_of(mesh, t);
        for (std::uint32_t v : mesh.triangles[t])
            normals[v] += c;
    }
    for (glm::dvec3& n : normals)
    {
        const double len = glm::length(n);
        n = len > 0.0 ? n / len : glm::dvec3(0.0);
    }
    return normals;
}

void save_mesh_obj(const TriangleMesh& mesh, const std::string& path)
{
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f)
        throw IOException(path + ": cannot open for writing");
    for (const glm::dvec3& p : mesh.positions)
        std::fprintf(f, "v %.17g %.17g %.17g\n", p.x, p.y, p.z);
    for (const Triangle& t : mesh.triangles)
        std::fprintf(f, "f %u %u %u\n", t[0] + 1, t[1] + 1, t[2] + 1);
    const bool ok = std::fflush(f) == 0 && !std::ferror(f);
    if (std::fclose(f) != 0 || !ok)
        throw IOException(path + ": write failed");
}

} // namespace hair
