#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <csignal>

#include <sys/resource.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "hair/base/errors.h"
#include "hair/io/hair_export.h"
#include "hair/base/units.h"
#include "libhair/format_readers.h"

namespace fs = std::filesystem;
using hair::HairStrands;

namespace {

struct WispSpec
{
    std::uint32_t id;
    std::vector<std::uint32_t> strand_sizes;
    std::array<float, 3> colour;
    double area_cm2;
};

// Coordinates that stress shortest round-trip text: thirds, negatives, tiny and large values.
float coordinate(std::size_t i)
{
    static const float samples[] = {1.0f / 3.0f, -2.5f,   1e-7f, 12345.678f,       0.1f,
                                    -0.0f,       3.4e30f, 7.0f,  -1.17549435e-37f, 0.3f};
    return samples[i % std::size(samples)] * static_cast<float>(1 + i / std::size(samples));
}

HairStrands make_strands(const std::vector<WispSpec>& specs)
{
    HairStrands strands;
    strands.strand_offsets.push_back(0);
    std::size_t point = 0;
    for (const WispSpec& spec : specs)
    {
        HairStrands::WispRange range;
        range.wisp_id = spec.id;
        range.first_strand = static_cast<std::uint32_t>(strands.strand_count());
        range.strand_count = static_cast<std::uint32_t>(spec.strand_sizes.size());
        range.area_cm2 = spec.area_cm2;
        range.area = spec.area_cm2;
        range.key_length = 10.0 + spec.id;
        range.colour = spec.colour;
        for (std::uint32_t n : spec.strand_sizes)
        {
            for (std::uint32_t k = 0; k < 3 * n; ++k)
                strands.points.push_back(coordinate(point++));
            strands.strand_offsets.push_back(static_cast<std::uint32_t>(strands.points.size() / 3));
            strands.lengths.push_back(0.75f * static_cast<float>(strands.lengths.size() + 1) +
                                      0.1f);
        }
        strands.wisps.push_back(range);
    }
    return strands;
}

// Several wisps in document order, strands of different sizes, one empty wisp.
HairStrands sample_strands()
{
    return make_strands({{7, {3, 5}, {0.1f, 0.2f, 0.3f}, 2.5},
                         {2, {4, 4, 2, 4}, {0.9f, 0.5f, 0.25f}, 0.75},
                         {11, {}, {1.0f, 0.0f, 0.0f}, 0.0},
                         {5, {6}, {0.0f, 0.0f, 1.0f}, 0.0}});
}

void expect_bitwise_equal(const std::vector<float>& actual, const float* expected, std::size_t n)
{
    ASSERT_EQ(actual.size(), n);
    for (std::size_t i = 0; i < n; ++i)
        ASSERT_EQ(std::bit_cast<std::uint32_t>(actual[i]),
                  std::bit_cast<std::uint32_t>(expected[i]))
            << "float " << i << ": " << actual[i] << " vs " << expected[i];
}

std::vector<std::uint32_t> strand_sizes(const HairStrands& strands)
{
    std::vector<std::uint32_t> sizes;
    for (std::size_t s = 0; s < strands.strand_count(); ++s)
        sizes.push_back(strands.strand_size(s));
    return sizes;
}

std::string read_text(const fs::path& path)
{
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

class HairExport : public ::testing::Test
{
protected:
    void SetUp() override
    {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               (std::string("hair_export_") + info->name() + "_" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string path(const std::string& name) const { return (dir_ / name).string(); }

    fs::path dir_;
};

template <typename F>
void expect_throw_mentioning(F f, const std::string& needle)
{
    try
    {
        f();
        ADD_FAILURE() << "no exception, expected one mentioning '" << needle << "'";
    }
    catch (const hair::HairError& e)
    {
        EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
}

} // namespace

// --- HAIR ---------------------------------------------------------------------------------------

TEST_F(HairExport, HairFileRoundTripsHeaderAndArrays)
{
    const HairStrands strands = sample_strands();
    hair::write_hair_file(strands, path("a.hair"));
    const hair::test::HairFileData data = hair::test::read_hair_file(path("a.hair"));

    EXPECT_EQ(data.strand_count, strands.strand_count());
    EXPECT_EQ(data.point_count, strands.point_count());
    EXPECT_EQ(data.flags, 0b10011u);
    EXPECT_EQ(data.default_segments, 3u); // sizes 3 5 4 4 2 4 6: 3 segments is the most common
    EXPECT_EQ(data.default_thickness, 0.005f);
    EXPECT_EQ(data.default_transparency, 0.0f);
    EXPECT_EQ(data.default_colour, strands.wisps.front().colour);
    EXPECT_EQ(data.info, "Hair Studio");
    EXPECT_EQ(data.strand_sizes, strand_sizes(strands));
    expect_bitwise_equal(data.points, strands.points.data(), strands.points.size());
    EXPECT_TRUE(data.thickness.empty());
    EXPECT_TRUE(data.transparency.empty());

    std::vector<float> colours;
    for (const HairStrands::WispRange& w : strands.wisps)
        for (std::uint32_t s = w.first_strand; s < w.first_strand + w.strand_count; ++s)
            for (std::uint32_t p = 0; p < strands.strand_size(s); ++p)
                colours.insert(colours.end(), w.colour.begin(), w.colour.end());
    expect_bitwise_equal(data.colours, colours.data(), colours.size());
}

TEST_F(HairExport, HairFileHeaderIsLittleEndian)
{
    const HairStrands strands = sample_strands();
    hair::write_hair_file(strands, path("a.hair"));
    const std::string bytes = read_text(path("a.hair"));
    ASSERT_GE(bytes.size(), 128u);
    EXPECT_EQ(bytes.substr(0, 4), "HAIR");
    const std::uint32_t strand_count = static_cast<std::uint32_t>(strands.strand_count());
    for (int i = 0; i < 4; ++i)
        EXPECT_EQ(static_cast<unsigned char>(bytes[4 + i]), (strand_count >> (8 * i)) & 0xffu);
    // First segments entry (strand 0 has 3 points): 02 00.
    EXPECT_EQ(static_cast<unsigned char>(bytes[128]), 2);
    EXPECT_EQ(static_cast<unsigned char>(bytes[129]), 0);
}

TEST_F(HairExport, HairFileInfoIsTruncatedTo87Characters)
{
    const std::string info(100, 'x');
    hair::write_hair_file(sample_strands(), path("a.hair"), info);
    EXPECT_EQ(hair::test::read_hair_file(path("a.hair")).info, std::string(87, 'x'));
}

TEST_F(HairExport, HairFileAcceptsSinglePointStrand)
{
    // One point is zero segments, which HAIR can represent (OBJ and USD polylines cannot).
    const HairStrands strands = make_strands({{1, {1, 3}, {0.5f, 0.5f, 0.5f}, 1.0}});
    hair::write_hair_file(strands, path("a.hair"));
    const auto data = hair::test::read_hair_file(path("a.hair"));
    EXPECT_EQ(data.segments, (std::vector<std::uint16_t>{0, 2}));
    expect_bitwise_equal(data.points, strands.points.data(), strands.points.size());
}

TEST_F(HairExport, HairFileRejectsEmptyStrand)
{
    const HairStrands strands = make_strands({{1, {3, 0, 2}, {0.5f, 0.5f, 0.5f}, 1.0}});
    expect_throw_mentioning([&] { hair::write_hair_file(strands, path("a.hair")); }, "strand 1 ");
    EXPECT_THROW(hair::write_hair_file(strands, path("a.hair")), hair::InvalidInputException);
    EXPECT_FALSE(fs::exists(path("a.hair")));
}

TEST_F(HairExport, HairFileSegmentLimitIs65535)
{
    const HairStrands at_limit = make_strands({{1, {2, 65536}, {0.5f, 0.5f, 0.5f}, 1.0}});
    hair::write_hair_file(at_limit, path("a.hair"));
    EXPECT_EQ(hair::test::read_hair_file(path("a.hair")).segments.back(), 65535);

    const HairStrands over = make_strands({{1, {2, 65537}, {0.5f, 0.5f, 0.5f}, 1.0}});
    EXPECT_THROW(hair::write_hair_file(over, path("b.hair")), hair::InvalidInputException);
    expect_throw_mentioning([&] { hair::write_hair_file(over, path("b.hair")); }, "strand 1 ");
}

// --- OBJ ----------------------------------------------------------------------------------------

TEST_F(HairExport, ObjSegmentsLayoutWritesEveryStrandAsTwoVertexElementsInARow)
{
    // The default: what Blender 3.4 and MeshLab read whole (one edge per `l 1 2`).
    const HairStrands strands = sample_strands();
    hair::write_obj_polylines(strands, path("a.obj"));
    const hair::test::ObjPolylines obj = hair::test::read_obj_polylines(path("a.obj"));

    ASSERT_FALSE(obj.comments.empty());
    EXPECT_NE(obj.comments[1].find("one 'l' per segment"), std::string::npos) << obj.comments[1];
    expect_bitwise_equal(obj.points, strands.points.data(), strands.points.size());
    const std::size_t segments = strands.point_count() - strands.strand_count(); // 28 - 7
    EXPECT_EQ(obj.element_sizes, std::vector<std::uint32_t>(segments, 2));
    // Each strand's segments in order: (p, p+1) for every point p but the strand's last.
    std::vector<std::uint32_t> expected;
    for (std::size_t s = 0; s < strands.strand_count(); ++s)
        for (std::uint32_t p = strands.strand_offsets[s]; p + 1 < strands.strand_offsets[s + 1];
             ++p)
            expected.insert(expected.end(), {p, p + 1});
    EXPECT_EQ(obj.indices, expected);
    ASSERT_EQ(obj.objects.size(), strands.wisps.size());
    std::uint32_t first_element = 0;
    for (std::size_t w = 0; w < strands.wisps.size(); ++w)
    {
        const HairStrands::WispRange& range = strands.wisps[w];
        const std::uint32_t wisp_segments =
            strands.strand_offsets[range.first_strand + range.strand_count] -
            strands.strand_offsets[range.first_strand] - range.strand_count;
        EXPECT_EQ(obj.objects[w].name, "wisp_" + std::to_string(range.wisp_id));
        EXPECT_EQ(obj.objects[w].first_element, first_element);
        EXPECT_EQ(obj.objects[w].element_count, wisp_segments);
        first_element += wisp_segments;
    }
}

TEST_F(HairExport, ObjPolylinesLayoutWritesOneElementPerStrand)
{
    const HairStrands strands = sample_strands();
    hair::write_obj_polylines(strands, path("a.obj"), nullptr, hair::ObjLines::Polylines);
    const hair::test::ObjPolylines obj = hair::test::read_obj_polylines(path("a.obj"));

    ASSERT_FALSE(obj.comments.empty());
    EXPECT_NE(obj.comments[1].find("one 'l' per strand"), std::string::npos) << obj.comments[1];
    expect_bitwise_equal(obj.points, strands.points.data(), strands.points.size());
    EXPECT_EQ(obj.element_sizes, strand_sizes(strands));
    // Strands reference their own points in buffer order.
    ASSERT_EQ(obj.indices.size(), strands.point_count());
    for (std::size_t i = 0; i < obj.indices.size(); ++i)
        ASSERT_EQ(obj.indices[i], i);
    ASSERT_EQ(obj.objects.size(), strands.wisps.size());
    for (std::size_t w = 0; w < strands.wisps.size(); ++w)
    {
        EXPECT_EQ(obj.objects[w].name, "wisp_" + std::to_string(strands.wisps[w].wisp_id));
        EXPECT_EQ(obj.objects[w].first_element, strands.wisps[w].first_strand);
        EXPECT_EQ(obj.objects[w].element_count, strands.wisps[w].strand_count);
    }
}

TEST_F(HairExport, ObjLayoutsHaveTheSameVerticesAndObjects)
{
    // Only the `l` lines and the comment saying which layout differ.
    const HairStrands strands = sample_strands();
    hair::write_obj_polylines(strands, path("s.obj"), nullptr, hair::ObjLines::Segments);
    hair::write_obj_polylines(strands, path("p.obj"), nullptr, hair::ObjLines::Polylines);
    const auto other_lines = [](const std::string& text) {
        std::istringstream in(text);
        std::string line, kept;
        while (std::getline(in, line))
            if (line.rfind("l ", 0) != 0 && line.rfind("# one object", 0) != 0)
                kept += line + "\n";
        return kept;
    };
    const std::string segments = read_text(path("s.obj"));
    EXPECT_EQ(other_lines(segments), other_lines(read_text(path("p.obj"))));
    EXPECT_NE(other_lines(segments).find("\no wisp_5\nv "), std::string::npos);
}

TEST(HairExportOptions, NamesParseBackAndOthersAreRefusedWithTheChoices)
{
    for (const hair::ObjLines lines : {hair::ObjLines::Segments, hair::ObjLines::Polylines})
        EXPECT_EQ(hair::parse_obj_lines(hair::to_string(lines), "x"), lines);
    for (const hair::UsdWispGroups groups :
         {hair::UsdWispGroups::Prims, hair::UsdWispGroups::Primvar})
        EXPECT_EQ(hair::parse_usd_wisp_groups(hair::to_string(groups), "x"), groups);
    EXPECT_STREQ(hair::to_string(hair::ObjLines::Segments), "segments");
    EXPECT_STREQ(hair::to_string(hair::UsdWispGroups::Primvar), "primvar");
    expect_throw_mentioning([] { hair::parse_obj_lines("Segments", "--obj-lines"); },
                            "--obj-lines: 'Segments' is not an OBJ line layout (segments or "
                            "polylines)");
    expect_throw_mentioning([] { hair::parse_usd_wisp_groups("prim", "--usd-wisp-groups"); },
                            "(prims or primvar)");
    EXPECT_THROW(hair::parse_obj_lines("", "x"), hair::InvalidInputException);
    const hair::HairExportOptions defaults;
    EXPECT_EQ(defaults.obj_lines, hair::ObjLines::Segments);
    EXPECT_EQ(defaults.usd_wisp_groups, hair::UsdWispGroups::Prims);
}

TEST_F(HairExport, ObjAndUsdaRejectSinglePointStrand)
{
    const HairStrands strands = make_strands({{1, {3, 1}, {0.5f, 0.5f, 0.5f}, 1.0}});
    expect_throw_mentioning([&] { hair::write_obj_polylines(strands, path("a.obj")); },
                            "strand 1 ");
    expect_throw_mentioning(
        [&] { hair::write_usda_curves(strands, hair::make_length_unit("cm"), path("a.usda")); },
        "strand 1 ");
    EXPECT_THROW(hair::write_obj_polylines(strands, path("a.obj")), hair::InvalidInputException);
}

// --- USDA ---------------------------------------------------------------------------------------

TEST_F(HairExport, UsdaCurvesRoundTripPerWisp)
{
    const HairStrands strands = sample_strands();
    const hair::LengthUnit cm = hair::make_length_unit("cm");
    hair::write_usda_curves(strands, cm, path("a.usda"));
    const hair::test::UsdaCurvesFile file = hair::test::read_usda_curves(path("a.usda"));

    EXPECT_EQ(file.default_prim, "Hair");
    EXPECT_EQ(file.up_axis, "Y");
    ASSERT_TRUE(file.meters_per_unit);
    EXPECT_EQ(*file.meters_per_unit, 0.01);
    EXPECT_EQ(file.root_prims, std::vector<std::string>{"Hair"});

    // The empty wisp 11 has no prim; the others keep document order.
    ASSERT_EQ(file.curves.size(), 3u);
    const std::size_t wisp_of_curve[] = {0, 1, 3};
    for (std::size_t c = 0; c < file.curves.size(); ++c)
    {
        const HairStrands::WispRange& w = strands.wisps[wisp_of_curve[c]];
        const hair::test::UsdaCurves& curves = file.curves[c];
        SCOPED_TRACE(curves.path);
        EXPECT_EQ(curves.path, "/Hair/wisp_" + std::to_string(w.wisp_id));
        EXPECT_EQ(curves.type, "linear");
        std::vector<std::uint32_t> counts;
        for (std::uint32_t s = w.first_strand; s < w.first_strand + w.strand_count; ++s)
            counts.push_back(strands.strand_size(s));
        EXPECT_EQ(curves.curve_vertex_counts, counts);
        const std::uint32_t first = strands.strand_offsets[w.first_strand];
        const std::uint32_t end = strands.strand_offsets[w.first_strand + w.strand_count];
        expect_bitwise_equal(curves.points, strands.points.data() + 3 * first, 3 * (end - first));
        ASSERT_EQ(curves.widths.size(), 1u);
        EXPECT_EQ(curves.widths_interpolation, "constant");
        EXPECT_EQ(curves.widths[0], 0.005f);
        expect_bitwise_equal(curves.display_color, w.colour.data(), 3);
        EXPECT_EQ(curves.display_color_interpolation, "constant");
        ASSERT_EQ(curves.extent.size(), 6u);
        for (std::size_t i = 0; i < curves.points.size(); ++i)
        {
            EXPECT_LE(curves.extent[i % 3], curves.points[i]);
            EXPECT_GE(curves.extent[3 + i % 3], curves.points[i]);
        }
    }
}

TEST_F(HairExport, UsdaPrimvarLayoutIsOnePrimWithEachCurvesWispAndColour)
{
    HairStrands strands = sample_strands();
    const hair::LengthUnit mm = hair::make_length_unit("mm");
    hair::write_usda_curves(strands, mm, path("a.usda"), nullptr, hair::UsdWispGroups::Primvar);
    const hair::test::UsdaCurvesFile file = hair::test::read_usda_curves(path("a.usda"));

    EXPECT_EQ(file.default_prim, "Hair");
    ASSERT_TRUE(file.meters_per_unit);
    EXPECT_EQ(*file.meters_per_unit, 0.001);
    ASSERT_EQ(file.curves.size(), 1u);
    const hair::test::UsdaCurves& c = file.curves[0];
    EXPECT_EQ(c.path, "/Hair/strands");
    EXPECT_EQ(c.type, "linear");
    EXPECT_EQ(c.curve_vertex_counts, strand_sizes(strands));
    expect_bitwise_equal(c.points, strands.points.data(), strands.points.size());
    // Wisps 7 (2 strands), 2 (4), the empty 11 (none) and 5 (1), curve by curve.
    EXPECT_EQ(c.groom_group_id, (std::vector<long long>{7, 7, 2, 2, 2, 2, 5}));
    EXPECT_EQ(c.groom_group_id_interpolation, "uniform");
    EXPECT_EQ(c.display_color_interpolation, "uniform");
    ASSERT_EQ(c.display_color.size(), 3 * strands.strand_count());
    const std::size_t wisp_of_curve[] = {0, 0, 1, 1, 1, 1, 3};
    for (std::size_t i = 0; i < strands.strand_count(); ++i)
        expect_bitwise_equal(
            std::vector<float>(c.display_color.begin() + 3 * std::ptrdiff_t(i),
                               c.display_color.begin() + 3 * std::ptrdiff_t(i + 1)),
            strands.wisps[wisp_of_curve[i]].colour.data(), 3);
    // A width is a diameter: 50 um, 0.05 mm; the extent adds half of it on each side.
    ASSERT_EQ(c.widths.size(), 1u);
    EXPECT_EQ(c.widths[0], 0.05f);
    EXPECT_EQ(c.widths_interpolation, "constant");
    ASSERT_EQ(c.extent.size(), 6u);
    for (int k = 0; k < 3; ++k)
    {
        float lo = std::numeric_limits<float>::max(), hi = -lo;
        for (std::size_t p = 0; p < strands.point_count(); ++p)
        {
            lo = std::min(lo, strands.points[3 * p + k]);
            hi = std::max(hi, strands.points[3 * p + k]);
        }
        EXPECT_EQ(c.extent[k], lo - 0.5f * 0.05f);
        EXPECT_EQ(c.extent[3 + k], hi + 0.5f * 0.05f);
    }
    EXPECT_EQ(c.attributes, (std::vector<std::string>{"type", "curveVertexCounts", "points",
                                                      "widths", "primvars:groom_group_id",
                                                      "primvars:displayColor", "extent"}));

    // Wisp ids tell the curves' wisps apart: a repeated id is refused as in the prims layout.
    strands.wisps[3].wisp_id = 7;
    expect_throw_mentioning(
        [&] {
            hair::write_usda_curves(strands, mm, path("b.usda"), nullptr,
                                    hair::UsdWispGroups::Primvar);
        },
        "groom_group_id must tell wisps apart");
    EXPECT_FALSE(fs::exists(path("b.usda")));
}

TEST_F(HairExport, UsdaPrimvarLayoutOfNoStrandsHasNoPrim)
{
    const HairStrands strands = make_strands({{4, {}, {0.5f, 0.5f, 0.5f}, 1.0}});
    hair::write_usda_curves(strands, hair::make_length_unit("cm"), path("a.usda"), nullptr,
                            hair::UsdWispGroups::Primvar);
    const hair::test::UsdaCurvesFile file = hair::test::read_usda_curves(path("a.usda"));
    EXPECT_EQ(file.root_prims, std::vector<std::string>{"Hair"});
    EXPECT_TRUE(file.curves.empty());
}

TEST_F(HairExport, UsdaMetersPerUnitFollowsHeadUnits)
{
    const HairStrands strands = sample_strands();
    hair::write_usda_curves(strands, hair::make_length_unit("mm"), path("mm.usda"));
    const auto mm = hair::test::read_usda_curves(path("mm.usda"));
    ASSERT_TRUE(mm.meters_per_unit);
    EXPECT_EQ(*mm.meters_per_unit, 0.001);
    // Widths are a physical 50 um whatever the unit: 0.05 mm.
    ASSERT_FALSE(mm.curves.empty());
    EXPECT_FLOAT_EQ(mm.curves[0].widths.at(0), 0.05f);

    hair::write_usda_curves(strands, hair::make_length_unit("m"), path("m.usda"));
    EXPECT_EQ(*hair::test::read_usda_curves(path("m.usda")).meters_per_unit, 1.0);
}

// --- dispatch and errors ------------------------------------------------------------------------

TEST_F(HairExport, WriteHairPicksFormatFromExtensionIgnoringCase)
{
    EXPECT_EQ(hair::hair_format_from_path("a/b.HAIR"), hair::HairFormat::Hair);
    EXPECT_EQ(hair::hair_format_from_path("b.Obj"), hair::HairFormat::Obj);
    EXPECT_EQ(hair::hair_format_from_path("b.usda"), hair::HairFormat::Usda);

    const HairStrands strands = sample_strands();
    const hair::LengthUnit cm = hair::make_length_unit("cm");
    hair::write_hair(strands, cm, path("x.HAIR"));
    hair::write_hair(strands, cm, path("x.OBJ"));
    hair::write_hair(strands, cm, path("x.UsdA"));
    EXPECT_EQ(hair::test::read_hair_file(path("x.HAIR")).strand_count, strands.strand_count());
    EXPECT_EQ(hair::test::read_obj_polylines(path("x.OBJ")).element_sizes.size(),
              strands.point_count() - strands.strand_count());
    EXPECT_EQ(hair::test::read_usda_curves(path("x.UsdA")).curves.size(), 3u);

    // The options reach the writer of the format, and only it.
    const hair::HairExportOptions other{hair::ObjLines::Polylines, hair::UsdWispGroups::Primvar};
    hair::write_hair(strands, cm, path("y.hair"), nullptr, other);
    hair::write_hair(strands, cm, path("y.obj"), nullptr, other);
    hair::write_hair(strands, cm, path("y.usda"), nullptr, other);
    EXPECT_EQ(read_text(path("y.hair")), read_text(path("x.HAIR")));
    EXPECT_EQ(hair::test::read_obj_polylines(path("y.obj")).element_sizes.size(),
              strands.strand_count());
    ASSERT_EQ(hair::test::read_usda_curves(path("y.usda")).curves.size(), 1u);
    EXPECT_EQ(hair::test::read_usda_curves(path("y.usda")).curves[0].path, "/Hair/strands");
}

TEST_F(HairExport, UnknownExtensionIsRejectedNamingPathAndAllowedOnes)
{
    const HairStrands strands = sample_strands();
    const hair::LengthUnit cm = hair::make_length_unit("cm");
    for (const std::string name : {"x.ply", "x", "x.usd"})
    {
        EXPECT_THROW(hair::write_hair(strands, cm, path(name)), hair::InvalidInputException);
        expect_throw_mentioning([&] { hair::write_hair(strands, cm, path(name)); }, path(name));
        expect_throw_mentioning([&] { hair::write_hair(strands, cm, path(name)); }, ".usda");
    }
    EXPECT_THROW(hair::write_summary(strands, hair::LengthUnit{}, path("s.txt")),
                 hair::InvalidInputException);
    expect_throw_mentioning(
        [&] { hair::write_summary(strands, hair::LengthUnit{}, path("s.txt")); }, ".csv");
}

TEST_F(HairExport, UnwritablePathThrowsIOExceptionNamingIt)
{
    const HairStrands strands = sample_strands();
    const hair::LengthUnit cm = hair::make_length_unit("cm");
    for (const std::string name : {"a.hair", "a.obj", "a.usda"})
    {
        const std::string target = path("missing_dir/" + name);
        EXPECT_THROW(hair::write_hair(strands, cm, target), hair::IOException);
        expect_throw_mentioning([&] { hair::write_hair(strands, cm, target); }, target);
    }
    for (const std::string name : {"s.json", "s.csv"})
    {
        const std::string target = path("missing_dir/" + name);
        EXPECT_THROW(hair::write_summary(strands, cm, target), hair::IOException);
        expect_throw_mentioning([&] { hair::write_summary(strands, cm, target); }, target);
    }
}

TEST_F(HairExport, AnExportThatFailsHalfwayKeepsThePreviousFileAndLeavesNoPartialOne)
{
    // Exports are written atomically: a file size limit makes the write fail as a full disk does
    // (EFBIG instead of ENOSPC), in this process only. Before, a failed export removed the
    // target, losing the previous export.
    const HairStrands strands = sample_strands();
    const hair::LengthUnit cm = hair::make_length_unit("cm");
    for (const std::string name : {"a.hair", "a.obj", "a.usda", "s.csv"})
    {
        const std::string target = path(name);
        if (name == "s.csv")
            hair::write_summary(strands, cm, target);
        else
            hair::write_hair(strands, cm, target);
        const std::string before = read_text(target);
        ASSERT_GT(before.size(), 64u) << name;

        rlimit saved{};
        ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
        auto* previous = std::signal(SIGXFSZ, SIG_IGN);
        rlimit small = saved;
        small.rlim_cur = 32;
        ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
        std::string message;
        try
        {
            if (name == "s.csv")
                hair::write_summary(strands, cm, target);
            else
                hair::write_hair(strands, cm, target);
        }
        catch (const hair::IOException& e)
        {
            message = e.what();
        }
        ::setrlimit(RLIMIT_FSIZE, &saved);
        std::signal(SIGXFSZ, previous);
        EXPECT_NE(message.find(target + ": cannot write: File too large"), std::string::npos)
            << name << ": " << message;
        EXPECT_EQ(read_text(target), before) << name;
        for (const auto& entry : fs::directory_iterator(dir_))
            EXPECT_EQ(entry.path().string().find(".saving"), std::string::npos)
                << name << ": " << entry.path();
    }
}

TEST_F(HairExport, InconsistentWispRangesAreRejected)
{
    HairStrands strands = sample_strands();
    strands.wisps[1].first_strand += 1; // a gap after wisp 0
    EXPECT_THROW(hair::write_obj_polylines(strands, path("a.obj")), hair::InvalidInputException);
    expect_throw_mentioning([&] { hair::write_hair_file(strands, path("a.hair")); }, "wisps[1]");
}

// --- summary ------------------------------------------------------------------------------------

namespace {

struct ExpectedWisp
{
    double mean, sd, min, max, density;
};

// Independent of summarize(): a one-pass population sd (compared with a tolerance).
ExpectedWisp expected_stats(const HairStrands& strands, const HairStrands::WispRange& w)
{
    ExpectedWisp e{0, 0, 0, 0, 0};
    if (w.area_cm2 > 0)
        e.density = w.strand_count / w.area_cm2;
    if (w.strand_count == 0)
        return e;
    double sum = 0, sum2 = 0;
    e.min = e.max = strands.lengths[w.first_strand];
    for (std::uint32_t s = w.first_strand; s < w.first_strand + w.strand_count; ++s)
    {
        const double l = strands.lengths[s];
        sum += l;
        sum2 += l * l;
        e.min = std::min(e.min, l);
        e.max = std::max(e.max, l);
    }
    e.mean = sum / w.strand_count;
    e.sd = std::sqrt(std::max(0.0, sum2 / w.strand_count - e.mean * e.mean));
    return e;
}

double parse_double(const std::string& text)
{
    double v = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
    EXPECT_TRUE(r.ec == std::errc() && r.ptr == text.data() + text.size()) << text;
    return v;
}

} // namespace

TEST_F(HairExport, SummaryComputesPerWispStatistics)
{
    const HairStrands strands = sample_strands();
    const std::vector<hair::WispSummary> summary = hair::summarize(strands);
    ASSERT_EQ(summary.size(), strands.wisps.size());
    for (std::size_t i = 0; i < summary.size(); ++i)
    {
        const HairStrands::WispRange& w = strands.wisps[i];
        const ExpectedWisp e = expected_stats(strands, w);
        SCOPED_TRACE(w.wisp_id);
        EXPECT_EQ(summary[i].wisp_id, w.wisp_id);
        EXPECT_EQ(summary[i].first_strand, w.first_strand);
        EXPECT_EQ(summary[i].strand_count, w.strand_count);
        EXPECT_EQ(summary[i].area_cm2, w.area_cm2);
        EXPECT_EQ(summary[i].key_length, w.key_length);
        EXPECT_DOUBLE_EQ(summary[i].achieved_density, e.density);
        EXPECT_DOUBLE_EQ(summary[i].length_mean, e.mean);
        EXPECT_NEAR(summary[i].length_sd, e.sd, 1e-9);
        EXPECT_EQ(summary[i].length_min, e.min);
        EXPECT_EQ(summary[i].length_max, e.max);
    }
    // Spot values: wisp 2 has 4 strands on 0.75 cm2; the empty wisp and area 0 give zeros.
    EXPECT_DOUBLE_EQ(summary[1].achieved_density, 4.0 / 0.75);
    EXPECT_EQ(summary[2].length_mean, 0.0);
    EXPECT_EQ(summary[3].achieved_density, 0.0);
    EXPECT_EQ(summary[3].length_sd, 0.0); // a single strand
    EXPECT_GT(summary[1].length_sd, 0.0);
}

TEST_F(HairExport, SummaryRejectsMissingLengths)
{
    HairStrands strands = sample_strands();
    strands.lengths.pop_back();
    EXPECT_THROW(hair::summarize(strands), hair::InvalidInputException);
}

TEST_F(HairExport, SummaryJsonMatchesSummarize)
{
    const HairStrands strands = sample_strands();
    hair::write_summary(strands, hair::make_length_unit("cm"), path("s.JSON"));
    const nlohmann::json doc = nlohmann::json::parse(read_text(path("s.JSON")));
    EXPECT_EQ(doc.at("format"), "hair-studio-summary");
    EXPECT_EQ(doc.at("version"), 2);
    EXPECT_EQ(doc.at("strands"), strands.strand_count());
    EXPECT_EQ(doc.at("points"), strands.point_count());
    EXPECT_EQ(doc.at("units").at("length"), "cm");
    const std::vector<hair::WispSummary> summary = hair::summarize(strands);
    ASSERT_EQ(doc.at("wisps").size(), summary.size());
    for (std::size_t i = 0; i < summary.size(); ++i)
    {
        const nlohmann::json& w = doc.at("wisps")[i];
        const hair::WispSummary& s = summary[i];
        EXPECT_EQ(w.at("id"), s.wisp_id);
        EXPECT_EQ(w.at("first_strand"), s.first_strand);
        EXPECT_EQ(w.at("strand_count"), s.strand_count);
        EXPECT_EQ(w.at("area_cm2").get<double>(), s.area_cm2);
        EXPECT_EQ(w.at("achieved_density").get<double>(), s.achieved_density);
        EXPECT_EQ(w.at("key_length_cm").get<double>(), s.key_length);
        EXPECT_EQ(w.at("length_mean_cm").get<double>(), s.length_mean);
        EXPECT_EQ(w.at("length_sd_cm").get<double>(), s.length_sd);
        EXPECT_EQ(w.at("length_min_cm").get<double>(), s.length_min);
        EXPECT_EQ(w.at("length_max_cm").get<double>(), s.length_max);
    }
}

TEST_F(HairExport, SummaryLengthsAreCentimetresOnAHeadInAnyUnit)
{
    // The same strands as decimetres: every length figure ten times the head-unit number.
    const HairStrands strands = sample_strands();
    const hair::LengthUnit dm = hair::make_length_unit("dm");
    hair::write_summary(strands, dm, path("s.json"));
    const nlohmann::json doc = nlohmann::json::parse(read_text(path("s.json")));
    EXPECT_EQ(doc.at("units").at("head").at("name"), "dm");
    const std::vector<hair::WispSummary> summary = hair::summarize(strands);
    const nlohmann::json& w = doc.at("wisps")[0];
    EXPECT_EQ(w.at("length_mean_cm").get<double>(), summary[0].length_mean * 10.0);
    EXPECT_EQ(w.at("key_length_cm").get<double>(), summary[0].key_length * 10.0);
    EXPECT_EQ(w.at("area_cm2").get<double>(), summary[0].area_cm2); // cm^2 already
    expect_throw_mentioning(
        [&] {
            hair::write_summary(strands, hair::LengthUnit{"unitless", 0.0}, path("s.csv"));
        },
        "cm_per_unit");
}

TEST_F(HairExport, SummaryCsvHasHeaderAndOneRowPerWisp)
{
    const HairStrands strands = sample_strands();
    hair::write_summary(strands, hair::make_length_unit("cm"), path("s.csv"));
    std::istringstream lines(read_text(path("s.csv")));
    std::string line;
    ASSERT_TRUE(std::getline(lines, line));
    EXPECT_EQ(line, "id,first_strand,strand_count,area_cm2,achieved_density,key_length_cm,"
                    "length_mean_cm,length_sd_cm,length_min_cm,length_max_cm");
    const std::vector<hair::WispSummary> summary = hair::summarize(strands);
    for (const hair::WispSummary& s : summary)
    {
        ASSERT_TRUE(std::getline(lines, line));
        std::vector<std::string> cells;
        std::istringstream row(line);
        for (std::string cell; std::getline(row, cell, ',');)
            cells.push_back(cell);
        ASSERT_EQ(cells.size(), 10u) << line;
        EXPECT_EQ(cells[0], std::to_string(s.wisp_id));
        EXPECT_EQ(cells[1], std::to_string(s.first_strand));
        EXPECT_EQ(cells[2], std::to_string(s.strand_count));
        const double values[] = {s.area_cm2,  s.achieved_density, s.key_length, s.length_mean,
                                 s.length_sd, s.length_min,       s.length_max};
        for (std::size_t k = 0; k < std::size(values); ++k)
            EXPECT_EQ(parse_double(cells[3 + k]), values[k]) << "column " << 3 + k;
    }
    EXPECT_FALSE(std::getline(lines, line));
}

// --- the readers themselves, on files not written by hair_export ---------------------------------

TEST(HairFormatReaders, UsdaReaderToleratesCommentsDocAndOtherPrims)
{
    const std::string text = R"(#usda 1.0
(
    "a doc string"
    defaultPrim = "Root"  # a comment
    metersPerUnit = 1e-2
    upAxis = "Z"
    customLayerData = { string creator = "x" }
)

def Xform "Root" (
    kind = "component"
)
{
    rel material:binding = </Looks/M>
    def Scope "Group"
    {
        def BasisCurves "c"
        {
            uniform token type = "linear"
            int[] curveVertexCounts = [2]
            point3f[] points = [(0, -1.5, 2e-3), (inf, 4, 5)]
            custom float foo.timeSamples = { 0: 1, 1: 2 }
        }
    }
}
)";
    const hair::test::UsdaStage stage = hair::test::parse_usda(text);
    EXPECT_EQ(stage.metadata.at("doc").text, "a doc string");
    EXPECT_EQ(stage.metadata.at("defaultPrim").text, "Root");
    EXPECT_EQ(stage.metadata.at("metersPerUnit").as_double(), 0.01);
    ASSERT_EQ(stage.prims.size(), 1u);
    ASSERT_EQ(stage.prims[0].children.size(), 1u);
    const hair::test::UsdaPrim& curves = stage.prims[0].children[0].children.at(0);
    EXPECT_EQ(curves.type, "BasisCurves");
    const auto* points = curves.attribute("points");
    ASSERT_NE(points, nullptr);
    EXPECT_EQ(points->type, "point3f[]");
    const std::vector<float> p = points->value->floats();
    ASSERT_EQ(p.size(), 6u);
    EXPECT_EQ(p[2], 2e-3f);
    EXPECT_TRUE(std::isinf(p[3]));
    EXPECT_TRUE(curves.attribute("type")->uniform);
}

TEST(HairFormatReaders, UsdaReaderRejectsBrokenText)
{
    EXPECT_THROW(hair::test::parse_usda("#usda 1.0\ndef Xform \"a\" {"), std::runtime_error);
    EXPECT_THROW(hair::test::parse_usda("def Xform \"a\" {}"), std::runtime_error);
}

TEST(HairFormatReaders, ObjReaderHandlesSlashAndNegativeIndices)
{
    const auto obj = hair::test::parse_obj("v 0 0 0\nv 1 0 0\r\nvt 0 0\nv 2 0 0 1\nl 1/1 2 -1\n");
    EXPECT_EQ(obj.point_count(), 3u);
    EXPECT_EQ(obj.indices, (std::vector<std::uint32_t>{0, 1, 2}));
    EXPECT_EQ(obj.element_sizes, std::vector<std::uint32_t>{3});
    EXPECT_TRUE(obj.objects.empty());
    EXPECT_THROW(hair::test::parse_obj("v 0 0 0\nl 1 2\n"), std::runtime_error);
}

TEST(HairFormatReaders, HairReaderChecksSizesAgainstHeader)
{
    std::string bytes(128, '\0');
    bytes.replace(0, 4, "HAIR");
    bytes[4] = 1;  // one strand
    bytes[8] = 2;  // two points
    bytes[12] = 2; // points array only: default segments apply
    bytes[16] = 1; // default segments 1
    bytes += std::string(24, '\0');
    const auto data = hair::test::parse_hair(bytes);
    EXPECT_EQ(data.strand_sizes, std::vector<std::uint32_t>{2});
    EXPECT_EQ(data.points.size(), 6u);
    EXPECT_THROW(hair::test::parse_hair(bytes.substr(0, bytes.size() - 1)), std::runtime_error);
    bytes[16] = 2; // three points per strand would not match the point count
    EXPECT_THROW(hair::test::parse_hair(bytes), std::runtime_error);
}
