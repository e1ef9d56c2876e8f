#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "hair/style/style_document.h"

namespace hair::edit {

//! The grooming brushes (issue 13): a stroke across the view changes the key strands whose
//! control points are drawn near it. Pure geometry: the view is given as functions, so that the
//! application passes its camera and the tests a plain one.
enum class BrushKind
{
    Comb,   //!< control points follow the stroke's motion; the key strand keeps its segment lengths
    Length, //!< key strands grow (or shrink) by scaling from their root
    Smooth  //!< interior control points relax toward their neighbours' midpoint
};

const char* to_string(BrushKind kind);

//! How far outside the head the application keeps brushed control points (and their mirror
//! twins'), cm, where the style's head collision (StyleDocument::collision) is off; while it is
//! on, its margin.
constexpr double brush_head_margin_cm = 0.1;

//! How a brush sees the view.
struct BrushView
{
    //! Where a world point is drawn, in pixels.
    std::function<glm::dvec2(const glm::dvec3&)> project;
    //! The world displacement, in the plane through `p` facing the camera, that moves p's image
    //! by `screen_motion` pixels (Comb only).
    std::function<glm::dvec3(const glm::dvec3& p, const glm::dvec2& screen_motion)>
        unproject_motion;
    //! Optional: whether a control point can be reached from the view (e.g. not behind the head);
    //! empty = every point.
    std::function<bool(const glm::dvec3&)> reachable;
    //! Optional: where a moved control point may be (e.g. HeadVolume::push_out with a margin);
    //! empty = anywhere.
    std::function<glm::dvec3(const glm::dvec3&)> constrain;
};

struct BrushSettings
{
    BrushKind kind{BrushKind::Comb};
    double radius{50.0};  //!< screen radius, pixels, > 0
    double strength{0.5}; //!< in (0, 1]
    bool invert{false};   //!< Length: shrink instead of grow; Comb, Smooth: no effect
};

//! The weight of a control point drawn `distance` pixels from the stroke:
//! strength * proportional_falloff(distance / radius) (1 - (3t^2 - 2t^3), 0 from t = 1 on).
double brush_weight(const BrushSettings& settings, double distance);

//! One step of a stroke: the cursor moved from `from` to `to` (pixels). Each control point but
//! the root (it stays on the scalp) of the key strands of `wisps` (ids of `doc`; unknown ids are
//! skipped) gets the weight brush_weight of its screen distance to the segment from-to, 0 where
//! the view says it is not reachable, and:
//! - Comb: moves by weight * view.unproject_motion(p, to - from); then, from the root out, each
//!   point is put back at its segment's length from its (new) predecessor along the new
//!   direction, so that the strand turns rather than stretches.
//! - Length: the key strand's largest weight w scales it from its root by
//!   1 + w * |to - from| / radius (1 / that with `invert`): dragging a radius grows it by up to
//!   the strength; its shape stays.
//! - Smooth: each interior point (not the root, not the tip) moves toward its neighbours'
//!   midpoint (as they were before the step) by weight / 2 of the way.
//! Every moved point then goes through view.constrain. Returns the new positions of the control
//! points of each key strand the step changes (root first, as it was), leaving out a strand the
//! step would leave with two equal neighbours.
//! \throw InvalidInputException for a radius <= 0, a strength outside (0, 1], non-finite
//! positions or a view without `project` (or, for Comb, without `unproject_motion`).
std::map<std::uint32_t, std::vector<glm::dvec3>>
brush_step(const StyleDocument& doc, const std::vector<std::uint32_t>& wisps,
           const BrushSettings& settings, const BrushView& view, const glm::dvec2& from,
           const glm::dvec2& to);

} // namespace hair::edit
