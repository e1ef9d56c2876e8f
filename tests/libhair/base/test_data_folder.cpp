// data_folder: $HAIR_STUDIO_DATA when set (an error naming it when it is not a folder), else the
// nearest <ancestor>/share/hairstudio/data of the binary, as installed and in the build tree.
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "hair/base/data_folder.h"
#include "hair/base/errors.h"
#include "libhair/scratch_dir.h"

namespace fs = std::filesystem;
using hair::data_folder;
using hair::data_folder_for;

namespace {

//! Sets or unsets HAIR_STUDIO_DATA for one test and restores it after.
class DataEnvironment
{
public:
    explicit DataEnvironment(const char* value)
    {
        if (const char* old = std::getenv("HAIR_STUDIO_DATA"))
            old_ = old;
        if (value)
            ::setenv("HAIR_STUDIO_DATA", value, 1);
        else
            ::unsetenv("HAIR_STUDIO_DATA");
    }
    ~DataEnvironment()
    {
        if (old_)
            ::setenv("HAIR_STUDIO_DATA", old_->c_str(), 1);
        else
            ::unsetenv("HAIR_STUDIO_DATA");
    }
    DataEnvironment(const DataEnvironment&) = delete;
    DataEnvironment& operator=(const DataEnvironment&) = delete;

private:
    std::optional<std::string> old_;
};

//! A fresh directory of the test's own under the system's temp directory.
class DataFolderTest : public ::testing::Test
{
protected:
    void SetUp() override { dir_ = hair::test::fresh_test_dir("hair_data_folder_"); }
    void TearDown() override { fs::remove_all(dir_); }

    //! Makes <prefix>/share/hairstudio/data and returns it.
    fs::path make_data(const fs::path& prefix) const
    {
        const fs::path data = prefix / hair::data_folder_below_prefix;
        fs::create_directories(data);
        return data;
    }

    fs::path dir_;
};

//! The exception's message, or "" when `f` does not throw an IOException.
template <class F>
std::string io_error(F f)
{
    try
    {
        f();
    }
    catch (const hair::IOException& e)
    {
        return e.what();
    }
    return "";
}

} // namespace

TEST_F(DataFolderTest, HairStudioDataWinsOverTheInstalledFolder)
{
    make_data(dir_ / "prefix");
    const fs::path mine = dir_ / "my data";
    fs::create_directories(mine);
    const DataEnvironment env(mine.c_str());
    EXPECT_EQ(data_folder_for(dir_ / "prefix" / "bin" / "hairgen"), mine);
    EXPECT_EQ(data_folder(), mine);
}

TEST_F(DataFolderTest, HairStudioDataThatIsNotAFolderIsAnErrorNamingIt)
{
    const fs::path missing = dir_ / "missing";
    const fs::path file = dir_ / "file";
    std::FILE* f = std::fopen(file.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fclose(f);
    make_data(dir_ / "prefix"); // not used instead: a wrong setting is reported, not ignored
    for (const fs::path& value : {missing, file})
    {
        const DataEnvironment env(value.c_str());
        const std::string message =
            io_error([&] { data_folder_for(dir_ / "prefix" / "bin" / "hairgen"); });
        EXPECT_NE(message.find("HAIR_STUDIO_DATA=" + value.string()), std::string::npos) << message;
        EXPECT_NE(io_error([] { data_folder(); }), "");
    }
}

TEST_F(DataFolderTest, AnEmptyHairStudioDataIsUnset)
{
    const fs::path data = make_data(dir_ / "prefix");
    const DataEnvironment env("");
    EXPECT_EQ(data_folder_for(dir_ / "prefix" / "bin" / "hairgen"), data);
}

TEST_F(DataFolderTest, FoundBelowTheInstallPrefixOfTheBinary)
{
    const DataEnvironment env(nullptr);
    const fs::path data = make_data(dir_ / "prefix");
    EXPECT_EQ(data_folder_for(dir_ / "prefix" / "bin" / "hairgen"), data);
    // A shared object deeper in the prefix (the Python module) finds the same folder.
    EXPECT_EQ(data_folder_for(dir_ / "prefix" / "lib" / "python3" / "dist-packages" / "hs.so"),
              data);
    // A relative binary path is taken from the working directory; ".." is resolved first.
    EXPECT_EQ(data_folder_for(dir_ / "prefix" / "bin" / ".." / "bin" / "hairgen"), data);
}

TEST_F(DataFolderTest, TheNearestPrefixWins)
{
    const DataEnvironment env(nullptr);
    make_data(dir_);
    const fs::path nearer = make_data(dir_ / "build" / "dev");
    EXPECT_EQ(data_folder_for(dir_ / "build" / "dev" / "tests" / "app" / "test_x"), nearer);
    EXPECT_EQ(data_folder_for(dir_ / "elsewhere" / "bin" / "hairgen"),
              dir_ / hair::data_folder_below_prefix);
}

TEST_F(DataFolderTest, NoneFoundIsAnErrorNamingTheBinaryAndTheVariable)
{
    const DataEnvironment env(nullptr);
    const fs::path binary = dir_ / "prefix" / "bin" / "hairgen";
    const std::string message = io_error([&] { data_folder_for(binary); });
    EXPECT_NE(message.find(binary.string()), std::string::npos) << message;
    EXPECT_NE(message.find("share/hairstudio/data"), std::string::npos) << message;
    EXPECT_NE(message.find("HAIR_STUDIO_DATA"), std::string::npos) << message;
}

TEST(DataFolder, TheTestProgramFindsTheBuildTreesDataFolder)
{
    const DataEnvironment env(nullptr);
    // build/<preset>/share/hairstudio/data, the build's link to the sources' data/.
    const fs::path found = data_folder();
    EXPECT_EQ(found.filename(), "data");
    EXPECT_TRUE(fs::equivalent(found, HAIR_TEST_DATA_DIR)) << found;
    EXPECT_TRUE(fs::exists(found / "mannequin_head.obj"));
}
