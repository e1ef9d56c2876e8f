#include "head/mesh_soup.h"

#include <array>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <unordered_map>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>

#include <glm/geometric.hpp>

#include "hair/base/errors.h"

namespace hair::detail {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Polygon = std::vector<std::size_t>;

struct PositionHash
{
    std::size_t operator()(const std::array<double, 3>& p) const
    {
        std::size_t h = 0;
        for (double c : p)
        {
            std::uint64_t bits = 0;
            std::memcpy(&bits, &c, sizeof bits);
            h ^= std::hash<std::uint64_t>()(bits) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
        }
        return h;
    }
};

// Adding +0.0 turns -0.0 into +0.0, so that both merge and hash alike.
std::array<double, 3> key_of(const Point& p)
{
    return {p.x() + 0.0, p.y() + 0.0, p.z() + 0.0};
}

glm::dvec3 to_glm(const Point& p)
{
    return {p.x(), p.y(), p.z()};
}

// Whether `b` is `a` up to rotation (same winding), for counting flipped triangles.
bool same_winding(const std::array<std::size_t, 3>& a, const std::array<std::size_t, 3>& b)
{
    for (int r = 0; r < 3; ++r)
        if (a[0] == b[r] && a[1] == b[(r + 1) % 3] && a[2] == b[(r + 2) % 3])
            return true;
    return false;
}

std::size_t find_root(std::vector<std::size_t>& parent, std::size_t v)
{
    while (parent[v] != v)
    {
        parent[v] = parent[parent[v]];
        v = parent[v];
    }
    return v;
}

} // namespace

TriangleMesh repair_soup(const std::string& path, const std::vector<SoupPoint>& soup,
                         const std::vector<SoupPolygon>& polygons, MeshLoadReport& rep)
{
    std::vector<Point> points;
    points.reserve(soup.size());
    for (const SoupPoint& p : soup)
        points.emplace_back(p.x, p.y, p.z);

    // Exact-duplicate merge: a hash map is enough because welded seams repeat coordinates
    // bit for bit, and it keeps the first occurrence's numbering order.
    std::vector<Point> merged;
    merged.reserve(points.size());
    std::vector<std::size_t> to_merged(points.size());
    std::unordered_map<std::array<double, 3>, std::size_t, PositionHash> index_of;
    index_of.reserve(points.size());
    for (std::size_t v = 0; v < points.size(); ++v)
    {
        const auto [it, inserted] = index_of.emplace(key_of(points[v]), merged.size());
        if (inserted)
            merged.push_back(points[v]);
        to_merged[v] = it->second;
    }
    rep.merged_vertices = points.size() - merged.size();

    std::vector<Polygon> triangles;
    triangles.reserve(polygons.size());
    for (const SoupPolygon& poly : polygons)
    {
        if (poly.size() < 3)
        {
            ++rep.dropped_degenerate;
            continue;
        }
        for (std::size_t k = 1; k + 1 < poly.size(); ++k)
        {
            const std::size_t a = to_merged[poly[0]];
            const std::size_t b = to_merged[poly[k]];
            const std::size_t c = to_merged[poly[k + 1]];
            const glm::dvec3 pa = to_glm(merged[a]);
            const glm::dvec3 cr = glm::cross(to_glm(merged[b]) - pa, to_glm(merged[c]) - pa);
            if (a == b || b == c || a == c || cr == glm::dvec3(0.0))
            {
                ++rep.dropped_degenerate;
                continue;
            }
            triangles.push_back({a, b, c});
        }
    }
    if (triangles.empty())
        throw MeshException(path + ": no triangles (all " + std::to_string(polygons.size()) +
                            " polygons are degenerate)");

    std::vector<std::array<std::size_t, 3>> original(triangles.size());
    for (std::size_t t = 0; t < triangles.size(); ++t)
        original[t] = {triangles[t][0], triangles[t][1], triangles[t][2]};

    // Orienting may split non-manifold vertices: the copies are appended, so the merged
    // numbering (and with it file_to_mesh_vertex) stays valid.
    const std::size_t merged_count = merged.size();
    CGAL::Polygon_mesh_processing::orient_polygon_soup(merged, triangles);
    if (merged.size() >= std::numeric_limits<std::uint32_t>::max())
        throw MeshException(path + ": too many vertices (" + std::to_string(merged.size()) + ")");
    // Every appended copy has the coordinates of its original, which are unique after merging.
    std::vector<std::size_t> origin(merged.size());
    std::iota(origin.begin(), origin.end(), std::size_t{0});
    for (std::size_t v = merged_count; v < merged.size(); ++v)
        origin[v] = index_of.at(key_of(merged[v]));

    TriangleMesh mesh;
    mesh.positions.reserve(merged.size());
    for (const Point& p : merged)
        mesh.positions.push_back(to_glm(p));
    mesh.triangles.reserve(triangles.size());
    for (const Polygon& t : triangles)
        mesh.triangles.push_back({static_cast<std::uint32_t>(t[0]),
                                  static_cast<std::uint32_t>(t[1]),
                                  static_cast<std::uint32_t>(t[2])});

    // Orientation is only consistent per connected piece; make each piece face outward by its
    // signed volume about its own area centroid, which works for neck-open heads too.
    std::vector<std::size_t> parent(mesh.positions.size());
    std::iota(parent.begin(), parent.end(), std::size_t{0});
    for (const Triangle& t : mesh.triangles)
        for (int k = 1; k < 3; ++k)
        {
            const std::size_t ra = find_root(parent, t[0]);
            const std::size_t rb = find_root(parent, t[static_cast<std::size_t>(k)]);
            if (ra != rb)
                parent[std::max(ra, rb)] = std::min(ra, rb);
        }
    std::unordered_map<std::size_t, std::size_t> component_of_root;
    std::vector<std::size_t> component(mesh.triangles.size());
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    {
        const std::size_t root = find_root(parent, mesh.triangles[t][0]);
        component[t] = component_of_root.emplace(root, component_of_root.size()).first->second;
    }
    const std::size_t pieces = component_of_root.size();
    std::vector<glm::dvec3> weighted_centroid(pieces, glm::dvec3(0.0));
    std::vector<double> area(pieces, 0.0);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    {
        const double a = triangle_area(mesh, t);
        weighted_centroid[component[t]] += a * triangle_centroid(mesh, t);
        area[component[t]] += a;
    }
    std::vector<double> volume(pieces, 0.0);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    {
        const std::size_t c = component[t];
        const glm::dvec3 centre = area[c] > 0.0 ? weighted_centroid[c] / area[c] : glm::dvec3(0.0);
        volume[c] += glm::dot(triangle_centroid(mesh, t) - centre, triangle_normal(mesh, t)) *
                     triangle_area(mesh, t);
    }
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        if (volume[component[t]] < 0.0)
            std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);

    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    {
        const Triangle& tri = mesh.triangles[t];
        const std::array<std::size_t, 3> back{origin[tri[0]], origin[tri[1]], origin[tri[2]]};
        if (!same_winding(original[t], back))
            ++rep.flipped_triangles;
    }

    rep.file_to_mesh_vertex.resize(points.size());
    for (std::size_t v = 0; v < points.size(); ++v)
        rep.file_to_mesh_vertex[v] = static_cast<std::uint32_t>(to_merged[v]);
    return mesh;
}

} // namespace hair::detail
