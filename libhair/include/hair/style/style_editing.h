#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "hair/head/head.h"
#include "hair/style/style_document.h"
#include "hair/style/styling_frame.h"

namespace hair::edit {

//! Editing operations the application drives. Each either completes or throws
//! InvalidInputException (naming the wisp and the index) leaving the document unchanged.

//! A new wisp on `triangles` (scalp triangles, first one roots the key strand at its centroid);
//! the key strand grows along the scalp normal with the document's defaults (new_wisp_length
//! in cm, converted with the head's units). Returns its id.
std::uint32_t create_wisp(StyleDocument& doc, const Head& head,
                          std::vector<std::uint32_t> triangles, std::string name = {});
//! Replaces a wisp's triangles; if the first triangle changes the key strand moves with it.
void set_wisp_triangles(StyleDocument& doc, const Head& head, std::uint32_t wisp_id,
                        std::vector<std::uint32_t> triangles);
void delete_wisp(StyleDocument& doc, std::uint32_t wisp_id);
void set_params(StyleDocument& doc, std::uint32_t wisp_id, const DistributionParams& params);

//! Appends a control point at the tip.
void add_control_point(StyleDocument& doc, std::uint32_t wisp_id, const glm::dvec3& position);
//! Inserts a control point before `index` (1 <= index <= count - 1).
void insert_control_point(StyleDocument& doc, std::uint32_t wisp_id, std::size_t index,
                          const glm::dvec3& position);
//! Moves control point `index` (>= 1: the root stays at its triangle's centroid).
void move_control_point(StyleDocument& doc, std::uint32_t wisp_id, std::size_t index,
                        const glm::dvec3& position);
//! Sets the positions of every control point of a wisp at once (a proportional move):
//! `positions` holds one per control point, the first equal to the root (it stays at its
//! triangle's centre), each finite and within max_coordinate, no two neighbours equal. The
//! frame rotations stay as they are.
void set_control_point_positions(StyleDocument& doc, std::uint32_t wisp_id,
                                 const std::vector<glm::dvec3>& positions);
//! Keeping the key strand out of the head (StyleDocument::collision): every control point after
//! the root that lies inside the head, or nearer its surface than the margin, is moved out to
//! the margin along the surface normal (HeadVolume::push_out), so that a point dragged into the
//! head slides over its surface instead. Nothing happens when the setting is off. A point whose
//! move would make it coincide with its neighbour is left where it is (the members are still
//! kept out by the generator). Returns the number of control points moved.
std::size_t keep_key_strand_outside(StyleDocument& doc, const Head& head, std::uint32_t wisp_id);
//! Sets the style's HeadCollision. \throw InvalidInputException for a margin outside
//! [0, max_head_margin_cm] cm.
void set_head_collision(StyleDocument& doc, const HeadCollision& collision);

//! Deletes control point `index` (>= 1) while at least 2 remain.
void delete_control_point(StyleDocument& doc, std::uint32_t wisp_id, std::size_t index);
//! Turns the styling frame of control point `index` by `angle` radians about axis `about`.
void rotate_styling_frame(StyleDocument& doc, std::uint32_t wisp_id, std::size_t index,
                          StylingAxis about, double angle);

//! Proportional editing (Blender's, along the key strand): the smooth falloff
//! 1 - (3 t^2 - 2 t^3) of a control point at `t` = its arc distance from the moved point over
//! the radius; 1 at t = 0, 0 at t >= 1 (and for a negative or non-finite t).
double proportional_falloff(double t);
//! The control points `positions` (a key strand, [0] the root) after control point `index`
//! (>= 1) moves by `displacement` with proportional editing of `radius` (head units): each
//! point moves by proportional_falloff(d / radius) * displacement, d its arc distance from point
//! `index` along the key strand's polyline (the control points before the move, chord by
//! chord). The moved point moves by the whole displacement, points `radius` or further away do
//! not move, and the root never does (it stays on the scalp). `radius` = 0: only point `index`
//! moves. A pure function.
//! \throw InvalidInputException for index 0 or out of range, a negative or non-finite radius or
//! a non-finite displacement.
std::vector<glm::dvec3> proportional_move(const std::vector<glm::dvec3>& positions,
                                          std::size_t index, const glm::dvec3& displacement,
                                          double radius);

//! Keeps the styling frame of control point `index` continuous over an edit of its key strand:
//! `before` is the wisp as it was (the document holds it as it is now, by `before.id`); the
//! point's frame rotation becomes carried_frame_rotation(before, now, head, index, keep), so
//! that its arrow `keep` stays where it was.
void carry_styling_frame(StyleDocument& doc, const Head& head, const Wisp& before,
                         std::size_t index, StylingAxis keep);

//! Copies the key strand shape (control points relative to the root, and frame rotations) of
//! `source_id` onto `target_id`, rooted at the target's root.
void paste_key_strand(StyleDocument& doc, std::uint32_t source_id, std::uint32_t target_id);
//! Copies the mirror image of `source_id`'s key strand (across the head's symmetry plane) onto
//! `target_id`, rooted at the target's root.
void mirror_key_strand(StyleDocument& doc, std::uint32_t source_id, std::uint32_t target_id);
//! Reflects a point / a frame rotation across the symmetry plane.
glm::dvec3 mirror_point(const Plane& plane, const glm::dvec3& p);
glm::dquat mirror_rotation(const glm::dquat& q);
//! The triangle that mirrors `triangle` (the scalp triangle nearest its mirrored centroid).
std::uint32_t mirror_triangle(const Head& head, const Plane& plane, std::uint32_t triangle);
//! A new wisp on the mirrored triangles with the mirrored key strand and the same parameters.
//! Returns its id.
std::uint32_t mirror_wisp(StyleDocument& doc, const Head& head, std::uint32_t source_id);

//! A new document for `head`: its path, hash, units and scalp, and the symmetry plane fitted to
//! the mesh (fit_symmetry_plane).
StyleDocument new_document(const Head& head, std::string name = "untitled");

} // namespace hair::edit
