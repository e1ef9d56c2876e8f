#include "hair/generation/wisp_generator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/concurrent_queue.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include "hair/base/errors.h"
#include "base/parallel.h"
#include "hair/base/text.h"
#include "hair/base/random.h"
#include "hair/geometry/root_sampling.h"

namespace hair {

namespace {

// Everything about one wisp that all its members share, laid out for the member loop: float
// structure-of-arrays per key sample so that the loop vectorises.
struct WispPlan
{
    const Wisp* wisp{nullptr};
    WispStreams streams;
    KeyStrand key;
    std::vector<std::uint32_t> triangles;
    std::unique_ptr<TriangleSampler> sampler;
    std::vector<RootSample> blue_roots;
    std::uint32_t full{0};  // strands of the whole wisp
    std::uint32_t count{0}; // strands generated (after strand_fraction)
    std::uint32_t first_strand{0};
    double area{0.0};
    // The wisp's parameter lengths (centimetres in the document) in head units.
    double max_offset{0.0}, offset_growth{0.0}, shape_variation{0.0};

    // Per sample i: key position, frame, ramp a_i = min(u_i, 1), growth b_i = max(u_i - 1, 0).
    std::vector<float> kx, ky, kz, tx, ty, tz, nx, ny, nz, bx, by, bz, ramp, growth;
    // Shape variation: per sample, 4 control point indices and uniform Catmull-Rom weights with
    // the phantom points folded in.
    std::vector<std::array<std::uint32_t, 4>> basis_index;
    std::vector<std::array<float, 4>> basis_weight;

    // Shape operators (issue 13), set only when one is enabled; lengths in head units.
    bool shaped{false};
    double cm_per_unit{1.0};
    double curl_radius{0.0}, curl_wavenumber{0.0}, curl_phase{0.0}; // wavenumber: rad per unit
    double wave_amplitude{0.0}, wave_wavenumber{0.0}, wave_phase{0.0}, wave_cos{1.0}, wave_sin{0.0};
    double twist_wavenumber{0.0};
    double frizz_amplitude{0.0}, frizz_wavenumber{0.0};
    // Keeping members out of the head (null volume = off): the margin in head units, and per key
    // sample its signed distance, from which a member point's own distance is bounded below.
    const HeadVolume* volume{nullptr};
    double margin{0.0};
    std::vector<double> key_distance;
    std::vector<HeadDistance> key_hit; // the key samples' answers: where members' searches start
    // What keeping out did, summed in strand order (by the pipeline's serial stage).
    std::uint64_t points_pushed{0};
    double max_push{0.0};
};

// Per-member draws.
struct MemberDraw
{
    float dx, dy, dz; // root - key root
    float o[3];       // initial offset in (tangent, normal, binormal) coordinates
    float d[3];       // its direction (unit)
};

void fill_basis(WispPlan& plan, std::size_t n_cp)
{
    const std::size_t samples = plan.key.curve.positions.size();
    plan.basis_index.resize(samples);
    plan.basis_weight.resize(samples);
    for (std::size_t i = 0; i < samples; ++i)
    {
        const double u = plan.key.curve.parameter[i];
        std::size_t s = std::min(static_cast<std::size_t>(u), n_cp - 2);
        const double t = u - static_cast<double>(s);
        const double t2 = t * t, t3 = t2 * t;
        // Uniform Catmull-Rom basis for P(s-1), P(s), P(s+1), P(s+2).
        double b[4] = {0.5 * (-t + 2 * t2 - t3), 0.5 * (2 - 5 * t2 + 3 * t3),
                       0.5 * (t + 4 * t2 - 3 * t3), 0.5 * (-t2 + t3)};
        std::array<std::int64_t, 4> idx = {
            static_cast<std::int64_t>(s) - 1, static_cast<std::int64_t>(s),
            static_cast<std::int64_t>(s) + 1, static_cast<std::int64_t>(s) + 2};
        std::array<double, 4> w = {0, 0, 0, 0};
        std::array<std::uint32_t, 4> id = {0, 0, 0, 0};
        const auto last = static_cast<std::int64_t>(n_cp) - 1;
        auto add = [&](std::int64_t cp, double weight) {
            for (int k = 0; k < 4; ++k)
                if (id[k] == cp && w[k] != 0.0)
                {
                    w[k] += weight;
                    return;
                }
            for (int k = 0; k < 4; ++k)
                if (w[k] == 0.0)
                {
                    id[k] = static_cast<std::uint32_t>(cp);
                    w[k] = weight;
                    return;
                }
        };
        for (int k = 0; k < 4; ++k)
        {
            if (b[k] == 0.0)
                continue;
            if (idx[k] < 0)
            { // phantom 2 P0 - P1
                add(0, 2 * b[k]);
                add(1, -b[k]);
            }
            else if (idx[k] > last)
            { // phantom 2 P(n-1) - P(n-2)
                add(last, 2 * b[k]);
                add(last - 1, -b[k]);
            }
            else
                add(idx[k], b[k]);
        }
        plan.basis_index[i] = id;
        for (int k = 0; k < 4; ++k)
            plan.basis_weight[i][k] = static_cast<float>(w[k]);
    }
}

// The part of a plan that allocates nothing in proportion to the wisp's strands: its key strand,
// its triangle sampler and its strand counts, from which the memory budget is checked.
void plan_counts(WispPlan& plan, const Wisp& wisp, const Head& head, std::uint64_t style_seed,
                 double strand_fraction)
{
    plan.wisp = &wisp;
    plan.streams = WispStreams{style_seed, wisp.id, wisp.seed};
    plan.key = build_key_strand(wisp, head);
    plan.max_offset = to_head_units(wisp.params.max_offset, head.units());
    plan.offset_growth = to_head_units(wisp.params.offset_growth, head.units());
    plan.shape_variation = to_head_units(wisp.params.shape_variation, head.units());
    plan.cm_per_unit = head.units().cm_per_unit;
    try
    {
        plan.sampler = std::make_unique<TriangleSampler>(head.mesh(), wisp.triangles);
    }
    catch (const InvalidInputException& e)
    {
        throw InvalidInputException(wisp_label(wisp) + ": " + e.what());
    }
    plan.area = plan.sampler->total_area();
    plan.full = wisp_strand_count(wisp, head, style_seed);
    plan.count = static_cast<std::uint32_t>(
        std::ceil(static_cast<double>(plan.full) * std::clamp(strand_fraction, 0.0, 1.0)));
}

// The rest, once the budget allows it: blue-noise roots and the member loop's key layout.
void finish_plan(WispPlan& plan)
{
    const Wisp& wisp = *plan.wisp;
    if (wisp.params.root_sampling == RootSampling::BlueNoise)
    {
        plan.blue_roots = sample_blue_noise(*plan.sampler, plan.full, plan.streams);
        plan.blue_roots.resize(plan.count);
    }

    const SampledCurve& c = plan.key.curve;
    const std::size_t n = c.positions.size();
    for (auto* v : {&plan.kx, &plan.ky, &plan.kz, &plan.tx, &plan.ty, &plan.tz, &plan.nx, &plan.ny,
                    &plan.nz, &plan.bx, &plan.by, &plan.bz, &plan.ramp, &plan.growth})
        v->resize(n);
    for (std::size_t i = 0; i < n; ++i)
    {
        const Frame& f = plan.key.frames[i];
        plan.kx[i] = static_cast<float>(c.positions[i].x);
        plan.ky[i] = static_cast<float>(c.positions[i].y);
        plan.kz[i] = static_cast<float>(c.positions[i].z);
        plan.tx[i] = static_cast<float>(f.tangent.x);
        plan.ty[i] = static_cast<float>(f.tangent.y);
        plan.tz[i] = static_cast<float>(f.tangent.z);
        plan.nx[i] = static_cast<float>(f.normal.x);
        plan.ny[i] = static_cast<float>(f.normal.y);
        plan.nz[i] = static_cast<float>(f.normal.z);
        plan.bx[i] = static_cast<float>(f.binormal.x);
        plan.by[i] = static_cast<float>(f.binormal.y);
        plan.bz[i] = static_cast<float>(f.binormal.z);
        plan.ramp[i] = static_cast<float>(std::min(c.parameter[i], 1.0));
        plan.growth[i] = static_cast<float>(std::max(c.parameter[i] - 1.0, 0.0));
    }
    if (plan.shape_variation > 0.0)
        fill_basis(plan, wisp.control_points.size());

    const ShapeOperators& shape = wisp.params.shape;
    plan.shaped = shape.any_enabled();
    if (plan.shaped)
    {
        constexpr double two_pi = 6.283185307179586;
        const double unit_cm = plan.cm_per_unit;
        plan.curl_radius = shape.curl.radius / unit_cm;
        plan.curl_wavenumber = two_pi * unit_cm / shape.curl.pitch;
        plan.wave_amplitude = shape.wave.amplitude / unit_cm;
        plan.wave_wavenumber = two_pi * unit_cm / shape.wave.wavelength;
        plan.twist_wavenumber = two_pi * unit_cm * shape.twist.turns_per_cm;
        plan.frizz_amplitude = shape.frizz.amplitude / unit_cm;
        plan.frizz_wavenumber = two_pi * unit_cm * shape.frizz.frequency;
        // What the wisp shares: the curl's and the wave's phases when shared, the wave's plane.
        Random curl = plan.streams.stream(StreamDomain::Curl, shape_wisp_index);
        plan.curl_phase = two_pi * curl.uniform();
        Random wave = plan.streams.stream(StreamDomain::Wave, shape_wisp_index);
        plan.wave_phase = two_pi * wave.uniform();
        const double plane = two_pi * wave.uniform();
        plan.wave_cos = std::cos(plane);
        plan.wave_sin = std::sin(plane);
    }
    if (plan.volume)
    {
        plan.key_distance.resize(n);
        plan.key_hit.resize(n);
        for (std::size_t i = 0; i < n; ++i)
        {
            plan.key_hit[i] = i == 0 ? plan.volume->query(c.positions[i])
                                     : plan.volume->query(c.positions[i], plan.key_hit[i - 1]);
            plan.key_distance[i] = plan.key_hit[i].signed_distance;
        }
    }
}

// Writes the first `n` points of member `m` (no cut) as three coordinate arrays: key sample +
// root shift + offset in the key's frame (+ shape jitter). Separate arrays let the loop vectorise;
// the output's interleaved xyz is written when finished chunks are copied.
void member_points(const WispPlan& plan, const MemberDraw& m, std::uint32_t s, std::size_t n,
                   float* __restrict x, float* __restrict y, float* __restrict z)
{
    const float g = static_cast<float>(plan.offset_growth);
    const float* kx = plan.kx.data();
    const float* ky = plan.ky.data();
    const float* kz = plan.kz.data();
    const float* tx = plan.tx.data();
    const float* ty = plan.ty.data();
    const float* tz = plan.tz.data();
    const float* nx = plan.nx.data();
    const float* ny = plan.ny.data();
    const float* nz = plan.nz.data();
    const float* bx = plan.bx.data();
    const float* by = plan.by.data();
    const float* bz = plan.bz.data();
    const float* ra = plan.ramp.data();
    const float* gr = plan.growth.data();
    const float o0 = m.o[0], o1 = m.o[1], o2 = m.o[2];
    const float d0 = g * m.d[0], d1 = g * m.d[1], d2 = g * m.d[2];
    const float dx = m.dx, dy = m.dy, dz = m.dz;
    for (std::size_t i = 0; i < n; ++i)
    {
        // offset = ramp * o + growth * g * d, expressed in the frame (t, n, b) at sample i.
        const float a = ra[i], b = gr[i];
        const float c0 = a * o0 + b * d0, c1 = a * o1 + b * d1, c2 = a * o2 + b * d2;
        x[i] = kx[i] + dx + (c0 * tx[i] + c1 * nx[i] + c2 * bx[i]);
        y[i] = ky[i] + dy + (c0 * ty[i] + c1 * ny[i] + c2 * by[i]);
        z[i] = kz[i] + dz + (c0 * tz[i] + c1 * nz[i] + c2 * bz[i]);
    }
    if (plan.shape_variation > 0.0)
    {
        // Jitter of each control point after the root, from a stream of its own so that turning
        // variation on changes no other draw.
        const std::size_t ncp = plan.wisp->control_points.size();
        Random rng = plan.streams.stream(StreamDomain::ShapeVariation, s);
        std::vector<glm::vec3> jitter(ncp, glm::vec3(0.0f));
        for (std::size_t k = 1; k < ncp; ++k)
            jitter[k] = glm::vec3(plan.shape_variation * rng.in_unit_ball());
        for (std::size_t i = 0; i < n; ++i)
        {
            glm::vec3 j(0.0f);
            for (int k = 0; k < 4; ++k)
                j += plan.basis_weight[i][k] * jitter[plan.basis_index[i][k]];
            x[i] += j.x;
            y[i] += j.y;
            z[i] += j.z;
        }
    }
}

// The shape operators (issue 13) on the first `n` points of member `s`, as member_points left
// them and before the cut, so that the cut keeps its own arc length at its drawn length. In double
// with the key strand's own (double) samples and frames. Each operator draws from a stream of its
// own; twist and clump draw nothing. The root (point 0) is left as it is: every operator is 0
// there.
void apply_shape(const WispPlan& plan, const MemberDraw& m, std::uint32_t s, std::size_t n,
                 float* __restrict x, float* __restrict y, float* __restrict z)
{
    constexpr double two_pi = 6.283185307179586;
    const ShapeOperators& op = plan.wisp->params.shape;
    const glm::dvec3 delta(m.dx, m.dy, m.dz);
    const double key_length = plan.key.length;

    double curl_phase = plan.curl_phase;
    if (op.curl.enabled && op.curl.phase == ShapePhase::Random)
        curl_phase = two_pi * plan.streams.stream(StreamDomain::Curl, s).uniform();
    double wave_phase = plan.wave_phase;
    if (op.wave.enabled && op.wave.phase == ShapePhase::Random)
        wave_phase = two_pi * plan.streams.stream(StreamDomain::Wave, s).uniform();
    // Frizz: per direction (normal, binormal) a sum of 4 cosines, unit RMS along the strand.
    constexpr int terms = 4;
    double frizz_k[2][terms] = {}, frizz_phase[2][terms] = {};
    if (op.frizz.enabled)
    {
        Random rng = plan.streams.stream(StreamDomain::Frizz, s);
        for (auto c = 0; c < 2; ++c)
            for (int k = 0; k < terms; ++k)
            {
                frizz_k[c][k] = plan.frizz_wavenumber * rng.uniform(0.5, 1.5);
                frizz_phase[c][k] = two_pi * rng.uniform();
            }
    }
    // sqrt(2 / terms) makes each direction's sum unit RMS; 1 / sqrt(2) shares the amplitude
    // between the two, so that the displacement's RMS is `amplitude` at the tip.
    const double frizz_scale = plan.frizz_amplitude * std::sqrt(2.0 / terms) / std::sqrt(2.0);
    const double clump_start = op.clump.start;

    for (std::size_t i = 1; i < n; ++i)
    {
        const glm::dvec3& k = plan.key.curve.positions[i];
        const Frame& f = plan.key.frames[i];
        const double arc = plan.key.curve.arc_length[i];
        const double a = plan.ramp[i];
        const glm::dvec3 rel = glm::dvec3(x[i], y[i], z[i]) - k - delta;
        const double ct = glm::dot(rel, f.tangent);
        double cn = glm::dot(rel, f.normal);
        double cb = glm::dot(rel, f.binormal);
        if (op.twist.enabled)
        {
            const double angle = plan.twist_wavenumber * arc;
            const double c = std::cos(angle), sn = std::sin(angle);
            const double rn = c * cn - sn * cb;
            cb = sn * cn + c * cb;
            cn = rn;
        }
        if (op.curl.enabled)
        {
            const double th = curl_phase + plan.curl_wavenumber * arc;
            cn += a * plan.curl_radius * std::cos(th);
            cb += a * plan.curl_radius * std::sin(th);
        }
        if (op.wave.enabled)
        {
            const double w =
                a * plan.wave_amplitude * std::sin(plan.wave_wavenumber * arc + wave_phase);
            cn += w * plan.wave_cos;
            cb += w * plan.wave_sin;
        }
        if (op.frizz.enabled)
        {
            double nx = 0.0, ny = 0.0;
            for (int t = 0; t < terms; ++t)
            {
                nx += std::cos(frizz_k[0][t] * arc + frizz_phase[0][t]);
                ny += std::cos(frizz_k[1][t] * arc + frizz_phase[1][t]);
            }
            const double grow = frizz_scale * (arc / key_length);
            cn += grow * nx;
            cb += grow * ny;
        }
        glm::dvec3 p = k + delta + ct * f.tangent + cn * f.normal + cb * f.binormal;
        if (op.clump.enabled)
        {
            const double fraction = arc / key_length;
            if (fraction > clump_start)
            {
                const double profile =
                    std::pow(std::min((fraction - clump_start) / (1.0 - clump_start), 1.0),
                             op.clump.exponent);
                const glm::dvec3 q = p - k;
                const double along = glm::dot(q, f.tangent);
                p = k + along * f.tangent +
                    (1.0 - op.clump.strength * profile) * (q - along * f.tangent);
            }
        }
        x[i] = static_cast<float>(p.x);
        y[i] = static_cast<float>(p.y);
        z[i] = static_cast<float>(p.z);
    }
}

struct PushResult
{
    std::uint32_t points{0}; // points moved
    double max_push{0.0};    // the largest move, head units
};

glm::dvec3 point_at(const float* x, const float* y, const float* z, std::size_t i)
{
    return {x[i], y[i], z[i]};
}

void set_point(float* x, float* y, float* z, std::size_t i, const glm::dvec3& p)
{
    x[i] = static_cast<float>(p.x);
    y[i] = static_cast<float>(p.y);
    z[i] = static_cast<float>(p.z);
}

// Moves the first `n` points of a member that lie inside the head, or nearer its surface than the
// margin, out to the margin along the surface's normal, then relaxes each moved point once
// towards its neighbours (half its own position, a quarter each neighbour's) and moves it out again
// if that took it in; the root (point 0) stays where it was sampled. A point's distance is
// queried only where the head may be within the margin: the signed distance is 1-Lipschitz, so
// it is at least the key sample's minus the point's distance from that sample, and at least the
// previous point's minus the chord between them. `moved` (room for n) marks the points moved.
PushResult keep_outside(const WispPlan& plan, std::size_t n, float* __restrict x,
                        float* __restrict y, float* __restrict z, float* __restrict moved)
{
    const HeadVolume& volume = *plan.volume;
    const double margin = plan.margin;
    PushResult r;
    double previous_bound = -std::numeric_limits<double>::infinity();
    glm::dvec3 previous = point_at(x, y, z, 0);
    moved[0] = 0.0f;
    HeadDistance last;
    bool have_last = false;
    // Whether the previous point is known to be outside (the root lies on the surface: not known).
    bool from_outside = false;
    for (std::size_t i = 1; i < n; ++i)
    {
        const glm::dvec3 p = point_at(x, y, z, i);
        const glm::dvec3 key = plan.key.curve.positions[i];
        const double bound = std::max(plan.key_distance[i] - glm::length(p - key),
                                      previous_bound - glm::length(p - previous));
        moved[i] = 0.0f;
        const glm::dvec3 from = previous;
        previous = p;
        if (bound >= margin)
        {
            previous_bound = bound;
            from_outside = true;
            continue;
        }
        // Far from the surface the bound is loose where the key strand lies near the head; two
        // early-exit intersection tests then settle most points without a closest-point search.
        if (from_outside && volume.clear_of_surface(from, p, margin))
        {
            previous_bound = margin;
            continue;
        }
        // The search starts from the previous answer of this member, or the key sample's.
        const HeadDistance h = volume.query(p, have_last ? last : plan.key_hit[i]);
        last = h;
        have_last = true;
        from_outside = true;
        if (h.signed_distance >= margin)
        {
            previous_bound = h.signed_distance;
            continue;
        }
        const glm::dvec3 q = h.closest + margin * h.normal;
        set_point(x, y, z, i, q);
        moved[i] = 1.0f;
        ++r.points;
        r.max_push = std::max(r.max_push, glm::length(q - p));
        previous = point_at(x, y, z, i);
        // Where a moved point lies exactly is left to the next query: in a hollow of the surface
        // it may be nearer than the margin to another part.
        previous_bound = -std::numeric_limits<double>::infinity();
    }
    if (r.points == 0)
        return r;
    for (std::size_t i = 1; i + 1 < n; ++i)
    {
        if (moved[i] == 0.0f)
            continue;
        const glm::dvec3 relaxed = 0.5 * point_at(x, y, z, i) +
                                   0.25 * (point_at(x, y, z, i - 1) + point_at(x, y, z, i + 1));
        const HeadDistance h = volume.query(relaxed, plan.key_hit[i]);
        set_point(x, y, z, i,
                  h.signed_distance >= margin ? relaxed : h.closest + margin * h.normal);
    }
    return r;
}

// A member's last point, at `length` from the point before it (`base`), may end inside the head:
// on the chord the cut interpolates on (between two points outside, where the chord dips into a
// hollow) or where a member is continued straight beyond its last point. It is then moved out and
// put back at `length` from `base` in the direction of the moved point, for a few rounds; if that
// does not settle it, it goes from `base` along the head's outward normal there. Either way the
// member keeps its length.
void keep_tip_outside(const WispPlan& plan, std::size_t base, std::size_t tip, float* x, float* y,
                      float* z, double length)
{
    const HeadVolume& volume = *plan.volume;
    const glm::dvec3 from = point_at(x, y, z, base);
    // Always a closest-point query here: the tip lies between or beyond points that were checked,
    // and a scan's open boundary (the neck cut, the eyes) lets a chord reach the inside without
    // crossing a triangle, which the cheaper intersection tests would miss.
    for (int round = 0; round < 8; ++round)
    {
        const glm::dvec3 p = point_at(x, y, z, tip);
        const HeadDistance h = volume.query(p);
        if (h.signed_distance >= 0.0)
            return;
        const glm::dvec3 out = h.closest + plan.margin * h.normal - from;
        const double len = glm::length(out);
        if (!(len > 0.0))
            break;
        set_point(x, y, z, tip, from + (length / len) * out);
    }
    if (volume.signed_distance(point_at(x, y, z, tip)) >= 0.0)
        return;
    set_point(x, y, z, tip, from + length * volume.query(from).normal);
}

// The root of member `s`: the first draw of its stream, unless blue-noise roots were made for
// the whole wisp beforehand. member_roots() replays exactly this.
RootSample draw_root(const TriangleSampler& sampler, const std::vector<RootSample>& blue_roots,
                     Random& rng, std::uint32_t s)
{
    return blue_roots.empty() ? sampler.sample(rng) : blue_roots[s];
}

// Member `s` of a wisp, written to `out` (room for the key's sample count): draws its root,
// length and offset, computes its points, and ends it where its own polyline reaches the drawn
// length, the last point interpolated on that chord. Returns the point count and the length.
struct MemberResult
{
    std::uint32_t points;
    float length;
    PushResult pushed;
};

MemberResult make_member(const WispPlan& plan, std::uint32_t s, float* __restrict x,
                         float* __restrict y, float* __restrict z, float* __restrict chords)
{
    const DistributionParams& p = plan.wisp->params;
    Random rng = plan.streams.stream(StreamDomain::Strand, s);
    const RootSample root = draw_root(*plan.sampler, plan.blue_roots, rng, s);
    const glm::dvec3 delta = root.position - plan.key.curve.positions[0];

    const double k = plan.key.length;
    const double target = rng.truncated_normal(0.95 * k, p.length_sd * k, 0.05 * k);
    const glm::dvec3 ball = rng.in_unit_ball();
    const glm::dvec3 o = plan.max_offset * ball;
    const glm::dvec3 d = ball / glm::length(ball);

    MemberDraw m{};
    m.dx = static_cast<float>(delta.x);
    m.dy = static_cast<float>(delta.y);
    m.dz = static_cast<float>(delta.z);
    for (int a = 0; a < 3; ++a)
    {
        m.o[a] = static_cast<float>(o[a]);
        m.d[a] = static_cast<float>(d[a]);
    }

    const std::size_t n = plan.kx.size();
    member_points(plan, m, s, n, x, y, z);
    if (plan.shaped)
        apply_shape(plan, m, s, n, x, y, z);
    const PushResult pushed = plan.volume ? keep_outside(plan, n, x, y, z, chords) : PushResult{};
    // The member's own chords (float, as its points are; a loop that vectorises), summed in double
    // in four interleaved chains (one chain of dependent additions would be the loop's critical
    // path), then the cut searched from the tip, where it lies: a member is drawn at least 90% as
    // long as its key strand and is about as long as it.
    for (std::size_t i = 1; i < n; ++i)
    {
        const float ex = x[i] - x[i - 1], ey = y[i] - y[i - 1], ez = z[i] - z[i - 1];
        chords[i] = std::sqrt(ex * ex + ey * ey + ez * ez);
    }
    double part[4] = {0.0, 0.0, 0.0, 0.0};
    std::size_t i = 1;
    for (; i + 3 < n; i += 4)
    {
        part[0] += chords[i];
        part[1] += chords[i + 1];
        part[2] += chords[i + 2];
        part[3] += chords[i + 3];
    }
    for (; i < n; ++i)
        part[0] += chords[i];
    const double full = (part[0] + part[1]) + (part[2] + part[3]);
    if (full >= target)
    {
        // `before`: the length up to point j - 1. The first chord that reaches the target is the
        // last one before which the member is shorter than it.
        double before = full;
        for (std::size_t j = n - 1; j >= 1; --j)
        {
            const double chord = chords[j];
            before -= chord;
            if (before < target || j == 1)
            {
                const float f = chord > 0.0
                                    ? static_cast<float>(std::min((target - before) / chord, 1.0))
                                    : 1.0f;
                if (f <= 0.0f)
                    return {static_cast<std::uint32_t>(j), static_cast<float>(target), pushed};
                x[j] = x[j - 1] + f * (x[j] - x[j - 1]);
                y[j] = y[j - 1] + f * (y[j] - y[j - 1]);
                z[j] = z[j - 1] + f * (z[j] - z[j - 1]);
                if (plan.volume)
                    keep_tip_outside(plan, j - 1, j, x, y, z,
                                     glm::length(point_at(x, y, z, j) - point_at(x, y, z, j - 1)));
                return {static_cast<std::uint32_t>(j + 1), static_cast<float>(target), pushed};
            }
        }
    }
    const double acc = full;
    // Shorter in full than its drawn length (offsets towards the inside of a bend shorten a
    // member): it goes on straight along its last chord until it is as long as drawn, as a hair
    // grows from its tip in the direction it ends in. Every member's own arc length is its drawn
    // length, so the length distribution is the requested one whatever the offsets.
    std::size_t last = n - 1;
    while (last > 0 && chords[last] == 0.0f)
        --last;
    glm::dvec3 direction;
    if (last > 0)
        direction =
            glm::dvec3(x[last] - x[last - 1], y[last] - y[last - 1], z[last] - z[last - 1]) /
            static_cast<double>(chords[last]);
    else // every point of the member coincides: along the key strand's last tangent
        direction = plan.key.frames.back().tangent;
    const double missing = target - acc;
    x[n - 1] = static_cast<float>(x[n - 1] + missing * direction.x);
    y[n - 1] = static_cast<float>(y[n - 1] + missing * direction.y);
    z[n - 1] = static_cast<float>(z[n - 1] + missing * direction.z);
    if (plan.volume && n >= 2)
        keep_tip_outside(plan, n - 2, n - 1, x, y, z, static_cast<double>(chords[n - 1]) + missing);
    return {static_cast<std::uint32_t>(n), static_cast<float>(target), pushed};
}

// Writes n points given as coordinate arrays as interleaved xyz. The output is the largest
// stream of stores of a generation (12 bytes a point), written once and read later: GCC leaves
// the three-way interleave scalar, so four points at a time are transposed in SSE registers
// (x86-64's baseline) and written with streaming stores, which skip reading the destination's
// cache lines first. Pure data movement: the bytes are the same either way.
void interleave_xyz(const float* __restrict x, const float* __restrict y, const float* __restrict z,
                    std::size_t n, float* __restrict out)
{
    std::size_t k = 0;
#if defined(__SSE2__)
    // Streaming (non-temporal) stores need 16-byte alignment: 4 points are 48 bytes, so once
    // one point starts on a 16-byte boundary every fourth does.
    while (k < n && (reinterpret_cast<std::uintptr_t>(out + 3 * k) & 15) != 0)
    {
        out[3 * k + 0] = x[k];
        out[3 * k + 1] = y[k];
        out[3 * k + 2] = z[k];
        ++k;
    }
    if ((reinterpret_cast<std::uintptr_t>(out + 3 * k) & 15) == 0)
    {
        for (; k + 4 <= n; k += 4)
        {
            const __m128 a = _mm_loadu_ps(x + k);      // x0 x1 x2 x3
            const __m128 b = _mm_loadu_ps(y + k);      // y0 y1 y2 y3
            const __m128 c = _mm_loadu_ps(z + k);      // z0 z1 z2 z3
            const __m128 xy01 = _mm_unpacklo_ps(a, b); // x0 y0 x1 y1
            const __m128 xy23 = _mm_unpackhi_ps(a, b); // x2 y2 x3 y3
            // x0 y0 z0 x1
            const __m128 z0x1 = _mm_shuffle_ps(c, xy01, _MM_SHUFFLE(3, 2, 0, 0)); // z0 z0 x1 y1
            const __m128 w0 = _mm_shuffle_ps(xy01, z0x1, _MM_SHUFFLE(2, 0, 1, 0));
            // y1 z1 x2 y2
            const __m128 z1x2 = _mm_shuffle_ps(c, xy23, _MM_SHUFFLE(1, 0, 1, 1));    // z1 z1 x2 y2
            const __m128 y1z1 = _mm_shuffle_ps(xy01, z1x2, _MM_SHUFFLE(0, 0, 3, 3)); // y1 y1 z1 z1
            const __m128 w1 = _mm_shuffle_ps(y1z1, z1x2, _MM_SHUFFLE(3, 2, 2, 0));
            // z2 x3 y3 z3
            const __m128 z2x3 = _mm_shuffle_ps(c, xy23, _MM_SHUFFLE(3, 2, 2, 2)); // z2 z2 x3 y3
            const __m128 y3z3 = _mm_shuffle_ps(xy23, c, _MM_SHUFFLE(3, 3, 3, 3)); // y3 y3 z3 z3
            const __m128 w2 = _mm_shuffle_ps(z2x3, y3z3, _MM_SHUFFLE(2, 0, 2, 0));
            _mm_stream_ps(out + 3 * k, w0);
            _mm_stream_ps(out + 3 * k + 4, w1);
            _mm_stream_ps(out + 3 * k + 8, w2);
        }
        // Streaming stores are weakly ordered: make them visible before the chunk is released.
        _mm_sfence();
    }
#endif
    for (; k < n; ++k)
    {
        out[3 * k + 0] = x[k];
        out[3 * k + 1] = y[k];
        out[3 * k + 2] = z[k];
    }
}

// A run of consecutive strands made by one task, then copied into the output in order.
struct Chunk
{
    std::uint32_t first{0}, count{0};
    std::vector<float> x, y, z; // coordinates of the chunk's points, member after member
    std::vector<float> chords;  // scratch for one member
    std::size_t used{0};        // points in use
    std::size_t destination{0}; // first output point
    std::vector<std::uint32_t> sizes;
    std::vector<float> lengths;
    std::vector<PushResult> pushed;
};

// `in_full`: as if every wisp's strands were generated (strand_fraction 1).
GenerationEstimate estimate_of(const std::vector<WispPlan>& plans, bool in_full = false)
{
    GenerationEstimate e;
    for (const WispPlan& plan : plans)
        add_wisp_estimate(
            e, estimate_wisp_bytes(
                   plan.wisp->id, plan.wisp->name, in_full ? plan.full : plan.count,
                   plan.key.curve.positions.size(),
                   plan.wisp->params.root_sampling == RootSampling::BlueNoise ? plan.full : 0));
    return e;
}

std::vector<WispPlan> planned_counts(const std::vector<const Wisp*>& wisps, const Head& head,
                                     std::uint64_t seed, double strand_fraction)
{
    std::vector<WispPlan> plans(wisps.size());
    tbb::parallel_for(std::size_t{0}, wisps.size(), [&](std::size_t w) {
        plan_counts(plans[w], *wisps[w], head, seed, strand_fraction);
    });
    return plans;
}

void generate_wisps(const StyleDocument& doc, const std::vector<const Wisp*>& wisps,
                    const Head& head, HairStrands& out, const GenerationOptions& options)
{
    const std::uint64_t seed = options.override_seed ? options.seed : doc.seed;
    std::vector<WispPlan> plans;
    run_in_arena(options.threads, [&] {
        plans = planned_counts(wisps, head, seed, options.strand_fraction);
        // Refuse before allocating: every member has at most as many points as its key strand.
        check_memory_budget(estimate_of(plans, options.budget_in_full),
                            options.memory_budget_bytes);
        if (doc.collision.enabled)
            for (WispPlan& plan : plans)
            {
                plan.volume = &head.volume();
                plan.margin = to_head_units(doc.collision.margin, head.units());
            }
        tbb::parallel_for(std::size_t{0}, plans.size(),
                          [&](std::size_t w) { finish_plan(plans[w]); });

        std::uint64_t total64 = 0, bound = 0;
        for (WispPlan& plan : plans)
        {
            plan.first_strand = static_cast<std::uint32_t>(total64);
            total64 += plan.count;
            bound += std::uint64_t{plan.count} * plan.kx.size();
        }
        const auto total = static_cast<std::uint32_t>(total64);
        std::vector<std::uint32_t> plan_of(total);
        for (std::uint32_t w = 0; w < plans.size(); ++w)
            std::fill_n(plan_of.begin() + plans[w].first_strand, plans[w].count, w);

        // One pass: tasks make chunks of members (each member's point count is known only once
        // it is made), an in-order stage appends them to the output. Room for the bound first;
        // trimmed to what was written at the end.
        out.points.resize(static_cast<std::size_t>(bound) * 3);
        out.strand_offsets.resize(std::size_t{total} + 1);
        out.lengths.resize(total);
        std::size_t max_samples = 1;
        for (const WispPlan& plan : plans)
            max_samples = std::max(max_samples, plan.kx.size());
        // Each chunk's scratch holds its members' unclipped points: at most 256 members and about
        // 64 Ki points, so that in-flight chunks stay small whatever the key strands' length.
        // (Chunking changes no strand: each member is made from its own stream.)
        const auto chunk_strands =
            static_cast<std::uint32_t>(std::clamp<std::size_t>(65536 / max_samples, 1, 256));
        const int tokens =
            4 * (options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency());
        std::vector<Chunk> chunks(static_cast<std::size_t>(tokens));
        tbb::concurrent_bounded_queue<Chunk*> free_chunks;
        for (Chunk& c : chunks)
            free_chunks.push(&c);
        std::uint32_t next = 0;
        bool cancelled = false; // read and written by the serial input stage only
        std::size_t cursor = 0; // points written so far
        tbb::parallel_pipeline(
            static_cast<std::size_t>(tokens),
            tbb::make_filter<void, Chunk*>(tbb::filter_mode::serial_in_order,
                                           [&](tbb::flow_control& fc) -> Chunk* {
                                               if (next >= total || cancelled)
                                               {
                                                   fc.stop();
                                                   return nullptr;
                                               }
                                               if (options.progress &&
                                                   !options.progress(static_cast<double>(next) /
                                                                     static_cast<double>(total)))
                                               {
                                                   cancelled = true;
                                                   fc.stop();
                                                   return nullptr;
                                               }
                                               Chunk* c = nullptr;
                                               free_chunks.pop(c);
                                               c->first = next;
                                               c->count = std::min(chunk_strands, total - next);
                                               next += c->count;
                                               return c;
                                           }) &
                tbb::make_filter<Chunk*, Chunk*>(tbb::filter_mode::parallel,
                                                 [&](Chunk* c) {
                                                     c->sizes.resize(c->count);
                                                     c->lengths.resize(c->count);
                                                     c->pushed.resize(c->count);
                                                     // Sized once for the longest key; only `used` points are meaningful.
                                                     const std::size_t room =
                                                         std::size_t{chunk_strands} * max_samples;
                                                     if (c->x.size() < room)
                                                     {
                                                         c->x.resize(room);
                                                         c->y.resize(room);
                                                         c->z.resize(room);
                                                         c->chords.resize(max_samples);
                                                     }
                                                     std::size_t used = 0;
                                                     for (std::uint32_t k = 0; k < c->count; ++k)
                                                     {
                                                         const std::uint32_t s = c->first + k;
                                                         const WispPlan& plan = plans[plan_of[s]];
                                                         const MemberResult r = make_member(
                                                             plan, s - plan.first_strand,
                                                             c->x.data() + used, c->y.data() + used,
                                                             c->z.data() + used, c->chords.data());
                                                         c->sizes[k] = r.points;
                                                         c->lengths[k] = r.length;
                                                         c->pushed[k] = r.pushed;
                                                         used += r.points;
                                                     }
                                                     c->used = used;
                                                     return c;
                                                 }) &
                tbb::make_filter<Chunk*, Chunk*>(
                    tbb::filter_mode::serial_in_order,
                    [&](Chunk* c) {
                        // In order: where the chunk goes. The copy itself runs in parallel.
                        c->destination = cursor;
                        for (std::uint32_t k = 0; k < c->count; ++k)
                        {
                            out.strand_offsets[c->first + k] = static_cast<std::uint32_t>(cursor);
                            out.lengths[c->first + k] = c->lengths[k];
                            cursor += c->sizes[k];
                            WispPlan& plan = plans[plan_of[c->first + k]];
                            plan.points_pushed += c->pushed[k].points;
                            plan.max_push = std::max(plan.max_push, c->pushed[k].max_push);
                        }
                        return c;
                    }) &
                tbb::make_filter<Chunk*, void>(tbb::filter_mode::parallel, [&](Chunk* c) {
                    interleave_xyz(c->x.data(), c->y.data(), c->z.data(), c->used,
                                   out.points.data() + 3 * c->destination);
                    free_chunks.push(c);
                }));
        if (cancelled)
        {
            out.clear();
            throw GenerationCancelled();
        }
        if (options.progress)
            options.progress(1.0);
        out.strand_offsets[total] = static_cast<std::uint32_t>(cursor);
        out.points.resize(3 * cursor);
    });

    out.wisps.clear();
    for (const WispPlan& plan : plans)
    {
        HairStrands::WispRange range;
        range.wisp_id = plan.wisp->id;
        range.first_strand = plan.first_strand;
        range.strand_count = plan.count;
        range.area = plan.area;
        range.area_cm2 = plan.area * head.units().cm_per_unit * head.units().cm_per_unit;
        range.key_length = plan.key.length;
        range.colour = plan.wisp->colour;
        range.points_pushed = plan.points_pushed;
        range.max_push = plan.max_push;
        out.wisps.push_back(range);
    }
}

} // namespace

GenerationEstimate estimate_generation(const StyleDocument& doc, const Head& head,
                                       const GenerationOptions& options)
{
    std::vector<const Wisp*> wisps;
    wisps.reserve(doc.wisps.size());
    for (const Wisp& w : doc.wisps)
        wisps.push_back(&w);
    const std::uint64_t seed = options.override_seed ? options.seed : doc.seed;
    GenerationEstimate e;
    run_in_arena(options.threads, [&] {
        e = estimate_of(planned_counts(wisps, head, seed, options.strand_fraction));
    });
    return e;
}

std::uint32_t wisp_strand_count(const Wisp& wisp, const Head& head, std::uint64_t style_seed)
{
    double area = 0.0;
    for (std::uint32_t t : wisp.triangles)
    {
        if (t >= head.mesh().triangle_count())
            throw InvalidInputException(wisp_label(wisp) + ": triangle " + std::to_string(t) +
                                        " is out of range");
        area += head.triangle_areas()[t];
    }
    const double cm = head.units().cm_per_unit;
    const double expected = wisp.params.density * area * cm * cm;
    if (!std::isfinite(expected) || expected > 5.0e7)
        throw InvalidInputException(wisp_label(wisp) + ": density " +
                                    std::to_string(wisp.params.density) + " strands/cm^2 over " +
                                    std::to_string(area * cm * cm) + " cm^2 asks for " +
                                    std::to_string(expected) + " strands (limit 50,000,000)");
    const double whole = std::floor(expected);
    Random rng = WispStreams{style_seed, wisp.id, wisp.seed}.stream(StreamDomain::WispCount, 0);
    return static_cast<std::uint32_t>(whole) + (rng.uniform() < expected - whole ? 1u : 0u);
}

GenerationEstimate estimate_wisp(const StyleDocument& doc, std::uint32_t wisp_id, const Head& head,
                                 const GenerationOptions& options)
{
    const Wisp* w = doc.find_wisp(wisp_id);
    if (!w)
        throw InvalidInputException("no wisp with id " + std::to_string(wisp_id));
    const std::uint64_t seed = options.override_seed ? options.seed : doc.seed;
    GenerationEstimate e;
    run_in_arena(options.threads, [&] {
        e = estimate_of(planned_counts({w}, head, seed, options.strand_fraction));
    });
    return e;
}

std::vector<RootSample> member_roots(const Wisp& wisp, const Head& head, std::uint64_t style_seed,
                                     std::uint32_t count)
{
    std::unique_ptr<TriangleSampler> sampler;
    try
    {
        sampler = std::make_unique<TriangleSampler>(head.mesh(), wisp.triangles);
    }
    catch (const InvalidInputException& e)
    {
        throw InvalidInputException(wisp_label(wisp) + ": " + e.what());
    }
    const WispStreams streams{style_seed, wisp.id, wisp.seed};
    const std::uint32_t full = wisp_strand_count(wisp, head, style_seed);
    if (count > full)
        throw InvalidInputException(wisp_label(wisp) + ": " + std::to_string(count) +
                                    " member roots asked for, the wisp has " +
                                    std::to_string(full) + " members");
    std::vector<RootSample> blue_roots;
    if (wisp.params.root_sampling == RootSampling::BlueNoise)
    {
        blue_roots = sample_blue_noise(*sampler, full, streams);
        blue_roots.resize(count);
        return blue_roots;
    }
    std::vector<RootSample> roots(count);
    for (std::uint32_t s = 0; s < count; ++s)
    {
        Random rng = streams.stream(StreamDomain::Strand, s);
        roots[s] = draw_root(*sampler, blue_roots, rng, s);
    }
    return roots;
}

void generate_style(const StyleDocument& doc, const Head& head, HairStrands& out,
                    const GenerationOptions& options)
{
    std::vector<const Wisp*> wisps;
    wisps.reserve(doc.wisps.size());
    for (const Wisp& w : doc.wisps)
        wisps.push_back(&w);
    generate_wisps(doc, wisps, head, out, options);
}

void generate_wisp(const StyleDocument& doc, std::uint32_t wisp_id, const Head& head,
                   HairStrands& out, const GenerationOptions& options)
{
    const Wisp* w = doc.find_wisp(wisp_id);
    if (!w)
        throw InvalidInputException("no wisp with id " + std::to_string(wisp_id));
    generate_wisps(doc, {w}, head, out, options);
}

} // namespace hair
