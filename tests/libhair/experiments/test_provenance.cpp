#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "libhair/helpers.h"
#include "libhair/mesh_fixtures.h"
#include "hair/analysis/comparison_export.h"
#include "hair/base/errors.h"
#include "hair/analysis/hair_compare.h"
#include "hair/io/hair_export.h"
#include "hair/experiments/provenance.h"
#include "hair/experiments/provenance_embedding.h"
#include "hair/analysis/statistics_export.h"
#include "hair/generation/wisp_generator.h"

using namespace hair;

namespace {

// A record using every field, with awkward strings (quotes, backslashes, non-ASCII) and a seed
// beyond 2^53.
Provenance full_record()
{
    Provenance r;
    r.program = {"hairgen", "0.1.0", "0123456789ab-dirty"};
    r.command = {"generate", "--style", "styles/a \"b\" \\ c.json", "--out", "x.obj",
                 "--seed",   "7"};
    r.output = OutputKind::Hair;
    r.output_format = "obj";
    r.style = {"styles/a \"b\" \\ c.json", std::string(64, 'a')};
    r.head = {"heads/t\xc3\xaate.obj", std::string(64, 'b')};
    r.units = {"mm", 0.1};
    r.scalp = InputFile{"heads/scalp.txt", std::string(64, 'c')};
    r.style_seed = 18446744073709551615ull;
    r.seed_override = 7;
    r.preview = 0.25;
    r.threads = 3;
    r.sweep = SweepRunSettings{4,
                               9,
                               {ParameterSetting{{100u, SweepParameter::Density}, 120.0},
                                ParameterSetting{{std::nullopt, SweepParameter::LengthSd}, 0.03}}};
    r.obj_lines = ObjLines::Polylines;
    return r;
}

Provenance record_of(OutputKind kind, const std::string& format)
{
    Provenance r = full_record();
    r.output = kind;
    r.output_format = format;
    record_export_options(r, {});
    if (kind == OutputKind::Statistics || kind == OutputKind::SweepRow)
        r.statistics = StatisticsSettings{9, 5.0, 0.01};
    return r;
}

std::string read_file(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<std::string> lines_of(const std::string& text)
{
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        lines.push_back(line);
    return lines;
}

// The record's JSON changed by `edit`, parsed: the DocumentException must name `needle`.
void expect_parse_error(const std::function<void(nlohmann::ordered_json&)>& edit,
                        const std::string& needle)
{
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(serialize_provenance(full_record()));
    edit(j);
    try
    {
        parse_provenance(j.dump(), "rec.json");
        ADD_FAILURE() << "no exception, expected one mentioning '" << needle << "'";
    }
    catch (const DocumentException& e)
    {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("rec.json: ", 0), 0u) << what;
        EXPECT_NE(what.find(needle), std::string::npos)
            << "'" << what << "' lacks '" << needle << "'";
    }
}

template <typename E, typename F>
void expect_throw_mentioning(F f, const std::string& needle)
{
    try
    {
        f();
        ADD_FAILURE() << "no exception, expected one mentioning '" << needle << "'";
    }
    catch (const E& e)
    {
        EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
}

struct Hair
{
    Head head = test::make_sphere_head(2);
    StyleDocument doc;
    HairStrands strands;

    Hair()
    {
        doc.units = head.units();
        const auto& scalp = head.scalp_triangles();
        doc.wisps.push_back(test::make_wisp(head, 3, {scalp[0], scalp[1]}));
        doc.wisps.push_back(test::make_wisp(head, 4, {scalp[4], scalp[5]}, 4));
        generate_style(doc, head, strands);
    }
};

} // namespace

TEST(Provenance, RoundTripsExactlyThroughBothJsonForms)
{
    const Provenance r = full_record();
    const std::string text = serialize_provenance(r);
    EXPECT_EQ(text.back(), '\n');
    EXPECT_EQ(parse_provenance(text), r);
    EXPECT_EQ(serialize_provenance(parse_provenance(text)), text); // the bytes, too
    const std::string line = provenance_json_line(r);
    EXPECT_EQ(line.find('\n'), std::string::npos);
    EXPECT_EQ(parse_provenance(line), r);

    Provenance plain = r;
    plain.scalp.reset();
    plain.seed_override.reset();
    plain.sweep.reset();
    plain.output = OutputKind::Statistics;
    plain.output_format = "csv";
    plain.obj_lines.reset();
    plain.statistics = StatisticsSettings{};
    EXPECT_EQ(parse_provenance(serialize_provenance(plain)), plain);
}

TEST(Provenance, JsonHasTheDocumentedLayout)
{
    const nlohmann::ordered_json j =
        nlohmann::ordered_json::parse(serialize_provenance(full_record()));
    std::vector<std::string> keys;
    for (const auto& [key, value] : j.items())
        keys.push_back(key);
    EXPECT_EQ(keys, (std::vector<std::string>{"format", "version", "program", "command", "output",
                                              "inputs", "seeds", "parameters", "threads"}));
    EXPECT_EQ(j["format"], "hair-studio-provenance");
    EXPECT_EQ(j["version"], 2);
    EXPECT_EQ(j["program"]["git_commit"], "0123456789ab-dirty");
    EXPECT_EQ(j["output"]["kind"], "hair");
    EXPECT_EQ(j["inputs"]["head"]["units"]["cm_per_unit"], 0.1);
    EXPECT_EQ(j["seeds"]["style"], "18446744073709551615"); // beyond 2^53: a string
    EXPECT_EQ(j["seeds"]["override"], 7);
    EXPECT_TRUE(j["parameters"]["statistics"].is_null());
    EXPECT_EQ(j["parameters"]["sweep"]["settings"][0]["wisp"], 100);
    EXPECT_EQ(j["parameters"]["sweep"]["settings"][1]["wisp"], "all");
    EXPECT_EQ(j["parameters"]["sweep"]["settings"][1]["parameter"], "length_sd");
    EXPECT_EQ(j["threads"], 3);
}

TEST(Provenance, AVersion1RecordWithoutLengthSettingsReadsAsItWas)
{
    // Its settings (density, length_sd) mean the same in both versions, on its mm head too.
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(serialize_provenance(full_record()));
    j["version"] = 1;
    EXPECT_EQ(parse_provenance(j.dump()), full_record());
}

TEST(Provenance, MalformedRecordsNameTheField)
{
    using J = nlohmann::ordered_json;
    expect_parse_error([](J& j) { j.erase("program"); }, "program: missing required field");
    expect_parse_error([](J& j) { j["extra"] = 1; }, "extra: unknown key");
    expect_parse_error([](J& j) { j["format"] = "hair-studio-style"; },
                       "format: must be \"hair-studio-provenance\"");
    expect_parse_error([](J& j) { j["version"] = 3; },
                       "version: needs a Hair Studio that reads version 3");
    // A version 1 record's length settings were head units (here mm): not redone as cm.
    expect_parse_error(
        [](J& j) {
            j["version"] = 1;
            j["parameters"]["sweep"]["settings"][1]["parameter"] = "offset_growth";
        },
        "parameters.sweep.settings[1].value: is a length in the head's units (a version 1 "
        "record), here 0.1 cm per unit");
    expect_parse_error([](J& j) { j["command"] = J::array(); },
                       "command: must name at least the subcommand");
    expect_parse_error([](J& j) { j["command"][1] = 5; }, "command[1]: must be a string, got 5");
    expect_parse_error([](J& j) { j["output"]["kind"] = "picture"; },
                       "output.kind: must be \"hair\"");
    expect_parse_error([](J& j) { j["output"]["format"] = "json"; },
                       "output.format: is not a format of a hair output");
    expect_parse_error([](J& j) { j["inputs"]["head"]["sha256"] = "ABC"; },
                       "inputs.head.sha256: must be 64 lowercase hex digits");
    expect_parse_error([](J& j) { j["inputs"]["style"]["path"] = ""; },
                       "inputs.style.path: must not be empty");
    expect_parse_error([](J& j) { j["inputs"]["head"]["units"]["cm_per_unit"] = 1.0; },
                       "inputs.head.units.cm_per_unit: must be 0.1 for \"mm\"");
    expect_parse_error([](J& j) { j["seeds"]["override"] = -3; },
                       "seeds.override: must be an integer in [0, 2^53-1]");
    expect_parse_error([](J& j) { j["parameters"]["preview"] = 0.0; },
                       "parameters.preview: must be a number in (0, 1]");
    expect_parse_error(
        [](J& j) {
            j["parameters"]["statistics"] = {
                {"bins", 0}, {"min_expected", 5.0}, {"off_scalp_tolerance_cm", 0.01}};
        },
        "parameters.statistics.bins: must be an integer in [1, 100000], got 0");
    expect_parse_error(
        [](J& j) {
            j["parameters"]["statistics"] = {
                {"bins", 8}, {"min_expected", 5.0}, {"off_scalp_tolerance_cm", 0.01}};
        },
        "parameters.statistics: must be null for a hair output");
    expect_parse_error([](J& j) { j["parameters"]["sweep"]["run"] = 9; },
                       "parameters.sweep.run: must be an integer in [0, 8], got 9");
    expect_parse_error(
        [](J& j) { j["parameters"]["sweep"]["settings"][0]["parameter"] = "colour"; },
        "parameters.sweep.settings[0].parameter: must be a numeric wisp parameter");
    expect_parse_error([](J& j) { j["parameters"]["sweep"]["settings"][1]["wisp"] = "some"; },
                       "parameters.sweep.settings[1].wisp: must be a wisp id or \"all\"");
    expect_parse_error([](J& j) { j["threads"] = -1; }, "threads: must be an integer in [0,");
    expect_throw_mentioning<DocumentException>(
        [] { parse_provenance("{\n  \"format\": ", "r.json"); },
        "r.json: not valid JSON at line 2");
}

TEST(Provenance, ValidateRefusesRecordsThatCouldNotBeRead)
{
    Provenance r = full_record();
    r.command.clear();
    expect_throw_mentioning<InvalidInputException>([&] { validate_provenance(r); }, "command");
    r = full_record();
    r.output = OutputKind::SweepRow;
    r.output_format = "csv";
    expect_throw_mentioning<InvalidInputException>([&] { validate_provenance(r); },
                                                   "parameters.statistics");
    r.statistics = StatisticsSettings{};
    r.seed_override.reset();
    expect_throw_mentioning<InvalidInputException>([&] { serialize_provenance(r); },
                                                   "seeds.override");
    EXPECT_TRUE(output_format_allowed(OutputKind::Keys, "usda"));
    EXPECT_FALSE(output_format_allowed(OutputKind::Summary, "obj"));
    EXPECT_FALSE(output_format_allowed(OutputKind::SweepRow, "json"));
}

TEST(Provenance, TheLayoutOfAnObjOrUsdaOutputIsRecordedAndOnlyThere)
{
    using J = nlohmann::ordered_json;
    const J j = J::parse(serialize_provenance(full_record()));
    EXPECT_EQ(j["parameters"]["export"], (J{{"obj_lines", "polylines"}}));

    Provenance r = full_record();
    r.output_format = "usda";
    record_export_options(r, {ObjLines::Polylines, UsdWispGroups::Primvar});
    EXPECT_FALSE(r.obj_lines);
    EXPECT_EQ(r.usd_wisp_groups, UsdWispGroups::Primvar);
    EXPECT_EQ(J::parse(serialize_provenance(r))["parameters"]["export"],
              (J{{"usd_wisp_groups", "primvar"}}));
    EXPECT_EQ(parse_provenance(serialize_provenance(r)), r);
    r.output = OutputKind::Keys;
    record_export_options(r, {});
    EXPECT_EQ(r.usd_wisp_groups, UsdWispGroups::Prims);
    for (const auto& [kind, format] : std::vector<std::pair<OutputKind, std::string>>{
             {OutputKind::Hair, "hair"}, {OutputKind::Summary, "json"}})
    {
        r.output = kind;
        r.output_format = format;
        record_export_options(r, {});
        EXPECT_FALSE(r.obj_lines || r.usd_wisp_groups) << format;
        EXPECT_FALSE(J::parse(serialize_provenance(r))["parameters"].contains("export"));
    }

    // Records from before the option have no key: their files are polylines, one prim a wisp.
    J old = j;
    old["parameters"].erase("export");
    const Provenance before = parse_provenance(old.dump());
    EXPECT_FALSE(before.obj_lines);
    EXPECT_EQ(recorded_export_options(before),
              (HairExportOptions{ObjLines::Polylines, UsdWispGroups::Prims}));
    EXPECT_EQ(recorded_export_options(full_record()).obj_lines, ObjLines::Polylines);
    Provenance segments = full_record();
    segments.obj_lines = ObjLines::Segments;
    EXPECT_EQ(recorded_export_options(segments).obj_lines, ObjLines::Segments);

    expect_parse_error([](J& x) { x["parameters"]["export"]["obj_lines"] = "curves"; },
                       "parameters.export.obj_lines: must be \"segments\" or \"polylines\", "
                       "got \"curves\"");
    expect_parse_error(
        [](J& x) {
            x["parameters"]["export"] = {{"usd_wisp_groups", "prims"}};
        },
        "parameters.export.usd_wisp_groups: is only for a USDA hair or keys "
        "output, not a obj hair output");
    expect_parse_error([](J& x) { x["parameters"]["export"]["hair_lines"] = "x"; },
                       "parameters.export.hair_lines: unknown key");
    expect_parse_error([](J& x) { x["parameters"]["export"] = J::object(); },
                       "parameters.export: must name the layout of the output");
    expect_parse_error([](J& x) { x["parameters"]["export"]["obj_lines"] = 1; },
                       "parameters.export.obj_lines: must be a string");
}

TEST(Provenance, WriteHairRefusesARecordOfAnotherLayout)
{
    const Hair h;
    Provenance r = full_record();
    r.scalp.reset();
    r.obj_lines = ObjLines::Polylines;
    const test::TempDir dir;
    const std::string path = dir.file("a.obj");
    expect_throw_mentioning<InvalidInputException>(
        [&] { write_hair(h.strands, h.head.units(), path, &r, {}); },
        "names another layout than the one written (segments)");
    EXPECT_FALSE(std::ifstream(path).good());
    write_hair(h.strands, h.head.units(), path, &r, {ObjLines::Polylines, UsdWispGroups::Prims});
    EXPECT_EQ(read_provenance(path), r);
}

TEST(Provenance, EveryHairFormatCarriesTheRecordAndTheSameStrands)
{
    const Hair h;
    const test::TempDir dir;
    for (const std::string format : {"hair", "obj", "usda"})
    {
        SCOPED_TRACE(format);
        const Provenance r = record_of(OutputKind::Hair, format);
        const std::string with = dir.file("with." + format);
        const std::string without = dir.file("without." + format);
        write_hair(h.strands, h.head.units(), with, &r);
        write_hair(h.strands, h.head.units(), without);
        EXPECT_EQ(read_provenance(with), r);
        const std::string a = read_file(with), b = read_file(without);
        if (format == "hair")
        {
            // Only the 88-byte info field differs: it names the sidecar's hash.
            ASSERT_EQ(a.size(), b.size());
            EXPECT_EQ(a.substr(0, 40), b.substr(0, 40));
            EXPECT_EQ(a.substr(128), b.substr(128));
            const std::string reference = hair_info_provenance_reference(r);
            EXPECT_LE(reference.size(), 87u);
            EXPECT_EQ(a.substr(40, reference.size()), reference);
            EXPECT_EQ(read_file(provenance_sidecar_path(with)), serialize_provenance(r));
            EXPECT_FALSE(std::filesystem::exists(provenance_sidecar_path(without)));
        }
        else
        {
            // One comment line (OBJ) or the three lines of customLayerData (USDA) more.
            std::vector<std::string> la = lines_of(a), lb = lines_of(b);
            const std::size_t extra = format == "obj" ? 1 : 3;
            ASSERT_EQ(la.size(), lb.size() + extra);
            const std::size_t at = format == "obj" ? 2 : 5;
            EXPECT_EQ(la[at].rfind(format == "obj" ? "# hair-studio-provenance {"
                                                   : "    customLayerData = {",
                                   0),
                      0u);
            la.erase(la.begin() + static_cast<std::ptrdiff_t>(at),
                     la.begin() + static_cast<std::ptrdiff_t>(at + extra));
            EXPECT_EQ(la, lb);
        }
        expect_throw_mentioning<IOException>([&] { read_provenance(without); },
                                             format == "hair" ? "holds no provenance reference"
                                                              : "holds no provenance record");
    }
}

TEST(Provenance, SummaryAndStatisticsCarryTheRecordInJsonOrTheirSidecar)
{
    const Hair h;
    const test::TempDir dir;
    for (const std::string format : {"json", "csv"})
    {
        SCOPED_TRACE(format);
        const Provenance summary = record_of(OutputKind::Summary, format);
        write_summary(h.strands, h.head.units(), dir.file("summary." + format), &summary);
        EXPECT_EQ(read_provenance(dir.file("summary." + format)), summary);
        const Provenance statistics = record_of(OutputKind::Statistics, format);
        const StyleStatistics stats = style_statistics(h.doc, h.head, h.strands);
        write_statistics(stats, dir.file("stats." + format), &statistics);
        EXPECT_EQ(read_provenance(dir.file("stats." + format)), statistics);
        EXPECT_EQ(std::filesystem::exists(dir.file("stats." + format + ".provenance.json")),
                  format == "csv");
    }
    // The JSON record sits after "version"; the rest of the file is unchanged.
    const nlohmann::ordered_json j =
        nlohmann::ordered_json::parse(read_file(dir.file("stats.json")));
    EXPECT_EQ(std::next(j.begin(), 2).key(), "provenance");
    nlohmann::ordered_json without = j;
    without.erase("provenance");
    const StyleStatistics stats = style_statistics(h.doc, h.head, h.strands);
    EXPECT_EQ(without, nlohmann::ordered_json::parse(statistics_json(stats)));
    // The CSV itself stays one numeric table.
    EXPECT_EQ(read_file(dir.file("stats.csv")), statistics_csv(stats));
    expect_throw_mentioning<IOException>([&] { read_provenance(dir.file("nothing.csv")); },
                                         "no sidecar");
}

TEST(Provenance, AHairFileRefusesASidecarThatIsNotItsOwn)
{
    const Hair h;
    const test::TempDir dir;
    const Provenance a = record_of(OutputKind::Hair, "hair");
    Provenance b = a;
    b.seed_override = 8;
    write_hair(h.strands, h.head.units(), dir.file("a.hair"), &a);
    write_hair(h.strands, h.head.units(), dir.file("b.hair"), &b);
    std::filesystem::copy_file(dir.file("b.hair.provenance.json"),
                               dir.file("a.hair.provenance.json"),
                               std::filesystem::copy_options::overwrite_existing);
    expect_throw_mentioning<IOException>([&] { read_provenance(dir.file("a.hair")); },
                                         "is not the sidecar of");
    std::filesystem::remove(dir.file("a.hair.provenance.json"));
    expect_throw_mentioning<IOException>([&] { read_provenance(dir.file("a.hair")); },
                                         "is missing");
    // A record file is read as itself.
    EXPECT_EQ(read_provenance(dir.file("b.hair.provenance.json")), b);
}

TEST(Provenance, CheckInputFileNamesTheFileAndBothHashes)
{
    const test::TempDir dir;
    test::write_file(dir.file("style.json"), "{}");
    const std::string actual = sha256_file(dir.file("style.json"));
    EXPECT_EQ(actual, sha256_hex("{}"));
    check_input_file(InputFile{"elsewhere/style.json", actual}, dir.file("style.json"), "style");
    const std::string recorded(64, 'e');
    try
    {
        check_input_file(InputFile{"elsewhere/style.json", recorded}, dir.file("style.json"),
                         "style");
        ADD_FAILURE() << "no exception";
    }
    catch (const InvalidInputException& e)
    {
        const std::string what = e.what();
        for (const std::string& needle : {std::string("style file ") + dir.file("style.json"),
                                          actual, recorded, std::string("elsewhere/style.json")})
            EXPECT_NE(what.find(needle), std::string::npos) << what << " lacks " << needle;
    }
    expect_throw_mentioning<IOException>(
        [&] {
            check_input_file(InputFile{"x", recorded}, dir.file("missing.json"), "head");
        },
        "missing.json");
}

TEST(Provenance, Sha256OfBytesMatchesKnownDigests)
{
    EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(sha256_hex("abc"),
              "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

namespace {

// The sources of a comparison of a style (seed beyond 2^53, a preview) with a hair file read in
// mm and moved, as hairgen compare names them.
ComparisonSources compare_sources()
{
    ComparisonSources s;
    s.a.kind = "style";
    s.a.path = "styles/a \"b\".json";
    s.a.sha256 = std::string(64, 'a');
    s.a.format = "style";
    s.a.seed = 18446744073709551615ull;
    s.a.preview = 0.05;
    s.b.kind = "hair";
    s.b.path = "ref/b.obj";
    s.b.sha256 = std::string(64, 'b');
    s.b.format = "OBJ";
    s.b.file_units = LengthUnit{"mm", 0.1};
    s.b.transform.scale = 10.0;
    s.b.transform.rotation = glm::dquat(0.6, 0.8, 0.0, 0.0);
    s.b.transform.translation = glm::dvec3(0.1, -0.2, 0.3);
    s.head_path = "heads/h.obj";
    s.head_sha256 = std::string(64, 'c');
    return s;
}

Provenance compare_record(const std::string& out)
{
    CompareOptions options;
    options.samples = 8;
    options.off_scalp_tolerance_cm = 0.02;
    options.threads = 3;
    return comparison_provenance({"hairgen", "0.1.0", "abc"}, compare_sources(), {"cm", 1.0},
                                 InputFile{"heads/s.txt", std::string(64, 'd')}, options, out);
}

} // namespace

TEST(Provenance, CompareRecordNamesBothSetsAndRoundTrips)
{
    const Provenance r = compare_record("out/./c.json");
    EXPECT_EQ(r.output, OutputKind::Compare);
    EXPECT_EQ(r.output_format, "json");
    ASSERT_TRUE(r.compare.has_value());
    EXPECT_EQ(r.compare->a, compare_sources().a);
    EXPECT_EQ(r.compare->b, compare_sources().b);
    EXPECT_EQ(r.compare->samples, 8);
    EXPECT_EQ(r.compare->off_scalp_tolerance_cm, 0.02);
    EXPECT_EQ(r.threads, 3);
    EXPECT_EQ(r.head, (InputFile{"heads/h.obj", std::string(64, 'c')}));
    // The canonical command runs the same comparison.
    const std::vector<std::string> expected = {"compare",
                                               "--style",
                                               "styles/a \"b\".json",
                                               "--seed",
                                               "18446744073709551615",
                                               "--preview",
                                               "0.05",
                                               "--reference",
                                               "ref/b.obj",
                                               "--reference-units",
                                               "mm",
                                               "--reference-transform",
                                               "10",
                                               "0.6",
                                               "0.8",
                                               "0",
                                               "0",
                                               "0.1",
                                               "-0.2",
                                               "0.3",
                                               "--head",
                                               "heads/h.obj",
                                               "--units",
                                               "cm",
                                               "--scalp",
                                               "heads/s.txt",
                                               "--samples",
                                               "8",
                                               "--off-scalp-tolerance",
                                               "0.02",
                                               "--point-spacing",
                                               "0.2",
                                               "--point-threshold",
                                               "0.2",
                                               "20",
                                               "--point-threshold",
                                               "0.3",
                                               "30",
                                               "--point-threshold",
                                               "0.4",
                                               "40",
                                               "--threads",
                                               "3",
                                               "--out",
                                               "out/c.json"};
    EXPECT_EQ(r.command, expected);
    EXPECT_EQ(parse_provenance(serialize_provenance(r)), r);
    EXPECT_EQ(parse_provenance(provenance_json_line(r)), r);
    // Compare records have no style, seeds or preview of their own: each set has its own.
    const nlohmann::ordered_json j = nlohmann::ordered_json::parse(serialize_provenance(r));
    EXPECT_TRUE(j["inputs"]["style"].is_null());
    EXPECT_TRUE(j["seeds"].is_null());
    EXPECT_TRUE(j["parameters"]["preview"].is_null());
    EXPECT_EQ(j["inputs"]["a"]["seed"], "18446744073709551615"); // beyond 2^53: a string
    EXPECT_TRUE(j["inputs"]["a"]["file_units"].is_null());
    EXPECT_EQ(j["inputs"]["b"]["file_units"]["name"], "mm");
    EXPECT_EQ(j["parameters"]["compare"]["samples"], 8);
    EXPECT_EQ(r.compare->point_match, PointMatchOptions{});
    EXPECT_EQ(j["parameters"]["compare"]["point_match"]["spacing_cm"], 0.2);
    EXPECT_EQ(j["parameters"]["compare"]["point_match"]["thresholds"][2]["angle_deg"], 40.0);
    // Without the point match: --no-point-match, and no "point_match" key, as in the records
    // written before it existed, which therefore read as comparisons without it.
    CompareOptions without;
    without.point_match.reset();
    const Provenance w = comparison_provenance({"hairgen", "0.1.0", "abc"}, compare_sources(),
                                               {"cm", 1.0}, std::nullopt, without, "c.csv");
    EXPECT_FALSE(w.compare->point_match.has_value());
    EXPECT_NE(std::find(w.command.begin(), w.command.end(), "--no-point-match"), w.command.end());
    const nlohmann::ordered_json wj = nlohmann::ordered_json::parse(serialize_provenance(w));
    EXPECT_FALSE(wj["parameters"]["compare"].contains("point_match"));
    EXPECT_EQ(parse_provenance(serialize_provenance(w)), w);
    nlohmann::ordered_json old = j;
    old["parameters"]["compare"].erase("point_match");
    EXPECT_FALSE(parse_provenance(old.dump()).compare->point_match.has_value());
    // Other thresholds and the strands' own points round-trip.
    CompareOptions own;
    own.point_match = PointMatchOptions{0.0, {{0.15, 12.5}}};
    const Provenance o = comparison_provenance({"hairgen", "0.1.0", "abc"}, compare_sources(),
                                               {"cm", 1.0}, std::nullopt, own, "c.json");
    EXPECT_EQ(parse_provenance(serialize_provenance(o)).compare->point_match, own.point_match);
    // Records of other outputs keep their layout: no "compare" key.
    const nlohmann::ordered_json other =
        nlohmann::ordered_json::parse(serialize_provenance(full_record()));
    EXPECT_FALSE(other["parameters"].contains("compare"));
}

TEST(Provenance, MalformedCompareRecordsNameTheField)
{
    const std::string text = serialize_provenance(compare_record("c.csv"));
    const auto expect_error = [&](const std::function<void(nlohmann::ordered_json&)>& edit,
                                  const std::string& needle) {
        nlohmann::ordered_json j = nlohmann::ordered_json::parse(text);
        edit(j);
        expect_throw_mentioning<DocumentException>([&] { parse_provenance(j.dump(), "rec.json"); },
                                                   needle);
    };
    expect_error(
        [](auto& j) {
            j["inputs"]["style"] = {{"path", "s.json"}, {"sha256", std::string(64, 'a')}};
        },
        "inputs.style: must be null for a compare output");
    expect_error([](auto& j) { j["inputs"].erase("b"); }, "inputs.b: missing required field");
    expect_error([](auto& j) { j["inputs"]["a"]["kind"] = "mesh"; }, "inputs.a.kind");
    expect_error([](auto& j) { j["inputs"]["b"]["sha256"] = "xyz"; }, "inputs.b.sha256");
    expect_error([](auto& j) { j["inputs"]["a"]["seed"] = nullptr; }, "inputs.a.seed");
    expect_error([](auto& j) { j["inputs"]["b"]["seed"] = 3; }, "inputs.b.seed");
    expect_error(
        [](auto& j) {
            j["inputs"]["b"]["transform"]["rotation"] = {1.0, 0.0};
        },
        "inputs.b.transform.rotation: must have 4 numbers");
    expect_error([](auto& j) { j["inputs"]["b"]["transform"]["scale"] = 0.0; },
                 "inputs.b.transform.scale");
    expect_error([](auto& j) { j["parameters"]["compare"]["samples"] = 1; },
                 "parameters.compare.samples");
    expect_error([](auto& j) { j["parameters"].erase("compare"); },
                 "parameters.compare: missing required field");
    expect_error(
        [](auto& j) {
            j["parameters"]["compare"]["point_match"]["thresholds"][1]["angle_deg"] = 200.0;
        },
        "thresholds[1].angle_deg must be in [0, 180], got 200");
    expect_error([](auto& j) { j["parameters"]["compare"]["point_match"].erase("spacing_cm"); },
                 "parameters.compare.point_match.spacing_cm: missing required field");
    expect_error([](auto& j) { j["parameters"]["compare"]["point_match"]["extra"] = 1; },
                 "parameters.compare.point_match");
    expect_error(
        [](auto& j) {
            j["seeds"] = {{"style", 1}, {"override", nullptr}};
        },
        "seeds: must be null for a compare output");
    expect_error([](auto& j) { j["parameters"]["preview"] = 1.0; }, "parameters.preview");
    expect_error([](auto& j) { j["output"]["format"] = "obj"; }, "output.format");
    // A statistics record with a compare part is no valid record either.
    Provenance stats = record_of(OutputKind::Statistics, "csv");
    stats.compare = compare_record("c.csv").compare;
    expect_throw_mentioning<InvalidInputException>([&] { validate_provenance(stats); },
                                                   "parameters.compare");
}

TEST(Provenance, ComparisonOutputsCarryTheRecordInJsonOrTheirSidecar)
{
    const Head head = test::make_sphere_head(2);
    StyleDocument doc;
    doc.units = head.units();
    const auto& scalp = head.scalp_triangles();
    doc.wisps.push_back(test::make_wisp(head, 3, {scalp[0], scalp[1]}));
    HairStrands a, b;
    generate_style(doc, head, a);
    GenerationOptions other;
    other.override_seed = true;
    other.seed = 99;
    generate_style(doc, head, b, other);
    CompareOptions options;
    options.samples = 4;
    const HairComparison c = compare_hair(a, b, head, options);
    const ComparisonSources sources = compare_sources();
    const test::TempDir dir;
    for (const std::string format : {"json", "csv"})
    {
        SCOPED_TRACE(format);
        const std::string path = dir.file("c." + format);
        const Provenance record = compare_record(path);
        write_comparison(c, sources, path, &record);
        EXPECT_EQ(read_provenance(path), record);
        EXPECT_EQ(std::filesystem::exists(path + ".provenance.json"), format == "csv");
        // A record of another output is refused before anything is written.
        const Provenance wrong = record_of(OutputKind::Statistics, format);
        expect_throw_mentioning<InvalidInputException>(
            [&] { write_comparison(c, sources, dir.file("w." + format), &wrong); },
            "not a " + format + " compare output");
        EXPECT_FALSE(std::filesystem::exists(dir.file("w." + format)));
    }
    // The JSON record sits after "version"; the rest is the file without one; the CSV stays one
    // numeric table.
    const nlohmann::ordered_json j = nlohmann::ordered_json::parse(read_file(dir.file("c.json")));
    EXPECT_EQ(std::next(j.begin(), 2).key(), "provenance");
    nlohmann::ordered_json without = j;
    without.erase("provenance");
    EXPECT_EQ(without, nlohmann::ordered_json::parse(comparison_json(c, sources)));
    EXPECT_EQ(read_file(dir.file("c.csv")), comparison_csv(c));
}

TEST(Provenance, ComparisonProvenanceRefusesSetsWithoutAFile)
{
    CompareOptions options;
    ComparisonSources edited = compare_sources();
    edited.a.sha256.clear(); // a style edited since it was loaded
    expect_throw_mentioning<InvalidInputException>(
        [&] {
            comparison_provenance({"hairgen", "0.1.0", "abc"}, edited, {"cm", 1.0}, std::nullopt,
                                  options, "c.json");
        },
        "A: a provenance record names the style file");
    ComparisonSources memory_head = compare_sources();
    memory_head.head_path.clear();
    expect_throw_mentioning<InvalidInputException>(
        [&] {
            comparison_provenance({"hairgen", "0.1.0", "abc"}, memory_head, {"cm", 1.0},
                                  std::nullopt, options, "c.json");
        },
        "head: a provenance record names the head file");
    expect_throw_mentioning<InvalidInputException>(
        [&] {
            comparison_provenance({"hairgen", "0.1.0", "abc"}, compare_sources(), {"cm", 1.0},
                                  std::nullopt, options, "c.txt");
        },
        "unknown extension");
}
