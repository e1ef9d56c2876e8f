#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include <glm/geometric.hpp>

#include "hair/base/errors.h"
#include "hair/head/head.h"
#include "hair/base/units.h"
#include "libhair/mesh_fixtures.h"

using namespace hair;
using namespace hair::test;

namespace {

std::string message_of_index_list(const std::string& path)
{
    try
    {
        read_index_list(path);
    }
    catch (const IOException& e)
    {
        return e.what();
    }
    return "";
}

// The octahedron with every face carrying its own vertex copies: file vertex 3t+k is corner k of
// face t, so a vertex list in file numbering only works through file_to_mesh_vertex.
std::string unwelded_octahedron_obj()
{
    return obj_text(unwelded(octahedron()));
}

} // namespace

TEST(Sha256, AbcFileMatchesKnownDigest)
{
    TempDir dir;
    write_file(dir.file("abc.txt"), "abc");
    EXPECT_EQ(sha256_file(dir.file("abc.txt")),
              "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    write_file(dir.file("empty.txt"), "");
    EXPECT_EQ(sha256_file(dir.file("empty.txt")),
              "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Sha256, LargeFileSpanningSeveralReadsHashesWhole)
{
    TempDir dir;
    // One million 'a': the FIPS 180-2 long test vector, bigger than one read buffer.
    write_file(dir.file("a.txt"), std::string(1000000, 'a'));
    EXPECT_EQ(sha256_file(dir.file("a.txt")),
              "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, MissingFileThrowsIOException)
{
    TempDir dir;
    EXPECT_THROW(sha256_file(dir.file("nope.txt")), IOException);
}

TEST(ScalpIndexList, ParsesCommentsBlankLinesAndCrlf)
{
    TempDir dir;
    write_file(dir.file("list.txt"), "# header\n3\n\n  7  # seven\r\n0\n   \n4294967295\n");
    EXPECT_EQ(read_index_list(dir.file("list.txt")),
              (std::vector<std::uint32_t>{3, 7, 0, 4294967295u}));
}

TEST(ScalpIndexList, RejectsBadLinesNamingFileAndLine)
{
    TempDir dir;
    const std::string path = dir.file("bad.txt");
    for (const char* bad : {"-1", "12abc", "1 2", "x", "1.5", "4294967296", "+3"})
    {
        write_file(path, std::string("# ok\n5\n") + bad + "\n");
        EXPECT_THROW(read_index_list(path), IOException) << bad;
        EXPECT_NE(message_of_index_list(path).find(path + ":3"), std::string::npos)
            << bad << ": " << message_of_index_list(path);
    }
    EXPECT_THROW(read_index_list(dir.file("missing.txt")), IOException);
}

TEST(HeadScalp, VertexListSidecarUsesFileNumbering)
{
    TempDir dir;
    write_file(dir.file("octa.obj"), unwelded_octahedron_obj());
    // The four faces around +Y (vertex 2): list every file copy of their corners.
    const Soup s = octahedron();
    std::string list = "# upper half\n";
    std::size_t upper = 0;
    for (std::size_t t = 0; t < s.faces.size(); ++t)
        if (s.faces[t][0] == 2 || s.faces[t][1] == 2 || s.faces[t][2] == 2)
        {
            ++upper;
            for (int k = 0; k < 3; ++k)
                list += std::to_string(3 * t + static_cast<std::size_t>(k)) + "\n";
        }
    write_file(dir.file("octa_scalp_vertices.txt"), list);
    const Head head = Head::load(dir.file("octa.obj"), make_length_unit("cm"));
    EXPECT_EQ(head.scalp_source(), ScalpSource::VertexList);
    ASSERT_EQ(head.scalp_triangles().size(), upper);
    for (std::uint32_t t : head.scalp_triangles())
        EXPECT_GT(triangle_centroid(head.mesh(), t).y, 0.0) << "triangle " << t;
    EXPECT_EQ(head.mesh().vertex_count(), 6u);
}

TEST(HeadScalp, VertexListNeedsAllThreeVerticesOfATriangle)
{
    TempDir dir;
    write_file(dir.file("octa.obj"), obj_text(octahedron()));
    // +X, +Y, +Z and -X: only faces (+X +Y +Z) and (-X +Y +Z) have all corners listed.
    write_file(dir.file("octa_scalp_vertices.txt"), "0\n1\n2\n4\n");
    const Head head = Head::load(dir.file("octa.obj"), make_length_unit("cm"));
    EXPECT_EQ(head.scalp_triangles().size(), 2u);
}

TEST(HeadScalp, TriangleSidecarTakesPrecedenceOverVertexList)
{
    TempDir dir;
    write_file(dir.file("octa.obj"), obj_text(octahedron()));
    write_file(dir.file("octa_scalp_vertices.txt"), "0\n2\n4\n");
    write_file(dir.file("octa.scalp.txt"), "5\n3\n3\n");
    const Head head = Head::load(dir.file("octa.obj"), make_length_unit("cm"));
    EXPECT_EQ(head.scalp_source(), ScalpSource::SidecarTriangles);
    EXPECT_EQ(head.scalp_triangles(), (std::vector<std::uint32_t>{3, 5}));
    EXPECT_TRUE(head.is_scalp(3));
    EXPECT_FALSE(head.is_scalp(4));
    EXPECT_FALSE(head.is_scalp(1000));
}

TEST(HeadScalp, ExplicitScalpFileOverridesSidecars)
{
    TempDir dir;
    write_file(dir.file("octa.obj"), obj_text(octahedron()));
    write_file(dir.file("octa.scalp.txt"), "5\n");
    write_file(dir.file("mine.txt"), "1\n2\n");
    const Head a = Head::load(dir.file("octa.obj"), make_length_unit("cm"), dir.file("mine.txt"));
    EXPECT_EQ(a.scalp_source(), ScalpSource::Explicit);
    EXPECT_EQ(a.scalp_triangles(), (std::vector<std::uint32_t>{1, 2}));

    write_file(dir.file("mine_vertices.txt"), "0\n2\n4\n");
    const Head b =
        Head::load(dir.file("octa.obj"), make_length_unit("cm"), dir.file("mine_vertices.txt"));
    EXPECT_EQ(b.scalp_source(), ScalpSource::VertexList);
    EXPECT_EQ(b.scalp_triangles(), (std::vector<std::uint32_t>{0}));
}

TEST(HeadScalp, OutOfRangeIndicesInScalpFilesNameFileAndIndex)
{
    TempDir dir;
    write_file(dir.file("octa.obj"), obj_text(octahedron()));
    write_file(dir.file("octa.scalp.txt"), "1\n8\n");
    try
    {
        Head::load(dir.file("octa.obj"), make_length_unit("cm"));
        FAIL() << "expected IOException";
    }
    catch (const IOException& e)
    {
        const std::string what = e.what();
        EXPECT_NE(what.find("octa.scalp.txt"), std::string::npos) << what;
        EXPECT_NE(what.find(" 8 "), std::string::npos) << what;
    }
    std::filesystem::remove(dir.file("octa.scalp.txt"));
    write_file(dir.file("octa_scalp_vertices.txt"), "0\n2\n6\n");
    try
    {
        Head::load(dir.file("octa.obj"), make_length_unit("cm"));
        FAIL() << "expected IOException";
    }
    catch (const IOException& e)
    {
        const std::string what = e.what();
        EXPECT_NE(what.find("octa_scalp_vertices.txt"), std::string::npos) << what;
        EXPECT_NE(what.find(" 6 "), std::string::npos) << what;
    }
}

TEST(HeadScalp, DefaultRulePicksTheUpperCapOfASphere)
{
    const TriangleMesh sphere = uv_sphere(10.0, 24, 32);
    const Head head(sphere, make_length_unit("cm"));
    EXPECT_EQ(head.scalp_source(), ScalpSource::DefaultRule);
    ASSERT_FALSE(head.scalp_triangles().empty());
    EXPECT_LT(head.scalp_triangles().size(), sphere.triangle_count());
    bool has_top = false;
    for (std::uint32_t t : head.scalp_triangles())
    {
        const glm::dvec3 c = triangle_centroid(head.mesh(), t);
        // The plane runs from 88% of the height at the front to 28% at the back.
        EXPECT_GT(c.y, -10.0 + 20.0 * 0.28 - 1.0) << "triangle " << t;
        has_top = has_top || c.y > 9.0;
    }
    EXPECT_TRUE(has_top);
    const double sphere_area = 4.0 * 3.141592653589793 * 100.0;
    EXPECT_GT(head.scalp_area_cm2(), 0.2 * sphere_area);
    EXPECT_LT(head.scalp_area_cm2(), 0.7 * sphere_area);
}

TEST(HeadScalp, DefaultRuleIsUsedWhenNoSidecarExists)
{
    TempDir dir;
    write_file(dir.file("ball.obj"), obj_text(soup_of(uv_sphere(1.0, 12, 16))));
    const Head head = Head::load(dir.file("ball.obj"), make_length_unit("cm"));
    EXPECT_EQ(head.scalp_source(), ScalpSource::DefaultRule);
    EXPECT_EQ(head.scalp_triangles(), Head::default_scalp_rule(head.mesh()));
}

TEST(HeadScalp, ScalpAreaCm2UsesUnits)
{
    const TriangleMesh sphere = uv_sphere(10.0, 16, 24);
    const Head in_cm(sphere, make_length_unit("cm"));
    const Head in_mm(sphere, make_length_unit("mm"));
    EXPECT_DOUBLE_EQ(in_cm.scalp_area(), in_mm.scalp_area());
    EXPECT_NEAR(in_cm.scalp_area_cm2(), 100.0 * in_mm.scalp_area_cm2(),
                1e-9 * in_cm.scalp_area_cm2());
    const Head in_dm(sphere, make_length_unit("dm"));
    EXPECT_NEAR(in_dm.scalp_area_cm2(), 100.0 * in_cm.scalp_area_cm2(),
                1e-9 * in_dm.scalp_area_cm2());
}

TEST(HeadScalp, ClosestScalpPointOnSphereIsRadialProjection)
{
    const double r = 10.0;
    TriangleMesh sphere = uv_sphere(r, 64, 96, glm::dvec3(1.0, 2.0, 3.0));
    std::vector<std::uint32_t> all(sphere.triangle_count());
    for (std::uint32_t t = 0; t < all.size(); ++t)
        all[t] = t;
    const Head head(sphere, make_length_unit("cm"), all);
    EXPECT_EQ(head.scalp_source(), ScalpSource::Explicit);
    const glm::dvec3 centre(1.0, 2.0, 3.0);
    for (const glm::dvec3 dir : {glm::dvec3(0.3, 0.8, 0.2), glm::dvec3(-0.5, 0.1, 0.7),
                                 glm::dvec3(0.2, -0.9, -0.4), glm::dvec3(1.0, 0.0, 0.0)})
    {
        const glm::dvec3 u = glm::normalize(dir);
        for (double dist : {15.0, 9.0}) // outside and inside
        {
            const SurfacePoint sp = head.closest_scalp_point(centre + dist * u);
            // A flat facet's closest point differs from the radial projection by the facet's
            // sagitta plus a tangential shift of |dist - r| times its tilt (< 3 degrees here).
            EXPECT_NEAR(glm::length(sp.position - (centre + r * u)), 0.0, 0.01 * r);
            EXPECT_GT(glm::dot(sp.normal, u), 0.9995);
            EXPECT_NEAR(glm::length(sp.normal), 1.0, 1e-12);
            EXPECT_TRUE(head.is_scalp(sp.triangle));
        }
    }
    EXPECT_THROW(head.closest_scalp_point(glm::dvec3(std::numeric_limits<double>::quiet_NaN())),
                 InvalidInputException);
}

TEST(HeadScalp, ClosestPointRespectsTheScalpSubset)
{
    const TriangleMesh sphere = uv_sphere(1.0, 16, 24);
    const Head head(sphere, make_length_unit("cm"));
    // From far below, the closest scalp point is still on the scalp, above the default plane.
    const SurfacePoint sp = head.closest_scalp_point(glm::dvec3(0.0, -5.0, 0.0));
    EXPECT_TRUE(head.is_scalp(sp.triangle));
}

TEST(HeadScalp, ScalpTriangleAtIsTheNearestCentroid)
{
    const Head head(uv_sphere(5.0, 16, 24), make_length_unit("cm"));
    // Off the pole: there the fan triangles' centroids tie and any of them is right.
    for (const glm::dvec3 p :
         {glm::dvec3(0.4, 8.0, 0.1), glm::dvec3(3.0, 3.0, -2.0), glm::dvec3(-1.0, 4.0, 2.5)})
    {
        const glm::dvec3 q = head.closest_scalp_point(p).position;
        std::uint32_t best = 0;
        double best_d = std::numeric_limits<double>::infinity();
        for (std::uint32_t t : head.scalp_triangles())
        {
            const double d = glm::length(triangle_centroid(head.mesh(), t) - q);
            if (d < best_d)
            {
                best_d = d;
                best = t;
            }
        }
        const std::uint32_t got = head.scalp_triangle_at(p);
        EXPECT_TRUE(head.is_scalp(got));
        EXPECT_NEAR(glm::length(triangle_centroid(head.mesh(), got) - q), best_d, 1e-12)
            << "got " << got << ", brute force " << best;
    }
}

TEST(HeadScalp, SetScalpSortsDeduplicatesAndValidates)
{
    Head head(uv_sphere(1.0, 8, 12), make_length_unit("cm"));
    head.set_scalp({7, 3, 7, 1});
    EXPECT_EQ(head.scalp_triangles(), (std::vector<std::uint32_t>{1, 3, 7}));
    EXPECT_EQ(head.scalp_source(), ScalpSource::Explicit);
    EXPECT_THROW(head.set_scalp({}), InvalidInputException);
    EXPECT_THROW(head.set_scalp({1, 100000}), InvalidInputException);
    // A failed call leaves the previous scalp in place.
    EXPECT_EQ(head.scalp_triangles(), (std::vector<std::uint32_t>{1, 3, 7}));
    EXPECT_TRUE(head.is_scalp(3));
    EXPECT_THROW(Head(uv_sphere(1.0, 8, 12), make_length_unit("cm"), {0, 5000}),
                 InvalidInputException);
}

TEST(HeadScalp, ScalpAreaSumsScalpTriangles)
{
    const TriangleMesh sphere = uv_sphere(1.0, 8, 12);
    Head head(sphere, make_length_unit("cm"));
    head.set_scalp({0, 5});
    EXPECT_DOUBLE_EQ(head.scalp_area(), triangle_area(sphere, 0) + triangle_area(sphere, 5));
}

TEST(HeadScalp, MovedHeadStillAnswersQueries)
{
    Head a(uv_sphere(2.0, 16, 24), make_length_unit("cm"));
    const SurfacePoint before = a.closest_scalp_point(glm::dvec3(0.0, 5.0, 0.0));
    Head b(std::move(a));
    const SurfacePoint after = b.closest_scalp_point(glm::dvec3(0.0, 5.0, 0.0));
    EXPECT_EQ(before.position, after.position);
    EXPECT_EQ(before.triangle, after.triangle);
}

TEST(HeadGeometry, SymmetryPlaneIsAtTheAreaCentroidX)
{
    const Head head(uv_sphere(1.0, 16, 24, glm::dvec3(3.0, -1.0, 2.0)), make_length_unit("cm"));
    EXPECT_NEAR(head.symmetry_plane().point.x, 3.0, 1e-9);
    EXPECT_EQ(head.symmetry_plane().normal, glm::dvec3(1.0, 0.0, 0.0));
    Head h2(uv_sphere(1.0, 8, 8), make_length_unit("cm"));
    h2.set_symmetry_plane(Plane{glm::dvec3(1.0, 0.0, 0.0), glm::dvec3(2.0, 0.0, 0.0)});
    EXPECT_EQ(h2.symmetry_plane().normal, glm::dvec3(1.0, 0.0, 0.0));
    EXPECT_THROW(h2.set_symmetry_plane(Plane{glm::dvec3(0.0), glm::dvec3(0.0)}),
                 InvalidInputException);
}

TEST(HeadGeometry, ConstructorDerivesNormalsAndAreas)
{
    const TriangleMesh sphere = uv_sphere(1.0, 8, 12);
    const Head head(sphere, make_length_unit("cm"));
    ASSERT_EQ(head.vertex_normals().size(), sphere.vertex_count());
    ASSERT_EQ(head.triangle_areas().size(), sphere.triangle_count());
    for (std::size_t v = 0; v < sphere.vertex_count(); ++v)
        EXPECT_GT(glm::dot(head.vertex_normals()[v], sphere.positions[v]), 0.9);
    EXPECT_THROW(Head(TriangleMesh{}, make_length_unit("cm")), InvalidInputException);
}

TEST(HeadLoad, RecordsSourcePathHashAndReport)
{
    TempDir dir;
    write_file(dir.file("octa.obj"), unwelded_octahedron_obj());
    const Head head = Head::load(dir.file("octa.obj"), make_length_unit("mm"));
    EXPECT_EQ(head.source_path(), dir.file("octa.obj"));
    EXPECT_EQ(head.content_hash(), sha256_file(dir.file("octa.obj")));
    EXPECT_EQ(head.content_hash().size(), 64u);
    EXPECT_EQ(head.load_report().merged_vertices, 18u);
    EXPECT_EQ(head.units().name, "mm");
    EXPECT_THROW(Head::load(dir.file("absent.obj"), make_length_unit("cm")), IOException);
}

// The three shared real heads. Counts and areas below were measured with this loader; the
// README's counts agree (no duplicates to merge, nothing degenerate).
namespace {
struct RealHead
{
    const char* name;
    const char* stem; // relative to HAIR_TEST_SHARED_HEADS, without extension
    LengthUnit units;
    std::size_t vertices;
    std::size_t triangles;
    double list_scalp_cm2;    // scalp from the *_scalp_vertices.txt list
    double default_scalp_cm2; // scalp from the default rule
};

std::vector<RealHead> real_heads()
{
    return {
        {"ict", "ict_facekit/ict_head_skin", make_length_unit("cm"), 14062, 28068, 536.53, 563.0},
        {"lee", "lee_perry_smith/lee_perry_smith", make_length_unit("unitless", 4.7), 8844, 17684,
         500.03, 553.4},
        {"makehuman", "makehuman/makehuman_head", make_length_unit("dm"), 2591, 4868, 557.06,
         500.0},
    };
}
} // namespace

TEST(RealHeads, LoadObjAndPlyWithExpectedCountsUnitsOrientationAndScalp)
{
    const std::filesystem::path root(HAIR_TEST_SHARED_HEADS);
    if (!std::filesystem::is_directory(root))
        GTEST_SKIP() << "shared heads folder " << root << " is absent";
    for (const RealHead& rh : real_heads())
    {
        SCOPED_TRACE(rh.name);
        const std::string obj = (root / (std::string(rh.stem) + ".obj")).string();
        const std::string ply = (root / (std::string(rh.stem) + ".ply")).string();
        const Head a = Head::load(obj, rh.units);
        const Head b = Head::load(ply, rh.units);
        for (const Head* h : {&a, &b})
        {
            EXPECT_EQ(h->mesh().vertex_count(), rh.vertices);
            EXPECT_EQ(h->mesh().triangle_count(), rh.triangles);
            EXPECT_EQ(h->load_report().merged_vertices, 0u);
            EXPECT_EQ(h->load_report().dropped_degenerate, 0u);
            EXPECT_EQ(h->units(), rh.units);
            EXPECT_GT(signed_volume(h->mesh()), 0.0);
            EXPECT_EQ(h->scalp_source(), ScalpSource::VertexList);
            EXPECT_GT(h->scalp_area_cm2(), 150.0);
            EXPECT_LT(h->scalp_area_cm2(), 700.0);
            EXPECT_NEAR(h->scalp_area_cm2(), rh.list_scalp_cm2, 1.0);
            // The crown is scalp and faces up.
            const SurfacePoint top = h->closest_scalp_point(glm::dvec3(0.0, 1e3, 0.0));
            EXPECT_GT(top.normal.y, 0.5);

            const Head d(h->mesh(), h->units());
            EXPECT_NEAR(d.scalp_area_cm2(), rh.default_scalp_cm2, 2.0);
        }
        // Same vertex numbering and triangles in both files: the lists apply to either.
        EXPECT_EQ(a.mesh().triangles, b.mesh().triangles);
        EXPECT_EQ(a.scalp_triangles(), b.scalp_triangles());
    }
}
