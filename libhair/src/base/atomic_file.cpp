#include "hair/base/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hair/base/errors.h"

namespace hair {

namespace {

std::string reason(int error)
{
    return std::strerror(error);
}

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

AtomicFile::AtomicFile(std::string path) : path_(std::move(path))
{
    namespace fs = std::filesystem;
    const fs::path target(path_);
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");

    // The mode the new file gets: the old file's, else what a plain create would give.
    mode_t mode = 0666 & ~current_umask();
    struct stat existing
    {};
    if (::stat(path_.c_str(), &existing) == 0)
    {
        if (S_ISDIR(existing.st_mode))
            throw IOException(path_ + ": is a directory");
        mode = existing.st_mode & 07777;
    }
    mode_ = mode;

    // A name of our own: O_EXCL refuses one that exists (another save, a leftover).
    std::random_device entropy;
    for (int attempt = 0; attempt < 16 && fd_ < 0; ++attempt)
    {
        temp_ = path_ + "." + std::to_string(entropy()) + ".saving";
        fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
        if (fd_ < 0 && errno != EEXIST)
            throw IOException(path_ + ": cannot create a temporary file in " + dir.string() + ": " +
                              reason(errno));
    }
    if (fd_ < 0)
        throw IOException(path_ + ": cannot create a temporary file in " + dir.string());
}

AtomicFile::~AtomicFile()
{
    if (fd_ >= 0)
        ::close(fd_);
    if (!committed_)
        ::unlink(temp_.c_str());
}

void AtomicFile::fail(const std::string& step, int error)
{
    if (fd_ >= 0)
    {
        ::close(fd_);
        fd_ = -1;
    }
    ::unlink(temp_.c_str());
    throw IOException(path_ + ": " + step + ": " + reason(error));
}

void AtomicFile::write(std::string_view bytes)
{
    if (fd_ < 0)
        throw IOException(path_ + ": cannot write: the file is closed");
    if (const int error = write_all(fd_, bytes))
        fail("cannot write", error);
}

void AtomicFile::commit()
{
    if (fd_ < 0)
        throw IOException(path_ + ": cannot write: the file is closed");
    if (::fchmod(fd_, static_cast<mode_t>(mode_)) != 0)
        fail("cannot set the file's permissions", errno);
    if (::fsync(fd_) != 0)
        fail("cannot flush to disk", errno);
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0)
        fail("cannot close", errno);
    if (::rename(temp_.c_str(), path_.c_str()) != 0)
        fail("cannot replace the file", errno);
    committed_ = true;

    // Make the rename durable. A filesystem that cannot sync directories (some network ones)
    // has still renamed the file: not an error.
    namespace fs = std::filesystem;
    const fs::path target(path_);
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    Descriptor directory;
    directory.fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (directory.fd >= 0)
        ::fsync(directory.fd);
}

void write_file_atomically(const std::string& path, std::string_view bytes)
{
    AtomicFile file(path);
    file.write(bytes);
    file.commit();
}

} // namespace hair
