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
//! Deletes control point `index` (>= 1) while at least 2 remain.
void delete_control_point(StyleDocument& doc, std::uint32_t wisp_id, std::size_t index);
//! Turns the styling frame of control point `index` by `angle` radians about axis `about`.
void rotate_styling_frame(StyleDocument& doc, std::uint32_t wisp_id, std::size_t index,
                          StylingAxis about, double angle);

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
