#pragma once

#include <string>
#include <string_view>

namespace hair {

//! Replaces the file at `path` with `bytes` so that a crash, a kill or a power cut at any moment
//! leaves either the old file or the new one, never a torn one:
//!  1. the bytes go to a new, uniquely named temporary file beside the target
//!     (`<path>.<random>.saving`, same directory, so the rename below stays on one filesystem);
//!  2. the temporary file is flushed to the disk (fsync) and closed;
//!  3. it is renamed over the target (atomic on POSIX filesystems);
//!  4. the directory is flushed, so that the rename itself is durable.
//! The new file keeps the permission bits of the file it replaces (new files get 0666 less the
//! umask, as an ordinary create would). On any failure the temporary file is removed and the
//! target is left untouched.
//! \throw IOException naming `path`, the step that failed and the system's reason (e.g. "No
//! space left on device", "Permission denied", "No such file or directory").
void write_file_atomically(const std::string& path, std::string_view bytes);

//! The same replacement for a file written piece by piece (large exports): the constructor
//! creates the temporary file beside `path` (step 1 above), write() appends to it, commit() does
//! steps 2-4. Until commit() succeeds the target is untouched; an AtomicFile destroyed without a
//! successful commit (an exception on the way) removes its temporary file.
class AtomicFile
{
public:
    //! \throw IOException naming `path` when the temporary file cannot be created (a missing
    //! folder, no permission) or `path` is a directory.
    explicit AtomicFile(std::string path);
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;
    ~AtomicFile();

    //! Appends `bytes`. \throw IOException naming the target and the reason (no space...).
    void write(std::string_view bytes);
    //! Flushes, closes and renames over the target. \throw IOException as write_file_atomically.
    void commit();

    const std::string& path() const { return path_; }

private:
    [[noreturn]] void fail(const std::string& step, int error);

    std::string path_;
    std::string temp_;
    int fd_{-1};
    unsigned mode_{0};
    bool committed_{false};
};

} // namespace hair
