#include "hair/head/mesh_io.h"

#include <algorithm>
#include <bit>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numeric>
#include <optional>
#include <sstream>
#include <string_view>
#include <system_error>
#include <unordered_map>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/exceptions.h>
#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>

#include <glm/geometric.hpp>

#include "hair/base/errors.h"

namespace hair {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Polygon = std::vector<std::size_t>;

enum class Format
{
    Obj,
    Off,
    Ply,
    Stl
};

Format format_of(const std::string& path)
{
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".obj")
        return Format::Obj;
    if (ext == ".off")
        return Format::Off;
    if (ext == ".ply")
        return Format::Ply;
    if (ext == ".stl")
        return Format::Stl;
    throw IOException(path + ": unknown mesh format '" + ext +
                      "' (expected .obj, .ply, .stl or .off)");
}

const char* format_name(Format f)
{
    switch (f)
    {
    case Format::Obj:
        return "OBJ";
    case Format::Off:
        return "OFF";
    case Format::Ply:
        return "PLY";
    case Format::Stl:
        return "STL";
    }
    return "mesh";
}

std::vector<char> read_bytes(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw IOException(path + ": cannot open for reading");
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad())
        throw IOException(path + ": read failed");
    return bytes;
}

std::size_t ply_type_size(const std::string& type)
{
    if (type == "char" || type == "uchar" || type == "int8" || type == "uint8")
        return 1;
    if (type == "short" || type == "ushort" || type == "int16" || type == "uint16")
        return 2;
    if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" ||
        type == "float32")
        return 4;
    if (type == "double" || type == "float64")
        return 8;
    return 0;
}

bool is_space(char c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

// Text of a file for a message: at most `max` characters, anything unprintable as \xNN.
std::string printable(std::string_view token, std::size_t max = 24)
{
    std::string out;
    for (std::size_t i = 0; i < token.size() && i < max; ++i)
    {
        const auto c = static_cast<unsigned char>(token[i]);
        if (c >= 0x20 && c < 0x7f)
            out += static_cast<char>(c);
        else
        {
            static const char* hex = "0123456789abcdef";
            out += "\\x";
            out += hex[c >> 4];
            out += hex[c & 15];
        }
    }
    if (token.size() > max)
        out += "...";
    return out;
}

// The whitespace-separated tokens of a file from a byte offset, one at a time, without copying;
// with `comments`, `#` starts a comment that runs to the end of its line.
class Tokens
{
public:
    Tokens(const std::vector<char>& bytes, std::size_t from, bool comments)
        : bytes_(bytes), pos_(std::min(from, bytes.size())), comments_(comments)
    {}

    //! The next token; empty at the end of the file.
    std::string_view next()
    {
        for (;;)
        {
            while (pos_ < bytes_.size() && is_space(bytes_[pos_]))
                ++pos_;
            if (!comments_ || pos_ == bytes_.size() || bytes_[pos_] != '#')
                break;
            while (pos_ < bytes_.size() && bytes_[pos_] != '\n')
                ++pos_;
        }
        const std::size_t start = pos_;
        while (pos_ < bytes_.size() && !is_space(bytes_[pos_]) &&
               !(comments_ && bytes_[pos_] == '#'))
            ++pos_;
        return {bytes_.data() + start, pos_ - start};
    }
    //! Bytes after the last token read.
    std::size_t remaining() const { return bytes_.size() - pos_; }
    std::size_t position() const { return pos_; }

private:
    const std::vector<char>& bytes_;
    std::size_t pos_;
    bool comments_;
};

// A non-negative decimal integer token; nullopt for anything else (a sign, a fraction, junk).
std::optional<std::uint64_t> unsigned_token(std::string_view token)
{
    std::uint64_t v = 0;
    const auto r = std::from_chars(token.data(), token.data() + token.size(), v);
    if (token.empty() || r.ec != std::errc() || r.ptr != token.data() + token.size())
        return std::nullopt;
    return v;
}

// A number token as iostreams read one (a leading '+' allowed); nullopt when it is not a number.
// A value beyond double range comes back infinite, one below it as 0.
std::optional<double> number_token(std::string_view token)
{
    if (!token.empty() && token[0] == '+')
        token.remove_prefix(1);
    double v = 0.0;
    const auto r = std::from_chars(token.data(), token.data() + token.size(), v);
    if (token.empty() || r.ptr != token.data() + token.size())
        return std::nullopt;
    if (r.ec == std::errc::result_out_of_range)
    {
        const std::size_t e = token.find_first_of("eE");
        const bool tiny =
            e != std::string_view::npos && e + 1 < token.size() && token[e + 1] == '-';
        if (tiny)
            return 0.0;
        return token[0] == '-' ? -std::numeric_limits<double>::infinity()
                               : std::numeric_limits<double>::infinity();
    }
    if (r.ec != std::errc())
        return std::nullopt;
    return v;
}

// CGAL's readers size each polygon from the vertex count the file states before they read the
// indices, so a made-up count would allocate before anything fails. Every polygon of a soup
// being read is this type, which refuses a size the file's bytes cannot hold: each index takes at
// least one byte in every format.
class SoupPolygon : public std::vector<std::size_t>
{
public:
    struct TooLarge
    {
        std::size_t size;
    };
    static thread_local std::size_t limit;

    void resize(std::size_t n)
    {
        if (n > limit)
            throw TooLarge{n};
        std::vector<std::size_t>::resize(n);
    }
};
thread_local std::size_t SoupPolygon::limit = 0;

// PLY, read here rather than with CGAL: fuzzing found CGAL 5.5's PLY reader dereferencing null
// pointers for property types it does not expect (integer coordinates, a property before any
// element), sizing lists from unchecked counts (16 GB for one ASCII list count), pushing a point
// per declared vertex whatever the bytes, and reading headers differently from any check made
// before it. The subset read: `format ascii|binary_little_endian|binary_big_endian 1.0`; every
// element's items walked (each property's value, a list's count then its items); the positions
// of `vertex` (or `vertices`) elements from their x, y, z properties (any numeric type); the
// index lists of `face` (or `faces`) elements from their `vertex_indices` (or `vertex_index`)
// list of integers; everything else skipped. ASCII values are whitespace-separated and must read
// whole as their type. The file must end with its last element (padding with NULs or
// whitespace aside).
void read_ply(const std::string& path, const std::vector<char>& bytes, std::vector<Point>& points,
              std::vector<SoupPolygon>& polygons)
{
    struct Property
    {
        std::string type;       // the scalar type (a list's item type)
        std::string count_type; // a list's count type; empty for a scalar
        std::string name;
    };
    struct Element
    {
        std::string name;
        std::size_t count{0};
        std::vector<Property> properties;
    };

    // The header, line by line: "ply", the format line, then element, property, comment and
    // obj_info lines (other words are skipped) up to "end_header".
    std::size_t pos = 0;
    std::size_t number = 0;
    bool binary = false;
    bool big_endian = false;
    bool ended = false;
    std::vector<Element> elements;
    while (pos < bytes.size() && !ended)
    {
        std::size_t eol = pos;
        while (eol < bytes.size() && bytes[eol] != '\n')
            ++eol;
        const std::string line(bytes.data() + pos, eol - pos);
        pos = eol + 1;
        ++number;
        std::istringstream words(line);
        std::string key;
        const std::string where = path + ":" + std::to_string(number) + ": ";
        if (number == 1)
        {
            if (!(words >> key) || key != "ply")
                throw IOException(path + ": not a PLY file (no 'ply' on the first line)");
            continue;
        }
        if (number == 2)
        {
            std::string kind, version;
            if (!(words >> key >> kind >> version) || key != "format" ||
                (kind != "ascii" && kind != "binary_little_endian" && kind != "binary_big_endian"))
                throw IOException(where + "bad PLY format line '" + printable(line, 80) +
                                  "' (expected 'format ascii|binary_little_endian|"
                                  "binary_big_endian 1.0')");
            binary = kind != "ascii";
            big_endian = kind == "binary_big_endian";
            continue;
        }
        if (!(words >> key))
            continue; // a blank line
        if (key == "end_header")
            ended = true;
        else if (key == "element")
        {
            Element e;
            long long count = -1;
            words >> e.name >> count;
            if (!words || count < 0)
                throw IOException(where + "bad PLY header line '" + printable(line, 80) + "'");
            e.count = static_cast<std::size_t>(count);
            elements.push_back(e);
        }
        else if (key == "property")
        {
            if (elements.empty())
                throw IOException(where + "PLY property before any element: '" +
                                  printable(line, 80) + "'");
            Property p;
            words >> p.type;
            if (p.type == "list")
                words >> p.count_type >> p.type;
            if (ply_type_size(p.type) == 0 ||
                (!p.count_type.empty() &&
                 (ply_type_size(p.count_type) == 0 ||
                  p.count_type.find("float") != std::string::npos || p.count_type == "double")))
                throw IOException(where + "unknown PLY type in '" + printable(line, 80) + "'");
            if (!(words >> p.name))
                throw IOException(where + "PLY property without a name: '" + printable(line, 80) +
                                  "'");
            for (const Property& q : elements.back().properties)
                if (q.name == p.name)
                    throw IOException(where + "PLY element '" + printable(elements.back().name) +
                                      "' has two properties named '" + printable(p.name) + "'");
            elements.back().properties.push_back(p);
        }
    }
    if (!ended)
        throw IOException(path + ": not a PLY file (no 'end_header' line)");
    pos = std::min(pos, bytes.size());
    const std::size_t n = bytes.size();

    const auto is_float = [](const std::string& t) {
        return t == "float" || t == "float32" || t == "double" || t == "float64";
    };
    Tokens tokens(bytes, pos, false);
    // The next value of `type`: as a double (exact for every PLY integer type).
    const auto value = [&](const std::string& type, const Element& e, std::size_t item) -> double {
        const auto truncated = [&] {
            return IOException(path + ": truncated " + std::string(binary ? "binary" : "ASCII") +
                               " PLY: element '" + printable(e.name) + "' declares " +
                               std::to_string(e.count) + " items but the file ends in item " +
                               std::to_string(item));
        };
        if (!binary)
        {
            const std::string_view token = tokens.next();
            if (token.empty())
                throw truncated();
            if (is_float(type))
            {
                const std::optional<double> v = number_token(token);
                if (v)
                    return *v;
            }
            else
            {
                long long v = 0;
                const auto r = std::from_chars(token.data(), token.data() + token.size(), v);
                if (r.ec == std::errc() && r.ptr == token.data() + token.size())
                    return static_cast<double>(v);
            }
            throw IOException(path + ": ASCII PLY element '" + printable(e.name) + "' item " +
                              std::to_string(item) + ": '" + printable(token) +
                              "' is not a number of type " + type);
        }
        const std::size_t size = ply_type_size(type);
        if (n - pos < size)
            throw truncated();
        unsigned char b[8];
        for (std::size_t k = 0; k < size; ++k)
            b[k] = static_cast<unsigned char>(bytes[pos + (big_endian ? size - 1 - k : k)]);
        pos += size;
        std::uint64_t u = 0;
        for (std::size_t k = size; k-- > 0;)
            u = (u << 8) | b[k];
        if (type == "float" || type == "float32")
            return std::bit_cast<float>(static_cast<std::uint32_t>(u));
        if (type == "double" || type == "float64")
            return std::bit_cast<double>(u);
        const bool is_signed = type == "char" || type == "int8" || type == "short" ||
                               type == "int16" || type == "int" || type == "int32";
        if (is_signed && size < 8 && (u >> (8 * size - 1)) != 0)
            return static_cast<double>(static_cast<std::int64_t>(u) -
                                       (std::int64_t{1} << (8 * size)));
        return static_cast<double>(u);
    };

    for (const Element& e : elements)
    {
        const bool vertices = e.name == "vertex" || e.name == "vertices";
        const bool faces = e.name == "face" || e.name == "faces";
        if (e.properties.empty())
        {
            if (e.count > 0 && (vertices || faces))
                throw IOException(path + ": PLY element '" + e.name + "' declares " +
                                  std::to_string(e.count) + " items without any property");
            continue; // takes no bytes, whatever it declares
        }
        // Every item takes at least one byte: a count beyond the bytes left cannot be right, and
        // nothing is reserved from it before this.
        const std::size_t left = binary ? n - pos : tokens.remaining();
        if (e.count > left)
            throw IOException(path + ": truncated " + std::string(binary ? "binary" : "ASCII") +
                              " PLY: element '" + printable(e.name) + "' declares " +
                              std::to_string(e.count) + " items but only " + std::to_string(left) +
                              " bytes remain");
        std::size_t coordinate[3] = {SIZE_MAX, SIZE_MAX, SIZE_MAX};
        std::size_t indices = SIZE_MAX;
        for (std::size_t k = 0; k < e.properties.size(); ++k)
        {
            const Property& p = e.properties[k];
            if (vertices && p.count_type.empty() &&
                (p.name == "x" || p.name == "y" || p.name == "z"))
                coordinate[p.name[0] - 'x'] = k;
            if (faces && !p.count_type.empty() && indices == SIZE_MAX &&
                (p.name == "vertex_indices" || p.name == "vertex_index"))
                indices = k;
        }
        if (vertices &&
            (coordinate[0] == SIZE_MAX || coordinate[1] == SIZE_MAX || coordinate[2] == SIZE_MAX))
            throw IOException(path + ": PLY element '" + e.name +
                              "' lacks a scalar x, y or z property");
        if (faces && indices == SIZE_MAX)
            throw IOException(path + ": PLY element '" + e.name + "' has no 'vertex_indices' list");
        if (faces && is_float(e.properties[indices].type))
            throw IOException(path + ": PLY element '" + e.name + "' lists its vertex indices as " +
                              e.properties[indices].type + ", not integers");
        if (vertices)
            points.reserve(points.size() + e.count);
        if (faces)
            polygons.reserve(polygons.size() + e.count);
        double xyz[3] = {0.0, 0.0, 0.0};
        for (std::size_t item = 0; item < e.count; ++item)
        {
            for (std::size_t k = 0; k < e.properties.size(); ++k)
            {
                const Property& p = e.properties[k];
                if (p.count_type.empty())
                {
                    const double v = value(p.type, e, item);
                    for (int c = 0; c < 3; ++c)
                        if (coordinate[c] == k)
                            xyz[c] = v;
                    continue;
                }
                const double count = value(p.count_type, e, item);
                const std::size_t room = binary ? n - pos : tokens.remaining();
                if (count < 0.0 || count > static_cast<double>(room))
                    throw IOException(
                        path + ": truncated " + std::string(binary ? "binary" : "ASCII") +
                        " PLY: element '" + printable(e.name) + "' item " + std::to_string(item) +
                        " declares a list of " + std::to_string(static_cast<long long>(count)) +
                        " values, more than the file has left");
                const auto size = static_cast<std::size_t>(count);
                SoupPolygon* polygon = nullptr;
                if (k == indices)
                {
                    polygon = &polygons.emplace_back();
                    polygon->resize(size);
                }
                for (std::size_t j = 0; j < size; ++j)
                {
                    const double v = value(p.type, e, item);
                    if (polygon)
                        // Negative indices wrap to huge ones, refused (with their sign) by the
                        // range check after reading.
                        (*polygon)[j] = static_cast<std::size_t>(static_cast<long long>(v));
                }
            }
            if (vertices)
                points.emplace_back(xyz[0], xyz[1], xyz[2]);
        }
    }
    // Data after the last element means the header's counts do not describe the file (padding
    // with NULs or a line end, which some writers add, is tolerated).
    const std::size_t end = binary ? pos : tokens.position();
    if (std::any_of(bytes.begin() + static_cast<std::ptrdiff_t>(end), bytes.end(),
                    [](char c) { return !is_space(c) && c != '\0'; }))
        throw IOException(path + ": " + std::string(binary ? "binary" : "ASCII") + " PLY has " +
                          std::to_string(n - end) +
                          " bytes after its last element (the header's counts do not match the "
                          "data)");
}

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

// OFF, read here rather than with CGAL: CGAL 5.5's OFF scanner converts the file's numbers to
// unsigned sizes and colour bytes without checking them (undefined behaviour for a negative vertex
// count or index, found by fuzzing; reads past a short colour), and sizes its arrays from the
// header before reading anything. The same subset CGAL reads, the same way (ASCII records are
// lines, as CGAL's scanner reads them): `[ST][C][N][4]OFF`, ASCII or BINARY; the vertex positions
// (divided by w for 4OFF) and the faces' index lists; normals, colours and texture coordinates are
// skipped. nOFF (other dimensions) and binary files with normals, colours or texture coordinates
// are refused.
void read_off(const std::string& path, const std::vector<char>& bytes, std::vector<Point>& points,
              std::vector<SoupPolygon>& polygons)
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
    const std::optional<std::uint64_t> nv = unsigned_token(v_word), nf = unsigned_token(f_word);
    if (!nv || !nf || !unsigned_token(e_word))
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
        const std::optional<std::uint64_t> k = unsigned_token(words[0]);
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
            const std::optional<std::uint64_t> id = unsigned_token(words[j + 1]);
            if (!id || *id >= *nv)
                throw MeshException(path + ": polygon " + std::to_string(f) + " refers to vertex " +
                                    printable(words[j + 1]) + ", out of range (" +
                                    std::to_string(*nv) + " vertices; line " +
                                    std::to_string(line_number) + ")");
            polygon[j] = static_cast<std::size_t>(*id);
        }
    }
}

// The statements CGAL's OBJ reader accepts (and ignores, but for v and f).
bool known_obj_statement(std::string_view s)
{
    static const std::array<std::string_view, 51> known = {
        "v",          "vt",        "vn",       "f",      "vp",    "bevel",    "lod",
        "ctech",      "c_interp",  "usemap",   "usemtl", "stech", "d_interp", "mtllib",
        "shadow_obj", "trace_obj", "o",        "g",      "s",     "p",        "cstype",
        "deg",        "step",      "bmat",     "con",    "curv",  "curv2",    "surf",
        "parm",       "trim",      "hole",     "scrv",   "sp",    "end",      "surf_1",
        "q0_1",       "q1_1",      "curv2d_1", "surf_2", "q0_2",  "q1_2",     "curv2d_2",
        "bsp",        "bzp",       "cdc",      "cdp",    "res",   "l",        "mg",
        "maplib",     "call"};
    return s[0] == '#' || std::find(known.begin(), known.end(), s) != known.end();
}

// CGAL's OBJ reader stops at the first line it cannot read and says neither where nor why, and
// reports indices 0-based: re-scan the file so the message names the line and the index as
// written. Positive indices may name any vertex of the file, negative ones count back from the
// last vertex before the face (as CGAL reads them). Throws on the first problem it finds;
// returns quietly when it finds none.
void diagnose_obj(const std::string& path, const std::vector<char>& bytes)
{
    std::size_t total = 0;
    for (int pass = 0; pass < 2; ++pass)
    {
        std::size_t vertices = 0, faces = 0, pos = 0;
        for (std::size_t number = 1; pos < bytes.size(); ++number)
        {
            std::size_t eol = pos;
            while (eol < bytes.size() && bytes[eol] != '\n')
                ++eol;
            const std::vector<char> line(bytes.begin() + static_cast<std::ptrdiff_t>(pos),
                                         bytes.begin() + static_cast<std::ptrdiff_t>(eol));
            pos = eol + 1;
            Tokens tokens(line, 0, false);
            const std::string_view key = tokens.next();
            if (key.empty())
                continue;
            const std::string where = path + ":" + std::to_string(number) + ": ";
            if (!known_obj_statement(key))
            {
                if (pass == 0)
                    throw IOException(where + "not an OBJ statement: '" + printable(key) + "'");
                continue;
            }
            if (key == "v")
            {
                for (int k = 0; k < 3 && pass == 0; ++k)
                {
                    const std::string_view token = tokens.next();
                    const std::optional<double> c = number_token(token);
                    if (token.empty())
                        throw IOException(where + "vertex " + std::to_string(vertices) +
                                          " has fewer than 3 coordinates");
                    if (!c)
                        throw IOException(where + "vertex " + std::to_string(vertices) + ": '" +
                                          printable(token) + "' is not a number");
                    if (!std::isfinite(*c))
                        throw MeshException(where + "vertex " + std::to_string(vertices) +
                                            " has a non-finite coordinate '" + printable(token) +
                                            "'");
                }
                ++vertices;
            }
            else if (key == "f" && pass == 1)
            {
                for (std::string_view token = tokens.next(); !token.empty(); token = tokens.next())
                {
                    const std::string_view index = token.substr(0, token.find('/'));
                    long long i = 0;
                    const auto r = std::from_chars(index.data(), index.data() + index.size(), i);
                    if (r.ptr == index.data())
                        break; // CGAL stops reading the face here
                    const bool out = r.ec != std::errc() || i == 0 ||
                                     (i > 0 && static_cast<std::uint64_t>(i) > total) ||
                                     (i < 0 && static_cast<std::uint64_t>(-(i + 1)) >= vertices);
                    if (out)
                        throw MeshException(where + "face " + std::to_string(faces) +
                                            " refers to vertex " + printable(index) +
                                            ", out of range (" +
                                            std::to_string(i < 0 ? vertices : total) + " vertices" +
                                            (i < 0 ? " before it" : "") +
                                            (i == 0 ? "; OBJ indices start at 1" : "") + ")");
                }
                ++faces;
            }
        }
        total = vertices;
    }
}

bool read_soup(const std::string& path, Format format, const std::vector<char>& bytes,
               std::vector<Point>& points, std::vector<SoupPolygon>& polygons)
{
    const auto quiet = CGAL::parameters::verbose(false);
    const std::size_t file_size = bytes.size();
    SoupPolygon::limit = file_size;
    try
    {
        switch (format)
        {
        case Format::Obj:
            return CGAL::IO::read_OBJ(path, points, polygons, quiet);
        case Format::Off:
            read_off(path, bytes, points, polygons);
            return true;
        case Format::Ply:
            read_ply(path, bytes, points, polygons);
            return true;
        case Format::Stl:
            return CGAL::IO::read_STL(path, points, polygons, quiet);
        }
    }
    catch (const SoupPolygon::TooLarge& e)
    {
        throw IOException(path + ": polygon " + std::to_string(polygons.size()) + " declares " +
                          std::to_string(e.size) + " vertices, more than the file's " +
                          std::to_string(file_size) + " bytes can hold");
    }
    catch (const CGAL::Failure_exception& e)
    {
        // A CGAL precondition on the file's values (e.g. a homogeneous coordinate of 0).
        throw IOException(path + ": malformed " + std::string(format_name(format)) + " file (" +
                          printable(e.what(), 200) + ")");
    }
    return false;
}

struct PositionHash
{
    std::size_t operator()(const std::array<double, 3>& p) const
    {
        std::size_t h = 0;
        for (double c : p)
        {
            std::uint64_t bits = 0;
            std::memcpy(&bits, &c, sizeof bits);
            h ^= std::hash<std::uint64_t>()(bits) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
        }
        return h;
    }
};

// Adding +0.0 turns -0.0 into +0.0, so that both merge and hash alike.
std::array<double, 3> key_of(const Point& p)
{
    return {p.x() + 0.0, p.y() + 0.0, p.z() + 0.0};
}

glm::dvec3 to_glm(const Point& p)
{
    return {p.x(), p.y(), p.z()};
}

// Whether `b` is `a` up to rotation (same winding), for counting flipped triangles.
bool same_winding(const std::array<std::size_t, 3>& a, const std::array<std::size_t, 3>& b)
{
    for (int r = 0; r < 3; ++r)
        if (a[0] == b[r] && a[1] == b[(r + 1) % 3] && a[2] == b[(r + 2) % 3])
            return true;
    return false;
}

std::size_t find_root(std::vector<std::size_t>& parent, std::size_t v)
{
    while (parent[v] != v)
    {
        parent[v] = parent[parent[v]];
        v = parent[v];
    }
    return v;
}

} // namespace

TriangleMesh load_mesh(const std::string& path, MeshLoadReport* report)
{
    const Format format = format_of(path);
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        throw IOException(path + ": file not found");
    if (!std::filesystem::is_regular_file(path, ec))
        throw IOException(path + ": not a regular file");

    const std::vector<char> bytes = read_bytes(path);
    if (bytes.empty())
        throw MeshException(path + ": no triangles (empty file)");
    if (format == Format::Stl)
        check_stl(path, bytes);

    std::vector<Point> points;
    std::vector<SoupPolygon> polygons;
    const bool read_ok = read_soup(path, format, bytes, points, polygons);

    // Check what was read even when CGAL failed: its OBJ reader, for one, rejects an index out of
    // range without saying which. For the text formats, a re-scan names the line and the value.
    const bool bad_index = std::any_of(polygons.begin(), polygons.end(), [&](const SoupPolygon& p) {
        return std::any_of(p.begin(), p.end(), [&](std::size_t v) { return v >= points.size(); });
    });
    const bool non_finite = std::any_of(points.begin(), points.end(), [](const Point& q) {
        return !std::isfinite(q.x()) || !std::isfinite(q.y()) || !std::isfinite(q.z());
    });
    if (!read_ok || bad_index || non_finite)
    {
        if (format == Format::Obj)
            diagnose_obj(path, bytes);
    }
    for (std::size_t p = 0; p < polygons.size(); ++p)
        for (std::size_t v : polygons[p])
            if (v >= points.size())
                throw MeshException(path + ": polygon " + std::to_string(p) + " refers to vertex " +
                                    std::to_string(static_cast<long long>(v)) + ", out of range (" +
                                    std::to_string(points.size()) + " vertices)");
    for (std::size_t v = 0; v < points.size(); ++v)
    {
        const Point& q = points[v];
        if (!std::isfinite(q.x()) || !std::isfinite(q.y()) || !std::isfinite(q.z()))
            throw MeshException(path + ": vertex " + std::to_string(v) +
                                " has a non-finite coordinate");
    }
    if (!read_ok)
    {
        // CGAL's OBJ reader also reports a file without faces as a failure.
        if (format == Format::Obj && polygons.empty())
            throw MeshException(path + ": no triangles");
        throw IOException(path + ": malformed " + std::string(format_name(format)) + " file");
    }
    if (polygons.empty())
        throw MeshException(path + ": no triangles");
    if (points.size() >= std::numeric_limits<std::uint32_t>::max())
        throw MeshException(path + ": too many vertices (" + std::to_string(points.size()) + ")");

    MeshLoadReport rep;
    rep.file_vertices = points.size();
    rep.file_polygons = polygons.size();

    // Exact-duplicate merge: a hash map is enough because welded seams repeat coordinates
    // bit for bit, and it keeps the first occurrence's numbering order.
    std::vector<Point> merged;
    merged.reserve(points.size());
    std::vector<std::size_t> to_merged(points.size());
    std::unordered_map<std::array<double, 3>, std::size_t, PositionHash> index_of;
    index_of.reserve(points.size());
    for (std::size_t v = 0; v < points.size(); ++v)
    {
        const auto [it, inserted] = index_of.emplace(key_of(points[v]), merged.size());
        if (inserted)
            merged.push_back(points[v]);
        to_merged[v] = it->second;
    }
    rep.merged_vertices = points.size() - merged.size();

    std::vector<Polygon> triangles;
    triangles.reserve(polygons.size());
    for (const SoupPolygon& poly : polygons)
    {
        if (poly.size() < 3)
        {
            ++rep.dropped_degenerate;
            continue;
        }
        for (std::size_t k = 1; k + 1 < poly.size(); ++k)
        {
            const std::size_t a = to_merged[poly[0]];
            const std::size_t b = to_merged[poly[k]];
            const std::size_t c = to_merged[poly[k + 1]];
            const glm::dvec3 pa = to_glm(merged[a]);
            const glm::dvec3 cr = glm::cross(to_glm(merged[b]) - pa, to_glm(merged[c]) - pa);
            if (a == b || b == c || a == c || cr == glm::dvec3(0.0))
            {
                ++rep.dropped_degenerate;
                continue;
            }
            triangles.push_back({a, b, c});
        }
    }
    if (triangles.empty())
        throw MeshException(path + ": no triangles (all " + std::to_string(polygons.size()) +
                            " polygons are degenerate)");

    std::vector<std::array<std::size_t, 3>> original(triangles.size());
    for (std::size_t t = 0; t < triangles.size(); ++t)
        original[t] = {triangles[t][0], triangles[t][1], triangles[t][2]};

    // Orienting may split non-manifold vertices: the copies are appended, so the merged
    // numbering (and with it file_to_mesh_vertex) stays valid.
    const std::size_t merged_count = merged.size();
    CGAL::Polygon_mesh_processing::orient_polygon_soup(merged, triangles);
    if (merged.size() >= std::numeric_limits<std::uint32_t>::max())
        throw MeshException(path + ": too many vertices (" + std::to_string(merged.size()) + ")");
    // Every appended copy has the coordinates of its original, which are unique after merging.
    std::vector<std::size_t> origin(merged.size());
    std::iota(origin.begin(), origin.end(), std::size_t{0});
    for (std::size_t v = merged_count; v < merged.size(); ++v)
        origin[v] = index_of.at(key_of(merged[v]));

    TriangleMesh mesh;
    mesh.positions.reserve(merged.size());
    for (const Point& p : merged)
        mesh.positions.push_back(to_glm(p));
    mesh.triangles.reserve(triangles.size());
    for (const Polygon& t : triangles)
        mesh.triangles.push_back({static_cast<std::uint32_t>(t[0]),
                                  static_cast<std::uint32_t>(t[1]),
                                  static_cast<std::uint32_t>(t[2])});

    // Orientation is only consistent per connected piece; make each piece face outward by its
    // signed volume about its own area centroid, which works for neck-open heads too.
    std::vector<std::size_t> parent(mesh.positions.size());
    std::iota(parent.begin(), parent.end(), std::size_t{0});
    for (const Triangle& t : mesh.triangles)
        for (int k = 1; k < 3; ++k)
        {
            const std::size_t ra = find_root(parent, t[0]);
            const std::size_t rb = find_root(parent, t[static_cast<std::size_t>(k)]);
            if (ra != rb)
                parent[std::max(ra, rb)] = std::min(ra, rb);
        }
    std::unordered_map<std::size_t, std::size_t> component_of_root;
    std::vector<std::size_t> component(mesh.triangles.size());
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    {
        const std::size_t root = find_root(parent, mesh.triangles[t][0]);
        component[t] = component_of_root.emplace(root, component_of_root.size()).first->second;
    }
    const std::size_t pieces = component_of_root.size();
    std::vector<glm::dvec3> weighted_centroid(pieces, glm::dvec3(0.0));
    std::vector<double> area(pieces, 0.0);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    {
        const double a = triangle_area(mesh, t);
        weighted_centroid[component[t]] += a * triangle_centroid(mesh, t);
        area[component[t]] += a;
    }
    std::vector<double> volume(pieces, 0.0);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    {
        const std::size_t c = component[t];
        const glm::dvec3 centre = area[c] > 0.0 ? weighted_centroid[c] / area[c] : glm::dvec3(0.0);
        volume[c] += glm::dot(triangle_centroid(mesh, t) - centre, triangle_normal(mesh, t)) *
                     triangle_area(mesh, t);
    }
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        if (volume[component[t]] < 0.0)
            std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);

    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    {
        const Triangle& tri = mesh.triangles[t];
        const std::array<std::size_t, 3> back{origin[tri[0]], origin[tri[1]], origin[tri[2]]};
        if (!same_winding(original[t], back))
            ++rep.flipped_triangles;
    }

    rep.file_to_mesh_vertex.resize(points.size());
    for (std::size_t v = 0; v < points.size(); ++v)
        rep.file_to_mesh_vertex[v] = static_cast<std::uint32_t>(to_merged[v]);
    if (report)
        *report = std::move(rep);
    return mesh;
}

} // namespace hair
