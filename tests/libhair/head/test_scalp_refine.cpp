// Refining a head's scalp (hair/head/scalp_refine.h): counts, a conforming mesh with the same
// surface, orientation kept, bad input refused; and the issue-13 figure it exists for: 400 filled
// wisps within +-25% of their mean area on the real heads whose scalps are too coarse for it.
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "hair/base/errors.h"
#include "hair/head/head.h"
#include "hair/head/scalp_refine.h"
#include "hair/style/scalp_fill.h"
#include "hair/style/style_editing.h"

using namespace hair;

namespace {

// A closed octahedron, counter-clockwise from outside.
TriangleMesh octahedron()
{
    TriangleMesh m;
    m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                   {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    return m;
}

double total_area(const TriangleMesh& m)
{
    double a = 0.0;
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
        a += triangle_area(m, t);
    return a;
}

// Each undirected edge and how many triangles use it, and each directed edge's count.
void expect_closed_and_oriented(const TriangleMesh& m)
{
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> undirected, directed;
    for (const Triangle& t : m.triangles)
        for (int e = 0; e < 3; ++e)
        {
            const std::uint32_t a = t[static_cast<std::size_t>(e)];
            const std::uint32_t b = t[static_cast<std::size_t>((e + 1) % 3)];
            ++undirected[{std::min(a, b), std::max(a, b)}];
            ++directed[{a, b}];
        }
    for (const auto& [edge, uses] : undirected)
        EXPECT_EQ(uses, 2) << "edge " << edge.first << "-" << edge.second
                           << ": a T-junction or a hole";
    for (const auto& [edge, uses] : directed)
        EXPECT_EQ(uses, 1) << "edge " << edge.first << "-" << edge.second << " twice one way";
}

} // namespace

TEST(ScalpRefine, ScalpTrianglesSplitInFourTheirNeighboursToMatchTheSurfaceUnchanged)
{
    const TriangleMesh m = octahedron();
    // The top four faces are the scalp: each splits in 4; each bottom face shares one split edge
    // (the equator) and splits in 2.
    const RefinedScalp r = refine_scalp(m, {0, 1, 2, 3}, 1);
    EXPECT_EQ(r.levels, 1);
    EXPECT_EQ(r.mesh.triangles.size(), 4u * 4u + 4u * 2u);
    EXPECT_EQ(r.scalp.size(), 16u);
    EXPECT_EQ(r.mesh.positions.size(), 6u + 8u); // the 8 edges of the top faces
    for (std::size_t i = 0; i < 6; ++i)
        EXPECT_EQ(r.mesh.positions[i], m.positions[i]);
    expect_closed_and_oriented(r.mesh);
    EXPECT_NEAR(total_area(r.mesh), total_area(m), 1e-12);
    // Every piece faces as its triangle did; the scalp's pieces are the top's (z > 0).
    for (std::uint32_t t : r.scalp)
        EXPECT_GT(triangle_centroid(r.mesh, t).z, 0.0);
    for (std::size_t t = 0; t < r.mesh.triangles.size(); ++t)
    {
        const glm::dvec3 c = triangle_centroid(r.mesh, t);
        EXPECT_GT(glm::dot(triangle_normal(r.mesh, t), c), 0.0) << "triangle " << t;
    }
    // A scalp triangle's neighbours with two and three split edges: one top face only.
    const RefinedScalp one = refine_scalp(m, {0}, 1);
    EXPECT_EQ(one.mesh.triangles.size(), 4u + 3u * 2u + 4u); // its 3 neighbours halve
    expect_closed_and_oriented(one.mesh);
    const RefinedScalp two = refine_scalp(m, {0, 1, 2, 3}, 2);
    EXPECT_EQ(two.scalp.size(), 64u);
    expect_closed_and_oriented(two.mesh);
    EXPECT_NEAR(total_area(two.mesh), total_area(m), 1e-12);
    // Deterministic, and level 0 is the input.
    EXPECT_EQ(refine_scalp(m, {3, 1, 2, 0}, 2).mesh.triangles, two.mesh.triangles);
    EXPECT_EQ(refine_scalp(m, {0, 1}, 0).mesh.triangles, m.triangles);
    EXPECT_EQ(refine_scalp(m, {1, 0}, 0).scalp, (std::vector<std::uint32_t>{0, 1}));
}

TEST(ScalpRefine, BadLevelsAndIndicesAreRefusedWithTheReason)
{
    const TriangleMesh m = octahedron();
    EXPECT_THROW(refine_scalp(m, {0}, -1), InvalidInputException);
    try
    {
        refine_scalp(m, {0}, max_scalp_refine_levels + 1);
        ADD_FAILURE() << "accepted 5 levels";
    }
    catch (const InvalidInputException& e)
    {
        EXPECT_NE(std::string(e.what()).find("levels must be in [0, 4], got 5"), std::string::npos)
            << e.what();
    }
    try
    {
        refine_scalp(m, {0, 8}, 1);
        ADD_FAILURE() << "accepted triangle 8";
    }
    catch (const InvalidInputException& e)
    {
        EXPECT_NE(std::string(e.what()).find("scalp triangle 8 is out of range"), std::string::npos)
            << e.what();
    }
    // 16 triangles a wisp by default: 6,400 for 400 wisps.
    EXPECT_EQ(scalp_refine_levels_for(6400, 400), 0);
    EXPECT_EQ(scalp_refine_levels_for(6176, 400), 1);
    EXPECT_EQ(scalp_refine_levels_for(490, 400), 2); // 7,840
    EXPECT_EQ(scalp_refine_levels_for(857, 400), 2); // 13,712
    EXPECT_EQ(scalp_refine_levels_for(1, 1'000'000), max_scalp_refine_levels);
}

namespace {

struct CoarseHead
{
    const char* name;
    std::string path;
    LengthUnit units;
};

const std::string kShared = HAIR_TEST_SHARED_HEADS;

class RefinedFill : public ::testing::TestWithParam<CoarseHead>
{};

} // namespace

// The figures on the heads whose scalps are too coarse for 400 balanced wisps (a wisp is
// one or two whole triangles there: tests/libhair/style/test_scalp_fill.cpp): refined as
// scalp_refine_levels_for says, the fill of 400 wisps covers the scalp, shares no triangle, and
// every wisp's area is within +-25% of the mean.
TEST_P(RefinedFill, FourHundredWispsOnTheRefinedScalpAreWithinAQuarterOfTheirMeanArea)
{
    if (!std::filesystem::exists(GetParam().path))
        GTEST_SKIP() << "head " << GetParam().path << " is absent (../shared/data/heads not here)";
    const Head coarse = Head::load(GetParam().path, GetParam().units);
    const int levels = scalp_refine_levels_for(coarse.scalp_triangles().size(), 400);
    RefinedScalp r = refine_scalp(coarse.mesh(), coarse.scalp_triangles(), levels);
    const Head head(std::move(r.mesh), coarse.units(), r.scalp);
    EXPECT_NEAR(head.scalp_area(), coarse.scalp_area(), 1e-9 * coarse.scalp_area());
    StyleDocument doc = edit::new_document(head, "filled");
    FillOptions options;
    options.wisps = 400;
    options.length_cm = 4.0;
    fill_document(doc, head, options, FillMode::ReplaceAll);
    ASSERT_EQ(doc.wisps.size(), 400u);
    const FillReport report = measure_fill(head, head.scalp_triangles(), doc.wisps);
    EXPECT_GE(report.covered_area, 0.99 * report.scalp_area);
    EXPECT_EQ(report.shared_triangles, 0u);
    EXPECT_EQ(report.disconnected_wisps, 0u);
    EXPECT_LE(report.max_area_ratio, 1.25);
    EXPECT_GE(report.min_area_ratio, 0.75);
    EXPECT_GE(report.min_key_strand_distance, 0.0);
}

INSTANTIATE_TEST_SUITE_P(
    Heads, RefinedFill,
    ::testing::Values(
        CoarseHead{"lee_perry_smith", kShared + "/lee_perry_smith/lee_perry_smith.obj",
                   LengthUnit{"unitless", 4.7}},
        CoarseHead{"makehuman", kShared + "/makehuman/makehuman_head.obj", LengthUnit{"dm", 10.0}}),
    [](const ::testing::TestParamInfo<CoarseHead>& p) { return std::string(p.param.name); });
