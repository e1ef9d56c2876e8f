#include "atomic_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "errors.h"

namespace hair {

namespace {

std::string reason(int error) { return std::strerror(error); }

//! Closes a descriptor on scope exit unless released.
struct Descriptor
{
    int fd{-1};
    ~Descriptor()
    {
        if (fd >= 0)
            ::close(fd);
    }
};

//! Writes all of `bytes`, retrying short writes and EINTR. Returns 0 or the errno.
int write_all(int fd, std::string_view bytes)
{
    const char* p = bytes.data();
    std::size_t left = bytes.size();
    while (left > 0)
    {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0)
        {
            if (errno == EINTR)
                continue;
            return errno;
        }
        p += n;
        left -= static_cast<std::size_t>(n);
    }
    return 0;
}

mode_t current_umask()
{
    const mode_t mask = ::umask(0);
    ::umask(mask);
    return mask;
}

} // namespace

void write_file_atomically(const std::string& path, std::string_view bytes)
{
    namespace fs = std::filesystem;
    const fs::path target(path);
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");

    // The mode the new file gets: the old file's, else what a plain create would give.
    mode_t mode = 0666 & ~current_umask();
    struct stat existing{};
    if (::stat(path.c_str(), &existing) == 0)
    {
        if (S_ISDIR(existing.st_mode))
            throw IOException(path + ": is a directory");
        mode = existing.st_mode & 07777;
    }

    // A name of our own: O_EXCL refuses one that exists (another save, a leftover).
    std::random_device entropy;
    std::string temp;
    Descriptor file;
    for (int attempt = 0; attempt < 16 && file.fd < 0; ++attempt)
    {
        temp = path + "." + std::to_string(entropy()) + ".saving";
        file.fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
        if (file.fd < 0 && errno != EEXIST)
            throw IOException(path + ": cannot create a temporary file in " + dir.string() + ": " +
                              reason(errno));
    }
    if (file.fd < 0)
        throw IOException(path + ": cannot create a temporary file in " + dir.string());

    const auto fail = [&](const std::string& step, int error) {
        if (file.fd >= 0)
        {
            ::close(file.fd);
            file.fd = -1;
        }
        ::unlink(temp.c_str());
        throw IOException(path + ": " + step + ": " + reason(error));
    };
    if (const int error = write_all(file.fd, bytes))
        fail("cannot write", error);
    if (::fchmod(file.fd, mode) != 0)
        fail("cannot set the file's permissions", errno);
    if (::fsync(file.fd) != 0)
        fail("cannot flush to disk", errno);
    const int fd = file.fd;
    file.fd = -1;
    if (::close(fd) != 0)
        fail("cannot close", errno);
    if (::rename(temp.c_str(), path.c_str()) != 0)
        fail("cannot replace the file", errno);

    // Make the rename durable. A filesystem that cannot sync directories (some network ones)
    // has still renamed the file: not an error.
    Descriptor directory;
    directory.fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (directory.fd >= 0)
        ::fsync(directory.fd);
}

} // namespace hair
