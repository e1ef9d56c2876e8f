#pragma once

#include <vector>

#include <glm/vec3.hpp>

namespace hair {

//! An orthonormal frame along a curve: tangent, normal and binormal = tangent x normal.
struct Frame
{
    glm::dvec3 tangent{0.0, 0.0, 1.0};
    glm::dvec3 normal{1.0, 0.0, 0.0};
    glm::dvec3 binormal{0.0, 1.0, 0.0};
};

//! Rotation-minimising frames by the double reflection method (Wang, Juettler, Zheng, Liu,
//! "Computation of rotation minimizing frames", ACM TOG 27(1), 2008), fourth-order accurate.
//! `tangents` must be unit; `initial_normal` is projected perpendicular to the first tangent
//! (any perpendicular is taken if it is parallel). Repeated points copy the previous frame.
//! \throw InvalidInputException when the sizes differ or are zero.
std::vector<Frame> rotation_minimizing_frames(const std::vector<glm::dvec3>& points,
                                              const std::vector<glm::dvec3>& tangents,
                                              const glm::dvec3& initial_normal);

//! A unit vector perpendicular to unit `v`.
glm::dvec3 any_perpendicular(const glm::dvec3& v);

} // namespace hair
