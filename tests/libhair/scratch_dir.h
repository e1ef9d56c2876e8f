#pragma once
// A scratch folder of the running test's own, for tests that write files.

#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

namespace hair::test {

//! An empty folder `<temp>/<prefix><pid>_<test name>` (emptied if a crashed run left it).
inline std::filesystem::path fresh_test_dir(const std::string& prefix)
{
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() /
                         (prefix + std::to_string(::getpid()) + "_" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

} // namespace hair::test
