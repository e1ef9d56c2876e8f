// FileTransaction: the outputs of one command appear together or not at all. A writer that
// fails, a full disk, a missing folder or a rename that fails half-way leave every target as it
// was and no staging folder behind; messages name the targets, not the staging files.
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hair/base/atomic_file.h"
#include "hair/base/errors.h"
#include "hair/base/file_transaction.h"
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

void put(const fs::path& p, const std::string& bytes)
{
    std::ofstream(p, std::ios::binary) << bytes;
}

class FileTransactionTest : public ::testing::Test
{
protected:
    void SetUp() override { dir_ = hair::test::fresh_test_dir("hair_transaction_"); }
    void TearDown() override { fs::remove_all(dir_); }

    //! The names in the test's folder (staging folders included), sorted.
    std::vector<std::string> names() const
    {
        std::vector<std::string> result;
        for (const auto& e : fs::directory_iterator(dir_))
            result.push_back(e.path().filename().string());
        std::sort(result.begin(), result.end());
        return result;
    }

    fs::path dir_;
};

} // namespace

TEST_F(FileTransactionTest, CommitPutsEveryOutputAndItsSidecarInPlaceSidecarsFirst)
{
    const fs::path a = dir_ / "a.hair", b = dir_ / "b.csv";
    put(a, "old a");
    ASSERT_EQ(::chmod(a.c_str(), 0640), 0);
    hair::FileTransaction t;
    t.write(a.string(), [](const std::string& staged) {
        hair::write_file_atomically(staged, "new a");
        hair::write_file_atomically(staged + ".provenance.json", "record of a");
    });
    t.write(b.string(),
            [](const std::string& staged) { hair::write_file_atomically(staged, "new b"); });
    // Nothing is in place before the commit; the staging folder is beside the targets.
    EXPECT_EQ(read_all(a), "old a");
    EXPECT_FALSE(fs::exists(b));
    ASSERT_EQ(names().size(), 2u);
    EXPECT_EQ(names()[0].rfind(".hair-staging-", 0), 0u);
    t.commit();
    EXPECT_EQ(read_all(a), "new a");
    EXPECT_EQ(read_all(dir_ / "a.hair.provenance.json"), "record of a");
    EXPECT_EQ(read_all(b), "new b");
    struct stat st
    {};
    ASSERT_EQ(::stat(a.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 07777, 0640u);
    EXPECT_EQ(names(), (std::vector<std::string>{"a.hair", "a.hair.provenance.json", "b.csv"}));
    EXPECT_EQ(t.committed(), (std::vector<std::string>{(dir_ / "a.hair.provenance.json").string(),
                                                       a.string(), b.string()}));
}

TEST_F(FileTransactionTest, AWriterThatFailsLeavesThePreviousFilesAndNoNewOne)
{
    const fs::path a = dir_ / "a.hair", b = dir_ / "b.hair";
    put(a, "old a");
    std::string message;
    try
    {
        hair::FileTransaction t;
        t.write(a.string(),
                [](const std::string& staged) { hair::write_file_atomically(staged, "new a"); });
        t.write(b.string(), [](const std::string& staged) {
            hair::write_file_atomically(staged, "half");
            throw hair::IOException(staged + ": cannot write: No space left on device");
        });
        t.commit();
    }
    catch (const hair::IOException& e)
    {
        message = e.what();
    }
    // The message names the target the user asked for, not the staging file.
    EXPECT_EQ(message, b.string() + ": cannot write: No space left on device");
    EXPECT_EQ(read_all(a), "old a");
    EXPECT_EQ(names(), (std::vector<std::string>{"a.hair"}));
}

TEST_F(FileTransactionTest, AFullDiskDuringTheSecondOutputLeavesBothTargetsAsTheyWere)
{
    const fs::path a = dir_ / "a.hair", b = dir_ / "b.hair";
    put(a, "old a");
    put(b, "old b");
    rlimit saved{};
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
    auto* previous = std::signal(SIGXFSZ, SIG_IGN);
    rlimit small = saved;
    small.rlim_cur = 4096;
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
    std::string message;
    try
    {
        hair::FileTransaction t;
        t.write(a.string(),
                [](const std::string& staged) { hair::write_file_atomically(staged, "new a"); });
        t.write(b.string(), [](const std::string& staged) {
            hair::write_file_atomically(staged, std::string(100000, 'n'));
        });
        t.commit();
    }
    catch (const hair::IOException& e)
    {
        message = e.what();
    }
    ::setrlimit(RLIMIT_FSIZE, &saved);
    std::signal(SIGXFSZ, previous);
    EXPECT_EQ(message, b.string() + ": cannot write: File too large");
    EXPECT_EQ(read_all(a), "old a");
    EXPECT_EQ(read_all(b), "old b");
    EXPECT_EQ(names(), (std::vector<std::string>{"a.hair", "b.hair"}));
}

TEST_F(FileTransactionTest, AMissingFolderIsRefusedWhenStagedBeforeAnythingIsWritten)
{
    const fs::path a = dir_ / "a.hair", gone = dir_ / "gone" / "b.hair";
    hair::FileTransaction t;
    t.stage(a.string());
    try
    {
        t.stage(gone.string());
        FAIL() << "no exception";
    }
    catch (const hair::IOException& e)
    {
        EXPECT_EQ(std::string(e.what()), gone.string() + ": cannot write into " +
                                             (dir_ / "gone").string() +
                                             ": No such file or directory");
    }
    EXPECT_THROW(t.stage(dir_.string()), hair::IOException); // a directory
}

TEST_F(FileTransactionTest, ARenameThatFailsHalfWayPutsTheReplacedTargetsBack)
{
    const fs::path a = dir_ / "a.hair", b = dir_ / "b.hair", c = dir_ / "c.hair";
    put(a, "old a");
    hair::FileTransaction t;
    for (const fs::path& p : {a, b, c})
        t.write(p.string(),
                [](const std::string& staged) { hair::write_file_atomically(staged, "new"); });
    // c becomes a folder after it was staged: its rename, the last, fails after a and b were
    // replaced, and both must be undone.
    fs::create_directories(c);
    put(c / "inside", "x");
    try
    {
        t.commit();
        FAIL() << "no exception";
    }
    catch (const hair::IOException& e)
    {
        const std::string m = e.what();
        EXPECT_EQ(m.rfind(c.string() + ": cannot replace the file: Is a directory", 0), 0u) << m;
        EXPECT_NE(m.find("none of the 3 outputs was written"), std::string::npos) << m;
    }
    EXPECT_EQ(read_all(a), "old a");
    EXPECT_FALSE(fs::exists(b));
    EXPECT_TRUE(fs::is_directory(c));
    EXPECT_EQ(names(), (std::vector<std::string>{"a.hair", "c.hair"}));
}

TEST_F(FileTransactionTest, OneFileStagedTwiceUnderAnyNameIsRefused)
{
    fs::create_directories(dir_ / "sub");
    const fs::path a = dir_ / "a.hair";
    put(a, "old");
    fs::create_symlink(a, dir_ / "link.hair");
    hair::FileTransaction t;
    const std::string staged = t.stage(a.string());
    EXPECT_EQ(t.stage(a.string()), staged);
    EXPECT_THROW(t.stage((dir_ / "sub" / ".." / "a.hair").string()), hair::InvalidInputException);
    EXPECT_THROW(t.stage((dir_ / "link.hair").string()), hair::InvalidInputException);
    EXPECT_NO_THROW(t.stage((dir_ / "b.hair").string()));
}

TEST_F(FileTransactionTest, ATransactionNeverCommittedLeavesNothing)
{
    {
        hair::FileTransaction t;
        t.write((dir_ / "a.hair").string(),
                [](const std::string& staged) { hair::write_file_atomically(staged, "new"); });
    }
    EXPECT_TRUE(names().empty());
}
