// write_file_atomically / save_style: the old file or the new one, never a torn one; failures
// name the file and the reason and leave the target and the directory as they were; a process
// killed at random moments during saves always leaves a valid document behind.
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "hair/base/atomic_file.h"
#include "hair/base/errors.h"
#include "hair/style/style_document.h"
#include "hair/style/style_json.h"
#include "libhair/scratch_dir.h"

namespace fs = std::filesystem;

namespace {

std::string read_all(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

//! A fresh directory of the test's own under the system's temp directory.
class AtomicFileTest : public ::testing::Test
{
protected:
    void SetUp() override { dir_ = hair::test::fresh_test_dir("hair_atomic_"); }
    void TearDown() override { fs::remove_all(dir_); }

    //! Files in the directory other than `keep`.
    std::vector<std::string> others(const fs::path& keep) const
    {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(dir_))
            if (e.path() != keep)
                names.push_back(e.path().filename().string());
        return names;
    }

    fs::path dir_;
};

} // namespace

TEST_F(AtomicFileTest, WritesAndReplacesLeavingNoTemporaryFile)
{
    const fs::path p = dir_ / "style.json";
    hair::write_file_atomically(p.string(), "first");
    EXPECT_EQ(read_all(p), "first");
    hair::write_file_atomically(p.string(), std::string(100000, 'x'));
    EXPECT_EQ(read_all(p), std::string(100000, 'x'));
    hair::write_file_atomically(p.string(), "");
    EXPECT_EQ(read_all(p), "");
    EXPECT_TRUE(others(p).empty());
}

TEST_F(AtomicFileTest, KeepsThePermissionsOfTheFileItReplaces)
{
    const fs::path p = dir_ / "style.json";
    hair::write_file_atomically(p.string(), "a");
    ASSERT_EQ(::chmod(p.c_str(), 0640), 0);
    hair::write_file_atomically(p.string(), "b");
    struct stat st
    {};
    ASSERT_EQ(::stat(p.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 07777, 0640u);
}

TEST_F(AtomicFileTest, AMissingFolderIsAnIOExceptionNamingThePathAndTheReason)
{
    const fs::path p = dir_ / "gone" / "style.json";
    try
    {
        hair::write_file_atomically(p.string(), "x");
        FAIL() << "no exception";
    }
    catch (const hair::IOException& e)
    {
        const std::string m = e.what();
        EXPECT_NE(m.find(p.string()), std::string::npos) << m;
        EXPECT_NE(m.find("No such file or directory"), std::string::npos) << m;
    }
    const fs::path d = dir_ / "folder";
    fs::create_directories(d);
    EXPECT_THROW(hair::write_file_atomically(d.string(), "x"), hair::IOException);
    EXPECT_TRUE(fs::is_directory(d));
}

TEST_F(AtomicFileTest, AFullDiskLeavesTheOldFileAndNoTemporaryFile)
{
    // A file size limit makes write() fail as a full disk does (EFBIG instead of ENOSPC), in
    // this process only.
    const fs::path p = dir_ / "style.json";
    const std::string old(2000, 'o');
    hair::write_file_atomically(p.string(), old);
    rlimit saved{};
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
    auto* previous = std::signal(SIGXFSZ, SIG_IGN);
    rlimit small = saved;
    small.rlim_cur = 4096;
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
    std::string message;
    try
    {
        hair::write_file_atomically(p.string(), std::string(100000, 'n'));
    }
    catch (const hair::IOException& e)
    {
        message = e.what();
    }
    ::setrlimit(RLIMIT_FSIZE, &saved);
    std::signal(SIGXFSZ, previous);
    EXPECT_NE(message.find(p.string() + ": cannot write: File too large"), std::string::npos)
        << message;
    EXPECT_EQ(read_all(p), old);
    EXPECT_TRUE(others(p).empty());
}

TEST_F(AtomicFileTest, AStreamedFileReplacesTheTargetOnlyWhenCommitted)
{
    const fs::path p = dir_ / "export.obj";
    hair::write_file_atomically(p.string(), "old");
    {
        hair::AtomicFile file(p.string());
        file.write("new ");
        file.write("bytes");
        EXPECT_EQ(read_all(p), "old"); // nothing visible before the commit
        EXPECT_EQ(others(p).size(), 1u);
    } // destroyed without commit: abandoned
    EXPECT_EQ(read_all(p), "old");
    EXPECT_TRUE(others(p).empty());
    {
        hair::AtomicFile file(p.string());
        file.write("new ");
        file.write("bytes");
        file.commit();
        EXPECT_THROW(file.write("more"), hair::IOException); // closed by the commit
    }
    EXPECT_EQ(read_all(p), "new bytes");
    EXPECT_TRUE(others(p).empty());
    EXPECT_THROW(hair::AtomicFile((dir_ / "missing" / "x").string()), hair::IOException);
}

TEST_F(AtomicFileTest, SaveStyleRoundTripsThroughTheAtomicWrite)
{
    hair::StyleDocument doc;
    doc.name = "atomic";
    doc.seed = 42;
    const fs::path p = dir_ / "s.json";
    hair::save_style(doc, p.string());
    EXPECT_EQ(hair::load_style(p.string()), doc);
    EXPECT_TRUE(others(p).empty());
}

TEST_F(AtomicFileTest, KillingASaverAtRandomMomentsAlwaysLeavesAValidDocument)
{
    // Two large documents that differ; a child process saves them in turn as fast as it can and
    // is killed (SIGKILL) after a random delay, 150 times. After each kill the file on disk must
    // load, and be one of the two.
    hair::StyleDocument a = hair::load_style(HAIR_TEST_DATA_DIR "/styles/smooth_medium.json");
    hair::StyleDocument b = a;
    b.name = "other";
    b.seed = a.seed + 1;
    b.wisps.resize(b.wisps.size() / 2);
    const std::string textA = hair::serialize_style(a), textB = hair::serialize_style(b);
    const fs::path p = dir_ / "saved.json";
    hair::write_file_atomically(p.string(), textA);

    std::mt19937 rng(12345);
    std::uniform_int_distribution<int> delayUs(0, 20000);
    int killedMidWrite = 0;
    for (int round = 0; round < 150; ++round)
    {
        const pid_t child = ::fork();
        ASSERT_GE(child, 0);
        if (child == 0)
        {
            for (unsigned i = 0;; ++i)
                hair::write_file_atomically(p.string(), (i % 2) ? textB : textA);
        }
        ::usleep(static_cast<useconds_t>(delayUs(rng)));
        ::kill(child, SIGKILL);
        int status = 0;
        ::waitpid(child, &status, 0);
        ASSERT_TRUE(WIFSIGNALED(status));

        const std::string text = read_all(p);
        ASSERT_TRUE(text == textA || text == textB)
            << "round " << round << ": " << text.size() << " bytes";
        ASSERT_NO_THROW(hair::parse_style(text, p.string()));
        // A kill between create and rename leaves the child's temporary file: never the target.
        for (const std::string& name : others(p))
        {
            EXPECT_NE(name.find(".saving"), std::string::npos) << name;
            fs::remove(dir_ / name);
            ++killedMidWrite;
        }
    }
    std::printf("killed 150 savers; %d were caught between create and rename\n", killedMidWrite);
    EXPECT_GT(killedMidWrite, 0); // the kills did land inside saves
}
