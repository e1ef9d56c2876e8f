#include <gtest/gtest.h>

#include <limits>
#include <set>
#include <string>

#include <glm/geometric.hpp>

#include "hair/base/errors.h"
#include "hair/head/mesh_io.h"
#include "libhair/mesh_fixtures.h"

using namespace hair;
using namespace hair::test;

namespace {

// Every face of a convex mesh centred at `centre` must face away from it.
void expect_outward_convex(const TriangleMesh& m, glm::dvec3 centre)
{
    EXPECT_GT(signed_volume(m), 0.0);
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
        EXPECT_GT(glm::dot(triangle_normal(m, t), triangle_centroid(m, t) - centre), 0.0)
            << "triangle " << t;
}

void expect_octahedron(const TriangleMesh& m, const MeshLoadReport& r)
{
    EXPECT_EQ(m.vertex_count(), 6u);
    EXPECT_EQ(m.triangle_count(), 8u);
    EXPECT_EQ(r.dropped_degenerate, 0u);
    EXPECT_EQ(r.file_to_mesh_vertex.size(), r.file_vertices);
    expect_outward_convex(m, glm::dvec3(0.0));
}

std::string message_of(const std::string& path)
{
    try
    {
        load_mesh(path);
    }
    catch (const HairError& e)
    {
        return e.what();
    }
    return "";
}

} // namespace

TEST(MeshIo, ObjOctahedronLoadsWithExactCounts)
{
    TempDir dir;
    write_file(dir.file("octa.obj"), obj_text(octahedron()));
    MeshLoadReport r;
    const TriangleMesh m = load_mesh(dir.file("octa.obj"), &r);
    expect_octahedron(m, r);
    EXPECT_EQ(r.file_vertices, 6u);
    EXPECT_EQ(r.file_polygons, 8u);
    EXPECT_EQ(r.merged_vertices, 0u);
    EXPECT_EQ(r.flipped_triangles, 0u);
    // Nothing to merge or flip: the file's numbering and triangle order survive unchanged.
    const Soup s = octahedron();
    for (std::size_t t = 0; t < 8; ++t)
        EXPECT_EQ(m.triangles[t], (Triangle{s.faces[t][0], s.faces[t][1], s.faces[t][2]}));
}

TEST(MeshIo, AsciiPlyOctahedronLoadsWithExactCounts)
{
    TempDir dir;
    write_file(dir.file("octa.ply"), ply_ascii_text(octahedron()));
    MeshLoadReport r;
    expect_octahedron(load_mesh(dir.file("octa.ply"), &r), r);
    EXPECT_EQ(r.file_polygons, 8u);
}

TEST(MeshIo, BinaryPlyOctahedronLoadsWithExactCounts)
{
    TempDir dir;
    write_file(dir.file("octa.ply"), ply_binary_bytes(octahedron()));
    MeshLoadReport r;
    expect_octahedron(load_mesh(dir.file("octa.ply"), &r), r);
    EXPECT_EQ(r.file_vertices, 6u);
}

TEST(MeshIo, AsciiStlOctahedronLoadsWithExactCounts)
{
    TempDir dir;
    write_file(dir.file("octa.stl"), stl_ascii_text(octahedron()));
    MeshLoadReport r;
    expect_octahedron(load_mesh(dir.file("octa.stl"), &r), r);
    EXPECT_EQ(r.file_polygons, 8u);
}

TEST(MeshIo, BinaryStlOctahedronLoadsWithExactCounts)
{
    TempDir dir;
    write_file(dir.file("octa.stl"), stl_binary_bytes(octahedron()));
    MeshLoadReport r;
    expect_octahedron(load_mesh(dir.file("octa.stl"), &r), r);
    EXPECT_EQ(r.file_polygons, 8u);
}

TEST(MeshIo, OffOctahedronLoadsWithExactCounts)
{
    TempDir dir;
    write_file(dir.file("octa.off"), off_text(octahedron()));
    MeshLoadReport r;
    expect_octahedron(load_mesh(dir.file("octa.off"), &r), r);
}

TEST(MeshIo, ExtensionIsCaseInsensitive)
{
    TempDir dir;
    write_file(dir.file("octa.OBJ"), obj_text(octahedron()));
    EXPECT_EQ(load_mesh(dir.file("octa.OBJ")).triangle_count(), 8u);
}

TEST(MeshIo, QuadsAreFanTriangulated)
{
    TempDir dir;
    write_file(dir.file("cube.obj"), obj_text(cube_quads()));
    write_file(dir.file("cube.ply"), ply_binary_bytes(cube_quads()));
    write_file(dir.file("cube.off"), off_text(cube_quads()));
    for (const char* name : {"cube.obj", "cube.ply", "cube.off"})
    {
        MeshLoadReport r;
        const TriangleMesh m = load_mesh(dir.file(name), &r);
        EXPECT_EQ(r.file_polygons, 6u) << name;
        EXPECT_EQ(m.vertex_count(), 8u) << name;
        ASSERT_EQ(m.triangle_count(), 12u) << name;
        expect_outward_convex(m, glm::dvec3(0.5));
        // Fan from the first vertex: quad (0 4 6 2) becomes (0 4 6) and (0 6 2).
        EXPECT_EQ(m.triangles[0], (Triangle{0, 4, 6})) << name;
        EXPECT_EQ(m.triangles[1], (Triangle{0, 6, 2})) << name;
        double area = 0.0;
        for (std::size_t t = 0; t < m.triangle_count(); ++t)
            area += triangle_area(m, t);
        EXPECT_DOUBLE_EQ(area, 6.0) << name;
    }
}

TEST(MeshIo, DuplicateVerticesAreMergedAndMapped)
{
    TempDir dir;
    const Soup soup = unwelded(octahedron());
    write_file(dir.file("octa.obj"), obj_text(soup));
    MeshLoadReport r;
    const TriangleMesh m = load_mesh(dir.file("octa.obj"), &r);
    EXPECT_EQ(r.file_vertices, 24u);
    EXPECT_EQ(r.merged_vertices, 18u);
    expect_octahedron(m, r);
    ASSERT_EQ(r.file_to_mesh_vertex.size(), 24u);
    for (std::size_t v = 0; v < 24; ++v)
    {
        ASSERT_LT(r.file_to_mesh_vertex[v], m.vertex_count());
        EXPECT_EQ(m.positions[r.file_to_mesh_vertex[v]], soup.positions[v]) << "file vertex " << v;
    }
}

TEST(MeshIo, NegativeZeroMergesWithPositiveZero)
{
    TempDir dir;
    write_file(dir.file("tri.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv -0 -0 0\nf 1 2 3\nf 4 3 2\n");
    MeshLoadReport r;
    const TriangleMesh m = load_mesh(dir.file("tri.obj"), &r);
    EXPECT_EQ(m.vertex_count(), 3u);
    EXPECT_EQ(r.file_to_mesh_vertex[3], r.file_to_mesh_vertex[0]);
}

TEST(MeshIo, InconsistentWindingIsMadeConsistentAndOutward)
{
    TempDir dir;
    Soup soup = octahedron();
    std::swap(soup.faces[1][1], soup.faces[1][2]);
    std::swap(soup.faces[6][1], soup.faces[6][2]);
    write_file(dir.file("octa.obj"), obj_text(soup));
    MeshLoadReport r;
    const TriangleMesh m = load_mesh(dir.file("octa.obj"), &r);
    expect_octahedron(m, r);
    EXPECT_EQ(r.flipped_triangles, 2u);
}

TEST(MeshIo, InsideOutMeshIsTurnedOutward)
{
    TempDir dir;
    Soup soup = octahedron();
    for (Face& f : soup.faces)
        std::swap(f[1], f[2]);
    write_file(dir.file("octa.off"), off_text(soup));
    MeshLoadReport r;
    const TriangleMesh m = load_mesh(dir.file("octa.off"), &r);
    expect_octahedron(m, r);
    EXPECT_EQ(r.flipped_triangles, 8u);
}

TEST(MeshIo, OpenInsideOutMeshIsTurnedOutward)
{
    // A sphere with its bottom cap cut away, like a head open at the neck, stored inside out.
    const TriangleMesh sphere = uv_sphere(1.0, 12, 16);
    Soup soup;
    soup.positions = sphere.positions;
    for (std::size_t t = 0; t < sphere.triangle_count(); ++t)
        if (triangle_centroid(sphere, t).y > -0.5)
        {
            const Triangle& tri = sphere.triangles[t];
            soup.faces.push_back({tri[0], tri[2], tri[1]});
        }
    TempDir dir;
    write_file(dir.file("cap.ply"), ply_ascii_text(soup));
    MeshLoadReport r;
    const TriangleMesh m = load_mesh(dir.file("cap.ply"), &r);
    EXPECT_EQ(m.triangle_count(), soup.faces.size());
    EXPECT_EQ(r.flipped_triangles, soup.faces.size());
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
        EXPECT_GT(glm::dot(triangle_normal(m, t), triangle_centroid(m, t)), 0.0)
            << "triangle " << t;
}

TEST(MeshIo, DegenerateTrianglesAreDropped)
{
    TempDir dir;
    // A repeated index, a zero-area (collinear) triangle and a two-vertex polygon.
    write_file(dir.file("deg.obj"),
               obj_text(octahedron()) + "v 2 0 0\nv 3 0 0\nf 1 1 3\nf 1 7 8\nf 1 2\n");
    MeshLoadReport r;
    const TriangleMesh m = load_mesh(dir.file("deg.obj"), &r);
    EXPECT_EQ(m.triangle_count(), 8u);
    EXPECT_EQ(r.dropped_degenerate, 3u);
    // Unreferenced file vertices still map somewhere valid.
    EXPECT_EQ(m.vertex_count(), 8u);
    EXPECT_EQ(r.file_to_mesh_vertex.size(), 8u);
}

TEST(MeshIo, RejectsEmptyFilesWithMeshException)
{
    TempDir dir;
    for (const char* name : {"e.obj", "e.ply", "e.stl", "e.off"})
    {
        write_file(dir.file(name), "");
        EXPECT_THROW(load_mesh(dir.file(name)), MeshException) << name;
        EXPECT_NE(message_of(dir.file(name)).find("no triangles"), std::string::npos) << name;
    }
}

TEST(MeshIo, RejectsObjWithoutFacesWithMeshException)
{
    TempDir dir;
    write_file(dir.file("pts.obj"), "# only points\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
    EXPECT_THROW(load_mesh(dir.file("pts.obj")), MeshException);
    write_file(dir.file("nofaces.ply"), ply_binary_bytes(Soup{octahedron().positions, {}}));
    EXPECT_THROW(load_mesh(dir.file("nofaces.ply")), MeshException);
}

TEST(MeshIo, RejectsNonFiniteCoordinatesNamingTheVertex)
{
    TempDir dir;
    Soup soup = octahedron();
    soup.positions[2].y = std::numeric_limits<double>::quiet_NaN();
    write_file(dir.file("nan.ply"), ply_binary_bytes(soup));
    EXPECT_THROW(load_mesh(dir.file("nan.ply")), MeshException);
    EXPECT_NE(message_of(dir.file("nan.ply")).find("vertex 2"), std::string::npos);

    soup.positions[2].y = std::numeric_limits<double>::infinity();
    write_file(dir.file("inf.stl"), stl_binary_bytes(soup));
    EXPECT_THROW(load_mesh(dir.file("inf.stl")), MeshException);

    // Text formats cannot even parse "nan"; that is still a typed error, not a crash.
    write_file(dir.file("nan.obj"), "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_THROW(load_mesh(dir.file("nan.obj")), IOException);
}

TEST(MeshIo, RejectsOutOfRangeIndicesNamingThePolygon)
{
    TempDir dir;
    write_file(dir.file("oor.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n");
    EXPECT_THROW(load_mesh(dir.file("oor.obj")), MeshException);
    EXPECT_NE(message_of(dir.file("oor.obj")).find("face 1"), std::string::npos)
        << message_of(dir.file("oor.obj"));

    write_file(dir.file("far.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n");
    EXPECT_THROW(load_mesh(dir.file("far.obj")), IOException);

    Soup soup = octahedron();
    soup.faces[3][1] = 6;
    write_file(dir.file("oor.off"), off_text(soup));
    EXPECT_THROW(load_mesh(dir.file("oor.off")), MeshException);
    write_file(dir.file("oor.ply"), ply_binary_bytes(soup));
    EXPECT_THROW(load_mesh(dir.file("oor.ply")), MeshException);
    EXPECT_NE(message_of(dir.file("oor.ply")).find("polygon 3"), std::string::npos);
}

TEST(MeshIo, RejectsTruncatedBinaryPly)
{
    TempDir dir;
    const std::string full = ply_binary_bytes(octahedron());
    // Cut in the face block, in the vertex block and right after the header.
    const std::size_t header = full.find("end_header\n") + 11;
    for (std::size_t keep : {full.size() - 5, header + 30, header})
    {
        write_file(dir.file("cut.ply"), full.substr(0, keep));
        EXPECT_THROW(load_mesh(dir.file("cut.ply")), IOException) << "kept " << keep;
        EXPECT_NE(message_of(dir.file("cut.ply")).find("truncated"), std::string::npos);
    }
}

TEST(MeshIo, RejectsTruncatedBinaryStl)
{
    TempDir dir;
    const std::string full = stl_binary_bytes(octahedron());
    for (std::size_t keep : {full.size() - 1, std::size_t{84 + 50 * 3 + 7}, std::size_t{40}})
    {
        write_file(dir.file("cut.stl"), full.substr(0, keep));
        EXPECT_THROW(load_mesh(dir.file("cut.stl")), IOException) << "kept " << keep;
        EXPECT_NE(message_of(dir.file("cut.stl")).find("truncated"), std::string::npos);
    }
}

TEST(MeshIo, RejectsGarbageAndMalformedFiles)
{
    TempDir dir;
    write_file(dir.file("junk.ply"), "this is not a ply file\n");
    EXPECT_THROW(load_mesh(dir.file("junk.ply")), IOException);
    write_file(dir.file("junk.off"), "OFF\n3 1 0\n0 0 0\n1 0\n");
    EXPECT_THROW(load_mesh(dir.file("junk.off")), IOException);
    write_file(dir.file("junk.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nbogus line\nf 1 2 3\n");
    EXPECT_THROW(load_mesh(dir.file("junk.obj")), IOException);
    write_file(dir.file("junk.stl"), "solid x\nfacet normal 0 0 0\nouter loop\nvertex 0 0\n");
    EXPECT_THROW(load_mesh(dir.file("junk.stl")), IOException);
}

TEST(MeshIo, RejectsUnknownExtensionNamingTheFile)
{
    TempDir dir;
    write_file(dir.file("octa.xyz"), obj_text(octahedron()));
    EXPECT_THROW(load_mesh(dir.file("octa.xyz")), IOException);
    EXPECT_NE(message_of(dir.file("octa.xyz")).find("octa.xyz"), std::string::npos);
    write_file(dir.file("noext"), obj_text(octahedron()));
    EXPECT_THROW(load_mesh(dir.file("noext")), IOException);
}

TEST(MeshIo, RejectsMissingFileNamingIt)
{
    TempDir dir;
    EXPECT_THROW(load_mesh(dir.file("missing.obj")), IOException);
    EXPECT_NE(message_of(dir.file("missing.obj")).find("missing.obj"), std::string::npos);
    EXPECT_THROW(load_mesh(dir.file("")), IOException);
}
