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

namespace {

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

} // namespace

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
void read_ply(const std::string& path, const std::vector<char>& bytes,
              std::vector<SoupPoint>& points, std::vector<SoupPolygon>& polygons)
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

} // namespace hair::detail
