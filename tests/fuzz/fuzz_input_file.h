#pragma once

// The loaders read files by path (the extension picks the format): each fuzz input is written to
// one scratch file per process, on /dev/shm when there is one, and read back by the loader.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

namespace hair::fuzz {

//! The scratch path for this process: `<dir>/hair_fuzz_<pid><extension>`.
inline const std::string& input_path(const char* extension)
{
    static const std::string path = [&] {
        const std::filesystem::path dir = std::filesystem::is_directory("/dev/shm")
                                              ? "/dev/shm"
                                              : std::filesystem::temp_directory_path();
        return (dir / ("hair_fuzz_" + std::to_string(::getpid()) + extension)).string();
    }();
    return path;
}

//! Writes `size` bytes to the scratch file; aborts when it cannot (not a finding of the loader).
inline const std::string& write_input(const std::uint8_t* data, std::size_t size,
                                      const char* extension)
{
    const std::string& path = input_path(extension);
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f || (size > 0 && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0)
    {
        std::perror(path.c_str());
        std::abort();
    }
    return path;
}

//! A broken invariant in what a loader accepted: a finding, reported as a crash.
#define HAIR_FUZZ_CHECK(condition)                                                                 \
    do                                                                                             \
    {                                                                                              \
        if (!(condition))                                                                          \
        {                                                                                          \
            std::fprintf(stderr, "%s:%d: invariant broken: %s\n", __FILE__, __LINE__, #condition); \
            std::abort();                                                                          \
        }                                                                                          \
    } while (0)

} // namespace hair::fuzz
