#include "head/mesh_soup.h"

#include <cstring>

#include "hair/base/errors.h"

namespace hair::detail {

// Binary or ASCII: an ASCII STL starts with "solid" and is all text; a binary one may start with
// "solid" too (its 80-byte header is free text), so bytes that are not text make it binary.
// A binary STL has an exact size (NUL or whitespace padding after it aside); an ASCII one must
// end with "endsolid". CGAL would otherwise
// retry a broken file in the other encoding and fail without saying why.
void check_stl(const std::string& path, const std::vector<char>& bytes)
{
    std::size_t first = 0;
    while (first < bytes.size() && is_space(bytes[first]))
        ++first;
    const bool starts_solid = bytes.size() >= first + 6 &&
                              std::memcmp(bytes.data() + first, "solid", 5) == 0 &&
                              is_space(bytes[first + 5]);
    const bool text = std::all_of(bytes.begin(), bytes.end(), [](char c) {
        const auto u = static_cast<unsigned char>(c);
        return (u >= 0x20 && u < 0x7f) || is_space(c);
    });
    if (starts_solid && text)
    {
        const std::string_view all(bytes.data(), bytes.size());
        const std::size_t end = all.rfind("endsolid");
        if (end == std::string_view::npos || all.find("facet", end) != std::string_view::npos)
            throw IOException(path + ": ASCII STL does not end with 'endsolid' (truncated?)");
        return;
    }
    if (bytes.size() < 84)
        throw IOException(path + ": truncated binary STL: " + std::to_string(bytes.size()) +
                          " bytes, the header alone needs 84");
    std::uint32_t count = 0;
    for (std::size_t b = 0; b < 4; ++b)
        count |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[80 + b])) << (8 * b);
    const std::uint64_t expected = 84 + 50ull * count;
    if (bytes.size() < expected)
        throw IOException(path + ": truncated binary STL: header declares " +
                          std::to_string(count) + " triangles (" + std::to_string(expected) +
                          " bytes) but the file has " + std::to_string(bytes.size()) + " bytes");
    if (std::any_of(bytes.begin() + static_cast<std::ptrdiff_t>(
                                        std::min<std::uint64_t>(expected, bytes.size())),
                    bytes.end(), [](char c) { return c != '\0' && !is_space(c); }))
        throw IOException(path + ": binary STL header declares " + std::to_string(count) +
                          " triangles (" + std::to_string(expected) + " bytes) but the file has " +
                          std::to_string(bytes.size()) + " bytes");
}

} // namespace hair::detail
