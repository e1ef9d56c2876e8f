#include "hair/analysis/hair_compare.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include <nanoflann.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>

#include "hair/base/errors.h"
#include "base/parallel.h"
#include "hair/base/text.h"
#include "analysis/figures_in_cm.h"

namespace hair {

namespace {

void check_samples(int samples)
{
    if (samples < min_compare_samples || samples > max_compare_samples)
        throw InvalidInputException(
            "compare options: samples must be in [" + std::to_string(min_compare_samples) + ", " +
            std::to_string(max_compare_samples) + "], got " + std::to_string(samples));
}

void check_threads(int threads)
{
    if (threads < 0)
        throw InvalidInputException("compare options: threads must be >= 0 (0 = all), got " +
                                    std::to_string(threads));
}

// CompareOptions::progress, over the part [begin, begin + span] of a call's work that one step
// of it does. The steps of a call report in order; `last` keeps the fractions from going back by
// a rounding where one part ends and the next begins.
class Progress
{
public:
    Progress(const std::function<bool(double)>& report, double& last)
        : report_(report ? &report : nullptr), last_(&last)
    {}

    //! This part is `done` (in [0, 1]) finished. \throw ComparisonCancelled when told to stop.
    void at(double done) const
    {
        if (!report_)
            return;
        *last_ = std::max(*last_, std::clamp(begin_ + span_ * done, 0.0, 1.0));
        if (!(*report_)(*last_))
            throw ComparisonCancelled();
    }
    //! The part [from, to] of this part.
    Progress part(double from, double to) const
    {
        Progress p = *this;
        p.begin_ = begin_ + span_ * from;
        p.span_ = span_ * (to - from);
        return p;
    }

private:
    const std::function<bool(double)>* report_;
    double* last_;
    double begin_{0.0};
    double span_{1.0};
};

// ---- nearest strands: nanoflann over the 3K-dimensional sample vectors ----

struct SampleCloud
{
    const ResampledStrands* strands{nullptr};
    std::size_t dimension{0};

    std::size_t kdtree_get_point_count() const { return strands->strand_count(); }
    double kdtree_get_pt(std::uint32_t index, std::size_t d) const
    {
        return strands->coordinates[dimension * index + d];
    }
    template <class Box>
    bool kdtree_get_bbox(Box&) const
    {
        return false;
    }
    const double* strand(std::uint32_t index) const { return strands->strand(index); }
};

// nanoflann's metric, as matched_squared_distance sums it (nanoflann's own L2 adaptor sums in
// another order), so the tree's answer is the brute-force one to the last bit. Leaves of 4 were
// the fastest on two demo styles (1 to 64 tried; 16 costs 5-10% more, 64 30%).
struct MatchedL2
{
    using ElementType = double;
    using DistanceType = double;

    const SampleCloud& cloud;
    explicit MatchedL2(const SampleCloud& c) : cloud(c) {}

    double evalMetric(const double* a, std::uint32_t b, std::size_t) const
    {
        return matched_squared_distance(a, cloud.strand(b), cloud.strands->samples);
    }
    template <class U, class V>
    double accum_dist(U a, V b, std::size_t) const
    {
        const double d = a - b;
        return d * d;
    }
};

using SampleTree = nanoflann::KDTreeSingleIndexAdaptor<MatchedL2, SampleCloud, -1, std::uint32_t>;

// The single nearest point, compared exactly: nanoflann offers a leaf's point only when its
// distance is below worstDist() and visits a branch only when its lower bound is at most
// worstDist(). Reporting the best squared distance widened by a relative 1e-9 (and a zero best as
// the least positive double) lets every tie, and every point the rounding of a bound could hide,
// reach addPoint, which keeps the nearer point or, at equal distance, the smaller index.
class NearestResult
{
public:
    bool full() const { return index_ != no_index; }
    double worstDist() const { return bound_; }
    bool addPoint(double dist, std::uint32_t index)
    {
        if (dist < dist_ || (dist == dist_ && index < index_))
        {
            dist_ = dist;
            index_ = index;
            bound_ = dist > 0.0 ? dist * (1.0 + 1e-9) : std::numeric_limits<double>::denorm_min();
        }
        return true;
    }
    std::uint32_t index() const { return index_; }
    double distance_squared() const { return dist_; }

private:
    static constexpr std::uint32_t no_index = std::numeric_limits<std::uint32_t>::max();
    double dist_{std::numeric_limits<double>::infinity()};
    double bound_{std::numeric_limits<double>::infinity()};
    std::uint32_t index_{no_index};
};

// ---- distributions ----

void check_sample(const std::vector<double>& v, const char* name)
{
    if (v.empty())
        throw InvalidInputException(std::string("distribution distance: sample ") + name +
                                    " is empty");
    for (std::size_t i = 0; i < v.size(); ++i)
        if (!std::isfinite(v[i]))
            throw InvalidInputException(std::string("distribution distance: sample ") + name +
                                        " value " + std::to_string(i) + " is not finite");
}

std::vector<double> lengths_of(const HairStrands& strands)
{
    return std::vector<double>(strands.lengths.begin(), strands.lengths.end());
}

DistributionDistance relative_distance(std::vector<double> a, double mean_a, std::vector<double> b,
                                       double mean_b)
{
    if (!(mean_a > 0.0) || !(mean_b > 0.0))
    {
        DistributionDistance none;
        none.count_a = a.size();
        none.count_b = b.size();
        return none;
    }
    for (double& v : a)
        v /= mean_a;
    for (double& v : b)
        v /= mean_b;
    return distribution_distance(std::move(a), std::move(b));
}

// Roots counted per triangle by root_density_map, for both sets.
struct MergedRoots
{
    const TriangleRoots* a{nullptr};
    const TriangleRoots* b{nullptr};
};

} // namespace

void validate_compare_options(const CompareOptions& options)
{
    check_samples(options.samples);
    if (!(options.off_scalp_tolerance_cm >= 0.0) || !std::isfinite(options.off_scalp_tolerance_cm))
        throw InvalidInputException(
            "compare options: off_scalp_tolerance_cm must be finite and >= 0, got " +
            format_significant(options.off_scalp_tolerance_cm, 9));
    check_threads(options.threads);
    if (options.point_match)
        validate_point_match_options(*options.point_match);
}

void check_comparable(const HairStrands& strands, const char* name)
{
    const std::string label(name);
    try
    {
        check_strand_offsets(strands);
    }
    catch (const InvalidInputException& e)
    {
        throw InvalidInputException(label + ": " + e.what());
    }
    const std::size_t n = strands.strand_count();
    if (n == 0)
        throw InvalidInputException(label + ": has no strands; there is nothing to compare");
    if (strands.lengths.size() != n)
        throw InvalidInputException(label + ": lengths holds " +
                                    std::to_string(strands.lengths.size()) + " entries for " +
                                    std::to_string(n) + " strands");
    for (std::size_t s = 0; s < n; ++s)
    {
        const std::uint32_t m = strands.strand_size(s);
        if (m == 0)
            throw InvalidInputException(label + ": strand " + std::to_string(s) + " has no points");
        const float* p = strands.strand_points(s);
        for (std::uint32_t i = 0; i < m; ++i)
            if (!std::isfinite(p[3 * i]) || !std::isfinite(p[3 * i + 1]) ||
                !std::isfinite(p[3 * i + 2]))
                throw InvalidInputException(label + ": strand " + std::to_string(s) + " point " +
                                            std::to_string(i) + " is not finite");
        const float l = strands.lengths[s];
        if (!std::isfinite(l) || l < 0.0f)
            throw InvalidInputException(label + ": strand " + std::to_string(s) + " has length " +
                                        format_significant(l, 9) +
                                        "; lengths must be finite and >= 0");
    }
}

namespace {

// The figures, on sets and options already checked (compare_hair checks once for all of them).

ResampledStrands resample_checked(const HairStrands& strands, int samples)
{
    ResampledStrands out;
    out.samples = samples;
    const auto k = static_cast<std::size_t>(samples);
    out.coordinates.resize(3 * k * strands.strand_count());
    tbb::parallel_for(std::size_t{0}, strands.strand_count(), [&](std::size_t s) {
        const float* p = strands.strand_points(s);
        const std::uint32_t m = strands.strand_size(s);
        auto point = [&](std::uint32_t j, int axis) { return double{p[3 * j + axis]}; };
        auto chord = [&](std::uint32_t j) {
            const double dx = point(j + 1, 0) - point(j, 0), dy = point(j + 1, 1) - point(j, 1),
                         dz = point(j + 1, 2) - point(j, 2);
            return std::sqrt(dx * dx + dy * dy + dz * dz);
        };
        double length = 0.0;
        for (std::uint32_t j = 0; j + 1 < m; ++j)
            length += chord(j);
        double* q = out.coordinates.data() + 3 * k * s;
        // Walk the chords once: chord j spans arc lengths [start, start + c].
        std::uint32_t j = 0;
        double start = 0.0;
        double c = m > 1 ? chord(0) : 0.0;
        for (std::size_t i = 0; i < k; ++i)
        {
            double* out_i = q + 3 * i;
            if (i == 0 || m == 1 || !(length > 0.0))
            {
                for (int a = 0; a < 3; ++a)
                    out_i[a] = point(0, a);
                continue;
            }
            if (i + 1 == k)
            {
                for (int a = 0; a < 3; ++a)
                    out_i[a] = point(m - 1, a);
                continue;
            }
            const double t = static_cast<double>(i) / static_cast<double>(k - 1) * length;
            while (j + 2 < m && start + c < t)
            {
                start += c;
                ++j;
                c = chord(j);
            }
            const double f = c > 0.0 ? std::clamp((t - start) / c, 0.0, 1.0) : 0.0;
            for (int a = 0; a < 3; ++a)
                out_i[a] = point(j, a) + f * (point(j + 1, a) - point(j, a));
        }
    });
    return out;
}

} // namespace

ResampledStrands resample_strands(const HairStrands& strands, int samples, const char* name)
{
    check_samples(samples);
    check_comparable(strands, name);
    return resample_checked(strands, samples);
}

double matched_squared_distance(const double* a, const double* b, int samples)
{
    // Four interleaved partial sums, added in a fixed order: the compiler may run the four lanes
    // in SIMD registers and the result is the same bits either way.
    const std::size_t n = 3 * static_cast<std::size_t>(samples);
    double sum[4] = {0.0, 0.0, 0.0, 0.0};
    std::size_t i = 0;
    for (; i + 4 <= n; i += 4)
        for (std::size_t k = 0; k < 4; ++k)
        {
            const double d = a[i + k] - b[i + k];
            sum[k] += d * d;
        }
    for (std::size_t k = 0; i < n; ++i, ++k)
    {
        const double d = a[i] - b[i];
        sum[k] += d * d;
    }
    return (sum[0] + sum[1]) + (sum[2] + sum[3]);
}

double matched_rms_distance(const double* a, const double* b, int samples)
{
    return std::sqrt(matched_squared_distance(a, b, samples) / samples);
}

DistanceSummary summarize_distances(const std::vector<double>& distances)
{
    DistanceSummary s;
    s.count = distances.size();
    if (distances.empty())
        return s;
    for (std::size_t i = 0; i < distances.size(); ++i)
        if (!std::isfinite(distances[i]) || distances[i] < 0.0)
            throw InvalidInputException("distance summary: distance " + std::to_string(i) + " is " +
                                        format_significant(distances[i], 9) +
                                        "; distances must be finite and >= 0");
    std::vector<double> sorted = distances;
    std::sort(sorted.begin(), sorted.end());
    double sum = 0.0;
    for (double d : distances)
        sum += d;
    const std::size_t n = sorted.size();
    auto quantile = [&](double p) {
        const double h = static_cast<double>(n - 1) * p;
        const auto j = static_cast<std::size_t>(std::floor(h));
        if (j + 1 >= n)
            return sorted[n - 1];
        return sorted[j] + (h - static_cast<double>(j)) * (sorted[j + 1] - sorted[j]);
    };
    s.mean = sum / static_cast<double>(n);
    s.median = quantile(0.5);
    s.p90 = quantile(0.9);
    s.p95 = quantile(0.95);
    s.max = sorted.back();
    return s;
}

namespace {

// nearest_strands on sets already checked. The strands are queried in blocks, each in parallel,
// so that progress can be told (and a cancel heard) between blocks; every strand's answer is its
// own, whatever the blocks.
NearestStrands nearest_checked(const ResampledStrands& from, const ResampledStrands& to,
                               int threads, const Progress& progress)
{
    const std::size_t dimension = 3 * static_cast<std::size_t>(from.samples);
    const SampleCloud cloud{&to, dimension};
    NearestStrands out;
    const std::size_t n = from.strand_count();
    out.nearest.resize(n);
    out.distance.resize(n);
    constexpr std::size_t most_blocks = 64, least_block = 256;
    const std::size_t block = std::max(least_block, (n + most_blocks - 1) / most_blocks);
    run_in_arena(threads, [&] {
        const SampleTree tree(static_cast<int>(dimension), cloud,
                              nanoflann::KDTreeSingleIndexAdaptorParams(4));
        for (std::size_t first = 0; first < n; first += block)
        {
            tbb::parallel_for(first, std::min(n, first + block), [&](std::size_t s) {
                NearestResult result;
                tree.findNeighbors(result, from.strand(s), nanoflann::SearchParams());
                out.nearest[s] = result.index();
                out.distance[s] = std::sqrt(result.distance_squared() / from.samples);
            });
            progress.at(static_cast<double>(std::min(n, first + block)) / static_cast<double>(n));
        }
    });
    out.summary = summarize_distances(out.distance);
    return out;
}

} // namespace

NearestStrands nearest_strands(const ResampledStrands& from, const ResampledStrands& to,
                               int threads)
{
    check_threads(threads);
    if (from.samples != to.samples)
        throw InvalidInputException("nearest strands: the sets are resampled with " +
                                    std::to_string(from.samples) + " and " +
                                    std::to_string(to.samples) + " samples; they must match");
    check_samples(from.samples);
    const std::size_t dimension = 3 * static_cast<std::size_t>(from.samples);
    if (from.coordinates.size() % dimension != 0 || to.coordinates.size() % dimension != 0)
    {
        const char* which = from.coordinates.size() % dimension != 0 ? "first" : "second";
        throw InvalidInputException(std::string("nearest strands: the ") + which +
                                    " set's coordinates are not a whole number of strands of 3 x " +
                                    std::to_string(from.samples) + " doubles");
    }
    if (from.strand_count() == 0 || to.strand_count() == 0)
        throw InvalidInputException(std::string("nearest strands: the ") +
                                    (from.strand_count() == 0 ? "first" : "second") +
                                    " set has no strands");
    double last = 0.0;
    return nearest_checked(from, to, threads, Progress({}, last));
}

namespace {

StrandDistances distances_checked(const HairStrands& a, const HairStrands& b,
                                  const CompareOptions& options, const Progress& progress)
{
    // Resampling is a few per cent of the work; the two searches share the rest by the number of
    // strands each queries.
    constexpr double resampled = 0.06;
    const double na = static_cast<double>(a.strand_count());
    const double nb = static_cast<double>(b.strand_count());
    const double a_done = resampled + (1.0 - resampled) * na / (na + nb);
    StrandDistances out;
    out.samples = options.samples;
    ResampledStrands ra, rb;
    progress.at(0.0);
    run_in_arena(options.threads, [&] { ra = resample_checked(a, options.samples); });
    progress.at(resampled / 2);
    run_in_arena(options.threads, [&] { rb = resample_checked(b, options.samples); });
    progress.at(resampled);
    out.a_to_b = nearest_checked(ra, rb, options.threads, progress.part(resampled, a_done));
    out.b_to_a = nearest_checked(rb, ra, options.threads, progress.part(a_done, 1.0));
    std::vector<double> both = out.a_to_b.distance;
    both.insert(both.end(), out.b_to_a.distance.begin(), out.b_to_a.distance.end());
    out.symmetric = summarize_distances(both);
    out.hausdorff = std::max(out.a_to_b.summary.max, out.b_to_a.summary.max);
    progress.at(1.0);
    return out;
}

} // namespace

StrandDistances strand_distances(const HairStrands& a, const HairStrands& b,
                                 const CompareOptions& options)
{
    validate_compare_options(options);
    check_comparable(a, "A");
    check_comparable(b, "B");
    double last = 0.0;
    return distances_checked(a, b, options, Progress(options.progress, last));
}

// ---- point match ----

std::vector<PointMatchThreshold> default_point_match_thresholds()
{
    return {{0.2, 20.0}, {0.3, 30.0}, {0.4, 40.0}};
}

void validate_point_match_options(const PointMatchOptions& options)
{
    if (!(options.spacing_cm >= 0.0) || !std::isfinite(options.spacing_cm))
        throw InvalidInputException(
            "compare options: point_match.spacing_cm must be finite and >= 0 (0 = the strands' "
            "own points), got " +
            format_significant(options.spacing_cm, 9));
    if (options.thresholds.empty() || options.thresholds.size() > max_point_match_thresholds)
        throw InvalidInputException("compare options: point_match.thresholds must hold 1 to " +
                                    std::to_string(max_point_match_thresholds) +
                                    " (distance, angle) pairs, got " +
                                    std::to_string(options.thresholds.size()));
    for (std::size_t k = 0; k < options.thresholds.size(); ++k)
    {
        const PointMatchThreshold& t = options.thresholds[k];
        const std::string at = "compare options: point_match.thresholds[" + std::to_string(k) + "]";
        if (!(t.distance_cm > 0.0) || !std::isfinite(t.distance_cm))
            throw InvalidInputException(at + ".distance_cm must be finite and > 0, got " +
                                        format_significant(t.distance_cm, 9));
        if (!(t.angle_deg >= 0.0 && t.angle_deg <= 180.0))
            throw InvalidInputException(at + ".angle_deg must be in [0, 180], got " +
                                        format_significant(t.angle_deg, 9));
    }
}

namespace {

double chord_length(const float* p, std::uint32_t j)
{
    const double dx = double{p[3 * j + 3]} - double{p[3 * j]};
    const double dy = double{p[3 * j + 4]} - double{p[3 * j + 1]};
    const double dz = double{p[3 * j + 5]} - double{p[3 * j + 2]};
    return std::sqrt(dx * dx + dy * dy + dz * dz);
}

double polyline_length(const float* p, std::uint32_t m)
{
    double length = 0.0;
    for (std::uint32_t j = 0; j + 1 < m; ++j)
        length += chord_length(p, j);
    return length;
}

// Points of a strand at spacing h (0: its own points); more than `cap` is reported as cap + 1.
std::uint64_t directed_count(const float* p, std::uint32_t m, double spacing, std::uint64_t cap)
{
    if (spacing == 0.0)
        return m;
    const double length = polyline_length(p, m);
    if (!(length > 0.0))
        return 1;
    const double steps = std::floor(length / spacing);
    if (!(steps < static_cast<double>(cap)))
        return cap + 1;
    return static_cast<std::uint64_t>(steps) + 1;
}

// Writes strand (p, m)'s `count` points and unit tangents (directed_points) at `positions` and
// `directions`; `y` is scratch room.
void directed_strand(const float* p, std::uint32_t m, double spacing, std::uint64_t count,
                     float* positions, float* directions, std::vector<double>& y)
{
    auto point = [&](std::uint32_t j, int axis) { return double{p[3 * j + axis]}; };
    // y holds the points, then (spacing > 0) the tip: the central differences' far ends.
    const std::size_t n = static_cast<std::size_t>(count);
    y.resize(3 * (n + 1));
    if (spacing == 0.0)
    {
        for (std::size_t i = 0; i < n; ++i)
            for (int a = 0; a < 3; ++a)
                y[3 * i + a] = point(static_cast<std::uint32_t>(i), a);
    }
    else
    {
        const double length = polyline_length(p, m);
        // Walk the chords once, as resample_checked does: chord j spans [start, start + c].
        std::uint32_t j = 0;
        double start = 0.0;
        double c = m > 1 ? chord_length(p, 0) : 0.0;
        for (std::size_t i = 0; i < n; ++i)
        {
            double* out = y.data() + 3 * i;
            if (i == 0 || m == 1 || !(length > 0.0))
            {
                for (int a = 0; a < 3; ++a)
                    out[a] = point(0, a);
                continue;
            }
            const double t = static_cast<double>(i) * spacing;
            while (j + 2 < m && start + c < t)
            {
                start += c;
                ++j;
                c = chord_length(p, j);
            }
            const double f = c > 0.0 ? std::clamp((t - start) / c, 0.0, 1.0) : 0.0;
            for (int a = 0; a < 3; ++a)
                out[a] = point(j, a) + f * (point(j + 1, a) - point(j, a));
        }
        for (int a = 0; a < 3; ++a)
            y[3 * n + a] = point(m - 1, a);
    }
    // With spacing h the far ends are p(j h + h) = x_{j+1} (the tip past the last point) and
    // p(j h - h) = x_{j-1} (the root before the first); with the own points, p_{j+1} and p_{j-1}
    // clamped to the strand.
    const std::size_t last = spacing == 0.0 ? n - 1 : n;
    for (std::size_t i = 0; i < n; ++i)
    {
        const double* hi = y.data() + 3 * std::min(i + 1, last);
        const double* lo = y.data() + 3 * (i == 0 ? 0 : i - 1);
        double t[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
        const double norm = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
        for (int a = 0; a < 3; ++a)
        {
            positions[3 * i + a] = static_cast<float>(y[3 * i + a]);
            directions[3 * i + a] = norm > 0.0 ? static_cast<float>(t[a] / norm) : 0.0f;
        }
    }
}

// directed_points on a set already checked; `spacing_text` says the spacing in messages.
DirectedPoints directed_checked(const HairStrands& strands, double spacing, const char* name,
                                const std::string& spacing_text)
{
    const std::size_t n = strands.strand_count();
    std::vector<std::uint64_t> first(n + 1, 0);
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t s) {
        first[s + 1] = directed_count(strands.strand_points(s), strands.strand_size(s), spacing,
                                      max_point_match_points);
    });
    for (std::size_t s = 0; s < n; ++s)
    {
        first[s + 1] += first[s];
        if (first[s + 1] > max_point_match_points)
            throw InvalidInputException(std::string(name) + ": " + spacing_text +
                                        " makes more than " +
                                        std::to_string(max_point_match_points) +
                                        " points (max_point_match_points) by strand " +
                                        std::to_string(s) + "; choose a larger spacing");
    }
    DirectedPoints out;
    out.positions.resize(3 * static_cast<std::size_t>(first[n]));
    out.directions.resize(out.positions.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& range) {
        std::vector<double> y;
        for (std::size_t s = range.begin(); s != range.end(); ++s)
        {
            const std::size_t at = 3 * static_cast<std::size_t>(first[s]);
            directed_strand(strands.strand_points(s), strands.strand_size(s), spacing,
                            first[s + 1] - first[s], out.positions.data() + at,
                            out.directions.data() + at, y);
        }
    });
    return out;
}

void check_spacing(double spacing, const char* what)
{
    if (!(spacing >= 0.0) || !std::isfinite(spacing))
        throw InvalidInputException(std::string(what) + ": spacing must be finite and >= 0 (0 = " +
                                    "the strands' own points), got " +
                                    format_significant(spacing, 9));
}

double squared_distance(const float* a, const float* b)
{
    const double dx = double{a[0]} - double{b[0]};
    const double dy = double{a[1]} - double{b[1]};
    const double dz = double{a[2]} - double{b[2]};
    return (dx * dx + dy * dy) + dz * dz;
}

double dot(const float* a, const float* b)
{
    return (double{a[0]} * double{b[0]} + double{a[1]} * double{b[1]}) +
           double{a[2]} * double{b[2]};
}

bool has_direction(const float* t)
{
    return t[0] != 0.0f || t[1] != 0.0f || t[2] != 0.0f;
}

// The thresholds in head units. A match at threshold k needs |a - b|^2 <= d_k^2 and
// t_a . t_b >= cos(theta_k), so |t_a - t_b|^2 <= c_k = 2 - 2 cos(theta_k) for unit tangents:
// such a pair is within sqrt(d_k^2 + lambda^2 c_k) of each other in the 6-dimensional space of
// (x, lambda t), which is where the k-d tree searches. lambda^2 = d^2 / c of the widest
// threshold (at least 1e-4), so a point whose direction is far off is pruned like one far away
// (the points of a strand traced the other way round, |t_a - t_b|^2 = 4, are never visited).
struct MatchThresholds
{
    std::size_t count{0};
    std::array<double, max_point_match_thresholds> distance2{};
    std::array<double, max_point_match_thresholds> cosine{};
    std::array<double, max_point_match_thresholds> chord2{}; // c_k
    std::uint32_t all{0};                                    // a bit per threshold
    double lambda2{1.0};
    float lambda{1.0f};
};

MatchThresholds thresholds_in(const PointMatchOptions& options, const LengthUnit& units)
{
    MatchThresholds t;
    t.count = options.thresholds.size();
    std::size_t widest = 0;
    for (std::size_t k = 0; k < t.count; ++k)
    {
        const double d = to_head_units(options.thresholds[k].distance_cm, units);
        const double theta = options.thresholds[k].angle_deg;
        t.distance2[k] = d * d;
        // 180 degrees admits every direction, also a dot product rounded below -1.
        t.cosine[k] = theta >= 180.0 ? -std::numeric_limits<double>::infinity()
                                     : std::cos(theta * std::numbers::pi / 180.0);
        t.chord2[k] = theta >= 180.0 ? 4.0 : 2.0 - 2.0 * t.cosine[k];
        t.all |= 1u << k;
        if (t.distance2[k] > t.distance2[widest])
            widest = k;
    }
    t.lambda =
        static_cast<float>(std::sqrt(t.distance2[widest] / std::max(t.chord2[widest], 1e-4)));
    t.lambda2 = double{t.lambda} * double{t.lambda};
    return t;
}

// nanoflann over one set's points in the space of (x, lambda t): 6 float coordinates each, the
// last three computed on the fly.
struct PointCloud
{
    const DirectedPoints* points{nullptr};
    float lambda{1.0f};

    std::size_t kdtree_get_point_count() const { return points->size(); }
    float kdtree_get_pt(std::uint32_t index, std::size_t d) const
    {
        const std::size_t i = 3 * std::size_t{index};
        return d < 3 ? points->positions[i + d] : lambda * points->directions[i + d - 3];
    }
    template <class Box>
    bool kdtree_get_bbox(Box&) const
    {
        return false;
    }
};

// The squared distance in (x, lambda t), in double from the cloud's float coordinates: what the
// tree prunes by. Whether a pair matches is decided apart (MatchSearch::test).
struct PointL2
{
    using ElementType = float;
    using DistanceType = double;

    const PointCloud& cloud;
    explicit PointL2(const PointCloud& c) : cloud(c) {}

    double evalMetric(const float* a, std::uint32_t b, std::size_t) const
    {
        double sum = 0.0;
        for (std::size_t d = 0; d < 6; ++d)
        {
            const double e = double{a[d]} - double{cloud.kdtree_get_pt(b, d)};
            sum += e * e;
        }
        return sum;
    }
    template <class U, class V>
    double accum_dist(U a, V b, std::size_t) const
    {
        const double d = static_cast<double>(a) - static_cast<double>(b);
        return d * d;
    }
};

using PointTree = nanoflann::KDTreeSingleIndexAdaptor<PointL2, PointCloud, 6, std::uint32_t>;

// One point's search among the other set's points. nanoflann offers a point only when its
// distance in (x, lambda t) is below worstDist() and visits a branch only when its lower bound is
// at most worstDist(); that bound is the largest d_k^2 + lambda^2 c_k of a threshold not matched
// yet, c_k raised by 1e-5 against the rounding of the float tangents and of lambda t, and the
// whole widened by a relative 1e-9, so every point that could match one is offered; each is
// then tested exactly (test). Where a point has no direction (and so matches by distance alone)
// |t_a - t_b|^2 is 1, not at most c_k: the bound then takes c_k >= 1. The search stops when
// every threshold has a match. A match needs one witness, so the order in which candidates come,
// and any candidate tried before the tree (try_point), never change the answer.
class MatchSearch
{
public:
    //! `other_has_directionless`: some point of `other` has no direction.
    MatchSearch(const MatchThresholds& t, const float* position, const float* direction,
                const DirectedPoints& other, bool other_has_directionless)
        : t_(t), position_(position), direction_(direction), other_(other),
          no_direction_(!has_direction(direction)), loose_(no_direction_ || other_has_directionless)
    {
        update_bound();
    }

    bool full() const { return true; }
    double worstDist() const { return bound_; }
    bool addPoint(double, std::uint32_t index)
    {
        test(index);
        return !done();
    }
    //! Tests the other set's point `index` (a candidate found another way than the tree).
    void try_point(std::uint32_t index) { test(index); }

    bool done() const { return matched_ == t_.all; }
    std::uint32_t matched() const { return matched_; }
    //! The last point that matched a threshold (no_witness when none did).
    std::uint32_t witness() const { return witness_; }

    static constexpr std::uint32_t no_witness = std::numeric_limits<std::uint32_t>::max();

private:
    void test(std::uint32_t index)
    {
        const std::size_t i = 3 * std::size_t{index};
        const double dist = squared_distance(position_, other_.positions.data() + i);
        const float* u = other_.directions.data() + i;
        const bool any_direction = no_direction_ || !has_direction(u);
        const double cosine = dot(direction_, u);
        const std::uint32_t before = matched_;
        for (std::size_t k = 0; k < t_.count; ++k)
            if (dist <= t_.distance2[k] && (any_direction || cosine >= t_.cosine[k]))
                matched_ |= 1u << k;
        if (matched_ != before)
        {
            witness_ = index;
            update_bound();
        }
    }
    void update_bound()
    {
        double widest = 0.0;
        for (std::size_t k = 0; k < t_.count; ++k)
            if (!(matched_ & (1u << k)))
            {
                const double c = loose_ ? std::max(t_.chord2[k], 1.0) : t_.chord2[k];
                widest = std::max(widest, t_.distance2[k] + t_.lambda2 * (c + 1e-5));
            }
        bound_ = widest * (1.0 + 1e-9);
    }

    const MatchThresholds& t_;
    const float* position_;
    const float* direction_;
    const DirectedPoints& other_;
    bool no_direction_;
    bool loose_;
    std::uint32_t matched_{0};
    std::uint32_t witness_{no_witness};
    double bound_{0.0};
};

using MatchCounts = std::array<std::uint64_t, max_point_match_thresholds>;

// For each threshold, how many points of `from` match a point of `to` (whose tree is given).
// Queried in blocks, each in parallel, so that progress can be told between them; every point's
// answer is its own, and the counts are integer sums, whatever the blocks and threads.
MatchCounts count_matches(const DirectedPoints& from, const DirectedPoints& to,
                          const PointTree& tree, const MatchThresholds& t, const Progress& progress)
{
    bool to_directionless = false;
    for (std::size_t i = 0; i < to.size() && !to_directionless; ++i)
        to_directionless = !has_direction(to.directions.data() + 3 * i);
    MatchCounts total{};
    const std::size_t n = from.size();
    constexpr std::size_t most_blocks = 64, least_block = 4096;
    const std::size_t block = std::max(least_block, (n + most_blocks - 1) / most_blocks);
    for (std::size_t first = 0; first < n; first += block)
    {
        const MatchCounts counts = tbb::parallel_reduce(
            tbb::blocked_range<std::size_t>(first, std::min(n, first + block)), MatchCounts{},
            [&](const tbb::blocked_range<std::size_t>& range, MatchCounts c) {
                // Consecutive points of a strand mostly match consecutive points of one strand
                // of the other set: the point after the previous point's witness, and the
                // witness itself, are tried before the tree (any witness will do). This
                // answers most points without the tree.
                std::uint32_t hint = MatchSearch::no_witness;
                for (std::size_t i = range.begin(); i != range.end(); ++i)
                {
                    const float* position = from.positions.data() + 3 * i;
                    const float* direction = from.directions.data() + 3 * i;
                    MatchSearch search(t, position, direction, to, to_directionless);
                    if (hint != MatchSearch::no_witness)
                    {
                        if (hint + 1 < to.size())
                            search.try_point(hint + 1);
                        if (!search.done())
                            search.try_point(hint);
                    }
                    if (!search.done())
                    {
                        const float query[6] = {position[0],
                                                position[1],
                                                position[2],
                                                t.lambda * direction[0],
                                                t.lambda * direction[1],
                                                t.lambda * direction[2]};
                        tree.findNeighbors(search, query, nanoflann::SearchParams());
                    }
                    hint = search.witness();
                    const std::uint32_t matched = search.matched();
                    for (std::size_t k = 0; k < t.count; ++k)
                        c[k] += (matched >> k) & 1u;
                }
                return c;
            },
            [](MatchCounts x, const MatchCounts& y) {
                for (std::size_t k = 0; k < x.size(); ++k)
                    x[k] += y[k];
                return x;
            });
        for (std::size_t k = 0; k < total.size(); ++k)
            total[k] += counts[k];
        progress.at(static_cast<double>(std::min(n, first + block)) / static_cast<double>(n));
    }
    return total;
}

// Leaves of 64 points: on bench_compare's 100,000 strands (6 million points a set) the build
// takes about 40% less time than with 16, and the searches no more (32 and 128 were slower).
constexpr std::size_t point_leaf_size = 64;

PointMatch point_match_checked(const HairStrands& a, const HairStrands& b, const LengthUnit& units,
                               const PointMatchOptions& options, int threads,
                               const Progress& progress)
{
    const double spacing = to_head_units(options.spacing_cm, units);
    const std::string spacing_text =
        "the point match's spacing of " + format_number(options.spacing_cm) + " cm";
    const MatchThresholds t = thresholds_in(options, units);
    // Building the two trees is about half the work where most points match (bench_compare),
    // sampling a tenth; the two searches share the rest by the number of points each queries.
    constexpr double sampled = 0.1, built = 0.5;
    DirectedPoints pa, pb;
    progress.at(0.0);
    run_in_arena(threads, [&] { pa = directed_checked(a, spacing, "A", spacing_text); });
    progress.at(sampled / 2);
    run_in_arena(threads, [&] { pb = directed_checked(b, spacing, "B", spacing_text); });
    progress.at(sampled);

    PointMatch out;
    out.spacing_cm = options.spacing_cm;
    out.points_a = pa.size();
    out.points_b = pb.size();
    const double na = static_cast<double>(pa.size()), nb = static_cast<double>(pb.size());
    const double a_done = built + (1.0 - built) * na / (na + nb);
    MatchCounts ma{}, mb{};
    run_in_arena(threads, [&] {
        const PointCloud cloud_a{&pa, t.lambda}, cloud_b{&pb, t.lambda};
        const nanoflann::KDTreeSingleIndexAdaptorParams params(point_leaf_size);
        std::optional<PointTree> tree_a, tree_b;
        tbb::parallel_invoke([&] { tree_a.emplace(6, cloud_a, params); },
                             [&] { tree_b.emplace(6, cloud_b, params); });
        progress.at(built);
        ma = count_matches(pa, pb, *tree_b, t, progress.part(built, a_done));
        mb = count_matches(pb, pa, *tree_a, t, progress.part(a_done, 1.0));
    });
    for (std::size_t k = 0; k < t.count; ++k)
    {
        PointMatchScore s;
        s.threshold = options.thresholds[k];
        s.matched_a = ma[k];
        s.matched_b = mb[k];
        s.precision = static_cast<double>(ma[k]) / na;
        s.recall = static_cast<double>(mb[k]) / nb;
        s.f1 = s.precision + s.recall > 0.0
                   ? 2.0 * s.precision * s.recall / (s.precision + s.recall)
                   : 0.0;
        out.scores.push_back(s);
    }
    progress.at(1.0);
    return out;
}

} // namespace

DirectedPoints directed_points(const HairStrands& strands, double spacing, const char* name)
{
    check_spacing(spacing, "directed points");
    check_comparable(strands, name);
    return directed_checked(strands, spacing, name,
                            "a spacing of " + format_number(spacing) + " head units");
}

PointMatch point_match(const HairStrands& a, const HairStrands& b, const LengthUnit& units,
                       const CompareOptions& options)
{
    validate_compare_options(options);
    if (!options.point_match)
        throw InvalidInputException("point match: options.point_match is empty; give the spacing "
                                    "and thresholds to match with");
    if (!(units.cm_per_unit > 0.0) || !std::isfinite(units.cm_per_unit))
        throw InvalidInputException("point match: units " + units.name + " has cm_per_unit " +
                                    format_significant(units.cm_per_unit, 9) +
                                    "; it must be finite and > 0");
    check_comparable(a, "A");
    check_comparable(b, "B");
    double last = 0.0;
    return point_match_checked(a, b, units, *options.point_match, options.threads,
                               Progress(options.progress, last));
}

DistributionDistance distribution_distance(std::vector<double> a, std::vector<double> b)
{
    check_sample(a, "A");
    check_sample(b, "B");
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
    DistributionDistance out;
    out.count_a = a.size();
    out.count_b = b.size();
    // Step through the distinct values of both samples in increasing order; between two of them
    // F_A and F_B are constant.
    std::size_t i = 0, j = 0;
    double d = 0.0, w = 0.0;
    while (i < a.size() || j < b.size())
    {
        const double x = j == b.size() || (i < a.size() && a[i] <= b[j]) ? a[i] : b[j];
        while (i < a.size() && a[i] == x)
            ++i;
        while (j < b.size() && b[j] == x)
            ++j;
        const double gap = std::abs(static_cast<double>(i) / na - static_cast<double>(j) / nb);
        d = std::max(d, gap);
        if (i < a.size() || j < b.size())
        {
            const double next = j == b.size() || (i < a.size() && a[i] <= b[j]) ? a[i] : b[j];
            w += gap * (next - x);
        }
    }
    out.ks_statistic = d;
    out.ks_p_value = kolmogorov_survival(std::sqrt(na * nb / (na + nb)) * d);
    out.wasserstein = w;
    return out;
}

double kolmogorov_survival(double lambda)
{
    if (!(lambda > 0.0))
        return 1.0;
    if (lambda < 1.18)
    {
        // P(K <= lambda) = sqrt(2 pi) / lambda sum exp(-(2k - 1)^2 pi^2 / (8 lambda^2)).
        const double c = std::numbers::pi * std::numbers::pi / (8.0 * lambda * lambda);
        double sum = 0.0;
        for (int k = 1; k <= 20; ++k)
        {
            const double odd = 2.0 * k - 1.0;
            const double term = std::exp(-odd * odd * c);
            sum += term;
            if (term < 1e-17 * sum)
                break;
        }
        return std::clamp(1.0 - std::sqrt(2.0 * std::numbers::pi) / lambda * sum, 0.0, 1.0);
    }
    double sum = 0.0;
    for (int k = 1; k <= 20; ++k)
    {
        const double term = std::exp(-2.0 * k * k * lambda * lambda);
        sum += (k % 2 == 1 ? term : -term);
        if (term < 1e-17)
            break;
    }
    return std::clamp(2.0 * sum, 0.0, 1.0);
}

namespace {

LengthComparison lengths_checked(const HairStrands& a, const HairStrands& b)
{
    LengthComparison out;
    std::vector<double> la = lengths_of(a), lb = lengths_of(b);
    out.a = length_statistics(a, all_strands(a));
    out.b = length_statistics(b, all_strands(b));
    out.absolute = distribution_distance(la, lb);
    out.relative = relative_distance(std::move(la), out.a.mean, std::move(lb), out.b.mean);
    return out;
}

RootCoverage coverage_checked(const HairStrands& a, const HairStrands& b, const Head& head,
                              const CompareOptions& options, const Progress& progress)
{
    StatisticsOptions so;
    so.off_scalp_tolerance_cm = options.off_scalp_tolerance_cm;
    RootDensityMap ma, mb;
    progress.at(0.0);
    run_in_arena(options.threads, [&] { ma = root_density_map(a, head, all_strands(a), so); });
    progress.at(0.5);
    run_in_arena(options.threads, [&] { mb = root_density_map(b, head, all_strands(b), so); });

    RootCoverage out;
    out.roots_a = ma.roots;
    out.roots_b = mb.roots;
    out.off_scalp_a = ma.off_scalp_strands.size();
    out.off_scalp_b = mb.off_scalp_strands.size();
    out.max_root_distance_a = ma.max_root_distance;
    out.max_root_distance_b = mb.max_root_distance;

    // Both maps list the scalp (their domain) sorted by triangle, and roots only go to scalp
    // triangles (the nearest scalp triangle); merge them by index all the same.
    std::size_t i = 0, j = 0;
    while (i < ma.triangles.size() || j < mb.triangles.size())
    {
        MergedRoots r;
        if (j == mb.triangles.size() ||
            (i < ma.triangles.size() && ma.triangles[i].triangle <= mb.triangles[j].triangle))
            r.a = &ma.triangles[i];
        if (i == ma.triangles.size() ||
            (j < mb.triangles.size() && mb.triangles[j].triangle <= ma.triangles[i].triangle))
            r.b = &mb.triangles[j];
        const TriangleRoots& any = r.a ? *r.a : *r.b;
        TriangleCoverage t;
        t.triangle = any.triangle;
        t.area_cm2 = any.area_cm2;
        t.roots_a = r.a ? r.a->roots : 0;
        t.roots_b = r.b ? r.b->roots : 0;
        t.density_a = r.a ? r.a->density : 0.0;
        t.density_b = r.b ? r.b->density : 0.0;
        t.density_difference = t.density_a - t.density_b;
        if (head.is_scalp(t.triangle))
            out.scalp_area_cm2 += t.area_cm2;
        if (t.roots_a > 0)
            out.covered_a_cm2 += t.area_cm2;
        if (t.roots_b > 0)
            out.covered_b_cm2 += t.area_cm2;
        if (t.roots_a > 0 && t.roots_b > 0)
            out.covered_both_cm2 += t.area_cm2;
        if (t.roots_a > 0 || t.roots_b > 0)
            out.covered_either_cm2 += t.area_cm2;
        out.triangles.push_back(t);
        if (r.a)
            ++i;
        if (r.b)
            ++j;
    }
    if (out.scalp_area_cm2 > 0.0)
    {
        out.fraction_a = out.covered_a_cm2 / out.scalp_area_cm2;
        out.fraction_b = out.covered_b_cm2 / out.scalp_area_cm2;
        out.fraction_both = out.covered_both_cm2 / out.scalp_area_cm2;
    }
    if (out.covered_either_cm2 > 0.0)
        out.jaccard = out.covered_both_cm2 / out.covered_either_cm2;
    progress.at(1.0);
    return out;
}

} // namespace

LengthComparison length_comparison(const HairStrands& a, const HairStrands& b)
{
    check_comparable(a, "A");
    check_comparable(b, "B");
    return lengths_checked(a, b);
}

RootCoverage root_coverage(const HairStrands& a, const HairStrands& b, const Head& head,
                           const CompareOptions& options)
{
    validate_compare_options(options);
    check_comparable(a, "A");
    check_comparable(b, "B");
    double last = 0.0;
    return coverage_checked(a, b, head, options, Progress(options.progress, last));
}

namespace {

void lengths_in_cm(DistanceSummary& d, double cm_per_unit)
{
    d.mean *= cm_per_unit;
    d.median *= cm_per_unit;
    d.p90 *= cm_per_unit;
    d.p95 *= cm_per_unit;
    d.max *= cm_per_unit;
}

void lengths_in_cm(NearestStrands& n, double cm_per_unit)
{
    detail::lengths_to_cm(n.distance, cm_per_unit);
    lengths_in_cm(n.summary, cm_per_unit);
}

// The bundle's lengths, measured in head units, in cm (what users see and files hold).
void lengths_in_cm(HairComparison& c, double cm_per_unit)
{
    lengths_in_cm(c.distances.a_to_b, cm_per_unit);
    lengths_in_cm(c.distances.b_to_a, cm_per_unit);
    lengths_in_cm(c.distances.symmetric, cm_per_unit);
    c.distances.hausdorff *= cm_per_unit;
    detail::lengths_to_cm(c.lengths.a, cm_per_unit);
    detail::lengths_to_cm(c.lengths.b, cm_per_unit);
    c.lengths.absolute.wasserstein *= cm_per_unit;
    c.coverage.max_root_distance_a *= cm_per_unit;
    c.coverage.max_root_distance_b *= cm_per_unit;
}

} // namespace

HairComparison compare_hair(const HairStrands& a, const HairStrands& b, const Head& head,
                            const CompareOptions& options)
{
    validate_compare_options(options);
    check_comparable(a, "A");
    check_comparable(b, "B");
    // The nearest strands and the point match are most of the work (on bench_compare's 100,000
    // strands the point match about 60% of it, the nearest strands 30%); the lengths are a sort
    // of each set, the coverage a scalp query for each root.
    const double distances_done = options.point_match ? 0.3 : 0.85;
    const double matched_done = 0.85, lengths_done = 0.9;
    double last = 0.0;
    const Progress progress(options.progress, last);
    HairComparison out;
    out.options = options;
    out.options.progress = nullptr; // the caller's, which may not outlive this call
    out.units = head.units();
    out.strands_a = a.strand_count();
    out.strands_b = b.strand_count();
    out.points_a = a.point_count();
    out.points_b = b.point_count();
    out.distances = distances_checked(a, b, options, progress.part(0.0, distances_done));
    if (options.point_match)
        out.point_match =
            point_match_checked(a, b, head.units(), *options.point_match, options.threads,
                                progress.part(distances_done, matched_done));
    out.lengths = lengths_checked(a, b);
    progress.at(lengths_done);
    out.coverage = coverage_checked(a, b, head, options, progress.part(lengths_done, 1.0));
    lengths_in_cm(out, head.units().cm_per_unit);
    return out;
}

} // namespace hair
