// Live symmetry (issue 13): mirror twins linked in the document, their links in the style file,
// and an edit of one twin followed by the other through the symmetry plane.

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "libhair/helpers.h"
#include "hair/base/errors.h"
#include "hair/style/style_editing.h"
#include "hair/style/style_json.h"

using namespace hair;
using hair::test::make_sphere_head;

namespace {

struct LiveSymmetryTest : ::testing::Test
{
    Head head = make_sphere_head();
    StyleDocument doc = edit::new_document(head, "symmetry");

    // Scalp triangles on the +x side (centroid x > 1.5): their mirrors are on the -x side.
    std::vector<std::uint32_t> right_side(std::size_t count) const
    {
        std::vector<std::uint32_t> out;
        for (std::uint32_t t : head.scalp_triangles())
            if (triangle_centroid(head.mesh(), t).x > 1.5 && out.size() < count)
                out.push_back(t);
        return out;
    }
    // A linked pair: the source on the right side, its twin (returned second) on the left.
    std::pair<std::uint32_t, std::uint32_t> linked_pair()
    {
        const std::uint32_t a = edit::create_wisp(doc, head, right_side(3));
        const std::uint32_t b = edit::mirror_wisp_linked(doc, head, a);
        return {a, b};
    }
    // The twin's key strand is the mirror image (x -> -x on this head) of the source's, rooted
    // at the twin's root.
    void expect_mirrored(std::uint32_t a, std::uint32_t b) const
    {
        const Wisp& wa = *doc.find_wisp(a);
        const Wisp& wb = *doc.find_wisp(b);
        ASSERT_EQ(wa.control_points.size(), wb.control_points.size());
        for (std::size_t i = 0; i < wa.control_points.size(); ++i)
        {
            const glm::dvec3 da = wa.control_points[i].position - wa.control_points[0].position;
            const glm::dvec3 db = wb.control_points[i].position - wb.control_points[0].position;
            EXPECT_LT(glm::length(db - glm::dvec3(-da.x, da.y, da.z)), 1e-12) << i;
            EXPECT_EQ(wb.control_points[i].frame_rotation,
                      edit::mirror_rotation(wa.control_points[i].frame_rotation))
                << i;
        }
    }
};

} // namespace

TEST_F(LiveSymmetryTest, MirrorWispLinkedLinksBothWaysAndPlainMirrorDoesNot)
{
    const auto [a, b] = linked_pair();
    EXPECT_EQ(doc.find_wisp(a)->mirror_of, b);
    EXPECT_EQ(doc.find_wisp(b)->mirror_of, a);
    EXPECT_NO_THROW(validate_symmetry_links(doc));
    // A plain mirror of a linked wisp is a copy without the link.
    const std::uint32_t c = edit::mirror_wisp(doc, head, a);
    EXPECT_FALSE(doc.find_wisp(c)->mirror_of.has_value());
    // A linked wisp cannot be linked again.
    EXPECT_THROW(edit::mirror_wisp_linked(doc, head, a), InvalidInputException);
    EXPECT_THROW(edit::link_mirror_twins(doc, c, b), InvalidInputException);
    EXPECT_THROW(edit::link_mirror_twins(doc, c, c), InvalidInputException);
}

TEST_F(LiveSymmetryTest, MovingAControlPointOfOneTwinMovesTheMirroredPointOfTheOther)
{
    const auto [a, b] = linked_pair();
    const StyleDocument before = doc;
    const glm::dvec3 p = doc.find_wisp(a)->control_points[2].position;
    edit::move_control_point(doc, a, 2, p + glm::dvec3(0.5, -0.25, 1.0));
    const auto followed = edit::propagate_symmetry(before, doc, head);
    ASSERT_EQ(followed, std::vector<std::uint32_t>{b});
    // The twin's point 2 moved by the mirrored displacement (-0.5, -0.25, 1.0); the others stay.
    const Wisp& was = *before.find_wisp(b);
    const Wisp& now = *doc.find_wisp(b);
    const glm::dvec3 moved = now.control_points[2].position - was.control_points[2].position;
    EXPECT_NEAR(moved.x, -0.5, 1e-12);
    EXPECT_NEAR(moved.y, -0.25, 1e-12);
    EXPECT_NEAR(moved.z, 1.0, 1e-12);
    for (std::size_t i : {0u, 1u, 3u})
        EXPECT_LT(glm::length(now.control_points[i].position - was.control_points[i].position),
                  1e-12)
            << i;
    expect_mirrored(a, b);
}

TEST_F(LiveSymmetryTest, EitherTwinLeads)
{
    const auto [a, b] = linked_pair();
    const StyleDocument before = doc;
    const glm::dvec3 tip = doc.find_wisp(b)->control_points.back().position;
    edit::add_control_point(doc, b, tip + glm::dvec3(-1.0, -2.0, 0.5));
    EXPECT_EQ(edit::propagate_symmetry(before, doc, head), std::vector<std::uint32_t>{a});
    EXPECT_EQ(doc.find_wisp(a)->control_points.size(), 5u);
    expect_mirrored(b, a);
}

TEST_F(LiveSymmetryTest, InsertDeleteAndFrameRotationsAreFollowed)
{
    const auto [a, b] = linked_pair();
    StyleDocument before = doc;
    const Wisp& w = *doc.find_wisp(a);
    const glm::dvec3 mid = 0.5 * (w.control_points[1].position + w.control_points[2].position) +
                           glm::dvec3(0.3, 0.0, 0.0);
    edit::insert_control_point(doc, a, 2, mid);
    edit::propagate_symmetry(before, doc, head);
    EXPECT_EQ(doc.find_wisp(b)->control_points.size(), 5u);
    expect_mirrored(a, b);

    before = doc;
    edit::rotate_styling_frame(doc, a, 1, StylingAxis::Normal, 0.4);
    edit::propagate_symmetry(before, doc, head);
    expect_mirrored(a, b);
    EXPECT_NE(doc.find_wisp(b)->control_points[1].frame_rotation, glm::dquat(1, 0, 0, 0));

    before = doc;
    edit::delete_control_point(doc, a, 3);
    edit::propagate_symmetry(before, doc, head);
    EXPECT_EQ(doc.find_wisp(b)->control_points.size(), 4u);
    expect_mirrored(a, b);
}

TEST_F(LiveSymmetryTest, ParametersAndTrianglesAreFollowedButNotNameColourOrSeed)
{
    const auto [a, b] = linked_pair();
    StyleDocument before = doc;
    DistributionParams p = doc.find_wisp(a)->params;
    p.density = 333.0;
    p.max_offset = 0.4;
    edit::set_params(doc, a, p);
    Wisp& wa = *doc.find_wisp(a);
    wa.name = "left side";
    wa.colour = {1.0f, 0.0f, 0.0f};
    wa.seed = 77;
    edit::propagate_symmetry(before, doc, head);
    const Wisp& wb = *doc.find_wisp(b);
    EXPECT_EQ(wb.params, p);
    EXPECT_EQ(wb.name, before.find_wisp(b)->name);
    EXPECT_EQ(wb.colour, before.find_wisp(b)->colour);
    EXPECT_EQ(wb.seed, before.find_wisp(b)->seed);

    // New triangles (another first triangle too): the twin takes their mirrors and its key
    // strand moves to its new root.
    before = doc;
    const std::vector<std::uint32_t> tris = right_side(6);
    const std::vector<std::uint32_t> mine(tris.begin() + 2, tris.end());
    edit::set_wisp_triangles(doc, head, a, mine);
    edit::propagate_symmetry(before, doc, head);
    const Wisp& moved = *doc.find_wisp(b);
    EXPECT_EQ(moved.triangles, edit::mirrored_triangles(head, doc.head.symmetry_plane, mine));
    EXPECT_EQ(moved.control_points[0].position, triangle_centroid(head.mesh(), moved.triangles[0]));
    for (std::uint32_t t : moved.triangles)
        EXPECT_LT(triangle_centroid(head.mesh(), t).x, -1.5);
    expect_mirrored(a, b);
}

TEST_F(LiveSymmetryTest, NothingIsFollowedWithLiveSymmetryOffOrWhenBothTwinsChanged)
{
    const auto [a, b] = linked_pair();
    doc.live_symmetry = false;
    StyleDocument before = doc;
    const glm::dvec3 p = doc.find_wisp(a)->control_points[1].position;
    edit::move_control_point(doc, a, 1, p + glm::dvec3(0.2, 0.0, 0.0));
    EXPECT_TRUE(edit::propagate_symmetry(before, doc, head).empty());
    EXPECT_EQ(*doc.find_wisp(b), *before.find_wisp(b));
    EXPECT_EQ(doc.find_wisp(a)->mirror_of, b); // the link is kept

    doc.live_symmetry = true;
    before = doc;
    edit::move_control_point(doc, a, 1, p + glm::dvec3(0.4, 0.0, 0.0));
    const glm::dvec3 q = doc.find_wisp(b)->control_points[1].position;
    edit::move_control_point(doc, b, 1, q + glm::dvec3(0.0, 0.3, 0.0));
    const StyleDocument edited = doc;
    EXPECT_TRUE(edit::propagate_symmetry(before, doc, head).empty());
    EXPECT_EQ(doc, edited);
}

TEST_F(LiveSymmetryTest, AConstraintPlacesTheTwinsControlPointsButNotItsRoot)
{
    const auto [a, b] = linked_pair();
    const StyleDocument before = doc;
    const glm::dvec3 p = doc.find_wisp(a)->control_points[2].position;
    edit::move_control_point(doc, a, 2, p + glm::dvec3(0.5, 0.0, 0.0));
    // A stand-in for HeadVolume::push_out: nothing below z = 9.5.
    const auto floor = [](const glm::dvec3& q) { return glm::dvec3(q.x, q.y, std::max(q.z, 9.5)); };
    StyleDocument plain = doc;
    edit::propagate_symmetry(before, plain, head);
    edit::propagate_symmetry(before, doc, head, floor);
    const Wisp& twin = *doc.find_wisp(b);
    const Wisp& mirror = *plain.find_wisp(b);
    EXPECT_EQ(twin.control_points[0].position, mirror.control_points[0].position);
    int raised = 0;
    for (std::size_t i = 1; i < twin.control_points.size(); ++i)
    {
        EXPECT_EQ(twin.control_points[i].position, floor(mirror.control_points[i].position)) << i;
        raised += mirror.control_points[i].position.z < 9.5;
    }
    EXPECT_GT(raised, 0); // the constraint did act
}

TEST_F(LiveSymmetryTest, UnlinkingKeepsBothWispsAndStopsFollowing)
{
    const auto [a, b] = linked_pair();
    const Wisp twin = *doc.find_wisp(b);
    edit::unlink_mirror_twin(doc, b);
    ASSERT_EQ(doc.wisps.size(), 2u);
    EXPECT_FALSE(doc.find_wisp(a)->mirror_of.has_value());
    EXPECT_FALSE(doc.find_wisp(b)->mirror_of.has_value());
    EXPECT_EQ(doc.find_wisp(b)->control_points, twin.control_points);
    EXPECT_THROW(edit::unlink_mirror_twin(doc, a), InvalidInputException);

    const StyleDocument before = doc;
    const glm::dvec3 p = doc.find_wisp(a)->control_points[1].position;
    edit::move_control_point(doc, a, 1, p + glm::dvec3(0.2, 0.0, 0.0));
    EXPECT_TRUE(edit::propagate_symmetry(before, doc, head).empty());
    EXPECT_EQ(*doc.find_wisp(b), *before.find_wisp(b));
}

TEST_F(LiveSymmetryTest, DeletingAWispDropsItsLink)
{
    const auto [a, b] = linked_pair();
    edit::delete_wisp(doc, a);
    ASSERT_NE(doc.find_wisp(b), nullptr);
    EXPECT_FALSE(doc.find_wisp(b)->mirror_of.has_value());
    EXPECT_NO_THROW(validate_symmetry_links(doc));
}

TEST_F(LiveSymmetryTest, LinksAndTheSettingRoundTripThroughTheStyleFile)
{
    const auto [a, b] = linked_pair();
    edit::create_wisp(doc, head, right_side(5));
    doc.live_symmetry = false;
    const std::string text = serialize_style(doc);
    EXPECT_NE(text.find("\"mirror_of\": " + std::to_string(b)), std::string::npos);
    EXPECT_NE(text.find("\"live_symmetry\": false"), std::string::npos);
    const StyleDocument back = parse_style(text, "linked.json");
    EXPECT_EQ(back, doc);
    EXPECT_EQ(back.find_wisp(a)->mirror_of, b);
    EXPECT_EQ(back.find_wisp(b)->mirror_of, a);
    EXPECT_FALSE(back.live_symmetry);
    EXPECT_EQ(serialize_style(back), text);
}

TEST_F(LiveSymmetryTest, AStyleWithoutLinksIsWrittenWithoutTheSymmetryFields)
{
    edit::create_wisp(doc, head, right_side(3));
    const std::string text = serialize_style(doc);
    EXPECT_EQ(text.find("mirror_of"), std::string::npos);
    EXPECT_EQ(text.find("live_symmetry"), std::string::npos);
    const StyleDocument back = parse_style(text, "plain.json");
    EXPECT_TRUE(back.live_symmetry);
    EXPECT_EQ(serialize_style(back), text);
}

TEST(LiveSymmetryFile, TheDemoStylesAreWrittenBackByteForByte)
{
    for (const char* name : {"smooth_medium.json", "curly_short.json"})
    {
        const std::string path = std::string(HAIR_TEST_DATA_DIR) + "/styles/" + name;
        std::ifstream in(path, std::ios::binary);
        ASSERT_TRUE(in) << path;
        std::stringstream text;
        text << in.rdbuf();
        const StyleDocument doc = parse_style(text.str(), path);
        EXPECT_TRUE(doc.live_symmetry);
        for (const Wisp& w : doc.wisps)
            EXPECT_FALSE(w.mirror_of.has_value());
        EXPECT_EQ(serialize_style(doc), text.str()) << name;
    }
}

TEST_F(LiveSymmetryTest, BrokenLinksInAFileAreRefusedByName)
{
    const auto [a, b] = linked_pair();
    const std::uint32_t c = edit::create_wisp(doc, head, right_side(2));
    const std::string good = serialize_style(doc);
    const auto expect_refused = [](const std::string& text, const std::string& message) {
        try
        {
            parse_style(text, "links.json");
            ADD_FAILURE() << "accepted: " << message;
        }
        catch (const DocumentException& e)
        {
            EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
        }
    };
    const std::string link_b = "\"mirror_of\": " + std::to_string(b);
    const std::string link_a = "\"mirror_of\": " + std::to_string(a);
    auto replaced = [&](std::string text, const std::string& from, const std::string& to) {
        const auto at = text.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return text.replace(at, from.size(), to);
    };
    expect_refused(replaced(good, link_b, "\"mirror_of\": 99"),
                   "links.json: wisps[0] (id 0 \"wisp 0\").mirror_of: no wisp has id 99");
    expect_refused(replaced(good, link_b, link_a),
                   "mirror_of: a wisp cannot be its own mirror twin");
    expect_refused(replaced(good, link_b, "\"mirror_of\": " + std::to_string(c)),
                   "wisp 2 is not linked back to it (its mirror_of is not set)");
    expect_refused(replaced(good, link_b, "\"mirror_of\": -1"), "mirror_of");
    expect_refused(replaced(good, "\"live_symmetry\": true", "\"live_symmetry\": 1"),
                   "live_symmetry: must be true or false");
}
