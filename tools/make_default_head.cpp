// make_default_head: generates the built-in default head (data/mannequin_head.obj and its scalp
// sidecar data/mannequin_head.scalp.txt), verifies it and optionally renders a preview.
//
// The head is the zero set of a smooth implicit field (polynomial smooth-min union of ellipsoids,
// capsules and a rounded cylinder), meshed by mapping a subdivided icosphere along rays from an
// interior centre onto the surface. The field is a star-shaped deformation of a sphere, so the mesh
// keeps the sphere's topology (closed, genus 0) as long as no triangle flips; tangential relaxation
// then evens out triangle sizes, and an explicit mirror map keeps the mesh exactly symmetric.
//
// Usage: make_default_head [OUT_DIR] [--preview FILE.png|FILE.ppm]

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include "hair/geometry/mesh.h"

#include "preview_render.h"

namespace {

using glm::dvec2;
using glm::dvec3;
using hair::Triangle;
using hair::TriangleMesh;

// ---------------------------------------------------------------------------------------------
// Implicit field (cm; Y up, face towards +Z, origin near the ear canals)
// ---------------------------------------------------------------------------------------------

//! Polynomial smooth minimum; commutative bit for bit, which the exact symmetry relies on.
double smin(double a, double b, double k)
{
    const double h = std::max(k - std::abs(a - b), 0.0) / k;
    return std::min(a, b) - h * h * k * 0.25;
}

double smax(double a, double b, double k)
{
    return -smin(-a, -b, k);
}

dvec3 mirror(const dvec3& p)
{
    return {-p.x, p.y, p.z};
}

//! Ellipsoid distance bound (Quilez); close to a true distance near the surface, which keeps the
//! blend radii meaningful in centimetres.
double ellipsoid(const dvec3& p, const dvec3& c, const dvec3& r)
{
    const dvec3 q = p - c;
    const double k0 = glm::length(q / r);
    const double k1 = glm::length(q / (r * r));
    if (k1 == 0.0)
        return -std::min({r.x, r.y, r.z});
    return k0 * (k0 - 1.0) / k1;
}

double sphere(const dvec3& p, const dvec3& c, double r)
{
    return glm::length(p - c) - r;
}

double capsule(const dvec3& p, const dvec3& a, const dvec3& b, double r)
{
    const dvec3 pa = p - a;
    const dvec3 ba = b - a;
    const double h = std::clamp(glm::dot(pa, ba) / glm::dot(ba, ba), 0.0, 1.0);
    return glm::length(pa - ba * h) - r;
}

//! Capsule whose radius changes linearly from r1 at `a` to r2 at `b` (Quilez's round cone).
double round_cone(const dvec3& p, const dvec3& a, const dvec3& b, double r1, double r2)
{
    const dvec3 ba = b - a;
    const double l2 = glm::dot(ba, ba);
    const double rr = r1 - r2;
    const double a2 = l2 - rr * rr;
    const double il2 = 1.0 / l2;
    const dvec3 pa = p - a;
    const double y = glm::dot(pa, ba);
    const double z = y - l2;
    const dvec3 w = pa * l2 - ba * y;
    const double x2 = glm::dot(w, w);
    const double y2 = y * y * l2;
    const double z2 = z * z * l2;
    const double k = (rr > 0.0 ? 1.0 : -1.0) * rr * rr * x2;
    if ((z > 0.0 ? 1.0 : -1.0) * a2 * z2 > k)
        return std::sqrt(x2 + z2) * il2 - r2;
    if ((y > 0.0 ? 1.0 : -1.0) * a2 * y2 < k)
        return std::sqrt(x2 + y2) * il2 - r1;
    return (std::sqrt(x2 * a2 * il2) + y * rr) * il2 - r1;
}

//! Rotation about Y then X, for the tilted ears (angles in radians).
dvec3 rotate_yx(const dvec3& v, double yaw, double pitch)
{
    const double cy = std::cos(yaw), sy = std::sin(yaw);
    const dvec3 a{cy * v.x + sy * v.z, v.y, -sy * v.x + cy * v.z};
    const double cp = std::cos(pitch), sp = std::sin(pitch);
    return {a.x, cp * a.y - sp * a.z, sp * a.y + cp * a.z};
}

// Every off-centre part is defined for the right side (+X) and united with its mirror image by
// `paired`, so that f(-x, y, z) == f(x, y, z) exactly without a crease at x = 0.
template <class F>
double paired(const dvec3& p, double k, F part)
{
    return smin(part(p), part(mirror(p)), k);
}

//! One ear (right side): a flattened, tilted ellipsoid with a hollow (the concha).
double ear_part(const dvec3& p)
{
    const dvec3 c{7.05, 0.2, -1.0};
    // Local frame: the ear's back edge stands off the skull and its top leans backwards.
    const dvec3 q = rotate_yx(p - c, -0.30, 0.25);
    double d = ellipsoid(q, dvec3{0.0}, dvec3{0.68, 3.2, 1.9});
    // The hollow on the outer face reads as an ear rather than a flat disc.
    d = smax(d, -ellipsoid(q, dvec3{0.85, 0.15, 0.15}, dvec3{0.55, 1.9, 1.05}), 0.5);
    return d;
}

double ear_field(const dvec3& p)
{
    return std::min(ear_part(p), ear_part(mirror(p)));
}

double head_field(const dvec3& p)
{
    // Cranium, a little narrower at the front than at the back, as seen from above.
    const dvec3 cc{0.0, 3.7, -0.85};
    const dvec3 cr{7.35, 8.8, 9.8};
    const double taper = 1.0 - 0.06 * std::clamp((p.z - cc.z) / cr.z, -1.0, 1.0);
    double d = ellipsoid(dvec3{p.x / taper, p.y, p.z}, cc, cr);
    // Forehead: steepens the front of the cranium above the brows.
    d = smin(d, ellipsoid(p, {0.0, 5.0, 3.4}, {5.9, 5.3, 5.75}), 2.5);
    // Brow ridge.
    d = smin(d, ellipsoid(p, {0.0, 2.35, 7.5}, {5.1, 1.35, 1.9}), 1.6);
    // Mid face (cheeks, upper jaw) and the muzzle around the mouth.
    d = smin(d, ellipsoid(p, {0.0, -1.6, 4.1}, {5.9, 5.9, 4.9}), 2.5);
    d = smin(d, ellipsoid(p, {0.0, -5.7, 5.8}, {3.3, 2.6, 3.0}), 2.0);
    // Cheekbones.
    d = smin(d,
             paired(p, 1.0,
                    [](const dvec3& q) {
                        return ellipsoid(q, {4.3, -0.6, 5.7}, {2.0, 1.6, 2.2});
                    }),
             1.6);
    // Mandible: from the jaw angle to the chin on each side, then the chin itself.
    d = smin(d,
             paired(p, 2.5,
                    [](const dvec3& q) {
                        return capsule(q, {4.7, -6.9, -0.2}, {1.5, -9.6, 6.1}, 1.0);
                    }),
             2.2);
    d = smin(d, ellipsoid(p, {0.0, -9.3, 7.2}, {2.6, 1.45, 1.5}), 2.4);
    // Eye sockets carved out, then closed eyelids over the eyeballs.
    d = smax(d,
             -paired(p, 0.5,
                     [](const dvec3& q) {
                         return sphere(q, {3.25, 0.95, 9.0}, 1.75);
                     }),
             1.2);
    d = smin(d,
             paired(p, 0.5,
                    [](const dvec3& q) {
                        return ellipsoid(q, {3.2, 0.85, 7.55}, {1.45, 1.1, 1.35});
                    }),
             0.7);
    // Lips.
    d = smin(d, ellipsoid(p, {0.0, -5.05, 8.75}, {2.3, 0.6, 0.8}), 0.6);
    d = smin(d, ellipsoid(p, {0.0, -6.3, 8.55}, {2.0, 0.65, 0.8}), 0.6);
    // Nose: a tapered round cone from the root to the tip, narrowed sideways, plus the wings.
    const double nose =
        round_cone(dvec3{p.x * 1.35, p.y, p.z}, {0.0, 1.4, 8.85}, {0.0, -2.45, 10.55}, 0.5, 0.88);
    d = smin(d, nose, 0.9);
    d = smin(d,
             paired(p, 0.6,
                    [](const dvec3& q) {
                        return ellipsoid(q, {1.15, -2.9, 9.45}, {0.8, 0.65, 0.85});
                    }),
             0.6);
    // Neck: a vertical rounded elliptic cylinder, closed flat at the bottom, blended generously
    // into jaw and skull.
    {
        const dvec3 nc{0.0, 0.0, -1.25};
        const dvec2 nr{5.65, 5.4};
        const double bottom = -18.8;
        const double top = -2.0;
        const double rb = 1.2;
        const dvec2 e{(p.x - nc.x) / nr.x, (p.z - nc.z) / nr.y};
        const double radial = (glm::length(e) - 1.0) * std::min(nr.x, nr.y);
        const double vertical = std::max(bottom - p.y, p.y - top);
        const dvec2 q{radial + rb, vertical + rb};
        const double neck =
            glm::length(glm::max(q, dvec2{0.0})) + std::min(std::max(q.x, q.y), 0.0) - rb;
        d = smin(d, neck, 3.0);
    }
    // Ears last, with a small blend so they stay distinct.
    d = smin(d, ear_field(p), 0.9);
    return d;
}

dvec3 field_gradient(const dvec3& p)
{
    const double h = 1e-5;
    return {(head_field(p + dvec3{h, 0, 0}) - head_field(p - dvec3{h, 0, 0})) / (2 * h),
            (head_field(p + dvec3{0, h, 0}) - head_field(p - dvec3{0, h, 0})) / (2 * h),
            (head_field(p + dvec3{0, 0, h}) - head_field(p - dvec3{0, 0, h})) / (2 * h)};
}

//! Newton steps along the gradient onto the zero set.
dvec3 project_to_surface(dvec3 p)
{
    for (int i = 0; i < 6; ++i)
    {
        const double f = head_field(p);
        const dvec3 g = field_gradient(p);
        const double g2 = glm::dot(g, g);
        if (g2 < 1e-12)
            break;
        p -= g * (f / g2);
        if (std::abs(f) < 1e-10)
            break;
    }
    return p;
}

// The centre all rays start from: inside the head at mouth height, so that the face, the underside
// of the chin and the neck are all seen from it.
const dvec3 ray_centre{0.0, -3.0, -0.8};

//! The outermost crossing of the ray from `ray_centre` along unit `dir`.
dvec3 cast_ray(const dvec3& dir)
{
    const double step = 0.02;
    double t_out = 40.0;
    while (t_out > 0.0 && head_field(ray_centre + dir * (t_out - step)) > 0.0)
        t_out -= step;
    double t_in = t_out - step;
    for (int i = 0; i < 60; ++i)
    {
        const double t = 0.5 * (t_in + t_out);
        (head_field(ray_centre + dir * t) > 0.0 ? t_out : t_in) = t;
    }
    return ray_centre + dir * (0.5 * (t_in + t_out));
}

// ---------------------------------------------------------------------------------------------
// Mesh construction
// ---------------------------------------------------------------------------------------------

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b)
{
    if (a > b)
        std::swap(a, b);
    return (std::uint64_t{a} << 32) | b;
}

//! Icosahedron in the standard orientation (symmetric under x -> -x), midpoint-subdivided and
//! projected to the unit sphere after every level.
TriangleMesh make_icosphere(int levels)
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
    for (dvec3& p : m.positions)
        p = glm::normalize(p);
    for (int level = 0; level < levels; ++level)
    {
        std::unordered_map<std::uint64_t, std::uint32_t> midpoints;
        auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
            const auto [it, inserted] = midpoints.try_emplace(
                edge_key(a, b), static_cast<std::uint32_t>(m.positions.size()));
            if (inserted)
                m.positions.push_back(glm::normalize(m.positions[a] + m.positions[b]));
            return it->second;
        };
        std::vector<Triangle> next;
        next.reserve(m.triangles.size() * 4);
        for (const Triangle& t : m.triangles)
        {
            const std::uint32_t ab = midpoint(t[0], t[1]);
            const std::uint32_t bc = midpoint(t[1], t[2]);
            const std::uint32_t ca = midpoint(t[2], t[0]);
            next.push_back({t[0], ab, ca});
            next.push_back({t[1], bc, ab});
            next.push_back({t[2], ca, bc});
            next.push_back({ab, bc, ca});
        }
        m.triangles = std::move(next);
    }
    return m;
}

//! For each vertex, its mirror image under x -> -x, found by position (the icosphere is
//! symmetric up to rounding).
std::vector<std::uint32_t> mirror_map(const std::vector<dvec3>& points, double tolerance)
{
    const double cell = tolerance * 4.0;
    auto key = [&](const dvec3& p) {
        return std::array<long long, 3>{std::llround(p.x / cell), std::llround(p.y / cell),
                                        std::llround(p.z / cell)};
    };
    std::map<std::array<long long, 3>, std::vector<std::uint32_t>> grid;
    for (std::uint32_t i = 0; i < points.size(); ++i)
        grid[key(points[i])].push_back(i);
    std::vector<std::uint32_t> result(points.size());
    for (std::uint32_t i = 0; i < points.size(); ++i)
    {
        const dvec3 q = mirror(points[i]);
        const auto k = key(q);
        double best = std::numeric_limits<double>::infinity();
        std::uint32_t best_index = 0;
        for (long long dx = -1; dx <= 1; ++dx)
            for (long long dy = -1; dy <= 1; ++dy)
                for (long long dz = -1; dz <= 1; ++dz)
                {
                    const auto it = grid.find({k[0] + dx, k[1] + dy, k[2] + dz});
                    if (it == grid.end())
                        continue;
                    for (const std::uint32_t j : it->second)
                    {
                        const double dist = glm::length(points[j] - q);
                        if (dist < best)
                        {
                            best = dist;
                            best_index = j;
                        }
                    }
                }
        if (!(best <= tolerance))
            throw std::runtime_error("icosphere is not mirror symmetric");
        result[i] = best_index;
    }
    return result;
}

//! Makes positions exactly mirror symmetric: each pair gets the average of the two (one mirrored).
void symmetrize(std::vector<dvec3>& p, const std::vector<std::uint32_t>& mirror_of)
{
    for (std::uint32_t i = 0; i < p.size(); ++i)
    {
        const std::uint32_t j = mirror_of[i];
        if (j == i)
        {
            p[i].x = 0.0;
        }
        else if (i < j)
        {
            const dvec3 a = 0.5 * (p[i] + mirror(p[j]));
            p[i] = a;
            p[j] = mirror(a);
        }
    }
}

//! Tangential relaxation: each vertex moves towards the area-weighted centroid of its one-ring
//! triangles, within the tangent plane, and is projected back onto the surface. Evens out the
//! triangle sizes that the ray mapping stretched (neck sides, under the chin).
void relax(TriangleMesh& m, const std::vector<std::uint32_t>& mirror_of, int iterations,
           double step)
{
    const std::size_t n = m.positions.size();
    for (int it = 0; it < iterations; ++it)
    {
        std::vector<dvec3> sum(n, dvec3{0.0});
        std::vector<double> weight(n, 0.0);
        for (const Triangle& t : m.triangles)
        {
            const dvec3& a = m.positions[t[0]];
            const dvec3& b = m.positions[t[1]];
            const dvec3& c = m.positions[t[2]];
            const double area = 0.5 * glm::length(glm::cross(b - a, c - a));
            const dvec3 centroid = (a + b + c) / 3.0;
            for (const std::uint32_t v : t)
            {
                sum[v] += centroid * area;
                weight[v] += area;
            }
        }
        std::vector<dvec3> next(n);
        for (std::size_t v = 0; v < n; ++v)
        {
            const dvec3 p = m.positions[v];
            dvec3 g = field_gradient(p);
            const double gl = glm::length(g);
            if (weight[v] <= 0.0 || gl <= 0.0)
            {
                next[v] = p;
                continue;
            }
            g /= gl;
            dvec3 delta = sum[v] / weight[v] - p;
            delta -= g * glm::dot(delta, g);
            next[v] = project_to_surface(p + delta * step);
        }
        m.positions = std::move(next);
        symmetrize(m.positions, mirror_of);
    }
}

// ---------------------------------------------------------------------------------------------
// Scalp
// ---------------------------------------------------------------------------------------------

double smoothstep(double e0, double e1, double x)
{
    const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

// Hairline height (cm) as a function of the azimuth about the vertical axis (0 = front,
// 180 = back, degrees): forehead, a slight temple recess, down in front of the ear (sideburn),
// around behind the ear and down to the nape.
const double hairline_front = 7.0;

double hairline_height(double azimuth_deg)
{
    const double a = azimuth_deg;
    double h = hairline_front + 0.5 * smoothstep(15.0, 45.0, a);   // temple recess
    h -= (hairline_front + 0.5 - 0.3) * smoothstep(48.0, 66.0, a); // down to sideburn
    h -= 1.5 * smoothstep(76.0, 108.0, a);                         // behind the ear
    h -= 2.6 * smoothstep(108.0, 160.0, a);                        // down to the nape
    return h;
}

//! Positive on the scalp, zero on its boundary, roughly in centimetres.
double scalp_field(const dvec3& p)
{
    const double azimuth = std::atan2(std::abs(p.x), p.z - ray_centre.z) * 180.0 / M_PI;
    // Ears and the skin right around them stay bare.
    return std::min(p.y - hairline_height(azimuth), 2.0 * (ear_field(p) - 0.45));
}

//! Moves the vertex nearest to the hairline on every edge that crosses it onto the hairline, so
//! that the scalp boundary (which follows mesh edges) is a smooth curve instead of a zigzag.
void snap_to_hairline(TriangleMesh& m, const std::vector<std::uint32_t>& mirror_of)
{
    const std::size_t n = m.positions.size();
    std::vector<double> g(n);
    for (std::size_t v = 0; v < n; ++v)
        g[v] = scalp_field(m.positions[v]);
    std::vector<std::uint8_t> snap(n, 0);
    std::vector<double> edge_limit(n, std::numeric_limits<double>::infinity());
    for (const Triangle& t : m.triangles)
        for (int e = 0; e < 3; ++e)
        {
            const std::uint32_t a = t[e], b = t[(e + 1) % 3];
            const double len = glm::length(m.positions[a] - m.positions[b]);
            edge_limit[a] = std::min(edge_limit[a], len);
            edge_limit[b] = std::min(edge_limit[b], len);
            if ((g[a] > 0.0) != (g[b] > 0.0))
                snap[std::abs(g[a]) < std::abs(g[b]) ? a : b] = 1;
        }
    for (std::size_t v = 0; v < n; ++v)
    {
        if (!snap[v])
            continue;
        dvec3 p = m.positions[v];
        const dvec3 start = p;
        for (int i = 0; i < 4; ++i)
        {
            const double h = 1e-5;
            const double f = scalp_field(p);
            dvec3 grad{
                (scalp_field(p + dvec3{h, 0, 0}) - scalp_field(p - dvec3{h, 0, 0})) / (2 * h),
                (scalp_field(p + dvec3{0, h, 0}) - scalp_field(p - dvec3{0, h, 0})) / (2 * h),
                (scalp_field(p + dvec3{0, 0, h}) - scalp_field(p - dvec3{0, 0, h})) / (2 * h)};
            const dvec3 normal = glm::normalize(field_gradient(p));
            grad -= normal * glm::dot(grad, normal);
            const double g2 = glm::dot(grad, grad);
            if (g2 < 1e-12)
                break;
            p = project_to_surface(p - grad * (f / g2));
        }
        // Short moves only, so that no triangle can flip (the checks below would catch it).
        if (glm::length(p - start) < 0.4 * edge_limit[v])
            m.positions[v] = p;
    }
    symmetrize(m.positions, mirror_of);
}

std::vector<std::vector<std::uint32_t>> triangle_neighbours(const TriangleMesh& m)
{
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> by_edge;
    for (std::uint32_t t = 0; t < m.triangles.size(); ++t)
        for (int e = 0; e < 3; ++e)
            by_edge[edge_key(m.triangles[t][e], m.triangles[t][(e + 1) % 3])].push_back(t);
    std::vector<std::vector<std::uint32_t>> result(m.triangles.size());
    for (const auto& [key, tris] : by_edge)
        for (const std::uint32_t a : tris)
            for (const std::uint32_t b : tris)
                if (a != b)
                    result[a].push_back(b);
    return result;
}

//! For each triangle, the triangle made of its vertices' mirror images.
std::vector<std::uint32_t> mirror_triangles(const TriangleMesh& m,
                                            const std::vector<std::uint32_t>& mirror_of)
{
    auto key = [](std::array<std::uint32_t, 3> v) {
        std::sort(v.begin(), v.end());
        return v;
    };
    std::map<std::array<std::uint32_t, 3>, std::uint32_t> index;
    for (std::uint32_t t = 0; t < m.triangles.size(); ++t)
        index[key(m.triangles[t])] = t;
    std::vector<std::uint32_t> result(m.triangles.size());
    for (std::uint32_t t = 0; t < m.triangles.size(); ++t)
    {
        const Triangle& tri = m.triangles[t];
        const auto it = index.find(key({mirror_of[tri[0]], mirror_of[tri[1]], mirror_of[tri[2]]}));
        if (it == index.end())
            throw std::runtime_error("mesh connectivity is not mirror symmetric");
        result[t] = it->second;
    }
    return result;
}

std::vector<std::uint8_t> classify_scalp(const TriangleMesh& m,
                                         const std::vector<std::uint32_t>& mirror_tri)
{
    const std::size_t n = m.triangles.size();
    std::vector<std::uint8_t> scalp(n, 0);
    for (std::size_t t = 0; t < n; ++t)
    {
        scalp[t] = scalp_field(hair::triangle_centroid(m, t)) > 0.0 ? 1 : 0;
    }
    // Snapping made the boundary smooth; only lone triangles on the wrong side are fixed here.
    const auto neighbours = triangle_neighbours(m);
    for (int pass = 0; pass < 1; ++pass)
    {
        std::vector<std::uint8_t> next = scalp;
        for (std::size_t t = 0; t < n; ++t)
        {
            int count = 0;
            for (const std::uint32_t u : neighbours[t])
                count += scalp[u];
            if (count == 3)
                next[t] = 1;
            else if (count == 0)
                next[t] = 0;
        }
        scalp = std::move(next);
    }
    // The classification uses |x| and should already be symmetric; make sure of it bit for bit.
    std::vector<std::uint8_t> result(n);
    for (std::size_t t = 0; t < n; ++t)
        result[t] = static_cast<std::uint8_t>(scalp[t] | scalp[mirror_tri[t]]);
    return result;
}

// ---------------------------------------------------------------------------------------------
// Verification
// ---------------------------------------------------------------------------------------------

struct CheckResult
{
    bool ok{true};
    void require(bool condition, const char* what)
    {
        std::printf("  %-58s %s\n", what, condition ? "ok" : "FAILED");
        ok = ok && condition;
    }
};

bool verify(const TriangleMesh& m, const std::vector<std::uint32_t>& scalp,
            const std::vector<std::uint32_t>& mirror_tri)
{
    CheckResult check;
    const std::size_t nv = m.vertex_count();
    const std::size_t nt = m.triangle_count();
    std::printf("vertices %zu, triangles %zu\n", nv, nt);
    check.require(nt >= 20000 && nt <= 60000, "triangle count in [20000, 60000]");

    // Closed, oriented manifold: every directed edge once, and its reverse exactly once.
    std::unordered_map<std::uint64_t, int> directed;
    bool indices_ok = true;
    for (const Triangle& t : m.triangles)
        for (int e = 0; e < 3; ++e)
        {
            const std::uint32_t a = t[e], b = t[(e + 1) % 3];
            indices_ok = indices_ok && a < nv && b < nv && a != b;
            ++directed[(std::uint64_t{a} << 32) | b];
        }
    check.require(indices_ok, "indices valid, no repeated vertex in a triangle");
    bool edges_ok = true;
    for (const auto& [key, count] : directed)
    {
        const std::uint64_t reverse = (key << 32) | (key >> 32);
        const auto it = directed.find(reverse);
        edges_ok = edges_ok && count == 1 && it != directed.end() && it->second == 1;
    }
    const std::size_t edges = directed.size() / 2;
    check.require(edges_ok, "every edge in exactly two triangles, opposite directions");
    // Vertex manifoldness: the triangles around each vertex form one closed fan.
    {
        std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> fan(nv);
        for (const Triangle& t : m.triangles)
            for (int e = 0; e < 3; ++e)
                fan[t[e]].emplace_back(t[(e + 1) % 3], t[(e + 2) % 3]);
        bool fans_ok = true;
        for (std::size_t v = 0; v < nv && fans_ok; ++v)
        {
            const auto& f = fan[v];
            if (f.size() < 3)
            {
                fans_ok = false;
                break;
            }
            std::unordered_map<std::uint32_t, std::uint32_t> next;
            for (const auto& [a, b] : f)
                next[a] = b;
            std::uint32_t cur = f[0].first;
            std::size_t steps = 0;
            do
            {
                const auto it = next.find(cur);
                if (it == next.end())
                    break;
                cur = it->second;
                ++steps;
            } while (cur != f[0].first && steps <= f.size());
            fans_ok = cur == f[0].first && steps == f.size();
        }
        check.require(fans_ok, "every vertex has a single closed fan");
    }
    const long long euler =
        static_cast<long long>(nv) - static_cast<long long>(edges) + static_cast<long long>(nt);
    std::printf("  Euler characteristic V - E + F = %lld\n", euler);
    check.require(euler == 2, "genus 0 (sphere topology)");

    // Orientation.
    double volume = 0.0;
    for (const Triangle& t : m.triangles)
        volume +=
            glm::dot(m.positions[t[0]], glm::cross(m.positions[t[1]], m.positions[t[2]])) / 6.0;
    std::printf("  enclosed volume %.1f cm^3\n", volume);
    check.require(volume > 0.0, "signed volume > 0 (outward orientation)");
    {
        const auto neighbours = triangle_neighbours(m);
        std::size_t folds = 0;
        double min_dot = 1.0;
        std::size_t inward = 0;
        for (std::size_t t = 0; t < nt; ++t)
        {
            const dvec3 n = hair::triangle_normal(m, t);
            for (const std::uint32_t u : neighbours[t])
            {
                const double d = glm::dot(n, hair::triangle_normal(m, u));
                min_dot = std::min(min_dot, d);
                if (d <= 0.0)
                    ++folds;
            }
            if (glm::dot(n, field_gradient(hair::triangle_centroid(m, t))) <= 0.0)
                ++inward;
        }
        std::printf("  smallest cosine between neighbouring triangle normals %.3f\n", min_dot);
        check.require(folds == 0, "no folds (neighbouring normals within 90 degrees)");
        check.require(inward == 0, "every triangle normal agrees with the field gradient");
    }

    // Triangle quality.
    {
        double min_area = std::numeric_limits<double>::infinity();
        double max_area = 0.0;
        double worst_aspect = 0.0;
        double total_area = 0.0;
        for (std::size_t t = 0; t < nt; ++t)
        {
            const dvec3& a = m.positions[m.triangles[t][0]];
            const dvec3& b = m.positions[m.triangles[t][1]];
            const dvec3& c = m.positions[m.triangles[t][2]];
            const double la = glm::length(b - c), lb = glm::length(c - a), lc = glm::length(a - b);
            const double area = hair::triangle_area(m, t);
            total_area += area;
            min_area = std::min(min_area, area);
            max_area = std::max(max_area, area);
            // Longest edge over twice sqrt(3) times the inradius: 1 for an equilateral triangle.
            const double aspect =
                std::max({la, lb, lc}) * (la + lb + lc) / (4.0 * std::sqrt(3.0) * area);
            worst_aspect = std::max(worst_aspect, aspect);
        }
        std::printf("  surface area %.1f cm^2; triangle area min %.5f, max %.5f cm^2\n", total_area,
                    min_area, max_area);
        std::printf("  worst aspect ratio %.2f (1 = equilateral)\n", worst_aspect);
        check.require(min_area > 1e-4, "no degenerate triangles (area > 1e-4 cm^2)");
        check.require(worst_aspect < 6.0, "worst aspect ratio < 6");
    }

    // Self-intersections (exact predicates).
    {
        using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
        using Surface = CGAL::Surface_mesh<Kernel::Point_3>;
        Surface s;
        std::vector<Surface::Vertex_index> vi;
        vi.reserve(nv);
        for (const dvec3& p : m.positions)
            vi.push_back(s.add_vertex(Kernel::Point_3(p.x, p.y, p.z)));
        for (const Triangle& t : m.triangles)
            s.add_face(vi[t[0]], vi[t[1]], vi[t[2]]);
        check.require(s.number_of_faces() == nt, "CGAL accepts the mesh as a surface mesh");
        check.require(!CGAL::Polygon_mesh_processing::does_self_intersect(s),
                      "no self-intersections");
    }

    // Size.
    dvec3 lo{std::numeric_limits<double>::infinity()};
    dvec3 hi{-std::numeric_limits<double>::infinity()};
    for (const dvec3& p : m.positions)
    {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    std::printf("  bounding box x [%.2f, %.2f], y [%.2f, %.2f], z [%.2f, %.2f] cm\n", lo.x, hi.x,
                lo.y, hi.y, lo.z, hi.z);

    // Scalp.
    {
        double area = 0.0;
        for (const std::uint32_t t : scalp)
            area += hair::triangle_area(m, t);
        std::printf("  scalp: %zu triangles, %.1f cm^2\n", scalp.size(), area);
        check.require(area > 300.0 && area < 600.0, "scalp area in [300, 600] cm^2");
        std::vector<std::uint8_t> flag(nt, 0);
        for (const std::uint32_t t : scalp)
            flag[t] = 1;
        bool symmetric = true;
        for (std::size_t t = 0; t < nt; ++t)
            symmetric = symmetric && flag[t] == flag[mirror_tri[t]];
        check.require(symmetric, "scalp region mirror symmetric");
    }

    // Symmetry, measured from positions alone (no use of the construction's mirror map).
    {
        auto nearest_distance = [](const std::vector<dvec3>& points) {
            // Uniform grid with cells larger than the largest edge.
            const double cell = 1.0;
            std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
            auto key = [&](long long x, long long y, long long z) {
                return (static_cast<std::uint64_t>(x + 1000) << 40) |
                       (static_cast<std::uint64_t>(y + 1000) << 20) |
                       static_cast<std::uint64_t>(z + 1000);
            };
            for (std::uint32_t i = 0; i < points.size(); ++i)
                grid[key(std::llround(std::floor(points[i].x / cell)),
                         std::llround(std::floor(points[i].y / cell)),
                         std::llround(std::floor(points[i].z / cell)))]
                    .push_back(i);
            double worst = 0.0;
            for (const dvec3& p : points)
            {
                const dvec3 q = mirror(p);
                const long long cx = std::llround(std::floor(q.x / cell));
                const long long cy = std::llround(std::floor(q.y / cell));
                const long long cz = std::llround(std::floor(q.z / cell));
                double best = std::numeric_limits<double>::infinity();
                for (long long dx = -1; dx <= 1; ++dx)
                    for (long long dy = -1; dy <= 1; ++dy)
                        for (long long dz = -1; dz <= 1; ++dz)
                        {
                            const auto it = grid.find(key(cx + dx, cy + dy, cz + dz));
                            if (it == grid.end())
                                continue;
                            for (const std::uint32_t j : it->second)
                                best = std::min(best, glm::length(points[j] - q));
                        }
                worst = std::max(worst, best);
            }
            return worst;
        };
        const double vertex_error = nearest_distance(m.positions);
        std::vector<dvec3> centroids(nt);
        for (std::size_t t = 0; t < nt; ++t)
            centroids[t] = hair::triangle_centroid(m, t);
        const double centroid_error = nearest_distance(centroids);
        std::printf("  symmetry: max distance mirrored vertex -> nearest vertex %.3g cm, "
                    "mirrored centroid -> nearest centroid %.3g cm\n",
                    vertex_error, centroid_error);
        check.require(vertex_error < 1e-6 && centroid_error < 1e-6, "mirror symmetric about x = 0");
    }
    std::printf("%s\n", check.ok ? "all checks passed" : "SOME CHECKS FAILED");
    return check.ok;
}

// ---------------------------------------------------------------------------------------------
// Output
// ---------------------------------------------------------------------------------------------

void write_obj(const TriangleMesh& m, const std::string& path)
{
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f)
        throw std::runtime_error(path + ": cannot open for writing");
    std::fprintf(f, "# Hair Studio default mannequin head (generated by tools/make_default_head).\n"
                    "# Centimetres, Y up, face towards +Z, mirror symmetric about x = 0. CC0.\n");
    // Six decimals (0.01 micrometre) keep the file small; the coordinates were rounded to the same
    // grid before the checks, so the file is exactly what was verified.
    for (const dvec3& p : m.positions)
        std::fprintf(f, "v %.6f %.6f %.6f\n", p.x, p.y, p.z);
    for (const Triangle& t : m.triangles)
        std::fprintf(f, "f %u %u %u\n", t[0] + 1, t[1] + 1, t[2] + 1);
    const bool ok = std::fflush(f) == 0 && !std::ferror(f);
    if (std::fclose(f) != 0 || !ok)
        throw std::runtime_error(path + ": write failed");
}

void write_scalp(const std::vector<std::uint32_t>& scalp, const std::string& path)
{
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f)
        throw std::runtime_error(path + ": cannot open for writing");
    std::fprintf(f, "# Scalp triangles of mannequin_head.obj (0-based triangle indices), from "
                    "tools/make_default_head.\n");
    for (const std::uint32_t t : scalp)
        std::fprintf(f, "%u\n", t);
    const bool ok = std::fflush(f) == 0 && !std::ferror(f);
    if (std::fclose(f) != 0 || !ok)
        throw std::runtime_error(path + ": write failed");
}

// ---------------------------------------------------------------------------------------------
// Preview
// ---------------------------------------------------------------------------------------------

void write_preview(const TriangleMesh& m, const std::vector<std::uint8_t>& scalp_flag,
                   const std::string& path, bool all_views)
{
    const int size = 360;
    std::vector<preview::View> views{preview::View::Front, preview::View::Side};
    if (all_views)
        views.insert(views.end(), {preview::View::ThreeQuarter, preview::View::Top});
    preview::Image img(size * static_cast<int>(views.size()), size, {1.0, 1.0, 1.0});
    const std::vector<dvec3> normals = hair::vertex_normals(m);
    std::vector<preview::Rgb> colours(m.triangle_count());
    for (std::size_t t = 0; t < colours.size(); ++t)
        colours[t] =
            scalp_flag[t] ? preview::Rgb{0.55, 0.36, 0.22} : preview::Rgb{0.93, 0.86, 0.80};
    const double extent = 34.0;
    for (std::size_t v = 0; v < views.size(); ++v)
    {
        // Seen from above the neck does not count, so the top view centres on the cranium.
        const dvec3 centre =
            views[v] == preview::View::Top ? dvec3{0.0, 0.0, 0.5} : dvec3{0.0, -3.2, 0.5};
        preview::Canvas canvas(img, static_cast<int>(v) * size, 0, size,
                               preview::make_camera(views[v], centre, extent));
        canvas.draw_mesh(m, normals, colours);
    }
    preview::write_image(img, path);
}

double round_to_grid(double v)
{
    // std::round is symmetric about zero, so mirrored coordinates stay mirrored.
    const double r = std::round(v * 1e6) / 1e6;
    return r == 0.0 ? 0.0 : r; // no -0 in the file
}

} // namespace

int main(int argc, char** argv)
{
    try
    {
        std::string out_dir = "data";
        std::string preview;
        bool all_views = true;
        for (int i = 1; i < argc; ++i)
        {
            const std::string arg = argv[i];
            if ((arg == "--preview" || arg == "--preview-docs") && i + 1 < argc)
            {
                preview = argv[++i];
                all_views = arg == "--preview";
            }
            else if (arg == "-h" || arg == "--help")
            {
                std::printf("usage: make_default_head [OUT_DIR] [--preview FILE.png|.ppm] "
                            "[--preview-docs FILE.png]\n");
                return 0;
            }
            else
            {
                out_dir = arg;
            }
        }

        TriangleMesh sphere = make_icosphere(5);
        const std::vector<std::uint32_t> mirror_of = mirror_map(sphere.positions, 1e-9);
        symmetrize(sphere.positions, mirror_of);

        TriangleMesh head;
        head.triangles = sphere.triangles;
        head.positions.resize(sphere.positions.size());
        for (std::size_t v = 0; v < sphere.positions.size(); ++v)
            head.positions[v] = cast_ray(sphere.positions[v]);
        symmetrize(head.positions, mirror_of);
        relax(head, mirror_of, 60, 0.6);
        snap_to_hairline(head, mirror_of);

        for (dvec3& p : head.positions)
            p = {round_to_grid(p.x), round_to_grid(p.y), round_to_grid(p.z)};

        const std::vector<std::uint32_t> mirror_tri = mirror_triangles(head, mirror_of);
        const std::vector<std::uint8_t> scalp_flag = classify_scalp(head, mirror_tri);
        std::vector<std::uint32_t> scalp;
        for (std::uint32_t t = 0; t < scalp_flag.size(); ++t)
            if (scalp_flag[t])
                scalp.push_back(t);

        const bool ok = verify(head, scalp, mirror_tri);

        std::filesystem::create_directories(out_dir);
        const std::string obj_path = out_dir + "/mannequin_head.obj";
        const std::string scalp_path = out_dir + "/mannequin_head.scalp.txt";
        write_obj(head, obj_path);
        write_scalp(scalp, scalp_path);
        std::printf("wrote %s (%ju bytes) and %s (%ju bytes)\n", obj_path.c_str(),
                    static_cast<std::uintmax_t>(std::filesystem::file_size(obj_path)),
                    scalp_path.c_str(),
                    static_cast<std::uintmax_t>(std::filesystem::file_size(scalp_path)));
        if (!preview.empty())
        {
            write_preview(head, scalp_flag, preview, all_views);
            std::printf("wrote preview %s\n", preview.c_str());
        }
        return ok ? 0 : 1;
    }
    catch (const std::exception& e)
    {
        std::fprintf(stderr, "make_default_head: %s\n", e.what());
        return 2;
    }
}
