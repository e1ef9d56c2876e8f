// Keeping hair out of the head (StyleDocument::collision, issue 13): member points that their
// offsets or their key strand put inside the head are moved out to the margin, the length model
// stays exact, the output does not depend on the thread count, and what was moved is reported.

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "libhair/helpers.h"
#include "hair/analysis/hair_statistics.h"
#include "hair/analysis/head_penetration.h"
#include "hair/analysis/statistics_export.h"
#include "hair/generation/wisp_generator.h"
#include "hair/base/errors.h"
#include "hair/style/style_editing.h"
#include "hair/style/style_json.h"

using namespace hair;
using hair::test::make_sphere_head;

namespace {

glm::dvec3 point(const HairStrands& h, std::size_t strand, std::size_t i)
{
    const float* p = h.strand_points(strand) + 3 * i;
    return {p[0], p[1], p[2]};
}

// Member points after the root that lie inside the head, and the least signed distance of any.
struct Inside
{
    std::size_t points{0};
    double least{1e300};
};

Inside inside_points(const HairStrands& hair, const Head& head)
{
    Inside r;
    for (std::size_t s = 0; s < hair.strand_count(); ++s)
        for (std::size_t i = 1; i < hair.strand_size(s); ++i)
        {
            const double d = head.volume().signed_distance(point(hair, s, i));
            r.least = std::min(r.least, d);
            if (d < 0.0)
                ++r.points;
        }
    return r;
}

// A wisp on the sphere head's crown (radius 9 cm) whose key strand is dragged through the head
// on purpose: up 1 cm, then across the sphere's inside and out at the far side.
StyleDocument through_the_head(const Head& head)
{
    StyleDocument doc;
    doc.units = head.units();
    doc.scalp = head.scalp_triangles();
    doc.seed = 5;
    Wisp w;
    w.id = 1;
    w.name = "through";
    const auto& scalp = head.scalp_triangles();
    w.triangles.assign(scalp.begin(), scalp.begin() + 8);
    const glm::dvec3 root = triangle_centroid(head.mesh(), w.triangles[0]);
    const glm::dvec3 up = glm::normalize(root);
    const glm::dvec3 side = glm::normalize(glm::cross(up, glm::dvec3(0.0, 0.0, 1.0)));
    for (const glm::dvec3 p : {root, root + 1.0 * up, root + 1.5 * up + 3.0 * side,
                               root - 4.0 * up + 6.0 * side, root - 9.0 * up + 10.5 * side})
        w.control_points.push_back({p, {1.0, 0.0, 0.0, 0.0}});
    w.params.density = 100.0;
    w.params.max_offset = 0.4;
    w.params.offset_growth = 0.1;
    w.params.samples_per_segment = 6;
    doc.wisps.push_back(w);
    return doc;
}

} // namespace

TEST(HeadCollision, AKeyStrandDraggedThroughTheHeadLeavesNoMemberPointInside)
{
    const Head head = make_sphere_head();
    StyleDocument doc = through_the_head(head);
    HairStrands free_hair;
    generate_style(doc, head, free_hair);
    // Without it, a good part of the wisp is deep inside the 9 cm sphere (the test can fail).
    std::size_t deep = 0;
    for (std::size_t s = 0; s < free_hair.strand_count(); ++s)
        for (std::size_t i = 1; i < free_hair.strand_size(s); ++i)
            deep += glm::length(point(free_hair, s, i)) < 8.0 ? 1 : 0;
    EXPECT_GT(deep, 300u);
    EXPECT_EQ(free_hair.wisps[0].points_pushed, 0u);

    doc.collision.enabled = true;
    doc.collision.margin = 0.1;
    HairStrands hair;
    generate_style(doc, head, hair);
    const Inside in = inside_points(hair, head);
    EXPECT_EQ(in.points, 0u) << "least signed distance " << in.least;
    EXPECT_GT(hair.wisps[0].points_pushed, 300u);
    // The deepest key sample is about 3.5 cm inside the 9 cm sphere.
    EXPECT_GT(hair.wisps[0].max_push, 2.0);
    EXPECT_LT(hair.wisps[0].max_push, 9.0);
    EXPECT_EQ(hair.strand_count(), free_hair.strand_count());
}

TEST(HeadCollision, EveryMemberKeepsItsDrawnLength)
{
    const Head head = make_sphere_head();
    StyleDocument doc = through_the_head(head);
    HairStrands free_hair;
    generate_style(doc, head, free_hair);
    doc.collision.enabled = true;
    HairStrands hair;
    generate_style(doc, head, hair);
    ASSERT_EQ(hair.strand_count(), free_hair.strand_count());
    const double k = hair.wisps[0].key_length;
    for (std::size_t s = 0; s < hair.strand_count(); ++s)
    {
        // The length drawn is the same (the same draws), and it is the member's own arc length.
        ASSERT_EQ(hair.lengths[s], free_hair.lengths[s]) << "strand " << s;
        double measured = 0.0;
        for (std::size_t i = 1; i < hair.strand_size(s); ++i)
            measured += glm::length(point(hair, s, i) - point(hair, s, i - 1));
        ASSERT_NEAR(measured, hair.lengths[s], 2e-5 * k) << "strand " << s;
        // Roots stay where they were sampled.
        ASSERT_EQ(point(hair, s, 0), point(free_hair, s, 0)) << "strand " << s;
    }
}

TEST(HeadCollision, TheSameStrandsForAnyThreadCount)
{
    const Head head = make_sphere_head();
    StyleDocument doc = through_the_head(head);
    doc.collision.enabled = true;
    HairStrands one, two;
    generate_style(doc, head, one, GenerationOptions{1});
    generate_style(doc, head, two, GenerationOptions{2});
    ASSERT_EQ(one.points.size(), two.points.size());
    EXPECT_EQ(std::memcmp(one.points.data(), two.points.data(), one.points.size() * sizeof(float)),
              0);
    EXPECT_EQ(one.strand_offsets, two.strand_offsets);
    EXPECT_EQ(one.wisps[0].points_pushed, two.wisps[0].points_pushed);
    EXPECT_EQ(one.wisps[0].max_push, two.wisps[0].max_push);
}

TEST(HeadCollision, AWispAwayFromTheHeadIsNotChanged)
{
    // Members that never come near the head are not moved by a single bit.
    const Head head = make_sphere_head();
    StyleDocument doc = through_the_head(head);
    Wisp& w = doc.wisps[0];
    const glm::dvec3 root = w.control_points[0].position;
    const glm::dvec3 up = glm::normalize(root);
    for (std::size_t i = 1; i < w.control_points.size(); ++i)
        w.control_points[i].position = root + (1.5 * static_cast<double>(i)) * up;
    w.params.max_offset = 0.1;
    w.params.offset_growth = 0.0;
    HairStrands free_hair, hair;
    generate_style(doc, head, free_hair);
    doc.collision.enabled = true;
    doc.collision.margin = 0.0;
    generate_style(doc, head, hair);
    ASSERT_EQ(hair.points.size(), free_hair.points.size());
    EXPECT_EQ(std::memcmp(hair.points.data(), free_hair.points.data(),
                          hair.points.size() * sizeof(float)),
              0);
}

TEST(HeadCollision, IsWrittenOnlyWhenSetAndReadBack)
{
    const Head head = make_sphere_head();
    StyleDocument doc = through_the_head(head);
    EXPECT_EQ(serialize_style(doc).find("head_collision"), std::string::npos);
    doc.collision = {true, 0.25};
    const std::string text = serialize_style(doc);
    EXPECT_NE(text.find("\"head_collision\""), std::string::npos);
    EXPECT_EQ(parse_style(text, "collision.json").collision, doc.collision);
}

TEST(HeadCollision, AMalformedSettingIsRefusedByItsPath)
{
    const Head head = make_sphere_head();
    StyleDocument doc = through_the_head(head);
    doc.collision = {true, 0.25};
    std::string text = serialize_style(doc);
    const auto at = text.find("0.25");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 4, "12");
    try
    {
        parse_style(text, "bad.json");
        FAIL() << "a 12 cm margin was accepted";
    }
    catch (const std::exception& e)
    {
        EXPECT_NE(std::string(e.what()).find("head_collision.margin"), std::string::npos)
            << e.what();
    }
}

TEST(HeadCollision, AControlPointMovedIntoTheHeadLandsOnItsSurfacePlusTheMargin)
{
    const Head head = make_sphere_head();
    StyleDocument doc = through_the_head(head);
    doc.collision = {true, 0.2};
    const std::uint32_t id = doc.wisps[0].id;
    const std::vector<ControlPoint> before = doc.wisps[0].control_points;
    // Control point 3 is inside the 9 cm sphere (at |5 up + 6 side| = 7.8 cm from its centre);
    // point 4 is out again (10.5 cm).
    EXPECT_EQ(edit::keep_key_strand_outside(doc, head, id), 1u);
    const auto& after = doc.wisps[0].control_points;
    EXPECT_EQ(after[0], before[0]); // the root stays on its triangle
    EXPECT_EQ(after[1], before[1]);
    EXPECT_EQ(after[2], before[2]);
    EXPECT_NEAR(head.volume().signed_distance(after[3].position), 0.2, 1e-9);
    EXPECT_EQ(after[4], before[4]);
    // Once out, nothing moves again; and with the setting off nothing moves at all.
    EXPECT_EQ(edit::keep_key_strand_outside(doc, head, id), 0u);
    doc.wisps[0].control_points = before;
    doc.collision.enabled = false;
    EXPECT_EQ(edit::keep_key_strand_outside(doc, head, id), 0u);
    EXPECT_EQ(doc.wisps[0].control_points, before);
}

TEST(HeadCollision, NewStylesKeepHairOutAndAnAbsurdMarginIsRefused)
{
    const Head head = make_sphere_head();
    StyleDocument doc = edit::new_document(head);
    EXPECT_TRUE(doc.collision.enabled);
    EXPECT_DOUBLE_EQ(doc.collision.margin, 0.1);
    EXPECT_THROW(edit::set_head_collision(doc, {true, -1.0}), InvalidInputException);
    EXPECT_THROW(edit::set_head_collision(doc, {true, 50.0}), InvalidInputException);
    EXPECT_TRUE(doc.collision.enabled);
    EXPECT_DOUBLE_EQ(doc.collision.margin, 0.1);
}

TEST(HeadCollision, MeasuredPenetrationCountsWhatIsInsideAndWhatWasMoved)
{
    const Head head = make_sphere_head();
    StyleDocument doc = through_the_head(head);
    doc.wisps[0].params.density = 25.0; // few strands: the brute force below queries every point
    HairStrands free_hair;
    generate_style(doc, head, free_hair);
    const HeadPenetration before = measure_head_penetration(free_hair, head);
    // Every point after the root is checked; the same count as the brute force one.
    std::size_t points = 0, inside = 0;
    for (std::size_t s = 0; s < free_hair.strand_count(); ++s)
        for (std::size_t i = 1; i < free_hair.strand_size(s); ++i, ++points)
            inside += head.volume().inside(point(free_hair, s, i)) ? 1 : 0;
    EXPECT_EQ(before.points_checked, points);
    EXPECT_EQ(before.points_inside, inside);
    EXPECT_GT(before.deepest_cm, 2.0);
    EXPECT_EQ(before.points_pushed, 0u);

    doc.collision.enabled = true;
    HairStrands hair;
    generate_style(doc, head, hair);
    const HeadPenetration after = measure_head_penetration(hair, head);
    EXPECT_EQ(after.points_inside, 0u);
    EXPECT_EQ(after.deepest_cm, 0.0);
    EXPECT_EQ(after.points_pushed, hair.wisps[0].points_pushed);
    EXPECT_DOUBLE_EQ(after.max_push_cm, hair.wisps[0].max_push);
    EXPECT_THROW(measure_head_penetration(hair, head, 1, hair.strand_count()),
                 InvalidInputException);
}

TEST(HeadCollision, TheStatisticsReportWhatWasMovedAndWhatIsInside)
{
    const Head head = make_sphere_head();
    StyleDocument doc = through_the_head(head);
    HairStrands free_hair;
    generate_style(doc, head, free_hair);
    const StyleStatistics off = style_statistics(doc, head, free_hair);
    EXPECT_FALSE(off.head_collision);
    EXPECT_EQ(statistics_json(off).find("\"points_inside\""), std::string::npos);

    doc.collision = {true, 0.1};
    HairStrands hair;
    generate_style(doc, head, hair);
    const StyleStatistics on = style_statistics(doc, head, hair);
    EXPECT_TRUE(on.head_collision);
    EXPECT_DOUBLE_EQ(on.head_margin_cm, 0.1);
    EXPECT_EQ(on.head.points_inside, 0u);
    EXPECT_EQ(on.head.points_pushed, hair.wisps[0].points_pushed);
    ASSERT_EQ(on.wisps.size(), 1u);
    EXPECT_EQ(on.wisps[0].points_pushed, hair.wisps[0].points_pushed);
    EXPECT_DOUBLE_EQ(on.wisps[0].max_push_cm, hair.wisps[0].max_push); // cm head: 1 cm a unit
    const std::string json = statistics_json(on);
    EXPECT_NE(json.find("\"points_inside\": 0"), std::string::npos);
    EXPECT_NE(json.find("\"points_pushed\": " + std::to_string(on.head.points_pushed)),
              std::string::npos);
}

TEST(HeadCollision, StyleStatisticsMeasureEachWispUnlessItsPenetrationIsKnown)
{
    const Head head = make_sphere_head();
    StyleDocument doc = through_the_head(head);
    doc.collision = {true, 0.1};
    Wisp twin = doc.wisps[0];
    twin.id = doc.wisps[0].id + 1;
    twin.name = "twin";
    twin.seed = doc.wisps[0].seed + 7;
    doc.wisps.push_back(twin);
    HairStrands hair;
    generate_style(doc, head, hair);
    ASSERT_EQ(hair.wisps.size(), 2u);

    // Measured: each wisp over its own strands, the style pooled from them.
    const StyleStatistics measured = style_statistics(doc, head, hair);
    for (std::size_t w = 0; w < 2; ++w)
    {
        const HeadPenetration alone = measure_head_penetration(
            hair, head, hair.wisps[w].first_strand, hair.wisps[w].strand_count);
        EXPECT_EQ(measured.wisps[w].head.points_checked, alone.points_checked);
        EXPECT_EQ(measured.wisps[w].head.points_pushed, hair.wisps[w].points_pushed);
        EXPECT_GT(measured.wisps[w].head.points_checked, 1000u);
    }
    const HeadPenetration all = measure_head_penetration(hair, head);
    EXPECT_EQ(measured.head.points_checked, all.points_checked);
    EXPECT_EQ(measured.head.points_inside, all.points_inside);
    EXPECT_EQ(measured.head.points_pushed, all.points_pushed);
    EXPECT_DOUBLE_EQ(measured.head.max_push_cm, all.max_push_cm);

    // A lookup that knows nothing changes nothing.
    const StyleStatistics none =
        style_statistics(doc, head, hair, {}, [](std::uint32_t) { return std::nullopt; });
    EXPECT_EQ(statistics_json(none), statistics_json(measured));

    // A known wisp's figures are taken as they are (here deliberately not the measured ones, to
    // see that they were used), the other wisp is measured, and the style pools both.
    HeadPenetration fake;
    fake.points_checked = 11;
    fake.points_inside = 3;
    fake.deepest_cm = 0.25;
    fake.points_pushed = 5;
    fake.max_push_cm = 0.5;
    const StyleStatistics reused = style_statistics(
        doc, head, hair, {}, [&](std::uint32_t id) -> std::optional<HeadPenetration> {
            if (id == twin.id)
                return fake;
            return std::nullopt;
        });
    EXPECT_EQ(reused.wisps[1].head.points_inside, 3u);
    EXPECT_EQ(reused.wisps[0].head.points_checked, measured.wisps[0].head.points_checked);
    EXPECT_EQ(reused.head.points_checked, measured.wisps[0].head.points_checked + 11);
    EXPECT_EQ(reused.head.points_inside, measured.wisps[0].head.points_inside + 3);
    EXPECT_DOUBLE_EQ(reused.head.deepest_cm, std::max(0.25, measured.wisps[0].head.deepest_cm));
    EXPECT_EQ(reused.head.points_pushed, measured.wisps[0].head.points_pushed + 5);
}
