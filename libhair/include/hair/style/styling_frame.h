#pragma once

#include <array>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "hair/head/head.h"
#include "hair/style/style_document.h"

namespace hair {

//! The styling axes of a control point (figure 4 of the paper).
enum class StylingAxis : int
{
    Tangent = 0,
    Normal = 1,
    Cross = 2
};

//! Three orthonormal world-space axes, right-handed: axes[2] = axes[0] x axes[1].
struct StylingFrame
{
    std::array<glm::dvec3, 3> axes;
    const glm::dvec3& axis(StylingAxis a) const { return axes[static_cast<int>(a)]; }
};

//! The default frame at control point `index`: the key strand's tangent there, the scalp normal
//! at the scalp point closest to the control point made perpendicular to it, and their cross
//! product. Without the user's rotation.
StylingFrame default_styling_frame(const Wisp& wisp, const Head& head, std::size_t index);

//! The frame the user sees: the default frame turned by the control point's `frame_rotation`.
StylingFrame styling_frame(const Wisp& wisp, const Head& head, std::size_t index);

//! `rotation` composed with a turn of `angle` radians about local axis `about` (so the other two
//! axes, the active one among them, turn about it; figure 5). The result stays normalised.
glm::dquat rotate_about_axis(const glm::dquat& rotation, StylingAxis about, double angle);

//! The frame rotation that carries the styling frame of control point `index` over an edit of
//! the key strand (`before` -> `after`, the same wisp), so that the arrows stay continuous
//! rather than being recomputed from scratch: the frame `before` showed is turned with the key
//! strand (by the smallest rotation that takes its tangent there before to its tangent after:
//! parallel transport), then about the smallest angle that brings its axis `keep` back where it
//! was. Axis `keep` (the active arrow) thus keeps its direction exactly, and the other two follow
//! the key strand as far as that allows. Unlike the default frame this never jumps for a small
//! move: it does not depend on the nearest scalp point, nor on the arbitrary perpendicular a key
//! strand along the scalp normal gets. The result is normalised and expressed in `after`'s
//! default frame: `after` with it has the carried frame as its styling_frame, to rounding.
glm::dquat carried_frame_rotation(const Wisp& before, const Wisp& after, const Head& head,
                                  std::size_t index, StylingAxis keep);

} // namespace hair
