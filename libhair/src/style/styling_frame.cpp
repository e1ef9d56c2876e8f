#include "hair/style/styling_frame.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "hair/geometry/catmull_rom.h"
#include "hair/generation/wisp_generator.h"
#include "hair/geometry/rotation_minimizing_frames.h"

namespace hair {

StylingFrame default_styling_frame(const Wisp& wisp, const Head& head, std::size_t index)
{
    const CatmullRomSpline spline = key_strand_spline(wisp);
    const glm::dvec3 t = spline.tangent_at_control_point(index);
    const glm::dvec3 n_scalp = head.closest_scalp_point(wisp.control_points[index].position).normal;
    glm::dvec3 n = n_scalp - glm::dot(n_scalp, t) * t;
    const double len = glm::length(n);
    // A strand running straight along the scalp normal has no preferred second axis: any
    // perpendicular will do, picked deterministically.
    n = len > 1e-9 ? n / len : any_perpendicular(t);
    return StylingFrame{{t, n, glm::cross(t, n)}};
}

StylingFrame styling_frame(const Wisp& wisp, const Head& head, std::size_t index)
{
    const StylingFrame base = default_styling_frame(wisp, head, index);
    const glm::dmat3 r = glm::mat3_cast(wisp.control_points[index].frame_rotation);
    StylingFrame out;
    for (int a = 0; a < 3; ++a)
    {
        // Column a of r holds axis a in the default frame's coordinates.
        const glm::dvec3 local = r[a];
        out.axes[a] = glm::normalize(local.x * base.axes[0] + local.y * base.axes[1] +
                                     local.z * base.axes[2]);
    }
    return out;
}

glm::dquat rotate_about_axis(const glm::dquat& rotation, StylingAxis about, double angle)
{
    glm::dvec3 axis(0.0);
    axis[static_cast<int>(about)] = 1.0;
    return glm::normalize(rotation * glm::angleAxis(angle, axis));
}

namespace {

//! The smallest rotation taking unit vector `from` to unit vector `to` (a half turn about some
//! perpendicular when they are opposite).
glm::dquat shortest_arc(const glm::dvec3& from, const glm::dvec3& to)
{
    const double c = glm::dot(from, to);
    if (c < -1.0 + 1e-12)
    {
        const glm::dvec3 axis = any_perpendicular(from);
        return glm::dquat(0.0, axis.x, axis.y, axis.z);
    }
    const glm::dvec3 axis = glm::cross(from, to);
    return glm::normalize(glm::dquat(1.0 + c, axis.x, axis.y, axis.z));
}

} // namespace

glm::dquat carried_frame_rotation(const Wisp& before, const Wisp& after, const Head& head,
                                  std::size_t index, StylingAxis keep)
{
    const StylingFrame seen = styling_frame(before, head, index);
    const glm::dvec3 tangent_before = default_styling_frame(before, head, index).axes[0];
    const StylingFrame base = default_styling_frame(after, head, index);
    const glm::dquat transport = shortest_arc(tangent_before, base.axes[0]);
    const glm::dvec3 kept = seen.axis(keep);
    const glm::dquat back = shortest_arc(glm::normalize(transport * kept), kept);
    const glm::dquat turn = back * transport;
    // Column a: the carried axis a in the new default frame's coordinates.
    glm::dmat3 m(1.0);
    for (int a = 0; a < 3; ++a)
    {
        const glm::dvec3 axis =
            static_cast<int>(keep) == a ? kept : glm::normalize(turn * seen.axes[a]);
        m[a] = glm::dvec3(glm::dot(axis, base.axes[0]), glm::dot(axis, base.axes[1]),
                          glm::dot(axis, base.axes[2]));
    }
    return glm::normalize(glm::quat_cast(m));
}

} // namespace hair
