#pragma once
// Fitting wisps to captured hair (issue 14): reference strands, read into a head's units and
// frame, become a style document of K wisps (the paper's model, section 3) whose regenerated hair
// is like the reference. In four steps, each a function of its own here:
//  1. attach_roots: each strand's root to its closest scalp point; strands too far from the scalp
//     are reported and left out (or snapped onto it), strands of fewer than 2 points left out;
//  2. the strands clustered into K wisps by root position and shape, each wisp one connected set
//     of scalp triangles (fit_style, "Clustering");
//  3. fit_key_strand: each wisp's key strand, Catmull-Rom control points fitted by least squares
//     to the wisp's central strand;
//  4. fit_length_model and fit_offset_model: each wisp's distribution parameters, the inverse of
//     what the generator (wisp_generator.h) draws.
// Every result is the same, bit for bit, for the same inputs and seed, whatever the thread count.
// Lengths a user gives are cm; geometry is in head units.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "hair/base/errors.h"
#include "hair/generation/hair_strands.h"
#include "hair/head/head.h"
#include "hair/style/style_document.h"

namespace hair {

//! What a wisp's key strand is fitted to: its central strand.
enum class KeyEstimate
{
    //! The mean of the members at matched arc lengths from their roots, each relative to its own
    //! root: the generator's offsets are symmetric about the key strand, so this is the key
    //! strand itself, up to sampling noise.
    Mean,
    //! The member nearest that of the wisp (its medoid under squared distances at matched arc
    //! length fractions, which is the member nearest the mean): a real strand, for hair whose
    //! wisps are not the model's, at the cost of that strand's own offset from the key.
    Medoid
};

//! "mean", "medoid".
const char* to_string(KeyEstimate key);
//! \throw InvalidInputException naming the accepted values.
KeyEstimate parse_key_estimate(const std::string& text);

//! Thrown when FitOptions::progress asks to stop.
class FitCancelled : public HairError
{
public:
    FitCancelled() : HairError("fit cancelled") {}
};

//! How a style is fitted.
struct FitOptions
{
    int wisps{64};         //!< K, >= 1 and at most the usable strands (and their root triangles)
    std::uint64_t seed{1}; //!< seeds the clustering; also the document's seed
    //! A root farther than this from the scalp (cm) is off it: reported, and left out or snapped.
    double root_tolerance_cm{0.1};
    bool snap_roots{false}; //!< translate a strand whose root is off the scalp onto the scalp
    KeyEstimate key{KeyEstimate::Mean};
    //! The fitted key strand, as the generator samples it, is within this RMS distance (cm) of the
    //! central strand at matched arc length fractions, with the fewest control points that do it.
    double key_tolerance_cm{0.02};
    int samples{16}; //!< arc-length samples per strand for the clustering, in [2, 1024]
    //! Samples of the central strand the key strand is fitted to, in [8, 1024].
    int key_samples{64};
    //! The most control points a fitted key strand gets, in [2, key_samples / 2].
    int max_key_control_points{32};
    //! Weight of shape against root position in the clustering: a strand whose shape differs by
    //! 1 cm RMS from another's (relative to its root) is as far from it as a root shape_weight cm
    //! away. In (0, 1000].
    double shape_weight{1.0};
    int restarts{4}; //!< clusterings from different seeds; the one of least energy is kept, >= 1
    int threads{0};  //!< 0 = all; the result never depends on it
    std::string name{"fit"}; //!< the style's name
    //! Told the fraction of fit_style's work done, in [0, 1]: 0 first, never decreasing, 1 last;
    //! after the roots are attached, as each (piece, restart) clustering ends and as each wisp is
    //! fitted. Called from worker threads, one call at a time (under a lock). Returning false
    //! cancels: fit_style then throws FitCancelled. The result never depends on it.
    std::function<bool(double)> progress{};
};

//! \throw InvalidInputException naming the option out of range.
void validate_fit_options(const FitOptions& options);

//! Where the reference strands' roots are on the scalp.
struct RootAttachment
{
    double tolerance_cm{0.0};
    bool snapped{false}; //!< off-scalp strands were snapped (else left out)
    //! The strands used, ascending (reference indices), and per used strand its scalp triangle
    //! (the mesh's index) and the translation applied to it (zero but for snapped strands).
    std::vector<std::uint32_t> used;
    std::vector<std::uint32_t> triangle;
    std::vector<glm::dvec3> translation;
    std::vector<std::uint32_t> short_strands; //!< fewer than 2 points: left out
    std::vector<std::uint32_t> zero_length;   //!< 2 or more points all at one place: left out
    //! Roots farther than the tolerance from the scalp: left out, or used snapped.
    std::vector<std::uint32_t> off_scalp;
    //! The largest root distance from the scalp, over every strand of 2 points or more, cm
    double max_root_distance_cm{0.0};
};

//! Attaches each strand's root (its first point) to the closest point of `head`'s scalp.
//! \throw InvalidInputException for strand offsets that do not fit the points, a non-finite
//! point (naming strand and point), or a tolerance that is not finite and >= 0.
RootAttachment attach_roots(const HairStrands& reference, const Head& head, double tolerance_cm,
                            bool snap);

//! A key strand fitted to a curve.
struct KeyStrandFit
{
    std::vector<glm::dvec3> control_points; //!< [0] is the curve's first point, exactly
    //! RMS distance of the key strand, sampled as the generator samples it, from the curve, at
    //! matched arc length fractions of each one's own length, head units.
    double rms{0.0};
    double length{0.0}; //!< the key strand's length as the generator measures it, head units
};

//! Uniform Catmull-Rom control points for `curve` (at least 2 points, not all at one place), cut
//! or continued straight along its last chord to `length` when `length` > 0. For m = 2, 3, ...:
//! the least-squares fit (Eigen) of m control points, the first fixed at curve[0], to the curve's
//! points at their arc length fractions, then refined by squared distance minimisation (each
//! point's parameter moved to its foot on the spline, a Gauss-Newton step of the distances to the
//! spline's tangent lines) while the key strand, sampled with `samples_per_segment` as the
//! generator samples it, comes nearer the curve. The first m whose rms is at most `tolerance` is
//! returned; when `length` > 0 its curve's tip is first moved (secant method, up to 6 times) until
//! the key strand is `length` long to 1e-9 relative. Else the fit of least rms up to
//! `control_point_limit`. The refinement stops at the first step that does not help, so a fit is
//! near, not at, the best of its m control points.
//! \throw InvalidInputException for fewer than 2 points, a non-finite point, a curve of length 0,
//! control_point_limit outside [2, max_control_points], samples_per_segment outside [1, 64] or a
//! tolerance or length that is not finite and >= 0.
KeyStrandFit fit_key_strand(const std::vector<glm::dvec3>& curve, double tolerance,
                            int control_point_limit, int samples_per_segment, double length = 0.0);

//! The generator's length law (wisp_generator.h): a member's length L over its key strand's
//! length K is 0.95 + length_sd * Z, Z standard normal truncated to |length_sd * Z| <= 0.05.
//! This is the standard deviation of L / K under it: length_sd * sqrt(1 - 2 a phi(a) / (2 Phi(a)
//! - 1)), a = 0.05 / length_sd; 0 for length_sd = 0, rising to 0.05 / sqrt(3) (uniform on [0.90,
//! 1.00]) as length_sd grows.
double length_ratio_sd(double length_sd);

//! A wisp's lengths, fitted.
struct LengthModel
{
    //! K: the law is symmetric about 0.95 K, so K = mean(L) / 0.95 whatever length_sd is.
    double key_length{0.0};
    //! The length_sd whose length_ratio_sd equals the sample standard deviation of L / K (n - 1
    //! in the denominator; 0 for one length): found by bisection, 1 (the parameter's largest
    //! value, a near-uniform law) when the sample's is at or beyond the uniform law's.
    double length_sd{0.0};
    double ratio_sd{0.0};   //!< that sample standard deviation
    std::size_t outside{0}; //!< lengths with L / K outside the law's [0.90, 1.00] (1e-9 slack)
};

//! \throw InvalidInputException for no lengths, or a length that is not finite and > 0.
LengthModel fit_length_model(const std::vector<double>& lengths);

//! A wisp's offsets, fitted (head units).
struct OffsetModel
{
    double max_offset{0.0};
    double offset_growth{0.0};
};

//! The generator offsets a member at key strand parameter u (control point index) by
//! min(u, 1) o + max(u - 1, 0) g d in the key strand's rotation-minimising frame, o = R b with b
//! uniform in the unit ball and d = b / |b|, R the max_offset and g the growth. At matched arc
//! length only the part across the key strand is seen (the part along it shifts the member along
//! the key), and for a direction uniform on the sphere its squared share is 2/3 on average, so the
//! mean squared lateral offset is
//!   m(u) = 2/3 (0.6 R^2 u^2)                           for u < 1,
//!   m(u) = 2/3 (0.6 R^2 + 1.5 R g t + g^2 t^2), t = u - 1, for u >= 1
//! (E|b|^2 = 3/5, E|b| = 3/4). Given measured mean squares `mean_square` at `parameter` with
//! weights `weight` (e.g. members measured there), R, g >= 0 minimise the weighted squared error:
//! the linear least-squares fit of (R^2, R g, g^2) to start, then projected Gauss-Newton. g is 0
//! where no parameter is beyond 1 (a key strand of 2 control points has no growth).
//! \throw InvalidInputException for arrays of different sizes, a value that is not finite, a
//! negative weight or parameter.
OffsetModel fit_offset_model(const std::vector<double>& parameter,
                             const std::vector<double>& mean_square,
                             const std::vector<double>& weight);

//! One fitted wisp's figures (lengths in cm).
struct WispFit
{
    std::uint32_t wisp_id{0};
    std::uint32_t members{0};   //!< reference strands in the wisp
    std::uint32_t triangles{0}; //!< scalp triangles of the wisp
    //! Of them, triangles without roots that connect the others (sparse references).
    std::uint32_t connecting_triangles{0};
    double area_cm2{0.0};
    double density{0.0}; //!< members / area_cm2 (the document's, unless clamped to 2000)
    double key_length_cm{0.0};
    double mean_length_cm{0.0};
    double length_ratio_sd{0.0}; //!< LengthModel::ratio_sd
    std::size_t lengths_outside{0};
    double length_sd{0.0};
    double max_offset_cm{0.0};
    double offset_growth_cm{0.0};
    //! RMS distance across the key strand of the members from it at matched arc lengths, cm
    double lateral_rms_cm{0.0};
    int control_points{0};
    double key_rms_cm{0.0}; //!< KeyStrandFit::rms
    //! For KeyEstimate::Medoid: the reference index of the medoid strand.
    std::optional<std::uint32_t> medoid;
};

//! What a fit did and found.
struct FitReport
{
    std::uint64_t reference_strands{0};
    RootAttachment roots;
    //! Used strands whose roots are on a piece of the scalp (over shared edges) that got no wisp:
    //! K smaller than the pieces with hair. Left out.
    std::vector<std::uint32_t> unreached;
    std::uint64_t fitted_strands{0}; //!< strands in some wisp
    //! The clustering's energy: mean over the fitted strands of the squared distance to their
    //! wisp's centre in root position and weighted shape, cm^2.
    double energy_cm2{0.0};
    int restart{0};             //!< the restart kept
    std::vector<WispFit> wisps; //!< in document order
    double key_rms_mean_cm{0.0};
    double key_rms_max_cm{0.0};
    std::size_t keys_over_tolerance{0}; //!< wisps whose key strand's rms exceeds the tolerance
    std::size_t densities_clamped{0};   //!< wisps denser than 2000 strands per cm^2
};

//! A fitted style and its report.
struct StyleFit
{
    StyleDocument document;
    FitReport report;
};

//! Fits a style of options.wisps wisps to `reference` (strands in `head`'s units and frame).
//!
//! Clustering: the used strands are resampled at options.samples arc length fractions; a strand's
//! features are its root and its shape: its samples after the root, relative to the root, scaled
//! so that Euclidean distance is RMS distance, times shape_weight. A scalp triangle with roots on
//! it has the mean features of its strands; one without, the shape of the nearest with (over the
//! triangle graph). The energy is the strand-weighted sum of squared feature distances to the
//! regions' centres. On each piece of the scalp (pieces share out the wisps by strand count,
//! heaviest first, at least one each while there are wisps, never more than the piece's triangles
//! with roots):
//!  - seeds by greedy k-means++ (strand-weighted; each seed the best of 2 + ln K candidates);
//!  - Lloyd iterations: the triangles grown into regions from the seeds by Dijkstra over the
//!    triangle graph, an edge costing sqrt(centroid distance^2 + shape difference^2), so that
//!    regions are connected and their borders follow changes of shape; each seed then moved to
//!    the triangle with roots nearest its region's centre; until the seeds stay;
//!  - Hartigan's moves: a border triangle with roots to the neighbouring region where that lowers
//!    the energy, its own region staying connected;
//!  - swaps: the two alike neighbouring regions merged (Ward's least cost) and the region of most
//!    energy split in two, settled again as above, kept while that lowers the energy;
//!  - options.restarts seedings, the one of least energy kept.
//! A wisp's triangles are those of its region with roots, joined through the region by the paths
//! from its seed that cross the fewest triangles without roots: each wisp is connected and every
//! triangle with roots is in exactly one.
//!
//! Each wisp: its first triangle holds the central strand's root (Mean: the triangle with roots
//! nearest the members' mean root; Medoid: the medoid's), the key strand rooted at its centroid as
//! the editor roots key strands, fitted (fit_key_strand, options.key_tolerance_cm) to the central
//! strand at options.key_samples arc lengths up to the length model's K (where fewer than a tenth
//! of the members reach, continued straight), as long as K; density = members / the triangles'
//! area; length_sd by fit_length_model; max_offset and offset_growth by fit_offset_model from the
//! members' mean squared distance across their mean at matched arc lengths (times n / (n - 1) for
//! the n members there), at the key strand's parameter of each arc length, whichever central strand
//! the key strand follows (it is the spread the generator draws about a key strand); shape
//! variation and shape operators off; uniform parameterisation. The document is made as
//! edit::new_document makes one on `head` (its head reference, scalp, collision on), named
//! options.name, seeded options.seed; it passes validate_against_head and validate_params.
//! \throw InvalidInputException for bad options, strand offsets that do not fit the points, a
//! non-finite point, no usable strand, K greater than the usable strands or than the scalp
//! triangles their roots are on (a wisp needs a triangle with roots of its own); FitCancelled
//! when options.progress returns false.
StyleFit fit_style(const HairStrands& reference, const Head& head, const FitOptions& options);

} // namespace hair
