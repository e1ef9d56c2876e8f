// Fitting wisps to captured hair (issue 14): the building blocks against closed forms (key strand
// fits of curves with known control points, the length and offset laws' inverses), then whole fits
// of hair generated from a style with known wisps and parameters: the wisps, their parameters and
// key strands recovered within tolerances derived from the sample sizes, the regenerated hair as
// close to the reference as the true style's own regeneration; and the edge cases (roots off the
// scalp, 1-point, zero-length and duplicate strands, K out of range, K = 1, sparse hair), the
// determinism of the result and the document written.

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "hair/analysis/hair_compare.h"
#include "hair/base/errors.h"
#include "hair/base/random.h"
#include "hair/fit/fit_export.h"
#include "hair/fit/style_fit.h"
#include "hair/generation/key_strand.h"
#include "hair/generation/wisp_generator.h"
#include "hair/geometry/catmull_rom.h"
#include "hair/style/scalp_fill.h"
#include "hair/style/style_editing.h"
#include "hair/style/style_json.h"
#include "libhair/helpers.h"

using namespace hair;

namespace {

// A sphere of radius 9 cm (5120 triangles of about 0.2 cm^2), its cap above y = 2 the scalp.
const Head& sphere_head()
{
    static const Head head = test::make_sphere_head(4);
    return head;
}

constexpr int kTrueWisps = 6;
constexpr int kTrueControlPoints = 5;

// Six wisps on a patch of the sphere's top (triangles whose centroids lie within 3.9 cm of the
// pole: about 48 cm^2, 8 cm^2 a wisp), each a key strand of 5 control points rising along the
// normal and bending towards a side of its own (60 degrees apart), 5 to 10 cm long, with
// parameters of its own. About 11,200 strands in all, 1,500 to 2,300 a wisp.
StyleDocument truth_style()
{
    const Head& head = sphere_head();
    std::vector<std::uint32_t> patch;
    for (std::uint32_t t : head.scalp_triangles())
        if (glm::length(triangle_centroid(head.mesh(), t) - glm::dvec3(0.0, 9.0, 0.0)) < 3.9)
            patch.push_back(t);
    const ScalpPartition part = partition_scalp(head, patch, kTrueWisps, 7);
    StyleDocument doc = edit::new_document(head, "truth");
    const double density[kTrueWisps] = {200, 240, 280, 210, 260, 230};
    const double length_sd[kTrueWisps] = {0.01, 0.02, 0.015, 0.012, 0.018, 0.02};
    const double max_offset[kTrueWisps] = {0.10, 0.15, 0.20, 0.12, 0.18, 0.14};
    const double growth[kTrueWisps] = {0.03, 0.05, 0.06, 0.04, 0.05, 0.03};
    for (int i = 0; i < kTrueWisps; ++i)
    {
        Wisp w;
        w.id = static_cast<std::uint32_t>(10 + i);
        w.name = "true " + std::to_string(i);
        w.triangles = part.wisps[static_cast<std::size_t>(i)];
        const glm::dvec3 root = triangle_centroid(head.mesh(), w.triangles[0]);
        const glm::dvec3 normal = glm::normalize(root);
        const double phi = 6.283185307179586 * i / kTrueWisps + 0.3;
        glm::dvec3 side(std::cos(phi), 0.0, std::sin(phi));
        side = glm::normalize(side - glm::dot(side, normal) * normal);
        const double step = (5.0 + i) / (kTrueControlPoints - 1);
        for (int k = 0; k < kTrueControlPoints; ++k)
        {
            const double s = step * k;
            w.control_points.push_back(
                ControlPoint{root + s * normal + 0.06 * s * s * side, {1.0, 0.0, 0.0, 0.0}});
        }
        w.params.density = density[i];
        w.params.length_sd = length_sd[i];
        w.params.max_offset = max_offset[i];
        w.params.offset_growth = growth[i];
        doc.wisps.push_back(w);
    }
    return doc;
}

const StyleDocument& truth()
{
    static const StyleDocument doc = truth_style();
    return doc;
}

const HairStrands& reference()
{
    static const HairStrands hair = [] {
        HairStrands h;
        generate_style(truth(), sphere_head(), h);
        return h;
    }();
    return hair;
}

FitOptions six_wisps()
{
    FitOptions o;
    o.wisps = kTrueWisps;
    return o;
}

// The fit of the reference with the true K and the default options.
const StyleFit& default_fit()
{
    static const StyleFit fit = fit_style(reference(), sphere_head(), six_wisps());
    return fit;
}

std::set<std::uint32_t> triangle_set(const Wisp& w)
{
    return {w.triangles.begin(), w.triangles.end()};
}

// For each fitted wisp, the true wisp with the same triangles (-1 for none).
std::vector<int> matching_true_wisps(const StyleDocument& fitted)
{
    std::vector<int> match;
    for (const Wisp& f : fitted.wisps)
    {
        int m = -1;
        for (std::size_t t = 0; t < truth().wisps.size(); ++t)
            if (triangle_set(truth().wisps[t]) == triangle_set(f))
                m = static_cast<int>(t);
        match.push_back(m);
    }
    return match;
}

// The strands of one wisp's range of `hair`.
HairStrands wisp_strands(const HairStrands& hair, std::size_t w)
{
    HairStrands out;
    const HairStrands::WispRange& r = hair.wisps[w];
    out.strand_offsets.push_back(0);
    for (std::uint32_t s = r.first_strand; s < r.first_strand + r.strand_count; ++s)
    {
        const float* p = hair.strand_points(s);
        out.points.insert(out.points.end(), p, p + 3 * hair.strand_size(s));
        out.strand_offsets.push_back(static_cast<std::uint32_t>(out.points.size() / 3));
        out.lengths.push_back(hair.lengths[s]);
    }
    return out;
}

// The RMS distance of two key strands, each as the generator samples it and relative to its own
// root, at 64 matched arc length fractions.
double key_rms(const Wisp& a, const Wisp& b)
{
    const Head& head = sphere_head();
    const auto relative = [&](const Wisp& w) {
        const KeyStrand k = build_key_strand(w, head);
        HairStrands h;
        h.strand_offsets = {0, static_cast<std::uint32_t>(k.curve.positions.size())};
        for (const glm::dvec3& p : k.curve.positions)
            for (int c = 0; c < 3; ++c)
                h.points.push_back(static_cast<float>(p[c] - k.curve.positions[0][c]));
        h.lengths.push_back(static_cast<float>(k.length));
        return resample_strands(h, 64);
    };
    const ResampledStrands ra = relative(a), rb = relative(b);
    return matched_rms_distance(ra.strand(0), rb.strand(0), 64);
}

// The mean squared lateral offset the generator draws about a wisp's key strand at each of 32 arc
// length fractions (offset_model's m(u), u the key strand's parameter there).
std::vector<double> offset_profile(const Wisp& w)
{
    const KeyStrand k = build_key_strand(w, sphere_head());
    const double r = w.params.max_offset, g = w.params.offset_growth;
    std::vector<double> out;
    std::size_t i = 0;
    for (int j = 1; j <= 32; ++j)
    {
        const double a = k.length * j / 33.0;
        while (i + 2 < k.curve.arc_length.size() && k.curve.arc_length[i + 1] < a)
            ++i;
        const double f =
            (a - k.curve.arc_length[i]) / (k.curve.arc_length[i + 1] - k.curve.arc_length[i]);
        const double u =
            k.curve.parameter[i] + f * (k.curve.parameter[i + 1] - k.curve.parameter[i]);
        const double t = u - 1.0;
        out.push_back(u < 1.0 ? 2.0 / 3.0 * 0.6 * r * r * u * u
                              : 2.0 / 3.0 * (0.6 * r * r + 1.5 * r * g * t + g * g * t * t));
    }
    return out;
}

// Strands of `hair` and `n` more: copies of `copies` strands, then `extra`.
HairStrands with_more(const HairStrands& hair, const std::vector<std::uint32_t>& copies,
                      const std::vector<std::vector<glm::dvec3>>& extra = {})
{
    HairStrands out = hair;
    out.wisps.clear();
    for (std::uint32_t s : copies)
    {
        const float* p = hair.strand_points(s);
        const std::vector<float> copy(p, p + 3 * hair.strand_size(s));
        out.points.insert(out.points.end(), copy.begin(), copy.end());
        out.strand_offsets.push_back(static_cast<std::uint32_t>(out.points.size() / 3));
        out.lengths.push_back(hair.lengths[s]);
    }
    for (const std::vector<glm::dvec3>& strand : extra)
    {
        for (const glm::dvec3& p : strand)
            for (int c = 0; c < 3; ++c)
                out.points.push_back(static_cast<float>(p[c]));
        out.strand_offsets.push_back(static_cast<std::uint32_t>(out.points.size() / 3));
        out.lengths.push_back(0.0f);
    }
    return out;
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Key strands.

TEST(FitKeyStrand, AStraightCurveTakesTwoControlPointsAndKeepsItsRootExactly)
{
    std::vector<glm::dvec3> line;
    for (int i = 0; i < 20; ++i)
        line.push_back(glm::dvec3(0.1, 2.0, -0.3) + (i / 19.0) * glm::dvec3(3.0, 4.0, 0.0));
    const KeyStrandFit fit = fit_key_strand(line, 1e-9, 32, 4);
    ASSERT_EQ(fit.control_points.size(), 2u);
    EXPECT_EQ(fit.control_points[0], line[0]);
    EXPECT_LT(glm::length(fit.control_points[1] - line.back()), 1e-9);
    EXPECT_LT(fit.rms, 1e-9);
    EXPECT_NEAR(fit.length, 5.0, 1e-9);
}

TEST(FitKeyStrand, ACurveSampledFromASplineGivesBackItsControlPoints)
{
    // A uniform Catmull-Rom spline of 5 control points (segments of 1.5 to 1.75 cm) sampled
    // finely: within 0.1 mm it takes those 5 control points (4 miss by 0.5 mm: a cubic bend a
    // segment), each within 0.5 mm of the true one (the refinement stops near the optimum, not at
    // it), as long as the true spline sampled with 16 points a segment.
    const std::vector<glm::dvec3> truth = {
        {0, 0, 0}, {0.2, 1.5, 0.1}, {1.0, 2.8, 0.4}, {2.4, 3.5, 0.2}, {4.0, 3.6, -0.5}};
    const SampledCurve curve = sample_curve(CatmullRomSpline(truth, Parameterization::Uniform), 64);
    const SampledCurve coarse =
        sample_curve(CatmullRomSpline(truth, Parameterization::Uniform), 16);
    const KeyStrandFit fit =
        fit_key_strand(curve.positions, 0.01, 32, 16, coarse.arc_length.back());
    ASSERT_EQ(fit.control_points.size(), truth.size());
    for (std::size_t i = 0; i < truth.size(); ++i)
        EXPECT_LT(glm::length(fit.control_points[i] - truth[i]), 0.05) << "control point " << i;
    EXPECT_EQ(fit.control_points[0], truth[0]);
    EXPECT_LE(fit.rms, 0.01);
    EXPECT_NEAR(fit.length, coarse.arc_length.back(), 1e-8 * fit.length);
    // A tolerance no fit meets: the best fit up to the limit, with its rms.
    const KeyStrandFit capped = fit_key_strand(curve.positions, 0.0, 3, 16);
    EXPECT_EQ(capped.control_points.size(), 3u);
    EXPECT_GT(capped.rms, 0.01);
}

TEST(FitKeyStrand, TheKeyStrandIsAsLongAsAskedWhateverTheCurvesOwnLength)
{
    std::vector<glm::dvec3> arc;
    for (int i = 0; i < 40; ++i)
    {
        const double t = 1.2 * i / 39.0;
        arc.push_back({5.0 * std::sin(t), 5.0 * (1.0 - std::cos(t)), 0.0});
    }
    for (double length : {5.5, 6.0, 6.6})
    {
        const KeyStrandFit fit = fit_key_strand(arc, 0.01, 32, 4, length);
        EXPECT_NEAR(fit.length, length, 1e-8 * length) << length;
    }
}

TEST(FitKeyStrand, BadCurvesAndOptionsAreRefusedWithTheReason)
{
    const std::vector<glm::dvec3> ok = {{0, 0, 0}, {0, 1, 0}};
    EXPECT_THROW(fit_key_strand({{0, 0, 0}}, 0.1, 8, 4), InvalidInputException);
    EXPECT_THROW(fit_key_strand({{0, 0, 0}, {0, 0, 0}}, 0.1, 8, 4), InvalidInputException);
    EXPECT_THROW(fit_key_strand({{0, 0, 0}, {0, NAN, 0}}, 0.1, 8, 4), InvalidInputException);
    EXPECT_THROW(fit_key_strand(ok, -1.0, 8, 4), InvalidInputException);
    EXPECT_THROW(fit_key_strand(ok, 0.1, 1, 4), InvalidInputException);
    EXPECT_THROW(fit_key_strand(ok, 0.1, 8, 0), InvalidInputException);
    try
    {
        fit_key_strand({{0, 0, 0}, {0, 0, 0}}, 0.1, 8, 4);
    }
    catch (const InvalidInputException& e)
    {
        EXPECT_NE(std::string(e.what()).find("length 0"), std::string::npos) << e.what();
    }
}

// ---------------------------------------------------------------------------------------------
// The length law.

TEST(FitLengthModel, TheRatioDeviationRunsFromLengthSdToTheUniformLawsAndRises)
{
    EXPECT_EQ(length_ratio_sd(0.0), 0.0);
    // Far inside the truncation the law is the normal one.
    EXPECT_NEAR(length_ratio_sd(1e-4), 1e-4, 1e-12);
    // Truncation only takes: never above length_sd.
    // Far beyond it, uniform on [0.90, 1.00]: 0.05 / sqrt(3), to O(a^2) = O((0.05 / sd)^2).
    EXPECT_NEAR(length_ratio_sd(1.0), 0.05 / std::sqrt(3.0), 1e-5);
    double previous = 0.0;
    for (double sd = 0.001; sd <= 1.0; sd *= 1.1)
    {
        const double v = length_ratio_sd(sd);
        EXPECT_GT(v, previous) << sd;
        EXPECT_LE(v, sd) << sd;
        previous = v;
    }
}

TEST(FitLengthModel, DrawsOfTheGeneratorsLawGiveBackItsParameters)
{
    // 20,000 draws L = K (0.95 + sd Z), truncated as the generator truncates (Random's own
    // truncated normal). K = mean / 0.95 has a relative standard error of sd_r / (0.95 sqrt(N))
    // (at most 0.024 / 134 = 1.9e-4): 4 of them is 8e-4. The sample deviation's relative standard
    // error is at most 1 / sqrt(2 N) = 0.5% (the normal kurtosis; truncation lowers it), and the
    // inversion scales it by sd_r / (sd d sd_r / d sd) (1.0, 1.35 and 2.6 for sd = 0.01, 0.02,
    // 0.03, computed here): within 4 of them.
    for (double sd : {0.01, 0.02, 0.03})
    {
        Random rng(mix64(static_cast<std::uint64_t>(sd * 1000)));
        const double k = 7.5;
        std::vector<double> lengths(20000);
        for (double& l : lengths)
            l = rng.truncated_normal(0.95 * k, sd * k, 0.05 * k);
        const LengthModel m = fit_length_model(lengths);
        EXPECT_NEAR(m.key_length, k, 8e-4 * k) << sd;
        const double slope =
            (length_ratio_sd(1.001 * sd) - length_ratio_sd(0.999 * sd)) / (0.002 * sd);
        const double amplification = length_ratio_sd(sd) / sd / slope;
        const double n = static_cast<double>(lengths.size());
        EXPECT_NEAR(m.length_sd, sd, 4.0 / std::sqrt(2.0 * n) * amplification * sd) << sd;
        // Outside [0.90, 1.00] K-hat: draws within K-hat's error (6e-4 K) of the law's ends, where
        // the ratio's density is at most the uniform law's 10: at most 2 x 6e-4 x 10 = 1.2%.
        EXPECT_LE(m.outside, lengths.size() * 12 / 1000) << sd;
    }
}

TEST(FitLengthModel, ExactCasesOneLengthTheRangesEndsAndBadLengths)
{
    // One length: K from it, no deviation.
    const LengthModel one = fit_length_model({9.5});
    EXPECT_DOUBLE_EQ(one.key_length, 10.0);
    EXPECT_EQ(one.length_sd, 0.0);
    // Half at 0.90 K, half at 1.00 K: K exactly, and a deviation (0.05 sqrt(N / (N - 1)) of the
    // ratios) beyond the uniform law's: the largest length_sd.
    const LengthModel ends = fit_length_model({9.0, 10.0, 9.0, 10.0});
    EXPECT_NEAR(ends.key_length, 10.0, 1e-12);
    EXPECT_NEAR(ends.ratio_sd, 0.05 * std::sqrt(4.0 / 3.0), 1e-12);
    EXPECT_EQ(ends.length_sd, 1.0);
    EXPECT_EQ(ends.outside, 0u);
    // Lengths the law cannot draw are counted.
    EXPECT_EQ(fit_length_model({5.0, 10.0, 15.0}).outside, 2u);
    EXPECT_THROW(fit_length_model({}), InvalidInputException);
    EXPECT_THROW(fit_length_model({1.0, 0.0}), InvalidInputException);
    EXPECT_THROW(fit_length_model({1.0, NAN}), InvalidInputException);
}

// ---------------------------------------------------------------------------------------------
// The offset law.

TEST(FitOffsetModel, ExactMeanSquaresGiveBackMaxOffsetAndGrowth)
{
    for (const auto& [r, g] :
         {std::pair{0.15, 0.05}, std::pair{0.3, 0.0}, std::pair{0.0, 0.08}, std::pair{0.02, 0.2}})
    {
        std::vector<double> u, m, w;
        for (int i = 1; i <= 24; ++i)
        {
            const double p = 0.25 * i, t = p - 1.0;
            u.push_back(p);
            m.push_back(p < 1.0 ? 2.0 / 3.0 * 0.6 * r * r * p * p
                                : 2.0 / 3.0 * (0.6 * r * r + 1.5 * r * g * t + g * g * t * t));
            w.push_back(1000.0 - 10.0 * i);
        }
        const OffsetModel o = fit_offset_model(u, m, w);
        EXPECT_NEAR(o.max_offset, r, 1e-7) << r << " " << g;
        EXPECT_NEAR(o.offset_growth, g, 1e-7) << r << " " << g;
    }
}

TEST(FitOffsetModel, WithoutParametersBeyondOneThereIsNoGrowthAndNoSpreadIsZero)
{
    // A key strand of 2 control points (u in [0, 1]) has no growth: only R is seen.
    const double r = 0.2;
    std::vector<double> u, m, w;
    for (int i = 1; i <= 4; ++i)
    {
        u.push_back(0.25 * i);
        m.push_back(2.0 / 3.0 * 0.6 * r * r * 0.0625 * i * i);
        w.push_back(10.0);
    }
    const OffsetModel o = fit_offset_model(u, m, w);
    EXPECT_NEAR(o.max_offset, r, 1e-9);
    EXPECT_EQ(o.offset_growth, 0.0);
    const OffsetModel none = fit_offset_model({0.5, 1.5}, {0.0, 0.0}, {3.0, 3.0});
    EXPECT_EQ(none.max_offset, 0.0);
    EXPECT_EQ(none.offset_growth, 0.0);
    EXPECT_THROW(fit_offset_model({0.5}, {0.0, 1.0}, {1.0}), InvalidInputException);
    EXPECT_THROW(fit_offset_model({0.5}, {0.1}, {-1.0}), InvalidInputException);
}

// ---------------------------------------------------------------------------------------------
// Roots.

TEST(FitRoots, RootsOffTheScalpAreReportedAndLeftOutOrSnappedShortStrandsLeftOut)
{
    const Head& head = sphere_head();
    const glm::dvec3 up(0.0, 1.0, 0.0);
    // Strand 0 on the scalp, 1 lifted 1 cm off it (along its facet's normal: its closest scalp
    // point is where it was), 2 a single point, 3 two equal points, 4 lifted 0.05 cm (within the
    // tolerance of 0.1 cm).
    const glm::dvec3 on = head.closest_scalp_point({0.5, 10.0, 0.3}).position;
    const SurfacePoint other = head.closest_scalp_point({-1.0, 10.0, 0.6});
    const glm::dvec3 lift = triangle_normal(head.mesh(), other.triangle);
    const glm::dvec3 near = head.closest_scalp_point({1.0, 10.0, -0.6}).position;
    const std::vector<std::vector<glm::dvec3>> strands = {
        {on, on + up},
        {other.position + lift, other.position + lift + up},
        {on},
        {on, on},
        {near + 0.05 * glm::normalize(near), near + up}};
    const HairStrands hair = with_more(HairStrands{{}, {0}, {}, {}}, {}, strands);
    const RootAttachment left = attach_roots(hair, head, 0.1, false);
    EXPECT_EQ(left.used, (std::vector<std::uint32_t>{0, 4}));
    EXPECT_EQ(left.off_scalp, (std::vector<std::uint32_t>{1}));
    EXPECT_EQ(left.short_strands, (std::vector<std::uint32_t>{2}));
    EXPECT_EQ(left.zero_length, (std::vector<std::uint32_t>{3}));
    // Float32 coordinates near 10 cm: the distances are good to about 1e-6 cm.
    EXPECT_NEAR(left.max_root_distance_cm, 1.0, 1e-5);
    EXPECT_EQ(left.translation[0], glm::dvec3(0.0));

    const RootAttachment snapped = attach_roots(hair, head, 0.1, true);
    EXPECT_EQ(snapped.used, (std::vector<std::uint32_t>{0, 1, 4}));
    EXPECT_EQ(snapped.off_scalp, (std::vector<std::uint32_t>{1}));
    EXPECT_TRUE(snapped.snapped);
    EXPECT_NEAR(glm::length(snapped.translation[1]), 1.0, 1e-5);
    EXPECT_LT(glm::length(snapped.translation[1] + lift), 1e-5);
    EXPECT_EQ(snapped.translation[2], glm::dvec3(0.0));

    HairStrands bad = hair;
    bad.points[3 * 5 + 1] = NAN; // strand 3's first point (strands 0-2 hold points 0-4)
    try
    {
        attach_roots(bad, head, 0.1, false);
        ADD_FAILURE() << "a non-finite point was accepted";
    }
    catch (const InvalidInputException& e)
    {
        EXPECT_NE(std::string(e.what()).find("strand 3 point 0"), std::string::npos) << e.what();
    }
    EXPECT_THROW(attach_roots(hair, head, -1.0, false), InvalidInputException);
}

// ---------------------------------------------------------------------------------------------
// Whole fits.

TEST(StyleFit, RecoversTheWispsOfAGeneratedStyleTriangleForTriangle)
{
    const StyleFit& fit = default_fit();
    ASSERT_EQ(fit.document.wisps.size(), static_cast<std::size_t>(kTrueWisps));
    const std::vector<int> match = matching_true_wisps(fit.document);
    std::set<int> matched(match.begin(), match.end());
    EXPECT_EQ(matched.size(), static_cast<std::size_t>(kTrueWisps));
    EXPECT_EQ(matched.count(-1), 0u);
    EXPECT_EQ(fit.report.fitted_strands, reference().strand_count());
    EXPECT_TRUE(fit.report.roots.off_scalp.empty());
    EXPECT_TRUE(fit.report.unreached.empty());
    for (const WispFit& w : fit.report.wisps)
        EXPECT_EQ(w.connecting_triangles, 0u) << w.wisp_id;
    EXPECT_NO_THROW(validate_against_head(fit.document, sphere_head()));
}

TEST(StyleFit, RecoversDensityLengthsAndKeyStrandsWithinTolerancesOfTheSampleSizes)
{
    const Head& head = sphere_head();
    const StyleFit& fit = default_fit();
    const std::vector<int> match = matching_true_wisps(fit.document);
    for (std::size_t w = 0; w < fit.document.wisps.size(); ++w)
    {
        ASSERT_GE(match[w], 0);
        const Wisp& t = truth().wisps[static_cast<std::size_t>(match[w])];
        const Wisp& f = fit.document.wisps[w];
        const WispFit& r = fit.report.wisps[w];
        const double n = r.members;
        const std::string what = wisp_label(t);

        // Density: the triangles are the true ones, and the generator makes floor(d A) or one
        // more strands (wisp_strand_count): within 1 / A of d, far inside the 5% asked for.
        EXPECT_NEAR(f.params.density, t.params.density, 1.0 / r.area_cm2 + 1e-9) << what;
        EXPECT_LE(1.0 / r.area_cm2, 0.05 * t.params.density);

        // Lengths: K within 4 standard errors of the mean ratio (sd_r / sqrt(N) / 0.95), and
        // length_sd within 4 of its own: the sample deviation's relative standard error is at
        // most 1 / sqrt(2 N) (normal kurtosis; the truncation lowers it), scaled by the
        // inversion's slope sd_r / (sd d sd_r / d sd), computed here.
        const double sd = t.params.length_sd;
        const double sd_r = length_ratio_sd(sd);
        const double k = build_key_strand(t, head).length;
        EXPECT_NEAR(r.key_length_cm, k, 4.0 * sd_r / std::sqrt(n) / 0.95 * k) << what;
        const double slope =
            (length_ratio_sd(1.001 * sd) - length_ratio_sd(0.999 * sd)) / (0.002 * sd);
        const double tolerance = 4.0 * sd_r / std::sqrt(2.0 * n) / slope;
        EXPECT_NEAR(f.params.length_sd, sd, tolerance) << what;
        EXPECT_LE(tolerance, 0.10 * sd) << what << ": the sample is too small for 10%";

        // The key strand: within the fit's tolerance of the members' mean, which is within 4
        // standard errors (lateral RMS / sqrt(N), at most 0.3 mm / 33 here) of the true key
        // strand; and the straight continuation past the last tenth of the members (0.9 K to K:
        // under 0.01 cm off a bend of curvature 0.12 / cm). Well within the 1 mm asked for.
        const double bound = 0.02 + 4.0 * r.lateral_rms_cm / std::sqrt(n) + 0.01;
        EXPECT_LE(key_rms(f, t), bound) << what;
        EXPECT_LE(bound, 0.1);
        EXPECT_LE(r.key_rms_cm, 0.02) << what;
        EXPECT_EQ(f.control_points[0].position, triangle_centroid(head.mesh(), f.triangles[0]))
            << what;
    }
}

TEST(StyleFit, RecoversTheOffsetSpreadAlongTheKeyStrand)
{
    // The generator's offsets grow per control point: a key strand fitted with other control
    // points than the true one has other (R, g) for the same spread. So what is compared is the
    // spread itself, m(u) at 32 arc length fractions, the fitted wisp's against the true one's;
    // and, with the control points of the true key strand (tolerance 0, at most 5), R and g.
    // Each mean square pools N members (N >= 1500): its relative standard error is about
    // sqrt(Var |d|^2) / E|d|^2 / sqrt(N) <= sqrt(2) / sqrt(1500) = 3.7%, less once pooled over the
    // strand; the key strand's own error (<= 0.02 cm) adds at most (0.02 / 0.1)^2 = 4% to a spread
    // of 0.1 cm RMS. 15% leaves room for both.
    const StyleFit& fit = default_fit();
    const std::vector<int> match = matching_true_wisps(fit.document);
    for (std::size_t w = 0; w < fit.document.wisps.size(); ++w)
    {
        const Wisp& t = truth().wisps[static_cast<std::size_t>(match[w])];
        const std::vector<double> want = offset_profile(t);
        const std::vector<double> got = offset_profile(fit.document.wisps[w]);
        double num = 0.0, den = 0.0;
        for (std::size_t j = 0; j < want.size(); ++j)
        {
            num += (got[j] - want[j]) * (got[j] - want[j]);
            den += want[j] * want[j];
        }
        EXPECT_LE(std::sqrt(num / den), 0.15) << wisp_label(t);
    }

    FitOptions exact = six_wisps();
    exact.key_tolerance_cm = 0.0;
    exact.max_key_control_points = kTrueControlPoints;
    const StyleFit same = fit_style(reference(), sphere_head(), exact);
    const std::vector<int> same_match = matching_true_wisps(same.document);
    for (std::size_t w = 0; w < same.document.wisps.size(); ++w)
    {
        ASSERT_GE(same_match[w], 0);
        const Wisp& t = truth().wisps[static_cast<std::size_t>(same_match[w])];
        const Wisp& f = same.document.wisps[w];
        ASSERT_EQ(f.control_points.size(), static_cast<std::size_t>(kTrueControlPoints));
        EXPECT_NEAR(f.params.max_offset, t.params.max_offset, 0.15 * t.params.max_offset)
            << wisp_label(t);
        EXPECT_NEAR(f.params.offset_growth, t.params.offset_growth, 0.15 * t.params.offset_growth)
            << wisp_label(t);
    }
}

TEST(StyleFit, RegeneratedHairIsAsCloseToTheReferenceAsTheTrueStylesOwn)
{
    // The baseline: the true style generated with another seed, against the reference. The fitted
    // style's hair may be farther only by what its key strands add (<= 0.02 cm RMS each, which
    // moves a nearest-strand distance of 0.1 cm by at most 0.002 cm in quadrature) and by noise
    // (the mean of 11,000 distances of sd < 0.05 cm: 5e-4): 5% of the baseline covers both.
    const Head& head = sphere_head();
    HairStrands regenerated, baseline;
    generate_style(default_fit().document, head, regenerated);
    GenerationOptions other;
    other.override_seed = true;
    other.seed = 99;
    generate_style(truth(), head, baseline, other);
    const HairComparison fitted = compare_hair(regenerated, reference(), head);
    const HairComparison truth_again = compare_hair(baseline, reference(), head);
    EXPECT_LE(fitted.distances.symmetric.mean, 1.05 * truth_again.distances.symmetric.mean);
    EXPECT_LE(fitted.distances.symmetric.p95, 1.05 * truth_again.distances.symmetric.p95);
    // Lengths: two samples of about 11,200 from the same law; the KS statistic's 0.1% critical
    // value is 1.95 sqrt((n_a + n_b) / (n_a n_b)) = 0.026.
    const double na = static_cast<double>(regenerated.strand_count());
    const double nb = static_cast<double>(reference().strand_count());
    EXPECT_LE(fitted.lengths.absolute.ks_statistic, 1.95 * std::sqrt((na + nb) / (na * nb)));
    EXPECT_NEAR(static_cast<double>(regenerated.strand_count()),
                static_cast<double>(reference().strand_count()), kTrueWisps);
    EXPECT_EQ(fitted.coverage.jaccard, 1.0);
}

TEST(StyleFit, MedoidKeyStrandsAreMembersOfTheirWispRootedOnItsFirstTriangle)
{
    FitOptions medoid = six_wisps();
    medoid.key = KeyEstimate::Medoid;
    const StyleFit fit = fit_style(reference(), sphere_head(), medoid);
    const std::vector<int> match = matching_true_wisps(fit.document);
    const Head& head = sphere_head();
    for (std::size_t w = 0; w < fit.document.wisps.size(); ++w)
    {
        ASSERT_GE(match[w], 0);
        const Wisp& f = fit.document.wisps[w];
        const WispFit& r = fit.report.wisps[w];
        ASSERT_TRUE(r.medoid.has_value());
        // The medoid is a reference strand of this wisp, rooted on its first triangle.
        const float* p = reference().strand_points(*r.medoid);
        EXPECT_EQ(head.closest_scalp_point({p[0], p[1], p[2]}).triangle, f.triangles[0]);
        // A member's own offset from the true key strand: for a typical member about the wisp's
        // lateral RMS; for the member nearest the mean of 1,500 or more, far less (half is
        // generous: the nearest of N draws is about N^(-1/3) as far as a typical one).
        const double off = key_rms(f, truth().wisps[static_cast<std::size_t>(match[w])]);
        EXPECT_LE(off, 0.5 * r.lateral_rms_cm) << r.wisp_id;
        EXPECT_LE(off, 0.1) << r.wisp_id;
    }
}

TEST(StyleFit, RootsOffTheScalpAreLeftOutOrSnappedBack)
{
    // Three strands lifted 1 cm along the normal of the facet their roots are on.
    const HairStrands& ref = reference();
    HairStrands lifted = ref;
    const std::vector<std::uint32_t> moved = {5, 700, 4000};
    for (std::uint32_t s : moved)
    {
        float* p = lifted.points.data() + 3 * lifted.strand_offsets[s];
        const std::uint32_t t = sphere_head().closest_scalp_point({p[0], p[1], p[2]}).triangle;
        const glm::dvec3 n = triangle_normal(sphere_head().mesh(), t);
        for (std::uint32_t j = 0; j < lifted.strand_size(s); ++j)
            for (int c = 0; c < 3; ++c)
                p[3 * j + c] = static_cast<float>(p[3 * j + c] + n[c]);
    }
    const StyleFit left = fit_style(lifted, sphere_head(), six_wisps());
    EXPECT_EQ(left.report.roots.off_scalp, moved);
    EXPECT_NEAR(left.report.roots.max_root_distance_cm, 1.0, 1e-5);
    EXPECT_EQ(left.report.fitted_strands, ref.strand_count() - moved.size());

    FitOptions snap = six_wisps();
    snap.snap_roots = true;
    const StyleFit snapped = fit_style(lifted, sphere_head(), snap);
    EXPECT_EQ(snapped.report.roots.off_scalp, moved);
    EXPECT_TRUE(snapped.report.roots.snapped);
    EXPECT_EQ(snapped.report.fitted_strands, ref.strand_count());
    // Snapped back where they were (to float rounding): the same wisps as the unmoved hair's.
    const StyleFit& plain = default_fit();
    ASSERT_EQ(snapped.document.wisps.size(), plain.document.wisps.size());
    for (std::size_t w = 0; w < plain.document.wisps.size(); ++w)
    {
        EXPECT_EQ(snapped.document.wisps[w].triangles, plain.document.wisps[w].triangles);
        EXPECT_EQ(snapped.document.wisps[w].params.density, plain.document.wisps[w].params.density);
    }
}

TEST(StyleFit, ShortAndZeroLengthStrandsAreReportedAndChangeNothingDuplicatesCount)
{
    const HairStrands& ref = reference();
    const glm::dvec3 root = sphere_head().closest_scalp_point({0.0, 10.0, 0.0}).position;
    const std::size_t n = ref.strand_count();
    const HairStrands more = with_more(ref, {}, {{root}, {root, root}, {root}});
    const StyleFit fit = fit_style(more, sphere_head(), six_wisps());
    EXPECT_EQ(fit.report.roots.short_strands,
              (std::vector<std::uint32_t>{static_cast<std::uint32_t>(n),
                                          static_cast<std::uint32_t>(n + 2)}));
    EXPECT_EQ(fit.report.roots.zero_length,
              (std::vector<std::uint32_t>{static_cast<std::uint32_t>(n + 1)}));
    // The strands used are the same, in the same order: the same document, bit for bit.
    EXPECT_EQ(fit.document, default_fit().document);

    // Exact duplicates are strands like any other: every 10th strand twice.
    std::vector<std::uint32_t> copies;
    for (std::uint32_t s = 0; s < n; s += 10)
        copies.push_back(s);
    const StyleFit doubled = fit_style(with_more(ref, copies), sphere_head(), six_wisps());
    EXPECT_EQ(doubled.report.fitted_strands, n + copies.size());
    double density = 0.0, plain = 0.0;
    for (std::size_t w = 0; w < doubled.document.wisps.size(); ++w)
    {
        density += doubled.report.wisps[w].density * doubled.report.wisps[w].area_cm2;
        plain += default_fit().report.wisps[w].density * default_fit().report.wisps[w].area_cm2;
    }
    EXPECT_NEAR(density - plain, static_cast<double>(copies.size()), 1e-6);
}

TEST(StyleFit, KOutOfRangeIsRefusedWithTheReasonAndOneWispTakesEverything)
{
    const Head& head = sphere_head();
    const HairStrands& ref = reference();
    FitOptions o;
    o.wisps = 0;
    EXPECT_THROW(fit_style(ref, head, o), InvalidInputException);
    // More wisps than strands.
    const HairStrands few = wisp_strands(ref, 0);
    HairStrands five;
    five.strand_offsets.push_back(0);
    for (std::uint32_t s = 0; s < 5; ++s)
    {
        const float* p = few.strand_points(s);
        five.points.insert(five.points.end(), p, p + 3 * few.strand_size(s));
        five.strand_offsets.push_back(static_cast<std::uint32_t>(five.points.size() / 3));
        five.lengths.push_back(few.lengths[s]);
    }
    o.wisps = 6;
    try
    {
        fit_style(five, head, o);
        ADD_FAILURE() << "6 wisps from 5 strands";
    }
    catch (const InvalidInputException& e)
    {
        EXPECT_NE(std::string(e.what()).find("6 wisps from 5 usable reference strands"),
                  std::string::npos)
            << e.what();
    }
    // As many wisps as strands, but two strands on one triangle: one triangle short.
    const HairStrands twice = with_more(five, {0});
    try
    {
        fit_style(twice, head, o);
        ADD_FAILURE() << "6 wisps on at most 5 triangles";
    }
    catch (const InvalidInputException& e)
    {
        EXPECT_NE(std::string(e.what()).find("a wisp needs a triangle with roots of its own"),
                  std::string::npos)
            << e.what();
    }

    o.wisps = 1;
    const StyleFit one = fit_style(ref, head, o);
    ASSERT_EQ(one.document.wisps.size(), 1u);
    EXPECT_EQ(one.report.fitted_strands, ref.strand_count());
    std::set<std::uint32_t> all;
    for (const Wisp& w : truth().wisps)
        all.insert(w.triangles.begin(), w.triangles.end());
    EXPECT_EQ(triangle_set(one.document.wisps[0]), all);
    const FillReport r = measure_fill(head, head.scalp_triangles(), one.document.wisps);
    EXPECT_EQ(r.disconnected_wisps, 0u);
}

TEST(StyleFit, SparseHairGetsConnectedWispsEveryTriangleWithRootsInExactlyOne)
{
    // 60 strands over the whole cap (every 150th of a fill's hair): most triangles without roots.
    const Head& head = sphere_head();
    StyleDocument doc = edit::new_document(head, "sparse");
    FillOptions fill;
    fill.wisps = 40;
    fill.length_cm = 6.0;
    fill_document(doc, head, fill, FillMode::ReplaceAll);
    HairStrands all;
    generate_style(doc, head, all);
    HairStrands sparse;
    sparse.strand_offsets.push_back(0);
    for (std::uint32_t s = 0; s < all.strand_count(); s += 150)
    {
        const float* p = all.strand_points(s);
        sparse.points.insert(sparse.points.end(), p, p + 3 * all.strand_size(s));
        sparse.strand_offsets.push_back(static_cast<std::uint32_t>(sparse.points.size() / 3));
        sparse.lengths.push_back(all.lengths[s]);
    }
    FitOptions o;
    o.wisps = 5;
    const StyleFit fit = fit_style(sparse, head, o);
    ASSERT_EQ(fit.document.wisps.size(), 5u);
    const FillReport r = measure_fill(head, head.scalp_triangles(), fit.document.wisps);
    EXPECT_EQ(r.disconnected_wisps, 0u);
    EXPECT_EQ(r.shared_triangles, 0u);
    std::set<std::uint32_t> with_roots;
    for (std::uint32_t t : fit.report.roots.triangle)
        with_roots.insert(t);
    std::size_t connecting = 0;
    for (std::size_t w = 0; w < fit.document.wisps.size(); ++w)
    {
        connecting += fit.report.wisps[w].connecting_triangles;
        std::size_t rooted = 0;
        for (std::uint32_t t : fit.document.wisps[w].triangles)
            rooted += with_roots.count(t);
        EXPECT_EQ(rooted + fit.report.wisps[w].connecting_triangles,
                  fit.document.wisps[w].triangles.size());
    }
    std::size_t covered = 0;
    for (const Wisp& w : fit.document.wisps)
        for (std::uint32_t t : w.triangles)
            covered += with_roots.count(t);
    EXPECT_EQ(covered, with_roots.size());
    EXPECT_GT(connecting, 0u);
    EXPECT_EQ(fit.report.fitted_strands, sparse.strand_count());
}

TEST(StyleFit, TheSameSeedGivesTheSameDocumentForAnyThreadCount)
{
    FitOptions o = six_wisps();
    o.wisps = 9; // more wisps than the true ones: borders decided by the clustering alone
    o.threads = 1;
    const StyleFit one = fit_style(reference(), sphere_head(), o);
    o.threads = 2;
    const StyleFit two = fit_style(reference(), sphere_head(), o);
    o.threads = 0;
    const StyleFit all = fit_style(reference(), sphere_head(), o);
    EXPECT_EQ(one.document, two.document);
    EXPECT_EQ(one.document, all.document);
    EXPECT_EQ(serialize_style(one.document), serialize_style(all.document));
    EXPECT_EQ(one.report.energy_cm2, all.report.energy_cm2);
}

TEST(StyleFit, ProgressRunsFromZeroToOneWithoutGoingBackAndChangesNothing)
{
    FitOptions o = six_wisps();
    std::vector<double> told;
    o.progress = [&told](double f) {
        told.push_back(f); // calls come one at a time (under fit_style's lock)
        return true;
    };
    const StyleFit fit = fit_style(reference(), sphere_head(), o);
    ASSERT_GE(told.size(), 2u + static_cast<std::size_t>(o.restarts) + fit.document.wisps.size());
    EXPECT_EQ(told.front(), 0.0);
    EXPECT_EQ(told.back(), 1.0);
    for (std::size_t i = 1; i < told.size(); ++i)
        EXPECT_GE(told[i], told[i - 1]) << "report " << i;
    EXPECT_EQ(fit.document, default_fit().document);
}

TEST(StyleFit, ProgressReturningFalseCancelsWithFitCancelled)
{
    for (const double stop_at : {0.0, 0.15, 0.5, 0.9})
    {
        FitOptions o = six_wisps();
        int calls_after_stop = 0;
        bool stopped = false;
        o.progress = [&](double f) {
            if (stopped)
                ++calls_after_stop;
            if (f >= stop_at)
                stopped = true;
            return !stopped;
        };
        EXPECT_THROW(fit_style(reference(), sphere_head(), o), FitCancelled) << "at " << stop_at;
        EXPECT_EQ(calls_after_stop, 0) << "progress was asked again after a cancel, at " << stop_at;
    }
}

TEST(StyleFit, TheFittedStyleIsWrittenWithItsRecordAndOpensAsAnyStyle)
{
    const StyleFit& fit = default_fit();
    FitRecord record;
    record.program = {"hairgen", "0.1.0", "test"};
    record.command = {"fit", "--hair", "ref.hair", "--wisps", "6"};
    record.reference.kind = "hair";
    record.reference.path = "ref.hair";
    record.reference.sha256 = std::string(64, 'a');
    record.reference.format = "HAIR";
    record.units = sphere_head().units();
    record.options = six_wisps();
    const std::string text = serialize_fitted_style(fit.document, record, fit.report);
    EXPECT_EQ(parse_style(text, "fitted.json"), fit.document);
    // The style's own bytes first, as serialize_style writes them.
    const std::string plain = serialize_style(fit.document);
    EXPECT_EQ(text.compare(0, plain.size() - 3, plain, 0, plain.size() - 3), 0);
    const nlohmann::json j = nlohmann::json::parse(text);
    const nlohmann::json& x = j.at("x-fit");
    EXPECT_EQ(x.at("format"), "hair-studio-fit");
    EXPECT_EQ(x.at("reference").at("sha256"), std::string(64, 'a'));
    EXPECT_EQ(x.at("parameters").at("wisps"), 6);
    EXPECT_EQ(x.at("parameters").at("key"), "mean");
    EXPECT_EQ(x.at("result").at("fitted_strands"), reference().strand_count());

    FitTableRow row;
    row.style = "a,b.json";
    row.options = six_wisps();
    row.report = fit.report;
    const std::string csv = fit_table_csv({row, row});
    std::vector<std::string> lines;
    std::size_t start = 0;
    for (std::size_t i = 0; i < csv.size(); ++i)
        if (csv[i] == '\n')
        {
            lines.push_back(csv.substr(start, i - start));
            start = i + 1;
        }
    ASSERT_EQ(lines.size(), 3u);
    const auto cells = [](const std::string& line) {
        std::size_t n = 1;
        bool quoted = false;
        for (char c : line)
        {
            if (c == '"')
                quoted = !quoted;
            n += c == ',' && !quoted ? 1 : 0;
        }
        return n;
    };
    // 33 cells of the fit and its comparison, then P, R and F1 at each of the 3 default
    // point-match thresholds (empty here: the row has no comparison).
    EXPECT_EQ(cells(lines[0]), 42u);
    EXPECT_EQ(cells(lines[1]), 42u);
    EXPECT_NE(lines[0].find(",point_precision_2mm_20deg,point_recall_2mm_20deg,point_f1_2mm_20deg,"
                            "point_precision_3mm_30deg,"),
              std::string::npos)
        << lines[0];
    EXPECT_EQ(lines[0].substr(lines[0].size() - 19), ",point_f1_4mm_40deg") << lines[0];
    EXPECT_EQ(lines[1].substr(lines[1].size() - 9), ",,,,,,,,,") << lines[1];
    EXPECT_EQ(lines[1].rfind("6,\"a,b.json\",1,", 0), 0u) << lines[1];
}

TEST(StyleFit, BadOptionsAreRefusedNamingTheOption)
{
    const auto message = [](FitOptions o) {
        try
        {
            validate_fit_options(o);
        }
        catch (const InvalidInputException& e)
        {
            return std::string(e.what());
        }
        return std::string();
    };
    FitOptions o;
    EXPECT_EQ(message(o), "");
    o.root_tolerance_cm = -1.0;
    EXPECT_NE(message(o).find("root tolerance"), std::string::npos);
    o = FitOptions{};
    o.key_tolerance_cm = NAN;
    EXPECT_NE(message(o).find("key strand tolerance"), std::string::npos);
    o = FitOptions{};
    o.max_key_control_points = 40; // more than key_samples / 2 = 32
    EXPECT_NE(message(o).find("control points"), std::string::npos);
    o = FitOptions{};
    o.samples = 1;
    EXPECT_NE(message(o).find("clustering samples"), std::string::npos);
    o = FitOptions{};
    o.restarts = 0;
    EXPECT_NE(message(o).find("restarts"), std::string::npos);
    EXPECT_EQ(parse_key_estimate("medoid"), KeyEstimate::Medoid);
    EXPECT_THROW(parse_key_estimate("median"), InvalidInputException);
}

TEST(StyleFit, AsManyWispsAsTrianglesWithRootsGivesAWispATriangle)
{
    // Five strands of one true wisp, on five triangles: K = 5, each wisp one triangle and one
    // strand, its key strand that strand (to the tolerance), no spread to measure.
    const Head& head = sphere_head();
    const HairStrands one = wisp_strands(reference(), 0);
    HairStrands five;
    five.strand_offsets.push_back(0);
    std::set<std::uint32_t> triangles;
    for (std::uint32_t s = 0; s < one.strand_count() && triangles.size() < 5; ++s)
    {
        const float* p = one.strand_points(s);
        if (!triangles.insert(head.closest_scalp_point({p[0], p[1], p[2]}).triangle).second)
            continue;
        five.points.insert(five.points.end(), p, p + 3 * one.strand_size(s));
        five.strand_offsets.push_back(static_cast<std::uint32_t>(five.points.size() / 3));
        five.lengths.push_back(one.lengths[s]);
    }
    FitOptions o;
    o.wisps = 5;
    const StyleFit fit = fit_style(five, head, o);
    ASSERT_EQ(fit.document.wisps.size(), 5u);
    for (std::size_t w = 0; w < 5; ++w)
    {
        const Wisp& f = fit.document.wisps[w];
        EXPECT_EQ(f.triangles.size(), 1u);
        EXPECT_EQ(fit.report.wisps[w].members, 1u);
        EXPECT_EQ(f.params.length_sd, 0.0);
        EXPECT_EQ(f.params.max_offset, 0.0);
        EXPECT_EQ(f.params.offset_growth, 0.0);
        EXPECT_LE(fit.report.wisps[w].key_rms_cm, o.key_tolerance_cm);
        EXPECT_NEAR(f.params.density, 1.0 / fit.report.wisps[w].area_cm2, 1e-9);
    }
}

TEST(StyleFit, OnTheDefaultHeadAFillsHairIsRefittedWispForWispAndRegeneratedAsClose)
{
    // 24 wisps of 8 cm filling the default head's scalp (combed by gravity from a centre parting:
    // neighbours differ little but across the parting), generated at 25 strands per cm^2 (about
    // 14,800 strands, 600 a wisp), fitted with K = 24. Where neighbours are alike their border is
    // a matter of a few triangles, so a fitted wisp is most of one true wisp rather than exactly
    // it: at least 80% of its triangles (88% to 100% when this was written). Its hair is farther
    // from the reference than the true style's regeneration by what those borders mix: at most 30%
    // more on average (17% when written).
    const Head head =
        Head::load(std::string(HAIR_TEST_DATA_DIR) + "/mannequin_head.obj", {"cm", 1.0});
    StyleDocument doc = edit::new_document(head, "filled");
    doc.defaults.params.density = 25.0;
    FillOptions fill;
    fill.wisps = 24;
    fill.length_cm = 8.0;
    fill_document(doc, head, fill, FillMode::ReplaceAll);
    HairStrands ref, baseline, regenerated;
    generate_style(doc, head, ref);
    GenerationOptions other;
    other.override_seed = true;
    other.seed = 5;
    generate_style(doc, head, baseline, other);
    FitOptions o;
    o.wisps = 24;
    const StyleFit fit = fit_style(ref, head, o);
    ASSERT_EQ(fit.document.wisps.size(), 24u);
    EXPECT_NO_THROW(validate_against_head(fit.document, head));
    std::map<std::uint32_t, std::size_t> true_wisp;
    for (std::size_t t = 0; t < doc.wisps.size(); ++t)
        for (std::uint32_t tri : doc.wisps[t].triangles)
            true_wisp[tri] = t;
    for (const Wisp& w : fit.document.wisps)
    {
        std::map<std::size_t, std::size_t> count;
        for (std::uint32_t tri : w.triangles)
            ++count[true_wisp.at(tri)];
        std::size_t most = 0;
        for (const auto& [t, c] : count)
            most = std::max(most, c);
        EXPECT_GE(most, 0.8 * static_cast<double>(w.triangles.size())) << wisp_label(w);
    }
    generate_style(fit.document, head, regenerated);
    const HairComparison fitted = compare_hair(regenerated, ref, head);
    const HairComparison truth_again = compare_hair(baseline, ref, head);
    EXPECT_LE(fitted.distances.symmetric.mean, 1.3 * truth_again.distances.symmetric.mean);
    EXPECT_LE(fit.report.key_rms_max_cm, o.key_tolerance_cm);
}
