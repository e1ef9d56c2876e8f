#include "head/mesh_soup.h"

#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <system_error>

#include "hair/base/errors.h"

namespace hair::detail {

// OFF, read here rather than with CGAL: CGAL 5.5's OFF scanner converts the file's numbers to
// unsigned sizes and colour bytes without checking them (undefined behaviour for a negative vertex
// count or index, found by fuzzing; reads past a short colour), and sizes its arrays from the
// header before reading anything. The same subset CGAL reads, the same way (ASCII records are
// lines, as CGAL's scanner reads them): `[ST][C][N][4]OFF`, ASCII or BINARY; the vertex positions
// (divided by w for 4OFF) and the faces' index lists; normals, colours and texture coordinates are
// skipped. nOFF (other dimensions) and binary files with normals, colours or texture coordinates
// are refused.
void read_off(const std::string& path, const std::vector<char>& bytes,
              std::vector<SoupPoint>& points, std::vector<SoupPolygon>& polygons)
{
    Tokens header(bytes, 0, true);
    const std::string_view magic = header.next();
    std::string_view rest = magic;
    const auto take = [&rest](std::string_view prefix) {
        if (rest.substr(0, prefix.size()) != prefix)
            return false;
        rest.remove_prefix(prefix.size());
        return true;
    };
    const bool textures = take("ST");
    const bool colours = take("C");
    const bool normals = take("N");
    const bool homogeneous = take("4");
    if (take("n"))
        throw IOException(path + ": nOFF (vertices of any dimension) is not read; only 3-D OFF");
    if (rest != "OFF")
        throw IOException(path + ": not an OFF file (the first word is '" + printable(magic) +
                          "', expected [ST][C][N][4]OFF)");
    const bool binary = Tokens(header).next() == "BINARY";
    if (binary)
        header.next();

    if (binary)
    {
        if (textures || colours || normals)
            throw IOException(path + ": binary OFF with normals, colours or texture coordinates "
                                     "is not read");
        // The counts follow the BINARY line as big-endian int32: vertices, faces, edges.
        std::size_t at = header.position();
        while (at < bytes.size() && bytes[at] != '\n')
            ++at;
        std::size_t pos = at + 1;
        const auto need = [&](std::size_t n, const std::string& what) {
            if (pos > bytes.size() || bytes.size() - pos < n)
                throw IOException(path + ": truncated binary OFF: the file ends in " + what);
        };
        const auto be32 = [&]() {
            std::uint32_t v = 0;
            for (std::size_t b = 0; b < 4; ++b)
                v = (v << 8) | static_cast<unsigned char>(bytes[pos + b]);
            pos += 4;
            return v;
        };
        const auto f32 = [&]() { return std::bit_cast<float>(be32()); };
        need(12, "the header");
        const auto nv = static_cast<std::int32_t>(be32()), nf = static_cast<std::int32_t>(be32());
        be32();
        if (nv < 0 || nf < 0)
            throw IOException(path + ": binary OFF header declares negative counts (" +
                              std::to_string(nv) + " vertices, " + std::to_string(nf) + " faces)");
        const std::size_t vertex_size = homogeneous ? 16 : 12;
        if (std::uint64_t(nv) * vertex_size + std::uint64_t(nf) * 8 > bytes.size() - pos)
            throw IOException(path + ": binary OFF header declares " + std::to_string(nv) +
                              " vertices and " + std::to_string(nf) + " faces, more than the " +
                              std::to_string(bytes.size() - pos) +
                              " bytes after it can hold (truncated)");
        points.reserve(static_cast<std::size_t>(nv));
        for (std::int32_t v = 0; v < nv; ++v)
        {
            need(vertex_size, "vertex " + std::to_string(v));
            const double x = f32(), y = f32(), z = f32();
            const double w = homogeneous ? f32() : 1.0;
            if (w == 0.0)
                throw MeshException(path + ": vertex " + std::to_string(v) +
                                    " has a homogeneous coordinate w = 0");
            points.emplace_back(x / w, y / w, z / w);
        }
        polygons.reserve(static_cast<std::size_t>(nf));
        for (std::int32_t f = 0; f < nf; ++f)
        {
            need(4, "face " + std::to_string(f));
            const auto k = static_cast<std::int32_t>(be32());
            if (k < 0 || std::uint64_t(k) * 4 + 4 > bytes.size() - pos)
                throw IOException(path + ": truncated binary OFF: face " + std::to_string(f) +
                                  " declares " + std::to_string(k) + " vertices");
            SoupPolygon& polygon = polygons.emplace_back();
            polygon.resize(static_cast<std::size_t>(k));
            for (std::int32_t j = 0; j < k; ++j)
            {
                const auto id = static_cast<std::int32_t>(be32());
                if (id < 0 || id >= nv)
                    throw MeshException(path + ": polygon " + std::to_string(f) +
                                        " refers to vertex " + std::to_string(id) +
                                        ", out of range (" + std::to_string(nv) + " vertices)");
                polygon[static_cast<std::size_t>(j)] = static_cast<std::size_t>(id);
            }
            // A face ends with its colour: a count of 0 to 4, then that many floats.
            const auto c = static_cast<std::int32_t>(be32());
            if (c < 0 || c > 4)
                throw IOException(path + ": binary OFF face " + std::to_string(f) +
                                  " has a colour of " + std::to_string(c) + " components");
            need(4 * static_cast<std::size_t>(c), "face " + std::to_string(f));
            pos += 4 * static_cast<std::size_t>(c);
        }
        return;
    }

    const std::string_view v_word = header.next(), f_word = header.next(), e_word = header.next();
    const std::optional<std::uint64_t> nv = parse_unsigned(v_word), nf = parse_unsigned(f_word);
    if (!nv || !nf || !parse_unsigned(e_word))
        throw IOException(path + ": bad OFF header: vertex, face and edge counts expected, got '" +
                          printable(v_word) + "', '" + printable(f_word) + "' and '" +
                          printable(e_word) + "'");
    // Every record is a line of at least 2 bytes.
    const std::size_t left = header.remaining();
    if (*nv > left / 2 || *nf > left / 2 || *nv + *nf > left / 2 + 1)
        throw IOException(path + ": OFF header declares " + std::to_string(*nv) + " vertices and " +
                          std::to_string(*nf) + " faces, more than the " + std::to_string(left) +
                          " bytes after it can hold (truncated?)");

    // Records: the lines after the header's, blank lines and comments skipped.
    std::size_t pos = header.position();
    while (pos < bytes.size() && bytes[pos] != '\n')
        ++pos;
    std::size_t line_number =
        1 + static_cast<std::size_t>(
                std::count(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
    std::vector<std::string_view> words;
    const auto next_record = [&](const std::string& what) {
        for (;;)
        {
            if (pos >= bytes.size())
                throw IOException(path + ": the file ends before " + what + " (truncated)");
            ++pos; // past '\n'
            ++line_number;
            const std::size_t start = pos;
            while (pos < bytes.size() && bytes[pos] != '\n')
                ++pos;
            std::string_view line(bytes.data() + start, pos - start);
            line = line.substr(0, line.find('#'));
            words.clear();
            std::size_t i = 0;
            while (i < line.size())
            {
                while (i < line.size() && is_space(line[i]))
                    ++i;
                const std::size_t w = i;
                while (i < line.size() && !is_space(line[i]))
                    ++i;
                if (i > w)
                    words.push_back(line.substr(w, i - w));
            }
            if (!words.empty())
                return;
        }
    };
    const auto where = [&] { return path + ":" + std::to_string(line_number) + ": "; };

    const std::size_t coordinates = homogeneous ? 4 : 3;
    points.reserve(static_cast<std::size_t>(*nv));
    for (std::uint64_t v = 0; v < *nv; ++v)
    {
        next_record("vertex " + std::to_string(v) + " of " + std::to_string(*nv));
        if (words.size() < coordinates)
            throw IOException(where() + "vertex " + std::to_string(v) + " has " +
                              std::to_string(words.size()) + " numbers, expected " +
                              std::to_string(coordinates) + " coordinates");
        double c[4] = {0.0, 0.0, 0.0, 1.0};
        for (std::size_t k = 0; k < coordinates; ++k)
        {
            const std::optional<double> value = number_token(words[k]);
            if (!value)
                throw IOException(where() + "vertex " + std::to_string(v) + ": '" +
                                  printable(words[k]) + "' is not a number");
            if (!std::isfinite(*value))
                throw MeshException(where() + "vertex " + std::to_string(v) +
                                    " has a non-finite coordinate '" + printable(words[k]) + "'");
            c[k] = *value;
        }
        if (c[3] == 0.0)
            throw MeshException(where() + "vertex " + std::to_string(v) +
                                " has a homogeneous coordinate w = 0");
        points.emplace_back(c[0] / c[3], c[1] / c[3], c[2] / c[3]);
    }
    polygons.reserve(static_cast<std::size_t>(*nf));
    for (std::uint64_t f = 0; f < *nf; ++f)
    {
        next_record("face " + std::to_string(f) + " of " + std::to_string(*nf));
        const std::optional<std::uint64_t> k = parse_unsigned(words[0]);
        if (!k)
            throw IOException(where() + "face " + std::to_string(f) + ": vertex count '" +
                              printable(words[0]) + "' is not a non-negative integer");
        if (*k >= words.size())
            throw IOException(where() + "face " + std::to_string(f) + " declares " +
                              std::to_string(*k) + " vertices but lists " +
                              std::to_string(words.size() - 1));
        SoupPolygon& polygon = polygons.emplace_back();
        polygon.resize(static_cast<std::size_t>(*k));
        for (std::size_t j = 0; j < *k; ++j)
        {
            const std::optional<std::uint64_t> id = parse_unsigned(words[j + 1]);
            if (!id || *id >= *nv)
                throw MeshException(path + ": polygon " + std::to_string(f) + " refers to vertex " +
                                    printable(words[j + 1]) + ", out of range (" +
                                    std::to_string(*nv) + " vertices; line " +
                                    std::to_string(line_number) + ")");
            polygon[j] = static_cast<std::size_t>(*id);
        }
    }
}

} // namespace hair::detail
