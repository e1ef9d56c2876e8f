#include "hair/base/input_file.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <system_error>

#include "hair/base/errors.h"

namespace fs = std::filesystem;

namespace hair {

namespace {

// A NUL byte is found within one chunk of where it is, so a sparse file is refused after its
// first megabyte; the chunk also bounds what a read past a changed file can cost.
constexpr std::size_t chunk_bytes = std::size_t{1} << 20;

const char* type_name(fs::file_type type)
{
    switch (type)
    {
    case fs::file_type::directory:
        return "a directory";
    case fs::file_type::fifo:
        return "a FIFO";
    case fs::file_type::character:
        return "a character device";
    case fs::file_type::block:
        return "a block device";
    case fs::file_type::socket:
        return "a socket";
    default:
        return "not a file";
    }
}

bool is_loop(const std::error_code& ec)
{
    return ec == std::errc::too_many_symbolic_link_levels;
}

bool is_missing(const std::error_code& ec)
{
    return ec == std::errc::no_such_file_or_directory || ec == std::errc::not_a_directory;
}

// Reads the bytes of `path` into `out` (resized to the file's size), checking each chunk.
template <class Bytes>
void read_into(const std::string& path, const FileReadLimits& limits, Bytes& out)
{
    const std::uint64_t size = regular_file_size(path);
    // What the first bytes show is said before what the size does: a sparse file is named as
    // holding NUL bytes, which is what is wrong with it.
    if (limits.text)
        check_no_nul(path, read_file_prefix(path, 4096));
    check_read_budget(path, size, limits);
    if (size > std::numeric_limits<std::size_t>::max())
        throw IOException(path + ": too large to read (" + std::to_string(size) + " bytes)");
    std::ifstream in = open_regular_file(path);
    // Reserved, not resized: the pages of what is not read yet are not touched, so a NUL byte
    // found early costs what was read up to it, not the file's size.
    const auto total = static_cast<std::size_t>(size);
    out.reserve(total);
    std::size_t done = 0;
    std::uint64_t line = 1;
    while (done < total)
    {
        const std::size_t n = std::min(chunk_bytes, total - done);
        out.resize(done + n);
        in.read(out.data() + done, static_cast<std::streamsize>(n));
        const auto got = static_cast<std::size_t>(in.gcount());
        if (limits.text)
        {
            const std::string_view chunk(out.data() + done, got);
            check_no_nul(path, chunk, done, line);
            line += static_cast<std::uint64_t>(std::count(chunk.begin(), chunk.end(), '\n'));
        }
        done += got;
        if (got < n)
        {
            if (in.bad())
                throw IOException(path + ": read failed at byte " + std::to_string(done));
            out.resize(done); // the file shrank since its size was read
            break;
        }
    }
}

} // namespace

std::uint64_t regular_file_size(const std::string& path)
{
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (is_loop(ec))
        throw IOException(path + ": a symlink loop (too many levels of symbolic links)");
    if (is_missing(ec) || (!ec && status.type() == fs::file_type::not_found))
    {
        std::error_code link_ec;
        if (fs::is_symlink(fs::symlink_status(path, link_ec)))
        {
            const fs::path target = fs::read_symlink(path, link_ec);
            throw IOException(path + ": a dangling symlink to " +
                              (link_ec ? std::string("a missing file") : target.string()));
        }
        throw IOException(path + ": file not found");
    }
    if (ec)
        throw IOException(path + ": cannot read its status: " + ec.message());
    if (status.type() != fs::file_type::regular)
        throw IOException(path + ": not a regular file (" + type_name(status.type()) + ")");
    const std::uint64_t size = fs::file_size(path, ec);
    if (ec)
        throw IOException(path + ": cannot read its size: " + ec.message());
    return size;
}

void check_read_budget(const std::string& path, std::uint64_t size, const FileReadLimits& limits)
{
    const std::uint64_t per_byte = std::max<std::uint64_t>(limits.memory_per_byte, 1);
    const std::uint64_t estimate =
        size > std::numeric_limits<std::uint64_t>::max() / per_byte ? UINT64_MAX : size * per_byte;
    if (estimate <= limits.budget_bytes)
        return;
    throw IOException(path + ": " + format_bytes(size) + " " + limits.what +
                      " file; reading it would take up to " + format_bytes(estimate) +
                      " of memory (" + std::to_string(per_byte) +
                      " bytes per byte of file), over the memory budget of " +
                      format_bytes(limits.budget_bytes));
}

void check_no_nul(const std::string& path, std::string_view bytes, std::uint64_t offset,
                  std::uint64_t line)
{
    const void* nul = std::memchr(bytes.data(), '\0', bytes.size());
    if (!nul)
        return;
    const auto at = static_cast<std::size_t>(static_cast<const char*>(nul) - bytes.data());
    line += static_cast<std::uint64_t>(std::count(bytes.begin(), bytes.begin() + at, '\n'));
    throw FormatException(path + ": NUL byte at line " + std::to_string(line) + " (byte " +
                          std::to_string(offset + at) + "): not a text file");
}

std::ifstream open_regular_file(const std::string& path, std::uint64_t* size)
{
    const std::uint64_t bytes = regular_file_size(path);
    if (size)
        *size = bytes;
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw IOException(path + ": cannot open for reading");
    return in;
}

std::string read_file_prefix(const std::string& path, std::size_t max_bytes)
{
    std::uint64_t size = 0;
    std::ifstream in = open_regular_file(path, &size);
    std::string bytes(static_cast<std::size_t>(std::min<std::uint64_t>(size, max_bytes)), '\0');
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (in.bad())
        throw IOException(path + ": read failed");
    bytes.resize(static_cast<std::size_t>(in.gcount()));
    return bytes;
}

std::string read_file_bounded(const std::string& path, const FileReadLimits& limits)
{
    std::string bytes;
    read_into(path, limits, bytes);
    return bytes;
}

std::vector<char> read_file_bytes_bounded(const std::string& path, const FileReadLimits& limits)
{
    std::vector<char> bytes;
    read_into(path, limits, bytes);
    return bytes;
}

} // namespace hair
