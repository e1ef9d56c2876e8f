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

} // namespace hair
