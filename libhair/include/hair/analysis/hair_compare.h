#pragma once

// Figures that compare two sets of hair strands, A (e.g. generated) and B (a reference, e.g.
// captured), given in the same units and frame (callers align them first: hair_transform.h,
// HairImportOptions): how far each strand is from the nearest strand of the other set at matched
// arc lengths, how the two length distributions differ, and how the roots of each cover a head's
// scalp. docs/compare.md defines every figure with its formula and units.
//
// One function per figure (strand_distances, point_match, length_comparison, root_coverage) and
// the bundle compare_hair, for `hairgen compare`, the application's docks and the Python module
// alike.
// Nothing here prints; every result is the same, bit for bit, for any thread count.

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "hair/analysis/hair_statistics.h"
#include "hair/analysis/point_match_options.h"
#include "hair/base/errors.h"
#include "hair/generation/hair_strands.h"
#include "hair/head/head.h"
#include "hair/base/units.h"

namespace hair {

//! Fewest and most arc-length samples per strand (CompareOptions::samples).
constexpr int min_compare_samples = 2;
constexpr int max_compare_samples = 1024;

//! Thrown when CompareOptions::progress asks to stop.
class ComparisonCancelled : public HairError
{
public:
    ComparisonCancelled() : HairError("comparison cancelled") {}
};

//! Most points one set may have for the point match (directed_points); each takes about 28 bytes
//! (float32 position and tangent, and its k-d tree's index).
constexpr std::uint64_t max_point_match_points = 100'000'000;

//! Options of a comparison.
struct CompareOptions
{
    //! K: every strand is resampled at the K arc-length fractions i / (K - 1), i = 0 .. K - 1, of
    //! its own length (sample 0 the root, sample K - 1 the tip). In [min_compare_samples,
    //! max_compare_samples].
    int samples{16};
    //! A root farther than this from the scalp counts as off the scalp (cm; as
    //! StatisticsOptions::off_scalp_tolerance_cm). Finite and >= 0.
    double off_scalp_tolerance_cm{0.01};
    //! The point match's spacing and thresholds; none (std::nullopt) leaves it out of
    //! compare_hair (HairComparison::point_match is then empty). Checked only when present.
    std::optional<PointMatchOptions> point_match{PointMatchOptions{}};
    //! Worker threads (0 = all); the results never depend on it. >= 0.
    int threads{0};
    //! Called by strand_distances, point_match, root_coverage and compare_hair on the calling
    //! thread, between steps of their work (each block of strands whose nearest strands are found,
    //! each block of points matched, each figure), with the fraction of the call's work done in
    //! [0, 1]: 0 first, never decreasing, 1 last.
    //! Returning false cancels: the call then throws ComparisonCancelled. The results never
    //! depend on it, and HairComparison::options does not keep it.
    std::function<bool(double)> progress{};
};

//! \throw InvalidInputException naming the option out of range (options.point_match, when set, as
//! validate_point_match_options).
void validate_compare_options(const CompareOptions& options);

//! Checks that `strands` can be compared; `name` ("A", "B") starts every message.
//! \throw InvalidInputException for no strands, strand offsets that do not fit the points
//! (check_strand_offsets), a strand without points, a non-finite point (naming strand and point),
//! `lengths` that do not hold one entry per strand, or a length that is negative or not finite
//! (naming the strand).
void check_comparable(const HairStrands& strands, const char* name);

//! Strands resampled at matched arc lengths: strand s's sample i is the point of its polyline at
//! arc length (i / (K - 1)) L_s, L_s its polyline's length (chord lengths summed in double from the
//! float32 points), interpolated linearly on the chord it falls on; sample 0 is the first point,
//! sample K - 1 the last. A strand of one point, or of length 0, has all its samples there.
struct ResampledStrands
{
    int samples{0};                  //!< K
    std::vector<double> coordinates; //!< 3 K doubles a strand: x0 y0 z0 x1 y1 z1 ..., head units

    std::size_t strand_count() const
    {
        return samples > 0 ? coordinates.size() / (3 * static_cast<std::size_t>(samples)) : 0;
    }
    const double* strand(std::size_t s) const
    {
        return coordinates.data() + 3 * static_cast<std::size_t>(samples) * s;
    }
};

//! Resamples every strand (ResampledStrands), in parallel.
//! \throw InvalidInputException for samples outside [min_compare_samples, max_compare_samples] and
//! as check_comparable (with `name`).
ResampledStrands resample_strands(const HairStrands& strands, int samples,
                                  const char* name = "hair");

//! The squared Euclidean distance of two strands' 3K-vectors of matched samples,
//! sum_i |a_i - b_i|^2 (head units squared), summed in a fixed order (four interleaved partial
//! sums over the 3 K coordinates, then (s0 + s1) + (s2 + s3)), so that it is the same bits on
//! every machine. `a` and `b` point at 3 K coordinates each (ResampledStrands::strand).
double matched_squared_distance(const double* a, const double* b, int samples);
//! The RMS distance of two strands over their K matched samples:
//! sqrt(matched_squared_distance / K), head units.
double matched_rms_distance(const double* a, const double* b, int samples);

//! Summary of per-strand distances (head units). Quantiles interpolate linearly between the sorted
//! values d_(0) <= ... <= d_(n-1): q(p) = d_(j) + (h - j) (d_(j+1) - d_(j)), h = (n - 1) p,
//! j = floor(h) (numpy's default). Every field but count is NaN for no values.
struct DistanceSummary
{
    std::uint64_t count{0};
    double mean{statistics_nan};
    double median{statistics_nan}; //!< q(0.5)
    double p90{statistics_nan};    //!< q(0.9)
    double p95{statistics_nan};    //!< q(0.95)
    double max{statistics_nan};
};
//! \throw InvalidInputException for a non-finite or negative distance, naming its index.
DistanceSummary summarize_distances(const std::vector<double>& distances);

//! For each strand of one set (the "from" set), the strand of the other set nearest to it.
struct NearestStrands
{
    //! Per strand of the from set: the index of the strand of the other set nearest at matched arc
    //! lengths, i.e. with the least matched_squared_distance (so the least RMS distance); of
    //! equally near ones, the smallest index.
    std::vector<std::uint32_t> nearest;
    std::vector<double> distance; //!< that RMS distance, head units
    DistanceSummary summary;      //!< of `distance`
};

//! The exact nearest strand in `to` of every strand of `from` (both resampled with the same K):
//! a k-d tree (nanoflann) over the 3K-dimensional sample vectors of `to`, whose Euclidean
//! distance is sqrt(K) times the RMS distance, queried in parallel. Exact, not approximate: no
//! branch is pruned that could hold a strand as near as the best one found (the pruning bound is
//! widened by a relative 1e-9 against rounding), and candidates are compared by their full
//! distance with the smaller index winning a tie, so the result is the brute-force answer and
//! never depends on the thread count.
//! \throw InvalidInputException when either set has no strands or their sample counts differ, or
//! for threads < 0.
NearestStrands nearest_strands(const ResampledStrands& from, const ResampledStrands& to,
                               int threads = 0);

//! Nearest-strand distances in both directions.
struct StrandDistances
{
    int samples{0};        //!< K
    NearestStrands a_to_b; //!< for each strand of A, its nearest strand of B
    NearestStrands b_to_a; //!< for each strand of B, its nearest strand of A
    //! Over all n_A + n_B distances of both directions (a symmetric, Chamfer-like measure).
    DistanceSummary symmetric;
    //! max(a_to_b.summary.max, b_to_a.summary.max): the Hausdorff distance of the two sets under
    //! the RMS distance at matched arc lengths, head units.
    double hausdorff{statistics_nan};
};

//! Resamples A and B with options.samples and finds the nearest strands both ways.
//! \throw InvalidInputException as validate_compare_options and check_comparable ("A", "B").
//! \throw ComparisonCancelled when options.progress returns false.
StrandDistances strand_distances(const HairStrands& a, const HairStrands& b,
                                 const CompareOptions& options = {});

//! Points along strands with the direction of the strand at each, for the point match.
struct DirectedPoints
{
    //! 3 floats a point, x y z, head units, strand by strand from root to tip.
    std::vector<float> positions;
    //! 3 floats a point: the unit tangent there, pointing from the root towards the tip; 0 0 0
    //! where the strand has no direction (a strand of one point or of length 0).
    std::vector<float> directions;

    std::size_t size() const { return positions.size() / 3; }
};

//! The points of every strand at arc-length spacing `spacing` (head units) and their unit
//! tangents. Strand s of length L_s (chord lengths summed in double, as for ResampledStrands), its
//! polyline p(u) parametrised by arc length u in [0, L_s] (linear on each chord), gets the
//! n_s = floor(L_s / h) + 1 points x_j = p(j h), j = 0 .. n_s - 1 (x_0 the root; the tip only when
//! h divides L_s; one point, the root, when L_s = 0), each with the central difference
//! t_j = p(min(j h + h, L_s)) - p(max(j h - h, 0)) normalised to unit length (one-sided within
//! h of either end: x_1 - x_0 at the root, tip - x_{n-2} at the last point). With spacing 0 the
//! points are the strand's own p_0 .. p_{m-1} and t_j = p_{min(j+1, m-1)} - p_{max(j-1, 0)},
//! normalised. Coordinates are computed in double and kept as float32; a zero difference
//! leaves the direction 0 0 0. In parallel; the same bits for any thread count.
//! \throw InvalidInputException for a spacing that is negative or not finite, as
//! check_comparable (with `name`), and for more than max_point_match_points points (naming the
//! count and suggesting a larger spacing).
DirectedPoints directed_points(const HairStrands& strands, double spacing,
                               const char* name = "hair");

//! The point match at one pair of thresholds.
struct PointMatchScore
{
    PointMatchThreshold threshold;    //!< d (cm) and theta (degrees)
    std::uint64_t matched_a{0};       //!< A's points with a matching point of B
    std::uint64_t matched_b{0};       //!< B's points with a matching point of A
    double precision{statistics_nan}; //!< matched_a / PointMatch::points_a, in [0, 1]
    double recall{statistics_nan};    //!< matched_b / PointMatch::points_b, in [0, 1]
    //! The harmonic mean 2 P R / (P + R); 0 when P = R = 0.
    double f1{statistics_nan};
};

//! Point precision, recall and F1 of A (fitted or generated) against B (the reference), the
//! figures strand-reconstruction papers report: a point a of one set matches when some point b of
//! the other set has |a - b| <= d and angle(t_a, t_b) <= theta, i.e. t_a . t_b >= cos(theta),
//! with t the unit tangents of directed_points (signed: root to tip, so a strand traced the other
//! way round does not match; a point without a direction matches by distance alone).
//! Precision is the fraction of A's points that match, recall the fraction of B's.
struct PointMatch
{
    double spacing_cm{0.0};    //!< PointMatchOptions::spacing_cm
    std::uint64_t points_a{0}; //!< A's points (directed_points), >= 1
    std::uint64_t points_b{0};
    std::vector<PointMatchScore> scores; //!< one per threshold, in the options' order
};

//! The point match of A against B (`options.point_match`, which must be set; its spacing and
//! distances in cm, converted to head units with `units`). Exact: each point's candidates are
//! found by a k-d tree (nanoflann) over the other set's points in the 6-dimensional space of
//! (x, lambda t), in which a pair that matches at (d, theta) is at most
//! sqrt(d^2 + lambda^2 (2 - 2 cos theta)) apart, so points far away or pointing elsewhere are
//! pruned alike; the search radius is widened against rounding, and every candidate is tested by
//! |a - b|^2 <= d^2 and t_a . t_b >= cos(theta) in double. So the counts are those of brute
//! force, integers, the same for any thread count.
//! \throw InvalidInputException as validate_compare_options, validate_point_match_options,
//! check_comparable ("A", "B") and directed_points, when options.point_match is empty, or for
//! units whose cm_per_unit is not finite and > 0.
//! \throw ComparisonCancelled when options.progress returns false.
PointMatch point_match(const HairStrands& a, const HairStrands& b, const LengthUnit& units,
                       const CompareOptions& options = {});

//! How far apart two samples' distributions are, with F_A, F_B their empirical distribution
//! functions.
struct DistributionDistance
{
    std::uint64_t count_a{0};
    std::uint64_t count_b{0};
    //! Two-sample Kolmogorov-Smirnov statistic D = sup_x |F_A(x) - F_B(x)|, in [0, 1].
    double ks_statistic{statistics_nan};
    //! Its asymptotic p-value under the hypothesis that both samples come from one continuous
    //! distribution: kolmogorov_survival(sqrt(n_A n_B / (n_A + n_B)) D).
    double ks_p_value{statistics_nan};
    //! 1-Wasserstein (earth mover's) distance integral |F_A(x) - F_B(x)| dx, in the values' unit.
    double wasserstein{statistics_nan};
};

//! The distance of two samples' distributions (ties handled exactly: F steps over all equal
//! values at once).
//! \throw InvalidInputException for an empty sample or a non-finite value (naming the sample and
//! index).
DistributionDistance distribution_distance(std::vector<double> a, std::vector<double> b);

//! Kolmogorov's limiting distribution's survival function Q(lambda) = P(K > lambda) =
//! 2 sum_{k>=1} (-1)^(k-1) exp(-2 k^2 lambda^2); 1 for lambda <= 0. Evaluated through that series
//! for lambda >= 1.18 and through its Jacobi-theta form 1 - sqrt(2 pi) / lambda sum_{k>=1}
//! exp(-(2k - 1)^2 pi^2 / (8 lambda^2)) below, so both converge in a few terms (absolute error
//! under 1e-15).
double kolmogorov_survival(double lambda);

//! The two length distributions (HairStrands::lengths).
struct LengthComparison
{
    SampleStatistics a;            //!< A's lengths, head units
    SampleStatistics b;            //!< B's lengths, head units
    DistributionDistance absolute; //!< of the lengths; wasserstein in head units
    //! Of the relative lengths L / mean(L), each set divided by its own mean (no unit): the
    //! shapes of the distributions, whatever their scale. All NaN when a set's mean length is 0.
    DistributionDistance relative;
};

//! \throw InvalidInputException as check_comparable ("A", "B").
LengthComparison length_comparison(const HairStrands& a, const HairStrands& b);

//! The roots of both sets on one scalp triangle.
struct TriangleCoverage
{
    std::uint32_t triangle{0}; //!< index in the head's mesh
    double area_cm2{0.0};
    std::uint32_t roots_a{0};
    std::uint32_t roots_b{0};
    //! roots_a / area_cm2, strands per cm^2 (0 for a zero-area triangle)
    double density_a{0.0};
    double density_b{0.0};
    double density_difference{0.0}; //!< density_a - density_b, strands per cm^2
};

//! How the roots of A and B cover a head's scalp. Each root is attributed to its nearest scalp
//! triangle (root_density_map); a triangle is covered by a set when at least one of its roots is
//! attributed to it. Areas in cm^2; fractions of the scalp's area.
struct RootCoverage
{
    double scalp_area_cm2{0.0};
    double covered_a_cm2{0.0};
    double covered_b_cm2{0.0};
    double covered_both_cm2{0.0};   //!< by A and by B
    double covered_either_cm2{0.0}; //!< by A or by B
    double fraction_a{0.0};         //!< covered_a_cm2 / scalp_area_cm2
    double fraction_b{0.0};
    double fraction_both{0.0};
    //! Jaccard index of the covered areas: covered_both_cm2 / covered_either_cm2 (1 when the same
    //! triangles are covered, 0 when none in common; NaN when neither covers any area).
    double jaccard{statistics_nan};
    std::uint64_t roots_a{0}; //!< A's strands (each has a root)
    std::uint64_t roots_b{0};
    //! Roots farther than options.off_scalp_tolerance_cm from their triangle (they still count
    //! on it): hair that does not grow from this scalp, e.g. not aligned with the head.
    std::uint64_t off_scalp_a{0};
    std::uint64_t off_scalp_b{0};
    double max_root_distance_a{0.0}; //!< head units
    double max_root_distance_b{0.0};
    //! Every scalp triangle, sorted by index, with or without roots.
    std::vector<TriangleCoverage> triangles;
};

//! \throw InvalidInputException as validate_compare_options and check_comparable ("A", "B").
//! \throw ComparisonCancelled when options.progress returns false.
RootCoverage root_coverage(const HairStrands& a, const HairStrands& b, const Head& head,
                           const CompareOptions& options = {});

//! Every figure of a comparison, every length in cm: the figures above measure in head units,
//! and compare_hair multiplies their lengths (distances and their summaries, Hausdorff, the
//! lengths and their Wasserstein distance, maximum root distances) by units.cm_per_unit.
struct HairComparison
{
    CompareOptions options; //!< those compared with, without their progress callback
    LengthUnit units;       //!< the head's, which the figures were measured in
    std::uint64_t strands_a{0};
    std::uint64_t strands_b{0};
    std::uint64_t points_a{0};
    std::uint64_t points_b{0};
    StrandDistances distances;
    //! The point match (already in cm and degrees), when options.point_match was set.
    std::optional<PointMatch> point_match;
    LengthComparison lengths;
    RootCoverage coverage;
};

//! Every figure of A against B on `head`: the same values as strand_distances, point_match (when
//! options.point_match is set; with the head's units), length_comparison and root_coverage,
//! lengths in cm, with or without options.progress.
//! \throw InvalidInputException as validate_compare_options and check_comparable ("A", "B").
//! \throw ComparisonCancelled when options.progress returns false.
HairComparison compare_hair(const HairStrands& a, const HairStrands& b, const Head& head,
                            const CompareOptions& options = {});

} // namespace hair
