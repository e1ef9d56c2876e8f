// Opening a style with its head (hair/style/open_style.h): the rule the application, hairgen and
// the Python module share.

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "libhair/helpers.h"
#include "libhair/mesh_fixtures.h"
#include "hair/base/errors.h"
#include "hair/style/style_json.h"
#include "hair/style/open_style.h"
#include "hair/style/style_editing.h"

using namespace hair;
namespace fs = std::filesystem;

namespace {

// A head file (an icosphere, its scalp by the default rule) in heads/, and a style with one wisp
// made on it in styles/, naming it as `head_path` says (default: relative, "../heads/head.obj").
struct OpenStyleTest : ::testing::Test
{
    test::TempDir dir;
    fs::path head_file = fs::path(dir.file("heads")) / "head.obj";
    fs::path style_file = fs::path(dir.file("styles")) / "style.json";
    StyleDocument saved;

    void SetUp() override
    {
        fs::create_directories(head_file.parent_path());
        fs::create_directories(style_file.parent_path());
        test::write_file(head_file.string(),
                         test::obj_text(test::soup_of(test::make_icosphere(9.0, 2))));
        const Head head = Head::load(head_file.string(), LengthUnit{"cm", 1.0});
        saved = edit::new_document(head, "style");
        edit::create_wisp(saved, head, {head.scalp_triangles()[0], head.scalp_triangles()[1]});
        write_style("../heads/head.obj");
    }

    void write_style(const std::string& head_path)
    {
        saved.head.path = head_path;
        save_style(saved, style_file.string());
    }

    // What a front end does when a user edits the head file: same mesh, other bytes.
    void change_head_bytes() const { std::ofstream(head_file, std::ios::app) << "# edited\n"; }
};

template <class E, class F>
std::string message_of(F&& f)
{
    try
    {
        f();
    }
    catch (const E& e)
    {
        return e.what();
    }
    ADD_FAILURE() << "no exception of the expected type";
    return {};
}

} // namespace

TEST(ResolveHeadPath, ARelativePathIsRelativeToTheStyleFilesFolder)
{
    EXPECT_EQ(resolve_head_path("/a/styles/s.json", "../heads/h.obj"), fs::path("/a/heads/h.obj"));
    EXPECT_EQ(resolve_head_path("/a/styles/s.json", "h.obj"), fs::path("/a/styles/h.obj"));
    EXPECT_EQ(resolve_head_path("s.json", "h.obj"), fs::path("h.obj"));
    EXPECT_EQ(resolve_head_path("", "sub/./h.obj"), fs::path("sub/h.obj"));
}

TEST(ResolveHeadPath, AnAbsolutePathIsTakenAsItIsAndNoneStaysNone)
{
    EXPECT_EQ(resolve_head_path("/a/styles/s.json", "/b/h.obj"), fs::path("/b/h.obj"));
    EXPECT_EQ(resolve_head_path("/a/styles/s.json", ""), fs::path());
}

TEST_F(OpenStyleTest, ARelativeHeadPathIsFoundFromTheStyleFileWhateverTheWorkingDirectory)
{
    const fs::path cwd = fs::current_path();
    fs::current_path(dir.file("heads")); // "../heads/head.obj" from here would be wrong too
    const StyleOnHead opened = open_style(style_file);
    fs::current_path(cwd);
    EXPECT_TRUE(fs::equivalent(opened.head.source_path(), head_file));
    EXPECT_EQ(opened.doc.wisps, saved.wisps);
    EXPECT_EQ(opened.doc.head.path, "../heads/head.obj"); // as the file says
    EXPECT_FALSE(opened.head_reference_changed);
    EXPECT_EQ(opened.head.units(), saved.units);
}

TEST_F(OpenStyleTest, AnAbsoluteHeadPathIsUsedAsItIs)
{
    write_style(head_file.string());
    const StyleOnHead opened = open_style(style_file);
    EXPECT_EQ(opened.head.source_path(), head_file.string());
    EXPECT_FALSE(opened.head_reference_changed);
}

TEST_F(OpenStyleTest, AMissingHeadNamesTheStyleFileAndThePathTried)
{
    fs::rename(head_file, head_file.parent_path() / "moved.obj");
    const std::string tried = (head_file.parent_path() / "head.obj").lexically_normal().string();
    std::string path_of_error;
    const std::string message = message_of<HeadNotFoundException>([&] {
        try
        {
            open_style(style_file);
        }
        catch (const HeadNotFoundException& e)
        {
            path_of_error = e.head_path();
            throw;
        }
    });
    EXPECT_EQ(path_of_error, tried);
    EXPECT_EQ(message, style_file.string() + ": its head " + tried +
                           " was not found (moved, renamed or deleted?)");
    // load_style_head alone says the same.
    EXPECT_EQ(message_of<HeadNotFoundException>(
                  [&] { load_style_head(style_file, load_style(style_file.string())); }),
              message);
}

TEST_F(OpenStyleTest, AHeadGivenInsteadIsUsedAndTheDocumentRefersToIt)
{
    const fs::path located = fs::path(dir.file("elsewhere.obj"));
    fs::rename(head_file, located);
    StyleHeadOptions options;
    options.head_path = located.string();
    const StyleOnHead opened = open_style(style_file, options);
    EXPECT_EQ(opened.doc.wisps, saved.wisps);
    EXPECT_TRUE(opened.head_reference_changed);
    EXPECT_EQ(opened.doc.head.path, fs::absolute(located).lexically_normal().string());
    EXPECT_EQ(opened.doc.head.sha256, saved.head.sha256); // the same bytes
}

TEST_F(OpenStyleTest, AChangedHeadIsRefusedUnlessAcceptedThenTheDocumentRecordsItsHash)
{
    change_head_bytes();
    const std::string message = message_of<HeadChangedException>([&] { open_style(style_file); });
    EXPECT_NE(message.find(style_file.string() + ": its head "), std::string::npos) << message;
    EXPECT_NE(message.find("has changed since the style was made"), std::string::npos) << message;
    EXPECT_NE(message.find(saved.head.sha256), std::string::npos) << message;

    // A head given instead is checked as well: taking it as it is must be asked for.
    StyleHeadOptions located;
    located.head_path = head_file.string();
    EXPECT_THROW(open_style(style_file, located), HeadChangedException);

    StyleHeadOptions accept;
    accept.accept_changed_head = true;
    const StyleOnHead opened = open_style(style_file, accept);
    EXPECT_TRUE(opened.head_reference_changed);
    EXPECT_EQ(opened.doc.head.sha256, opened.head.content_hash());
    EXPECT_NE(opened.doc.head.sha256, saved.head.sha256);
    EXPECT_EQ(opened.doc.wisps, saved.wisps);
}

TEST_F(OpenStyleTest, AStyleNamingNoHeadOpensOnTheDefaultHeadOrIsRefused)
{
    write_style("");
    const std::string refused = message_of<InvalidInputException>([&] { open_style(style_file); });
    EXPECT_EQ(refused, style_file.string() + ": names no head; give one");

    StyleHeadOptions options;
    options.default_head_path = head_file.string();
    const StyleOnHead opened = open_style(style_file, options);
    EXPECT_EQ(opened.head.source_path(), head_file.string());
    EXPECT_FALSE(opened.head_reference_changed);
}

TEST_F(OpenStyleTest, AHeadThatCannotBeLoadedKeepsItsErrorTypeWithTheFilesInFront)
{
    test::write_file(head_file.string(), "v 0 0 0\nv 1 0 0\n"); // no faces
    saved.head.sha256.clear();                                  // not a hash question
    write_style("../heads/head.obj");
    const std::string message = message_of<MeshException>([&] { open_style(style_file); });
    const std::string head = head_file.lexically_normal().string();
    EXPECT_EQ(message.rfind(style_file.string() + " on head " + head + ": " + head, 0), 0u)
        << message;
}

TEST_F(OpenStyleTest, AStyleThatDoesNotFitItsHeadSaysWhichFilesAndWhichWisp)
{
    saved.wisps[0].triangles = {100000};
    write_style("../heads/head.obj");
    const std::string message = message_of<DocumentException>([&] { open_style(style_file); });
    EXPECT_EQ(message.rfind(style_file.string() + " on head ", 0), 0u) << message;
    EXPECT_NE(message.find("wisps[0]"), std::string::npos) << message;
    EXPECT_NE(message.find("out of range"), std::string::npos) << message;
}

TEST_F(OpenStyleTest, TheStylesScalpReplacesTheHeadsAndAScalpFileReplacesTheStyles)
{
    const Head plain = Head::load(head_file.string(), saved.units);
    const std::vector<std::uint32_t> all = plain.scalp_triangles();
    ASSERT_GT(all.size(), 3u);
    saved.scalp = {all[0], all[1], all[2]};
    write_style("../heads/head.obj");
    EXPECT_EQ(open_style(style_file).head.scalp_triangles(), saved.scalp);

    const std::string scalp_file = dir.file("scalp.txt");
    test::write_file(scalp_file, std::to_string(all[0]) + "\n" + std::to_string(all[1]) + "\n" +
                                     std::to_string(all[3]) + "\n");
    StyleHeadOptions options;
    options.scalp_path = scalp_file;
    const StyleOnHead opened = open_style(style_file, options);
    const std::vector<std::uint32_t> expected = {all[0], all[1], all[3]};
    EXPECT_EQ(opened.head.scalp_triangles(), expected);
    EXPECT_EQ(opened.doc.scalp, expected);
}

TEST_F(OpenStyleTest, HeadUnitsGivenApartMustBeTheStyles)
{
    StyleHeadOptions options;
    options.units = LengthUnit{"mm", 0.1};
    const std::string message =
        message_of<DocumentException>([&] { open_style(style_file, options); });
    EXPECT_NE(message.find("head.units"), std::string::npos) << message;
}

TEST_F(OpenStyleTest, TheSavedHeadPathStaysWhileItLeadsToTheHeadElseBecomesRelativeToTheStyle)
{
    EXPECT_EQ(head_path_to_save(style_file, "../heads/head.obj", head_file.string()),
              "../heads/head.obj");
    // Saved elsewhere in the same folder tree, the recorded path would lead nowhere: the head's
    // path from the new style's folder.
    const fs::path other = fs::path(dir.file("style.json"));
    EXPECT_EQ(head_path_to_save(other, "../heads/head.obj", head_file.string()), "heads/head.obj");
    EXPECT_EQ(head_path_to_save(other, "", head_file.string()), "heads/head.obj");
    // An absolute path of the head is written relative too, so that the folder can move.
    EXPECT_EQ(head_path_to_save(style_file, fs::absolute(head_file).string(), head_file.string()),
              "../heads/head.obj");
    // A style whose folder shares only the file system's root with the head: absolute.
    const fs::path at_root = fs::absolute(head_file).root_path() / "style.json";
    EXPECT_EQ(head_path_to_save(at_root, "", head_file.string()),
              fs::absolute(head_file).lexically_normal().string());
    // A head without a file keeps what the document says.
    EXPECT_EQ(head_path_to_save(other, "x.obj", ""), "x.obj");
}

TEST_F(OpenStyleTest, AStyleSavedWithTheWrittenHeadPathOpensAfterItsFolderMoves)
{
    // What a front end does on Save As: the head path head_path_to_save gives, then the folder
    // holding the styles and the heads is moved elsewhere.
    StyleDocument doc = saved;
    doc.head.path =
        head_path_to_save(style_file, fs::absolute(head_file).string(), head_file.string());
    ASSERT_EQ(doc.head.path, "../heads/head.obj");
    save_style(doc, style_file.string());
    const fs::path moved = fs::path(dir.file("moved"));
    fs::create_directories(moved);
    fs::rename(head_file.parent_path(), moved / "heads");
    fs::rename(style_file.parent_path(), moved / "styles");
    const StyleOnHead opened = open_style(moved / "styles" / "style.json");
    EXPECT_EQ(opened.doc.wisps, saved.wisps);
    EXPECT_FALSE(opened.head_reference_changed);
    EXPECT_TRUE(fs::equivalent(opened.head.source_path(), moved / "heads" / "head.obj"));
}
