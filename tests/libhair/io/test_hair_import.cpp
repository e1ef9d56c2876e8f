#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <span>
#include <string>
#include <vector>

#include <unistd.h>

#include <glm/gtc/quaternion.hpp>

#include "hair/base/errors.h"
#include "hair/io/hair_export.h"
#include "hair/io/hair_import.h"
#include "hair/io/hair_transform.h"
#include "hair/base/random.h"
#include "hair/base/units.h"

namespace fs = std::filesystem;
using hair::FormatException;
using hair::HairStrands;
using hair::ImportedHair;

namespace {

// --- fixtures built in code -------------------------------------------------------------------

struct Wisp
{
    std::uint32_t id;
    std::vector<std::uint32_t> sizes;
    std::array<float, 3> colour;
};

// Coordinates that stress text round trips: thirds, negative zero, tiny, large, subnormal-ish.
float coordinate(std::size_t i)
{
    static const float samples[] = {1.0f / 3.0f, -2.5f,   1e-7f, 12345.678f,       0.1f,
                                    -0.0f,       3.4e30f, 7.0f,  -1.17549435e-37f, 0.3f};
    return samples[i % std::size(samples)] * static_cast<float>(1 + i / std::size(samples));
}

HairStrands make_strands(const std::vector<Wisp>& wisps)
{
    HairStrands strands;
    strands.strand_offsets.push_back(0);
    std::size_t k = 0;
    for (const Wisp& w : wisps)
    {
        HairStrands::WispRange range;
        range.wisp_id = w.id;
        range.first_strand = static_cast<std::uint32_t>(strands.strand_count());
        range.strand_count = static_cast<std::uint32_t>(w.sizes.size());
        range.colour = w.colour;
        for (std::uint32_t n : w.sizes)
        {
            for (std::uint32_t c = 0; c < 3 * n; ++c)
                strands.points.push_back(coordinate(k++));
            strands.strand_offsets.push_back(static_cast<std::uint32_t>(strands.point_count()));
            strands.lengths.push_back(1.0f);
        }
        strands.wisps.push_back(range);
    }
    return strands;
}

HairStrands sample_strands()
{
    return make_strands({{7, {3, 5}, {0.1f, 0.2f, 0.3f}},
                         {2, {4, 4, 2}, {0.9f, 0.5f, 0.25f}},
                         {5, {6}, {0.0f, 0.0f, 1.0f}}});
}

// Little-endian bytes, as the binary formats store them.
class Bytes
{
public:
    Bytes& u16(std::uint16_t v)
    {
        data_.push_back(static_cast<char>(v & 0xff));
        data_.push_back(static_cast<char>(v >> 8));
        return *this;
    }
    Bytes& u32(std::uint32_t v)
    {
        for (int i = 0; i < 4; ++i)
            data_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
        return *this;
    }
    Bytes& i32(std::int32_t v) { return u32(std::bit_cast<std::uint32_t>(v)); }
    Bytes& f32(float v) { return u32(std::bit_cast<std::uint32_t>(v)); }
    Bytes& text(const std::string& s)
    {
        data_ += s;
        return *this;
    }
    Bytes& zeros(std::size_t n)
    {
        data_.append(n, '\0');
        return *this;
    }
    std::size_t size() const { return data_.size(); }
    const std::string& str() const { return data_; }
    std::string& str() { return data_; }

private:
    std::string data_;
};

// A HAIR header; `flags` 0x3 = segments + points.
Bytes hair_header(std::uint32_t strands, std::uint32_t points, std::uint32_t flags,
                  std::uint32_t default_segments = 0,
                  std::array<float, 3> colour = {0.25f, 0.5f, 0.75f})
{
    Bytes b;
    b.text("HAIR").u32(strands).u32(points).u32(flags).u32(default_segments);
    b.f32(0.01f).f32(0.0f).f32(colour[0]).f32(colour[1]).f32(colour[2]);
    b.text("made in a test");
    b.zeros(128 - b.size());
    return b;
}

// A TressFX 4 header followed by nothing; positions go at `positions_offset`.
Bytes tfx_header(float version, std::uint32_t strands, std::uint32_t per_strand,
                 std::uint32_t positions_offset = 160)
{
    Bytes b;
    b.f32(version).u32(strands).u32(per_strand).u32(positions_offset);
    b.u32(0).u32(0).u32(0).u32(0); // strand UV, vertex UV, thickness, colour
    b.zeros(32 * 4);
    return b;
}

// A TressFX 3 header (TressFXFileObject, 296 bytes) followed by nothing; float3 positions go at
// `vertices_offset` (the Maya exporter writes them right after the header).
Bytes tfx3_header(float version, std::uint32_t strands, std::uint32_t per_strand,
                  std::uint32_t follow_per_guide = 0, std::uint32_t vertices_offset = 296)
{
    Bytes b;
    b.f32(version).u32(strands).u32(per_strand).u32(follow_per_guide);
    b.u32(1);        // bothEndsImmovable
    b.zeros(31 * 4); // reserved1
    b.u32(vertices_offset);
    b.u32(0).u32(0).u32(0).u32(0).u32(0); // thickness, strand UV, colour, guide flags, vertex UV
    b.zeros(32 * 4);                      // reserved2
    return b;
}

std::vector<std::uint32_t> sizes_of(const HairStrands& s)
{
    std::vector<std::uint32_t> sizes;
    for (std::size_t k = 0; k < s.strand_count(); ++k)
        sizes.push_back(s.strand_size(k));
    return sizes;
}

void expect_bitwise_equal(std::span<const float> actual, std::span<const float> expected)
{
    ASSERT_EQ(actual.size(), expected.size());
    for (std::size_t i = 0; i < actual.size(); ++i)
        ASSERT_EQ(std::bit_cast<std::uint32_t>(actual[i]),
                  std::bit_cast<std::uint32_t>(expected[i]))
            << "float " << i << ": " << actual[i] << " vs " << expected[i];
}

// Each polyline's arc length in double, as the readers document.
std::vector<float> arc_lengths(const HairStrands& s)
{
    std::vector<float> out;
    for (std::size_t k = 0; k < s.strand_count(); ++k)
    {
        const float* p = s.strand_points(k);
        double l = 0.0;
        for (std::uint32_t i = 1; i < s.strand_size(k); ++i)
        {
            const double dx = double{p[3 * i]} - p[3 * i - 3],
                         dy = double{p[3 * i + 1]} - p[3 * i - 2],
                         dz = double{p[3 * i + 2]} - p[3 * i - 1];
            l += std::sqrt(dx * dx + dy * dy + dz * dz);
        }
        out.push_back(static_cast<float>(l));
    }
    return out;
}

class HairImport : public ::testing::Test
{
protected:
    void SetUp() override
    {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               (std::string("hair_import_") + info->name() + "_" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    std::string path(const std::string& name) const { return (dir_ / name).string(); }
    std::string write(const std::string& name, const std::string& bytes) const
    {
        std::ofstream(path(name), std::ios::binary) << bytes;
        return path(name);
    }

    fs::path dir_;
};

// The exception is of type E and its message names the file and contains each of `needles`.
template <typename E, typename F>
void expect_error(F f, const std::string& file, std::initializer_list<std::string> needles)
{
    try
    {
        f();
        ADD_FAILURE() << "no exception; expected one naming " << file;
    }
    catch (const E& e)
    {
        const std::string what = e.what();
        EXPECT_NE(what.find(file), std::string::npos) << "message does not name the file: " << what;
        for (const std::string& needle : needles)
            EXPECT_NE(what.find(needle), std::string::npos)
                << "message lacks '" << needle << "': " << what;
    }
    catch (const std::exception& e)
    {
        ADD_FAILURE() << "wrong exception type: " << e.what();
    }
}

template <typename F>
void expect_format_error(F f, const std::string& file, std::initializer_list<std::string> needles)
{
    expect_error<FormatException>(f, file, needles);
}

} // namespace

// --- round trips through our writers ----------------------------------------------------------

TEST_F(HairImport, HairFileRoundTripsPointsSizesAndPerWispColours)
{
    const HairStrands strands = sample_strands();
    hair::write_hair_file(strands, path("a.hair"), "round trip");
    const ImportedHair in = hair::read_hair(path("a.hair"));

    EXPECT_EQ(in.format, hair::HairFileFormat::Hair);
    expect_bitwise_equal(in.strands.points, strands.points);
    EXPECT_EQ(sizes_of(in.strands), sizes_of(strands));
    EXPECT_EQ(in.strands.lengths, arc_lengths(strands));
    EXPECT_EQ(in.info, "round trip");
    // HAIR has no groups: one range, coloured by the header's default (the first wisp's).
    ASSERT_EQ(in.strands.wisps.size(), 1u);
    EXPECT_EQ(in.strands.wisps[0].strand_count, strands.strand_count());
    EXPECT_EQ(in.strands.wisps[0].colour, strands.wisps[0].colour);
    EXPECT_EQ(in.strands.wisps[0].area, 0.0);
    EXPECT_EQ(in.strands.wisps[0].key_length, 0.0);
    // The writer's colour array holds each wisp's colour at every one of its points.
    ASSERT_EQ(in.point_colours.size(), strands.points.size());
    for (const HairStrands::WispRange& w : strands.wisps)
        for (std::uint32_t p = strands.strand_offsets[w.first_strand];
             p < strands.strand_offsets[w.first_strand + w.strand_count]; ++p)
            for (int k = 0; k < 3; ++k)
                ASSERT_EQ(in.point_colours[3 * p + k], w.colour[k]) << "wisp " << w.wisp_id;
    EXPECT_FALSE(in.units);
}

TEST_F(HairImport, ObjRoundTripKeepsWispIdsAndExactFloatsInBothLayouts)
{
    const HairStrands strands = sample_strands();
    for (const hair::ObjLines lines : {hair::ObjLines::Segments, hair::ObjLines::Polylines})
    {
        SCOPED_TRACE(hair::to_string(lines));
        hair::write_obj_polylines(strands, path("a.obj"), nullptr, lines);
        const ImportedHair in = hair::read_hair(path("a.obj"));

        expect_bitwise_equal(in.strands.points, strands.points);
        EXPECT_EQ(sizes_of(in.strands), sizes_of(strands));
        ASSERT_EQ(in.strands.wisps.size(), strands.wisps.size());
        for (std::size_t w = 0; w < strands.wisps.size(); ++w)
        {
            EXPECT_EQ(in.strands.wisps[w].wisp_id, strands.wisps[w].wisp_id);
            EXPECT_EQ(in.strands.wisps[w].first_strand, strands.wisps[w].first_strand);
            EXPECT_EQ(in.strands.wisps[w].strand_count, strands.wisps[w].strand_count);
            EXPECT_EQ(in.group_names[w], "wisp_" + std::to_string(strands.wisps[w].wisp_id));
        }
        EXPECT_EQ(in.strands.lengths, arc_lengths(strands));
        EXPECT_TRUE(in.notes.empty());
    }
}

TEST_F(HairImport, ObjTwoVertexElementsInARowAreOneStrandUnlessTheyTurnBack)
{
    const std::string file =
        write("segments.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\n"
                              "o a\n"
                              "l 1 2\nl 2 3\nl -2 -1\n" // 1-2-3-4, negative too
                              "v 0 1 0\nv 1 1 0\n"
                              "l 5 6\nl 6 5\n"   // turns back: two
                              "l 5 6\n"          // starts elsewhere
                              "l 6 1 2\nl 2 3\n" // 3 vertices: new
                              "o b\n"
                              "l 3 4\n"); // a group does not continue one
    const ImportedHair in = hair::read_hair(file);
    EXPECT_EQ(sizes_of(in.strands), (std::vector<std::uint32_t>{4, 2, 2, 2, 3, 2, 2}));
    EXPECT_EQ(in.strands.points, (hair::PointBuffer{0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0, // 1 2 3 4
                                                    0, 1, 0, 1, 1, 0,                   // 5 6
                                                    1, 1, 0, 0, 1, 0,                   // 6 5
                                                    0, 1, 0, 1, 1, 0,                   // 5 6
                                                    1, 1, 0, 0, 0, 0, 1, 0, 0,          // 6 1 2
                                                    1, 0, 0, 2, 0, 0,                   // 2 3
                                                    2, 0, 0, 3, 0, 0}));                // 3 4 in b
    ASSERT_EQ(in.strands.wisps.size(), 2u);
    EXPECT_EQ(in.strands.wisps[1].first_strand, 6u);
    EXPECT_EQ(in.strands.lengths[0], 3.0f);
    EXPECT_TRUE(in.notes.empty());
}

TEST_F(HairImport, UsdaRoundTripKeepsPrimsColoursUnitsAndExactFloats)
{
    HairStrands strands = sample_strands();
    // An empty wisp has no prim in the file and so no range after reading.
    strands.wisps.insert(
        strands.wisps.begin() + 1,
        HairStrands::WispRange{11, strands.wisps[1].first_strand, 0, 0, 0, 0, {1, 1, 1}});
    hair::write_usda_curves(strands, hair::make_length_unit("mm"), path("a.usda"));
    const ImportedHair in = hair::read_hair(path("a.usda"));

    expect_bitwise_equal(in.strands.points, strands.points);
    EXPECT_EQ(sizes_of(in.strands), sizes_of(strands));
    const std::vector<std::size_t> written = {0, 2, 3};
    ASSERT_EQ(in.strands.wisps.size(), written.size());
    for (std::size_t w = 0; w < written.size(); ++w)
    {
        const HairStrands::WispRange& expected = strands.wisps[written[w]];
        EXPECT_EQ(in.strands.wisps[w].wisp_id, expected.wisp_id);
        EXPECT_EQ(in.strands.wisps[w].strand_count, expected.strand_count);
        EXPECT_EQ(in.strands.wisps[w].colour, expected.colour);
        EXPECT_EQ(in.group_names[w], "/Hair/wisp_" + std::to_string(expected.wisp_id));
    }
    ASSERT_TRUE(in.units);
    EXPECT_EQ(in.units->name, "mm");
    EXPECT_EQ(in.up_axis, "Y");
}

TEST_F(HairImport, UsdaPrimvarLayoutReadsBackAsTheWispsWithTheirIdsAndColours)
{
    HairStrands strands = sample_strands();
    strands.wisps.insert(
        strands.wisps.begin() + 1,
        HairStrands::WispRange{11, strands.wisps[1].first_strand, 0, 0, 0, 0, {1, 1, 1}});
    hair::write_usda_curves(strands, hair::make_length_unit("mm"), path("a.usda"), nullptr,
                            hair::UsdWispGroups::Primvar);
    const ImportedHair in = hair::read_hair(path("a.usda"));

    expect_bitwise_equal(in.strands.points, strands.points);
    EXPECT_EQ(sizes_of(in.strands), sizes_of(strands));
    const std::vector<std::size_t> written = {0, 2, 3};
    ASSERT_EQ(in.strands.wisps.size(), written.size());
    for (std::size_t w = 0; w < written.size(); ++w)
    {
        const HairStrands::WispRange& expected = strands.wisps[written[w]];
        EXPECT_EQ(in.strands.wisps[w].wisp_id, expected.wisp_id);
        EXPECT_EQ(in.strands.wisps[w].first_strand, expected.first_strand);
        EXPECT_EQ(in.strands.wisps[w].strand_count, expected.strand_count);
        EXPECT_EQ(in.strands.wisps[w].colour, expected.colour);
        EXPECT_EQ(in.group_names[w],
                  "/Hair/strands:groom_group_id=" + std::to_string(expected.wisp_id));
    }
    ASSERT_TRUE(in.units);
    EXPECT_EQ(in.units->name, "mm");
    EXPECT_TRUE(in.notes.empty());
}

TEST_F(HairImport, UsdaGroomGroupIdsGatherTheirCurvesInOrderOfFirstAppearance)
{
    // A groom from elsewhere: ids need not be adjacent, nor our wisp ids.
    const std::string file =
        write("groom.usda", "#usda 1.0\n"
                            "def BasisCurves \"g\" {\n"
                            "  uniform token type = \"linear\"\n"
                            "  int[] curveVertexCounts = [2, 3, 2, 2]\n"
                            "  point3f[] points = [(0,0,0), (0,0,1), (1,0,0), (1,0,1), (1,0,2),"
                            " (2,0,0), (2,0,1), (3,0,0), (3,0,1)]\n"
                            "  int[] primvars:groom_group_id = [4, 9, 4, 9] (interpolation = "
                            "\"uniform\")\n"
                            "  color3f[] primvars:displayColor = [(1,0,0), (0,1,0), (1,0,0), "
                            "(0,1,0)] (interpolation = \"uniform\")\n"
                            "}\n"
                            "def BasisCurves \"h\" {\n"
                            "  uniform token type = \"linear\"\n"
                            "  int[] curveVertexCounts = [2]\n"
                            "  point3f[] points = [(5,0,0), (5,0,1)]\n"
                            "  int[] primvars:groom_group_id = [1, 2]\n"
                            "}\n");
    const ImportedHair in = hair::read_hair(file);
    EXPECT_EQ(sizes_of(in.strands), (std::vector<std::uint32_t>{2, 2, 3, 2, 2}));
    EXPECT_EQ(in.strands.points,
              (hair::PointBuffer{0, 0, 0, 0, 0, 1, 2, 0, 0, 2, 0, 1, 1, 0, 0, 1, 0,
                                 1, 1, 0, 2, 3, 0, 0, 3, 0, 1, 5, 0, 0, 5, 0, 1}));
    EXPECT_EQ(in.group_names,
              (std::vector<std::string>{"/g:groom_group_id=4", "/g:groom_group_id=9", "/h"}));
    ASSERT_EQ(in.strands.wisps.size(), 3u);
    EXPECT_EQ(in.strands.wisps[0].colour, (std::array<float, 3>{1, 0, 0}));
    EXPECT_EQ(in.strands.wisps[1].colour, (std::array<float, 3>{0, 1, 0}));
    // "/h" has no id (its 2 ids for 1 curve are not one a curve), so none are kept: file order.
    EXPECT_EQ(in.strands.wisps[0].wisp_id, 0u);
    EXPECT_EQ(in.strands.wisps[2].wisp_id, 2u);
    EXPECT_TRUE(std::any_of(in.notes.begin(), in.notes.end(), [](const std::string& n) {
        return n.find("primvars:groom_group_id ignored where it does not have one value a "
                      "curve") != std::string::npos;
    }));

    const std::string bad = write("bad.usda", "#usda 1.0\ndef BasisCurves \"g\" {\n"
                                              "  int[] primvars:groom_group_id = [1, 4294967296]\n"
                                              "}\n");
    expect_format_error([&] { hair::read_hair(bad); }, bad,
                        {"bad.usda:3", "groom_group_id[1] is 4294967296, not a 32-bit int"});
}

TEST_F(HairImport, ObjExportIsTwoVertexLineElementsThatBlenderImportsAsEdges)
{
    // Blender's OBJ importer turns `l` elements into loose edges; it needs plain positive
    // indices of vertices already defined and `o` per object, and Blender 3.4 keeps only the
    // first segment of a longer element: one `l i i+1` per segment (tests/blender imports it).
    const HairStrands strands = sample_strands();
    hair::write_obj_polylines(strands, path("a.obj"));
    std::ifstream in(path("a.obj"));
    const std::regex segment("^l [1-9][0-9]* [1-9][0-9]*$");
    const std::regex vertex("^v -?[0-9.e+-]+ -?[0-9.e+-]+ -?[0-9.e+-]+$");
    const std::regex object("^o wisp_[0-9]+$");
    std::string line;
    std::size_t vertices = 0, lines = 0, objects = 0;
    while (std::getline(in, line))
    {
        if (line.empty() || line[0] == '#')
            continue;
        if (line[0] == 'v')
        {
            ASSERT_TRUE(std::regex_match(line, vertex)) << line;
            ++vertices;
        }
        else if (line[0] == 'l')
        {
            ASSERT_TRUE(std::regex_match(line, segment)) << line;
            std::istringstream words(line.substr(2));
            std::size_t a = 0, b = 0;
            words >> a >> b;
            ASSERT_EQ(b, a + 1) << line;
            ASSERT_LE(b, vertices) << "forward reference in: " << line;
            ++lines;
        }
        else
        {
            ASSERT_TRUE(std::regex_match(line, object)) << line;
            ++objects;
        }
    }
    EXPECT_EQ(vertices, strands.point_count());
    EXPECT_EQ(lines, strands.point_count() - strands.strand_count());
    EXPECT_EQ(objects, strands.wisps.size());
}

// --- HAIR files from other writers --------------------------------------------------------------

TEST_F(HairImport, HairWithoutSegmentsArrayUsesDefaultSegmentCount)
{
    // 2 strands of 2 default segments (3 points), points and a thickness array.
    Bytes b = hair_header(2, 6, 0x2 | 0x4, 2);
    for (int i = 0; i < 18; ++i)
        b.f32(static_cast<float>(i));
    for (int i = 0; i < 6; ++i)
        b.f32(0.01f);
    const ImportedHair in = hair::read_hair_file(write("other.hair", b.str()));
    EXPECT_EQ(sizes_of(in.strands), (std::vector<std::uint32_t>{3, 3}));
    EXPECT_EQ(in.strands.points[17], 17.0f);
    EXPECT_EQ(in.strands.wisps[0].colour, (std::array<float, 3>{0.25f, 0.5f, 0.75f}));
    EXPECT_TRUE(in.point_colours.empty());
    EXPECT_EQ(in.info, "made in a test");
    EXPECT_FLOAT_EQ(in.strands.lengths[0], 2.0f * std::sqrt(27.0f));
    ASSERT_EQ(in.notes.size(), 1u);
    EXPECT_NE(in.notes[0].find("thickness"), std::string::npos);
}

TEST_F(HairImport, HairZeroSegmentStrandsAreDroppedUnlessKept)
{
    Bytes b = hair_header(3, 5, 0x3);
    b.u16(0).u16(2).u16(0);
    for (int i = 0; i < 15; ++i)
        b.f32(static_cast<float>(i));
    const std::string file = write("dots.hair", b.str());

    const ImportedHair dropped = hair::read_hair_file(file);
    EXPECT_EQ(dropped.file_strands, 3u);
    EXPECT_EQ(dropped.dropped_strands, 2u);
    EXPECT_EQ(sizes_of(dropped.strands), std::vector<std::uint32_t>{3});
    EXPECT_EQ(dropped.strands.points, (hair::PointBuffer{3, 4, 5, 6, 7, 8, 9, 10, 11}));

    hair::HairImportOptions keep;
    keep.keep_single_point_strands = true;
    const ImportedHair kept = hair::read_hair_file(file, keep);
    EXPECT_EQ(kept.dropped_strands, 0u);
    EXPECT_EQ(sizes_of(kept.strands), (std::vector<std::uint32_t>{1, 3, 1}));
    EXPECT_EQ(kept.strands.lengths[0], 0.0f);
}

TEST_F(HairImport, BrokenHairFilesNameFileAndProblem)
{
    const std::string empty = write("empty.hair", "");
    expect_format_error([&] { hair::read_hair_file(empty); }, empty, {"empty file"});

    const std::string short_header =
        write("short.hair", hair_header(1, 2, 0x3).str().substr(0, 100));
    expect_format_error([&] { hair::read_hair_file(short_header); }, short_header,
                        {"100 bytes", "128-byte HAIR header", "truncated"});

    Bytes wrong = hair_header(1, 2, 0x3);
    wrong.str()[0] = 'X';
    const std::string signature = write("sig.hair", wrong.str());
    expect_format_error([&] { hair::read_hair_file(signature); }, signature, {"byte 0", "'HAIR'"});

    // Arrays cut short: counts do not match the file size.
    Bytes cut = hair_header(1, 3, 0x3);
    cut.u16(2).f32(1).f32(2);
    const std::string truncated = write("cut.hair", cut.str());
    expect_format_error([&] { hair::read_hair_file(truncated); }, truncated,
                        {"138 bytes", "announces 166", "truncated"});

    // A count that would need 48 GB: refused from the header, before any allocation.
    const std::string huge = write("huge.hair", hair_header(1, 4'000'000'000u, 0x3).str());
    expect_format_error([&] { hair::read_hair_file(huge); }, huge,
                        {"4000000000 points", "over the limit of 500000000"});

    Bytes sum = hair_header(2, 4, 0x3);
    sum.u16(2).u16(2);
    for (int i = 0; i < 12; ++i)
        sum.f32(0.0f);
    const std::string mismatch = write("sum.hair", sum.str());
    expect_format_error([&] { hair::read_hair_file(mismatch); }, mismatch,
                        {"strand 1", "runs past the header's 4 points"});

    Bytes nan = hair_header(1, 2, 0x3);
    nan.u16(1).f32(0).f32(0).f32(0).f32(0).f32(std::numeric_limits<float>::quiet_NaN()).f32(0);
    const std::string not_finite = write("nan.hair", nan.str());
    expect_format_error([&] { hair::read_hair_file(not_finite); }, not_finite,
                        {"byte 146", "strand 0 point 1", "non-finite"});

    const std::string flags = write("flags.hair", hair_header(1, 2, 0x43).str());
    expect_format_error([&] { hair::read_hair_file(flags); }, flags,
                        {"byte 12", "unknown array flags 0x43"});

    Bytes no_points = hair_header(1, 2, 0x1);
    no_points.u16(1);
    const std::string pointless = write("nopoints.hair", no_points.str());
    expect_format_error([&] { hair::read_hair_file(pointless); }, pointless, {"no points array"});

    Bytes defaults = hair_header(2, 5, 0x2, 1);
    defaults.zeros(60);
    const std::string default_mismatch = write("defaults.hair", defaults.str());
    expect_format_error([&] { hair::read_hair_file(default_mismatch); }, default_mismatch,
                        {"byte 16", "hold 4 points, the header says 5"});
}

// --- USC-HairSalon ------------------------------------------------------------------------------

Bytes usc_file(const std::vector<std::vector<float>>& strands)
{
    Bytes b;
    b.i32(static_cast<std::int32_t>(strands.size()));
    for (const std::vector<float>& s : strands)
    {
        b.i32(static_cast<std::int32_t>(s.size() / 3));
        for (float v : s)
            b.f32(v);
    }
    return b;
}

TEST_F(HairImport, UscDataReadsStrandsAndDropsSinglePointPlaceholders)
{
    const std::string file = write(
        "strands00001.data",
        usc_file({{0, 0, 0, 0, 1, 0, 0, 2, 0.5f}, {0.25f, 0.5f, 0.75f}, {1, 1, 1, 1, 1, 2}, {}})
            .str());
    const ImportedHair in = hair::read_hair(file);
    EXPECT_EQ(in.format, hair::HairFileFormat::UscData);
    EXPECT_EQ(in.file_strands, 4u);
    EXPECT_EQ(in.dropped_strands, 2u);
    EXPECT_EQ(sizes_of(in.strands), (std::vector<std::uint32_t>{3, 2}));
    EXPECT_EQ(in.strands.points,
              (hair::PointBuffer{0, 0, 0, 0, 1, 0, 0, 2, 0.5f, 1, 1, 1, 1, 1, 2}));
    EXPECT_FLOAT_EQ(in.strands.lengths[0], 1.0f + std::sqrt(1.25f));
    EXPECT_EQ(in.strands.lengths[1], 1.0f);
    ASSERT_EQ(in.strands.wisps.size(), 1u);
    EXPECT_EQ(in.strands.wisps[0].strand_count, 2u);

    hair::HairImportOptions keep;
    keep.keep_single_point_strands = true;
    const ImportedHair kept = hair::read_usc_data(file, keep);
    EXPECT_EQ(sizes_of(kept.strands), (std::vector<std::uint32_t>{3, 1, 2}));
    EXPECT_EQ(kept.dropped_strands, 1u); // the 0-point strand
}

TEST_F(HairImport, BrokenUscDataFilesNameFileAndProblem)
{
    const std::string empty = write("empty.data", "");
    expect_format_error([&] { hair::read_usc_data(empty); }, empty, {"empty file"});

    const std::string negative = write("negative.data", Bytes().i32(-3).str());
    expect_format_error([&] { hair::read_usc_data(negative); }, negative,
                        {"byte 0", "negative strand count -3"});

    // 10,000 strands announced, one present: checked against the size before reserving.
    Bytes few = usc_file({{0, 0, 0, 1, 1, 1}});
    few.str().replace(0, 4, Bytes().i32(10000).str());
    const std::string too_many = write("many.data", few.str());
    expect_format_error([&] { hair::read_usc_data(too_many); }, too_many,
                        {"10000 strands need at least 40004 bytes", "truncated"});

    Bytes cut = usc_file({{0, 0, 0, 1, 1, 1}, {0, 0, 0, 1, 1, 1}});
    cut.str().resize(cut.size() - 8);
    const std::string truncated = write("cut.data", cut.str());
    expect_format_error([&] { hair::read_usc_data(truncated); }, truncated,
                        {"byte 32", "strand 1 has 2 points (24 bytes), only 16 bytes remain"});

    Bytes extra = usc_file({{0, 0, 0, 1, 1, 1}});
    extra.u32(7);
    const std::string trailing = write("extra.data", extra.str());
    expect_format_error([&] { hair::read_usc_data(trailing); }, trailing,
                        {"byte 32", "4 trailing bytes"});

    const std::string inf = write(
        "inf.data", usc_file({{0, 0, 0, 1, std::numeric_limits<float>::infinity(), 1}}).str());
    expect_format_error([&] { hair::read_usc_data(inf); }, inf,
                        {"byte 24", "strand 0 point 1", "non-finite"});

    const std::string negative_points = write("negpoints.data", Bytes().i32(1).i32(-1).str());
    expect_format_error([&] { hair::read_usc_data(negative_points); }, negative_points,
                        {"strand 0", "negative point count -1"});

    hair::HairImportOptions small;
    small.max_points = 3;
    const std::string big =
        write("big.data", usc_file({{0, 0, 0, 1, 1, 1}, {0, 0, 0, 1, 1, 1}}).str());
    expect_format_error([&] { hair::read_usc_data(big, small); }, big,
                        {"4 points, over the limit of 3", "strand 1"});
}

// --- TressFX ------------------------------------------------------------------------------------

TEST_F(HairImport, TressFxReadsFloat4PositionsAtTheirOffset)
{
    // 2 strands of 4 vertices; positions after 16 bytes of padding, UVs after them.
    Bytes b = tfx_header(4.0f, 2, 4, 176);
    b.zeros(16);
    for (int v = 0; v < 8; ++v)
        b.f32(static_cast<float>(v))
            .f32(static_cast<float>(2 * v))
            .f32(-1.0f)
            .f32(v % 4 < 2 ? 0.0f : 1.0f);
    b.f32(0.5f).f32(0.5f).f32(0.25f).f32(0.25f); // strand UVs, ignored
    const ImportedHair in = hair::read_hair(write("ruby.tfx", b.str()));
    EXPECT_EQ(in.format, hair::HairFileFormat::TressFx);
    EXPECT_EQ(sizes_of(in.strands), (std::vector<std::uint32_t>{4, 4}));
    ASSERT_EQ(in.strands.points.size(), 24u);
    for (int v = 0; v < 8; ++v)
    {
        EXPECT_EQ(in.strands.points[3 * v], static_cast<float>(v));
        EXPECT_EQ(in.strands.points[3 * v + 1], static_cast<float>(2 * v));
        EXPECT_EQ(in.strands.points[3 * v + 2], -1.0f);
    }
    EXPECT_FLOAT_EQ(in.strands.lengths[1], 3.0f * std::sqrt(5.0f));
    ASSERT_EQ(in.notes.size(), 1u);
    EXPECT_NE(in.notes[0].find("inverse mass"), std::string::npos);
}

TEST_F(HairImport, BrokenTressFxFilesNameFileAndProblem)
{
    const std::string empty = write("empty.tfx", "");
    expect_format_error([&] { hair::read_tressfx(empty); }, empty, {"empty file"});

    const std::string short_header = write("short.tfx", tfx_header(4.0f, 1, 4).str().substr(0, 40));
    expect_format_error([&] { hair::read_tressfx(short_header); }, short_header,
                        {"40 bytes", "160-byte TressFX 4 header", "truncated"});

    const std::string v2 = write("v2.tfx", tfx_header(2.0f, 1, 4).zeros(64).str());
    expect_format_error([&] { hair::read_tressfx(v2); }, v2,
                        {"byte 0", "version 2", "not a TressFX 3 or 4 file"});

    const std::string three = write("three.tfx", "abc");
    expect_format_error([&] { hair::read_tressfx(three); }, three,
                        {"3 bytes", "4-byte TressFX version", "truncated"});

    const std::string one = write("one.tfx", tfx_header(4.0f, 1, 1).zeros(16).str());
    expect_format_error([&] { hair::read_tressfx(one); }, one,
                        {"byte 8", "1 vertices per strand", "at least 2"});

    // 2^31 strands of 64 vertices: the product is checked against the limit before allocating.
    const std::string huge = write("huge.tfx", tfx_header(4.0f, 1u << 31, 64).str());
    expect_format_error([&] { hair::read_tressfx(huge); }, huge,
                        {"137438953472 points", "over the limit"});

    const std::string cut = write("cut.tfx", tfx_header(4.0f, 2, 4).zeros(16 * 7).str());
    expect_format_error([&] { hair::read_tressfx(cut); }, cut,
                        {"ends at byte 288", "past the file's 272 bytes", "truncated"});

    const std::string inside = write("inside.tfx", tfx_header(4.0f, 1, 4, 12).zeros(64).str());
    expect_format_error([&] { hair::read_tressfx(inside); }, inside,
                        {"byte 12", "offsetVertexPosition 12 points into the 160-byte header"});

    Bytes nan = tfx_header(4.0f, 1, 2);
    nan.f32(0)
        .f32(0)
        .f32(0)
        .f32(0)
        .f32(1)
        .f32(-std::numeric_limits<float>::infinity())
        .f32(0)
        .f32(1);
    const std::string not_finite = write("nan.tfx", nan.str());
    expect_format_error([&] { hair::read_tressfx(not_finite); }, not_finite,
                        {"byte 180", "strand 0 point 1", "non-finite"});
}

TEST_F(HairImport, TressFx3ReadsFloat3PositionsAfterItsHeader)
{
    // What the 3.x Maya exporter writes: version 3.0, positions right after the 296-byte header.
    // 3 guide strands of 4 vertices; the file asks for 2 follow strands per guide.
    Bytes b = tfx3_header(3.0f, 3, 4, 2);
    ASSERT_EQ(b.size(), 296u);
    for (int v = 0; v < 12; ++v)
        b.f32(static_cast<float>(v))
            .f32(0.5f * static_cast<float>(v))
            .f32(v % 4 == 0 ? 1.0f : 2.0f);
    const ImportedHair in = hair::read_hair(write("ruby3.tfx", b.str()));
    EXPECT_EQ(in.format, hair::HairFileFormat::TressFx);
    EXPECT_EQ(in.file_strands, 3u);
    EXPECT_EQ(in.dropped_strands, 0u);
    // The stored (guide) strands only, as for TressFX 4: no follow strand is made.
    EXPECT_EQ(sizes_of(in.strands), (std::vector<std::uint32_t>{4, 4, 4}));
    ASSERT_EQ(in.strands.points.size(), 36u);
    for (int v = 0; v < 12; ++v)
    {
        EXPECT_EQ(in.strands.points[3 * v], static_cast<float>(v));
        EXPECT_EQ(in.strands.points[3 * v + 1], 0.5f * static_cast<float>(v));
        EXPECT_EQ(in.strands.points[3 * v + 2], v % 4 == 0 ? 1.0f : 2.0f);
    }
    // Strand 1: (4, 2, 1) -> (5, 2.5, 2) -> (6, 3, 2) -> (7, 3.5, 2): sqrt(2.25) + 2 sqrt(1.25).
    EXPECT_FLOAT_EQ(in.strands.lengths[1], 1.5f + 2.0f * std::sqrt(1.25f));
    ASSERT_EQ(in.notes.size(), 2u);
    EXPECT_NE(in.notes[0].find("TressFX 3"), std::string::npos);
    EXPECT_NE(in.notes[1].find("2 follow strands per guide strand"), std::string::npos);
    EXPECT_NE(in.notes[1].find("only the 3 guide strands stored are read"), std::string::npos);
    EXPECT_EQ(hair::hair_file_format_name(in.format), std::string("TressFX"));
}

TEST_F(HairImport, TressFx3ReadsPositionsAtTheirOffsetAndAnyMinorVersion)
{
    // Version 3.1, no follow strands, positions after 8 bytes of padding, a trailing array after
    // them (ignored); 1 strand of 2 vertices.
    Bytes b = tfx3_header(3.1f, 1, 2, 0, 304);
    b.zeros(8);
    b.f32(0).f32(0).f32(0).f32(0).f32(3).f32(4);
    b.f32(0.25f).f32(0.75f); // a strand UV, ignored
    const ImportedHair in = hair::read_tressfx(write("padded3.tfx", b.str()));
    EXPECT_EQ(sizes_of(in.strands), (std::vector<std::uint32_t>{2}));
    EXPECT_EQ(std::vector<float>(in.strands.points.begin(), in.strands.points.end()),
              (std::vector<float>{0, 0, 0, 0, 3, 4}));
    EXPECT_FLOAT_EQ(in.strands.lengths[0], 5.0f);
    // No follow strands asked for: only the note on the arrays not read.
    ASSERT_EQ(in.notes.size(), 1u);
}

TEST_F(HairImport, BrokenTressFx3FilesNameFileAndProblem)
{
    // A TressFX 4-sized header is too short for TressFX 3.
    const std::string short_header =
        write("short3.tfx", tfx3_header(3.0f, 1, 4).str().substr(0, 160));
    expect_format_error([&] { hair::read_tressfx(short_header); }, short_header,
                        {"160 bytes", "296-byte TressFX 3 header", "truncated"});

    const std::string one = write("one3.tfx", tfx3_header(3.0f, 1, 1).zeros(12).str());
    expect_format_error([&] { hair::read_tressfx(one); }, one,
                        {"byte 8", "1 vertices per strand", "at least 2"});

    // Absurd counts are refused from the header, before anything is allocated.
    const std::string huge = write("huge3.tfx", tfx3_header(3.0f, 0xffffffffu, 0xffffffffu).str());
    expect_format_error([&] { hair::read_tressfx(huge); }, huge,
                        {"18446744065119617025 points", "over the limit", "byte 4"});
    const std::string many = write("many3.tfx", tfx3_header(3.0f, 1000000, 64).zeros(120).str());
    expect_format_error([&] { hair::read_tressfx(many); }, many,
                        {"64000000 float3 from byte 296", "ends at byte 768000296",
                         "past the file's 416 bytes", "truncated"});

    // 2 strands of 4 vertices need 96 bytes of positions; 84 are there.
    const std::string cut = write("cut3.tfx", tfx3_header(3.0f, 2, 4).zeros(84).str());
    expect_format_error([&] { hair::read_tressfx(cut); }, cut,
                        {"ends at byte 392", "past the file's 380 bytes", "truncated"});

    const std::string inside =
        write("inside3.tfx", tfx3_header(3.0f, 1, 4, 0, 160).zeros(48).str());
    expect_format_error([&] { hair::read_tressfx(inside); }, inside,
                        {"byte 144", "verticesOffset 160 points into the 296-byte header"});

    Bytes nan = tfx3_header(3.0f, 1, 2);
    nan.f32(0).f32(0).f32(0).f32(1).f32(std::numeric_limits<float>::quiet_NaN()).f32(0);
    const std::string not_finite = write("nan3.tfx", nan.str());
    expect_format_error([&] { hair::read_tressfx(not_finite); }, not_finite,
                        {"byte 312", "strand 0 point 1", "non-finite"});

    const std::string none = write("none3.tfx", tfx3_header(3.0f, 0, 4).str());
    expect_format_error([&] { hair::read_tressfx(none); }, none, {"no strand to import"});
}

// --- OBJ ----------------------------------------------------------------------------------------

TEST_F(HairImport, ObjReadsGroupsNegativeIndicesContinuationsAndIgnoresFaces)
{
    const std::string file = write("hand.obj", "# a head and two groups of polylines\r\n"
                                               "mtllib hair.mtl\n"
                                               "v 0 0 0\n"
                                               "v 1 0 0\n"
                                               "v 0 1 0 1.0\n"
                                               "f 1 2 3\n"
                                               "g fringe left\n"
                                               "v 0 0 1   # a comment after data\n"
                                               "v 0 0 2\n"
                                               "vt 0.5 0.5\n"
                                               "l 1/1 4 \\\n"
                                               "  5\n"
                                               "l -1 -2\n"
                                               "o back\n"
                                               "l 2 3\n"
                                               "o empty\n");
    const ImportedHair in = hair::read_hair(file);
    EXPECT_EQ(sizes_of(in.strands), (std::vector<std::uint32_t>{3, 2, 2}));
    EXPECT_EQ(in.strands.points,
              (hair::PointBuffer{0, 0, 0, 0, 0, 1, 0, 0, 2, 0, 0, 2, 0, 0, 1, 1, 0, 0, 0, 1, 0}));
    EXPECT_EQ(in.group_names, (std::vector<std::string>{"fringe", "back"}));
    ASSERT_EQ(in.strands.wisps.size(), 2u);
    EXPECT_EQ(in.strands.wisps[0].wisp_id, 0u); // names are not wisp_N: ids in file order
    EXPECT_EQ(in.strands.wisps[1].wisp_id, 1u);
    EXPECT_EQ(in.strands.wisps[1].first_strand, 2u);
    EXPECT_FLOAT_EQ(in.strands.lengths[2], std::sqrt(2.0f));
    ASSERT_EQ(in.notes.size(), 1u);
    EXPECT_NE(in.notes[0].find("1 'f'"), std::string::npos) << in.notes[0];
    EXPECT_NE(in.notes[0].find("faces are not hair"), std::string::npos);
}

TEST_F(HairImport, BrokenObjFilesNameFileLineAndProblem)
{
    const std::string empty = write("empty.obj", "");
    expect_format_error([&] { hair::read_obj_polylines(empty); }, empty, {"empty file"});

    const std::string mesh = write("mesh.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    expect_format_error([&] { hair::read_obj_polylines(mesh); }, mesh,
                        {"no polylines", "1 faces: a mesh, not hair"});

    const std::string zero = write("zero.obj", "v 0 0 0\nv 1 0 0\nl 0 1\n");
    expect_format_error([&] { hair::read_obj_polylines(zero); }, zero,
                        {":3:", "vertex index 0 is out of range"});

    const std::string forward = write("forward.obj", "v 0 0 0\nv 1 0 0\nl 1 3\nv 2 0 0\n");
    expect_format_error([&] { hair::read_obj_polylines(forward); }, forward,
                        {":3:", "vertex index 3 is out of range (2 vertices defined so far)"});

    const std::string behind = write("behind.obj", "v 0 0 0\nl -1 -2\n");
    expect_format_error([&] { hair::read_obj_polylines(behind); }, behind,
                        {":2:", "vertex index -2 is out of range"});

    const std::string nan = write("nan.obj", "v 0 0 0\n\n# c\nv nan 0 0\nl 1 2\n");
    expect_format_error([&] { hair::read_obj_polylines(nan); }, nan,
                        {":4:", "'nan' is not finite"});

    const std::string word = write("word.obj", "v 0 zero 0\n");
    expect_format_error([&] { hair::read_obj_polylines(word); }, word,
                        {":1:", "'zero' is not a number"});

    const std::string single = write("single.obj", "v 0 0 0\nl 1\n");
    expect_format_error([&] { hair::read_obj_polylines(single); }, single,
                        {":2:", "at least 2 vertex indices"});

    const std::string flat = write("flat.obj", "v 0 0\n");
    expect_format_error([&] { hair::read_obj_polylines(flat); }, flat,
                        {":1:", "'v' needs 3 coordinates, got 2"});

    // A continuation keeps the line number of the statement's first line.
    const std::string cont = write("cont.obj", "v 0 0 0\nv 1 1 1\nl 1 \\\n 2 \\\n x\n");
    expect_format_error([&] { hair::read_obj_polylines(cont); }, cont,
                        {":3:", "'x' is not an integer"});
}

// --- USDA ---------------------------------------------------------------------------------------

TEST_F(HairImport, UsdaReadsWhatUsdCoreWritesAndSkipsTheRest)
{
    // The shape usd-core's writer gives a stage (sorted properties, timeSamples after the
    // default), plus the text format's other constructs a reader must get through.
    const std::string file = write("groom.usda", R"usda(#usda 1.0
(
    customLayerData = {
        string creator = "a test {with braces}"
        dictionary nested = { int x = 1 }
    }
    defaultPrim = "Groom"
    doc = """A multi-line
    doc string"""
    metersPerUnit = 0.001
    upAxis = "Z"
)

def Xform "Groom" (
    kind = "component"
    prepend apiSchemas = ["MaterialBindingAPI"]
)
{
    rel material:binding = </Looks/Hair>
    double3 xformOp:translate = (0, 0, 1)
    uniform token[] xformOpOrder = ["xformOp:translate"]

    def BasisCurves "fringe" /* block comment */
    {
        int[] curveVertexCounts = [3, 2]
        point3f[] points = [(0, 0, 0), (0, 1, 0.5), (0.25, 2, 1), (1, 0, 0), (1e-8, -1.5, 3.25)]
        point3f[] points.timeSamples = {
            1: [(9, 9, 9), (9, 9, 9), (9, 9, 9), (9, 9, 9), (9, 9, 9)],
        }
        color3f[] primvars:displayColor = [(0.5, 0.25, 0.125)] (
            interpolation = "constant"
        )
        uniform token type = "linear"
        float[] widths = [0.01, 0.01] (interpolation = "varying")
    }

    def "back"
    {
        variantSet "length" = {
            "long" { def BasisCurves "ignored" { int[] curveVertexCounts = [2] } }
        }
        def BasisCurves "sub"
        {
            uniform token basis = "bspline"
            int[] curveVertexCounts = [4]
            point3f[] points.timeSamples = {
                2: [(0, 0, 2), (0, 1, 2), (0, 2, 2), (0, 3, 2)],
                1: [(0, 0, 1), (0, 1, 1), (0, 2, 1), (0, 3, 1)],
            }
            uniform token type = "cubic"
        }
    }
}

over "Elsewhere"
{
    def BasisCurves "not_read" { int[] curveVertexCounts = [2]
        point3f[] points = [(0, 0, 0), (1, 1, 1)] }
}
)usda");
    const ImportedHair in = hair::read_hair(file);
    EXPECT_EQ(in.group_names, (std::vector<std::string>{"/Groom/fringe", "/Groom/back/sub"}));
    EXPECT_EQ(sizes_of(in.strands), (std::vector<std::uint32_t>{3, 2, 4}));
    EXPECT_EQ(in.strands.points[13], -1.5f);
    EXPECT_EQ(in.strands.points[12], 1e-8f);
    // The default value wins over time samples; without one, the earliest sample is read.
    EXPECT_EQ(in.strands.points[3 * 5 + 2], 1.0f);
    EXPECT_EQ(in.strands.wisps[0].colour, (std::array<float, 3>{0.5f, 0.25f, 0.125f}));
    ASSERT_TRUE(in.units);
    EXPECT_EQ(in.units->name, "mm");
    EXPECT_EQ(in.up_axis, "Z");
    auto has_note = [&](const std::string& text) {
        for (const std::string& n : in.notes)
            if (n.find(text) != std::string::npos)
                return true;
        return false;
    };
    EXPECT_TRUE(has_note("cubic bspline BasisCurves prims read as their control points"));
    EXPECT_TRUE(has_note("earliest points time sample"));
    EXPECT_TRUE(has_note("xformOps are not applied"));
    EXPECT_TRUE(has_note("variant sets are not read"));
    EXPECT_TRUE(has_note("'over' or 'class'"));
}

TEST_F(HairImport, UsdaWithoutMetersPerUnitIsCentimetres)
{
    const std::string file = write("plain.usda", "#usda 1.0\ndef BasisCurves \"c\" {\n"
                                                 "  uniform token type = \"linear\"\n"
                                                 "  int[] curveVertexCounts = [2]\n"
                                                 "  point3f[] points = [(0,0,0), (3,4,0)]\n}\n");
    const ImportedHair in = hair::read_usda_curves(file);
    ASSERT_TRUE(in.units);
    EXPECT_EQ(in.units->name, "cm");
    EXPECT_EQ(in.strands.lengths[0], 5.0f);
    EXPECT_EQ(in.strands.wisps[0].colour, (std::array<float, 3>{0.0f, 0.0f, 0.0f}));
}

TEST_F(HairImport, BrokenUsdaFilesNameFileLineAndProblem)
{
    const std::string header = "#usda 1.0\n(\n    metersPerUnit = 0.01\n)\n\n";
    const std::string empty = write("empty.usda", "");
    expect_format_error([&] { hair::read_usda_curves(empty); }, empty, {"empty file"});

    const std::string text = write("text.usda", "hello\n");
    expect_format_error([&] { hair::read_usda_curves(text); }, text,
                        {":1:", "no '#usda 1.0' header"});

    const std::string crate = write("crate.usd", std::string("PXR-USDC") + std::string(80, '\0'));
    expect_format_error([&] { hair::read_hair(crate); }, crate, {"binary USD (crate)"});

    const std::string sum =
        write("sum.usda", header + "def BasisCurves \"c\"\n{\n"
                                   "    int[] curveVertexCounts = [2, 2]\n"
                                   "    point3f[] points = [(0,0,0), (1,1,1), (2,2,2)]\n}\n");
    expect_format_error([&] { hair::read_usda_curves(sum); }, sum,
                        {":6:", "prim /c", "curveVertexCounts sum to 4 but points has 3 entries"});

    const std::string open = write("open.usda", header + "def Xform \"Hair\"\n{\n"
                                                         "    def BasisCurves \"c\"\n    {\n"
                                                         "        int[] curveVertexCounts = [2]\n");
    expect_format_error([&] { hair::read_usda_curves(open); }, open,
                        {":8:", "prim /Hair/c is not closed"});

    const std::string quote = write("quote.usda", header + "def Xform \"Hair\n{\n}\n");
    expect_format_error([&] { hair::read_usda_curves(quote); }, quote,
                        {":6:", "unterminated string"});

    const std::string nan = write("nan.usda", header + "def BasisCurves \"c\"\n{\n"
                                                       "    int[] curveVertexCounts = [2]\n"
                                                       "    point3f[] points = [(0,0,0),\n"
                                                       "        (1, nan, 1)]\n}\n");
    expect_format_error([&] { hair::read_usda_curves(nan); }, nan,
                        {":10:", "/c.points[1] has a non-finite coordinate 'nan'"});

    const std::string negative =
        write("negative.usda", header + "def BasisCurves \"c\" {\n"
                                        "  int[] curveVertexCounts = [2, -1]\n}\n");
    expect_format_error([&] { hair::read_usda_curves(negative); }, negative,
                        {":7:", "curveVertexCounts[1] is -1, not a vertex count"});

    const std::string none =
        write("none.usda", header + "def Mesh \"head\" {\n  int[] faceVertexCounts = [3]\n}\n");
    expect_format_error([&] { hair::read_usda_curves(none); }, none, {"no 'def BasisCurves' prim"});

    const std::string counts =
        write("counts.usda", header + "def BasisCurves \"c\" {\n"
                                      "  point3f[] points = [(0,0,0), (1,1,1)]\n}\n");
    expect_format_error([&] { hair::read_usda_curves(counts); }, counts,
                        {":6:", "points without curveVertexCounts"});

    const std::string bracket =
        write("bracket.usda", header + "def Xform \"x\" (\n  kind = [1, 2)\n)\n{\n}\n");
    expect_format_error([&] { hair::read_usda_curves(bracket); }, bracket,
                        {":7:", "')' does not close the '[' of line 7"});

    const std::string mpu = write("mpu.usda", "#usda 1.0\n(\n    metersPerUnit = -1\n)\n");
    expect_format_error([&] { hair::read_usda_curves(mpu); }, mpu,
                        {":3:", "metersPerUnit must be finite and > 0"});
}

// --- choosing the reader, file errors -----------------------------------------------------------

TEST_F(HairImport, ReadHairPicksReaderByExtensionIgnoringCase)
{
    hair::write_hair_file(sample_strands(), path("A.HAIR"));
    EXPECT_EQ(hair::read_hair(path("A.HAIR")).format, hair::HairFileFormat::Hair);
    EXPECT_EQ(hair::hair_file_format_from_path("x/y.Usd"), hair::HairFileFormat::Usda);
    EXPECT_EQ(hair::hair_file_format_from_path("x.tfx"), hair::HairFileFormat::TressFx);
    EXPECT_EQ(hair::hair_file_format_from_path("x.data"), hair::HairFileFormat::UscData);
    expect_error<hair::InvalidInputException>([&] { hair::read_hair(path("a.abc")); }, "a.abc",
                                              {"unknown extension", ".tfx"});
}

TEST_F(HairImport, MissingFileOrFolderIsAnIOErrorNotAFormatError)
{
    const std::string missing = path("missing.hair");
    try
    {
        hair::read_hair(missing);
        ADD_FAILURE() << "no exception";
    }
    catch (const FormatException& e)
    {
        ADD_FAILURE() << "a missing file is not a format error: " << e.what();
    }
    catch (const hair::IOException& e)
    {
        EXPECT_NE(std::string(e.what()).find(missing + ": file not found"), std::string::npos);
    }
    fs::create_directories(path("folder.obj"));
    expect_error<hair::IOException>([&] { hair::read_hair(path("folder.obj")); }, "folder.obj",
                                    {"not a regular file"});
}

TEST_F(HairImport, OptionsAreCheckedBeforeReading)
{
    hair::write_hair_file(sample_strands(), path("a.hair"));
    hair::HairImportOptions options;
    options.max_points = std::uint64_t{1} << 32;
    EXPECT_THROW(hair::read_hair(path("a.hair"), options), hair::InvalidInputException);
    options = {};
    options.transform.scale = 0.0;
    EXPECT_THROW(hair::read_hair(path("a.hair"), options), hair::InvalidInputException);
    options = {};
    options.target_units = hair::LengthUnit{"odd", -1.0};
    EXPECT_THROW(hair::read_hair(path("a.hair"), options), hair::InvalidInputException);
}

// --- every damaged file: a result or a FormatException, nothing else --------------------------

TEST_F(HairImport, TruncatedAndCorruptedFilesGiveAResultOrAFormatException)
{
    // Our own files of every format, cut at every length and with bytes overwritten (fixed seed):
    // a reader may accept what is still a valid file, but must never crash, allocate from a
    // damaged count or throw anything but FormatException.
    const HairStrands strands = sample_strands();
    hair::write_hair_file(strands, path("ok.hair"));
    hair::write_obj_polylines(strands, path("ok.obj"));
    hair::write_usda_curves(strands, hair::make_length_unit("cm"), path("ok.usda"));
    Bytes tfx = tfx_header(4.0f, 2, 4);
    for (int v = 0; v < 8; ++v)
        tfx.f32(0.5f * static_cast<float>(v)).f32(1.0f).f32(2.0f).f32(1.0f);
    write("ok.tfx", tfx.str());
    Bytes tfx3 = tfx3_header(3.0f, 2, 4);
    for (int v = 0; v < 8; ++v)
        tfx3.f32(0.5f * static_cast<float>(v)).f32(1.0f).f32(2.0f);
    write("ok3.tfx", tfx3.str());
    write("ok.data", usc_file({{0, 0, 0, 1, 1, 1, 2, 2, 2}, {5, 5, 5}, {0, 1, 0, 1, 0, 1}}).str());

    hair::Random random(20240611);
    std::size_t accepted = 0, refused = 0;
    for (const char* name : {"ok.hair", "ok.obj", "ok.usda", "ok.tfx", "ok3.tfx", "ok.data"})
    {
        std::ifstream in(path(name), std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
        const std::string ext = fs::path(name).extension().string();
        std::vector<std::string> damaged;
        for (std::size_t n = 0; n < bytes.size(); n += std::max<std::size_t>(1, bytes.size() / 60))
            damaged.push_back(bytes.substr(0, n));
        for (int k = 0; k < 60; ++k)
        {
            std::string copy = bytes;
            for (int flips = 0; flips < 3; ++flips)
            {
                const std::size_t at = random.next_u64() % copy.size();
                copy[at] = static_cast<char>(random.next_u64() & 0xff);
            }
            damaged.push_back(copy);
        }
        for (std::size_t d = 0; d < damaged.size(); ++d)
        {
            const std::string file = write("damaged" + ext, damaged[d]);
            try
            {
                const ImportedHair result = hair::read_hair(file);
                ASSERT_EQ(result.strands.lengths.size(), result.strands.strand_count());
                ASSERT_EQ(result.strands.strand_offsets.back(), result.strands.point_count());
                for (float v : result.strands.points)
                    ASSERT_TRUE(std::isfinite(v)) << name << " case " << d;
                ++accepted;
            }
            catch (const FormatException& e)
            {
                ASSERT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
                ++refused;
            }
            catch (const std::exception& e)
            {
                FAIL() << name << " case " << d << ": not a FormatException: " << e.what();
            }
        }
    }
    // Most damage must be caught; a few overwritten bytes inside coordinates stay valid files.
    EXPECT_GT(refused, 400u); // 493 of 648 with this seed
    EXPECT_GT(accepted, 50u);
}

// --- units and transforms -----------------------------------------------------------------------

TEST(HairTransform, SimilarityScalesRotatesTranslatesAndRecomputesLengths)
{
    HairStrands s = make_strands({{1, {3}, {0, 0, 0}}});
    s.points = {1, 0, 0, 1, 2, 0, 1, 2, 3};
    s.wisps[0].key_length = 4.0;
    s.wisps[0].area = 2.0;
    hair::SimilarityTransform t;
    t.scale = 2.0;
    t.rotation = glm::angleAxis(glm::radians(90.0), glm::dvec3(0, 0, 1)); // x -> y, y -> -x
    t.translation = {10, 20, 30};
    hair::transform_strands(s, t);
    const std::vector<float> expected = {10, 22, 30, 6, 22, 30, 6, 22, 36};
    ASSERT_EQ(s.points.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i)
        EXPECT_NEAR(s.points[i], expected[i], 1e-5) << i;
    EXPECT_FLOAT_EQ(s.lengths[0], 10.0f); // (2 + 3) * 2
    EXPECT_DOUBLE_EQ(s.wisps[0].key_length, 8.0);
    EXPECT_DOUBLE_EQ(s.wisps[0].area, 8.0);
}

TEST(HairTransform, ComposeAppliesTheRightOperandFirst)
{
    hair::SimilarityTransform a, b;
    a.scale = 3.0;
    a.translation = {1, 0, 0};
    b.rotation = glm::angleAxis(glm::radians(180.0), glm::dvec3(0, 1, 0));
    b.translation = {0, 5, 0};
    HairStrands one = make_strands({{1, {2}, {0, 0, 0}}});
    one.points = {1, 1, 1, 2, 2, 2};
    HairStrands two = one;
    hair::transform_strands(one, a);
    hair::transform_strands(one, b);
    hair::transform_strands(two, hair::compose(b, a));
    for (std::size_t i = 0; i < one.points.size(); ++i)
        EXPECT_NEAR(one.points[i], two.points[i], 1e-5);
    EXPECT_NEAR(one.points[0], -4.0f, 1e-5); // -(3 * 1 + 1)
}

TEST(HairTransform, RejectsBadTransformsAndLeavesStrandsUntouchedOnOverflow)
{
    HairStrands s = make_strands({{1, {2}, {0, 0, 0}}});
    s.points = {1, 0, 0, 3e38f, 0, 0};
    const hair::PointBuffer before = s.points;
    hair::SimilarityTransform t;
    t.scale = 10.0;
    try
    {
        hair::transform_strands(s, t);
        ADD_FAILURE() << "no exception";
    }
    catch (const hair::InvalidInputException& e)
    {
        EXPECT_NE(std::string(e.what()).find("point 1 of strand 0"), std::string::npos) << e.what();
    }
    EXPECT_EQ(s.points, before);
    t.scale = 1.0;
    t.rotation = glm::dquat(2.0, 0.0, 0.0, 0.0);
    EXPECT_THROW(hair::transform_strands(s, t), hair::InvalidInputException);
    t.rotation = glm::dquat(1.0, 0.0, 0.0, 0.0);
    t.translation.x = std::numeric_limits<double>::infinity();
    EXPECT_THROW(hair::transform_strands(s, t), hair::InvalidInputException);
}

TEST_F(HairImport, UnitsConvertToTheHeadsAndTheTransformAlignsAfter)
{
    // A USD stage in millimetres, read for a centimetre head and shifted by 1 cm in y.
    const std::string file =
        write("mm.usda", "#usda 1.0\n(\n    metersPerUnit = 0.001\n)\n"
                         "def BasisCurves \"c\" {\n"
                         "  uniform token type = \"linear\"\n"
                         "  int[] curveVertexCounts = [2]\n"
                         "  point3f[] points = [(10, 0, 0), (10, 30, 40)]\n}\n");
    hair::HairImportOptions options;
    options.target_units = hair::make_length_unit("cm");
    options.transform.translation = {0, 1, 0};
    const ImportedHair in = hair::read_hair(file, options);
    EXPECT_EQ(in.units->name, "cm");
    ASSERT_EQ(in.strands.points.size(), 6u);
    EXPECT_FLOAT_EQ(in.strands.points[0], 1.0f);
    EXPECT_FLOAT_EQ(in.strands.points[1], 1.0f);
    EXPECT_FLOAT_EQ(in.strands.points[4], 4.0f);
    EXPECT_FLOAT_EQ(in.strands.points[5], 4.0f);
    EXPECT_FLOAT_EQ(in.strands.lengths[0], 5.0f);

    // A unitless format: file_units names it; without file_units nothing is scaled.
    hair::write_hair_file(make_strands({{1, {2}, {0, 0, 0}}}), path("m.hair"));
    options = {};
    options.file_units = hair::make_length_unit("m");
    options.target_units = hair::make_length_unit("cm");
    const ImportedHair metres = hair::read_hair(path("m.hair"), options);
    const ImportedHair raw = hair::read_hair(path("m.hair"));
    EXPECT_FLOAT_EQ(metres.strands.points[0], 100.0f * raw.strands.points[0]);
    EXPECT_FLOAT_EQ(metres.strands.lengths[0], 100.0f * raw.strands.lengths[0]);
    options.file_units.reset();
    EXPECT_EQ(hair::read_hair(path("m.hair"), options).strands.points, raw.strands.points);
    EXPECT_DOUBLE_EQ(
        hair::unit_conversion(hair::make_length_unit("mm"), hair::make_length_unit("dm")).scale,
        0.01);
}
