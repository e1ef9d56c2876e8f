// Fill the scalp in one step (issue 13): N = 400 wisps on the default head and the three real
// heads of ../shared/data/heads, with the figures checked: >= 99% of the scalp area in
// some wisp, no triangle in two wisps, every wisp connected, wisp areas within +-25% of their
// mean (where the head's triangles allow it, see kHeads), key strands outside the head at every
// spline sample; and the API's behaviour (determinism, free scalp, bad input).

#include <algorithm>
#include <limits>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "hair/base/errors.h"
#include "hair/generation/key_strand.h"
#include "hair/head/head.h"
#include "hair/style/scalp_fill.h"
#include "hair/style/style_editing.h"

using namespace hair;

namespace {

struct FillHead
{
    const char* name;
    std::string path;
    LengthUnit units;
    //! The bounds on wisp area / mean that the head's triangles allow at N = 400. The issue's
    //! +-25% holds on the default head and the ICT head (3 to 15 triangles a wisp). It cannot on
    //! the other two, where a wisp is one or two whole triangles: the Lee Perry-Smith scalp has
    //! 857 triangles of 0.14 to 0.9 times the mean wisp area, the MakeHuman scalp 490 triangles
    //! (largest 2.5 times the mean wisp area) in three pieces, one of them smaller than a twentieth
    //! of a wisp (it still gets a wisp of its own, so that the whole scalp is covered).
    double max_ratio;
    double min_ratio;
};

const std::string kShared = HAIR_TEST_SHARED_HEADS;

const FillHead kHeads[] = {
    {"mannequin", std::string(HAIR_TEST_DATA_DIR) + "/mannequin_head.obj", {"cm", 1.0}, 1.25, 0.75},
    {"ict", kShared + "/ict_facekit/ict_head_skin.obj", {"cm", 1.0}, 1.25, 0.75},
    {"lee_perry_smith",
     kShared + "/lee_perry_smith/lee_perry_smith.obj",
     {"unitless", 4.7},
     1.6,
     0.5},
    {"makehuman", kShared + "/makehuman/makehuman_head.obj", {"dm", 10.0}, 2.6, 0.0},
};

std::string head_name(const ::testing::TestParamInfo<FillHead>& info)
{
    return info.param.name;
}

class FillOnHead : public ::testing::TestWithParam<FillHead>
{
protected:
    void SetUp() override
    {
        if (!std::filesystem::exists(GetParam().path))
            GTEST_SKIP() << "head " << GetParam().path
                         << " is absent (../shared/data/heads not here)";
    }
};

} // namespace

TEST_P(FillOnHead, FourHundredWispsCoverTheScalpOnceConnectedBalancedAndOutsideTheHead)
{
    const Head head = Head::load(GetParam().path, GetParam().units);
    StyleDocument doc = edit::new_document(head, "filled");
    FillOptions options;
    options.wisps = 400;
    options.length_cm = 4.0;
    fill_document(doc, head, options, FillMode::ReplaceAll);

    ASSERT_EQ(doc.wisps.size(), 400u);
    EXPECT_NO_THROW(validate_against_head(doc, head));
    const FillReport r = measure_fill(head, head.scalp_triangles(), doc.wisps);
    EXPECT_GE(r.covered_area, 0.99 * r.scalp_area);
    EXPECT_EQ(r.shared_triangles, 0u);
    EXPECT_EQ(r.disconnected_wisps, 0u);
    EXPECT_LE(r.max_area_ratio, GetParam().max_ratio);
    EXPECT_GE(r.min_area_ratio, GetParam().min_ratio);
    EXPECT_GE(r.min_key_strand_distance, 0.0);

    for (const Wisp& w : doc.wisps)
    {
        EXPECT_EQ(w.name, "fill " + std::to_string(w.id));
        ASSERT_GE(w.control_points.size(), 2u);
        // The root is at the centre of the first triangle, the key strand as long as asked
        // (control polygon, within what pushing it out of the head added).
        EXPECT_EQ(w.control_points[0].position, triangle_centroid(head.mesh(), w.triangles[0]));
        double polygon = 0.0;
        for (std::size_t i = 1; i < w.control_points.size(); ++i)
            polygon += glm::length(w.control_points[i].position - w.control_points[i - 1].position);
        EXPECT_NEAR(to_cm(polygon, head.units()), 4.0, 0.4) << wisp_label(w);
        // Combed downwards overall: the tip is below the root.
        EXPECT_LT(w.control_points.back().position.y, w.control_points[0].position.y)
            << wisp_label(w);
    }
}

INSTANTIATE_TEST_SUITE_P(Heads, FillOnHead, ::testing::ValuesIn(kHeads), head_name);

namespace {
const Head& mannequin()
{
    static const Head head =
        Head::load(std::string(HAIR_TEST_DATA_DIR) + "/mannequin_head.obj", {"cm", 1.0});
    return head;
}
} // namespace

TEST(ScalpFill, SameInputGivesTheSameWispsAndAnotherSeedOthers)
{
    const Head& head = mannequin();
    const ScalpPartition a = partition_scalp(head, head.scalp_triangles(), 120, 7);
    const ScalpPartition b = partition_scalp(head, head.scalp_triangles(), 120, 7);
    const ScalpPartition c = partition_scalp(head, head.scalp_triangles(), 120, 8);
    EXPECT_EQ(a.wisps, b.wisps);
    EXPECT_EQ(a.areas, b.areas);
    EXPECT_NE(a.wisps, c.wisps);
    EXPECT_EQ(a.components, 1);
}

TEST(ScalpFill, DisconnectedScalpPiecesGetWispsByArea)
{
    const Head& head = mannequin();
    // Two pieces of the scalp: the left and the right of x = 0, without a strip in between.
    std::vector<std::uint32_t> left, right, both;
    double left_area = 0.0, right_area = 0.0;
    for (std::uint32_t t : head.scalp_triangles())
    {
        const glm::dvec3 c = triangle_centroid(head.mesh(), t);
        if (c.x < -1.0)
        {
            left.push_back(t);
            left_area += head.triangle_areas()[t];
        }
        else if (c.x > 2.0)
        {
            right.push_back(t);
            right_area += head.triangle_areas()[t];
        }
    }
    both = left;
    both.insert(both.end(), right.begin(), right.end());
    const ScalpPartition p = partition_scalp(head, both, 50, 1);
    EXPECT_EQ(p.components, 2);
    ASSERT_EQ(p.wisps.size(), 50u);
    const std::set<std::uint32_t> left_set(left.begin(), left.end());
    std::size_t on_left = 0;
    for (const auto& w : p.wisps)
    {
        const bool first_left = left_set.count(w.front()) != 0;
        for (std::uint32_t t : w)
            EXPECT_EQ(left_set.count(t) != 0, first_left) << "a wisp spans both pieces";
        on_left += first_left ? 1 : 0;
    }
    const double expected_left = 50.0 * left_area / (left_area + right_area);
    EXPECT_NEAR(static_cast<double>(on_left), expected_left, 1.0);
}

TEST(ScalpFill, FreeScalpKeepsTheWispsAndFillsOnlyWhatTheyLeave)
{
    const Head& head = mannequin();
    StyleDocument doc = edit::new_document(head, "partial");
    const std::vector<std::uint32_t> first(head.scalp_triangles().begin(),
                                           head.scalp_triangles().begin() + 200);
    const std::uint32_t kept = edit::create_wisp(doc, head, first, "mine");
    FillOptions options;
    options.wisps = 30;
    options.length_cm = 5.0;
    options.parting = PartingPreset::Left;
    fill_document(doc, head, options, FillMode::FreeScalp);
    ASSERT_EQ(doc.wisps.size(), 31u);
    EXPECT_EQ(doc.wisps[0].id, kept);
    EXPECT_EQ(doc.wisps[0].triangles, first);
    std::set<std::uint32_t> seen;
    for (const Wisp& w : doc.wisps)
        for (std::uint32_t t : w.triangles)
            EXPECT_TRUE(seen.insert(t).second) << "triangle " << t << " twice";
    EXPECT_EQ(seen.size(), head.scalp_triangles().size());
    EXPECT_EQ(doc.wisps[1].name, "fill " + std::to_string(doc.wisps[1].id));
    EXPECT_NO_THROW(validate_against_head(doc, head));

    // Replace all: the kept wisp is gone, ids start again at 1.
    fill_document(doc, head, options, FillMode::ReplaceAll);
    ASSERT_EQ(doc.wisps.size(), 30u);
    EXPECT_EQ(doc.wisps[0].id, 1u);
}

TEST(ScalpFill, PartingCombsHairAwayFromItOnBothSides)
{
    const Head& head = mannequin();
    FillOptions options;
    options.parting = PartingPreset::Centre;
    options.flow = {0.0, 0.0, 0.0};
    const CombField field(head, options);
    ASSERT_GE(field.parting().size(), 2u);
    // Just off the parting on either side, the field points away from it.
    const glm::dvec3 top = field.parting()[field.parting().size() / 2];
    const SurfacePoint left = head.closest_scalp_point(top + glm::dvec3(1.0, 0.0, 0.0));
    const SurfacePoint right = head.closest_scalp_point(top + glm::dvec3(-1.0, 0.0, 0.0));
    EXPECT_GT(field.direction(left.position, left.normal).x, 0.0);
    EXPECT_LT(field.direction(right.position, right.normal).x, 0.0);
    // Left and right presets sit on the subject's left (+X) and right (-X).
    EXPECT_GT(parting_line(head, PartingPreset::Left)[0].x, 0.5);
    EXPECT_LT(parting_line(head, PartingPreset::Right)[0].x, -0.5);
    EXPECT_TRUE(parting_line(head, PartingPreset::None).empty());
}

namespace {
// The distance from `p` to the polyline `line`.
double distance_to_polyline(const glm::dvec3& p, const std::vector<glm::dvec3>& line)
{
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < line.size(); ++i)
    {
        const glm::dvec3 d = line[i + 1] - line[i];
        const double t = std::clamp(glm::dot(p - line[i], d) / glm::dot(d, d), 0.0, 1.0);
        best = std::min(best, glm::length(p - (line[i] + t * d)));
    }
    return best;
}
} // namespace

TEST(ScalpFill, APaintedStripOfTrianglesBecomesAPartingLineInOrderOnTheScalp)
{
    const Head& head = mannequin();
    // The strip a user paints along the left preset's line: scalp triangles within 0.4 cm of it.
    const std::vector<glm::dvec3> preset = parting_line(head, PartingPreset::Left);
    std::vector<std::uint32_t> strip;
    for (std::uint32_t t : head.scalp_triangles())
        if (distance_to_polyline(triangle_centroid(head.mesh(), t), preset) < 0.4)
            strip.push_back(t);
    ASSERT_GE(strip.size(), 20u);
    const std::vector<glm::dvec3> line = parting_line_from_triangles(head, strip);
    // About one point a cm of the strip's length, in order from the back to the face (+Z), on
    // the scalp, near the line painted along.
    double length = 0.0;
    for (std::size_t i = 0; i + 1 < preset.size(); ++i)
        length += glm::length(preset[i + 1] - preset[i]);
    EXPECT_GE(line.size(), static_cast<std::size_t>(0.7 * length));
    EXPECT_LE(line.size(), static_cast<std::size_t>(1.3 * length) + 1);
    for (std::size_t i = 0; i < line.size(); ++i)
    {
        const glm::dvec3& p = line[i];
        EXPECT_LT(glm::length(head.closest_scalp_point(p).position - p), 1e-9) << "point " << i;
        EXPECT_LT(distance_to_polyline(p, preset), 0.4) << "point " << i;
        if (i > 0)
        {
            EXPECT_GT(p.z, line[i - 1].z) << "point " << i;
        }
    }
    // The same triangles in another order give the same line.
    std::vector<std::uint32_t> reversed(strip.rbegin(), strip.rend());
    reversed.push_back(strip.front());
    EXPECT_EQ(parting_line_from_triangles(head, reversed), line);
    // Combed from it: just off the drawn line on either side, the field points away from it.
    FillOptions options;
    options.parting = PartingPreset::None;
    options.parting_line = line;
    options.flow = {0.0, 0.0, 0.0};
    const CombField field(head, options);
    EXPECT_EQ(field.parting(), line);
    const glm::dvec3 top = line[line.size() / 2];
    const SurfacePoint out = head.closest_scalp_point(top + glm::dvec3(1.0, 0.0, 0.0));
    const SurfacePoint in = head.closest_scalp_point(top + glm::dvec3(-1.0, 0.0, 0.0));
    EXPECT_GT(field.direction(out.position, out.normal).x, 0.0);
    EXPECT_LT(field.direction(in.position, in.normal).x, 0.0);
}

TEST(ScalpFill, APartingStripThatIsNotALineIsRefusedWithTheReason)
{
    const Head& head = mannequin();
    const std::uint32_t t = head.scalp_triangles().front();
    const auto refused = [&](const std::vector<std::uint32_t>& tris, const std::string& why) {
        try
        {
            parting_line_from_triangles(head, tris);
            ADD_FAILURE() << "accepted: " << why;
        }
        catch (const InvalidInputException& e)
        {
            EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
        }
    };
    refused({}, "at least 2 distinct triangles, got 0");
    refused({t, t, t}, "at least 2 distinct triangles, got 1");
    const auto count = static_cast<std::uint32_t>(head.mesh().triangles.size());
    refused({t, count}, "triangle " + std::to_string(count) + " is out of range");
}

TEST(ScalpFill, FlowAndPartingParseAndBadInputIsRefusedWithAMessage)
{
    EXPECT_EQ(parse_flow("back"), glm::dvec3(0.0, 0.0, -1.0));
    EXPECT_EQ(parse_flow("down"), glm::dvec3(0.0, -1.0, 0.0));
    EXPECT_EQ(parse_flow("0,0,2"), glm::dvec3(0.0, 0.0, 1.0));
    EXPECT_THROW(parse_flow("sideways"), InvalidInputException);
    EXPECT_THROW(parse_flow("0,0,0"), InvalidInputException);
    EXPECT_THROW(parse_flow("1,2"), InvalidInputException);
    EXPECT_EQ(parse_parting_preset("center"), PartingPreset::Centre);
    EXPECT_THROW(parse_parting_preset("middle"), InvalidInputException);

    const Head& head = mannequin();
    EXPECT_THROW(partition_scalp(head, head.scalp_triangles(), 0, 1), InvalidInputException);
    EXPECT_THROW(partition_scalp(head, {head.scalp_triangles()[0]}, 2, 1), InvalidInputException);
    EXPECT_THROW(
        partition_scalp(head, {head.scalp_triangles()[0], head.scalp_triangles()[0]}, 1, 1),
        InvalidInputException);
    StyleDocument doc = edit::new_document(head);
    FillOptions bad;
    bad.length_cm = -1.0;
    try
    {
        fill_document(doc, head, bad, FillMode::ReplaceAll);
        FAIL() << "a negative length was accepted";
    }
    catch (const InvalidInputException& e)
    {
        EXPECT_NE(std::string(e.what()).find("length"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(doc.wisps.empty());
}
