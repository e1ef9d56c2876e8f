#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "libhair/helpers.h"
#include "hair/head/symmetry_plane.h"

using namespace hair;

TEST(SymmetryPlane, FitRecoversATiltedAndShiftedMirrorPlane)
{
    // An ellipsoid (semi-axes 7, 11, 9) turned 12 degrees about Y and moved: its left/right
    // mirror plane has normal (cos 12, 0, -sin 12) through the new centre. The starting plane
    // (x = area centroid, normal +X) is off by 12 degrees.
    TriangleMesh mesh = test::make_icosphere(1.0, 4);
    const double a = 12.0 * M_PI / 180.0;
    const glm::dvec3 centre(2.0, -1.0, 0.5);
    for (glm::dvec3& p : mesh.positions)
    {
        const glm::dvec3 e(7.0 * p.x, 11.0 * p.y, 9.0 * p.z);
        p = centre + glm::dvec3(std::cos(a) * e.x + std::sin(a) * e.z, e.y,
                                -std::sin(a) * e.x + std::cos(a) * e.z);
    }
    const Head head(mesh, LengthUnit{"cm", 1.0}, test::triangles_above(mesh, 0.0));
    const SymmetryFit fit = fit_symmetry_plane(head, 12);
    const glm::dvec3 expected_normal(std::cos(a), 0.0, -std::sin(a));
    EXPECT_GT(glm::dot(fit.plane.normal, expected_normal), std::cos(0.2 * M_PI / 180.0));
    EXPECT_LT(std::abs(glm::dot(fit.plane.point - centre, fit.plane.normal)), 0.01);
    EXPECT_LT(fit.rms_residual, 0.05);
}

TEST(SymmetryPlane, FitKeepsAnExactPlaneOfASymmetricMesh)
{
    const Head head = test::make_sphere_head(3);
    const SymmetryFit fit = fit_symmetry_plane(head);
    EXPECT_NEAR(std::abs(fit.plane.normal.x), 1.0, 1e-9);
    EXPECT_NEAR(fit.plane.point.x, 0.0, 1e-9);
    EXPECT_LT(fit.rms_residual, 1e-9);
}
