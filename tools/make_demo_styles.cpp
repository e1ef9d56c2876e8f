// Writes the two demo styles of data/styles/, modelled on figure 9 of the paper: a smooth
// medium-length style and a curly short one, each covering the whole scalp of the default head
// with wisps. Run by scripts/make_data.sh after make_default_head:
//
//   make_demo_styles DATA_DIR
//
// Everything goes through libhair's public API (head loading, the editing operations' document
// and the style writer), so the files are exactly what a designer could have made.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "libhair/errors.h"
#include "libhair/head.h"
#include "libhair/random.h"
#include "libhair/scalp_query.h"
#include "libhair/style_editing.h"
#include "libhair/wisp_generator.h"

namespace fs = std::filesystem;

namespace {

// Area-weighted k-means of scalp triangle centroids, seeded by farthest-point sampling from
// the crown: compact, evenly sized wisps. Returns the triangles of each cluster, the one
// nearest the cluster centre first (it roots the key strand).
std::vector<std::vector<std::uint32_t>> cluster_scalp(const hair::Head& head, std::size_t k)
{
    const auto& scalp = head.scalp_triangles();
    std::vector<glm::dvec3> c(scalp.size());
    std::vector<double> a(scalp.size());
    for (std::size_t i = 0; i < scalp.size(); ++i)
    {
        c[i] = hair::triangle_centroid(head.mesh(), scalp[i]);
        a[i] = head.triangle_areas()[scalp[i]];
    }
    std::vector<glm::dvec3> centres;
    std::size_t crown = 0;
    for (std::size_t i = 1; i < c.size(); ++i)
        if (c[i].y > c[crown].y)
            crown = i;
    centres.push_back(c[crown]);
    std::vector<double> d2(c.size(), 1e300);
    while (centres.size() < k)
    {
        std::size_t far = 0;
        for (std::size_t i = 0; i < c.size(); ++i)
        {
            const glm::dvec3 d = c[i] - centres.back();
            d2[i] = std::min(d2[i], glm::dot(d, d));
            if (d2[i] > d2[far])
                far = i;
        }
        centres.push_back(c[far]);
    }
    std::vector<std::size_t> label(c.size(), 0);
    for (int iter = 0; iter < 25; ++iter)
    {
        for (std::size_t i = 0; i < c.size(); ++i)
        {
            double best = 1e300;
            for (std::size_t j = 0; j < centres.size(); ++j)
            {
                const glm::dvec3 d = c[i] - centres[j];
                const double dd = glm::dot(d, d);
                if (dd < best)
                {
                    best = dd;
                    label[i] = j;
                }
            }
        }
        std::vector<glm::dvec3> sum(centres.size(), glm::dvec3(0.0));
        std::vector<double> w(centres.size(), 0.0);
        for (std::size_t i = 0; i < c.size(); ++i)
        {
            sum[label[i]] += a[i] * c[i];
            w[label[i]] += a[i];
        }
        for (std::size_t j = 0; j < centres.size(); ++j)
            if (w[j] > 0.0)
                centres[j] = sum[j] / w[j];
    }
    std::vector<std::vector<std::uint32_t>> clusters(centres.size());
    for (std::size_t j = 0; j < centres.size(); ++j)
    {
        std::vector<std::size_t> members;
        for (std::size_t i = 0; i < c.size(); ++i)
            if (label[i] == j)
                members.push_back(i);
        std::sort(members.begin(), members.end(), [&](std::size_t x, std::size_t y) {
            const double dx = glm::dot(c[x] - centres[j], c[x] - centres[j]);
            const double dy = glm::dot(c[y] - centres[j], c[y] - centres[j]);
            return dx != dy ? dx < dy : x < y;
        });
        for (std::size_t i : members)
            clusters[j].push_back(scalp[i]);
    }
    std::erase_if(clusters, [](const auto& cl) { return cl.empty(); });
    // Order wisps front to back, then left to right, so that ids read naturally.
    std::sort(clusters.begin(), clusters.end(), [&](const auto& x, const auto& y) {
        const glm::dvec3 cx = hair::triangle_centroid(head.mesh(), x[0]);
        const glm::dvec3 cy = hair::triangle_centroid(head.mesh(), y[0]);
        return cx.z != cy.z ? cx.z > cy.z : cx.x < cy.x;
    });
    return clusters;
}

// Keeps a point at least `clearance` outside the head surface.
glm::dvec3 push_out(const hair::ScalpQuery& surface, const glm::dvec3& p, double clearance)
{
    const hair::SurfacePoint q = surface.closest(p);
    const double side = glm::dot(p - q.position, q.normal);
    return side < clearance ? q.position + clearance * q.normal : p;
}

struct Shaper
{
    const hair::Head& head;
    hair::ScalpQuery surface;
    explicit Shaper(const hair::Head& h)
        : head(h), surface(h.mesh(), h.vertex_normals(), all_triangles(h))
    {
    }
    static std::vector<std::uint32_t> all_triangles(const hair::Head& h)
    {
        std::vector<std::uint32_t> t(h.mesh().triangle_count());
        std::iota(t.begin(), t.end(), 0u);
        return t;
    }

    // Smooth medium length: out of the scalp, then combed back from the forehead, down at the
    // sides and the back, lying close to the head; about 20 cm long.
    std::vector<glm::dvec3> smooth(const glm::dvec3& root, const glm::dvec3& n) const
    {
        std::vector<glm::dvec3> p{root};
        glm::dvec3 dir = n;
        const double side = root.x >= 0.0 ? 1.0 : -1.0;
        const glm::dvec3 comb = glm::normalize(glm::dvec3(0.35 * side, -1.0, root.z > 2.0 ? -0.9 : -0.25));
        const int count = 9;
        const double step = 2.4;
        for (int k = 1; k < count; ++k)
        {
            const double w = std::min(1.0, 0.45 * k);
            dir = glm::normalize((1.0 - w) * dir + w * comb);
            glm::dvec3 next = p.back() + (k == 1 ? 0.6 : step) * dir;
            next = push_out(surface, next, 0.35 + 0.12 * k);
            p.push_back(next);
        }
        return p;
    }

    // Curly short: a helix of radius 0.55 cm and 1.1 cm pitch around an axis that leaves along
    // the normal and droops, about 5 cm of axis.
    std::vector<glm::dvec3> curly(const glm::dvec3& root, const glm::dvec3& n, double phase) const
    {
        const glm::dvec3 axis = glm::normalize(n + glm::dvec3(0.0, -0.45, -0.15));
        const glm::dvec3 u = hair::any_perpendicular(axis);
        const glm::dvec3 v = glm::cross(axis, u);
        std::vector<glm::dvec3> p{root};
        const int count = 13;
        for (int k = 1; k < count; ++k)
        {
            const double angle = phase + 0.5 * M_PI * k;
            const double along = 0.3 + 0.275 * k;
            const double r = 0.55 * std::min(1.0, k / 2.0);
            glm::dvec3 q = root + along * axis + r * (std::cos(angle) * u + std::sin(angle) * v);
            p.push_back(push_out(surface, q, 0.3));
        }
        return p;
    }
};

void write_style(const hair::Head& head, const fs::path& head_path, const fs::path& out,
                 const std::string& name, bool curly, double wisp_area_cm2)
{
    hair::StyleDocument doc = hair::edit::new_document(head, name);
    doc.head.path = fs::relative(head_path, out.parent_path()).generic_string();
    doc.seed = curly ? 2 : 1;
    hair::DistributionParams& p = doc.defaults.params;
    p.density = 160.0;
    p.samples_per_segment = 4;
    if (curly)
    {
        p.length_sd = 0.03;
        p.max_offset = 0.12;
        p.offset_growth = 0.02;
        p.parameterization = hair::Parameterization::Centripetal;
    }
    else
    {
        p.length_sd = 0.015;
        p.max_offset = 0.3;
        p.offset_growth = 0.03;
        p.parameterization = hair::Parameterization::Uniform;
    }
    const Shaper shaper(head);
    const auto clusters = cluster_scalp(
        head, static_cast<std::size_t>(std::round(head.scalp_area_cm2() / wisp_area_cm2)));
    hair::Random rng(doc.seed);
    for (const auto& triangles : clusters)
    {
        const std::uint32_t id = hair::edit::create_wisp(doc, head, triangles);
        hair::Wisp& w = *doc.find_wisp(id);
        const glm::dvec3 root = w.control_points[0].position;
        const glm::dvec3 n = head.closest_scalp_point(root).normal;
        const auto points = curly ? shaper.curly(root, n, rng.uniform(0.0, 2.0 * M_PI))
                                  : shaper.smooth(root, n);
        w.control_points.clear();
        for (const glm::dvec3& q : points)
            w.control_points.push_back({q, {1.0, 0.0, 0.0, 0.0}});
        w.control_points[0].position = root;
        // Natural colour: a warm brown (smooth) or near-black (curly), varied per wisp.
        const double shade = rng.uniform(0.85, 1.15);
        const std::array<double, 3> base = curly ? std::array<double, 3>{0.10, 0.07, 0.05}
                                                 : std::array<double, 3>{0.42, 0.26, 0.13};
        for (int c = 0; c < 3; ++c)
            w.colour[c] = static_cast<float>(std::min(1.0, base[c] * shade));
    }
    hair::save_style(doc, out.string());
    hair::HairStrands strands;
    hair::generate_style(doc, head, strands);
    std::printf("%s: %zu wisps, %zu strands, %zu points\n", out.string().c_str(), doc.wisps.size(),
                strands.strand_count(), strands.point_count());
}

} // namespace

int main(int argc, char** argv)
{
    const fs::path data = argc > 1 ? argv[1] : "data";
    try
    {
        const fs::path head_path = data / "mannequin_head.obj";
        const hair::Head head = hair::Head::load(head_path.string(), {"cm", 1.0});
        fs::create_directories(data / "styles");
        write_style(head, head_path, data / "styles" / "smooth_medium.json", "smooth_medium", false, 6.0);
        write_style(head, head_path, data / "styles" / "curly_short.json", "curly_short", true, 3.0);
    }
    catch (const std::exception& e)
    {
        std::fprintf(stderr, "make_demo_styles: %s\n", e.what());
        return 1;
    }
    return 0;
}
