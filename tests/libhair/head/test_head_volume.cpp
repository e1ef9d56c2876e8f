// HeadVolume: signed distances of a head mesh, signed by the pseudo-normal of the closest
// feature, checked against shapes whose distances are known in closed form.

#include <cmath>
#include <random>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "hair/base/errors.h"
#include "hair/head/head.h"
#include "hair/head/head_volume.h"

#include "libhair/mesh_fixtures.h"

using namespace hair;

namespace {

TriangleMesh octahedron_mesh()
{
    const test::Soup s = test::octahedron();
    TriangleMesh m;
    m.positions = s.positions;
    for (const auto& f : s.faces)
        m.triangles.push_back({f[0], f[1], f[2]});
    return m;
}

// The octahedron |x| + |y| + |z| <= 1 is convex: inside, the distance is the one to the nearest
// face plane.
double octahedron_inside_distance(const glm::dvec3& p)
{
    return (1.0 - (std::abs(p.x) + std::abs(p.y) + std::abs(p.z))) / std::sqrt(3.0);
}

} // namespace

TEST(HeadVolume, SignOfRandomPointsMatchesTheOctahedronsInequality)
{
    const HeadVolume volume(octahedron_mesh());
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.6, 1.6);
    int inside = 0;
    for (int i = 0; i < 5000; ++i)
    {
        const glm::dvec3 p(u(rng), u(rng), u(rng));
        const double s = std::abs(p.x) + std::abs(p.y) + std::abs(p.z);
        if (std::abs(s - 1.0) < 1e-6)
            continue;
        const HeadDistance d = volume.query(p);
        ASSERT_EQ(d.signed_distance < 0.0, s < 1.0) << "at " << p.x << ", " << p.y << ", " << p.z;
        ASSERT_NEAR(std::abs(d.signed_distance), glm::length(p - d.closest), 1e-12);
        if (s < 1.0)
        {
            ++inside;
            ASSERT_NEAR(-d.signed_distance, octahedron_inside_distance(p), 1e-12);
        }
    }
    // The octahedron fills 4/3 of the 3.2^3 cube's 32.768: about 4.07% of 5000 points.
    EXPECT_GT(inside, 120);
    EXPECT_LT(inside, 290);
}

TEST(HeadVolume, PointsClosestToAnEdgeOrAVertexAreOutside)
{
    const HeadVolume volume(octahedron_mesh());
    // Closest to the edge from (1,0,0) to (0,1,0), at its midpoint: the face normals of either
    // face would also say outside here, but only the edge's mean is perpendicular to the edge.
    const HeadDistance edge = volume.query({0.6, 0.6, 0.0});
    EXPECT_NEAR(edge.signed_distance, std::sqrt(0.02), 1e-12);
    EXPECT_NEAR(edge.closest.x, 0.5, 1e-12);
    EXPECT_NEAR(edge.normal.x, std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(edge.normal.z, 0.0, 1e-12);
    // Closest to the vertex (0,0,1), straight above it: the angle-weighted normal is +Z.
    const HeadDistance vertex = volume.query({0.0, 0.0, 1.5});
    EXPECT_NEAR(vertex.signed_distance, 0.5, 1e-12);
    EXPECT_NEAR(vertex.normal.z, 1.0, 1e-12);
    // Off the vertex's axis but still closest to it: outside, at the distance to the vertex.
    const HeadDistance off = volume.query({0.05, -0.05, 1.5});
    EXPECT_NEAR(off.signed_distance, glm::length(glm::dvec3(0.05, -0.05, 0.5)), 1e-12);
}

TEST(HeadVolume, SignedDistanceOfASphereIsRadialWithinItsFacetingError)
{
    const TriangleMesh sphere = test::uv_sphere(2.0, 24, 48);
    const HeadVolume volume(sphere);
    // Chords of the 24 x 48 sphere sag by at most r (1 - cos(pi / 24)) < 0.018.
    const double sag = 2.0 * (1.0 - std::cos(3.14159265358979 / 24.0));
    std::mt19937_64 rng(11);
    std::normal_distribution<double> g(0.0, 1.0);
    std::uniform_real_distribution<double> radius(1.0, 3.5);
    for (int i = 0; i < 400; ++i)
    {
        const glm::dvec3 dir = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
        const double r = radius(rng);
        const double sd = volume.signed_distance(r * dir);
        ASSERT_NEAR(sd, r - 2.0, sag + 1e-9) << "radius " << r;
    }
}

TEST(HeadVolume, PushOutMovesInsidePointsToTheMarginAndLeavesOthers)
{
    const HeadVolume volume(test::uv_sphere(1.0, 32, 64));
    const glm::dvec3 outside(0.0, 1.5, 0.0);
    EXPECT_EQ(volume.push_out(outside, 0.1), outside);
    for (const glm::dvec3 p :
         {glm::dvec3(0.3, 0.2, -0.1), glm::dvec3(0.0, 0.98, 0.0), glm::dvec3(0.0, 1.05, 0.0)})
    {
        const glm::dvec3 q = volume.push_out(p, 0.1);
        EXPECT_NEAR(volume.signed_distance(q), 0.1, 1e-9);
        EXPECT_FALSE(volume.inside(q));
    }
}

TEST(HeadVolume, NonFiniteQueriesAndEmptyMeshesAreRefusedByName)
{
    const HeadVolume volume(octahedron_mesh());
    EXPECT_THROW(volume.query({std::nan(""), 0.0, 0.0}), InvalidInputException);
    TriangleMesh flat;
    flat.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    flat.triangles = {{0, 1, 2}};
    try
    {
        HeadVolume v(flat);
        FAIL() << "a mesh of zero area was accepted";
    }
    catch (const InvalidInputException& e)
    {
        EXPECT_NE(std::string(e.what()).find("no triangle of positive area"), std::string::npos);
    }
}

TEST(HeadVolume, HeadBuildsItOnceForAllThreadsAndCopiesShareIt)
{
    const Head head(test::uv_sphere(10.0, 16, 32), LengthUnit{"cm", 1.0});
    std::vector<const HeadVolume*> seen(4, nullptr);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&, t] { seen[static_cast<std::size_t>(t)] = &head.volume(); });
    for (auto& t : threads)
        t.join();
    for (const HeadVolume* v : seen)
        EXPECT_EQ(v, seen.front());
    const Head copy = head;
    EXPECT_EQ(&copy.volume(), seen.front());
    EXPECT_TRUE(head.volume().inside({0.0, 0.0, 0.0}));
    EXPECT_NEAR(head.volume().signed_distance({0.0, 12.0, 0.0}), 2.0, 1e-9);
}

TEST(HeadVolume, ClearOfSurfaceNeedsNoTriangleNearAndNoneOnTheWayIn)
{
    const HeadVolume volume(test::uv_sphere(1.0, 32, 64));
    const glm::dvec3 out(0.0, 2.0, 0.0);
    // Outside, far from the surface, reached from outside: clear.
    EXPECT_TRUE(volume.clear_of_surface(out, {0.3, 1.8, 0.0}, 0.1));
    // Within the margin of the surface: not known.
    EXPECT_FALSE(volume.clear_of_surface(out, {0.0, 1.05, 0.0}, 0.1));
    // Deep inside, far from the surface, but the way there crosses it: not known.
    EXPECT_FALSE(volume.clear_of_surface(out, {0.0, 0.2, 0.0}, 0.1));
}
