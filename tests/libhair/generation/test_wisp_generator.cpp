#include <cmath>
#include <cstring>
#include <string>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "libhair/helpers.h"
#include "hair/base/errors.h"
#include "hair/generation/wisp_generator.h"

using namespace hair;
using hair::test::make_sphere_head;
using hair::test::make_wisp;

namespace {

// Three wisps on the top of a sphere head, scalp triangles picked by index order.
StyleDocument make_style(const Head& head, double density = 400.0)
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

glm::dvec3 point(const HairStrands& h, std::size_t strand, std::size_t i)
{
    const float* p = h.strand_points(strand) + 3 * i;
    return {p[0], p[1], p[2]};
}

bool same_bytes(const HairStrands& a, const HairStrands& b)
{
    return a.points.size() == b.points.size() && a.strand_offsets == b.strand_offsets &&
           std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(float)) == 0 &&
           std::memcmp(a.lengths.data(), b.lengths.data(), a.lengths.size() * sizeof(float)) == 0;
}

double wisp_area_cm2(const Head& head, const Wisp& w)
{
    double a = 0.0;
    for (auto t : w.triangles)
        a += head.triangle_areas()[t];
    return a;
}

} // namespace

TEST(WispGenerator, StrandCountsMatchDensityTimesArea)
{
    const Head head = make_sphere_head();
    const StyleDocument doc = make_style(head);
    HairStrands hair;
    generate_style(doc, head, hair);
    ASSERT_EQ(hair.wisps.size(), 3u);
    for (std::size_t w = 0; w < 3; ++w)
    {
        const double expected = 400.0 * wisp_area_cm2(head, doc.wisps[w]);
        EXPECT_GE(hair.wisps[w].strand_count, std::floor(expected));
        EXPECT_LE(hair.wisps[w].strand_count, std::floor(expected) + 1);
        EXPECT_DOUBLE_EQ(hair.wisps[w].area_cm2, wisp_area_cm2(head, doc.wisps[w]));
    }
    EXPECT_EQ(hair.strand_count(),
              hair.wisps[0].strand_count + hair.wisps[1].strand_count + hair.wisps[2].strand_count);
}

TEST(WispGenerator, FractionalStrandFollowsItsProbability)
{
    // Density chosen so each wisp expects k + 0.3 strands; over many seeds the extra strand
    // appears in 30% of them (binomial, 5 sigma).
    const Head head = make_sphere_head();
    StyleDocument doc = make_style(head);
    Wisp& w = doc.wisps[0];
    w.params.density = 10.3 / wisp_area_cm2(head, w);
    int extra = 0;
    const int n = 2000;
    for (int seed = 0; seed < n; ++seed)
        extra += wisp_strand_count(w, head, static_cast<std::uint64_t>(seed)) == 11 ? 1 : 0;
    EXPECT_NEAR(extra / double(n), 0.3, 5.0 * std::sqrt(0.3 * 0.7 / n));
}

TEST(WispGenerator, MemberLengthsStayWithin90To100PercentWithTheRequestedMoments)
{
    const Head head = make_sphere_head();
    StyleDocument doc = make_style(head, 3000.0);
    doc.wisps.resize(1);
    doc.wisps[0].params.length_sd = 0.03;
    doc.wisps[0].params.max_offset = 0.0;
    doc.wisps[0].params.offset_growth = 0.0;
    HairStrands hair;
    generate_style(doc, head, hair);
    const double k = hair.wisps[0].key_length;
    const std::size_t n = hair.strand_count();
    ASSERT_GT(n, 2000u);
    double s1 = 0.0, s2 = 0.0;
    for (std::size_t s = 0; s < n; ++s)
    {
        // Measured on the strand itself: with no offset it is the translated key, cut at L.
        double measured = 0.0;
        for (std::size_t i = 1; i < hair.strand_size(s); ++i)
            measured += glm::length(point(hair, s, i) - point(hair, s, i - 1));
        ASSERT_GE(measured, 0.90 * k - 1e-4);
        ASSERT_LE(measured, 1.00 * k + 1e-4);
        EXPECT_NEAR(measured, hair.lengths[s], 1e-4);
        const double x = hair.lengths[s] / k - 0.95;
        s1 += x;
        s2 += x * x;
    }
    // Truncated at +-0.05 = 1.667 sd: variance 0.03^2 * (1 - 2 a phi(a) / (2 Phi(a) - 1)).
    const double a = 0.05 / 0.03;
    const double var =
        0.03 * 0.03 *
        (1.0 - 2.0 * a * std::exp(-a * a / 2) / std::sqrt(2 * M_PI) / std::erf(a / std::sqrt(2.0)));
    const double count = static_cast<double>(n);
    EXPECT_NEAR(s1 / count, 0.0, 5.0 * std::sqrt(var / count));
    // |x| <= 0.05 bounds the spread of x^2, hence of the variance estimate; delta method for sd.
    EXPECT_NEAR(std::sqrt(s2 / count), std::sqrt(var),
                5.0 * 0.05 * 0.05 / std::sqrt(count) / (2.0 * std::sqrt(var)));
}

TEST(WispGenerator, MembersAreCutAtTheirOwnArcLengthWithOffsetsAndVariation)
{
    // Offsets, growth and shape variation all change a member's shape; its length is still
    // measured on its own polyline and lies within [0.90, 1.00] of the key length.
    const Head head = make_sphere_head();
    StyleDocument doc = make_style(head, 1500.0);
    for (Wisp& w : doc.wisps)
    {
        w.params.length_sd = 0.04;
        w.params.max_offset = 0.3;
        w.params.offset_growth = 0.08;
    }
    doc.wisps[2].params.shape_variation = 0.1;
    HairStrands hair;
    generate_style(doc, head, hair);
    for (const auto& range : hair.wisps)
    {
        const double k = range.key_length;
        for (std::uint32_t s = range.first_strand; s < range.first_strand + range.strand_count; ++s)
        {
            double measured = 0.0;
            for (std::size_t i = 1; i < hair.strand_size(s); ++i)
                measured += glm::length(point(hair, s, i) - point(hair, s, i - 1));
            ASSERT_NEAR(measured, hair.lengths[s], 1e-5 * k) << "strand " << s;
            ASSERT_GE(measured, 0.90 * k - 1e-5 * k) << "strand " << s;
            ASSERT_LE(measured, 1.00 * k + 1e-5 * k) << "strand " << s;
        }
    }
}

namespace {

// One wisp over the whole scalp of the sphere head at the densest allowed density.
StyleDocument dense_style(const Head& head, int control_points = 5, int samples_per_segment = 16)
{
    StyleDocument doc;
    doc.units = head.units();
    doc.seed = 3;
    Wisp w = make_wisp(head, 1, head.scalp_triangles(), control_points,
                       6.0 / static_cast<double>(control_points));
    w.name = "everything";
    w.params.density = 2000.0;
    w.params.samples_per_segment = samples_per_segment;
    doc.wisps.push_back(w);
    return doc;
}

std::string refusal(const StyleDocument& doc, const Head& head, const GenerationOptions& options,
                    HairStrands& hair)
{
    try
    {
        generate_style(doc, head, hair, options);
    }
    catch (const InvalidInputException& e)
    {
        return e.what();
    }
    return "";
}

} // namespace

TEST(WispGenerator, EstimateIsThePlannedPointsAndStrandsTimesTheirBytes)
{
    const Head head = make_sphere_head();
    StyleDocument doc = dense_style(head);
    doc.wisps.push_back(make_wisp(head, 2, {head.scalp_triangles()[0]}, 3));
    doc.wisps.back().params.root_sampling = RootSampling::BlueNoise;
    GenerationOptions preview;
    preview.strand_fraction = 0.25;
    const GenerationEstimate e = estimate_generation(doc, head, preview);
    ASSERT_EQ(e.wisps.size(), 2u);
    for (std::size_t w = 0; w < 2; ++w)
    {
        const std::uint32_t full = wisp_strand_count(doc.wisps[w], head, doc.seed);
        const std::uint64_t samples = build_key_strand(doc.wisps[w], head).curve.positions.size();
        const GenerationEstimate::WispEstimate& we = e.wisps[w];
        EXPECT_EQ(we.wisp_id, doc.wisps[w].id);
        EXPECT_EQ(we.strands, static_cast<std::uint64_t>(std::ceil(0.25 * full)));
        EXPECT_EQ(we.max_points, we.strands * samples);
        // Blue-noise roots are drawn for the whole wisp, whatever the fraction.
        EXPECT_EQ(we.blue_noise_strands, w == 1 ? full : 0u);
        EXPECT_EQ(we.bytes, 12 * we.max_points + 12 * we.strands +
                                blue_noise_bytes_per_strand * we.blue_noise_strands);
    }
    EXPECT_EQ(e.wisps[0].max_points, e.wisps[0].strands * 65); // 4 segments of 16 samples, + 1
    EXPECT_EQ(e.strands, e.wisps[0].strands + e.wisps[1].strands);
    EXPECT_EQ(e.bytes, e.wisps[0].bytes + e.wisps[1].bytes);

    // What is generated stays within the estimate.
    HairStrands hair;
    generate_style(doc, head, hair, preview);
    EXPECT_EQ(hair.strand_count(), e.strands);
    EXPECT_LE(hair.point_count(), e.max_points);
}

TEST(WispGenerator, DensityTwoThousandOnTheWholeScalpIsRefusedOverASmallBudgetWithTheEstimate)
{
    const Head head = make_sphere_head();
    const StyleDocument doc = dense_style(head);
    GenerationOptions small;
    small.memory_budget_bytes = 64 << 20;
    const GenerationEstimate e = estimate_generation(doc, head, small);
    ASSERT_GT(e.strands, 500000u); // about 2000 x 400 cm^2
    ASSERT_GT(e.bytes, small.memory_budget_bytes);

    HairStrands hair;
    const std::string message = refusal(doc, head, small, hair);
    ASSERT_FALSE(message.empty()) << "not refused";
    for (const std::string& part :
         {std::string("over the memory budget of 64.0 MiB (67108864 bytes"),
          "estimate: " + std::to_string(e.max_points) + " points x 12 bytes + " +
              std::to_string(e.strands) + " strands x 12 bytes = " + std::to_string(e.bytes) +
              " bytes",
          "about " + format_bytes(e.bytes), std::string("wisp 1 \"everything\""),
          std::to_string(e.strands) + " strands of up to 65 points"})
        EXPECT_NE(message.find(part), std::string::npos) << part << "\n" << message;
    // Refused before anything was allocated for the strands.
    EXPECT_EQ(hair.strand_count(), 0u);
    EXPECT_EQ(hair.points.capacity(), 0u);
}

TEST(WispGenerator, AGenerationExactlyAtTheBudgetIsMadeAndOneByteLessIsRefused)
{
    const Head head = make_sphere_head();
    const StyleDocument doc = dense_style(head);
    GenerationOptions options;
    options.strand_fraction = 0.01; // a prefix of the dense wisp: small enough to make here
    const GenerationEstimate e = estimate_generation(doc, head, options);
    options.memory_budget_bytes = e.bytes;
    HairStrands hair;
    generate_style(doc, head, hair, options);
    EXPECT_EQ(hair.strand_count(), e.strands);

    options.memory_budget_bytes = e.bytes - 1;
    HairStrands refused;
    EXPECT_NE(refusal(doc, head, options, refused).find("over the memory budget"),
              std::string::npos);
    EXPECT_EQ(refused.strand_count(), 0u);
}

TEST(WispGenerator, BlueNoiseOverTheBudgetIsRefusedBeforeItsCandidatesAreDrawn)
{
    const Head head = make_sphere_head();
    StyleDocument doc = dense_style(head);
    doc.wisps[0].params.root_sampling = RootSampling::BlueNoise;
    GenerationOptions preview;
    preview.strand_fraction = 0.001; // the points fit; the roots of the whole wisp do not
    preview.memory_budget_bytes = 256 << 20;
    const std::uint32_t full = wisp_strand_count(doc.wisps[0], head, doc.seed);
    ASSERT_GT(std::uint64_t{full} * blue_noise_bytes_per_strand, preview.memory_budget_bytes);
    HairStrands hair;
    const std::string message = refusal(doc, head, preview, hair);
    EXPECT_NE(message.find("+ " + std::to_string(full) + " blue-noise strands x 4096 bytes"),
              std::string::npos)
        << message;
}

TEST(WispGenerator, MorePointsThanStrandOffsetsCanIndexAreRefusedWhateverTheBudget)
{
    const Head head = make_sphere_head();
    // 999 segments of 64 samples: some 64,000 points a strand, 800,000 strands.
    const StyleDocument doc = dense_style(head, 1000, 64);
    GenerationOptions unlimited;
    unlimited.memory_budget_bytes = UINT64_MAX;
    HairStrands hair;
    const std::string message = refusal(doc, head, unlimited, hair);
    EXPECT_NE(message.find("beyond the 4294967295 a generation can hold"), std::string::npos)
        << message;
    EXPECT_EQ(hair.points.capacity(), 0u);
}

TEST(WispGenerator, FormatsByteCountsInBinaryUnits)
{
    EXPECT_EQ(format_bytes(900), "900 bytes");
    EXPECT_EQ(format_bytes(1536), "1.50 KiB");
    EXPECT_EQ(format_bytes(64 << 20), "64.0 MiB");
    EXPECT_EQ(format_bytes(std::uint64_t{4} << 30), "4.00 GiB");
    EXPECT_EQ(format_bytes(std::uint64_t{300} << 30), "300 GiB");
}

TEST(WispGenerator, ParsesByteSizesAsPeopleWriteThem)
{
    EXPECT_EQ(parse_byte_size("1000000"), 1000000u);
    EXPECT_EQ(parse_byte_size("512M"), std::uint64_t{512} << 20);
    EXPECT_EQ(parse_byte_size("4g"), std::uint64_t{4} << 30);
    EXPECT_EQ(parse_byte_size("1.5GiB"), std::uint64_t{3} << 29);
    EXPECT_EQ(parse_byte_size(" 2 TB "), std::uint64_t{2} << 40);
    EXPECT_EQ(parse_byte_size("900 bytes"), 900u);
    // What format_bytes writes reads back (to its rounding).
    EXPECT_EQ(parse_byte_size(format_bytes(std::uint64_t{4} << 30)), std::uint64_t{4} << 30);
    EXPECT_EQ(parse_byte_size(format_bytes(64 << 20)), std::uint64_t{64} << 20);
    for (const char* bad :
         {"", "M", ".", "1.2.3", "-5", "0", "0.4", "12Q", "4 G B", "1e3", "99999999999T", "nan"})
        EXPECT_FALSE(parse_byte_size(bad).has_value()) << bad;
}

TEST(WispGenerator, TheWispEstimateIsWhatItsFullGenerationIsCheckedAgainst)
{
    const Head head = make_sphere_head();
    const StyleDocument doc = make_style(head, 400.0);
    const Wisp& w = doc.wisps[1];
    const GenerationEstimate e = estimate_wisp(doc, w.id, head);
    const std::uint32_t count = wisp_strand_count(w, head, doc.seed);
    ASSERT_GT(count, 10u);
    ASSERT_EQ(e.wisps.size(), 1u);
    EXPECT_EQ(e.wisps[0].wisp_id, w.id);
    EXPECT_EQ(e.strands, count);
    EXPECT_EQ(e.max_points,
              std::uint64_t{count} * build_key_strand(w, head).curve.positions.size());
    EXPECT_EQ(e.bytes, e.max_points * generation_bytes_per_point +
                           e.strands * generation_bytes_per_strand +
                           e.blue_noise_strands * blue_noise_bytes_per_strand);

    HairStrands hair;
    GenerationOptions exact;
    exact.memory_budget_bytes = e.bytes;
    generate_wisp(doc, w.id, head, hair, exact);
    EXPECT_EQ(hair.strand_count(), count);
    EXPECT_LE(hair.point_count(), e.max_points);
    GenerationOptions below;
    below.memory_budget_bytes = e.bytes - 1;
    EXPECT_THROW(generate_wisp(doc, w.id, head, hair, below), InvalidInputException);
    EXPECT_THROW(estimate_wisp(doc, 9999, head), InvalidInputException);
}

TEST(WispGenerator, APreviewCheckedInFullRefusesWhatTheFullGenerationWould)
{
    const Head head = make_sphere_head();
    const StyleDocument doc = make_style(head, 400.0);
    const Wisp& w = doc.wisps[1];
    const std::uint64_t full = estimate_wisp(doc, w.id, head).bytes;
    GenerationOptions preview;
    preview.strand_fraction = 0.1;
    preview.memory_budget_bytes = full - 1;
    ASSERT_LT(estimate_wisp(doc, w.id, head, preview).bytes, full - 1);
    HairStrands hair;
    generate_wisp(doc, w.id, head, hair, preview); // a tenth fits
    EXPECT_GT(hair.strand_count(), 0u);
    preview.budget_in_full = true;
    EXPECT_THROW(generate_wisp(doc, w.id, head, hair, preview), InvalidInputException);
    preview.memory_budget_bytes = full;
    HairStrands again;
    generate_wisp(doc, w.id, head, again, preview); // the flag changes the check, not the strands
    EXPECT_EQ(again.points, hair.points);
}

TEST(WispGenerator, TranslateOnlyMembersAreExactTranslatesOfTheKeyStrand)
{
    const Head head = make_sphere_head();
    StyleDocument doc = make_style(head);
    for (Wisp& w : doc.wisps)
    {
        w.params.max_offset = 0.0;
        w.params.offset_growth = 0.0;
        w.params.length_sd = 0.0;
    }
    HairStrands hair, keys;
    generate_style(doc, head, hair);
    key_strands(doc, head, keys);
    for (std::size_t w = 0; w < 3; ++w)
    {
        const auto& range = hair.wisps[w];
        for (std::uint32_t s = range.first_strand; s < range.first_strand + range.strand_count; ++s)
        {
            const glm::dvec3 delta = point(hair, s, 0) - point(keys, w, 0);
            // All but the interpolated cut point coincide with key samples, moved by delta.
            for (std::size_t i = 0; i + 1 < hair.strand_size(s); ++i)
                ASSERT_LT(glm::length(point(hair, s, i) - delta - point(keys, w, i)), 2e-5);
        }
    }
}

TEST(WispGenerator, RootsStayOnTheWispTrianglesAndOffsetsStartWithinTheRadius)
{
    const Head head = make_sphere_head();
    StyleDocument doc = make_style(head);
    doc.wisps.resize(1);
    Wisp& w = doc.wisps[0];
    w.params.max_offset = 0.4;
    w.params.offset_growth = 0.25;
    w.params.length_sd = 0.0;
    HairStrands hair, keys, plain;
    generate_style(doc, head, hair);
    key_strands(doc, head, keys);
    StyleDocument no_offset = doc;
    no_offset.wisps[0].params.max_offset = 0.0;
    no_offset.wisps[0].params.offset_growth = 0.0;
    generate_style(no_offset, head, plain); // same roots and lengths: offsets are a separate draw

    const int sps = w.params.samples_per_segment;
    double max_first = 0.0;
    for (std::size_t s = 0; s < hair.strand_count(); ++s)
    {
        // The root is where it was sampled, on the scalp sphere of radius 9 or inside a facet.
        EXPECT_EQ(point(hair, s, 0), point(plain, s, 0));
        EXPECT_LE(glm::length(point(hair, s, 0)), 9.0 + 1e-5);
        // Offset at control point k: o0 at k = 1, growing by 0.25 per control point after it.
        const double first = glm::length(point(hair, s, sps) - point(plain, s, sps));
        ASSERT_LE(first, 0.4 + 1e-5);
        max_first = std::max(max_first, first);
        for (std::size_t k = 2; k * sps + 1 < hair.strand_size(s); ++k)
        {
            const double off = glm::length(point(hair, s, k * sps) - point(plain, s, k * sps));
            ASSERT_NEAR(off, first + 0.25 * static_cast<double>(k - 1), 1e-4) << "strand " << s;
        }
    }
    // The ball is filled: some strands come close to the full radius.
    EXPECT_GT(max_first, 0.35);
}

TEST(WispGenerator, SameDocumentGivesBitIdenticalStrandsForAnyThreadCount)
{
    const Head head = make_sphere_head();
    StyleDocument doc = make_style(head, 2000.0);
    doc.wisps[1].params.shape_variation = 0.1;
    doc.wisps[2].params.root_sampling = RootSampling::BlueNoise;
    HairStrands a, b, c;
    generate_style(doc, head, a, {.threads = 1});
    generate_style(doc, head, b, {.threads = 2});
    generate_style(doc, head, c, {.threads = 7});
    EXPECT_TRUE(same_bytes(a, b));
    EXPECT_TRUE(same_bytes(a, c));
    HairStrands again;
    generate_style(doc, head, again);
    EXPECT_TRUE(same_bytes(a, again));
}

TEST(WispGenerator, EditingOneWispNeverChangesAnother)
{
    const Head head = make_sphere_head();
    StyleDocument doc = make_style(head);
    HairStrands before, after;
    generate_style(doc, head, before);
    doc.wisps[1].control_points[2].position += glm::dvec3(0.5, 0.0, 0.0);
    doc.wisps[1].params.density *= 2.0;
    doc.wisps[1].seed = 99;
    generate_style(doc, head, after);
    for (std::size_t w : {0u, 2u})
    {
        const auto &rb = before.wisps[w], &ra = after.wisps[w];
        ASSERT_EQ(rb.strand_count, ra.strand_count);
        for (std::uint32_t i = 0; i < rb.strand_count; ++i)
        {
            const std::size_t sb = rb.first_strand + i, sa = ra.first_strand + i;
            ASSERT_EQ(before.strand_size(sb), after.strand_size(sa));
            ASSERT_EQ(std::memcmp(before.strand_points(sb), after.strand_points(sa),
                                  3 * sizeof(float) * before.strand_size(sb)),
                      0);
        }
    }
}

TEST(WispGenerator, PreviewFractionKeepsAPrefixOfTheFullStrands)
{
    const Head head = make_sphere_head();
    const StyleDocument doc = make_style(head);
    HairStrands full, preview, one;
    generate_style(doc, head, full);
    generate_style(doc, head, preview, {.strand_fraction = 0.25});
    generate_wisp(doc, doc.wisps[1].id, head, one);
    ASSERT_EQ(one.wisps.size(), 1u);
    for (std::size_t w = 0; w < 3; ++w)
    {
        const auto &f = full.wisps[w], &p = preview.wisps[w];
        EXPECT_EQ(p.strand_count, static_cast<std::uint32_t>(std::ceil(f.strand_count * 0.25)));
        for (std::uint32_t i = 0; i < p.strand_count; ++i)
            ASSERT_EQ(std::memcmp(full.strand_points(f.first_strand + i),
                                  preview.strand_points(p.first_strand + i),
                                  3 * sizeof(float) * full.strand_size(f.first_strand + i)),
                      0);
    }
    ASSERT_EQ(one.strand_count(), full.wisps[1].strand_count);
    EXPECT_EQ(std::memcmp(one.points.data(), full.strand_points(full.wisps[1].first_strand),
                          one.points.size() * sizeof(float)),
              0);
}

TEST(WispGenerator, AppendedWispGenerationsAreTheStyleGeneration)
{
    const Head head = make_sphere_head();
    const StyleDocument doc = make_style(head);
    HairStrands style, appended, one;
    generate_style(doc, head, style);
    for (const Wisp& w : doc.wisps)
    {
        generate_wisp(doc, w.id, head, one);
        append_strands(appended, one);
    }
    EXPECT_TRUE(same_bytes(style, appended));
    EXPECT_EQ(style.lengths.size(), appended.lengths.size());
    ASSERT_EQ(style.wisps.size(), appended.wisps.size());
    for (std::size_t w = 0; w < style.wisps.size(); ++w)
    {
        const auto &a = style.wisps[w], &b = appended.wisps[w];
        EXPECT_EQ(a.wisp_id, b.wisp_id);
        EXPECT_EQ(a.first_strand, b.first_strand);
        EXPECT_EQ(a.strand_count, b.strand_count);
        EXPECT_EQ(a.area, b.area);
        EXPECT_EQ(a.area_cm2, b.area_cm2);
        EXPECT_EQ(a.key_length, b.key_length);
        EXPECT_EQ(a.colour, b.colour);
    }
    EXPECT_GT(style.wisps[2].first_strand, 0u);
    // Appending nothing changes nothing; a wisp without strands adds its range.
    append_strands(appended, HairStrands{});
    EXPECT_TRUE(same_bytes(style, appended));
    StyleDocument empty = doc;
    empty.wisps[1].params.density = 0.0;
    generate_wisp(empty, empty.wisps[1].id, head, one);
    ASSERT_EQ(one.strand_count(), 0u);
    HairStrands start = one;
    append_strands(start, one);
    EXPECT_EQ(start.wisps.size(), 2u);
    EXPECT_EQ(start.strand_count(), 0u);
    append_strands(start, style);
    EXPECT_TRUE(same_bytes(start, style));
    EXPECT_EQ(start.wisps.size(), 5u);
}

TEST(WispGenerator, AppendStrandsRefusesBadLayoutsAndLeavesTheTargetAsItWas)
{
    const Head head = make_sphere_head();
    const StyleDocument doc = make_style(head);
    HairStrands target, bad;
    generate_wisp(doc, doc.wisps[0].id, head, target);
    const HairStrands before = target;
    generate_wisp(doc, doc.wisps[1].id, head, bad);
    bad.lengths.pop_back();
    try
    {
        append_strands(target, bad);
        FAIL() << "no error for a missing length";
    }
    catch (const InvalidInputException& e)
    {
        EXPECT_NE(std::string(e.what()).find("lengths"), std::string::npos) << e.what();
    }
    generate_wisp(doc, doc.wisps[1].id, head, bad);
    bad.wisps[0].first_strand = 1;
    try
    {
        append_strands(target, bad);
        FAIL() << "no error for a wisp range off its strands";
    }
    catch (const InvalidInputException& e)
    {
        EXPECT_NE(std::string(e.what()).find("wisps[0]"), std::string::npos) << e.what();
    }
    // A target whose wisp ranges do not end at its strand count.
    HairStrands broken = target;
    broken.wisps.back().strand_count -= 1;
    generate_wisp(doc, doc.wisps[1].id, head, bad);
    try
    {
        append_strands(broken, bad);
        FAIL() << "no error for a target whose wisps do not cover its strands";
    }
    catch (const InvalidInputException& e)
    {
        EXPECT_NE(std::string(e.what()).find("target"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(same_bytes(target, before));
    EXPECT_EQ(target.wisps.size(), before.wisps.size());
}

TEST(WispGenerator, ShapeVariationKeepsRootsAndChangesShapes)
{
    const Head head = make_sphere_head();
    StyleDocument doc = make_style(head);
    HairStrands plain, varied;
    generate_style(doc, head, plain);
    for (Wisp& w : doc.wisps)
        w.params.shape_variation = 0.2;
    generate_style(doc, head, varied);
    ASSERT_EQ(plain.strand_count(), varied.strand_count());
    double moved = 0.0;
    for (std::size_t s = 0; s < plain.strand_count(); ++s)
    {
        EXPECT_EQ(point(plain, s, 0), point(varied, s, 0));
        // Lengths are measured on each member's own polyline, so the cut may differ: compare at
        // control point 1, which every member reaches.
        moved = std::max(moved, glm::length(point(plain, s, 4) - point(varied, s, 4)));
    }
    EXPECT_GT(moved, 0.05);
    EXPECT_LE(moved, 0.2 * 1.3); // the basis weights at a control point sum to 1 (< 1.25 anywhere)
}

TEST(WispGenerator, KeyStrandsAreSampledLikeTheirMembers)
{
    const Head head = make_sphere_head();
    const StyleDocument doc = make_style(head);
    HairStrands keys;
    key_strands(doc, head, keys);
    ASSERT_EQ(keys.strand_count(), 3u);
    for (std::size_t w = 0; w < 3; ++w)
    {
        EXPECT_EQ(keys.strand_size(w), (doc.wisps[w].control_points.size() - 1) * 4 + 1);
        const glm::dvec3 root = doc.wisps[w].control_points[0].position;
        EXPECT_EQ(point(keys, w, 0),
                  glm::dvec3(static_cast<float>(root.x), static_cast<float>(root.y),
                             static_cast<float>(root.z)));
    }
}

TEST(WispGenerator, RejectsAbsurdDensityBeforeAllocating)
{
    const Head head = make_sphere_head();
    StyleDocument doc = make_style(head);
    doc.wisps[0].params.density = 1e12;
    HairStrands hair;
    EXPECT_THROW(generate_style(doc, head, hair), InvalidInputException);
}

namespace {
std::uint64_t fnv1a(const void* data, std::size_t bytes, std::uint64_t h = 0xcbf29ce484222325ull)
{
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i)
        h = (h ^ p[i]) * 0x100000001b3ull;
    return h;
}
} // namespace

TEST(WispGenerator, GoldenHashPinsTheGeneratedBytesOnEveryBuild)
{
    // The same value in Debug and Release builds and on every machine: a change here means the
    // strands of every saved style change, which needs a format version bump and a note.
    const Head head = make_sphere_head();
    StyleDocument doc = make_style(head, 500.0);
    doc.wisps[1].params.shape_variation = 0.1;
    doc.wisps[1].params.parameterization = Parameterization::Centripetal;
    doc.wisps[2].params.root_sampling = RootSampling::BlueNoise;
    HairStrands hair;
    generate_style(doc, head, hair);
    std::uint64_t h = fnv1a(hair.points.data(), hair.points.size() * sizeof(float));
    h = fnv1a(hair.strand_offsets.data(), hair.strand_offsets.size() * sizeof(std::uint32_t), h);
    h = fnv1a(hair.lengths.data(), hair.lengths.size() * sizeof(float), h);
    EXPECT_EQ(hair.strand_count(), 6861u);
    EXPECT_EQ(h, 0x37d1ebe6350ae6a6ull) << std::hex << h;
}

TEST(WispGenerator, ReportsProgressAndCanBeCancelled)
{
    const Head head = make_sphere_head();
    const StyleDocument doc = make_style(head, 3000.0);
    std::vector<double> seen;
    GenerationOptions watch;
    watch.progress = [&](double f) {
        seen.push_back(f);
        return true;
    };
    HairStrands hair, plain;
    generate_style(doc, head, hair, watch);
    generate_style(doc, head, plain);
    ASSERT_GE(seen.size(), 3u);
    EXPECT_EQ(seen.front(), 0.0);
    EXPECT_EQ(seen.back(), 1.0);
    EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
    EXPECT_TRUE(same_bytes(hair, plain)); // watching changes nothing

    GenerationOptions stop;
    int calls = 0;
    stop.progress = [&](double) { return ++calls < 3; };
    HairStrands cancelled;
    EXPECT_THROW(generate_style(doc, head, cancelled, stop), GenerationCancelled);
    EXPECT_EQ(calls, 3);
    EXPECT_EQ(cancelled.strand_count(), 0u);
}
