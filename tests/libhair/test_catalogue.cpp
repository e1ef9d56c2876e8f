// The catalogue of broken inputs (tests/catalogue/): every file of MANIFEST.tsv through the
// libhair loader of its kind. A broken file must give exactly the expected exception type, a
// message containing the expected text and naming the file, within a bounded address space (no
// allocation from a count the file made up); an "ok" entry must load, with the conditions the
// manifest states (what a repair did).

#include <gtest/gtest.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <typeinfo>
#include <vector>

#include <sys/resource.h>
#include <unistd.h>

#include "catalogue.h"
#include "hair/base/errors.h"
#include "hair/io/hair_import.h"
#include "hair/head/head.h"
#include "hair/head/mesh_io.h"
#include "hair/style/open_style.h"
#include "hair/style/style_document.h"
#include "hair/style/style_json.h"
#include "hair/generation/wisp_generator.h"
#include "mesh_fixtures.h"

namespace fs = std::filesystem;
using namespace hair;
using hair::test::CatalogueEntry;

namespace {

const std::string catalogue_dir = HAIR_TEST_CATALOGUE_DIR;

std::vector<CatalogueEntry> entries()
{
    try
    {
        return hair::test::read_catalogue(catalogue_dir);
    }
    catch (const std::exception&)
    {
        return {}; // CatalogueManifest.IsThereAndCoversEveryKind says why
    }
}

// The most derived libhair type of `e`, by the names the manifest uses.
std::string type_name(const HairError& e)
{
    if (dynamic_cast<const HeadNotFoundException*>(&e))
        return "HeadNotFoundException";
    if (dynamic_cast<const HeadChangedException*>(&e))
        return "HeadChangedException";
    if (dynamic_cast<const MeshException*>(&e))
        return "MeshException";
    if (dynamic_cast<const FormatException*>(&e))
        return "FormatException";
    if (dynamic_cast<const DocumentException*>(&e))
        return "DocumentException";
    if (dynamic_cast<const IOException*>(&e))
        return "IOException";
    if (dynamic_cast<const InvalidInputException*>(&e))
        return "InvalidInputException";
    if (dynamic_cast<const GenerationCancelled*>(&e))
        return "GenerationCancelled";
    return "HairError";
}

// What loading gave, for an "ok" entry's conditions.
using Figures = std::map<std::string, double>;

Figures load_mesh_entry(const std::string& path)
{
    MeshLoadReport r;
    const TriangleMesh m = load_mesh(path, &r);
    return {{"triangles", double(m.triangle_count())},
            {"vertices", double(m.vertex_count())},
            {"dropped_degenerate", double(r.dropped_degenerate)},
            {"flipped_triangles", double(r.flipped_triangles)},
            {"merged_vertices", double(r.merged_vertices)},
            {"outward", hair::test::signed_volume(m) > 0.0 ? 1.0 : 0.0}};
}

// As hairgen and the application load a style: open_style (the file, the head it names relative
// to the style file, in the style's units, the check that they fit, the files in front of its
// messages), then generation with the default options, the style and head files put in front of
// its messages (hair::with_error_context) as hairgen and the app do.
Figures load_style_entry(const std::string& path)
{
    StyleOnHead opened = open_style(path);
    const std::string context = path + " on head " + opened.head.source_path() + ": ";
    return with_error_context(context, [&] {
        HairStrands strands;
        generate_style(opened.doc, opened.head, strands);
        return Figures{{"wisps", double(opened.doc.wisps.size())},
                       {"strands", double(strands.strand_count())}};
    });
}

Figures load_hair_entry(const std::string& path)
{
    const ImportedHair in = read_hair(path);
    return {{"strands", double(in.strands.strand_count())},
            {"points", double(in.strands.point_count())},
            {"dropped", double(in.dropped_strands)}};
}

Figures load_entry(const CatalogueEntry& e, const std::string& path)
{
    if (e.kind == "mesh")
        return load_mesh_entry(path);
    if (e.kind == "style")
        return load_style_entry(path);
    if (e.kind == "hair")
        return load_hair_entry(path);
    throw std::runtime_error("unknown kind '" + e.kind + "'");
}

// "triangles=8;flipped_triangles>=1;outward": each condition against the figures.
void expect_conditions(const std::string& conditions, const Figures& figures)
{
    std::size_t start = 0;
    while (start <= conditions.size())
    {
        std::size_t end = conditions.find(';', start);
        if (end == std::string::npos)
            end = conditions.size();
        const std::string c = conditions.substr(start, end - start);
        start = end + 1;
        if (c.empty())
            continue;
        const std::size_t op = c.find_first_of("<>=");
        const std::string key = c.substr(0, op);
        const auto it = figures.find(key);
        ASSERT_NE(it, figures.end()) << "unknown figure '" << key << "' in condition '" << c << "'";
        if (op == std::string::npos)
        {
            EXPECT_EQ(it->second, 1.0) << c;
            continue;
        }
        const bool ge = c.compare(op, 2, ">=") == 0, le = c.compare(op, 2, "<=") == 0;
        const std::string number = c.substr(op + (ge || le ? 2 : 1));
        double want = 0.0;
        const auto r = std::from_chars(number.data(), number.data() + number.size(), want);
        ASSERT_TRUE(r.ec == std::errc() && r.ptr == number.data() + number.size())
            << "bad number in condition '" << c << "'";
        if (ge)
            EXPECT_GE(it->second, want) << c;
        else if (le)
            EXPECT_LE(it->second, want) << c;
        else
            EXPECT_EQ(it->second, want) << c;
    }
}

// The address space a loader may use beyond what the process has: a file announcing billions
// of items must be refused from its size, not by exhausting memory. (Not with AddressSanitizer,
// whose shadow memory needs terabytes of address space.)
#if defined(__SANITIZE_ADDRESS__)
#define HAIR_TEST_LIMIT_ADDRESS_SPACE 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HAIR_TEST_LIMIT_ADDRESS_SPACE 0
#endif
#endif
#ifndef HAIR_TEST_LIMIT_ADDRESS_SPACE
#define HAIR_TEST_LIMIT_ADDRESS_SPACE 1
#endif
constexpr std::uint64_t allowed_growth = std::uint64_t{3} << 30;

class AddressSpaceLimit
{
public:
    AddressSpaceLimit()
    {
        if (!HAIR_TEST_LIMIT_ADDRESS_SPACE || getrlimit(RLIMIT_AS, &saved_) != 0)
            return;
        std::ifstream statm("/proc/self/statm");
        std::uint64_t pages = 0;
        if (!(statm >> pages))
            return;
        rlimit limited = saved_;
        limited.rlim_cur =
            pages * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE)) + allowed_growth;
        if (saved_.rlim_max != RLIM_INFINITY && limited.rlim_cur > saved_.rlim_max)
            return;
        active_ = setrlimit(RLIMIT_AS, &limited) == 0;
    }
    ~AddressSpaceLimit()
    {
        if (active_)
            setrlimit(RLIMIT_AS, &saved_);
    }
    AddressSpaceLimit(const AddressSpaceLimit&) = delete;
    AddressSpaceLimit& operator=(const AddressSpaceLimit&) = delete;

private:
    rlimit saved_{};
    bool active_{false};
};

class Catalogue : public ::testing::TestWithParam<CatalogueEntry>
{};

} // namespace

TEST(CatalogueManifest, IsThereAndCoversEveryKind)
{
    const std::vector<CatalogueEntry> all = hair::test::read_catalogue(catalogue_dir);
    std::map<std::string, int> kinds;
    for (const CatalogueEntry& e : all)
    {
        ++kinds[e.kind];
        EXPECT_TRUE(fs::is_regular_file(catalogue_dir + "/" + e.file)) << e.file;
        EXPECT_FALSE(e.substring.empty()) << e.file;
        EXPECT_FALSE(e.description.empty()) << e.file;
    }
    EXPECT_GE(all.size(), 40u);
    EXPECT_GE(kinds["mesh"], 10);
    EXPECT_GE(kinds["style"], 10);
    EXPECT_GE(kinds["hair"], 10);
    EXPECT_EQ(kinds.size(), 3u);
}

TEST_P(Catalogue, LoadsAsTheManifestSays)
{
    const CatalogueEntry& e = GetParam();
    const std::string path = catalogue_dir + "/" + e.file;
    SCOPED_TRACE(e.file + ": " + e.description);
    std::optional<Figures> figures;
    std::string thrown, message;
    {
        const AddressSpaceLimit limit;
        try
        {
            figures = load_entry(e, path);
        }
        catch (const HairError& error)
        {
            thrown = type_name(error);
            message = error.what();
        }
        catch (const std::exception& error)
        {
            thrown = std::string("not a HairError: ") + typeid(error).name();
            message = error.what();
        }
    }
    if (e.ok())
    {
        ASSERT_TRUE(figures) << "expected to load, got " << thrown << ": " << message;
        expect_conditions(e.substring, *figures);
        return;
    }
    ASSERT_FALSE(figures) << "loaded, expected " << e.expected;
    EXPECT_EQ(thrown, e.expected) << message;
    EXPECT_NE(message.find(e.substring), std::string::npos) << message;
    EXPECT_NE(message.find(fs::path(e.file).filename().string()), std::string::npos)
        << "the message does not name the file: " << message;
}

INSTANTIATE_TEST_SUITE_P(Manifest, Catalogue, ::testing::ValuesIn(entries()),
                         [](const ::testing::TestParamInfo<CatalogueEntry>& param) {
                             return param.param.name();
                         });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(Catalogue);
