// The grooming brushes (issue 13) on key strands seen through a plain orthographic view: 10
// pixels per head unit, looking down -z, so that every weight and motion can be worked by hand.

#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "libhair/helpers.h"
#include "hair/base/errors.h"
#include "hair/style/brushes.h"
#include "hair/style/style_editing.h"

using namespace hair;
using hair::test::make_sphere_head;

namespace {

edit::BrushView plain_view()
{
    edit::BrushView view;
    view.project = [](const glm::dvec3& p) { return glm::dvec2(10.0 * p.x, 10.0 * p.y); };
    view.unproject_motion = [](const glm::dvec3&, const glm::dvec2& m) {
        return glm::dvec3(m.x / 10.0, m.y / 10.0, 0.0);
    };
    return view;
}

Wisp strand(std::uint32_t id, std::vector<glm::dvec3> points)
{
    Wisp w;
    w.id = id;
    w.triangles = {0};
    for (const glm::dvec3& p : points)
        w.control_points.push_back(ControlPoint{p, {1.0, 0.0, 0.0, 0.0}});
    return w;
}

// Two key strands along +y: wisp 0 rooted at the origin, wisp 1 ten units (100 pixels) away.
StyleDocument two_strands()
{
    StyleDocument doc;
    doc.wisps.push_back(strand(0, {{0, 0, 0}, {0, 1, 0}, {0, 2, 0}, {0, 3, 0}}));
    doc.wisps.push_back(strand(1, {{10, 0, 0}, {10, 1, 0}, {10, 2, 0}, {10, 3, 0}}));
    return doc;
}

} // namespace

TEST(Brushes, WeightIsTheSmoothFalloffTimesTheStrength)
{
    edit::BrushSettings s;
    s.radius = 15.0;
    s.strength = 0.5;
    EXPECT_DOUBLE_EQ(edit::brush_weight(s, 0.0), 0.5);
    EXPECT_DOUBLE_EQ(edit::brush_weight(s, 10.0), 0.5 * 7.0 / 27.0); // t = 2/3
    EXPECT_DOUBLE_EQ(edit::brush_weight(s, 15.0), 0.0);
    EXPECT_DOUBLE_EQ(edit::brush_weight(s, 40.0), 0.0);
}

TEST(Brushes, CombMovesPointsNearTheStrokeWithItsMotionAndKeepsSegmentLengths)
{
    const StyleDocument doc = two_strands();
    edit::BrushSettings s;
    s.kind = edit::BrushKind::Comb;
    s.radius = 15.0;
    s.strength = 1.0;
    // 10 pixels to the right across the tip of wisp 0 (drawn at (0, 30)).
    const auto moved = edit::brush_step(doc, {0, 1}, s, plain_view(), {0, 30}, {10, 30});
    ASSERT_EQ(moved.size(), 1u); // wisp 1 is 100 pixels away
    const std::vector<glm::dvec3>& p = moved.at(0);
    ASSERT_EQ(p.size(), 4u);
    EXPECT_EQ(p[0], glm::dvec3(0, 0, 0)); // the root never moves
    EXPECT_EQ(p[1], glm::dvec3(0, 1, 0)); // 20 pixels from the stroke: outside the radius
    // Point 2, 10 pixels away, moves by 7/27 of a unit, then back to 1 from point 1.
    const double w = 7.0 / 27.0;
    const double k = 1.0 / std::sqrt(1.0 + w * w);
    EXPECT_NEAR(p[2].x, w * k, 1e-12);
    EXPECT_NEAR(p[2].y, 1.0 + k, 1e-12);
    // The tip moves by a whole unit to (1, 3), then back to 1 from point 2.
    const glm::dvec3 d = glm::dvec3(1, 3, 0) - p[2];
    const glm::dvec3 tip = p[2] + d / glm::length(d);
    EXPECT_NEAR(glm::length(p[3] - tip), 0.0, 1e-12);
    EXPECT_GT(p[3].x, p[2].x);
    for (std::size_t i = 1; i < 4; ++i)
        EXPECT_NEAR(glm::length(p[i] - p[i - 1]), 1.0, 1e-12) << i;
}

TEST(Brushes, CombWithoutMotionOrOutOfReachChangesNothing)
{
    const StyleDocument doc = two_strands();
    edit::BrushSettings s;
    s.radius = 15.0;
    EXPECT_TRUE(edit::brush_step(doc, {0}, s, plain_view(), {0, 30}, {0, 30}).empty());
    edit::BrushView view = plain_view();
    view.reachable = [](const glm::dvec3&) { return false; };
    EXPECT_TRUE(edit::brush_step(doc, {0}, s, view, {0, 30}, {10, 30}).empty());
    // A wisp not asked for is left alone.
    EXPECT_TRUE(edit::brush_step(doc, {1}, s, plain_view(), {0, 30}, {10, 30}).empty());
}

TEST(Brushes, LengthGrowsAndShrinksNearbyKeyStrandsFromTheirRoot)
{
    const StyleDocument doc = two_strands();
    edit::BrushSettings s;
    s.kind = edit::BrushKind::Length;
    s.radius = 15.0;
    s.strength = 0.5;
    // A stroke of one radius starting on the tip: the largest weight is 0.5, so the key strand
    // grows by half: its tip goes from 3 to 4.5 units from the root.
    auto moved = edit::brush_step(doc, {0, 1}, s, plain_view(), {0, 30}, {0, 45});
    ASSERT_EQ(moved.size(), 1u);
    EXPECT_EQ(moved.at(0)[0], glm::dvec3(0, 0, 0));
    EXPECT_NEAR(glm::length(moved.at(0)[1] - glm::dvec3(0, 1.5, 0)), 0.0, 1e-12);
    EXPECT_NEAR(glm::length(moved.at(0)[3] - glm::dvec3(0, 4.5, 0)), 0.0, 1e-12);
    s.invert = true; // shrink: by 1 / 1.5, the tip to 2 units
    moved = edit::brush_step(doc, {0, 1}, s, plain_view(), {0, 30}, {0, 45});
    EXPECT_NEAR(glm::length(moved.at(0)[3] - glm::dvec3(0, 2, 0)), 0.0, 1e-12);
    EXPECT_NEAR(glm::length(moved.at(0)[2] - glm::dvec3(0, 4.0 / 3.0, 0)), 0.0, 1e-12);
}

TEST(Brushes, SmoothRelaxesInteriorPointsTowardTheirNeighboursMidpoint)
{
    StyleDocument doc;
    doc.wisps.push_back(strand(0, {{0, 0, 0}, {0, 1, 0}, {1, 2, 0}, {0, 3, 0}, {0, 4, 0}}));
    edit::BrushSettings s;
    s.kind = edit::BrushKind::Smooth;
    s.radius = 5.0;
    s.strength = 1.0;
    // The brush on point 2 (drawn at (10, 20)); its neighbours are outside the radius.
    const auto moved = edit::brush_step(doc, {0}, s, plain_view(), {10, 20}, {10, 20});
    ASSERT_EQ(moved.size(), 1u);
    const std::vector<glm::dvec3>& p = moved.at(0);
    EXPECT_EQ(p[1], glm::dvec3(0, 1, 0));
    EXPECT_NEAR(glm::length(p[2] - glm::dvec3(0.5, 2, 0)), 0.0, 1e-12); // half way to (0, 2)
    EXPECT_EQ(p[3], glm::dvec3(0, 3, 0));
    // The tip is not interior: a brush on it alone changes nothing.
    EXPECT_TRUE(edit::brush_step(doc, {0}, s, plain_view(), {0, 40}, {0, 40}).empty());
}

TEST(Brushes, ConstrainedPointsStayOutsideTheHead)
{
    // A key strand on the sphere head (radius 9) combed down across the head: every moved point
    // ends at least the margin outside it.
    const Head head = make_sphere_head();
    StyleDocument doc = edit::new_document(head);
    std::uint32_t top = head.scalp_triangles()[0];
    for (std::uint32_t t : head.scalp_triangles())
        if (triangle_centroid(head.mesh(), t).z > triangle_centroid(head.mesh(), top).z)
            top = t;
    const std::uint32_t id = edit::create_wisp(doc, head, {top});
    edit::BrushView view;
    // Looking along +x: screen (y, z) in pixels, 10 per unit.
    view.project = [](const glm::dvec3& p) { return glm::dvec2(10.0 * p.y, 10.0 * p.z); };
    view.unproject_motion = [](const glm::dvec3&, const glm::dvec2& m) {
        return glm::dvec3(0.0, m.x / 10.0, m.y / 10.0);
    };
    const double margin = 0.1;
    view.constrain = [&](const glm::dvec3& p) { return head.volume().push_out(p, margin); };
    edit::BrushSettings s;
    s.radius = 400.0;
    s.strength = 1.0;
    const Wisp& w = *doc.find_wisp(id);
    const glm::dvec2 tip = view.project(w.control_points.back().position);
    const auto moved = edit::brush_step(doc, {id}, s, view, tip, tip + glm::dvec2(0.0, -120.0));
    ASSERT_EQ(moved.size(), 1u);
    for (std::size_t i = 1; i < moved.at(id).size(); ++i)
        EXPECT_GE(head.volume().signed_distance(moved.at(id)[i]), margin - 1e-9) << i;
    // Unconstrained, the same stroke takes the key strand into the head.
    view.constrain = {};
    const auto free = edit::brush_step(doc, {id}, s, view, tip, tip + glm::dvec2(0.0, -120.0));
    int inside = 0;
    for (const glm::dvec3& p : free.at(id))
        inside += head.volume().inside(p);
    EXPECT_GT(inside, 0);
}

TEST(Brushes, BadSettingsAreRefused)
{
    const StyleDocument doc = two_strands();
    edit::BrushSettings s;
    s.radius = 0.0;
    EXPECT_THROW(edit::brush_step(doc, {0}, s, plain_view(), {0, 0}, {1, 0}),
                 InvalidInputException);
    s.radius = 10.0;
    s.strength = 1.5;
    EXPECT_THROW(edit::brush_step(doc, {0}, s, plain_view(), {0, 0}, {1, 0}),
                 InvalidInputException);
    s.strength = 0.5;
    EXPECT_THROW(edit::brush_step(doc, {0}, s, edit::BrushView{}, {0, 0}, {1, 0}),
                 InvalidInputException);
}
