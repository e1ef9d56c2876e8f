#include "hair/head/symmetry_plane.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include <Eigen/Dense>
#include <glm/geometric.hpp>

#include "hair/geometry/rotation_minimizing_frames.h"
#include "hair/geometry/scalp_query.h"

namespace hair {

namespace {
struct Pair
{
    glm::dvec3 p, q, nq;
};

glm::dvec3 reflect(const glm::dvec3& n, double d, const glm::dvec3& p)
{
    return p - 2.0 * (glm::dot(n, p) - d) * n;
}
} // namespace

SymmetryFit fit_symmetry_plane(const Head& head, int iterations, std::size_t max_samples)
{
    const TriangleMesh& mesh = head.mesh();
    std::vector<std::uint32_t> all(mesh.triangle_count());
    std::iota(all.begin(), all.end(), 0u);
    const ScalpQuery surface(mesh, head.vertex_normals(), all);
    const std::size_t stride =
        std::max<std::size_t>(1, mesh.vertex_count() / std::max<std::size_t>(1, max_samples));

    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
    for (const glm::dvec3& p : mesh.positions)
    {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    const double scale = glm::length(hi - lo);

    glm::dvec3 n = glm::normalize(head.symmetry_plane().normal);
    double d = glm::dot(n, head.symmetry_plane().point);
    SymmetryFit fit;
    std::vector<Pair> pairs;
    std::vector<double> dist;
    for (int it = 0; it < iterations; ++it)
    {
        pairs.clear();
        dist.clear();
        for (std::size_t v = 0; v < mesh.vertex_count(); v += stride)
        {
            const glm::dvec3& p = mesh.positions[v];
            const glm::dvec3 m = reflect(n, d, p);
            const SurfacePoint s = surface.closest(m);
            pairs.push_back({p, s.position, s.normal});
            dist.push_back(glm::length(m - s.position));
        }
        std::vector<double> sorted = dist;
        const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
        std::nth_element(sorted.begin(), mid, sorted.end());
        const double cutoff = 3.0 * *mid;
        std::vector<Pair> kept;
        double sq = 0.0;
        for (std::size_t i = 0; i < pairs.size(); ++i)
            if (dist[i] <= cutoff || cutoff == 0.0)
            {
                kept.push_back(pairs[i]);
                sq += dist[i] * dist[i];
            }
        fit.samples = kept.size();
        fit.rms_residual = kept.empty() ? 0.0 : std::sqrt(sq / static_cast<double>(kept.size()));
        // Already symmetric to rounding (the default head is, exactly): keep the plane as it is
        // rather than nudge it by round-off.
        if (kept.size() < 3 || fit.rms_residual <= 1e-9 * scale)
            break;

        // Gauss-Newton on (a, b, delta): n' = normalize(n + a u + b v), d' = d + delta, with the
        // correspondences fixed. Derivatives of the mirror M(p) = p - 2 (n.p - d) n at 0:
        // dM/da = -2 ((u.p) n + s u), dM/db = -2 ((v.p) n + s v), dM/d delta = 2 n.
        for (int step = 0; step < 3; ++step)
        {
            const glm::dvec3 u = any_perpendicular(n);
            const glm::dvec3 v = glm::cross(n, u);
            Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
            Eigen::Vector3d jtr = Eigen::Vector3d::Zero();
            for (const Pair& k : kept)
            {
                const double s = glm::dot(n, k.p) - d;
                const double r = glm::dot(k.nq, reflect(n, d, k.p) - k.q);
                const Eigen::Vector3d j(glm::dot(k.nq, -2.0 * (glm::dot(u, k.p) * n + s * u)),
                                        glm::dot(k.nq, -2.0 * (glm::dot(v, k.p) * n + s * v)),
                                        glm::dot(k.nq, 2.0 * n));
                jtj += j * j.transpose();
                jtr += j * r;
            }
            const Eigen::Vector3d delta = jtj.ldlt().solve(-jtr);
            if (!delta.allFinite())
                break;
            n = glm::normalize(n + delta.x() * u + delta.y() * v);
            d += delta.z();
        }
    }
    if (n == glm::normalize(head.symmetry_plane().normal) &&
        d == glm::dot(n, head.symmetry_plane().point))
    {
        fit.plane = head.symmetry_plane();
        return fit;
    }
    // Report the plane through the point nearest the starting plane's point.
    const glm::dvec3 start = head.symmetry_plane().point;
    fit.plane = Plane{start - (glm::dot(n, start) - d) * n, n};
    return fit;
}

} // namespace hair
