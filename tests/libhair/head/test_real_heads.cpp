// Generation on the three real heads of ../shared/data/heads (cm, 4.7 cm per unit, dm): density
// is per cm^2 whatever the head's units, roots stay on their triangles, mirroring works on scans.

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "hair/head/head.h"
#include "hair/style/style_editing.h"
#include "hair/generation/wisp_generator.h"

using namespace hair;

namespace {

struct RealHead
{
    const char* file;
    LengthUnit units;
};

const RealHead kHeads[] = {
    {"ict_facekit/ict_head_skin.obj", {"cm", 1.0}},
    {"lee_perry_smith/lee_perry_smith.obj", {"unitless", 4.7}},
    {"makehuman/makehuman_head.obj", {"dm", 10.0}},
};

class RealHeadGeneration : public ::testing::TestWithParam<RealHead>
{
protected:
    void SetUp() override
    {
        path_ = std::filesystem::path(HAIR_TEST_SHARED_HEADS) / GetParam().file;
        if (!std::filesystem::exists(path_))
            GTEST_SKIP() << "real head " << path_ << " is absent (../shared/data/heads not here)";
    }
    std::filesystem::path path_;
};

// Wisps of `chunk` consecutive scalp triangles covering the whole scalp.
StyleDocument cover_scalp(const Head& head, std::size_t chunk, double density)
{
    StyleDocument doc = edit::new_document(head, "cover");
    doc.defaults.params.density = density;
    // The same physical style on every head: 10 cm key strands, offsets of 1.5 mm and 0.5 mm
    // per control point, whatever the head's units.
    const double cm = head.units().cm_per_unit;
    doc.defaults.new_wisp_length = 10.0 / cm;
    doc.defaults.params.max_offset = 0.15 / cm;
    doc.defaults.params.offset_growth = 0.05 / cm;
    const auto& scalp = head.scalp_triangles();
    for (std::size_t first = 0; first < scalp.size(); first += chunk)
        edit::create_wisp(
            doc, head,
            {scalp.begin() + static_cast<std::ptrdiff_t>(first),
             scalp.begin() + static_cast<std::ptrdiff_t>(std::min(first + chunk, scalp.size()))});
    return doc;
}

} // namespace

TEST_P(RealHeadGeneration, DensityIsPerSquareCentimetreWhateverTheUnits)
{
    const Head head = Head::load(path_.string(), GetParam().units);
    const StyleDocument doc = cover_scalp(head, 40, 30.0);
    HairStrands hair;
    generate_style(doc, head, hair);
    const double expected = 30.0 * head.scalp_area_cm2();
    // Each wisp rounds its count down or up by less than one strand.
    EXPECT_GE(static_cast<double>(hair.strand_count()),
              expected - static_cast<double>(doc.wisps.size()));
    EXPECT_LE(static_cast<double>(hair.strand_count()),
              expected + static_cast<double>(doc.wisps.size()));
    // Key strands of 10 cm, whatever the units: members are 9-10 cm long.
    for (std::size_t s = 0; s < hair.strand_count(); s += 97)
    {
        const double cm = hair.lengths[s] * head.units().cm_per_unit;
        ASSERT_GE(cm, 9.0 - 1e-4);
        ASSERT_LE(cm, 10.0 + 1e-4);
    }
}

TEST_P(RealHeadGeneration, RootsLieOnTheirWispsTriangles)
{
    const Head head = Head::load(path_.string(), GetParam().units);
    const StyleDocument doc = cover_scalp(head, 25, 20.0);
    HairStrands hair;
    generate_style(doc, head, hair);
    const double tolerance = 1e-4 / head.units().cm_per_unit; // 1 micrometre (float32 output)
    for (std::size_t w = 0; w < hair.wisps.size(); ++w)
    {
        const auto& range = hair.wisps[w];
        for (std::uint32_t s = range.first_strand; s < range.first_strand + range.strand_count;
             s += 7)
        {
            const float* p = hair.strand_points(s);
            const glm::dvec3 root(p[0], p[1], p[2]);
            const SurfacePoint q = head.closest_scalp_point(root);
            ASSERT_LT(glm::length(q.position - root), tolerance) << "strand " << s;
            const auto& tris = doc.wisps[w].triangles;
            ASSERT_NE(std::find(tris.begin(), tris.end(), q.triangle), tris.end())
                << "strand " << s << " of wisp " << range.wisp_id << " rooted off its triangles";
        }
    }
}

TEST_P(RealHeadGeneration, MirroredWispLandsOnTheOtherSide)
{
    const Head head = Head::load(path_.string(), GetParam().units);
    StyleDocument doc = edit::new_document(head, "mirror");
    // A wisp on the left side of the scalp (x well below the plane).
    std::vector<std::uint32_t> left;
    const Plane& plane = doc.head.symmetry_plane;
    const double extent = std::sqrt(head.scalp_area()) * 0.15;
    for (std::uint32_t t : head.scalp_triangles())
        if (glm::dot(triangle_centroid(head.mesh(), t) - plane.point, plane.normal) < -extent &&
            left.size() < 12)
            left.push_back(t);
    ASSERT_FALSE(left.empty());
    const std::uint32_t src = edit::create_wisp(doc, head, left);
    const std::uint32_t dst = edit::mirror_wisp(doc, head, src);
    const Wisp& m = *doc.find_wisp(dst);
    for (std::uint32_t t : m.triangles)
        EXPECT_GT(glm::dot(triangle_centroid(head.mesh(), t) - plane.point, plane.normal), 0.0);
    HairStrands hair;
    generate_style(doc, head, hair);
    EXPECT_GT(hair.wisps[1].strand_count, 0u);
}

INSTANTIATE_TEST_SUITE_P(SharedHeads, RealHeadGeneration, ::testing::ValuesIn(kHeads),
                         [](const auto& param_info) {
                             std::string name = param_info.param.file;
                             return name.substr(0, name.find('/'));
                         });
