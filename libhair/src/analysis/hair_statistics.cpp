#include "hair/analysis/hair_statistics.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include <boost/math/special_functions/gamma.hpp>
#include <glm/geometric.hpp>
#include <tbb/parallel_for.h>

#include "hair/base/errors.h"
#include "hair/base/text.h"
#include "hair/generation/wisp_generator.h"
#include "analysis/figures_in_cm.h"

namespace hair {

namespace {

// Running count, mean, sum of squared deviations (Welford), min and max; merge() is Chan et al.'s
// pairwise combination. Values are added and merged in a fixed order, so results never depend on
// the thread count.
struct Moments
{
    std::uint64_t n{0};
    double mean{0.0};
    double m2{0.0};
    double min{0.0};
    double max{0.0};

    void add(double x)
    {
        ++n;
        if (n == 1)
        {
            mean = x;
            min = max = x;
            return;
        }
        const double d = x - mean;
        mean += d / static_cast<double>(n);
        m2 += d * (x - mean);
        min = std::min(min, x);
        max = std::max(max, x);
    }
    void merge(const Moments& o)
    {
        if (o.n == 0)
            return;
        if (n == 0)
        {
            *this = o;
            return;
        }
        const double na = static_cast<double>(n), nb = static_cast<double>(o.n);
        const double total = na + nb;
        const double d = o.mean - mean;
        mean += d * (nb / total);
        m2 += o.m2 + d * d * (na * nb / total);
        n += o.n;
        min = std::min(min, o.min);
        max = std::max(max, o.max);
    }
    SampleStatistics statistics() const
    {
        SampleStatistics s;
        s.count = n;
        if (n == 0)
            return s;
        s.mean = mean;
        s.sd = std::sqrt(std::max(m2, 0.0) / static_cast<double>(n));
        s.min = min;
        s.max = max;
        return s;
    }
};

struct OffsetMoments
{
    std::vector<Moments> key_distance;
    std::vector<Moments> offset;

    void merge(const OffsetMoments& o)
    {
        if (key_distance.size() < o.key_distance.size())
        {
            key_distance.resize(o.key_distance.size());
            offset.resize(o.offset.size());
        }
        for (std::size_t i = 0; i < o.key_distance.size(); ++i)
        {
            key_distance[i].merge(o.key_distance[i]);
            offset[i].merge(o.offset[i]);
        }
    }
    OffsetProfile profile() const
    {
        OffsetProfile p;
        for (const Moments& m : key_distance)
            p.key_distance.push_back(m.statistics());
        for (const Moments& m : offset)
            p.offset.push_back(m.statistics());
        return p;
    }
};

glm::dvec3 point_of(const HairStrands& strands, std::size_t s, std::size_t i)
{
    const float* p = strands.strand_points(s) + 3 * i;
    return {p[0], p[1], p[2]};
}

double max_abs(const glm::dvec3& p)
{
    return std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
}

void check_length_count(const HairStrands& strands)
{
    if (strands.lengths.size() != strands.strand_count())
        throw InvalidInputException("hair strands: lengths holds " +
                                    std::to_string(strands.lengths.size()) + " entries for " +
                                    std::to_string(strands.strand_count()) + " strands");
}

void check_lengths(const HairStrands& strands)
{
    check_strand_offsets(strands);
    check_length_count(strands);
}

void check_span(const HairStrands& strands, StrandSpan span)
{
    if (std::uint64_t{span.first} + span.count > strands.strand_count())
        throw InvalidInputException("strand span [" + std::to_string(span.first) + ", " +
                                    std::to_string(std::uint64_t{span.first} + span.count) +
                                    ") is past the " + std::to_string(strands.strand_count()) +
                                    " strands");
}

// Unchecked: callers have checked the layout and the span.
Moments length_moments(const HairStrands& strands, StrandSpan span)
{
    Moments m;
    for (std::uint32_t s = span.first; s < span.first + span.count; ++s)
        m.add(strands.lengths[s]);
    return m;
}

void add_lengths(Histogram& h, const HairStrands& strands, StrandSpan span)
{
    for (std::uint32_t s = span.first; s < span.first + span.count; ++s)
        h.add(strands.lengths[s]);
}

double cm2_per_unit2(const Head& head)
{
    return head.units().cm_per_unit * head.units().cm_per_unit;
}

// Domain (sorted, unique triangle indices) + the root of every strand of a span -> the map.
RootDensityMap make_map(const Head& head, std::vector<std::uint32_t> domain,
                        std::vector<std::uint32_t> root_triangle, std::vector<double> root_distance,
                        std::uint32_t first_strand, double tolerance)
{
    std::sort(domain.begin(), domain.end());
    domain.erase(std::unique(domain.begin(), domain.end()), domain.end());
    std::vector<std::uint32_t> counts(domain.size(), 0);
    std::map<std::uint32_t, std::uint32_t> others;
    RootDensityMap map;
    for (std::size_t k = 0; k < root_triangle.size(); ++k)
    {
        const std::uint32_t t = root_triangle[k];
        if (t == no_root_triangle)
            continue;
        ++map.roots;
        const auto it = std::lower_bound(domain.begin(), domain.end(), t);
        if (it != domain.end() && *it == t)
            ++counts[static_cast<std::size_t>(it - domain.begin())];
        else
            ++others[t];
        const double d = root_distance[k];
        map.max_root_distance = std::max(map.max_root_distance, d);
        if (d > tolerance)
            map.off_scalp_strands.push_back(first_strand + static_cast<std::uint32_t>(k));
    }
    const double cm2 = cm2_per_unit2(head);
    auto entry = [&](std::uint32_t t, std::uint32_t n) {
        TriangleRoots e;
        e.triangle = t;
        e.roots = n;
        e.area_cm2 = head.triangle_areas()[t] * cm2;
        e.density = e.area_cm2 > 0.0 ? n / e.area_cm2 : 0.0;
        return e;
    };
    map.triangles.reserve(domain.size() + others.size());
    auto other = others.begin();
    for (std::size_t k = 0; k < domain.size(); ++k)
    {
        for (; other != others.end() && other->first < domain[k]; ++other)
            map.triangles.push_back(entry(other->first, other->second));
        map.triangles.push_back(entry(domain[k], counts[k]));
        map.domain_area_cm2 += map.triangles.back().area_cm2;
    }
    for (; other != others.end(); ++other)
        map.triangles.push_back(entry(other->first, other->second));
    map.root_triangle = std::move(root_triangle);
    map.root_distance = std::move(root_distance);
    return map;
}

double off_scalp_tolerance(const Head& head, const StatisticsOptions& options)
{
    return options.off_scalp_tolerance_cm / head.units().cm_per_unit;
}

// ---- matching generated strands to their document ----

struct WispMatch
{
    const Wisp* wisp{nullptr};
    const HairStrands::WispRange* range{nullptr};
    KeyStrand key;
    double area{0.0}; // head units squared
    std::uint64_t seed{0};
};

std::uint64_t seed_of(const StyleDocument& doc, const StatisticsOptions& options)
{
    return options.seed ? *options.seed : doc.seed;
}

// Checks one wisp's strands against the document: count, key length, point counts.
WispMatch match_wisp(const Wisp& wisp, const HairStrands::WispRange& range, const Head& head,
                     const HairStrands& strands, std::uint64_t seed)
{
    WispMatch m;
    m.wisp = &wisp;
    m.range = &range;
    m.seed = seed;
    const std::string label = wisp_label(wisp);
    for (std::size_t i = 0; i < wisp.triangles.size(); ++i)
    {
        const std::uint32_t t = wisp.triangles[i];
        if (t >= head.mesh().triangle_count())
            throw InvalidInputException(
                label + ": triangles[" + std::to_string(i) + "] = " + std::to_string(t) +
                " is out of range (the head has " + std::to_string(head.mesh().triangle_count()) +
                " triangles)");
        m.area += head.triangle_areas()[t];
    }
    const std::uint32_t full = wisp_strand_count(wisp, head, seed);
    if (range.strand_count > full)
        throw InvalidInputException("strands do not match the document: " + label + " has " +
                                    std::to_string(range.strand_count) +
                                    " strands, the document gives it " + std::to_string(full) +
                                    " with seed " + std::to_string(seed) +
                                    " (generated from another document or seed?)");
    m.key = build_key_strand(wisp, head);
    const double k = m.key.length;
    if (!(std::abs(range.key_length - k) <= 1e-9 * k))
        throw InvalidInputException("strands do not match the document: " + label +
                                    " has a key strand " + format_significant(range.key_length, 9) +
                                    " long in the strands and " + format_significant(k, 9) +
                                    " in the document");
    const std::size_t samples = m.key.curve.positions.size();
    for (std::uint32_t s = range.first_strand; s < range.first_strand + range.strand_count; ++s)
        if (strands.strand_size(s) > samples)
            throw InvalidInputException(
                "strands do not match the document: strand " + std::to_string(s) + " (member " +
                std::to_string(s - range.first_strand) + " of " + label + ") has " +
                std::to_string(strands.strand_size(s)) + " points, more than the " +
                std::to_string(samples) + " samples of its key strand");
    return m;
}

void check_generated(const HairStrands& strands, const StatisticsOptions& options)
{
    validate_statistics_options(options);
    check_strand_layout(strands);
    check_length_count(strands);
}

WispMatch match_one(const StyleDocument& doc, const Head& head, const HairStrands& strands,
                    std::uint32_t wisp_id, const StatisticsOptions& options)
{
    check_generated(strands, options);
    const Wisp* wisp = doc.find_wisp(wisp_id);
    if (!wisp)
        throw InvalidInputException("the document has no wisp with id " + std::to_string(wisp_id));
    const auto range =
        std::find_if(strands.wisps.begin(), strands.wisps.end(),
                     [&](const HairStrands::WispRange& r) { return r.wisp_id == wisp_id; });
    if (range == strands.wisps.end())
        throw InvalidInputException(
            "strands do not match the document: the strands have no wisp with id " +
            std::to_string(wisp_id) + " (" + wisp_label(*wisp) + ")");
    return match_wisp(*wisp, *range, head, strands, seed_of(doc, options));
}

std::vector<WispMatch> match_style(const StyleDocument& doc, const Head& head,
                                   const HairStrands& strands, const StatisticsOptions& options)
{
    check_generated(strands, options);
    if (strands.wisps.size() != doc.wisps.size())
        throw InvalidInputException("strands do not match the document: the strands hold " +
                                    std::to_string(strands.wisps.size()) + " wisps, the document " +
                                    std::to_string(doc.wisps.size()));
    for (std::size_t w = 0; w < doc.wisps.size(); ++w)
        if (strands.wisps[w].wisp_id != doc.wisps[w].id)
            throw InvalidInputException("strands do not match the document: the strands' wisps[" +
                                        std::to_string(w) + "] has id " +
                                        std::to_string(strands.wisps[w].wisp_id) +
                                        " where the document has " + wisp_label(doc.wisps[w]));
    std::vector<WispMatch> matches(doc.wisps.size());
    const std::uint64_t seed = seed_of(doc, options);
    tbb::parallel_for(std::size_t{0}, doc.wisps.size(), [&](std::size_t w) {
        matches[w] = match_wisp(doc.wisps[w], strands.wisps[w], head, strands, seed);
    });
    return matches;
}

// ---- per-wisp figures from a match ----

DensityFigures density_of(const WispMatch& m, const Head& head)
{
    DensityFigures d;
    d.strand_count = m.range->strand_count;
    d.area = m.area;
    d.area_cm2 = m.area * cm2_per_unit2(head);
    d.requested_density = m.wisp->params.density;
    d.expected_strand_count = d.requested_density * d.area_cm2;
    d.achieved_density = d.area_cm2 > 0.0 ? static_cast<double>(d.strand_count) / d.area_cm2 : 0.0;
    return d;
}

TruncatedNormal model_of(const WispMatch& m)
{
    return requested_length_distribution(m.wisp->params, m.range->key_length);
}

Histogram length_histogram_of(const WispMatch& m, const HairStrands& strands, int bins)
{
    const TruncatedNormal model = model_of(m);
    Histogram h = make_histogram(model.lower, model.upper, bins);
    add_lengths(h, strands, wisp_strands(*m.range));
    add_expected_counts(h, model, m.range->strand_count, 1.0);
    return h;
}

OffsetMoments offsets_of(const WispMatch& m, const HairStrands& strands)
{
    const std::size_t cps = m.wisp->control_points.size();
    const std::vector<glm::dvec3>& key = m.key.curve.positions;
    // member_samples_per_segment: the key strand's samples per segment.
    const std::size_t sps = cps > 1 ? (key.size() - 1) / (cps - 1) : 1;
    OffsetMoments out;
    out.key_distance.resize(cps);
    out.offset.resize(cps);
    for (std::uint32_t s = m.range->first_strand; s < m.range->first_strand + m.range->strand_count;
         ++s)
    {
        const std::size_t size = strands.strand_size(s);
        if (size == 0)
            continue;
        const glm::dvec3 p0 = point_of(strands, s, 0);
        for (std::size_t i = 0; i < cps && i * sps + 1 < size; ++i)
        {
            const std::size_t j = i * sps;
            const glm::dvec3 p = point_of(strands, s, j);
            out.key_distance[i].add(glm::length(p - key[j]));
            out.offset[i].add(i == 0 ? 0.0 : glm::length((p - p0) - (key[j] - key[0])));
        }
    }
    return out;
}

// Sums behind ShapeFigures (head units), mergeable over wisps.
struct ShapeMoments
{
    std::uint64_t members{0}, points{0};
    double e2{0.0};    // sum |e|^2
    double frizz{0.0}; // sum |e|^2 / f^2 over f >= 0.25
    std::uint64_t frizz_points{0};
    double residual_angle{0.0}, residual_arc{0.0}; // turns of e
    double offset_angle{0.0}, offset_arc{0.0};     // turns of q
    double tip_distance{0.0}, mid_distance{0.0};

    void merge(const ShapeMoments& o)
    {
        members += o.members;
        points += o.points;
        e2 += o.e2;
        frizz += o.frizz;
        frizz_points += o.frizz_points;
        residual_angle += o.residual_angle;
        residual_arc += o.residual_arc;
        offset_angle += o.offset_angle;
        offset_arc += o.offset_arc;
        tip_distance += o.tip_distance;
        mid_distance += o.mid_distance;
    }

    ShapeFigures figures(double cm_per_unit) const
    {
        constexpr double two_pi = 6.283185307179586;
        ShapeFigures f;
        f.members = members;
        f.points = points;
        if (points > 0)
        {
            f.residual_rms = std::sqrt(e2 / static_cast<double>(points)) * cm_per_unit;
            f.curl_radius = f.residual_rms;
            f.wave_amplitude = std::sqrt(2.0) * f.residual_rms;
        }
        if (residual_angle != 0.0)
            f.curl_pitch = two_pi * residual_arc / std::abs(residual_angle) * cm_per_unit;
        if (frizz_points > 0)
            f.frizz_amplitude = std::sqrt(frizz / static_cast<double>(frizz_points)) * cm_per_unit;
        if (offset_arc > 0.0)
            f.twist = offset_angle / (two_pi * offset_arc) / cm_per_unit;
        if (mid_distance > 0.0)
            f.clump_ratio = tip_distance / mid_distance;
        return f;
    }
};

// The signed angle from 2D vector a to b, in (-pi, pi].
double turn_between(double ax, double ay, double bx, double by)
{
    return std::atan2(ax * by - ay * bx, ax * bx + ay * by);
}

ShapeMoments shape_of(const WispMatch& m, const HairStrands& strands)
{
    const std::size_t cps = m.wisp->control_points.size();
    const std::vector<glm::dvec3>& key = m.key.curve.positions;
    const std::vector<double>& arc = m.key.curve.arc_length;
    const std::vector<Frame>& frames = m.key.frames;
    const std::size_t sps = cps > 1 ? (key.size() - 1) / (cps - 1) : 1;
    const double length = m.key.length;
    ShapeMoments out;
    std::vector<double> qn, qb, ss;
    for (std::uint32_t s = m.range->first_strand; s < m.range->first_strand + m.range->strand_count;
         ++s)
    {
        const std::size_t size = strands.strand_size(s);
        if (size < 3)
            continue;
        // Clump: across-key distance at the last point before the tip and halfway to it.
        const auto across = [&](std::size_t j) {
            const glm::dvec3 r = point_of(strands, s, j) - key[j];
            const double a = glm::dot(r, frames[j].normal), b = glm::dot(r, frames[j].binormal);
            return std::sqrt(a * a + b * b);
        };
        const std::size_t tip = size - 2;
        const double tip_d = across(tip), mid_d = across(tip / 2);

        const glm::dvec3 p0 = point_of(strands, s, 0);
        qn.clear();
        qb.clear();
        ss.clear();
        for (std::size_t j = sps; j + 1 < size; ++j)
        {
            const glm::dvec3 v = (point_of(strands, s, j) - p0) - (key[j] - key[0]);
            qn.push_back(glm::dot(v, frames[j].normal));
            qb.push_back(glm::dot(v, frames[j].binormal));
            ss.push_back(arc[j]);
        }
        const std::size_t n = ss.size();
        if (n < 4)
            continue;
        ++out.members;
        out.tip_distance += tip_d;
        out.mid_distance += mid_d;
        // Least-squares lines q = A + B s, per component.
        double ms = 0.0, mn = 0.0, mb = 0.0;
        for (std::size_t k = 0; k < n; ++k)
        {
            ms += ss[k];
            mn += qn[k];
            mb += qb[k];
        }
        ms /= static_cast<double>(n);
        mn /= static_cast<double>(n);
        mb /= static_cast<double>(n);
        double sxx = 0.0, sxn = 0.0, sxb = 0.0;
        for (std::size_t k = 0; k < n; ++k)
        {
            const double dx = ss[k] - ms;
            sxx += dx * dx;
            sxn += dx * (qn[k] - mn);
            sxb += dx * (qb[k] - mb);
        }
        const double bn = sxx > 0.0 ? sxn / sxx : 0.0, bb = sxx > 0.0 ? sxb / sxx : 0.0;
        double pen = 0.0, peb = 0.0;
        for (std::size_t k = 0; k < n; ++k)
        {
            const double en = qn[k] - (mn + bn * (ss[k] - ms));
            const double eb = qb[k] - (mb + bb * (ss[k] - ms));
            out.e2 += en * en + eb * eb;
            ++out.points;
            const double f = ss[k] / length;
            if (f >= 0.25)
            {
                out.frizz += (en * en + eb * eb) / (f * f);
                ++out.frizz_points;
            }
            if (k > 0)
            {
                const double ds = ss[k] - ss[k - 1];
                if ((pen != 0.0 || peb != 0.0) && (en != 0.0 || eb != 0.0))
                {
                    out.residual_angle += turn_between(pen, peb, en, eb);
                    out.residual_arc += ds;
                }
                if ((qn[k - 1] != 0.0 || qb[k - 1] != 0.0) && (qn[k] != 0.0 || qb[k] != 0.0))
                {
                    out.offset_angle += turn_between(qn[k - 1], qb[k - 1], qn[k], qb[k]);
                    out.offset_arc += ds;
                }
            }
            pen = en;
            peb = eb;
        }
    }
    return out;
}

// Per-strand root attribution of one wisp by replaying its root draws.
struct WispRoots
{
    std::vector<std::uint32_t> triangle;
    std::vector<double> distance;
};

WispRoots roots_of(const WispMatch& m, const Head& head, const HairStrands& strands)
{
    const std::vector<RootSample> roots =
        member_roots(*m.wisp, head, m.seed, m.range->strand_count);
    WispRoots out;
    out.triangle.resize(roots.size());
    out.distance.resize(roots.size());
    for (std::uint32_t k = 0; k < roots.size(); ++k)
    {
        const std::uint32_t s = m.range->first_strand + k;
        if (strands.strand_size(s) == 0)
        {
            out.triangle[k] = no_root_triangle;
            out.distance[k] = statistics_nan;
            continue;
        }
        const glm::dvec3 p0 = point_of(strands, s, 0);
        const double d = glm::length(p0 - roots[k].position);
        // The first point is float(key root) + float(root - key root), rounded once more.
        const double rounding =
            8.0 * FLT_EPSILON * (max_abs(m.key.curve.positions[0]) + max_abs(roots[k].position));
        if (!(d <= rounding))
            throw InvalidInputException(
                "strands do not match the document: strand " + std::to_string(s) + " (member " +
                std::to_string(k) + " of " + wisp_label(*m.wisp) + ") starts " +
                format_significant(d, 9) +
                " head units from the root the document draws for it with seed " +
                std::to_string(m.seed) + " (generated from another document or seed?)");
        out.triangle[k] = roots[k].triangle;
        out.distance[k] = d;
    }
    return out;
}

RootDensityMap wisp_map_of(const WispMatch& m, const Head& head, WispRoots roots, double tolerance)
{
    return make_map(head, m.wisp->triangles, std::move(roots.triangle), std::move(roots.distance),
                    m.range->first_strand, tolerance);
}

RootDensityMap style_map_of(const std::vector<WispMatch>& matches, const Head& head,
                            const std::vector<WispRoots>& roots, std::uint32_t strand_count,
                            double tolerance)
{
    std::vector<std::uint32_t> domain = head.scalp_triangles();
    std::vector<std::uint32_t> triangle;
    std::vector<double> distance;
    triangle.reserve(strand_count);
    distance.reserve(strand_count);
    for (std::size_t w = 0; w < matches.size(); ++w)
    {
        domain.insert(domain.end(), matches[w].wisp->triangles.begin(),
                      matches[w].wisp->triangles.end());
        triangle.insert(triangle.end(), roots[w].triangle.begin(), roots[w].triangle.end());
        distance.insert(distance.end(), roots[w].distance.begin(), roots[w].distance.end());
    }
    return make_map(head, std::move(domain), std::move(triangle), std::move(distance), 0,
                    tolerance);
}

DensityFigures pooled_density(const std::vector<WispMatch>& matches, const Head& head)
{
    DensityFigures d;
    for (const WispMatch& m : matches)
    {
        const DensityFigures w = density_of(m, head);
        d.strand_count += w.strand_count;
        d.area += w.area;
        d.area_cm2 += w.area_cm2;
        d.expected_strand_count += w.expected_strand_count;
    }
    if (d.area_cm2 > 0.0)
    {
        d.requested_density = d.expected_strand_count / d.area_cm2;
        d.achieved_density = static_cast<double>(d.strand_count) / d.area_cm2;
    }
    return d;
}

Histogram pooled_histogram(const std::vector<WispMatch>& matches, const HairStrands& strands,
                           int bins)
{
    Histogram h = relative_length_histogram(strands, 0.90, 1.00, bins);
    h.expected.assign(h.counts.size(), 0.0);
    for (const WispMatch& m : matches)
        add_expected_counts(h, model_of(m), m.range->strand_count, m.range->key_length);
    return h;
}

// The relative model of a wisp: L / K ~ N(0.95, length_sd^2) truncated to [0.90, 1.00]; the
// same for every K, so wisps pool by their length_sd.
TruncatedNormal relative_model_of(const WispMatch& m)
{
    return requested_length_distribution(m.wisp->params, 1.0);
}

KolmogorovSmirnovFit length_ks_of(const WispMatch& m, const HairStrands& strands)
{
    const TruncatedNormal model = model_of(m);
    if (!(model.sd > 0.0))
        return {};
    std::vector<double> values;
    values.reserve(m.range->strand_count);
    for (std::uint32_t s = m.range->first_strand; s < m.range->first_strand + m.range->strand_count;
         ++s)
        values.push_back(strands.lengths[s]);
    return ks_fit(std::move(values), [&](double x) { return model.probability(model.lower, x); });
}

KolmogorovSmirnovFit pooled_ks(const std::vector<WispMatch>& matches, const HairStrands& strands)
{
    // Mixture weights per distinct length_sd: the strands of the wisps that have it.
    std::vector<std::pair<TruncatedNormal, double>> parts;
    std::vector<double> values;
    double total = 0.0;
    for (const WispMatch& m : matches)
    {
        const TruncatedNormal model = relative_model_of(m);
        if (!(model.sd > 0.0) || m.range->strand_count == 0)
            continue;
        auto it = std::find_if(parts.begin(), parts.end(),
                               [&](const auto& p) { return p.first.sd == model.sd; });
        if (it == parts.end())
            it = parts.insert(parts.end(), {model, 0.0});
        it->second += m.range->strand_count;
        total += m.range->strand_count;
        for (std::uint32_t s = m.range->first_strand;
             s < m.range->first_strand + m.range->strand_count; ++s)
            values.push_back(strands.lengths[s] / m.range->key_length);
    }
    return ks_fit(std::move(values), [&](double x) {
        double f = 0.0;
        for (const auto& [model, n] : parts)
            f += n * model.probability(model.lower, x);
        return f / total;
    });
}

} // namespace

// ---------------------------------------------------------------------------------------------

StrandSpan all_strands(const HairStrands& strands)
{
    return {0, static_cast<std::uint32_t>(strands.strand_count())};
}

StrandSpan wisp_strands(const HairStrands::WispRange& range)
{
    return {range.first_strand, range.strand_count};
}

double Histogram::bin_lower(int i) const
{
    return lower + (upper - lower) * static_cast<double>(i) / static_cast<double>(bins());
}

double Histogram::bin_upper(int i) const
{
    return i + 1 >= bins() ? upper : bin_lower(i + 1);
}

int Histogram::bin_of(double value) const
{
    const int n = bins();
    const double slack = 8.0 * FLT_EPSILON * std::max(std::abs(lower), std::abs(upper));
    if (std::isnan(value) || value < lower - slack)
        return -1;
    if (value > upper + slack)
        return n;
    const double x = (value - lower) / (upper - lower) * static_cast<double>(n);
    return std::clamp(static_cast<int>(std::floor(x)), 0, n - 1);
}

void Histogram::add(double value)
{
    const int b = bin_of(value);
    if (b < 0)
        ++below;
    else if (b >= bins())
        ++above;
    else
        ++counts[static_cast<std::size_t>(b)];
}

Histogram make_histogram(double lower, double upper, int bins)
{
    if (bins < 1 || bins > max_histogram_bins)
        throw InvalidInputException("histogram: bins must be in [1, " +
                                    std::to_string(max_histogram_bins) + "], got " +
                                    std::to_string(bins));
    if (!std::isfinite(lower) || !std::isfinite(upper) || !(lower < upper))
        throw InvalidInputException("histogram: range [" + format_significant(lower, 9) + ", " +
                                    format_significant(upper, 9) +
                                    "] must be finite with lower < upper");
    Histogram h;
    h.lower = lower;
    h.upper = upper;
    h.counts.assign(static_cast<std::size_t>(bins), 0);
    return h;
}

double TruncatedNormal::probability(double a, double b) const
{
    a = std::max(a, lower);
    b = std::min(b, upper);
    if (!(sd > 0.0))
        return a <= mean && mean <= b ? 1.0 : 0.0;
    if (!(a < b))
        return 0.0;
    // Phi(zb) - Phi(za) from the tail each end lies in, so that neither is a difference of two
    // numbers close to 1.
    const auto mass = [](double za, double zb) {
        const double r = 1.0 / std::sqrt(2.0);
        if (za >= 0.0)
            return 0.5 * (std::erfc(za * r) - std::erfc(zb * r));
        if (zb <= 0.0)
            return 0.5 * (std::erfc(-zb * r) - std::erfc(-za * r));
        return 1.0 - 0.5 * std::erfc(zb * r) - 0.5 * std::erfc(-za * r);
    };
    const double total = mass((lower - mean) / sd, (upper - mean) / sd);
    if (!(total > 0.0))
        return 0.0;
    return mass((a - mean) / sd, (b - mean) / sd) / total;
}

TruncatedNormal requested_length_distribution(const DistributionParams& params, double key_length)
{
    // As wisp_generator.cpp draws it: truncated_normal(0.95 K, length_sd K, 0.05 K).
    TruncatedNormal t;
    t.mean = 0.95 * key_length;
    t.sd = params.length_sd * key_length;
    const double half_width = 0.05 * key_length;
    t.lower = t.mean - half_width;
    t.upper = t.mean + half_width;
    return t;
}

void add_expected_counts(Histogram& h, const TruncatedNormal& model, double n, double scale)
{
    if (!(n >= 0.0) || !std::isfinite(n))
        throw InvalidInputException(
            "expected counts: the number of draws must be finite and >= 0, got " +
            format_significant(n, 9));
    if (!(scale > 0.0) || !std::isfinite(scale))
        throw InvalidInputException("expected counts: scale must be finite and > 0, got " +
                                    format_significant(scale, 9));
    if (h.expected.empty())
        h.expected.assign(h.counts.size(), 0.0);
    if (h.expected.size() != h.counts.size())
        throw InvalidInputException("expected counts: the histogram has " +
                                    std::to_string(h.counts.size()) + " bins but " +
                                    std::to_string(h.expected.size()) + " expected counts");
    if (!(model.sd > 0.0))
    {
        const int b = h.bin_of(static_cast<double>(static_cast<float>(model.mean)) / scale);
        if (b >= 0 && b < h.bins())
            h.expected[static_cast<std::size_t>(b)] += n;
        return;
    }
    for (int i = 0; i < h.bins(); ++i)
        h.expected[static_cast<std::size_t>(i)] +=
            n * model.probability(scale * h.bin_lower(i), scale * h.bin_upper(i));
}

double kolmogorov_upper_tail(double lambda)
{
    if (!(lambda > 0.18))
        return 1.0;
    // Alternating series; at lambda > 0.18 its terms fall below 1e-16 of the sum within 100 terms.
    double sum = 0.0, sign = 1.0;
    for (int k = 1; k <= 100; ++k)
    {
        const double term = std::exp(-2.0 * k * k * lambda * lambda);
        sum += sign * term;
        if (term < 1e-17 * sum)
            break;
        sign = -sign;
    }
    return std::clamp(2.0 * sum, 0.0, 1.0);
}

KolmogorovSmirnovFit ks_fit(std::vector<double> values, const std::function<double(double)>& cdf)
{
    KolmogorovSmirnovFit fit;
    for (std::size_t i = 0; i < values.size(); ++i)
        if (!std::isfinite(values[i]))
            throw InvalidInputException("Kolmogorov-Smirnov test: value " + std::to_string(i) +
                                        " is not finite");
    if (values.empty())
        return fit;
    std::sort(values.begin(), values.end());
    const double n = static_cast<double>(values.size());
    double d = 0.0;
    for (std::size_t i = 0; i < values.size(); ++i)
    {
        const double f = cdf(values[i]);
        d = std::max({d, static_cast<double>(i + 1) / n - f, f - static_cast<double>(i) / n});
    }
    fit.count = values.size();
    fit.statistic = d;
    const double root = std::sqrt(n);
    fit.p_value = kolmogorov_upper_tail((root + 0.12 + 0.11 / root) * d);
    return fit;
}

GoodnessOfFit chi_square_fit(const Histogram& h, double min_expected)
{
    if (h.expected.size() != h.counts.size())
        throw InvalidInputException("chi-square: the histogram has " +
                                    std::to_string(h.counts.size()) + " bins but " +
                                    std::to_string(h.expected.size()) + " expected counts");
    if (!(min_expected > 0.0) || !std::isfinite(min_expected))
        throw InvalidInputException("chi-square: min_expected must be finite and > 0, got " +
                                    format_significant(min_expected, 9));
    struct Group
    {
        double observed{0.0}, expected{0.0};
    };
    std::vector<Group> groups;
    Group current;
    bool open = false;
    for (std::size_t i = 0; i < h.counts.size(); ++i)
    {
        current.observed += static_cast<double>(h.counts[i]);
        current.expected += h.expected[i];
        open = true;
        if (current.expected >= min_expected)
        {
            groups.push_back(current);
            current = {};
            open = false;
        }
    }
    if (open)
    {
        if (groups.empty())
        {
            if (current.expected > 0.0)
                groups.push_back(current);
        }
        else
        {
            groups.back().observed += current.observed;
            groups.back().expected += current.expected;
        }
    }
    GoodnessOfFit fit;
    fit.groups = static_cast<int>(groups.size());
    if (groups.size() < 2)
        return fit;
    groups.front().observed += static_cast<double>(h.below);
    groups.back().observed += static_cast<double>(h.above);
    for (const Group& g : groups)
        fit.chi_square += (g.observed - g.expected) * (g.observed - g.expected) / g.expected;
    fit.degrees_of_freedom = fit.groups - 1;
    fit.p_value = boost::math::gamma_q(0.5 * fit.degrees_of_freedom, 0.5 * fit.chi_square);
    return fit;
}

LinearFit fit_offset_growth(const OffsetProfile& profile)
{
    // Weighted least squares of mean_i on x = i - 1, weights = counts.
    double sw = 0.0, sx = 0.0, sy = 0.0;
    LinearFit fit;
    for (std::size_t i = 1; i < profile.offset.size(); ++i)
    {
        const SampleStatistics& s = profile.offset[i];
        if (s.count == 0)
            continue;
        const double w = static_cast<double>(s.count);
        sw += w;
        sx += w * static_cast<double>(i - 1);
        sy += w * s.mean;
        ++fit.points;
    }
    if (fit.points < 2)
        return fit;
    const double mx = sx / sw, my = sy / sw;
    double sxx = 0.0, sxy = 0.0;
    for (std::size_t i = 1; i < profile.offset.size(); ++i)
    {
        const SampleStatistics& s = profile.offset[i];
        if (s.count == 0)
            continue;
        const double w = static_cast<double>(s.count);
        const double dx = static_cast<double>(i - 1) - mx;
        sxx += w * dx * dx;
        sxy += w * dx * (s.mean - my);
    }
    fit.slope = sxy / sxx;
    fit.intercept = my - fit.slope * mx;
    return fit;
}

void validate_statistics_options(const StatisticsOptions& options)
{
    if (options.bins < 1 || options.bins > max_histogram_bins)
        throw InvalidInputException("statistics options: bins must be in [1, " +
                                    std::to_string(max_histogram_bins) + "], got " +
                                    std::to_string(options.bins));
    if (!(options.min_expected > 0.0) || !std::isfinite(options.min_expected))
        throw InvalidInputException(
            "statistics options: min_expected must be finite and > 0, got " +
            format_significant(options.min_expected, 9));
    if (!(options.off_scalp_tolerance_cm >= 0.0) || !std::isfinite(options.off_scalp_tolerance_cm))
        throw InvalidInputException(
            "statistics options: off_scalp_tolerance_cm must be finite and >= 0, got " +
            format_significant(options.off_scalp_tolerance_cm, 9));
}

// ---- figures of any hair ----

SampleStatistics length_statistics(const HairStrands& strands, StrandSpan span)
{
    check_lengths(strands);
    check_span(strands, span);
    return length_moments(strands, span).statistics();
}

Histogram length_histogram(const HairStrands& strands, StrandSpan span, double lower, double upper,
                           int bins)
{
    check_lengths(strands);
    check_span(strands, span);
    Histogram h = make_histogram(lower, upper, bins);
    add_lengths(h, strands, span);
    return h;
}

namespace {

// Calls f(strand, K) for every strand, K its wisp's key length, after the checks.
template <class F>
void for_each_relative(const HairStrands& strands, F&& f)
{
    check_strand_layout(strands);
    check_length_count(strands);
    for (std::size_t w = 0; w < strands.wisps.size(); ++w)
    {
        const HairStrands::WispRange& r = strands.wisps[w];
        if (r.strand_count == 0)
            continue;
        if (!(r.key_length > 0.0) || !std::isfinite(r.key_length))
            throw InvalidInputException("hair strands: wisps[" + std::to_string(w) + "] (id " +
                                        std::to_string(r.wisp_id) + ") has key_length " +
                                        format_significant(r.key_length, 9) +
                                        "; relative lengths need a positive key length");
        for (std::uint32_t s = r.first_strand; s < r.first_strand + r.strand_count; ++s)
            f(s, r.key_length);
    }
}

} // namespace

SampleStatistics relative_length_statistics(const HairStrands& strands)
{
    Moments m;
    for_each_relative(strands, [&](std::uint32_t s, double k) { m.add(strands.lengths[s] / k); });
    return m.statistics();
}

Histogram relative_length_histogram(const HairStrands& strands, double lower, double upper,
                                    int bins)
{
    Histogram h = make_histogram(lower, upper, bins);
    for_each_relative(strands, [&](std::uint32_t s, double k) { h.add(strands.lengths[s] / k); });
    return h;
}

RootDensityMap root_density_map(const HairStrands& strands, const Head& head, StrandSpan span,
                                const StatisticsOptions& options)
{
    check_strand_offsets(strands);
    check_span(strands, span);
    validate_statistics_options(options);
    std::vector<std::uint32_t> triangle(span.count, no_root_triangle);
    std::vector<double> distance(span.count, statistics_nan);
    for (std::uint32_t k = 0; k < span.count; ++k)
    {
        const std::uint32_t s = span.first + k;
        if (strands.strand_size(s) == 0)
            continue;
        const glm::dvec3 p = point_of(strands, s, 0);
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw InvalidInputException("hair strands: strand " + std::to_string(s) +
                                        " has a root that is not finite");
    }
    tbb::parallel_for(std::uint32_t{0}, span.count, [&](std::uint32_t k) {
        const std::uint32_t s = span.first + k;
        if (strands.strand_size(s) == 0)
            return;
        const glm::dvec3 p = point_of(strands, s, 0);
        const SurfacePoint q = head.closest_scalp_point(p);
        triangle[k] = q.triangle;
        distance[k] = glm::length(p - q.position);
    });
    return make_map(head, head.scalp_triangles(), std::move(triangle), std::move(distance),
                    span.first, off_scalp_tolerance(head, options));
}

// ---- figures of generated hair ----

DensityFigures wisp_density(const StyleDocument& doc, const Head& head, const HairStrands& strands,
                            std::uint32_t wisp_id, const StatisticsOptions& options)
{
    return density_of(match_one(doc, head, strands, wisp_id, options), head);
}

DensityFigures style_density(const StyleDocument& doc, const Head& head, const HairStrands& strands,
                             const StatisticsOptions& options)
{
    return pooled_density(match_style(doc, head, strands, options), head);
}

SampleStatistics key_length_statistics(const StyleDocument& doc, const Head& head)
{
    std::vector<double> lengths(doc.wisps.size());
    tbb::parallel_for(std::size_t{0}, doc.wisps.size(), [&](std::size_t w) {
        lengths[w] = build_key_strand(doc.wisps[w], head).length;
    });
    Moments m;
    for (double k : lengths)
        m.add(k);
    return m.statistics();
}

Histogram wisp_length_histogram(const StyleDocument& doc, const Head& head,
                                const HairStrands& strands, std::uint32_t wisp_id,
                                const StatisticsOptions& options)
{
    return length_histogram_of(match_one(doc, head, strands, wisp_id, options), strands,
                               options.bins);
}

Histogram style_length_histogram(const StyleDocument& doc, const Head& head,
                                 const HairStrands& strands, const StatisticsOptions& options)
{
    return pooled_histogram(match_style(doc, head, strands, options), strands, options.bins);
}

OffsetProfile wisp_offset_profile(const StyleDocument& doc, const Head& head,
                                  const HairStrands& strands, std::uint32_t wisp_id,
                                  const StatisticsOptions& options)
{
    return offsets_of(match_one(doc, head, strands, wisp_id, options), strands).profile();
}

OffsetProfile style_offset_profile(const StyleDocument& doc, const Head& head,
                                   const HairStrands& strands, const StatisticsOptions& options)
{
    const std::vector<WispMatch> matches = match_style(doc, head, strands, options);
    std::vector<OffsetMoments> per_wisp(matches.size());
    tbb::parallel_for(std::size_t{0}, matches.size(),
                      [&](std::size_t w) { per_wisp[w] = offsets_of(matches[w], strands); });
    OffsetMoments pooled;
    for (const OffsetMoments& o : per_wisp)
        pooled.merge(o);
    return pooled.profile();
}

ShapeFigures wisp_shape_figures(const StyleDocument& doc, const Head& head,
                                const HairStrands& strands, std::uint32_t wisp_id,
                                const StatisticsOptions& options)
{
    return shape_of(match_one(doc, head, strands, wisp_id, options), strands)
        .figures(head.units().cm_per_unit);
}

ShapeFigures style_shape_figures(const StyleDocument& doc, const Head& head,
                                 const HairStrands& strands, const StatisticsOptions& options)
{
    const std::vector<WispMatch> matches = match_style(doc, head, strands, options);
    std::vector<ShapeMoments> per_wisp(matches.size());
    tbb::parallel_for(std::size_t{0}, matches.size(),
                      [&](std::size_t w) { per_wisp[w] = shape_of(matches[w], strands); });
    ShapeMoments pooled;
    for (const ShapeMoments& o : per_wisp)
        pooled.merge(o);
    return pooled.figures(head.units().cm_per_unit);
}

RootDensityMap wisp_root_density_map(const StyleDocument& doc, const Head& head,
                                     const HairStrands& strands, std::uint32_t wisp_id,
                                     const StatisticsOptions& options)
{
    const WispMatch m = match_one(doc, head, strands, wisp_id, options);
    return wisp_map_of(m, head, roots_of(m, head, strands), off_scalp_tolerance(head, options));
}

RootDensityMap style_root_density_map(const StyleDocument& doc, const Head& head,
                                      const HairStrands& strands, const StatisticsOptions& options)
{
    const std::vector<WispMatch> matches = match_style(doc, head, strands, options);
    std::vector<WispRoots> roots(matches.size());
    tbb::parallel_for(std::size_t{0}, matches.size(),
                      [&](std::size_t w) { roots[w] = roots_of(matches[w], head, strands); });
    return style_map_of(matches, head, roots, static_cast<std::uint32_t>(strands.strand_count()),
                        off_scalp_tolerance(head, options));
}

namespace {

// The bundle's lengths, measured in head units, in cm (what users see and files hold).
void lengths_in_cm(WispStatistics& w, double cm_per_unit)
{
    w.key_length *= cm_per_unit;
    detail::lengths_to_cm(w.length, cm_per_unit);
    detail::lengths_to_cm(w.length_histogram, cm_per_unit);
    detail::lengths_to_cm(w.offsets, cm_per_unit);
    detail::lengths_to_cm(w.offset_growth_fit, cm_per_unit);
    detail::lengths_to_cm(w.root_density, cm_per_unit);
}

WispStatistics wisp_statistics_of(const WispMatch& m, const Head& head, const HairStrands& strands,
                                  const StatisticsOptions& options, OffsetMoments& offsets,
                                  WispRoots& roots, ShapeMoments& shape)
{
    WispStatistics w;
    w.wisp_id = m.wisp->id;
    w.name = m.wisp->name;
    w.params = m.wisp->params;
    w.first_strand = m.range->first_strand;
    w.density = density_of(m, head);
    w.key_length = m.range->key_length;
    w.length = length_moments(strands, wisp_strands(*m.range)).statistics();
    w.length_histogram = length_histogram_of(m, strands, options.bins);
    w.length_fit = chi_square_fit(w.length_histogram, options.min_expected);
    w.length_ks = length_ks_of(m, strands);
    offsets = offsets_of(m, strands);
    w.offsets = offsets.profile();
    w.offset_growth_fit = fit_offset_growth(w.offsets);
    roots = roots_of(m, head, strands);
    w.root_density = wisp_map_of(m, head, roots, off_scalp_tolerance(head, options));
    shape = shape_of(m, strands);
    w.shape = shape.figures(head.units().cm_per_unit); // in cm already
    w.points_pushed = m.range->points_pushed;
    w.max_push_cm = m.range->max_push * head.units().cm_per_unit;
    lengths_in_cm(w, head.units().cm_per_unit);
    return w;
}

} // namespace

WispStatistics wisp_statistics(const StyleDocument& doc, const Head& head,
                               const HairStrands& strands, std::uint32_t wisp_id,
                               const StatisticsOptions& options)
{
    const WispMatch m = match_one(doc, head, strands, wisp_id, options);
    OffsetMoments offsets;
    WispRoots roots;
    ShapeMoments shape;
    return wisp_statistics_of(m, head, strands, options, offsets, roots, shape);
}

StyleStatistics style_statistics(const StyleDocument& doc, const Head& head,
                                 const HairStrands& strands, const StatisticsOptions& options,
                                 const KnownPenetration& known)
{
    const std::vector<WispMatch> matches = match_style(doc, head, strands, options);
    StyleStatistics st;
    st.style_name = doc.name;
    st.seed = seed_of(doc, options);
    st.units = head.units();
    st.options = options;
    st.point_count = strands.point_count();
    const double cm = head.units().cm_per_unit;
    st.wisps.resize(matches.size());
    std::vector<OffsetMoments> offsets(matches.size());
    std::vector<WispRoots> roots(matches.size());
    std::vector<ShapeMoments> shapes(matches.size());
    tbb::parallel_for(std::size_t{0}, matches.size(), [&](std::size_t w) {
        st.wisps[w] =
            wisp_statistics_of(matches[w], head, strands, options, offsets[w], roots[w], shapes[w]);
        if (!doc.collision.enabled)
            return;
        std::optional<HeadPenetration> had = known ? known(st.wisps[w].wisp_id) : std::nullopt;
        st.wisps[w].head =
            had ? *had
                : measure_head_penetration(strands, head, matches[w].range->first_strand,
                                           matches[w].range->strand_count);
    });

    st.density = pooled_density(matches, head);
    Moments keys;
    for (const WispMatch& m : matches)
        keys.add(m.key.length);
    st.key_length = keys.statistics();
    st.length = length_statistics(strands, all_strands(strands));
    st.relative_length = relative_length_statistics(strands);
    st.relative_length_histogram = pooled_histogram(matches, strands, options.bins);
    st.relative_length_fit = chi_square_fit(st.relative_length_histogram, options.min_expected);
    st.relative_length_ks = pooled_ks(matches, strands);
    OffsetMoments pooled;
    for (const OffsetMoments& o : offsets)
        pooled.merge(o);
    st.offsets = pooled.profile();
    st.offset_growth_fit = fit_offset_growth(st.offsets);
    ShapeMoments pooled_shape;
    for (const ShapeMoments& sh : shapes)
        pooled_shape.merge(sh);
    st.shape = pooled_shape.figures(cm); // in cm already
    if (doc.collision.enabled)
    {
        st.head_collision = true;
        st.head_margin_cm = doc.collision.margin;
        for (const WispStatistics& w : st.wisps)
        {
            st.head.points_checked += w.head.points_checked;
            st.head.points_inside += w.head.points_inside;
            st.head.deepest_cm = std::max(st.head.deepest_cm, w.head.deepest_cm);
            st.head.points_pushed += w.head.points_pushed;
            st.head.max_push_cm = std::max(st.head.max_push_cm, w.head.max_push_cm);
        }
    }
    st.root_density =
        style_map_of(matches, head, roots, static_cast<std::uint32_t>(strands.strand_count()),
                     off_scalp_tolerance(head, options));
    // The wisps' lengths are in cm already (wisp_statistics_of); now the style's.
    detail::lengths_to_cm(st.key_length, cm);
    detail::lengths_to_cm(st.length, cm);
    detail::lengths_to_cm(st.offsets, cm);
    detail::lengths_to_cm(st.offset_growth_fit, cm);
    detail::lengths_to_cm(st.root_density, cm);
    return st;
}

} // namespace hair
