#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "hair/base/errors.h"
#include "hair/head/head.h"
#include "hair/style/style_document.h"
#include "hair/style/style_json.h"

using namespace hair;
using nlohmann::ordered_json;

namespace {

// A document that exercises every field: several wisps, both values of each enum, rotated
// frames, a seed beyond 2^53 and awkward doubles (-0.0, subnormal, huge, non-terminating).
StyleDocument make_document()
{
    StyleDocument doc;
    doc.name = "bob with fringe \xc3\xa9";
    doc.head.path = "heads/octahedron.obj";
    doc.head.sha256 = std::string(64, 'a');
    doc.head.symmetry_plane.point = {0.1, -0.0, 1e-300};
    doc.head.symmetry_plane.normal = {1.0, 0.0, 0.0};
    doc.units = LengthUnit{"mm", 0.1};
    doc.scalp = {0, 1, 2, 3, 7};
    doc.defaults.params.density = 150.0;
    doc.defaults.params.parameterization = Parameterization::Centripetal;
    doc.defaults.new_wisp_length = 2.5;
    doc.defaults.new_wisp_control_points = 5;
    doc.seed = 18446744073709551615ull;

    Wisp a;
    a.id = 3;
    a.name = "fringe";
    a.colour = {0.1f, 0.2f, 1.0f};
    a.triangles = {2, 0, 1};
    a.control_points = {
        ControlPoint{{0.0, 1.0, 0.0}, glm::angleAxis(0.3, glm::normalize(glm::dvec3(1, 2, 3)))},
        ControlPoint{{0.1, 1.1, 1.0 / 3.0}, glm::angleAxis(-2.0, glm::dvec3(0, 1, 0))},
        ControlPoint{{-0.0, 5e-324, 123456789.123456789}, glm::dquat(1, 0, 0, 0)}};
    a.params.density = 0.0;
    a.params.length_sd = 1.0;
    a.params.max_offset = 1e-12;
    a.params.offset_growth = 0.1 + 0.2;
    a.params.shape_variation = 0.7;
    a.params.samples_per_segment = 64;
    a.params.parameterization = Parameterization::Uniform;
    a.params.root_sampling = RootSampling::BlueNoise;
    a.seed = 9007199254740993ull; // 2^53 + 1: not representable as a double

    Wisp b;
    b.id = 0;
    b.name = "crown \"quoted\"";
    b.triangles = {7};
    b.control_points = {ControlPoint{{0, 0, 0}, glm::dquat(0, 0, 0, 1)},
                        ControlPoint{{0, 0, -1}, glm::dquat(0, 0, 0, 1)}};
    b.params.parameterization = Parameterization::Centripetal;
    b.params.root_sampling = RootSampling::Uniform;
    b.params.samples_per_segment = 1;
    b.seed = 9007199254740991ull; // 2^53 - 1: the largest seed written as a number

    Wisp c = b;
    c.id = 42;
    c.name = "";
    c.seed = 0;
    doc.wisps = {a, b, c};
    return doc;
}

ordered_json document_json()
{
    return ordered_json::parse(serialize_style(make_document()));
}

// Runs the parser on `text` and returns the DocumentException message ("" if none was thrown).
std::string error_of(const std::string& text)
{
    try
    {
        parse_style(text, "style.json");
    }
    catch (const DocumentException& e)
    {
        return e.what();
    }
    return "";
}

std::string error_of(const char* text)
{
    return error_of(std::string(text));
}

std::string error_of(const ordered_json& j)
{
    return error_of(j.dump(2));
}

#define EXPECT_DOCUMENT_ERROR(input, expected)                                                     \
    do                                                                                             \
    {                                                                                              \
        const std::string message_ = error_of(input);                                              \
        EXPECT_NE(message_, "") << "no DocumentException";                                         \
        EXPECT_EQ(message_.rfind("style.json: ", 0), 0u) << message_;                              \
        EXPECT_NE(message_.find(expected), std::string::npos)                                      \
            << "message: " << message_ << "\nexpected to contain: " << (expected);                 \
    } while (0)

std::string temp_path(const std::string& name)
{
    return (std::filesystem::temp_directory_path() /
            ("hair_test_style_" +
             std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
             name))
        .string();
}

// A regular octahedron: 8 triangles, the upper four (0..3) are the scalp.
TriangleMesh octahedron()
{
    TriangleMesh m;
    m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    m.triangles = {{0, 2, 4}, {4, 2, 1}, {1, 2, 5}, {5, 2, 0},
                   {4, 3, 0}, {1, 3, 4}, {5, 3, 1}, {0, 3, 5}};
    return m;
}

StyleDocument document_for_octahedron()
{
    StyleDocument doc = make_document();
    doc.units = LengthUnit{"cm", 1.0};
    doc.scalp = {0, 1, 2, 3};
    doc.wisps[0].triangles = {2, 0, 1};
    doc.wisps[1].triangles = {3};
    doc.wisps[2].triangles = {0};
    return doc;
}

} // namespace

// --- round trip -------------------------------------------------------------------------------

TEST(StyleDocument, SerializeThenParseGivesAnEqualDocument)
{
    const StyleDocument doc = make_document();
    const StyleDocument back = parse_style(serialize_style(doc));
    EXPECT_EQ(back, doc);
    // == treats -0.0 and 0.0 as equal; the sign must survive too.
    EXPECT_TRUE(std::signbit(back.head.symmetry_plane.point.y));
    EXPECT_TRUE(std::signbit(back.wisps[0].control_points[2].position.x));
    EXPECT_EQ(back.wisps[0].control_points[2].position.y, 5e-324);
    EXPECT_EQ(back.seed, 18446744073709551615ull);
    EXPECT_EQ(back.wisps[0].seed, 9007199254740993ull);
}

TEST(StyleDocument, ColoursRoundTripExactlyAsFloats)
{
    // Colours are written as the shortest decimal of the float; check many floats in [0, 1].
    StyleDocument doc = make_document();
    const Wisp base = doc.wisps[1];
    doc.wisps.clear();
    float c = 0.0f;
    for (std::uint32_t id = 0; c <= 1.0f; ++id, c = std::nextafter(c + 1.0f / 1021.0f, 2.0f))
    {
        Wisp w = base;
        w.id = id;
        w.colour = {c, std::nextafter(c, 0.0f), std::nextafter(c, 1.0f)};
        doc.wisps.push_back(w);
    }
    EXPECT_EQ(parse_style(serialize_style(doc)), doc);

    doc = make_document();
    doc.wisps[0].colour = {0.35f, -0.0f, 1.0f};
    const std::string text = serialize_style(doc);
    EXPECT_NE(text.find("\"colour\": [0.35, -0.0, 1.0]"), std::string::npos) << text;
    EXPECT_TRUE(std::signbit(parse_style(text).wisps[0].colour[1]));
}

TEST(StyleDocument, SerializingTwiceGivesIdenticalText)
{
    const std::string text = serialize_style(make_document());
    EXPECT_EQ(serialize_style(parse_style(text)), text);
}

TEST(StyleDocument, SeedsAboveTwoToThe53AreWrittenAsStrings)
{
    const ordered_json j = document_json();
    EXPECT_TRUE(j["seed"].is_string());
    EXPECT_EQ(j["seed"], "18446744073709551615");
    EXPECT_TRUE(j["wisps"][0]["seed"].is_string());
    EXPECT_TRUE(j["wisps"][1]["seed"].is_number_unsigned());
    EXPECT_EQ(j["wisps"][1]["seed"].get<std::uint64_t>(), 9007199254740991ull);
}

TEST(StyleDocument, SeedAsStringIsAcceptedForSmallValues)
{
    ordered_json j = document_json();
    j["seed"] = "17";
    EXPECT_EQ(parse_style(j.dump()).seed, 17u);
}

TEST(StyleDocument, SavedFileReloadsEqual)
{
    const std::string path = temp_path("saved.json");
    const StyleDocument doc = make_document();
    save_style(doc, path);
    EXPECT_EQ(load_style(path), doc);
    EXPECT_FALSE(std::filesystem::exists(path + ".saving"));
    std::filesystem::remove(path);
}

TEST(StyleDocument, SerializedTextHasTheDocumentedTopLevelLayout)
{
    const ordered_json j = document_json();
    EXPECT_EQ(j["format"], "hair-studio-style");
    EXPECT_EQ(j["version"], 3);
    std::vector<std::string> keys;
    for (const auto& [key, value] : j.items())
        keys.push_back(key);
    EXPECT_EQ(keys, (std::vector<std::string>{"format", "version", "name", "seed", "head", "scalp",
                                              "defaults", "wisps"}));
    std::vector<std::string> headKeys;
    for (const auto& [key, value] : j["head"].items())
        headKeys.push_back(key);
    EXPECT_EQ(headKeys, (std::vector<std::string>{"path", "units", "sha256", "symmetry_plane"}));
    EXPECT_EQ(j["wisps"][0]["params"].size(), 8u); // all params written, even default ones
    EXPECT_EQ(j["wisps"][0]["params"]["root_sampling"], "blue_noise");
    EXPECT_EQ(j["wisps"][1]["params"]["parameterization"], "centripetal");
}

// --- defaults and normalisation -----------------------------------------------------------------

TEST(StyleDocument, OmittedWispParamsTakeTheDocumentDefaults)
{
    ordered_json j = document_json();
    j["wisps"][0]["params"] = {{"density", 7.0}};
    j["wisps"][1].erase("params");
    const StyleDocument doc = parse_style(j.dump());
    DistributionParams expected = doc.defaults.params;
    expected.density = 7.0;
    EXPECT_EQ(doc.wisps[0].params, expected);
    EXPECT_EQ(doc.wisps[1].params, doc.defaults.params);
    EXPECT_EQ(doc.defaults.params.density, 150.0);
}

TEST(StyleDocument, OmittedFrameRotationIsIdentity)
{
    ordered_json j = document_json();
    j["wisps"][0]["control_points"][0].erase("frame_rotation");
    const StyleDocument doc = parse_style(j.dump());
    EXPECT_EQ(doc.wisps[0].control_points[0].frame_rotation, glm::dquat(1, 0, 0, 0));
}

TEST(StyleDocument, NearlyUnitQuaternionIsNormalisedOnLoad)
{
    ordered_json j = document_json();
    j["wisps"][0]["control_points"][0]["frame_rotation"] = {1.0000005, 0.0, 0.0, 0.0};
    const StyleDocument doc = parse_style(j.dump());
    EXPECT_EQ(doc.wisps[0].control_points[0].frame_rotation, glm::dquat(1, 0, 0, 0));
}

TEST(StyleDocument, ScalpListIsSortedAndDeduplicatedOnLoad)
{
    ordered_json j = document_json();
    j["scalp"] = {7, 3, 3, 0, 7};
    EXPECT_EQ(parse_style(j.dump()).scalp, (std::vector<std::uint32_t>{0, 3, 7}));
}

TEST(StyleDocument, FixedUnitMayOmitItsScale)
{
    ordered_json j = document_json();
    j["head"]["units"] = {{"name", "m"}};
    EXPECT_EQ(parse_style(j.dump()).units, (LengthUnit{"m", 100.0}));
}

TEST(StyleDocument, ExtensionKeysAtTopLevelAreAccepted)
{
    ordered_json j = document_json();
    j["x-editor"] = {{"camera", {1, 2, 3}}};
    EXPECT_EQ(parse_style(j.dump()), make_document());
}

// --- malformed input ----------------------------------------------------------------------------

TEST(StyleDocument, EmptyFileIsRejected)
{
    EXPECT_DOCUMENT_ERROR("", "empty file");
    EXPECT_DOCUMENT_ERROR("  \n", "empty file");
}

TEST(StyleDocument, TruncatedJsonReportsLineAndColumn)
{
    const std::string text = serialize_style(make_document());
    const std::string truncated = text.substr(0, text.size() / 2);
    EXPECT_DOCUMENT_ERROR(truncated, "not valid JSON at line ");
    EXPECT_DOCUMENT_ERROR("{\n  \"format\": ,\n}", "line 2, column 13");
}

TEST(StyleDocument, TopLevelMustBeAnObject)
{
    EXPECT_DOCUMENT_ERROR("[1, 2]", "must be a JSON object");
}

TEST(StyleDocument, WrongFormatNameIsRejected)
{
    ordered_json j = document_json();
    j["format"] = "hair-studio-mesh";
    EXPECT_DOCUMENT_ERROR(j, "format: must be \"hair-studio-style\"");
}

TEST(StyleDocument, NewerVersionAsksForANewerHairStudio)
{
    ordered_json j = document_json();
    j["version"] = 4;
    j["new_field_from_the_future"] = true; // the version message must win over unknown keys
    EXPECT_DOCUMENT_ERROR(
        j,
        "version: needs Hair Studio supporting format version 4; this build reads versions 1 to 3");
}

//! The parameter lengths of format version 3 (cm) and where they are in the file.
constexpr const char* kParamLengths[] = {"max_offset", "offset_growth", "shape_variation"};

//! `j` (a current file) with its parameter lengths in head units, as format version 2 had them.
ordered_json lengths_in_head_units(ordered_json j)
{
    const double c = j["head"]["units"]["cm_per_unit"].get<double>();
    j["defaults"]["new_wisp_length"] = j["defaults"]["new_wisp_length"].get<double>() / c;
    for (const char* key : kParamLengths)
        j["defaults"]["params"][key] = j["defaults"]["params"][key].get<double>() / c;
    for (auto& w : j["wisps"])
        for (const char* key : kParamLengths)
            w["params"][key] = w["params"][key].get<double>() / c;
    return j;
}

//! What a document's parameter lengths become after a trip through head units and back, as a
//! version 2 file written from it and migrated gives them.
StyleDocument through_head_units(StyleDocument doc)
{
    const double c = doc.units.cm_per_unit;
    const auto trip = [c](double& cm) { cm = (cm / c) * c; };
    trip(doc.defaults.new_wisp_length);
    for (DistributionParams* p : {&doc.defaults.params})
    {
        trip(p->max_offset);
        trip(p->offset_growth);
        trip(p->shape_variation);
    }
    for (Wisp& w : doc.wisps)
    {
        trip(w.params.max_offset);
        trip(w.params.offset_growth);
        trip(w.params.shape_variation);
    }
    return doc;
}

//! The document as format version 2 wrote it: lengths in head units.
ordered_json version2_json()
{
    ordered_json v2 = lengths_in_head_units(document_json());
    v2["version"] = 2;
    return v2;
}

//! The document as format version 1 wrote it: `units` at the top level, after `seed`.
ordered_json version1_json()
{
    const ordered_json v2 = version2_json();
    ordered_json v1;
    for (const auto& [key, value] : v2.items())
    {
        if (key == "head")
        {
            v1["units"] = value["units"];
            ordered_json head = value;
            head.erase("units");
            v1["head"] = head;
        }
        else
            v1[key] = value;
    }
    v1["version"] = 1;
    return v1;
}

TEST(StyleDocument, AVersion1FileLoadsThroughTheMigrationToTheSameDocument)
{
    const ordered_json v1 = version1_json();
    ASSERT_TRUE(v1.contains("units"));
    ASSERT_FALSE(v1["head"].contains("units"));
    EXPECT_EQ(parse_style(v1.dump(), "old.json"), through_head_units(make_document()));
    // The migration itself, on its own: the current layout, key for key.
    const ordered_json migrated = ordered_json::parse(migrate_style_json(v1.dump(), 1, "old.json"));
    EXPECT_EQ(migrated["version"], 3);
    EXPECT_FALSE(migrated.contains("units"));
    EXPECT_EQ(migrated["head"]["units"], document_json()["head"]["units"]);
    EXPECT_EQ(parse_style(migrated.dump()), through_head_units(make_document()));
    // And saving it writes the current version.
    EXPECT_EQ(ordered_json::parse(serialize_style(parse_style(v1.dump())))["version"], 3);
}

TEST(StyleDocument, AVersion1FileWithAProblemSaysItWasMigrated)
{
    ordered_json v1 = version1_json();
    v1.erase("units");
    EXPECT_DOCUMENT_ERROR(v1, "style.json: units: missing required field");
    v1 = version1_json();
    v1["units"] = {{"name", "inch"}};
    EXPECT_DOCUMENT_ERROR(v1, "head.units.name: unknown length unit");
    EXPECT_DOCUMENT_ERROR(v1, "(in the file as migrated from format version 1 to 3)");
    v1 = version1_json();
    v1["head"]["units"] = v1["units"];
    EXPECT_DOCUMENT_ERROR(v1, "head.units: not allowed in a format version 1 file");
    EXPECT_THROW(migrate_style_json(version1_json().dump(), 2), DocumentException);
}

TEST(StyleDocument, AVersion2FileHasItsHeadUnitLengthsConvertedToCentimetres)
{
    // The document is on a mm head: version 2 said 1.5 (mm) where version 3 says 0.15 (cm).
    ordered_json v2 = document_json();
    v2["version"] = 2;
    v2["defaults"]["new_wisp_length"] = 25;
    v2["defaults"]["params"]["max_offset"] = 1.5;
    v2["defaults"]["params"]["offset_growth"] = 0.5;
    v2["defaults"]["params"]["shape_variation"] = 0.0;
    v2["wisps"][0]["params"]["max_offset"] = 2.0;
    v2["wisps"][0]["params"]["offset_growth"] = 3.0;
    v2["wisps"][0]["params"]["shape_variation"] = 7.0;
    // A wisp without params takes the (migrated) defaults.
    v2["wisps"][1].erase("params");
    const StyleDocument doc = parse_style(v2.dump(), "old.json");
    EXPECT_DOUBLE_EQ(doc.defaults.new_wisp_length, 2.5);
    EXPECT_DOUBLE_EQ(doc.defaults.params.max_offset, 0.15);
    EXPECT_DOUBLE_EQ(doc.defaults.params.offset_growth, 0.05);
    EXPECT_EQ(doc.defaults.params.shape_variation, 0.0);
    EXPECT_DOUBLE_EQ(doc.wisps[0].params.max_offset, 0.2);
    EXPECT_DOUBLE_EQ(doc.wisps[0].params.offset_growth, 0.3);
    EXPECT_DOUBLE_EQ(doc.wisps[0].params.shape_variation, 0.7);
    EXPECT_EQ(doc.wisps[1].params, doc.defaults.params);
    // Non-length fields are untouched.
    EXPECT_EQ(doc.defaults.params.density, 150.0);
    EXPECT_EQ(doc.wisps[0].params.length_sd, 1.0);
    EXPECT_EQ(doc.wisps[0].control_points, make_document().wisps[0].control_points);
    EXPECT_EQ(doc.head.symmetry_plane, make_document().head.symmetry_plane);

    // Saved, it is a version 3 file with the lengths in cm, and reads back the same.
    const ordered_json saved = ordered_json::parse(serialize_style(doc));
    EXPECT_EQ(saved["version"], 3);
    EXPECT_DOUBLE_EQ(saved["defaults"]["params"]["max_offset"].get<double>(), 0.15);
    EXPECT_EQ(parse_style(saved.dump()), doc);

    // The migration step alone names the version it produced.
    const ordered_json migrated = ordered_json::parse(migrate_style_json(v2.dump(), 2, "old.json"));
    EXPECT_EQ(migrated["version"], 3);
    EXPECT_DOUBLE_EQ(migrated["wisps"][0]["params"]["shape_variation"].get<double>(), 0.7);
}

TEST(StyleDocument, AVersion2FileRoundTripsThroughHeadUnits)
{
    EXPECT_EQ(parse_style(version2_json().dump(), "old.json"), through_head_units(make_document()));
}

TEST(StyleDocument, ACentimetreHeadsVersion2FileKeepsItsNumbersBitForBit)
{
    StyleDocument doc = make_document();
    doc.units = LengthUnit{"cm", 1.0};
    ordered_json v2 = ordered_json::parse(serialize_style(doc));
    v2["version"] = 2;
    EXPECT_EQ(parse_style(v2.dump()), doc);
}

TEST(StyleDocument, AVersion2FileWithAProblemInALengthSaysItWasMigrated)
{
    ordered_json v2 = version2_json();
    v2["wisps"][0]["params"]["max_offset"] = "far";
    EXPECT_DOCUMENT_ERROR(v2, "wisps[0] (id 3 \"fringe\").params.max_offset: must be a number");
    EXPECT_DOCUMENT_ERROR(v2, "(in the file as migrated from format version 2 to 3)");
    v2 = version2_json();
    v2["defaults"]["params"]["offset_growth"] = -1.0; // -0.1 cm after the migration
    EXPECT_DOCUMENT_ERROR(v2, "defaults.params.offset_growth: must be a number in [0, ");
    v2 = version2_json();
    v2["head"]["units"] = {{"name", "unitless"}};
    EXPECT_DOCUMENT_ERROR(v2, "head.units.cm_per_unit: missing required field");
}

TEST(StyleDocument, UnknownVersionIsRejected)
{
    ordered_json j = document_json();
    j["version"] = 0;
    EXPECT_DOCUMENT_ERROR(j, "version: unknown format version 0; this build reads versions 1 to 3");
    j["version"] = "1";
    EXPECT_DOCUMENT_ERROR(j, "version: must be an integer");
}

TEST(StyleDocument, MissingFieldIsNamedByPath)
{
    ordered_json j = document_json();
    j["wisps"][1].erase("seed");
    EXPECT_DOCUMENT_ERROR(j,
                          "wisps[1] (id 0 \"crown \\\"quoted\\\"\").seed: missing required field");
    j = document_json();
    j["head"]["symmetry_plane"].erase("normal");
    EXPECT_DOCUMENT_ERROR(j, "head.symmetry_plane.normal: missing required field");
    j = document_json();
    j["wisps"][2].erase("id");
    EXPECT_DOCUMENT_ERROR(j, "wisps[2].id: missing required field");
}

TEST(StyleDocument, WrongTypeIsNamedByPath)
{
    ordered_json j = document_json();
    j["wisps"][0]["control_points"][1]["position"][2] = "up";
    EXPECT_DOCUMENT_ERROR(j, "wisps[0] (id 3 \"fringe\").control_points[1].position[2]: must be a "
                             "number, got the string \"up\"");
    j = document_json();
    j["name"] = 5;
    EXPECT_DOCUMENT_ERROR(j, "style.json: name: must be a string");
    j = document_json();
    j["wisps"] = ordered_json::object();
    EXPECT_DOCUMENT_ERROR(j, "wisps: must be an array");
}

TEST(StyleDocument, DuplicateWispIdsAreRejected)
{
    ordered_json j = document_json();
    j["wisps"][2]["id"] = 3;
    EXPECT_DOCUMENT_ERROR(j, "wisps[2] (id 3 \"\").id: duplicate wisp id 3, already used by "
                             "wisps[0] (id 3 \"fringe\")");
}

TEST(StyleDocument, SingleControlPointIsRejected)
{
    ordered_json j = document_json();
    j["wisps"][1]["control_points"].erase(1);
    EXPECT_DOCUMENT_ERROR(j,
                          "wisps[1] (id 0 \"crown \\\"quoted\\\"\").control_points: must have at "
                          "least 2 control points, got 1");
}

TEST(StyleDocument, ConsecutiveIdenticalControlPointsAreRejected)
{
    ordered_json j = document_json();
    j["wisps"][0]["control_points"][2]["position"] = j["wisps"][0]["control_points"][1]["position"];
    EXPECT_DOCUMENT_ERROR(j, "wisps[0] (id 3 \"fringe\").control_points[2].position: must differ");
}

TEST(StyleDocument, HugeNumbersAreRejected)
{
    ordered_json j = document_json();
    j["wisps"][0]["control_points"][0]["position"][0] = 1e300;
    EXPECT_DOCUMENT_ERROR(j, "wisps[0] (id 3 \"fringe\").control_points[0].position[0]: must be a "
                             "number in [-1e+09, 1e+09], got 1e+300");

    // Beyond double range: strtod makes it infinite, which must not slip through.
    std::string text = document_json().dump();
    const std::string key = "\"max_offset\":";
    text.insert(text.find(key) + key.size(), "1e400,\"x\":");
    const auto pos = text.find(",\"x\":");
    text.erase(pos, text.find(',', pos + 1) - pos);
    EXPECT_DOCUMENT_ERROR(text, "defaults.params.max_offset: must be a finite number, got a number "
                                "too large to represent");
}

TEST(StyleDocument, NullInPlaceOfANumberIsRejected)
{
    // serialising NaN gives null: a NaN that got into a file must not load.
    ordered_json j = document_json();
    j["wisps"][0]["params"]["length_sd"] = nullptr;
    EXPECT_DOCUMENT_ERROR(
        j, "wisps[0] (id 3 \"fringe\").params.length_sd: must be a number, got null");
}

TEST(StyleDocument, DensityOutOfRangeIsRejected)
{
    ordered_json j = document_json();
    j["wisps"][0]["params"]["density"] = -5;
    EXPECT_DOCUMENT_ERROR(j, "style.json: wisps[0] (id 3 \"fringe\").params.density: must be a "
                             "number in [0, 2000], got -5");
    j["wisps"][0]["params"]["density"] = 2000.5;
    EXPECT_DOCUMENT_ERROR(j, "params.density: must be a number in [0, 2000], got 2000.5");
}

TEST(StyleDocument, ZeroSamplesPerSegmentIsRejected)
{
    ordered_json j = document_json();
    j["defaults"]["params"]["samples_per_segment"] = 0;
    EXPECT_DOCUMENT_ERROR(
        j, "defaults.params.samples_per_segment: must be an integer in [1, 64], got 0");
    j["defaults"]["params"]["samples_per_segment"] = 4.5;
    EXPECT_DOCUMENT_ERROR(j, "defaults.params.samples_per_segment: must be an integer");
}

TEST(StyleDocument, BadEnumStringIsRejected)
{
    ordered_json j = document_json();
    j["wisps"][2]["params"]["root_sampling"] = "poisson";
    EXPECT_DOCUMENT_ERROR(j, "wisps[2] (id 42 \"\").params.root_sampling: must be \"uniform\" or "
                             "\"blue_noise\", got the string \"poisson\"");
    j = document_json();
    j["defaults"]["params"]["parameterization"] = "Uniform";
    EXPECT_DOCUMENT_ERROR(
        j, "defaults.params.parameterization: must be \"uniform\" or \"centripetal\"");
}

TEST(StyleDocument, NonUnitQuaternionIsRejected)
{
    ordered_json j = document_json();
    j["wisps"][1]["control_points"][1]["frame_rotation"] = {1.0, 0.1, 0.0, 0.0};
    EXPECT_DOCUMENT_ERROR(j, "control_points[1].frame_rotation: must be a unit quaternion");
    j["wisps"][1]["control_points"][1]["frame_rotation"] = {1.0, 0.0, 0.0};
    EXPECT_DOCUMENT_ERROR(j, "control_points[1].frame_rotation: must be an array of 4 numbers");
}

TEST(StyleDocument, UnknownKeyIsRejected)
{
    ordered_json j = document_json();
    j["wisps"][0]["params"]["densty"] = 100;
    EXPECT_DOCUMENT_ERROR(j, "wisps[0] (id 3 \"fringe\").params.densty: unknown key");
    j = document_json();
    j["colour"] = {1, 1, 1};
    EXPECT_DOCUMENT_ERROR(j, "style.json: colour: unknown key");
    j = document_json();
    j["head"]["units"]["x-scale"] = 1; // extensions only at the top level
    EXPECT_DOCUMENT_ERROR(j, "head.units.x-scale: unknown key");
    j = document_json();
    j["units"] = j["head"]["units"]; // version 1's place, not allowed in version 2
    EXPECT_DOCUMENT_ERROR(j, "style.json: units: unknown key");
}

TEST(StyleDocument, DuplicateKeyIsRejected)
{
    std::string text = document_json().dump();
    text.insert(text.find("\"density\""), "\"density\":1,");
    EXPECT_DOCUMENT_ERROR(text, "style.json: defaults.params.density: duplicate key");
    text = document_json().dump();
    const auto second_wisp = text.find("\"id\":0");
    text.insert(second_wisp, "\"name\":\"again\",");
    EXPECT_DOCUMENT_ERROR(text, "style.json: wisps[1].name: duplicate key");
}

TEST(StyleDocument, ColourOutOfRangeIsRejected)
{
    ordered_json j = document_json();
    j["wisps"][0]["colour"][1] = 1.5;
    EXPECT_DOCUMENT_ERROR(
        j, "wisps[0] (id 3 \"fringe\").colour[1]: must be a number in [0, 1], got 1.5");
}

TEST(StyleDocument, EmptyOrDuplicatedWispTrianglesAreRejected)
{
    ordered_json j = document_json();
    j["wisps"][0]["triangles"] = ordered_json::array();
    EXPECT_DOCUMENT_ERROR(j, "wisps[0] (id 3 \"fringe\").triangles: must list at least one");
    j["wisps"][0]["triangles"] = {4, 5, 4};
    EXPECT_DOCUMENT_ERROR(j, "wisps[0] (id 3 \"fringe\").triangles[2]: triangle 4 is listed twice");
    j["wisps"][0]["triangles"] = {-1};
    EXPECT_DOCUMENT_ERROR(j, "triangles[0]: must be an integer in [0, 4294967295], got -1");
}

TEST(StyleDocument, BadSeedsAreRejected)
{
    ordered_json j = document_json();
    j["seed"] = 9007199254740993ull;
    EXPECT_DOCUMENT_ERROR(j, "seed: seeds above 2^53-1 must be written as a decimal string");
    j["seed"] = "18446744073709551616";
    EXPECT_DOCUMENT_ERROR(j, "seed: must be a decimal integer");
    j["seed"] = "-1";
    EXPECT_DOCUMENT_ERROR(j, "seed: must be a decimal integer");
    j["seed"] = 1.5;
    EXPECT_DOCUMENT_ERROR(j, "seed: must be an integer");
}

TEST(StyleDocument, UnitScaleMustMatchTheUnitName)
{
    ordered_json j = document_json();
    j["head"]["units"] = {{"name", "mm"}, {"cm_per_unit", 1.0}};
    EXPECT_DOCUMENT_ERROR(j, "head.units.cm_per_unit: must be 0.1 for \"mm\"");
    j["head"]["units"] = {{"name", "inch"}, {"cm_per_unit", 2.54}};
    EXPECT_DOCUMENT_ERROR(j, "head.units.name: unknown length unit");
    j["head"]["units"] = {{"name", "unitless"}};
    EXPECT_DOCUMENT_ERROR(j, "head.units.cm_per_unit: missing required field");
}

TEST(StyleDocument, MissingFileGivesIOException)
{
    EXPECT_THROW(load_style(temp_path("does_not_exist.json")), IOException);
    try
    {
        load_style("/nonexistent-dir/style.json");
        FAIL();
    }
    catch (const DocumentException&)
    {
        FAIL() << "an unreadable file is an IOException, not a DocumentException";
    }
    catch (const IOException& e)
    {
        EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/style.json"), std::string::npos);
    }
}

TEST(StyleDocument, SaveToUnwritablePathGivesIOExceptionNamingIt)
{
    try
    {
        save_style(make_document(), "/nonexistent-dir/style.json");
        FAIL();
    }
    catch (const IOException& e)
    {
        EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/style.json"), std::string::npos);
    }
}

// --- parameters and ids -------------------------------------------------------------------------

TEST(StyleDocument, ValidateParamsNamesWhereAndParameter)
{
    DistributionParams p;
    EXPECT_NO_THROW(validate_params(p, "brush"));
    p.max_offset = std::numeric_limits<double>::quiet_NaN();
    try
    {
        validate_params(p, "brush");
        FAIL();
    }
    catch (const InvalidInputException& e)
    {
        EXPECT_EQ(std::string(e.what()).rfind("brush.max_offset: ", 0), 0u) << e.what();
    }
    p = DistributionParams{};
    p.samples_per_segment = 65;
    EXPECT_THROW(validate_params(p, ""), InvalidInputException);
    p = DistributionParams{};
    p.offset_growth = -0.1;
    EXPECT_THROW(validate_params(p, ""), InvalidInputException);
}

TEST(StyleDocument, EnumNamesMatchTheFileFormat)
{
    EXPECT_STREQ(to_string(Parameterization::Uniform), "uniform");
    EXPECT_STREQ(to_string(Parameterization::Centripetal), "centripetal");
    EXPECT_STREQ(to_string(RootSampling::Uniform), "uniform");
    EXPECT_STREQ(to_string(RootSampling::BlueNoise), "blue_noise");
}

TEST(StyleDocument, NextWispIdIsTheSmallestUnusedId)
{
    StyleDocument doc;
    EXPECT_EQ(doc.next_wisp_id(), 0u);
    doc.wisps.resize(3);
    doc.wisps[0].id = 2;
    doc.wisps[1].id = 0;
    doc.wisps[2].id = 5;
    EXPECT_EQ(doc.next_wisp_id(), 1u);
    doc.wisps[2].id = 1;
    EXPECT_EQ(doc.next_wisp_id(), 3u);
}

TEST(StyleDocument, FindWispByIdReturnsNullWhenAbsent)
{
    StyleDocument doc = make_document();
    ASSERT_NE(doc.find_wisp(42), nullptr);
    EXPECT_EQ(doc.find_wisp(42)->name, "");
    doc.find_wisp(3)->name = "renamed";
    EXPECT_EQ(doc.wisps[0].name, "renamed");
    const StyleDocument& cdoc = doc;
    EXPECT_EQ(cdoc.find_wisp(7), nullptr);
}

// --- against a head -----------------------------------------------------------------------------

TEST(StyleDocumentHead, MatchingDocumentPassesValidation)
{
    const Head head(octahedron(), LengthUnit{"cm", 1.0}, {0, 1, 2, 3});
    EXPECT_NO_THROW(validate_against_head(document_for_octahedron(), head));
}

TEST(StyleDocumentHead, WispTriangleOutOfRangeIsNamed)
{
    const Head head(octahedron(), LengthUnit{"cm", 1.0}, {0, 1, 2, 3});
    StyleDocument doc = document_for_octahedron();
    doc.wisps[0].triangles = {2, 8};
    try
    {
        validate_against_head(doc, head);
        FAIL();
    }
    catch (const DocumentException& e)
    {
        EXPECT_NE(std::string(e.what()).find("wisps[0] (id 3 \"fringe\").triangles[1]: triangle 8 "
                                             "is out of range"),
                  std::string::npos)
            << e.what();
    }
}

TEST(StyleDocumentHead, WispTriangleOffTheScalpIsNamed)
{
    const Head head(octahedron(), LengthUnit{"cm", 1.0}, {0, 1, 2, 3});
    StyleDocument doc = document_for_octahedron();
    doc.wisps[2].triangles = {0, 6};
    const auto expect_named = [&](const std::string& what) {
        try
        {
            validate_against_head(doc, head);
            FAIL() << "accepted a wisp triangle off the " << what;
        }
        catch (const DocumentException& e)
        {
            EXPECT_NE(
                std::string(e.what()).find("wisps[2] (id 42 \"\").triangles[1]: triangle 6 is "
                                           "not on the " +
                                           what),
                std::string::npos)
                << e.what();
        }
    };
    // With a scalp list of its own the document is checked against it, else against the head's.
    doc.scalp = {0, 1, 2, 3};
    expect_named("style's scalp");
    doc.scalp.clear();
    expect_named("head's scalp");
    doc.scalp = {0, 1, 2, 3, 6};
    EXPECT_NO_THROW(validate_against_head(doc, head));
}

TEST(StyleDocumentHead, ScalpIndexOutOfRangeIsNamed)
{
    const Head head(octahedron(), LengthUnit{"cm", 1.0}, {0, 1, 2, 3});
    StyleDocument doc = document_for_octahedron();
    doc.scalp = {0, 1, 2, 3, 100};
    try
    {
        validate_against_head(doc, head);
        FAIL();
    }
    catch (const DocumentException& e)
    {
        EXPECT_EQ(std::string(e.what()).rfind("scalp[4]: triangle 100 is out of range", 0), 0u)
            << e.what();
    }
}

TEST(StyleDocumentHead, DifferentUnitsAreRejected)
{
    const Head head(octahedron(), LengthUnit{"mm", 0.1}, {0, 1, 2, 3});
    try
    {
        validate_against_head(document_for_octahedron(), head);
        FAIL();
    }
    catch (const DocumentException& e)
    {
        EXPECT_EQ(std::string(e.what()).rfind("head.units: ", 0), 0u) << e.what();
    }
}

TEST(StyleDocumentHead, HashIsIgnoredForAnInMemoryHead)
{
    // In-memory heads have no content hash, so the style's hash cannot be checked.
    const Head head(octahedron(), LengthUnit{"cm", 1.0}, {0, 1, 2, 3});
    ASSERT_TRUE(head.content_hash().empty());
    StyleDocument doc = document_for_octahedron();
    doc.head.sha256 = std::string(64, 'f');
    EXPECT_NO_THROW(validate_against_head(doc, head));
}

TEST(StyleDocumentHead, HashMismatchWithALoadedHeadIsRejected)
{
    const std::string path = temp_path("octahedron.obj");
    save_mesh_obj(octahedron(), path);
    const Head head = Head::load(path, LengthUnit{"cm", 1.0});
    ASSERT_FALSE(head.content_hash().empty());
    StyleDocument doc = document_for_octahedron();
    doc.scalp = head.scalp_triangles();
    doc.wisps.clear();
    doc.head.sha256 = head.content_hash();
    EXPECT_NO_THROW(validate_against_head(doc, head));
    doc.head.sha256 = std::string(64, '0');
    try
    {
        validate_against_head(doc, head);
        ADD_FAILURE() << "no DocumentException";
    }
    catch (const DocumentException& e)
    {
        EXPECT_EQ(std::string(e.what()).rfind("head.sha256: ", 0), 0u) << e.what();
    }
    std::filesystem::remove(path);
}

// The wisps of a file written as save_style writes it are read one at a time as the parser
// reaches them; a file with "wisps" before "defaults" is read from its whole document. Both
// give the same document, and the same first error, in the same order as before: the rest of
// the document (syntax, then the top-level fields) before any wisp.
TEST(StyleDocument, WispsReadAsParsedOrFromTheWholeDocumentGiveTheSameResult)
{
    const ordered_json streamed = document_json();
    ordered_json whole = ordered_json::object();
    whole["wisps"] = streamed["wisps"];
    for (const auto& [key, value] : streamed.items())
        if (key != "wisps")
            whole[key] = value;
    ASSERT_EQ(whole.begin().key(), "wisps");
    EXPECT_EQ(parse_style(streamed.dump()), make_document());
    EXPECT_EQ(parse_style(whole.dump()), make_document());

    for (ordered_json doc : {streamed, whole})
    {
        doc["wisps"][2]["id"] = 0; // the id of wisp 1
        EXPECT_EQ(error_of(doc),
                  "style.json: wisps[2] (id 0 \"\").id: duplicate wisp id 0, already used by "
                  "wisps[1] (id 0 \"crown \\\"quoted\\\"\")");
        doc["wisps"][1]["colour"] = "red";
        EXPECT_EQ(error_of(doc), "style.json: wisps[1] (id 0 \"crown \\\"quoted\\\"\").colour: "
                                 "must be an array of 3 numbers [r, g, b], got the string \"red\"");
        // A later problem outside the wisps is still the one reported.
        doc["seed"] = -1;
        EXPECT_NE(error_of(doc).find("style.json: seed: "), std::string::npos) << error_of(doc);
        std::string text = doc.dump();
        text.insert(text.size() - 1, ",\"x-late\":1,\"x-late\":2");
        EXPECT_EQ(error_of(text), "style.json: x-late: duplicate key");
    }
}
