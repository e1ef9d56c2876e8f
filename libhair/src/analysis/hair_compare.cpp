#include "hair/analysis/hair_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>

#include <nanoflann.hpp>
#include <tbb/parallel_for.h>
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
    // The nearest strands are most of the work; the lengths are a sort of each set, the
    // coverage a scalp query for each root.
    constexpr double distances_done = 0.85, lengths_done = 0.9;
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
    out.lengths = lengths_checked(a, b);
    progress.at(lengths_done);
    out.coverage = coverage_checked(a, b, head, options, progress.part(lengths_done, 1.0));
    lengths_in_cm(out, head.units().cm_per_unit);
    return out;
}

} // namespace hair
