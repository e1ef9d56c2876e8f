#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "libhair/helpers.h"
#include "hair/base/errors.h"
#include "hair/style/style_editing.h"
#include "hair/style/styling_frame.h"
#include "hair/generation/wisp_generator.h"

using namespace hair;
using hair::test::make_sphere_head;

namespace {

struct EditingTest : ::testing::Test
{
    Head head = make_sphere_head();
    StyleDocument doc = edit::new_document(head, "test");

    std::vector<std::uint32_t> scalp_slice(std::size_t first, std::size_t count) const
    {
        const auto& s = head.scalp_triangles();
        return {s.begin() + static_cast<std::ptrdiff_t>(first),
                s.begin() + static_cast<std::ptrdiff_t>(first + count)};
    }
    // A scalp triangle on the +x side (centroid x > 1), for mirroring tests.
    std::vector<std::uint32_t> right_side(std::size_t count) const
    {
        std::vector<std::uint32_t> out;
        for (std::uint32_t t : head.scalp_triangles())
            if (triangle_centroid(head.mesh(), t).x > 1.5 && out.size() < count)
                out.push_back(t);
        return out;
    }
    std::uint32_t styled_wisp(std::vector<std::uint32_t> tris)
    {
        const std::uint32_t id = edit::create_wisp(doc, head, std::move(tris));
        const Wisp& w = *doc.find_wisp(id);
        const glm::dvec3 tip = w.control_points.back().position;
        edit::add_control_point(doc, id, tip + glm::dvec3(0.5, -0.8, 0.3));
        edit::move_control_point(
            doc, id, 2, doc.find_wisp(id)->control_points[2].position + glm::dvec3(0.2, 0.0, -0.4));
        edit::rotate_styling_frame(doc, id, 1, StylingAxis::Normal, 0.3);
        return id;
    }
};

} // namespace

TEST_F(EditingTest, NewWispIsRootedAtTheFirstTriangleCentreAndGrowsAlongTheNormal)
{
    const auto tris = scalp_slice(5, 4);
    const std::uint32_t id = edit::create_wisp(doc, head, tris, "fringe");
    const Wisp& w = *doc.find_wisp(id);
    EXPECT_EQ(w.name, "fringe");
    EXPECT_EQ(w.triangles, tris);
    ASSERT_EQ(w.control_points.size(),
              static_cast<std::size_t>(doc.defaults.new_wisp_control_points));
    EXPECT_EQ(w.control_points[0].position, triangle_centroid(head.mesh(), tris[0]));
    const glm::dvec3 n = head.closest_scalp_point(w.control_points[0].position).normal;
    const glm::dvec3 dir =
        glm::normalize(w.control_points.back().position - w.control_points[0].position);
    EXPECT_NEAR(glm::dot(dir, n), 1.0, 1e-12);
    EXPECT_NEAR(glm::length(w.control_points.back().position - w.control_points[0].position),
                doc.defaults.new_wisp_length, 1e-12);
    EXPECT_EQ(w.params, doc.defaults.params);
}

TEST_F(EditingTest, RejectsTrianglesOffTheScalpOutOfRangeOrRepeated)
{
    std::uint32_t off_scalp = 0;
    while (head.is_scalp(off_scalp))
        ++off_scalp;
    EXPECT_THROW(edit::create_wisp(doc, head, {off_scalp}), InvalidInputException);
    EXPECT_THROW(edit::create_wisp(doc, head, {99999}), InvalidInputException);
    const auto t = scalp_slice(0, 1)[0];
    EXPECT_THROW(edit::create_wisp(doc, head, {t, t}), InvalidInputException);
    EXPECT_THROW(edit::create_wisp(doc, head, {}), InvalidInputException);
    EXPECT_TRUE(doc.wisps.empty());
}

TEST_F(EditingTest, ControlPointsCanBeAddedInsertedMovedAndDeleted)
{
    const std::uint32_t id = edit::create_wisp(doc, head, scalp_slice(0, 2));
    const auto before = doc.find_wisp(id)->control_points;
    edit::add_control_point(doc, id, before.back().position + glm::dvec3(0, 1, 0));
    EXPECT_EQ(doc.find_wisp(id)->control_points.size(), before.size() + 1);
    const glm::dvec3 mid = 0.5 * (before[1].position + before[2].position) + glm::dvec3(0.1, 0, 0);
    edit::insert_control_point(doc, id, 2, mid);
    EXPECT_EQ(doc.find_wisp(id)->control_points[2].position, mid);
    edit::move_control_point(doc, id, 2, mid + glm::dvec3(0, 0, 0.5));
    EXPECT_EQ(doc.find_wisp(id)->control_points[2].position, mid + glm::dvec3(0, 0, 0.5));
    edit::delete_control_point(doc, id, 2);
    edit::delete_control_point(doc, id, doc.find_wisp(id)->control_points.size() - 1);
    EXPECT_EQ(doc.find_wisp(id)->control_points, before);

    EXPECT_THROW(edit::move_control_point(doc, id, 0, {0, 0, 0}), InvalidInputException);
    EXPECT_THROW(edit::move_control_point(doc, id, 9, {0, 0, 0}), InvalidInputException);
    EXPECT_THROW(edit::move_control_point(doc, id, 1, {NAN, 0, 0}), InvalidInputException);
    EXPECT_THROW(edit::move_control_point(doc, id, 1, before[2].position), InvalidInputException);
    EXPECT_THROW(edit::delete_control_point(doc, id, 0), InvalidInputException);
    EXPECT_EQ(doc.find_wisp(id)->control_points, before); // failed edits changed nothing
}

TEST_F(EditingTest, KeyStrandKeepsAtLeastTwoControlPoints)
{
    doc.defaults.new_wisp_control_points = 2;
    const std::uint32_t id = edit::create_wisp(doc, head, scalp_slice(0, 1));
    EXPECT_THROW(edit::delete_control_point(doc, id, 1), InvalidInputException);
}

TEST_F(EditingTest, ChangingTheFirstTriangleMovesTheKeyStrandRigidly)
{
    const std::uint32_t id = styled_wisp(scalp_slice(0, 3));
    const auto before = doc.find_wisp(id)->control_points;
    const auto tris = scalp_slice(20, 2);
    edit::set_wisp_triangles(doc, head, id, tris);
    const Wisp& w = *doc.find_wisp(id);
    EXPECT_EQ(w.control_points[0].position, triangle_centroid(head.mesh(), tris[0]));
    for (std::size_t i = 1; i < before.size(); ++i)
    {
        const glm::dvec3 d0 = before[i].position - before[0].position;
        const glm::dvec3 d1 = w.control_points[i].position - w.control_points[0].position;
        EXPECT_LT(glm::length(d0 - d1), 1e-12);
    }
    // Keeping the first triangle leaves the strand where it is.
    auto grown = tris;
    grown.push_back(scalp_slice(40, 1)[0]);
    const auto kept = w.control_points;
    edit::set_wisp_triangles(doc, head, id, grown);
    EXPECT_EQ(doc.find_wisp(id)->control_points, kept);
}

TEST_F(EditingTest, PasteReproducesTheKeyStrandShapeAtTheTargetRoot)
{
    const std::uint32_t src = styled_wisp(scalp_slice(0, 3));
    const std::uint32_t dst = edit::create_wisp(doc, head, scalp_slice(30, 5));
    const glm::dvec3 root = doc.find_wisp(dst)->control_points[0].position;
    edit::paste_key_strand(doc, src, dst);
    const Wisp &s = *doc.find_wisp(src), &d = *doc.find_wisp(dst);
    ASSERT_EQ(s.control_points.size(), d.control_points.size());
    EXPECT_EQ(d.control_points[0].position, root);
    for (std::size_t i = 0; i < s.control_points.size(); ++i)
    {
        EXPECT_LT(glm::length((d.control_points[i].position - root) -
                              (s.control_points[i].position - s.control_points[0].position)),
                  1e-12);
        EXPECT_EQ(d.control_points[i].frame_rotation, s.control_points[i].frame_rotation);
    }
    EXPECT_EQ(d.triangles, scalp_slice(30, 5)); // triangles are the target's own
}

TEST_F(EditingTest, MirrorReflectsAcrossTheSymmetryPlaneAndIsAnInvolution)
{
    const std::uint32_t src = styled_wisp(right_side(4));
    const std::uint32_t m1 = edit::mirror_wisp(doc, head, src);
    const Wisp a = *doc.find_wisp(src); // copies: mirroring appends to doc.wisps
    const Wisp b = *doc.find_wisp(m1);
    ASSERT_EQ(a.triangles.size(), b.triangles.size());
    for (std::size_t i = 0; i < a.control_points.size(); ++i)
    {
        const glm::dvec3 p = a.control_points[i].position, q = b.control_points[i].position;
        EXPECT_NEAR(p.x, -q.x, 1e-9);
        EXPECT_NEAR(p.y, q.y, 1e-9);
        EXPECT_NEAR(p.z, q.z, 1e-9);
    }
    for (std::size_t i = 0; i < a.triangles.size(); ++i)
    {
        const glm::dvec3 c = triangle_centroid(head.mesh(), a.triangles[i]);
        const glm::dvec3 d = triangle_centroid(head.mesh(), b.triangles[i]);
        EXPECT_LT(glm::length(c - glm::dvec3(-d.x, d.y, d.z)), 1e-9);
    }
    const std::uint32_t m2 = edit::mirror_wisp(doc, head, m1);
    const Wisp c = *doc.find_wisp(m2);
    EXPECT_EQ(c.triangles, a.triangles);
    for (std::size_t i = 0; i < a.control_points.size(); ++i)
    {
        EXPECT_LT(glm::length(c.control_points[i].position - a.control_points[i].position), 1e-12);
        EXPECT_EQ(c.control_points[i].frame_rotation, a.control_points[i].frame_rotation);
    }
    EXPECT_EQ(c.params, a.params);
}

TEST_F(EditingTest, MirroredStylingFramesAreTheMirrorImagesOfTheOriginals)
{
    const std::uint32_t src = styled_wisp(right_side(2));
    const std::uint32_t m = edit::mirror_wisp(doc, head, src);
    const Wisp a = *doc.find_wisp(src), b = *doc.find_wisp(m);
    auto reflect = [](glm::dvec3 v) { return glm::dvec3(-v.x, v.y, v.z); };
    for (std::size_t i = 0; i < a.control_points.size(); ++i)
    {
        const StylingFrame fa = styling_frame(a, head, i), fb = styling_frame(b, head, i);
        // Axes 0 and 1 mirror; axis 2 is their cross product, so it mirrors with a sign flip.
        EXPECT_LT(glm::length(fb.axes[0] - reflect(fa.axes[0])), 1e-6) << i;
        EXPECT_LT(glm::length(fb.axes[1] - reflect(fa.axes[1])), 1e-6) << i;
        EXPECT_LT(glm::length(fb.axes[2] + reflect(fa.axes[2])), 1e-6) << i;
    }
}

TEST_F(EditingTest, MirrorKeyStrandOntoASelectedWisp)
{
    const std::uint32_t src = styled_wisp(right_side(2));
    const std::uint32_t dst = edit::create_wisp(doc, head, scalp_slice(50, 3));
    edit::mirror_key_strand(doc, src, dst);
    const Wisp &s = *doc.find_wisp(src), &d = *doc.find_wisp(dst);
    for (std::size_t i = 0; i < s.control_points.size(); ++i)
    {
        const glm::dvec3 ds = s.control_points[i].position - s.control_points[0].position;
        const glm::dvec3 dd = d.control_points[i].position - d.control_points[0].position;
        EXPECT_LT(glm::length(dd - glm::dvec3(-ds.x, ds.y, ds.z)), 1e-12);
    }
}

TEST_F(EditingTest, StylingFrameIsOrthonormalAndFollowsRotations)
{
    const std::uint32_t id = styled_wisp(scalp_slice(0, 2));
    const Wisp& w = *doc.find_wisp(id);
    for (std::size_t i = 0; i < w.control_points.size(); ++i)
    {
        const StylingFrame f = styling_frame(w, head, i);
        for (int a = 0; a < 3; ++a)
        {
            EXPECT_NEAR(glm::length(f.axes[a]), 1.0, 1e-12);
            EXPECT_NEAR(glm::dot(f.axes[a], f.axes[(a + 1) % 3]), 0.0, 1e-12);
        }
        EXPECT_NEAR(glm::dot(glm::cross(f.axes[0], f.axes[1]), f.axes[2]), 1.0, 1e-12);
    }
    // Control point 1 was turned 0.3 rad about its normal axis: the normal stays, the tangent
    // turns by exactly 0.3 rad.
    const StylingFrame base = default_styling_frame(w, head, 1), turned = styling_frame(w, head, 1);
    EXPECT_NEAR(glm::dot(base.axes[1], turned.axes[1]), 1.0, 1e-12);
    EXPECT_NEAR(std::acos(glm::dot(base.axes[0], turned.axes[0])), 0.3, 1e-9);
    // Default frame: tangent of the key strand, normal perpendicular to it, from the scalp.
    const glm::dvec3 n = head.closest_scalp_point(w.control_points[0].position).normal;
    const StylingFrame root = default_styling_frame(w, head, 0);
    EXPECT_GT(glm::dot(root.axes[1], n) + std::abs(glm::dot(root.axes[0], n)), 0.99);
}

TEST_F(EditingTest, DeleteWispRemovesOnlyThatWisp)
{
    const std::uint32_t a = edit::create_wisp(doc, head, scalp_slice(0, 1));
    const std::uint32_t b = edit::create_wisp(doc, head, scalp_slice(1, 1));
    edit::delete_wisp(doc, a);
    ASSERT_EQ(doc.wisps.size(), 1u);
    EXPECT_EQ(doc.wisps[0].id, b);
    EXPECT_THROW(edit::delete_wisp(doc, a), InvalidInputException);
}

TEST_F(EditingTest, SetParamsValidatesRanges)
{
    const std::uint32_t id = edit::create_wisp(doc, head, scalp_slice(0, 1));
    DistributionParams p = doc.find_wisp(id)->params;
    p.density = -1.0;
    EXPECT_THROW(edit::set_params(doc, id, p), InvalidInputException);
    p.density = 50.0;
    edit::set_params(doc, id, p);
    EXPECT_EQ(doc.find_wisp(id)->params.density, 50.0);
}

namespace {

double angle_between(const glm::dvec3& a, const glm::dvec3& b)
{
    return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0));
}

} // namespace

TEST_F(EditingTest, DraggingAlongTheNormalArrowFlipsTheRecomputedFrameButNotTheCarriedOne)
{
    // A new wisp's key strand runs straight along the scalp normal, so its default normal axis
    // is the scalp normal made perpendicular to a tangent parallel to it: undefined. A drag of
    // the tip along that arrow tilts the tangent towards it, and the recomputed normal axis
    // then points the other way (the scalp normal's part across the tilted tangent).
    const std::uint32_t id = edit::create_wisp(doc, head, scalp_slice(0, 1));
    const std::size_t tip = doc.find_wisp(id)->control_points.size() - 1;
    const glm::dvec3 arrow = styling_frame(*doc.find_wisp(id), head, tip).axis(StylingAxis::Normal);
    StyleDocument recomputed = doc;
    double worst_recomputed = 0.0;
    for (int step = 1; step <= 6; ++step)
    {
        const Wisp before = *doc.find_wisp(id);
        const StylingFrame seen = styling_frame(before, head, tip);
        const glm::dvec3 to =
            before.control_points[tip].position + 0.25 * seen.axis(StylingAxis::Normal);
        edit::move_control_point(doc, id, tip, to);
        edit::carry_styling_frame(doc, head, before, tip, StylingAxis::Normal);
        const StylingFrame carried = styling_frame(*doc.find_wisp(id), head, tip);
        // The active arrow stays exactly; the frame stays orthonormal and right-handed.
        EXPECT_LT(glm::length(carried.axis(StylingAxis::Normal) - arrow), 1e-9) << step;
        for (int a = 0; a < 3; ++a)
        {
            EXPECT_NEAR(glm::length(carried.axes[a]), 1.0, 1e-12);
            EXPECT_NEAR(glm::dot(carried.axes[a], carried.axes[(a + 1) % 3]), 0.0, 1e-12);
            // The other arrows turn with the key strand, a little each step.
            EXPECT_LT(angle_between(carried.axes[a], seen.axes[a]), 20.0 * M_PI / 180.0) << step;
        }
        EXPECT_NEAR(glm::dot(glm::cross(carried.axes[0], carried.axes[1]), carried.axes[2]), 1.0,
                    1e-12);

        const Wisp old_recomputed = *recomputed.find_wisp(id);
        const glm::dvec3 was = styling_frame(old_recomputed, head, tip).axis(StylingAxis::Normal);
        edit::move_control_point(recomputed, id, tip,
                                 old_recomputed.control_points[tip].position + 0.25 * was);
        worst_recomputed = std::max(
            worst_recomputed, angle_between(was, styling_frame(*recomputed.find_wisp(id), head, tip)
                                                     .axis(StylingAxis::Normal)));
    }
    // Without carrying, some step turns the arrow by more than a right angle.
    EXPECT_GT(worst_recomputed, M_PI / 2) << worst_recomputed * 180 / M_PI << " degrees";
}

TEST_F(EditingTest, CarriedFrameKeepsTheKeptArrowOfATurnedFrameAndTurnsTheOthersWithTheStrand)
{
    // The tip: a uniform Catmull-Rom tangent at an inner control point does not depend on that
    // point, at the tip it does.
    const std::uint32_t id = styled_wisp(scalp_slice(0, 2));
    const std::size_t tip = doc.find_wisp(id)->control_points.size() - 1;
    edit::rotate_styling_frame(doc, id, tip, StylingAxis::Tangent, 0.4);
    for (StylingAxis keep : {StylingAxis::Tangent, StylingAxis::Normal, StylingAxis::Cross})
    {
        StyleDocument d = doc;
        const Wisp before = *d.find_wisp(id);
        const StylingFrame seen = styling_frame(before, head, tip);
        edit::move_control_point(d, id, tip,
                                 before.control_points[tip].position + glm::dvec3(0.3, 0.1, -0.2));
        edit::carry_styling_frame(d, head, before, tip, keep);
        const Wisp& after = *d.find_wisp(id);
        const StylingFrame carried = styling_frame(after, head, tip);
        EXPECT_LT(glm::length(carried.axis(keep) - seen.axis(keep)), 1e-9);
        // Turned from what was seen by no more than the key strand's tangent turned (the
        // transport), plus the turn back onto the kept arrow, which is at most as much again.
        const double strand_turn = angle_between(default_styling_frame(before, head, tip).axes[0],
                                                 default_styling_frame(after, head, tip).axes[0]);
        EXPECT_GT(strand_turn, 0.01);
        for (int a = 0; a < 3; ++a)
            EXPECT_LE(angle_between(carried.axes[a], seen.axes[a]), 2.0 * strand_turn + 1e-9);
        // Only the tip's rotation changed.
        for (std::size_t i = 0; i < after.control_points.size(); ++i)
        {
            if (i != tip)
            {
                EXPECT_EQ(after.control_points[i].frame_rotation,
                          before.control_points[i].frame_rotation);
            }
        }
    }
    // Nothing moved: the frame is the one it was.
    StyleDocument same = doc;
    edit::carry_styling_frame(same, head, *doc.find_wisp(id), tip, StylingAxis::Normal);
    const glm::dquat q0 = doc.find_wisp(id)->control_points[tip].frame_rotation;
    const glm::dquat q1 = same.find_wisp(id)->control_points[tip].frame_rotation;
    EXPECT_NEAR(std::abs(glm::dot(q0, q1)), 1.0, 1e-12);
    EXPECT_THROW(edit::carry_styling_frame(same, head, *doc.find_wisp(id), 9, StylingAxis::Normal),
                 InvalidInputException);
}

TEST(ProportionalEditing, SmoothFalloffIsOneAtTheMovedPointAndZeroFromTheRadiusOn)
{
    EXPECT_EQ(edit::proportional_falloff(0.0), 1.0);
    EXPECT_EQ(edit::proportional_falloff(0.25), 0.84375); // 1 - 3/16 + 2/64
    EXPECT_EQ(edit::proportional_falloff(0.5), 0.5);
    EXPECT_EQ(edit::proportional_falloff(0.75), 0.15625); // 1 - 27/16 + 54/64
    EXPECT_EQ(edit::proportional_falloff(1.0), 0.0);
    EXPECT_EQ(edit::proportional_falloff(1.5), 0.0);
    EXPECT_EQ(edit::proportional_falloff(-0.1), 0.0);
    EXPECT_EQ(edit::proportional_falloff(std::nan("")), 0.0);
}

TEST(ProportionalEditing, NeighboursMoveByTheFalloffOfTheirArcDistance)
{
    // Chords 1, 2, 1, 3 along y: from point 2, point 1 is 2 away, point 3 is 1, point 4 is 4,
    // the root 3.
    const std::vector<glm::dvec3> points{{0, 0, 0}, {0, 1, 0}, {0, 3, 0}, {0, 4, 0}, {0, 7, 0}};
    const glm::dvec3 d(0.5, 0.0, -1.0);
    const std::vector<glm::dvec3> out = edit::proportional_move(points, 2, d, 4.0);
    ASSERT_EQ(out.size(), points.size());
    EXPECT_EQ(out[0], points[0]);               // the root stays (falloff 0.15625 there)
    EXPECT_EQ(out[1], points[1] + 0.5 * d);     // d/r = 0.5
    EXPECT_EQ(out[2], points[2] + d);           // the whole displacement
    EXPECT_EQ(out[3], points[3] + 0.84375 * d); // d/r = 0.25
    EXPECT_EQ(out[4], points[4]);               // d/r = 1: not moved
    // Radius 0: only the moved point.
    const std::vector<glm::dvec3> alone = edit::proportional_move(points, 2, d, 0.0);
    for (std::size_t i = 0; i < points.size(); ++i)
        EXPECT_EQ(alone[i], points[i] + (i == 2 ? d : glm::dvec3(0.0)));
}

TEST(ProportionalEditing, DistanceIsArcLengthAlongTheKeyStrandNotStraightAcross)
{
    // A U turn: point 3 is 2 from point 1 in space but 4 along the strand.
    const std::vector<glm::dvec3> points{{0, 0, 0}, {0, 2, 0}, {2, 2, 0}, {2, 0, 0}};
    const glm::dvec3 d(0.0, 1.0, 0.0);
    const std::vector<glm::dvec3> out = edit::proportional_move(points, 1, d, 4.0);
    EXPECT_EQ(out[0], points[0]);
    EXPECT_EQ(out[1], points[1] + d);
    EXPECT_EQ(out[2], points[2] + 0.5 * d);
    EXPECT_EQ(out[3], points[3]);
}

TEST(ProportionalEditing, BadInputIsRefused)
{
    const std::vector<glm::dvec3> points{{0, 0, 0}, {0, 1, 0}, {0, 2, 0}};
    const glm::dvec3 d(1.0, 0.0, 0.0);
    EXPECT_THROW(edit::proportional_move(points, 0, d, 1.0), InvalidInputException);
    EXPECT_THROW(edit::proportional_move(points, 3, d, 1.0), InvalidInputException);
    EXPECT_THROW(edit::proportional_move(points, 1, d, -1.0), InvalidInputException);
    EXPECT_THROW(edit::proportional_move(points, 1, d, std::nan("")), InvalidInputException);
    EXPECT_THROW(edit::proportional_move(points, 1, glm::dvec3(std::nan(""), 0, 0), 1.0),
                 InvalidInputException);
}

TEST_F(EditingTest, SetControlPointPositionsMovesAllButTheRootAndKeepsTheFrames)
{
    const std::uint32_t id = styled_wisp(scalp_slice(0, 2));
    const Wisp before = *doc.find_wisp(id);
    std::vector<glm::dvec3> positions;
    for (const ControlPoint& c : before.control_points)
        positions.push_back(c.position);
    const std::vector<glm::dvec3> moved =
        edit::proportional_move(positions, 2, glm::dvec3(0.4, 0.0, 0.0), 3.0);
    edit::set_control_point_positions(doc, id, moved);
    const Wisp after = *doc.find_wisp(id);
    for (std::size_t i = 0; i < moved.size(); ++i)
    {
        EXPECT_EQ(after.control_points[i].position, moved[i]);
        EXPECT_EQ(after.control_points[i].frame_rotation, before.control_points[i].frame_rotation);
    }
    // The root stays on the scalp; sizes must match; neighbours must not coincide.
    std::vector<glm::dvec3> bad = moved;
    bad[0] += glm::dvec3(0.1, 0.0, 0.0);
    EXPECT_THROW(edit::set_control_point_positions(doc, id, bad), InvalidInputException);
    bad = moved;
    bad.pop_back();
    EXPECT_THROW(edit::set_control_point_positions(doc, id, bad), InvalidInputException);
    bad = moved;
    bad[2] = bad[1];
    EXPECT_THROW(edit::set_control_point_positions(doc, id, bad), InvalidInputException);
    bad = moved;
    bad[1].x = std::nan("");
    EXPECT_THROW(edit::set_control_point_positions(doc, id, bad), InvalidInputException);
    EXPECT_EQ(*doc.find_wisp(id), after);
}
