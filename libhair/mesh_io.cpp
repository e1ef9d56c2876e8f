#include "mesh_io.h"

#include <algorithm>
#include <array>
#include <cctype>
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
#include <unordered_map>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>

#include <glm/geometric.hpp>

#include "errors.h"

namespace hair {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Polygon = std::vector<std::size_t>;

enum class Format { Obj, Off, Ply, Stl };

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
    case Format::Obj: return "OBJ";
    case Format::Off: return "OFF";
    case Format::Ply: return "PLY";
    case Format::Stl: return "STL";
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
    if (type == "int" || type == "uint" || type == "float" || type == "int32" ||
        type == "uint32" || type == "float32")
        return 4;
    if (type == "double" || type == "float64")
        return 8;
    return 0;
}

struct PlyCounts
{
    std::size_t vertices{0};
    std::size_t faces{0};
};

// CGAL's binary PLY reader stops quietly at the end of the bytes and can hand back a partial
// soup, so walk the declared elements ourselves and refuse a file shorter than its header says.
// Returns the declared vertex and face counts, to compare with what CGAL read.
PlyCounts check_ply_header(const std::string& path, const std::vector<char>& bytes)
{
    struct Property
    {
        std::size_t size{0};        // fixed size, or the item size of a list
        std::size_t count_size{0};  // > 0 for a list
    };
    struct Element
    {
        std::string name;
        std::size_t count{0};
        std::vector<Property> properties;
    };

    const std::string_view text(bytes.data(), bytes.size());
    const std::size_t end = text.find("end_header");
    if (text.rfind("ply", 0) != 0 || end == std::string::npos)
        throw IOException(path + ": not a PLY file (missing 'ply' magic or 'end_header')");
    std::size_t body = text.find('\n', end);
    if (body == std::string::npos)
        throw IOException(path + ": PLY header is not terminated by a newline");
    ++body;

    std::istringstream header(std::string(text.substr(0, end)));
    std::string line;
    bool binary = false;
    bool big_endian = false;
    std::vector<Element> elements;
    while (std::getline(header, line))
    {
        std::istringstream words(line);
        std::string key;
        words >> key;
        if (key == "format")
        {
            std::string kind;
            words >> kind;
            binary = kind != "ascii";
            big_endian = kind == "binary_big_endian";
        }
        else if (key == "element")
        {
            Element e;
            long long count = -1;
            words >> e.name >> count;
            if (!words || count < 0)
                throw IOException(path + ": bad PLY header line '" + line + "'");
            e.count = static_cast<std::size_t>(count);
            elements.push_back(e);
        }
        else if (key == "property" && !elements.empty())
        {
            std::string type;
            words >> type;
            Property p;
            if (type == "list")
            {
                std::string count_type, item_type;
                words >> count_type >> item_type;
                p.count_size = ply_type_size(count_type);
                p.size = ply_type_size(item_type);
                if (p.count_size == 0 || p.size == 0)
                    throw IOException(path + ": unknown PLY type in '" + line + "'");
            }
            else
            {
                p.size = ply_type_size(type);
                if (p.size == 0)
                    throw IOException(path + ": unknown PLY type in '" + line + "'");
            }
            elements.back().properties.push_back(p);
        }
    }
    PlyCounts counts;
    for (const Element& e : elements)
    {
        if (e.name == "vertex" || e.name == "vertices")
            counts.vertices = e.count;
        else if (e.name == "face" || e.name == "faces")
            counts.faces = e.count;
    }
    if (!binary)
        return counts;

    std::size_t pos = body;
    const std::size_t n = bytes.size();
    for (const Element& e : elements)
    {
        // An element without properties takes no bytes, whatever it declares: never loop over a
        // count a hostile header made up. Every item with properties takes at least one byte, so
        // a count beyond the bytes left is truncated without looking further.
        if (e.properties.empty())
            continue;
        if (e.count > n - std::min(pos, n))
            throw IOException(path + ": truncated binary PLY: element '" + e.name + "' declares " +
                              std::to_string(e.count) + " items but only " +
                              std::to_string(n - std::min(pos, n)) + " bytes remain");
        for (std::size_t item = 0; item < e.count; ++item)
        {
            for (const Property& p : e.properties)
            {
                if (p.count_size == 0)
                {
                    pos += p.size;
                    continue;
                }
                if (pos + p.count_size > n)
                {
                    pos = n + 1;
                    break;
                }
                std::uint64_t count = 0;
                for (std::size_t b = 0; b < p.count_size; ++b)
                {
                    const std::size_t at = big_endian ? b : p.count_size - 1 - b;
                    count = (count << 8) | static_cast<unsigned char>(bytes[pos + at]);
                }
                pos += p.count_size + static_cast<std::size_t>(count) * p.size;
            }
            if (pos > n)
                throw IOException(path + ": truncated binary PLY: element '" + e.name +
                                  "' declares " + std::to_string(e.count) +
                                  " items but the file ends in item " + std::to_string(item));
        }
    }
    return counts;
}

// A binary STL has an exact size; CGAL would otherwise retry a short one as ASCII and fail
// without saying why.
void check_binary_stl_size(const std::string& path, const std::vector<char>& bytes)
{
    std::size_t first = 0;
    while (first < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[first])))
        ++first;
    const bool looks_ascii = bytes.size() >= first + 6 &&
                             std::memcmp(bytes.data() + first, "solid", 5) == 0 &&
                             std::isspace(static_cast<unsigned char>(bytes[first + 5]));
    if (bytes.size() < 84)
    {
        if (!looks_ascii)
            throw IOException(path + ": truncated binary STL: " + std::to_string(bytes.size()) +
                              " bytes, the header alone needs 84");
        return;
    }
    std::uint32_t count = 0;
    for (std::size_t b = 0; b < 4; ++b)
        count |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[80 + b])) << (8 * b);
    const std::uint64_t expected = 84 + 50ull * count;
    // A binary file may start with "solid" too; only its exact size tells it apart.
    if (bytes.size() == expected || looks_ascii)
        return;
    if (bytes.size() < expected)
        throw IOException(path + ": truncated binary STL: header declares " +
                          std::to_string(count) + " triangles (" + std::to_string(expected) +
                          " bytes) but the file has " + std::to_string(bytes.size()) + " bytes");
}

// CGAL's OFF reader rejects an out-of-range index without saying where; re-scan an ASCII OFF
// file's faces so the message can name the polygon. Best effort: returns quietly on anything
// it does not understand and leaves the generic error to the caller.
void diagnose_off_indices(const std::string& path, const std::vector<char>& bytes)
{
    std::istringstream in(std::string(bytes.begin(), bytes.end()));
    std::vector<std::vector<std::string>> lines;
    std::string line;
    while (std::getline(in, line))
    {
        const std::size_t hash = line.find('#');
        if (hash != std::string::npos)
            line.erase(hash);
        std::istringstream words(line);
        std::vector<std::string> tokens;
        for (std::string w; words >> w;)
            tokens.push_back(w);
        if (!tokens.empty())
            lines.push_back(std::move(tokens));
    }
    if (lines.empty() || lines[0][0].size() < 3 ||
        lines[0][0].compare(lines[0][0].size() - 3, 3, "OFF") != 0)
        return;
    std::size_t row = 0;
    std::vector<std::string> counts(lines[0].begin() + 1, lines[0].end());
    if (counts.empty())
    {
        if (lines.size() < 2)
            return;
        counts = lines[++row];
    }
    ++row;
    if (counts.size() < 2)
        return;
    long long nv = 0, nf = 0;
    try
    {
        nv = std::stoll(counts[0]);
        nf = std::stoll(counts[1]);
    }
    catch (const std::exception&)
    {
        return;
    }
    if (nv < 0 || nf < 0)
        return;
    row += static_cast<std::size_t>(nv);
    for (long long f = 0; f < nf && row < lines.size(); ++f, ++row)
    {
        const std::vector<std::string>& t = lines[row];
        try
        {
            const long long k = std::stoll(t[0]);
            for (long long j = 1; j <= k && static_cast<std::size_t>(j) < t.size(); ++j)
            {
                const long long id = std::stoll(t[static_cast<std::size_t>(j)]);
                if (id < 0 || id >= nv)
                    throw MeshException(path + ": polygon " + std::to_string(f) +
                                        " refers to vertex " + std::to_string(id) +
                                        ", out of range (" + std::to_string(nv) + " vertices)");
            }
        }
        catch (const std::invalid_argument&)
        {
            return;
        }
        catch (const std::out_of_range&)
        {
            return;
        }
    }
}

bool read_soup(const std::string& path, Format format, std::vector<Point>& points,
               std::vector<Polygon>& polygons)
{
    const auto quiet = CGAL::parameters::verbose(false);
    switch (format)
    {
    case Format::Obj: return CGAL::IO::read_OBJ(path, points, polygons, quiet);
    case Format::Off: return CGAL::IO::read_OFF(path, points, polygons, quiet);
    case Format::Ply: return CGAL::IO::read_PLY(path, points, polygons, quiet);
    case Format::Stl: return CGAL::IO::read_STL(path, points, polygons, quiet);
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
    std::optional<PlyCounts> ply_counts;
    if (format == Format::Ply)
        ply_counts = check_ply_header(path, bytes);
    else if (format == Format::Stl)
        check_binary_stl_size(path, bytes);

    std::vector<Point> points;
    std::vector<Polygon> polygons;
    const bool read_ok = read_soup(path, format, points, polygons);

    // Check what was read even when CGAL failed: its OBJ reader, for one, rejects an index
    // out of range without saying which, and we want the message to name it.
    for (std::size_t p = 0; p < polygons.size(); ++p)
        for (std::size_t v : polygons[p])
            if (v >= points.size())
                throw MeshException(path + ": polygon " + std::to_string(p) +
                                    " refers to vertex " +
                                    std::to_string(static_cast<long long>(v)) +
                                    ", out of range (" + std::to_string(points.size()) +
                                    " vertices)");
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
        if (format == Format::Off)
            diagnose_off_indices(path, bytes);
        throw IOException(path + ": malformed " + std::string(format_name(format)) + " file");
    }
    if (ply_counts && (points.size() != ply_counts->vertices || polygons.size() != ply_counts->faces))
        throw IOException(path + ": PLY header declares " + std::to_string(ply_counts->vertices) +
                          " vertices and " + std::to_string(ply_counts->faces) +
                          " faces, but " + std::to_string(points.size()) + " and " +
                          std::to_string(polygons.size()) + " were read");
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
    for (const Polygon& poly : polygons)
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
        mesh.triangles.push_back({static_cast<std::uint32_t>(t[0]), static_cast<std::uint32_t>(t[1]),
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
