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

#include "hair/base/errors.h"
#include "hair/head/head.h"
#include "hair/base/random.h"
#include "hair/geometry/scalp_query.h"
#include "hair/style/style_editing.h"
#include "hair/generation/wisp_generator.h"
#include "hair/style/style_json.h"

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

double smoothstep(double e0, double e1, double x)
{
    const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

// Unit tangent the hair at surface point p (normal n) is combed along. Away from a point in front
// of the forehead, so that hair goes up and back from the front hairline, back over the crown
// and down at the back and sides; lower on the head gravity takes over.
glm::dvec3 comb_direction(const glm::dvec3& p, const glm::dvec3& n)
{
    const glm::dvec3 source{0.0, 4.0, 17.0};
    const glm::dvec3 away = glm::normalize(p - source);
    const double gravity = 0.8 * smoothstep(5.0, -1.0, p.y);
    glm::dvec3 d = (1.0 - gravity) * away + gravity * glm::dvec3{0.0, -1.0, 0.0};
    d -= glm::dot(d, n) * n;
    const double len = glm::length(d);
    return len > 1e-9 ? d / len : glm::normalize(glm::dvec3{0.0, -1.0, -0.3});
}

// Arc-length resampling of a finely marched path: `count` control points, the first after the
// root at `first` so that the hair leaves the scalp steeply, the rest evenly spaced.
std::vector<glm::dvec3> resample(const std::vector<glm::dvec3>& path, int count, double first)
{
    std::vector<double> s(path.size(), 0.0);
    for (std::size_t i = 1; i < path.size(); ++i)
        s[i] = s[i - 1] + glm::length(path[i] - path[i - 1]);
    const double total = s.back();
    std::vector<glm::dvec3> out{path.front()};
    std::size_t j = 1;
    for (int k = 1; k < count; ++k)
    {
        const double target = first + (total - first) * (k - 1) / (count - 2);
        while (j + 1 < path.size() && s[j] < target)
            ++j;
        const double t =
            s[j] > s[j - 1] ? std::clamp((target - s[j - 1]) / (s[j] - s[j - 1]), 0.0, 1.0) : 1.0;
        out.push_back(path[j - 1] + t * (path[j] - path[j - 1]));
    }
    return out;
}

struct Shaper
{
    const hair::Head& head;
    hair::ScalpQuery surface;
    explicit Shaper(const hair::Head& h)
        : head(h), surface(h.mesh(), h.vertex_normals(), all_triangles(h))
    {}
    static std::vector<std::uint32_t> all_triangles(const hair::Head& h)
    {
        std::vector<std::uint32_t> t(h.mesh().triangle_count());
        std::iota(t.begin(), t.end(), 0u);
        return t;
    }

    // Members are the key strand translated to their roots (plus an offset), so on a curved head
    // a member rooted ahead of the key strand would dip into the skin where the key bends round
    // the head. Lifts each control point until every translated copy (one per wisp vertex) keeps
    // `margin(k)` of clearance.
    void keep_wisp_outside(std::vector<glm::dvec3>& p, const std::vector<glm::dvec3>& deltas,
                           double base, double per_point) const
    {
        for (int pass = 0; pass < 3; ++pass)
            for (std::size_t k = 1; k < p.size(); ++k)
            {
                const double margin = base + per_point * static_cast<double>(k);
                double worst = margin;
                for (const glm::dvec3& d : deltas)
                {
                    const hair::SurfacePoint q = surface.closest(p[k] + d);
                    worst = std::min(worst, glm::dot(p[k] + d - q.position, q.normal));
                }
                if (worst < margin)
                    p[k] += (margin - worst) * surface.closest(p[k]).normal;
            }
    }

    // Smooth medium length: combed back from the forehead, down the back and the sides, resting
    // on the head above the ears and hanging straight below, ending at about jaw level. Hair
    // from farther away lies a little further out, so that it covers the roots it passes over.
    std::vector<glm::dvec3> smooth(const glm::dvec3& root, const glm::dvec3& n) const
    {
        const double step = 0.2, max_length = 27.0, end_y = -6.8;
        std::vector<glm::dvec3> path{root};
        glm::dvec3 p = root, dir = n;
        double s = 0.0;
        while (s < max_length && p.y > end_y)
        {
            const hair::SurfacePoint q = surface.closest(p);
            const bool resting = q.position.y > -0.5 && q.normal.y > -0.35;
            glm::dvec3 want = comb_direction(p, q.normal);
            if (!resting)
                want = glm::normalize(glm::dvec3{0.0, -1.0, 0.0} + 0.25 * want);
            dir = glm::normalize(dir + 0.3 * (want - dir));
            p += step * dir;
            s += step;
            const double clearance = 0.25 + 0.02 * s;
            const hair::SurfacePoint r = surface.closest(p);
            const double dist = glm::dot(p - r.position, r.normal);
            // Gravity holds the hair on the head where it rests, so it is pulled in as well.
            if (dist < clearance || (resting && dist > clearance))
                p = r.position + clearance * r.normal;
            path.push_back(p);
        }
        const int count = std::clamp(static_cast<int>(std::lround(s / 2.0)) + 2, 9, 17);
        return resample(path, count, 0.5);
    }

    // Curly short (figure 9, left): tight ringlets, made by the curl operator (issue 13) about a
    // straight key strand whose axis leans 50 degrees from the normal along the combing
    // direction, so curls lie close to the head and overlap their neighbours. The curl is a
    // helix of radius 0.42 cm and 0.8 cm pitch; a member's own length is its drawn length
    // (about 0.95 of the key strand's), so the key strand is as long as 3.5 turns of that helix
    // (3.5 * 2.76 cm) and the curls reach 3.5 pitches (2.8 cm) along it.
    static constexpr double curl_radius = 0.42, curl_pitch = 0.8, curl_turns = 3.5;
    std::vector<glm::dvec3> curly(const glm::dvec3& root, const glm::dvec3& n) const
    {
        const double lean = 0.87;
        const glm::dvec3 flow = comb_direction(root, n);
        const glm::dvec3 axis = glm::normalize(std::cos(lean) * n + std::sin(lean) * flow);
        const double turn = std::hypot(2.0 * M_PI * curl_radius, curl_pitch);
        const double length = curl_turns * turn / 0.95;
        // 17 control points, 0.64 cm apart: the curl grows in over the first segment, as offsets
        // do.
        const int count = 17;
        std::vector<glm::dvec3> p{root};
        for (int k = 1; k < count; ++k)
            p.push_back(
                push_out(surface, root + (length * k / (count - 1)) * axis, 0.25 + curl_radius));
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
    // Centripetal: the control points are unevenly spaced near the root (and close on a helix),
    // where uniform Catmull-Rom overshoots.
    p.parameterization = hair::Parameterization::Centripetal;
    if (curly)
    {
        p.length_sd = 0.03;
        p.max_offset = 0.08;
        p.offset_growth = 0.01;
        // Ringlets: every member of a wisp curls in step (the wisp's phase is its own).
        p.shape.curl.enabled = true;
        p.shape.curl.radius = Shaper::curl_radius;
        p.shape.curl.pitch = Shaper::curl_pitch;
        p.shape.curl.phase = hair::ShapePhase::Shared;
    }
    else
    {
        p.length_sd = 0.015;
        p.max_offset = 0.2;
        p.offset_growth = 0.01;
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
        auto points = curly ? shaper.curly(root, n) : shaper.smooth(root, n);
        std::vector<glm::dvec3> deltas;
        for (const std::uint32_t t : triangles)
            for (const std::uint32_t vi : head.mesh().triangles[t])
                deltas.push_back(head.mesh().positions[vi] - root);
        // The shaper works in head units, the parameters are cm (the same on this cm head).
        // Curls swing their radius about the key strand.
        const double swing = curly ? Shaper::curl_radius : 0.0;
        shaper.keep_wisp_outside(points, deltas,
                                 hair::to_head_units(0.12 + p.max_offset + swing, head.units()),
                                 hair::to_head_units(p.offset_growth, head.units()));
        w.control_points.clear();
        for (const glm::dvec3& q : points)
            w.control_points.push_back({q, {1.0, 0.0, 0.0, 0.0}});
        w.control_points[0].position = root;
        // Natural colour: a warm brown (smooth) or near-black (curly), varied a little per wisp
        // (more would show the wisps as patches).
        const double shade = rng.uniform(0.92, 1.08);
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
        write_style(head, head_path, data / "styles" / "smooth_medium.json", "smooth_medium", false,
                    1.5);
        write_style(head, head_path, data / "styles" / "curly_short.json", "curly_short", true,
                    1.2);
    }
    catch (const std::exception& e)
    {
        std::fprintf(stderr, "make_demo_styles: %s\n", e.what());
        return 1;
    }
    return 0;
}
