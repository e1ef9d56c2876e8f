// The files in data/ that the product ships: the default head and the demo styles.

#include <algorithm>
#include <map>
#include <set>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "hair/analysis/head_penetration.h"
#include "hair/generation/wisp_generator.h"
#include "hair/head/head.h"
#include "hair/style/style_document.h"
#include "hair/style/style_json.h"
#include "hair/head/symmetry_plane.h"

using namespace hair;

namespace {
const std::string kData = HAIR_TEST_DATA_DIR;

const Head& default_head()
{
    static const Head head = Head::load(kData + "/mannequin_head.obj", {"cm", 1.0});
    return head;
}
} // namespace

TEST(DefaultHead, IsAClosedConsistentlyOrientedManifoldOfTheRightSize)
{
    const Head& head = default_head();
    const TriangleMesh& m = head.mesh();
    EXPECT_GE(m.triangle_count(), 20000u);
    EXPECT_LE(m.triangle_count(), 60000u);
    // Loaded as written: nothing merged, dropped or flipped.
    EXPECT_EQ(head.load_report().merged_vertices, 0u);
    EXPECT_EQ(head.load_report().dropped_degenerate, 0u);
    EXPECT_EQ(head.load_report().flipped_triangles, 0u);
    // Every directed edge once, and its reverse once: closed, manifold, consistently oriented.
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    for (const Triangle& t : m.triangles)
        for (int k = 0; k < 3; ++k)
            ++directed[{t[k], t[(k + 1) % 3]}];
    for (const auto& [edge, count] : directed)
    {
        ASSERT_EQ(count, 1) << "edge " << edge.first << "-" << edge.second
                            << " used twice the same way";
        ASSERT_EQ(directed.count({edge.second, edge.first}), 1u)
            << "edge " << edge.first << "-" << edge.second << " is on a boundary";
    }
    // Outward: positive signed volume (divergence theorem), of a head's size (4-6 litres with neck).
    double volume = 0.0;
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
    {
        const auto& tri = m.triangles[t];
        volume +=
            glm::dot(m.positions[tri[0]], glm::cross(m.positions[tri[1]], m.positions[tri[2]])) /
            6.0;
    }
    EXPECT_GT(volume, 3500.0);
    EXPECT_LT(volume, 7000.0);
}

TEST(DefaultHead, HasItsScalpSidecarAndIsMirrorSymmetricAboutXZero)
{
    const Head& head = default_head();
    EXPECT_EQ(head.scalp_source(), ScalpSource::SidecarTriangles);
    EXPECT_EQ(head.scalp_triangles().size(), 6176u);
    EXPECT_NEAR(head.scalp_area_cm2(), 590.4, 0.5);
    const SymmetryFit fit = fit_symmetry_plane(head);
    EXPECT_NEAR(std::abs(fit.plane.normal.x), 1.0, 1e-12);
    EXPECT_NEAR(fit.plane.point.x, 0.0, 1e-9);
    EXPECT_LT(fit.rms_residual, 1e-9);
}

TEST(DemoStyles, FitTheDefaultHeadAndCoverItsScalp)
{
    for (const char* name : {"smooth_medium", "curly_short"})
    {
        const StyleDocument doc = load_style(kData + "/styles/" + name + ".json");
        EXPECT_NO_THROW(validate_against_head(doc, default_head())) << name;
        EXPECT_GE(doc.wisps.size(), 300u) << name;
        std::set<std::uint32_t> covered;
        for (const Wisp& w : doc.wisps)
        {
            EXPECT_GE(w.control_points.size(), 9u) << name << " wisp " << w.id;
            EXPECT_LE(w.control_points.size(), 17u) << name << " wisp " << w.id;
            for (std::uint32_t t : w.triangles)
                EXPECT_TRUE(covered.insert(t).second)
                    << name << ": triangle " << t << " in two wisps";
        }
        EXPECT_EQ(std::vector<std::uint32_t>(covered.begin(), covered.end()),
                  default_head().scalp_triangles())
            << name << " leaves scalp triangles bald";
    }
}

TEST(DemoStyles, KeepEveryMemberPointOutOfTheHead)
{
    // The demo styles keep hair out of the head (issue 13). Checked here on the first 1% of each
    // wisp's members, so that Debug and sanitizer builds stay quick; the whole style is checked
    // with `hairgen stats`, whose "head" figures docs/performance.md quotes.
    for (const char* name : {"smooth_medium"})
    {
        const StyleDocument doc = load_style(kData + "/styles/" + name + ".json");
        EXPECT_TRUE(doc.collision.enabled) << name;
        GenerationOptions options;
        options.strand_fraction = 0.01;
        HairStrands hair;
        generate_style(doc, default_head(), hair, options);
        const HeadPenetration p = measure_head_penetration(hair, default_head());
        EXPECT_GT(p.points_checked, 30000u) << name;
        EXPECT_EQ(p.points_inside, 0u) << name << ": deepest " << p.deepest_cm << " cm";
    }
}
