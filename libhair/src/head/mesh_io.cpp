#include "hair/head/mesh_io.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/exceptions.h>
#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/STL.h>

#include "hair/base/errors.h"
#include "hair/base/input_file.h"
#include "hair/base/text.h"
#include "head/mesh_soup.h"

namespace hair {

namespace {

// The formats are read by the readers of head/mesh_soup.h; only OBJ and STL go through CGAL's.
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using detail::printable;
using detail::SoupPoint;
using detail::SoupPolygon;

enum class Format
{
    Obj,
    Off,
    Ply,
    Stl
};

Format format_of(const std::string& path)
{
    const std::string ext = lower_extension(path);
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

// Upper bounds of what reading takes per byte of a mesh file, its bytes included: the densest text
// is "f 1 2 3" lines of 8 bytes, each a polygon of 3 indices (about 72 bytes with its heap block)
// that the repair then copies and merges; "v 0 0 0" lines give 48 bytes (CGAL's point and the
// soup's). A binary file holds at least 12 bytes a vertex and 16 a face (STL: 50 a triangle).
constexpr std::uint64_t text_mesh_memory_per_byte = 24;
constexpr std::uint64_t binary_mesh_memory_per_byte = 12;
// What a binary STL may carry after its triangles (NULs or whitespace some writers pad with).
constexpr std::uint64_t max_stl_padding = 64 * 1024;
// The bytes a mesh's format is recognised from before the file is read.
constexpr std::size_t prefix_bytes = 4096;

// What the first bytes and the size say, before the whole file is read: a file that is not of
// its format is refused from them (a 2 GiB sparse file in microseconds, not after reading it), and
// whether the file is text, so that a NUL byte in it is named as one. A binary STL's size is exact.
bool check_first_bytes(const std::string& path, Format format, const std::string& first,
                       std::uint64_t size)
{
    const std::vector<char> head(first.begin(), first.end());
    const std::string_view first_line = std::string_view(first).substr(0, first.find('\n'));
    switch (format)
    {
    case Format::Obj:
        break;
    case Format::Off:
    {
        detail::Tokens tokens(head, 0, true);
        tokens.next();
        if (tokens.next() == "BINARY")
            return false;
        break;
    }
    case Format::Ply:
    {
        std::size_t word = 0;
        while (word < first_line.size() && detail::is_space(first_line[word]))
            ++word;
        const std::string_view ply = first_line.substr(word, 3);
        if (ply != "ply" ||
            (first_line.size() > word + 3 && !detail::is_space(first_line[word + 3])))
            throw IOException(path + ": not a PLY file (no 'ply' on the first line)");
        // Not checked for NUL bytes even when ASCII: read_ply names any unprintable byte (\x00)
        // where its header or values stop reading, and a header's comments may hold any byte.
        return false;
    }
    case Format::Stl:
    {
        std::size_t at = 0;
        while (at < head.size() && detail::is_space(head[at]))
            ++at;
        const bool solid = first.compare(at, 5, "solid") == 0;
        const bool text = std::all_of(head.begin(), head.end(), [](char c) {
            const auto u = static_cast<unsigned char>(c);
            return (u >= 0x20 && u < 0x7f) || detail::is_space(c);
        });
        if (solid && text)
            return false; // check_stl decides from the whole file whether it is text
        if (size < 84)
            return false; // check_stl says it is truncated
        std::uint32_t count = 0;
        for (std::size_t b = 0; b < 4; ++b)
            count |= static_cast<std::uint32_t>(static_cast<unsigned char>(head[80 + b]))
                     << (8 * b);
        const std::uint64_t expected = 84 + 50ull * count;
        if (count == 0)
            throw MeshException(path + ": no triangles (its binary STL header declares 0)");
        if (size > expected + max_stl_padding)
            throw IOException(path + ": binary STL header declares " + std::to_string(count) +
                              " triangles (" + std::to_string(expected) +
                              " bytes) but the file has " + std::to_string(size) + " bytes");
        return false;
    }
    }
    check_no_nul(path, first);
    return true;
}

// CGAL's readers need CGAL's points; the soup keeps plain ones.
template <class Reader>
bool read_with_cgal(Reader&& read, std::vector<SoupPoint>& points)
{
    std::vector<Point> cgal_points;
    const bool ok = read(cgal_points);
    points.reserve(cgal_points.size());
    for (const Point& p : cgal_points)
        points.push_back({p.x(), p.y(), p.z()});
    return ok;
}

bool read_soup(const std::string& path, Format format, const std::vector<char>& bytes,
               std::vector<SoupPoint>& points, std::vector<SoupPolygon>& polygons)
{
    const auto quiet = CGAL::parameters::verbose(false);
    const std::size_t file_size = bytes.size();
    SoupPolygon::limit = file_size;
    try
    {
        switch (format)
        {
        case Format::Obj:
            return read_with_cgal(
                [&](std::vector<Point>& p) { return CGAL::IO::read_OBJ(path, p, polygons, quiet); },
                points);
        case Format::Off:
            detail::read_off(path, bytes, points, polygons);
            return true;
        case Format::Ply:
            detail::read_ply(path, bytes, points, polygons);
            return true;
        case Format::Stl:
            return read_with_cgal(
                [&](std::vector<Point>& p) { return CGAL::IO::read_STL(path, p, polygons, quiet); },
                points);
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

} // namespace

TriangleMesh load_mesh(const std::string& path, MeshLoadReport* report)
{
    const Format format = format_of(path);
    const std::uint64_t size = regular_file_size(path);
    if (size == 0)
        throw MeshException(path + ": no triangles (empty file)");
    const bool text = check_first_bytes(path, format, read_file_prefix(path, prefix_bytes), size);
    const std::vector<char> bytes = read_file_bytes_bounded(
        path, {std::string(format_name(format)) + " mesh",
               text ? text_mesh_memory_per_byte : binary_mesh_memory_per_byte,
               default_memory_budget_bytes, text});
    if (format == Format::Stl)
        detail::check_stl(path, bytes);

    std::vector<SoupPoint> points;
    std::vector<SoupPolygon> polygons;
    const bool read_ok = read_soup(path, format, bytes, points, polygons);

    // Check what was read even when CGAL failed: its OBJ reader, for one, rejects an index out of
    // range without saying which. For the text formats, a re-scan names the line and the value.
    // An OBJ is always re-scanned: CGAL reads indices as int and ends a face at one that overflows
    // (4000000000 left a degenerate face that was dropped, and the mesh accepted).
    if (format == Format::Obj)
        detail::diagnose_obj(path, bytes);
    for (std::size_t p = 0; p < polygons.size(); ++p)
        for (std::size_t v : polygons[p])
            if (v >= points.size())
                throw MeshException(path + ": polygon " + std::to_string(p) + " refers to vertex " +
                                    std::to_string(static_cast<long long>(v)) + ", out of range (" +
                                    std::to_string(points.size()) + " vertices)");
    for (std::size_t v = 0; v < points.size(); ++v)
    {
        const SoupPoint& q = points[v];
        if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z))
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

    TriangleMesh mesh = detail::repair_soup(path, points, polygons, rep);
    if (report)
        *report = std::move(rep);
    return mesh;
}

} // namespace hair
