#pragma once

// Figures that let a user judge generated (or imported) hair against what was asked for: counts,
// areas and densities, lengths and their histogram against the requested truncated Gaussian,
// offsets from the key strand per control point, and the density of roots over the scalp.
// docs/statistics.md defines every figure with its formula and units.
//
// Two kinds of function:
//  - figures of any hair (a HairStrands, and a Head for the root map): length_statistics,
//    length_histogram, relative_length_histogram, root_density_map. Imported hair uses these.
//  - figures of generated hair against its style (StyleDocument + Head + the HairStrands that
//    generate_style made from them): wisp_* and style_* functions, and the bundles
//    wisp_statistics / style_statistics that the statistics dock, the Python module and
//    `hairgen stats` show. The single figures are in head units, as the strands are; the bundles
//    report every length in cm (converted once, through the head's cm_per_unit, where they are
//    made), like the parameters they are compared with. They check that the strands are the document's (wisp ids in order,
//    strand counts, key lengths, point counts, and every root where the document draws it) and
//    throw InvalidInputException naming the wisp and strand otherwise.
// Nothing here prints; results are the same for any thread count.

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "hair/analysis/head_penetration.h"
#include "hair/generation/hair_strands.h"
#include "hair/head/head.h"
#include "hair/style/style_document.h"

namespace hair {

//! Quiet NaN: the value of a figure that does not exist (the mean of no values).
constexpr double statistics_nan = std::numeric_limits<double>::quiet_NaN();

//! Count, mean, population standard deviation (divides by count), minimum and maximum of a set of
//! values. With count 0 the other fields are NaN.
struct SampleStatistics
{
    std::uint64_t count{0};
    double mean{statistics_nan};
    double sd{statistics_nan};
    double min{statistics_nan};
    double max{statistics_nan};
};

//! Strands [first, first + count) of a HairStrands.
struct StrandSpan
{
    std::uint32_t first{0};
    std::uint32_t count{0};
};
//! Every strand.
StrandSpan all_strands(const HairStrands& strands);
//! The strands of one wisp range.
StrandSpan wisp_strands(const HairStrands::WispRange& range);

//! Equal-width bins over [lower, upper]: bin i is [lower + i w, lower + (i + 1) w), the last one
//! closed, w = (upper - lower) / bins. Values within 8 float32 ulps of the range's magnitude
//! outside it count in the end bins (lengths are float32 roundings of values inside it); values
//! further out count in `below` / `above`.
struct Histogram
{
    double lower{0.0};
    double upper{1.0};
    std::vector<std::uint64_t> counts; //!< one per bin
    std::uint64_t below{0};            //!< values under the range
    std::uint64_t above{0};            //!< values over the range
    //! Expected count per bin under a model (add_expected_counts); empty when there is none.
    std::vector<double> expected;

    int bins() const { return static_cast<int>(counts.size()); }
    double bin_lower(int i) const;
    double bin_upper(int i) const;
    //! The bin of `value`: -1 below the range, bins() above it (see the tolerance above).
    int bin_of(double value) const;
    //! Counts `value` in its bin, or in below / above.
    void add(double value);
};

//! Most bins a histogram may have.
constexpr int max_histogram_bins = 100000;

//! An empty histogram of `bins` bins over [lower, upper].
//! \throw InvalidInputException for bins outside [1, max_histogram_bins] or a range that is not
//! finite with lower < upper.
Histogram make_histogram(double lower, double upper, int bins);

//! A normal distribution N(mean, sd^2) truncated to [lower, upper] (Random::truncated_normal).
//! sd 0 puts all mass at the mean.
struct TruncatedNormal
{
    double mean{0.0};
    double sd{0.0};
    double lower{0.0};
    double upper{0.0};

    //! Probability of [a, b] (clipped to [lower, upper]), through the normal CDF
    //! Phi(z) = erfc(-z / sqrt 2) / 2. With sd 0: 1 when a <= mean <= b, else 0.
    double probability(double a, double b) const;
};

//! The member length distribution the generator draws for a wisp with these parameters and key
//! strand length K (head units): mean 0.95 K, sd length_sd K, truncated to [0.90 K, 1.00 K]
//! (wisp_generator.h).
TruncatedNormal requested_length_distribution(const DistributionParams& params, double key_length);

//! Adds the expected counts of `n` draws from `model` (head units) to `h.expected` (created with
//! zeros when empty), where the histogram counts length / scale: bin i expects
//! n * model.probability(scale * bin_lower(i), scale * bin_upper(i)). With scale 1 the histogram
//! is in head units; with scale K it counts relative lengths L / K, so wisps of different K pool.
//! A point mass (sd 0) goes to bin_of(float(mean) / scale), where the float32 lengths it predicts
//! fall; mass outside the histogram's range is not added. Repeated calls pool several models.
//! \throw InvalidInputException for n < 0 or scale <= 0 (not finite), or an `expected` whose size
//! is not the bin count.
void add_expected_counts(Histogram& h, const TruncatedNormal& model, double n, double scale = 1.0);

//! Pearson's chi-square test of a histogram's counts against its expected counts.
struct GoodnessOfFit
{
    double chi_square{0.0}; //!< sum over groups of (observed - expected)^2 / expected
    //! groups - 1 (the model is the request, nothing is fitted); 0 = no test
    int degrees_of_freedom{0};
    int groups{0}; //!< bins after merging
    //! P(chi-square with that many degrees >= chi_square); NaN when no test
    double p_value{statistics_nan};
};

//! Merges neighbouring bins from the left until each group expects at least `min_expected` (a
//! short remainder joins the last group), counts `below` in the first group and `above` in the
//! last (the model expects nothing there, so they count against it), and sums Pearson's terms.
//! One group (e.g. sd 0, or fewer than 2 * min_expected strands) or none gives no test: 0 degrees
//! of freedom and a NaN p-value. The p-value is Boost.Math's regularised upper incomplete gamma.
//! \throw InvalidInputException when `h.expected` does not hold one value per bin, or for
//! min_expected not positive and finite.
GoodnessOfFit chi_square_fit(const Histogram& h, double min_expected = 5.0);

//! One-sample Kolmogorov-Smirnov test of a sample against a continuous distribution.
struct KolmogorovSmirnovFit
{
    std::uint64_t count{0};           //!< values tested
    double statistic{statistics_nan}; //!< D = sup_x |F_n(x) - F(x)|
    //! P(D >= statistic) under the model, from the Kolmogorov distribution at
    //! (sqrt n + 0.12 + 0.11 / sqrt n) D (Stephens' approximation of the finite-n distribution,
    //! good to about 1% for n >= 5); NaN when no test
    double p_value{statistics_nan};
};

//! The test of `values` (sorted here) against the continuous, non-decreasing CDF `cdf`. No values
//! give no test. \throw InvalidInputException for a non-finite value.
KolmogorovSmirnovFit ks_fit(std::vector<double> values, const std::function<double(double)>& cdf);

//! Q_KS(lambda) = 2 sum_{k >= 1} (-1)^(k-1) exp(-2 k^2 lambda^2), the Kolmogorov distribution's
//! upper tail (1 for lambda <= 0.18, where the series converges too slowly to matter).
double kolmogorov_upper_tail(double lambda);

//! Per control point index i of a key strand (0 = the root): statistics over the member points that
//! correspond to control point i.
//! Member polylines are sampled like their key strand (samples_per_segment points per segment), so
//! member point j = i * samples_per_segment lies at control point i of the member's own curve.
//! A member cut at its length keeps its points before the cut unchanged and ends with a point
//! interpolated on the cut chord (or, shorter in full, its last point moved along its last chord
//! to its length); that last point is never counted, so index i counts the members whose point j
//! is not their last one: j + 1 <
//! strand_size. Hence counts fall towards the tip and the last control point is rarely reached.
struct OffsetProfile
{
    //! |p_j - k_j|: distance from the member's point to the key strand's point at control point i
    //! (head units). Index 0 is the root's distance from the key strand's root.
    std::vector<SampleStatistics> key_distance;
    //! |(p_j - p_0) - (k_j - k_0)|: the same with the member's root shift taken out, i.e. the length
    //! of the offset the generator adds in the key strand's frame (0 at index 0, |o0| at index 1,
    //! then |o0| + offset_growth (i - 1) without shape variation).
    std::vector<SampleStatistics> offset;
};

//! Weighted least-squares line through OffsetProfile::offset means against control point index,
//! over indices i >= 1 with members, weights = counts: mean_i ~ intercept + slope (i - 1).
//! The paper's model has slope = offset_growth and intercept = E|o0| = 3/4 max_offset.
struct LinearFit
{
    double slope{statistics_nan};     //!< head units per control point
    double intercept{statistics_nan}; //!< at index 1, head units
    int points{0};                    //!< indices used; slope needs 2
};
LinearFit fit_offset_growth(const OffsetProfile& profile);

//! What the shape operators (issue 13) do to a wisp's members, measured from their points relative
//! to the key strand in its rotation-minimising frame. Member point j lies at key strand sample j
//! (members are sampled like their key strand, member_samples_per_segment). For each member the
//! points from its first control point on, its last (cut) point excluded, are used when there are
//! at least 4: v_j = (p_j - p_0) - (k_j - k_0) (the offset, root shift taken out) in the frame's
//! normal and binormal q_j, and e_j its residual from its least-squares line in key arc length s.
//! Each figure reads as its operator's parameter when that operator alone shapes the wisp (with the
//! paper's model under it); all lengths in cm.
struct ShapeFigures
{
    std::uint64_t members{0}; //!< members measured
    std::uint64_t points{0};  //!< points measured
    //! RMS of |e_j| over the points. A curl of radius r gives r.
    double residual_rms{statistics_nan};
    double curl_radius{statistics_nan}; //!< = residual_rms
    //! Key strand arc length per turn of e about the key strand: 2 pi sum(ds) / |sum(d angle)|.
    double curl_pitch{statistics_nan};
    //! sqrt(2) residual_rms: a planar sinusoid of amplitude A gives A.
    double wave_amplitude{statistics_nan};
    //! sqrt(mean |e_j|^2 / f_j^2) over the points at key arc fraction f_j >= 0.25: frizz growing
    //! linearly to RMS A at the tip gives A.
    double frizz_amplitude{statistics_nan};
    //! Turns per cm of key strand of q about the key strand (signed; + = right-handed about the
    //! tangent). A twist of t turns per cm gives t.
    double twist{statistics_nan};
    //! Sum over members of the distance from the key strand (across it) at the member's last point
    //! before its tip, over the sum of that at the point halfway to it. About 1 (a little more, from
    //! offset growth) without a clump; a clump brings the tips in.
    double clump_ratio{statistics_nan};
};

//! Roots counted on one triangle of the head.
struct TriangleRoots
{
    std::uint32_t triangle{0}; //!< index in the head's mesh
    std::uint32_t roots{0};    //!< strands rooted on it
    double area_cm2{0.0};
    double density{0.0}; //!< roots / area_cm2, strands per cm^2 (0 for a zero-area triangle)
};

//! A strand without a root (no points) in RootDensityMap::root_triangle.
constexpr std::uint32_t no_root_triangle = std::numeric_limits<std::uint32_t>::max();

//! Strands rooted per triangle over a domain of head triangles. sum(density * area_cm2) = sum(roots)
//! = the strands with a root.
struct RootDensityMap
{
    //! Sorted by triangle index: every triangle of the domain (the scalp, or a wisp's triangles),
    //! with or without roots, and any other triangle that got roots.
    std::vector<TriangleRoots> triangles;
    double domain_area_cm2{0.0}; //!< area of the domain's triangles
    std::uint64_t roots{0};      //!< strands with a root (at least one point)
    //! Per strand of the span, in order: the triangle its root is attributed to (no_root_triangle
    //! for a strand without points) and the distance of its first point from that triangle (head
    //! units; NaN without points).
    std::vector<std::uint32_t> root_triangle;
    std::vector<double> root_distance;
    //! Strands (indices into the HairStrands) whose root is farther from its triangle than the
    //! tolerance (StatisticsOptions::off_scalp_tolerance_cm), in order.
    std::vector<std::uint32_t> off_scalp_strands;
    double max_root_distance{0.0}; //!< head units
};

//! Options of the statistics of generated hair.
struct StatisticsOptions
{
    int bins{20};             //!< length histogram bins, in [1, max_histogram_bins]
    double min_expected{5.0}; //!< chi_square_fit's least expected count per group, > 0
    //! A root farther than this from its triangle counts as off the scalp (cm, so the same for
    //! heads in any units; the default, 0.1 mm, is far above float32 rounding on any head).
    double off_scalp_tolerance_cm{0.01};
    //! The seed the strands were generated with when it was not the style's
    //! (GenerationOptions::override_seed); it decides the strand counts and roots.
    std::optional<std::uint64_t> seed{};
};

//! \throw InvalidInputException naming the option out of range.
void validate_statistics_options(const StatisticsOptions& options);

// ---------------------------------------------------------------------------------------------
// Figures of any hair.

//! Statistics of HairStrands::lengths over `span` (head units).
//! \throw InvalidInputException for a bad layout (check_strand_offsets), lengths that do not hold
//! one entry per strand, or a span past the strands.
SampleStatistics length_statistics(const HairStrands& strands, StrandSpan span);

//! Histogram of HairStrands::lengths over `span` (head units), over [lower, upper]; no expectation.
//! \throw InvalidInputException as length_statistics and make_histogram.
Histogram length_histogram(const HairStrands& strands, StrandSpan span, double lower, double upper,
                           int bins);

//! Relative lengths L / K of every strand, K the key_length of its wisp range (so strands of wisps
//! with different key strands pool): their statistics, and their histogram over [lower, upper].
//! \throw InvalidInputException as length_statistics, for a bad wisp layout (check_strand_layout)
//! and for a wisp range with strands and no positive key_length.
SampleStatistics relative_length_statistics(const HairStrands& strands);
Histogram relative_length_histogram(const HairStrands& strands, double lower, double upper,
                                    int bins);

//! Roots of the strands in `span` attributed to their nearest scalp triangle (the head's AABB
//! tree; the head's current scalp is the domain), with each root's distance from it: for hair
//! that does not come from a style, e.g. imported hair. A root farther than
//! options.off_scalp_tolerance_cm is listed in off_scalp_strands (it still counts on its nearest
//! triangle). Only options.off_scalp_tolerance_cm is used.
//! \throw InvalidInputException as length_statistics (lengths excepted), for non-finite roots
//! (naming the strand), and for a bad tolerance.
RootDensityMap root_density_map(const HairStrands& strands, const Head& head, StrandSpan span,
                                const StatisticsOptions& options = {});

// ---------------------------------------------------------------------------------------------
// Figures of generated hair against its style. `strands` must be generate_style(doc, head, ...)
// or generate_wisp(doc, id, head, ...) output (any thread count or preview fraction), made with
// the style's seed or options.seed. Each throws InvalidInputException naming the wisp (and strand)
// when the strands do not match the document: a wisp id missing from either, wisp ranges not in
// the document's order (style functions), more strands than the wisp can have, another key strand
// length, a member with more points than its key strand, a root away from where the document
// draws it (root maps); and for bad options.

//! Strand count, area and densities of a wisp or of the whole style.
struct DensityFigures
{
    std::uint64_t strand_count{0};
    double area{0.0}; //!< head units squared (style: sum over wisps)
    double area_cm2{0.0};
    //! Wisp: params.density. Style: the area-weighted mean of its wisps', i.e.
    //! expected_strand_count / area_cm2. Strands per cm^2.
    double requested_density{0.0};
    double achieved_density{0.0}; //!< strand_count / area_cm2 (0 where area_cm2 is 0)
    //! requested density * area_cm2 (the generator makes its floor, plus one with the probability
    //! of its fractional part; a preview makes that fraction of it).
    double expected_strand_count{0.0};
};
DensityFigures wisp_density(const StyleDocument& doc, const Head& head, const HairStrands& strands,
                            std::uint32_t wisp_id, const StatisticsOptions& options = {});
DensityFigures style_density(const StyleDocument& doc, const Head& head, const HairStrands& strands,
                             const StatisticsOptions& options = {});

//! Key strand arc lengths (head units, build_key_strand) over the document's wisps.
//! \throw InvalidInputException as build_key_strand.
SampleStatistics key_length_statistics(const StyleDocument& doc, const Head& head);

//! A wisp's member lengths (head units) in options.bins bins over [0.90 K, 1.00 K], with the
//! expected counts of its strand count under requested_length_distribution.
Histogram wisp_length_histogram(const StyleDocument& doc, const Head& head,
                                const HairStrands& strands, std::uint32_t wisp_id,
                                const StatisticsOptions& options = {});
//! Relative lengths L / K of all strands in options.bins bins over [0.90, 1.00], with the pooled
//! expected counts of every wisp (add_expected_counts with scale K per wisp).
Histogram style_length_histogram(const StyleDocument& doc, const Head& head,
                                 const HairStrands& strands, const StatisticsOptions& options = {});

//! Offsets of a wisp's members per control point index (OffsetProfile).
OffsetProfile wisp_offset_profile(const StyleDocument& doc, const Head& head,
                                  const HairStrands& strands, std::uint32_t wisp_id,
                                  const StatisticsOptions& options = {});
//! Per control point index, pooled over every wisp that has that index.
OffsetProfile style_offset_profile(const StyleDocument& doc, const Head& head,
                                   const HairStrands& strands,
                                   const StatisticsOptions& options = {});

//! A wisp's roots per triangle over its own triangles. Each root is attributed to the triangle it
//! was sampled on (member_roots replays the draw: exact, and no search); root_distance is its first
//! point's distance from the replayed root (float32 rounding only). A root farther than the
//! rounding allows means the strands are not this document's: InvalidInputException.
RootDensityMap wisp_root_density_map(const StyleDocument& doc, const Head& head,
                                     const HairStrands& strands, std::uint32_t wisp_id,
                                     const StatisticsOptions& options = {});
//! The same for every wisp, over the head's scalp (and any wisp triangle off it); overlapping
//! wisps add up.
RootDensityMap style_root_density_map(const StyleDocument& doc, const Head& head,
                                      const HairStrands& strands,
                                      const StatisticsOptions& options = {});

//! The shape figures of one wisp, and pooled over the style (sums over every wisp's members).
ShapeFigures wisp_shape_figures(const StyleDocument& doc, const Head& head,
                                const HairStrands& strands, std::uint32_t wisp_id,
                                const StatisticsOptions& options = {});
ShapeFigures style_shape_figures(const StyleDocument& doc, const Head& head,
                                 const HairStrands& strands, const StatisticsOptions& options = {});

//! Every figure of one wisp, every length in cm (the single figures' head units times the head's
//! cm_per_unit): key_length, length, length_histogram's range, offsets, offset_growth_fit and
//! root_density's distances. Counts, fits' statistics and p-values, areas in cm^2 and densities
//! per cm^2 are as the single figures give them; density.area stays in head units squared.
struct WispStatistics
{
    std::uint32_t wisp_id{0};
    std::string name;
    DistributionParams params;     //!< what was requested (lengths in cm)
    std::uint32_t first_strand{0}; //!< its strands in the HairStrands
    DensityFigures density;
    double key_length{0.0};     //!< cm
    SampleStatistics length;    //!< member lengths, cm
    Histogram length_histogram; //!< cm, [0.90 K, 1.00 K], with expected counts
    GoodnessOfFit length_fit;   //!< chi_square_fit(length_histogram, min_expected)
    //! ks_fit of the member lengths against requested_length_distribution (no test at sd 0)
    KolmogorovSmirnovFit length_ks;
    OffsetProfile offsets;       //!< cm
    LinearFit offset_growth_fit; //!< cm per control point, cm; compare params.offset_growth
    RootDensityMap root_density; //!< over the wisp's triangles; distances in cm
    ShapeFigures shape;          //!< shape operators' figures, cm
    //! Keeping hair out of the head (StyleDocument::collision): member points the generator
    //! moved out and its largest move, cm (0 when it is off).
    std::uint64_t points_pushed{0};
    double max_push_cm{0.0};
    //! With the collision on, in style_statistics: this wisp's member points measured against the
    //! head (measure_head_penetration over its strands; the generator's figures included).
    //! Left at zero when it is off, and by wisp_statistics.
    HeadPenetration head;
};

//! Every figure of the whole style, and of each wisp in document order; lengths in cm as in
//! WispStatistics.
struct StyleStatistics
{
    std::string style_name;
    std::uint64_t seed{0}; //!< the seed the strands were generated with
    LengthUnit units;      //!< the head's, which the figures were measured in
    StatisticsOptions options;
    std::uint64_t point_count{0};
    DensityFigures density;
    SampleStatistics key_length;         //!< over wisps, cm
    SampleStatistics length;             //!< all strands, cm
    SampleStatistics relative_length;    //!< all strands, L / K
    Histogram relative_length_histogram; //!< [0.90, 1.00], pooled expected counts
    GoodnessOfFit relative_length_fit;
    //! ks_fit of L / K against the wisps' requested distributions pooled by strand count; wisps
    //! with length_sd 0 (a point mass, not a continuous model) are left out
    KolmogorovSmirnovFit relative_length_ks;
    OffsetProfile offsets;       //!< pooled per control point index, cm
    LinearFit offset_growth_fit; //!< cm per control point, cm
    RootDensityMap root_density; //!< over the scalp; distances in cm
    ShapeFigures shape;          //!< pooled over the wisps, cm
    //! With the style's head collision on: the generator's moves and the member points inside
    //! the head, measured exactly (measure_head_penetration); left at zero when it is off.
    bool head_collision{false};
    double head_margin_cm{0.0};
    HeadPenetration head;
    std::vector<WispStatistics> wisps;
};

WispStatistics wisp_statistics(const StyleDocument& doc, const Head& head,
                               const HairStrands& strands, std::uint32_t wisp_id,
                               const StatisticsOptions& options = {});
//! A wisp's head penetration measured earlier for the same strands, or nullopt to measure it:
//! a caller that regenerates a few wisps at a time (the application's statistics worker) keeps
//! each wisp's WispStatistics::head by the wisp's generation and hands them back here, so that
//! only changed wisps are measured again. The answer must be what measuring would give.
using KnownPenetration = std::function<std::optional<HeadPenetration>(std::uint32_t wisp_id)>;

//! Computes each wisp once (in parallel, merged in document order) and pools the style's figures
//! from them; the same values as the single-figure functions, lengths times cm_per_unit. With the
//! head collision on, each wisp's strands are measured against the head (WispStatistics::head,
//! unless `known` has them) and the style's StyleStatistics::head pools them.
StyleStatistics style_statistics(const StyleDocument& doc, const Head& head,
                                 const HairStrands& strands, const StatisticsOptions& options = {},
                                 const KnownPenetration& known = {});

} // namespace hair
