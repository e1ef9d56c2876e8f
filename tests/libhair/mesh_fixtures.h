#pragma once

// Small meshes built in code and writers for every format load_mesh reads, so that loader and
// head tests need no fixture files in the repository.

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include <glm/geometric.hpp>

#include "hair/geometry/mesh.h"

namespace hair::test {

using Face = std::vector<std::uint32_t>;

//! A polygon soup as a file would store it.
struct Soup
{
    std::vector<glm::dvec3> positions;
    std::vector<Face> faces;
};

//! A directory under the system temp dir, removed with everything in it on destruction.
class TempDir
{
public:
    TempDir()
    {
        static std::atomic<int> counter{0};
        path_ = std::filesystem::temp_directory_path() /
                ("hair_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~TempDir()
    {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    std::string file(const std::string& name) const { return (path_ / name).string(); }

private:
    std::filesystem::path path_;
};

inline void write_file(const std::string& path, const std::string& bytes)
{
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

//! Unit octahedron: vertices +-X, +-Y, +-Z; 8 triangles counter-clockwise seen from outside.
inline Soup octahedron()
{
    Soup s;
    s.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (int sx = 0; sx < 2; ++sx)
        for (int sy = 0; sy < 2; ++sy)
            for (int sz = 0; sz < 2; ++sz)
            {
                const auto x = static_cast<std::uint32_t>(sx);
                const auto y = static_cast<std::uint32_t>(2 + sy);
                const auto z = static_cast<std::uint32_t>(4 + sz);
                // An odd number of negative axes mirrors the octant, which reverses the winding.
                if ((sx + sy + sz) % 2 == 0)
                    s.faces.push_back({x, y, z});
                else
                    s.faces.push_back({x, z, y});
            }
    return s;
}

//! Unit cube [0,1]^3 as 6 outward quads.
inline Soup cube_quads()
{
    Soup s;
    for (int i = 0; i < 8; ++i)
        s.positions.push_back({i & 1, (i >> 1) & 1, (i >> 2) & 1});
    s.faces = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    return s;
}

//! Every face gets its own copies of its vertices (as unwelded exports do).
inline Soup unwelded(const Soup& in)
{
    Soup s;
    for (const Face& f : in.faces)
    {
        Face g;
        for (std::uint32_t v : f)
        {
            g.push_back(static_cast<std::uint32_t>(s.positions.size()));
            s.positions.push_back(in.positions[v]);
        }
        s.faces.push_back(g);
    }
    return s;
}

//! UV sphere about `centre`, triangles counter-clockwise seen from outside.
inline TriangleMesh uv_sphere(double radius, int stacks, int slices,
                              glm::dvec3 centre = glm::dvec3(0.0))
{
    TriangleMesh m;
    const double pi = std::numbers::pi;
    m.positions.push_back(centre + glm::dvec3(0, radius, 0));
    for (int i = 1; i < stacks; ++i)
        for (int j = 0; j < slices; ++j)
        {
            const double theta = pi * i / stacks;
            const double phi = 2.0 * pi * j / slices;
            m.positions.push_back(centre + radius * glm::dvec3(std::sin(theta) * std::cos(phi),
                                                               std::cos(theta),
                                                               std::sin(theta) * std::sin(phi)));
        }
    m.positions.push_back(centre + glm::dvec3(0, -radius, 0));
    const auto ring = [&](int i, int j) {
        return static_cast<std::uint32_t>(1 + (i - 1) * slices + (j % slices));
    };
    const auto bottom = static_cast<std::uint32_t>(m.positions.size() - 1);
    for (int j = 0; j < slices; ++j)
    {
        m.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
        for (int i = 1; i + 1 < stacks; ++i)
        {
            m.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
            m.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
        }
        m.triangles.push_back({ring(stacks - 1, j), bottom, ring(stacks - 1, j + 1)});
    }
    // Fix the winding by geometry rather than trusting the index bookkeeping above.
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
        if (glm::dot(triangle_normal(m, t), triangle_centroid(m, t) - centre) < 0.0)
            std::swap(m.triangles[t][1], m.triangles[t][2]);
    return m;
}

inline Soup soup_of(const TriangleMesh& m)
{
    Soup s;
    s.positions = m.positions;
    for (const Triangle& t : m.triangles)
        s.faces.push_back({t[0], t[1], t[2]});
    return s;
}

//! Sum over triangles of dot(centroid - c, n) * area about the area centroid c: positive when
//! the mesh faces outward (three times the enclosed volume for a closed mesh).
inline double signed_volume(const TriangleMesh& m)
{
    double area = 0.0;
    glm::dvec3 c(0.0);
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
    {
        area += triangle_area(m, t);
        c += triangle_area(m, t) * triangle_centroid(m, t);
    }
    c /= area;
    double v = 0.0;
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
        v += glm::dot(triangle_centroid(m, t) - c, triangle_normal(m, t)) * triangle_area(m, t);
    return v;
}

inline std::string obj_text(const Soup& s)
{
    std::ostringstream out;
    out.precision(17);
    out << "# test mesh\n";
    for (const glm::dvec3& p : s.positions)
        out << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
    for (const Face& f : s.faces)
    {
        out << 'f';
        for (std::uint32_t v : f)
            out << ' ' << v + 1;
        out << '\n';
    }
    return out.str();
}

inline std::string off_text(const Soup& s)
{
    std::ostringstream out;
    out.precision(17);
    out << "OFF\n" << s.positions.size() << ' ' << s.faces.size() << " 0\n";
    for (const glm::dvec3& p : s.positions)
        out << p.x << ' ' << p.y << ' ' << p.z << '\n';
    for (const Face& f : s.faces)
    {
        out << f.size();
        for (std::uint32_t v : f)
            out << ' ' << v;
        out << '\n';
    }
    return out.str();
}

inline std::string ply_header(const Soup& s, const char* format)
{
    std::ostringstream out;
    out << "ply\nformat " << format << " 1.0\nelement vertex " << s.positions.size()
        << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << s.faces.size()
        << "\nproperty list uchar int vertex_indices\nend_header\n";
    return out.str();
}

inline std::string ply_ascii_text(const Soup& s)
{
    std::ostringstream out;
    out << ply_header(s, "ascii");
    for (const glm::dvec3& p : s.positions)
        out << p.x << ' ' << p.y << ' ' << p.z << '\n';
    for (const Face& f : s.faces)
    {
        out << f.size();
        for (std::uint32_t v : f)
            out << ' ' << v;
        out << '\n';
    }
    return out.str();
}

template <typename T>
void append_le(std::string& out, T value)
{
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T)); // the test machines are little-endian
    out.append(bytes, sizeof(T));
}

inline std::string ply_binary_bytes(const Soup& s)
{
    std::string out = ply_header(s, "binary_little_endian");
    for (const glm::dvec3& p : s.positions)
    {
        append_le(out, static_cast<float>(p.x));
        append_le(out, static_cast<float>(p.y));
        append_le(out, static_cast<float>(p.z));
    }
    for (const Face& f : s.faces)
    {
        append_le(out, static_cast<std::uint8_t>(f.size()));
        for (std::uint32_t v : f)
            append_le(out, static_cast<std::int32_t>(v));
    }
    return out;
}

inline std::string stl_ascii_text(const Soup& s)
{
    std::ostringstream out;
    out.precision(17);
    out << "solid test\n";
    for (const Face& f : s.faces)
    {
        out << "facet normal 0 0 0\nouter loop\n";
        for (std::uint32_t v : f)
            out << "vertex " << s.positions[v].x << ' ' << s.positions[v].y << ' '
                << s.positions[v].z << '\n';
        out << "endloop\nendfacet\n";
    }
    out << "endsolid test\n";
    return out.str();
}

//! Binary STL of a triangle soup; the 80-byte header deliberately does not start with "solid".
inline std::string stl_binary_bytes(const Soup& s)
{
    std::string out(80, ' ');
    out.replace(0, 11, "binary test");
    append_le(out, static_cast<std::uint32_t>(s.faces.size()));
    for (const Face& f : s.faces)
    {
        for (int k = 0; k < 3; ++k)
            append_le(out, 0.0f);
        for (std::uint32_t v : f)
        {
            append_le(out, static_cast<float>(s.positions[v].x));
            append_le(out, static_cast<float>(s.positions[v].y));
            append_le(out, static_cast<float>(s.positions[v].z));
        }
        append_le(out, std::uint16_t{0});
    }
    return out;
}

} // namespace hair::test
