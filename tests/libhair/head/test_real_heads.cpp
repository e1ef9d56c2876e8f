// Generation on the three real heads of ../shared/data/heads (cm, 4.7 cm per unit, dm): density
// is per cm^2 whatever the head's units, roots stay on their triangles, mirroring works on scans;
// and with the default head too, a default wisp is the same physical hair on every head and a
// format version 2 style file (lengths in head units) migrates to the same strands.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "hair/analysis/hair_statistics.h"
#include "hair/analysis/statistics_export.h"
#include "hair/base/text.h"
#include "hair/head/head.h"
#include "hair/style/style_editing.h"
#include "hair/style/style_json.h"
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
    // per control point; the parameters are in cm whatever the head's units.
    doc.defaults.new_wisp_length = 10.0;
    doc.defaults.params.max_offset = 0.15;
    doc.defaults.params.offset_growth = 0.05;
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

namespace {

struct AnyHead
{
    const char* name;
    std::string path;
    LengthUnit units;
};

const AnyHead kAllHeads[] = {
    {"default", std::string(HAIR_TEST_DATA_DIR) + "/mannequin_head.obj", {"cm", 1.0}},
    {"ict_facekit",
     std::string(HAIR_TEST_SHARED_HEADS) + "/ict_facekit/ict_head_skin.obj",
     {"cm", 1.0}},
    {"lee_perry_smith",
     std::string(HAIR_TEST_SHARED_HEADS) + "/lee_perry_smith/lee_perry_smith.obj",
     {"unitless", 4.7}},
    {"makehuman",
     std::string(HAIR_TEST_SHARED_HEADS) + "/makehuman/makehuman_head.obj",
     {"dm", 10.0}},
};

class EveryHead : public ::testing::TestWithParam<AnyHead>
{
protected:
    void SetUp() override
    {
        if (!std::filesystem::exists(GetParam().path))
            GTEST_SKIP() << "head " << GetParam().path
                         << " is absent (../shared/data/heads not here)";
        head_ = std::make_unique<Head>(Head::load(GetParam().path, GetParam().units));
    }
    std::unique_ptr<Head> head_;
};

// A compact patch of scalp triangles of at least `cm2` square centimetres: the scalp triangles
// nearest the one at the middle of the scalp list.
std::vector<std::uint32_t> scalp_patch(const Head& head, double cm2)
{
    std::vector<std::uint32_t> scalp = head.scalp_triangles();
    const glm::dvec3 centre = triangle_centroid(head.mesh(), scalp[scalp.size() / 2]);
    std::sort(scalp.begin(), scalp.end(), [&](std::uint32_t a, std::uint32_t b) {
        return glm::length(triangle_centroid(head.mesh(), a) - centre) <
               glm::length(triangle_centroid(head.mesh(), b) - centre);
    });
    const double c2 = head.units().cm_per_unit * head.units().cm_per_unit;
    std::vector<std::uint32_t> patch;
    double area = 0.0;
    for (std::uint32_t t : scalp)
    {
        if (area >= cm2)
            break;
        patch.push_back(t);
        area += head.triangle_areas()[t] * c2;
    }
    return patch;
}

} // namespace

TEST_P(EveryHead, ADefaultWispIsTheSamePhysicalHairOnEveryHead)
{
    const Head& head = *head_;
    StyleDocument doc = edit::new_document(head, "default wisp");
    const std::uint32_t id = edit::create_wisp(doc, head, scalp_patch(head, 4.0));
    const Wisp& wisp = *doc.find_wisp(id);
    const StyleDefaults defaults;
    ASSERT_EQ(wisp.params, defaults.params);

    // The key strand: 3 cm, whatever the head's units.
    const double key_cm = to_cm(build_key_strand(wisp, head).length, head.units());
    EXPECT_NEAR(key_cm, defaults.new_wisp_length, 1e-9 * defaults.new_wisp_length);

    HairStrands hair;
    generate_style(doc, head, hair);
    const WispStatistics st = wisp_statistics(doc, head, hair, id);
    // Density per cm^2: the count rounds the expectation by less than one strand.
    const double area_cm2 = st.density.area_cm2;
    ASSERT_GE(area_cm2, 4.0);
    EXPECT_NEAR(st.density.achieved_density, defaults.params.density, 1.0 / area_cm2);
    ASSERT_GT(st.density.strand_count, 400u);

    // Member lengths, which the statistics report in cm: within 90-100% of 3 cm (float32 points on
    // the head's scale), the mean 0.95 K within 5 standard errors (the truncated Gaussian's sd is
    // under length_sd K).
    EXPECT_DOUBLE_EQ(st.key_length, key_cm);
    EXPECT_GE(st.length.min, 0.90 * key_cm - 1e-4);
    EXPECT_LE(st.length.max, 1.00 * key_cm + 1e-4);
    const double standard_error =
        defaults.params.length_sd * key_cm / std::sqrt(static_cast<double>(st.length.count));
    EXPECT_NEAR(st.length.mean, 0.95 * key_cm, 5.0 * standard_error);
    // The same figure the head-unit lengths give, converted once.
    EXPECT_NEAR(st.length.mean,
                to_cm(length_statistics(hair, wisp_strands(hair.wisps[0])).mean, head.units()),
                1e-12 * key_cm);

    // Offsets: |o0| at control point 1 within the 0.15 cm ball, mean 3/4 of its radius (sd of
    // |o0| is sqrt(3/80) R, so 5 standard errors is well under 0.01 cm here); then growing by
    // exactly 0.05 cm per control point.
    ASSERT_GE(st.offsets.offset.size(), 3u);
    const SampleStatistics& o1 = st.offsets.offset[1];
    const double r = defaults.params.max_offset;
    EXPECT_LE(o1.max, r + 1e-4);
    EXPECT_GT(o1.max, 0.8 * r);
    EXPECT_NEAR(o1.mean, 0.75 * r, 5.0 * std::sqrt(3.0 / 80.0) * r / std::sqrt(o1.count));
    EXPECT_NEAR(st.offset_growth_fit.slope, defaults.params.offset_growth, 1e-4);
}

TEST_P(EveryHead, ADefaultWispsStatisticsFilesReportItsLengthsInCentimetres)
{
    const Head& head = *head_;
    StyleDocument doc = edit::new_document(head, "default wisp");
    edit::create_wisp(doc, head, scalp_patch(head, 4.0));
    const StyleDefaults defaults;
    const double key_cm = defaults.new_wisp_length;
    HairStrands hair;
    generate_style(doc, head, hair);
    const StyleStatistics st = style_statistics(doc, head, hair);

    // JSON: the same physical figures on every head, named in cm, the head's unit beside them.
    const nlohmann::json j = nlohmann::json::parse(statistics_json(st));
    EXPECT_EQ(j["units"]["length"], "cm");
    EXPECT_EQ(j["units"]["head"]["name"], head.units().name);
    EXPECT_EQ(j["units"]["head"]["cm_per_unit"], head.units().cm_per_unit);
    const nlohmann::json& w = j["wisps"][0];
    EXPECT_NEAR(w["key_length_cm"].get<double>(), key_cm, 1e-9 * key_cm);
    const double n = w["length"]["count"].get<double>();
    ASSERT_GT(n, 400.0);
    const double mean_cm = w["length"]["mean_cm"].get<double>();
    EXPECT_NEAR(mean_cm, 0.95 * key_cm, 5.0 * defaults.params.length_sd * key_cm / std::sqrt(n));
    EXPECT_GE(w["length"]["min_cm"].get<double>(), 0.90 * key_cm - 1e-4);
    EXPECT_LE(w["length"]["max_cm"].get<double>(), 1.00 * key_cm + 1e-4);
    EXPECT_NEAR(w["length_histogram"]["lower_cm"].get<double>(), 0.90 * key_cm, 1e-9 * key_cm);
    EXPECT_NEAR(w["offsets"]["growth_fit"]["slope_cm_per_control_point"].get<double>(),
                defaults.params.offset_growth, 1e-4);
    EXPECT_LT(w["root_density"]["max_root_distance_cm"].get<double>(), 1e-4);
    EXPECT_NEAR(j["style"]["length"]["mean_cm"].get<double>(), mean_cm, 1e-12 * key_cm);

    // CSV: the same numbers under the same names.
    const std::string csv = statistics_csv(st);
    const std::string row = "style,,length_mean_cm,," + format_csv_number(mean_cm) + "\n";
    EXPECT_NE(csv.find(row), std::string::npos) << row;
}

TEST_P(EveryHead, AVersion2StyleFileMigratesToTheSameStrands)
{
    const Head& head = *head_;
    StyleDocument doc = edit::new_document(head, "migrated");
    doc.defaults.new_wisp_length = 7.5;
    doc.defaults.params.max_offset = 0.2;
    doc.defaults.params.offset_growth = 0.03;
    doc.defaults.params.shape_variation = 0.02;
    edit::create_wisp(doc, head, scalp_patch(head, 2.0));
    HairStrands expected;
    generate_style(doc, head, expected);

    // The same style as format version 2 wrote it: the lengths in head units. These are the
    // numbers the generator used before the lengths were centimetres, so `expected` is also what
    // version 2 made of this file.
    nlohmann::ordered_json v2 = nlohmann::ordered_json::parse(serialize_style(doc));
    v2["version"] = 2;
    const double c = head.units().cm_per_unit;
    v2["defaults"]["new_wisp_length"] = 7.5 / c;
    for (auto* params : {&v2["defaults"]["params"], &v2["wisps"][0]["params"]})
    {
        (*params)["max_offset"] = 0.2 / c;
        (*params)["offset_growth"] = 0.03 / c;
        (*params)["shape_variation"] = 0.02 / c;
    }
    const StyleDocument migrated = parse_style(v2.dump(), "old.json");
    EXPECT_DOUBLE_EQ(migrated.wisps[0].params.max_offset, 0.2);
    EXPECT_DOUBLE_EQ(migrated.wisps[0].params.offset_growth, 0.03);
    EXPECT_DOUBLE_EQ(migrated.wisps[0].params.shape_variation, 0.02);
    EXPECT_DOUBLE_EQ(migrated.defaults.new_wisp_length, 7.5);
    EXPECT_EQ(migrated.wisps[0].control_points, doc.wisps[0].control_points);

    HairStrands strands;
    generate_style(migrated, head, strands);
    EXPECT_EQ(strands.strand_offsets, expected.strand_offsets);
    EXPECT_EQ(strands.points, expected.points);
    EXPECT_EQ(strands.lengths, expected.lengths);

    // Saved again, it is a version 3 file that reads back as the migrated document.
    const std::string saved = serialize_style(migrated);
    EXPECT_EQ(nlohmann::ordered_json::parse(saved)["version"], 3);
    EXPECT_EQ(parse_style(saved), migrated);
}

INSTANTIATE_TEST_SUITE_P(AllHeads, EveryHead, ::testing::ValuesIn(kAllHeads),
                         [](const auto& param_info) { return std::string(param_info.param.name); });
