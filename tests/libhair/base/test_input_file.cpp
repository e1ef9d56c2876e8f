// Every libhair reader against the inputs that cannot be committed to tests/catalogue/: a FIFO
// (which blocked the style reader forever), a character device (/dev/zero grew it to 6.6 GB), a
// directory, a symlink loop and a dangling symlink (both reported as "file not found"), and 2 GiB
// sparse files (37-53 s and 8.4 GB as an OBJ head before). They are made at run time in a
// temporary folder; a sparse file takes no disk space.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <sys/stat.h>

#include "hair/base/errors.h"
#include "hair/base/input_file.h"
#include "hair/experiments/provenance_embedding.h"
#include "hair/head/head.h"
#include "hair/head/mesh_io.h"
#include "hair/io/hair_import.h"
#include "hair/style/style_json.h"

namespace fs = std::filesystem;
using namespace hair;

namespace {

struct Reader
{
    const char* name;
    const char* extension; // what the reader dispatches on
    std::function<void(const std::string&)> read;
    const char* on_sparse; // what it says about 2 GiB of NUL bytes
};

const std::vector<Reader>& readers()
{
    static const std::vector<Reader> all = {
        {"mesh OBJ", ".obj", [](const std::string& p) { load_mesh(p); },
         "NUL byte at line 1 (byte 0)"},
        {"mesh OFF", ".off", [](const std::string& p) { load_mesh(p); },
         "NUL byte at line 1 (byte 0)"},
        {"mesh PLY", ".ply", [](const std::string& p) { load_mesh(p); },
         "not a PLY file (no 'ply' on the first line)"},
        {"mesh STL", ".stl", [](const std::string& p) { load_mesh(p); },
         "no triangles (its binary STL header declares 0)"},
        {"style", ".json", [](const std::string& p) { load_style(p); },
         "NUL byte at line 1 (byte 0)"},
        {"hair HAIR", ".hair", [](const std::string& p) { read_hair(p); },
         "signature is not 'HAIR'"},
        {"hair USC .data", ".data", [](const std::string& p) { read_hair(p); },
         "trailing bytes after the last of 0 strands"},
        {"hair TressFX", ".tfx", [](const std::string& p) { read_hair(p); },
         "is not a TressFX 3 or 4 file"},
        {"hair OBJ", ".obj", [](const std::string& p) { read_hair(p); },
         "NUL byte at line 1 (byte 0)"},
        {"hair USDA", ".usda", [](const std::string& p) { read_hair(p); }, "not a USD ASCII file"},
        {"provenance record", ".provenance.json", [](const std::string& p) { read_provenance(p); },
         "NUL byte at line 1 (byte 0)"},
        {"scalp index list", ".txt", [](const std::string& p) { read_index_list(p); },
         "NUL byte at line 1 (byte 0)"},
    };
    return all;
}

class TempFolder
{
public:
    TempFolder()
    {
        const auto tick = std::chrono::steady_clock::now().time_since_epoch().count();
        path_ = fs::temp_directory_path() / ("hair_input_file_" + std::to_string(tick));
        fs::create_directories(path_);
    }
    ~TempFolder()
    {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    TempFolder(const TempFolder&) = delete;
    TempFolder& operator=(const TempFolder&) = delete;

    std::string file(const std::string& name) const { return (path_ / name).string(); }

private:
    fs::path path_;
};

// The message of what `reader` throws on `path`; a failure when it throws nothing.
std::string refusal(const Reader& reader, const std::string& path)
{
    try
    {
        reader.read(path);
    }
    catch (const HairError& e)
    {
        return e.what();
    }
    ADD_FAILURE() << reader.name << " read " << path << " without an error";
    return {};
}

// A `size`-byte sparse file that starts with `first` (NUL bytes after it).
void sparse_file(const std::string& path, const std::string& first, std::uint64_t size)
{
    {
        std::ofstream out(path, std::ios::binary);
        out << first;
    }
    fs::resize_file(path, size);
}

std::uint64_t status_kib(const char* field)
{
    std::ifstream status("/proc/self/status");
    std::string key;
    while (status >> key)
    {
        std::uint64_t value = 0;
        if (key == field && status >> value)
            return value;
        status.ignore(1 << 12, '\n');
    }
    return 0;
}

// The growth of the resident set while `f` runs, in bytes: its peak (VmHWM, reset before f
// through /proc/self/clear_refs) less what was resident before. Nullopt where the kernel does not
// allow the reset.
std::optional<std::uint64_t> peak_growth(const std::function<void()>& f)
{
    {
        std::ofstream clear("/proc/self/clear_refs");
        clear << "5";
        clear.flush();
        if (!clear)
        {
            f();
            return std::nullopt;
        }
    }
    const std::uint64_t before = status_kib("VmRSS:");
    f();
    const std::uint64_t peak = status_kib("VmHWM:");
    return peak > before ? (peak - before) * 1024 : 0;
}

// 8 KiB of valid text (more than the first bytes a reader looks at), then `line` again:
// "v 0 0 0\n" gives 1024 lines.
std::string clean_start(const std::string& first, const std::string& line)
{
    std::string text = first;
    while (text.size() < 8192)
        text += line;
    return text;
}

constexpr std::uint64_t two_gib = std::uint64_t{2} << 30;
// Generous for a Debug or sanitizer build; a Release hairgen takes about 10 ms (reliability.md).
constexpr double max_seconds = 5.0;
constexpr std::uint64_t max_growth = 100u << 20;

// Runs `reader` on `path`, expecting a refusal holding `expected`, within max_seconds and
// max_growth of resident memory.
void expect_quick_refusal(const Reader& reader, const std::string& path,
                          const std::string& expected)
{
    SCOPED_TRACE(std::string(reader.name) + " on " + path);
    std::string message;
    const auto start = std::chrono::steady_clock::now();
    const std::optional<std::uint64_t> growth =
        peak_growth([&] { message = refusal(reader, path); });
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_NE(message.find(expected), std::string::npos) << message;
    EXPECT_NE(message.find(path), std::string::npos) << "names the file: " << message;
    EXPECT_LT(seconds, max_seconds);
    if (growth)
    {
        EXPECT_LT(*growth, max_growth) << "resident memory grew by " << *growth << " bytes";
    }
}

} // namespace

TEST(InputFile, EveryReaderRefusesAFifoBeforeOpeningIt)
{
    const TempFolder dir;
    for (const Reader& r : readers())
    {
        const std::string path = dir.file(std::string("fifo") + r.extension);
        ASSERT_EQ(mkfifo(path.c_str(), 0600), 0) << path;
        // Opening it would block until a writer came: the test would hang, not fail.
        EXPECT_NE(refusal(r, path).find(path + ": not a regular file (a FIFO)"), std::string::npos)
            << r.name;
        fs::remove(path);
    }
}

TEST(InputFile, EveryReaderRefusesACharacterDevice)
{
    if (!fs::is_character_file("/dev/zero"))
        GTEST_SKIP() << "no /dev/zero";
    const TempFolder dir;
    for (const Reader& r : readers())
    {
        // Through a symlink: the readers dispatch on the extension.
        const std::string path = dir.file(std::string("zero") + r.extension);
        fs::create_symlink("/dev/zero", path);
        expect_quick_refusal(r, path, ": not a regular file (a character device)");
        fs::remove(path);
    }
}

TEST(InputFile, EveryReaderRefusesADirectory)
{
    const TempFolder dir;
    for (const Reader& r : readers())
    {
        const std::string path = dir.file(std::string("folder") + r.extension);
        fs::create_directory(path);
        EXPECT_NE(refusal(r, path).find(path + ": not a regular file (a directory)"),
                  std::string::npos)
            << r.name;
        fs::remove(path);
    }
}

TEST(InputFile, EveryReaderNamesASymlinkLoopAsOne)
{
    const TempFolder dir;
    for (const Reader& r : readers())
    {
        const std::string a = dir.file(std::string("a") + r.extension);
        const std::string b = dir.file(std::string("b") + r.extension);
        fs::create_symlink(b, a);
        fs::create_symlink(a, b);
        const std::string message = refusal(r, a);
        EXPECT_NE(message.find(a + ": a symlink loop (too many levels of symbolic links)"),
                  std::string::npos)
            << r.name << ": " << message;
        fs::remove(a);
        fs::remove(b);
    }
}

TEST(InputFile, EveryReaderNamesADanglingSymlinkAndAMissingFile)
{
    const TempFolder dir;
    for (const Reader& r : readers())
    {
        const std::string missing = dir.file(std::string("missing") + r.extension);
        const std::string link = dir.file(std::string("link") + r.extension);
        fs::create_symlink(missing, link);
        EXPECT_NE(refusal(r, link).find(link + ": a dangling symlink to " + missing),
                  std::string::npos)
            << r.name;
        EXPECT_NE(refusal(r, missing).find(missing + ": file not found"), std::string::npos)
            << r.name;
        fs::remove(link);
    }
}

TEST(InputFile, EveryReaderRefusesA2GiBSparseFileFromItsFirstBytes)
{
    const TempFolder dir;
    for (const Reader& r : readers())
    {
        const std::string path = dir.file(std::string("sparse") + r.extension);
        sparse_file(path, "", two_gib);
        expect_quick_refusal(r, path, r.on_sparse);
        fs::remove(path);
    }
}

TEST(InputFile, TextReadersRefuseA2GiBFileWithAValidStartFromItsSize)
{
    const TempFolder dir;
    const auto by_name = [](const std::string& name) {
        for (const Reader& r : readers())
            if (r.name == name)
                return r;
        throw std::runtime_error("no reader " + name);
    };
    const struct
    {
        const char* reader;
        const char* first;
        const char* line;
        const char* expected;
    } cases[] = {
        {"mesh OBJ", "", "v 0 0 0\n",
         "2.00 GiB OBJ mesh file; reading it would take up to 48.0 GiB of memory (24 bytes per "
         "byte of file), over the memory budget of 4.00 GiB"},
        {"style", "{\n", " \n", "2.00 GiB style file; reading it would take up to 6.00 GiB"},
        {"hair OBJ", "", "v 0 0 0\n",
         "2.00 GiB OBJ hair file; reading it would take up to 12.0 GiB"},
        {"hair USDA", "#usda 1.0\n", "\n", "2.00 GiB USDA hair file"},
        {"provenance record", "{\n", " \n", "2.00 GiB provenance file"},
    };
    for (const auto& c : cases)
    {
        const Reader r = by_name(c.reader);
        const std::string path = dir.file(std::string("started") + r.extension);
        sparse_file(path, clean_start(c.first, c.line), two_gib);
        expect_quick_refusal(r, path, c.expected);
        fs::remove(path);
    }
}

TEST(InputFile, AFileWithinTheBudgetIsRefusedAtItsFirstNulWithoutBeingReadWhole)
{
    // 150 MiB fits the budget (24 x 150 MiB < 4 GiB for an OBJ mesh): it is read, chunk by chunk,
    // and refused at the chunk that holds its first NUL, not after all of it is in memory.
    const TempFolder dir;
    for (const Reader& r : readers())
    {
        const std::string name = r.name;
        if (name != "mesh OBJ" && name != "style" && name != "hair OBJ")
            continue;
        const std::string path = dir.file(std::string("within") + r.extension);
        const bool style = name == "style";
        sparse_file(path, style ? clean_start("{\n", " \n") : clean_start("", "v 0 0 0\n"),
                    std::uint64_t{150} << 20);
        expect_quick_refusal(r, path,
                             style ? "NUL byte at line 4097 (byte 8192)"
                                   : "NUL byte at line 1025 (byte 8192)");
        fs::remove(path);
    }
}

TEST(InputFile, ABinaryStlWithMoreThan64KiBOfPaddingIsRefusedFromItsHeader)
{
    const TempFolder dir;
    const std::string path = dir.file("padded.stl");
    std::string header(84, '\0');
    header[80] = 1; // one triangle: 134 bytes
    sparse_file(path, header, two_gib);
    const Reader stl{"mesh STL", ".stl", [](const std::string& p) { load_mesh(p); }, ""};
    expect_quick_refusal(stl, path,
                         "binary STL header declares 1 triangles (134 bytes) but the file has " +
                             std::to_string(two_gib) + " bytes");
}

TEST(InputFile, ReadBudgetRefusalGivesTheEstimate)
{
    const TempFolder dir;
    const std::string path = dir.file("small.txt");
    sparse_file(path, "abc", 1000);
    try
    {
        check_read_budget(path, 1000, {"test", 8, 4000, true});
        FAIL() << "within budget";
    }
    catch (const IOException& e)
    {
        EXPECT_STREQ(e.what(),
                     (path + ": 1000 bytes test file; reading it would take up to 7.81 KiB "
                             "of memory (8 bytes per byte of file), over the memory "
                             "budget of 3.91 KiB")
                         .c_str());
    }
    EXPECT_NO_THROW(check_read_budget(path, 500, {"test", 8, 4000, true}));
}

TEST(InputFile, NulByteIsNamedByLineAndOffset)
{
    const std::string text("a\nb\n\nc\0d", 8);
    try
    {
        check_no_nul("f.txt", text, 100, 7);
        FAIL() << "no NUL found";
    }
    catch (const FormatException& e)
    {
        EXPECT_STREQ(e.what(), "f.txt: NUL byte at line 10 (byte 106): not a text file");
    }
    EXPECT_NO_THROW(check_no_nul("f.txt", "no nul here"));
}

TEST(InputFile, ReadFileBoundedReadsAFileLargerThanOneChunkWhole)
{
    const TempFolder dir;
    const std::string path = dir.file("text.txt");
    std::string text;
    for (int i = 0; text.size() < (3u << 20); ++i)
        text += "line " + std::to_string(i) + "\n";
    {
        std::ofstream out(path, std::ios::binary);
        out << text;
    }
    EXPECT_EQ(read_file_bounded(path, {"test", 1, default_memory_budget_bytes, true}), text);
    EXPECT_EQ(read_file_prefix(path, 10), text.substr(0, 10));
    EXPECT_EQ(regular_file_size(path), text.size());
    // A NUL in the third chunk is found there, its line counted across the chunks before it.
    std::string with_nul = text;
    const std::size_t at = (2u << 20) + 17;
    with_nul[at] = '\0';
    {
        std::ofstream out(path, std::ios::binary);
        out << with_nul;
    }
    const auto line = 1 + std::count(with_nul.begin(), with_nul.begin() + at, '\n');
    try
    {
        read_file_bounded(path, {"test", 1, default_memory_budget_bytes, true});
        FAIL() << "NUL not found";
    }
    catch (const FormatException& e)
    {
        EXPECT_NE(std::string(e.what()).find("NUL byte at line " + std::to_string(line) +
                                             " (byte " + std::to_string(at) + ")"),
                  std::string::npos)
            << e.what();
    }
    // Binary readers take NUL bytes.
    EXPECT_EQ(read_file_bytes_bounded(path, {"test", 1, default_memory_budget_bytes, false}).size(),
              with_nul.size());
}
