// Shape operators (issue 13): curl, wave, twist, clump, frizz. Each is off by default, draws from
// its own stream, acts before the cut (so a member's own arc length stays its drawn length), and
// has a statistic that reads back its parameter.

#include <cmath>
#include <cstring>
#include <string>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "libhair/helpers.h"
#include "hair/analysis/hair_statistics.h"
#include "hair/base/errors.h"
#include "hair/generation/key_strand.h"
#include "hair/generation/wisp_generator.h"
#include "hair/style/style_json.h"

using namespace hair;
using hair::test::make_sphere_head;
using hair::test::make_wisp;

namespace {

// One wisp of 9 control points 1.25 cm apart (a 10 cm key strand, straight up then bending a
// little) on 6 triangles of the sphere head (a cm head), dense enough for a few hundred members.
StyleDocument long_wisp(const Head& head, double density = 300.0)
{
    StyleDocument doc;
    doc.units = head.units();
    doc.scalp = head.scalp_triangles();
    doc.seed = 23;
    const auto& scalp = head.scalp_triangles();
    std::vector<std::uint32_t> tris(scalp.begin(), scalp.begin() + 6);
    Wisp w = make_wisp(head, 1, tris, 9, 1.25);
    w.params.density = density;
    w.params.samples_per_segment = 4;
    doc.wisps.push_back(w);
    return doc;
}

// Three wisps as in test_wisp_generator's make_style.
StyleDocument three_wisps(const Head& head, double density)
{
    StyleDocument doc;
    doc.units = head.units();
    doc.scalp = head.scalp_triangles();
    doc.seed = 17;
    const auto& scalp = head.scalp_triangles();
    for (std::uint32_t w = 0; w < 3; ++w)
    {
        std::vector<std::uint32_t> tris(scalp.begin() + 10 * w, scalp.begin() + 10 * w + 6);
        Wisp wisp = make_wisp(head, w + 1, tris, 5 + static_cast<int>(w));
        wisp.params.density = density;
        wisp.params.samples_per_segment = 4;
        doc.wisps.push_back(wisp);
    }
    return doc;
}

void enable_all(ShapeOperators& s)
{
    s.curl.enabled = true;
    s.wave.enabled = true;
    s.twist.enabled = true;
    s.clump.enabled = true;
    s.frizz.enabled = true;
}

bool same_bytes(const HairStrands& a, const HairStrands& b)
{
    return a.points.size() == b.points.size() && a.strand_offsets == b.strand_offsets &&
           std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(float)) == 0 &&
           std::memcmp(a.lengths.data(), b.lengths.data(), a.lengths.size() * sizeof(float)) == 0;
}

glm::dvec3 point(const HairStrands& h, std::size_t strand, std::size_t i)
{
    const float* p = h.strand_points(strand) + 3 * i;
    return {p[0], p[1], p[2]};
}

ShapeFigures figures_of(const StyleDocument& doc, const Head& head)
{
    HairStrands hair;
    generate_style(doc, head, hair);
    return wisp_shape_figures(doc, head, hair, doc.wisps[0].id);
}

} // namespace

TEST(ShapeOperators, DisabledOperatorsWithAnyValuesChangeNoByteOfTheStrands)
{
    const Head head = make_sphere_head();
    const StyleDocument plain = three_wisps(head, 800.0);
    StyleDocument disabled = plain;
    for (Wisp& w : disabled.wisps)
    {
        ShapeOperators& s = w.params.shape;
        s.curl.radius = 0.7;
        s.curl.pitch = 0.5;
        s.wave.amplitude = 2.0;
        s.twist.turns_per_cm = 0.5;
        s.clump.strength = 1.0;
        s.frizz.amplitude = 0.4;
        ASSERT_FALSE(s.any_enabled());
        EXPECT_EQ(member_samples_per_segment(w, head.units()), 4);
    }
    HairStrands a, b;
    generate_style(plain, head, a);
    generate_style(disabled, head, b);
    EXPECT_TRUE(same_bytes(a, b));
}

TEST(ShapeOperators, EachOperatorKeepsEveryRootAndDrawnLengthAndChangesOnlyTheShape)
{
    // The operators draw from streams of their own: the Strand stream's roots, lengths and offsets
    // are the same whichever are on.
    const Head head = make_sphere_head();
    const StyleDocument plain = long_wisp(head);
    HairStrands base;
    generate_style(plain, head, base);
    for (int op = 0; op < 5; ++op)
    {
        StyleDocument doc = plain;
        ShapeOperators& s = doc.wisps[0].params.shape;
        (op == 0   ? s.curl.enabled
         : op == 1 ? s.wave.enabled
         : op == 2 ? s.twist.enabled
         : op == 3 ? s.clump.enabled
                   : s.frizz.enabled) = true;
        HairStrands hair;
        generate_style(doc, head, hair);
        ASSERT_EQ(hair.strand_count(), base.strand_count()) << op;
        // The same draws: the same lengths relative to the key strand. (Curl, wave and frizz
        // sample the key strand more finely, which changes its polyline length a little.)
        const double k = hair.wisps[0].key_length, k0 = base.wisps[0].key_length;
        if (op == 2 || op == 3)
        {
            EXPECT_EQ(k, k0);
        }
        for (std::size_t s2 = 0; s2 < hair.strand_count(); ++s2)
            ASSERT_NEAR(hair.lengths[s2] / k, base.lengths[s2] / k0, 1e-6)
                << "operator " << op << " strand " << s2;
        double moved = 0.0; // largest move of a point halfway along the member
        for (std::size_t s2 = 0; s2 < hair.strand_count(); ++s2)
        {
            ASSERT_EQ(point(hair, s2, 0), point(base, s2, 0))
                << "operator " << op << " strand " << s2;
            const std::size_t j = std::min(hair.strand_size(s2), base.strand_size(s2)) / 2;
            moved = std::max(moved, glm::length(point(hair, s2, j) - point(base, s2, j)));
        }
        EXPECT_GT(moved, 0.01) << "operator " << op;
    }
}

TEST(ShapeOperators, EveryMemberIsAsLongAsDrawnWithEveryOperatorOn)
{
    const Head head = make_sphere_head();
    StyleDocument doc = three_wisps(head, 1500.0);
    for (Wisp& w : doc.wisps)
    {
        w.params.max_offset = 0.3;
        w.params.offset_growth = 0.08;
        w.params.length_sd = 0.04;
        enable_all(w.params.shape);
    }
    doc.wisps[1].params.shape.curl.phase = ShapePhase::Shared;
    doc.wisps[2].params.shape.wave.phase = ShapePhase::Random;
    doc.wisps[2].params.shape_variation = 0.1;
    HairStrands hair;
    generate_style(doc, head, hair);
    ASSERT_GT(hair.strand_count(), 1000u);
    for (std::size_t s = 0; s < hair.strand_count(); ++s)
    {
        double measured = 0.0;
        for (std::size_t i = 1; i < hair.strand_size(s); ++i)
            measured += glm::length(point(hair, s, i) - point(hair, s, i - 1));
        // Float points summed in double: the float rounding of the points only.
        ASSERT_NEAR(measured, hair.lengths[s], 2e-6 * hair.lengths[s]) << "strand " << s;
    }
}

TEST(ShapeOperators, StrandsAreBitIdenticalForAnyThreadCountWithOperatorsOn)
{
    const Head head = make_sphere_head();
    StyleDocument doc = three_wisps(head, 1000.0);
    for (Wisp& w : doc.wisps)
        enable_all(w.params.shape);
    doc.wisps[1].params.shape.curl.phase = ShapePhase::Shared;
    doc.wisps[2].params.root_sampling = RootSampling::BlueNoise;
    HairStrands a, b, c;
    generate_style(doc, head, a, {.threads = 1});
    generate_style(doc, head, b, {.threads = 2});
    generate_style(doc, head, c, {.threads = 7});
    EXPECT_TRUE(same_bytes(a, b));
    EXPECT_TRUE(same_bytes(a, c));
}

TEST(ShapeOperators, WithTheHeadKeptOutTheLengthsStayExactAndTheThreadsChangeNothing)
{
    // Shape first, then the head's push-out, then the cut: curls that swing into the head are
    // moved out, and every member is still exactly as long as drawn.
    const Head head = make_sphere_head();
    StyleDocument doc = three_wisps(head, 400.0);
    for (Wisp& w : doc.wisps)
    {
        enable_all(w.params.shape);
        w.params.shape.curl.radius = 0.8; // large enough to reach into the head near the root
    }
    doc.collision.enabled = true;
    doc.collision.margin = 0.05;
    HairStrands a, b;
    generate_style(doc, head, a, {.threads = 1});
    generate_style(doc, head, b, {.threads = 3});
    EXPECT_TRUE(same_bytes(a, b));
    for (std::size_t s = 0; s < a.strand_count(); ++s)
    {
        double measured = 0.0;
        for (std::size_t i = 1; i < a.strand_size(s); ++i)
            measured += glm::length(point(a, s, i) - point(a, s, i - 1));
        ASSERT_NEAR(measured, a.lengths[s], 2e-6 * a.lengths[s]) << "strand " << s;
    }
}

TEST(ShapeOperators, ShapedKeyStrandsAreSampledFinelyEnoughForTwelvePointsPerTurn)
{
    const Head head = make_sphere_head();
    StyleDocument doc = long_wisp(head);
    Wisp& w = doc.wisps[0];
    w.params.shape.curl.enabled = true;
    w.params.shape.curl.pitch = 0.5;
    // 12 points per 0.5 cm pitch over the mean control polygon segment.
    double polygon = 0.0;
    for (std::size_t i = 1; i < w.control_points.size(); ++i)
        polygon += glm::length(w.control_points[i].position - w.control_points[i - 1].position);
    const int sps = member_samples_per_segment(w, head.units());
    EXPECT_EQ(sps, static_cast<int>(std::ceil(12.0 * (polygon / 8.0) / 0.5)));
    EXPECT_GT(sps, 30);
    const KeyStrand key = build_key_strand(w, head);
    EXPECT_EQ(key.curve.positions.size(), 8u * static_cast<std::size_t>(sps) + 1);
    w.params.samples_per_segment = 40; // more than needed: the wisp's own
    EXPECT_EQ(member_samples_per_segment(w, head.units()), 40);
}

TEST(ShapeOperators, MeasuredCurlRadiusAndPitchAreTheRequestedOnes)
{
    // A helix about the key strand: the residual of the members' offsets is a circle of the curl's
    // radius that turns once per pitch of key strand. The members' own offsets (max_offset 0.15,
    // growth 0.05 per control point, near linear in arc length) are taken out by the line fit;
    // what it leaves of them and what it takes of the circle over a member's 4-5 turns is below
    // 3%. Phases make no difference to either figure.
    const Head head = make_sphere_head();
    for (ShapePhase phase : {ShapePhase::Random, ShapePhase::Shared})
    {
        StyleDocument doc = long_wisp(head);
        CurlOperator& c = doc.wisps[0].params.shape.curl;
        c.enabled = true;
        c.radius = 0.3;
        c.pitch = 1.0;
        c.phase = phase;
        const ShapeFigures f = figures_of(doc, head);
        ASSERT_GT(f.members, 200u);
        EXPECT_NEAR(f.curl_radius, 0.3, 0.03 * 0.3);
        EXPECT_NEAR(f.curl_pitch, 1.0, 0.03 * 1.0);
    }
    // Without the curl: no turning residual to speak of.
    const ShapeFigures plain = figures_of(long_wisp(head), head);
    EXPECT_LT(plain.residual_rms, 0.02);
}

TEST(ShapeOperators, MeasuredWaveAmplitudeIsTheRequestedOne)
{
    const Head head = make_sphere_head();
    StyleDocument doc = long_wisp(head);
    WaveOperator& w = doc.wisps[0].params.shape.wave;
    w.enabled = true;
    w.amplitude = 0.5;
    w.wavelength = 2.0;
    const ShapeFigures f = figures_of(doc, head);
    ASSERT_GT(f.members, 200u);
    // A member spans 2-4 periods of the sinusoid, not a whole number of them: the mean square
    // over it is A^2 / 2 to within 1 / (2 pi periods) of A^2, the line fit takes a little more.
    EXPECT_NEAR(f.wave_amplitude, 0.5, 0.06 * 0.5);
}

TEST(ShapeOperators, MeasuredTwistIsTheRequestedTurnsPerCentimetre)
{
    // Offsets keep their direction in the key strand's frame in the paper's model (the growth is
    // along the initial offset), so the twist's rotation is all there is: exact to rounding.
    const Head head = make_sphere_head();
    const ShapeFigures plain = figures_of(long_wisp(head), head);
    EXPECT_NEAR(plain.twist, 0.0, 1e-4);
    StyleDocument doc = long_wisp(head);
    doc.wisps[0].params.shape.twist.enabled = true;
    doc.wisps[0].params.shape.twist.turns_per_cm = 0.15;
    const ShapeFigures f = figures_of(doc, head);
    EXPECT_NEAR(f.twist, 0.15, 1e-3);
    doc.wisps[0].params.shape.twist.turns_per_cm = -0.15;
    EXPECT_NEAR(figures_of(doc, head).twist, -0.15, 1e-3);
}

TEST(ShapeOperators, MeasuredFrizzAmplitudeIsTheRequestedOne)
{
    // Frizz is random per member: each member's mean of |e|^2 / f^2 estimates A^2 with a relative
    // spread of at most about 1 over its ~10-15 cycles; over n members the pooled estimate's
    // relative error is then under 4 / sqrt(n) (4 standard errors), plus up to 5% that the line
    // fit takes from the noise's slowest terms.
    const Head head = make_sphere_head();
    StyleDocument doc = long_wisp(head);
    FrizzOperator& fr = doc.wisps[0].params.shape.frizz;
    fr.enabled = true;
    fr.amplitude = 0.2;
    fr.frequency = 1.5;
    const ShapeFigures f = figures_of(doc, head);
    ASSERT_GT(f.members, 200u);
    const double tolerance = 0.2 * (0.05 + 4.0 / std::sqrt(static_cast<double>(f.members)));
    EXPECT_NEAR(f.frizz_amplitude, 0.2, tolerance);
}

TEST(ShapeOperators, ClumpScalesEachMembersDistanceFromTheKeyStrandByItsProfile)
{
    const Head head = make_sphere_head();
    const StyleDocument plain = long_wisp(head);
    StyleDocument doc = plain;
    ClumpOperator& c = doc.wisps[0].params.shape.clump;
    c.enabled = true;
    c.strength = 0.8;
    c.start = 0.5;
    c.exponent = 1.5;
    HairStrands base, hair;
    generate_style(plain, head, base);
    generate_style(doc, head, hair);
    const KeyStrand key = build_key_strand(doc.wisps[0], head);
    const auto across = [&](const HairStrands& h, std::size_t s, std::size_t j) {
        const glm::dvec3 r = point(h, s, j) - key.curve.positions[j];
        return std::hypot(glm::dot(r, key.frames[j].normal), glm::dot(r, key.frames[j].binormal));
    };
    std::size_t checked = 0;
    for (std::size_t s = 0; s < hair.strand_count(); ++s)
    {
        // Every point before either member's cut.
        const std::size_t n = std::min(hair.strand_size(s), base.strand_size(s)) - 1;
        for (std::size_t j = 1; j < n; ++j)
        {
            const double f = key.curve.arc_length[j] / key.length;
            const double profile =
                f <= c.start ? 0.0 : std::pow((f - c.start) / (1 - c.start), 1.5);
            ASSERT_NEAR(across(hair, s, j), (1.0 - 0.8 * profile) * across(base, s, j), 2e-5)
                << "strand " << s << " point " << j;
            ++checked;
        }
    }
    EXPECT_GT(checked, 1000u);
    // The statistic, tips over halfway: halfway (f about 0.47) is before the clump's start, so
    // the ratio falls by the profile at the tips, weighted by the distances there.
    double weighted = 0.0, weights = 0.0;
    for (std::size_t s = 0; s < hair.strand_count(); ++s)
    {
        const std::size_t tip = hair.strand_size(s) - 2;
        if (tip + 1 >= base.strand_size(s))
            continue;
        const double f = key.curve.arc_length[tip] / key.length;
        const double profile = f <= c.start ? 0.0 : std::pow((f - c.start) / (1 - c.start), 1.5);
        weighted += (1.0 - 0.8 * profile) * across(base, s, tip);
        weights += across(base, s, tip);
    }
    const ShapeFigures off = wisp_shape_figures(plain, head, base, 1);
    const ShapeFigures on = wisp_shape_figures(doc, head, hair, 1);
    // Unclumped, the members spread about as much at the tips as halfway (the root shift's part
    // across the key strand shrinks a little as it bends, the growth adds a little).
    EXPECT_NEAR(off.clump_ratio, 1.0, 0.1);
    // 0.01: the clumped members end one point further along than the unclumped ones at most.
    EXPECT_NEAR(on.clump_ratio / off.clump_ratio, weighted / weights, 0.01);
    EXPECT_LT(on.clump_ratio, 0.5 * off.clump_ratio);
}

TEST(ShapeOperators, OperatorsSurviveSaveAndLoadAndAStyleWithoutThemIsWrittenAsBefore)
{
    const Head head = make_sphere_head();
    StyleDocument doc = three_wisps(head, 100.0);
    const std::string plain = serialize_style(doc);
    EXPECT_EQ(plain.find("\"shape\""), std::string::npos);
    EXPECT_EQ(serialize_style(parse_style(plain)), plain);

    ShapeOperators& s = doc.wisps[1].params.shape;
    s.curl = {true, 0.25, 0.9, ShapePhase::Shared};
    s.wave = {false, 0.7, 3.5, ShapePhase::Random}; // disabled, values kept
    s.twist = {true, -0.2};
    s.clump = {true, 0.6, 0.25, 2.0};
    s.frizz = {true, 0.05, 2.5};
    const std::string text = serialize_style(doc);
    const StyleDocument back = parse_style(text);
    EXPECT_EQ(back, doc);
    EXPECT_EQ(serialize_style(back), text);
    // The other wisps still have none.
    EXPECT_FALSE(back.wisps[0].params.shape.any_enabled());

    // Defaults with an operator: a wisp without one says so in the file, so it stays without.
    StyleDocument with_defaults = three_wisps(head, 100.0);
    with_defaults.defaults.params.shape.curl.enabled = true;
    EXPECT_EQ(parse_style(serialize_style(with_defaults)), with_defaults);
}

TEST(ShapeOperators, AnOperatorObjectTurnsItOnAndAbsentFieldsKeepTheirDefaults)
{
    const Head head = make_sphere_head();
    std::string text = serialize_style(three_wisps(head, 100.0));
    const std::string key = "\"root_sampling\": \"uniform\"";
    const std::size_t at = text.rfind(key);
    ASSERT_NE(at, std::string::npos);
    text.insert(at + key.size(), ", \"shape\": {\"curl\": {\"radius\": 0.2}}");
    const StyleDocument doc = parse_style(text);
    const CurlOperator& c = doc.wisps.back().params.shape.curl;
    EXPECT_TRUE(c.enabled);
    EXPECT_EQ(c.radius, 0.2);
    EXPECT_EQ(c.pitch, CurlOperator{}.pitch);
    EXPECT_FALSE(doc.wisps.back().params.shape.wave.enabled);
}

TEST(ShapeOperators, BadParametersAreRefusedNamingTheParameterAndItsRange)
{
    const auto message = [](const DistributionParams& p) {
        try
        {
            validate_params(p, "wisp 3");
        }
        catch (const InvalidInputException& e)
        {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    DistributionParams p;
    p.shape.curl.radius = 0.0;
    EXPECT_EQ(message(p), "wisp 3.shape.curl.radius: must be a number in (0, 1e+09], got 0");
    p = {};
    p.shape.curl.pitch = -1.0;
    EXPECT_NE(message(p).find("shape.curl.pitch: must be a number in (0,"), std::string::npos);
    p = {};
    p.shape.wave.wavelength = std::nan("");
    EXPECT_NE(message(p).find("shape.wave.wavelength"), std::string::npos);
    p = {};
    p.shape.clump.strength = 1.5;
    EXPECT_EQ(message(p), "wisp 3.shape.clump.strength: must be a number in [0, 1], got 1.5");
    p = {};
    p.shape.clump.start = 1.0;
    EXPECT_EQ(message(p), "wisp 3.shape.clump.start: must be a number in [0, 1), got 1");
    p = {};
    p.shape.clump.exponent = 0.0;
    EXPECT_EQ(message(p), "wisp 3.shape.clump.exponent: must be a number in [0.1, 10], got 0");
    p = {};
    p.shape.twist.turns_per_cm = 2000.0;
    EXPECT_EQ(message(p),
              "wisp 3.shape.twist.turns_per_cm: must be a number in [-1000, 1000], got 2000");
    p = {};
    p.shape.frizz.frequency = 0.0;
    EXPECT_NE(message(p).find("shape.frizz.frequency: must be a number in (0, 1000], got 0"),
              std::string::npos);

    // In a file: the JSON path and the message.
    const Head head = make_sphere_head();
    std::string text = serialize_style(three_wisps(head, 100.0));
    const std::string key = "\"root_sampling\": \"uniform\"";
    text.insert(text.rfind(key) + key.size(),
                ", \"shape\": {\"clump\": {\"strength\": 2}, \"curly\": {}}");
    try
    {
        parse_style(text, "s.json");
        FAIL() << "accepted";
    }
    catch (const DocumentException& e)
    {
        EXPECT_NE(std::string(e.what()).find("curly"), std::string::npos) << e.what();
    }
    text = serialize_style(three_wisps(head, 100.0));
    text.insert(text.rfind(key) + key.size(), ", \"shape\": {\"curl\": {\"enabled\": 1}}");
    try
    {
        parse_style(text, "s.json");
        FAIL() << "accepted";
    }
    catch (const DocumentException& e)
    {
        EXPECT_NE(std::string(e.what()).find("shape.curl.enabled: must be true or false"),
                  std::string::npos)
            << e.what();
    }
}
