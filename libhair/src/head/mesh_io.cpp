#include "hair/head/mesh_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <system_error>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/exceptions.h>
#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/STL.h>

#include "hair/base/errors.h"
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
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        throw IOException(path + ": file not found");
    if (!std::filesystem::is_regular_file(path, ec))
        throw IOException(path + ": not a regular file");

    const std::vector<char> bytes = read_bytes(path);
    if (bytes.empty())
        throw MeshException(path + ": no triangles (empty file)");
    if (format == Format::Stl)
        detail::check_stl(path, bytes);

    std::vector<SoupPoint> points;
    std::vector<SoupPolygon> polygons;
    const bool read_ok = read_soup(path, format, bytes, points, polygons);

    // Check what was read even when CGAL failed: its OBJ reader, for one, rejects an index out of
    // range without saying which. For the text formats, a re-scan names the line and the value.
    const bool bad_index = std::any_of(polygons.begin(), polygons.end(), [&](const SoupPolygon& p) {
        return std::any_of(p.begin(), p.end(), [&](std::size_t v) { return v >= points.size(); });
    });
    const bool non_finite = std::any_of(points.begin(), points.end(), [](const SoupPoint& q) {
        return !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z);
    });
    if (!read_ok || bad_index || non_finite)
    {
        if (format == Format::Obj)
            detail::diagnose_obj(path, bytes);
    }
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
