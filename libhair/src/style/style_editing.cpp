#include "hair/style/style_editing.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include <glm/geometric.hpp>

#include "hair/base/errors.h"
#include "hair/base/text.h"
#include "hair/head/symmetry_plane.h"

namespace hair::edit {

namespace {

std::string label(const Wisp& w)
{
    return "wisp " + std::to_string(w.id) + (w.name.empty() ? "" : " \"" + w.name + "\"");
}

Wisp& wisp_or_throw(StyleDocument& doc, std::uint32_t id)
{
    Wisp* w = doc.find_wisp(id);
    if (!w)
        throw InvalidInputException("no wisp with id " + std::to_string(id));
    return *w;
}

void check_triangles(const Head& head, const std::vector<std::uint32_t>& triangles,
                     const std::string& where)
{
    if (triangles.empty())
        throw InvalidInputException(where + ": a wisp needs at least one triangle");
    std::set<std::uint32_t> seen;
    for (std::uint32_t t : triangles)
    {
        if (t >= head.mesh().triangle_count())
            throw InvalidInputException(where + ": triangle " + std::to_string(t) +
                                        " is out of range (head has " +
                                        std::to_string(head.mesh().triangle_count()) + ")");
        if (!head.is_scalp(t))
            throw InvalidInputException(where + ": triangle " + std::to_string(t) +
                                        " is not on the scalp");
        if (!seen.insert(t).second)
            throw InvalidInputException(where + ": triangle " + std::to_string(t) +
                                        " is listed twice");
    }
}

void check_finite(const glm::dvec3& p, const std::string& where)
{
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw InvalidInputException(where + ": position has a non-finite coordinate");
    if (std::abs(p.x) > max_coordinate || std::abs(p.y) > max_coordinate ||
        std::abs(p.z) > max_coordinate)
        throw InvalidInputException(where + ": position is beyond 1e9 head units");
}

void check_room(const Wisp& w)
{
    if (w.control_points.size() >= max_control_points)
        throw InvalidInputException(label(w) + ": a key strand has at most " +
                                    std::to_string(max_control_points) + " control points");
}

void check_movable_index(const Wisp& w, std::size_t index, const char* what)
{
    if (index == 0)
        throw InvalidInputException(label(w) + ": cannot " + what +
                                    " control point 0, the root (it sits at the centre of the "
                                    "wisp's first triangle)");
    if (index >= w.control_points.size())
        throw InvalidInputException(label(w) + ": control point " + std::to_string(index) +
                                    " does not exist (the key strand has " +
                                    std::to_string(w.control_points.size()) + ")");
}

// The key strand moved rigidly so that its root is at `root`.
void reroot(Wisp& w, const glm::dvec3& root)
{
    const glm::dvec3 delta = root - w.control_points[0].position;
    for (ControlPoint& c : w.control_points)
        c.position += delta;
    w.control_points[0].position = root; // exact, whatever the rounding of the sum above
}

// A copy of `shape` (positions relative to its root) rooted at `root`.
std::vector<ControlPoint> rooted_copy(const std::vector<ControlPoint>& shape,
                                      const glm::dvec3& root)
{
    std::vector<ControlPoint> out = shape;
    for (std::size_t i = 0; i < out.size(); ++i)
        out[i].position = root + (shape[i].position - shape[0].position);
    return out;
}

glm::dvec3 triangle_root(const Head& head, std::uint32_t triangle)
{
    return triangle_centroid(head.mesh(), triangle);
}

} // namespace

StyleDocument new_document(const Head& head, std::string name)
{
    StyleDocument doc;
    doc.name = std::move(name);
    doc.head.path = head.source_path();
    doc.head.sha256 = head.content_hash();
    // Fitted once here, then kept (and editable) in the document.
    doc.head.symmetry_plane = fit_symmetry_plane(head).plane;
    doc.units = head.units();
    doc.scalp = head.scalp_triangles();
    // New styles keep their hair out of the head (older files, without the setting, do not).
    doc.collision.enabled = true;
    return doc;
}

std::uint32_t create_wisp(StyleDocument& doc, const Head& head,
                          std::vector<std::uint32_t> triangles, std::string name)
{
    check_triangles(head, triangles, "new wisp");
    if (doc.defaults.new_wisp_control_points < 2 || !(doc.defaults.new_wisp_length > 0.0))
        throw InvalidInputException("style defaults: a new wisp needs >= 2 control points and a "
                                    "length > 0");
    Wisp w;
    w.id = doc.next_wisp_id();
    w.name = name.empty() ? "wisp " + std::to_string(w.id) : std::move(name);
    w.triangles = std::move(triangles);
    w.params = doc.defaults.params;
    const glm::dvec3 root = triangle_root(head, w.triangles[0]);
    const glm::dvec3 normal = head.closest_scalp_point(root).normal;
    const int n = doc.defaults.new_wisp_control_points;
    // The default length is in centimetres; the key strand is head geometry.
    const double step = to_head_units(doc.defaults.new_wisp_length, head.units()) / (n - 1);
    for (int i = 0; i < n; ++i)
        w.control_points.push_back(ControlPoint{root + (step * i) * normal, {1.0, 0.0, 0.0, 0.0}});
    w.control_points[0].position = root;
    doc.wisps.push_back(std::move(w));
    return doc.wisps.back().id;
}

void set_wisp_triangles(StyleDocument& doc, const Head& head, std::uint32_t wisp_id,
                        std::vector<std::uint32_t> triangles)
{
    Wisp& w = wisp_or_throw(doc, wisp_id);
    check_triangles(head, triangles, label(w));
    if (triangles[0] != w.triangles[0])
        reroot(w, triangle_root(head, triangles[0]));
    w.triangles = std::move(triangles);
}

void delete_wisp(StyleDocument& doc, std::uint32_t wisp_id)
{
    const auto it = std::find_if(doc.wisps.begin(), doc.wisps.end(),
                                 [&](const Wisp& w) { return w.id == wisp_id; });
    if (it == doc.wisps.end())
        throw InvalidInputException("no wisp with id " + std::to_string(wisp_id));
    doc.wisps.erase(it);
}

void set_params(StyleDocument& doc, std::uint32_t wisp_id, const DistributionParams& params)
{
    Wisp& w = wisp_or_throw(doc, wisp_id);
    validate_params(params, label(w));
    w.params = params;
}

void add_control_point(StyleDocument& doc, std::uint32_t wisp_id, const glm::dvec3& position)
{
    Wisp& w = wisp_or_throw(doc, wisp_id);
    check_room(w);
    check_finite(position, label(w) + " new tip");
    if (position == w.control_points.back().position)
        throw InvalidInputException(label(w) + ": the new tip coincides with the current tip");
    w.control_points.push_back(ControlPoint{position, {1.0, 0.0, 0.0, 0.0}});
}

void insert_control_point(StyleDocument& doc, std::uint32_t wisp_id, std::size_t index,
                          const glm::dvec3& position)
{
    Wisp& w = wisp_or_throw(doc, wisp_id);
    check_movable_index(w, index, "insert before");
    check_room(w);
    check_finite(position, label(w) + " inserted control point");
    if (position == w.control_points[index].position ||
        position == w.control_points[index - 1].position)
        throw InvalidInputException(label(w) + ": the inserted point coincides with a neighbour");
    w.control_points.insert(w.control_points.begin() + static_cast<std::ptrdiff_t>(index),
                            ControlPoint{position, {1.0, 0.0, 0.0, 0.0}});
}

void move_control_point(StyleDocument& doc, std::uint32_t wisp_id, std::size_t index,
                        const glm::dvec3& position)
{
    Wisp& w = wisp_or_throw(doc, wisp_id);
    check_movable_index(w, index, "move");
    check_finite(position, label(w) + " control point " + std::to_string(index));
    const bool hits_prev = position == w.control_points[index - 1].position;
    const bool hits_next =
        index + 1 < w.control_points.size() && position == w.control_points[index + 1].position;
    if (hits_prev || hits_next)
        throw InvalidInputException(label(w) + ": control point " + std::to_string(index) +
                                    " would coincide with its neighbour");
    w.control_points[index].position = position;
}

void set_control_point_positions(StyleDocument& doc, std::uint32_t wisp_id,
                                 const std::vector<glm::dvec3>& positions)
{
    Wisp& w = wisp_or_throw(doc, wisp_id);
    if (positions.size() != w.control_points.size())
        throw InvalidInputException(label(w) + ": " + std::to_string(positions.size()) +
                                    " positions given for " +
                                    std::to_string(w.control_points.size()) + " control points");
    if (positions[0] != w.control_points[0].position)
        throw InvalidInputException(label(w) + ": cannot move control point 0, the root (it sits "
                                               "at the centre of the wisp's first triangle)");
    for (std::size_t i = 1; i < positions.size(); ++i)
    {
        check_finite(positions[i], label(w) + " control point " + std::to_string(i));
        if (positions[i] == positions[i - 1])
            throw InvalidInputException(label(w) + ": control point " + std::to_string(i) +
                                        " would coincide with its neighbour");
    }
    for (std::size_t i = 1; i < positions.size(); ++i)
        w.control_points[i].position = positions[i];
}

std::size_t keep_key_strand_outside(StyleDocument& doc, const Head& head, std::uint32_t wisp_id)
{
    Wisp& w = wisp_or_throw(doc, wisp_id);
    if (!doc.collision.enabled)
        return 0;
    const double margin = to_head_units(doc.collision.margin, head.units());
    const HeadVolume& volume = head.volume();
    std::size_t moved = 0;
    for (std::size_t i = 1; i < w.control_points.size(); ++i)
    {
        const glm::dvec3 p = w.control_points[i].position;
        const glm::dvec3 q = volume.push_out(p, margin);
        if (q == p || q == w.control_points[i - 1].position ||
            (i + 1 < w.control_points.size() && q == w.control_points[i + 1].position))
            continue;
        w.control_points[i].position = q;
        ++moved;
    }
    return moved;
}

void set_head_collision(StyleDocument& doc, const HeadCollision& collision)
{
    if (!(collision.margin >= 0.0 && collision.margin <= max_head_margin_cm))
        throw InvalidInputException("head collision margin: must be a number of cm in [0, " +
                                    format_number(max_head_margin_cm) + "], got " +
                                    format_number(collision.margin));
    doc.collision = collision;
}

double proportional_falloff(double t)
{
    if (!(t >= 0.0) || t >= 1.0)
        return 0.0;
    return 1.0 - t * t * (3.0 - 2.0 * t);
}

std::vector<glm::dvec3> proportional_move(const std::vector<glm::dvec3>& positions,
                                          std::size_t index, const glm::dvec3& displacement,
                                          double radius)
{
    if (index == 0 || index >= positions.size())
        throw InvalidInputException("proportional move: control point " + std::to_string(index) +
                                    " cannot move (the key strand has " +
                                    std::to_string(positions.size()) +
                                    " control points; 0 is the root)");
    if (!(radius >= 0.0) || !std::isfinite(radius))
        throw InvalidInputException("proportional move: the radius must be finite and >= 0");
    if (!std::isfinite(displacement.x) || !std::isfinite(displacement.y) ||
        !std::isfinite(displacement.z))
        throw InvalidInputException("proportional move: the displacement is not finite");
    std::vector<glm::dvec3> out = positions;
    out[index] += displacement;
    if (radius == 0.0)
        return out;
    // Outwards from the moved point, each way, while the arc distance is under the radius.
    double d = 0.0;
    for (std::size_t i = index + 1; i < positions.size(); ++i)
    {
        d += glm::length(positions[i] - positions[i - 1]);
        const double weight = proportional_falloff(d / radius);
        if (weight == 0.0)
            break;
        out[i] += weight * displacement;
    }
    d = 0.0;
    for (std::size_t i = index - 1; i >= 1; --i)
    {
        d += glm::length(positions[i + 1] - positions[i]);
        const double weight = proportional_falloff(d / radius);
        if (weight == 0.0)
            break;
        out[i] += weight * displacement;
    }
    return out;
}

void delete_control_point(StyleDocument& doc, std::uint32_t wisp_id, std::size_t index)
{
    Wisp& w = wisp_or_throw(doc, wisp_id);
    check_movable_index(w, index, "delete");
    if (w.control_points.size() <= 2)
        throw InvalidInputException(label(w) + ": a key strand keeps at least 2 control points");
    if (index + 1 < w.control_points.size() &&
        w.control_points[index - 1].position == w.control_points[index + 1].position)
        throw InvalidInputException(label(w) + ": deleting control point " + std::to_string(index) +
                                    " would join two equal points");
    w.control_points.erase(w.control_points.begin() + static_cast<std::ptrdiff_t>(index));
}

void rotate_styling_frame(StyleDocument& doc, std::uint32_t wisp_id, std::size_t index,
                          StylingAxis about, double angle)
{
    Wisp& w = wisp_or_throw(doc, wisp_id);
    if (index >= w.control_points.size())
        throw InvalidInputException(label(w) + ": control point " + std::to_string(index) +
                                    " does not exist");
    if (!std::isfinite(angle))
        throw InvalidInputException(label(w) + ": rotation angle is not finite");
    ControlPoint& c = w.control_points[index];
    c.frame_rotation = rotate_about_axis(c.frame_rotation, about, angle);
}

void carry_styling_frame(StyleDocument& doc, const Head& head, const Wisp& before,
                         std::size_t index, StylingAxis keep)
{
    Wisp& w = wisp_or_throw(doc, before.id);
    if (index >= w.control_points.size() || index >= before.control_points.size())
        throw InvalidInputException(label(w) + ": control point " + std::to_string(index) +
                                    " does not exist");
    w.control_points[index].frame_rotation = carried_frame_rotation(before, w, head, index, keep);
}

void paste_key_strand(StyleDocument& doc, std::uint32_t source_id, std::uint32_t target_id)
{
    const Wisp& source = wisp_or_throw(doc, source_id);
    Wisp& target = wisp_or_throw(doc, target_id);
    target.control_points = rooted_copy(source.control_points, target.control_points[0].position);
}

glm::dvec3 mirror_point(const Plane& plane, const glm::dvec3& p)
{
    return p - 2.0 * glm::dot(p - plane.point, plane.normal) * plane.normal;
}

glm::dquat mirror_rotation(const glm::dquat& q)
{
    // A mirrored control point's default frame is (t', n', -b') in terms of the mirrored axes,
    // i.e. the local reflection z -> -z; conjugating a rotation by it negates x and y of the
    // quaternion's vector part. Applying it twice gives q back exactly.
    return {q.w, -q.x, -q.y, q.z};
}

std::uint32_t mirror_triangle(const Head& head, const Plane& plane, std::uint32_t triangle)
{
    const glm::dvec3 c = mirror_point(plane, triangle_centroid(head.mesh(), triangle));
    return head.scalp_triangle_at(c);
}

void mirror_key_strand(StyleDocument& doc, std::uint32_t source_id, std::uint32_t target_id)
{
    const Wisp& source = wisp_or_throw(doc, source_id);
    Wisp& target = wisp_or_throw(doc, target_id);
    const Plane& plane = doc.head.symmetry_plane;
    std::vector<ControlPoint> mirrored = source.control_points;
    for (ControlPoint& c : mirrored)
    {
        c.position = mirror_point(plane, c.position);
        c.frame_rotation = mirror_rotation(c.frame_rotation);
    }
    target.control_points = rooted_copy(mirrored, target.control_points[0].position);
}

std::uint32_t mirror_wisp(StyleDocument& doc, const Head& head, std::uint32_t source_id)
{
    const Wisp& source = wisp_or_throw(doc, source_id);
    const Plane& plane = doc.head.symmetry_plane;
    Wisp w = source;
    w.id = doc.next_wisp_id();
    w.name = source.name + " (mirror)";
    w.triangles.clear();
    std::set<std::uint32_t> seen;
    for (std::uint32_t t : source.triangles)
    {
        const std::uint32_t m = mirror_triangle(head, plane, t);
        if (seen.insert(m).second)
            w.triangles.push_back(m);
    }
    for (ControlPoint& c : w.control_points)
    {
        c.position = mirror_point(plane, c.position);
        c.frame_rotation = mirror_rotation(c.frame_rotation);
    }
    // On a mesh that is not exactly symmetric the mirrored root misses the mirrored triangle's
    // centre slightly; the key strand follows its triangle, as everywhere else.
    reroot(w, triangle_root(head, w.triangles[0]));
    doc.wisps.push_back(std::move(w));
    return doc.wisps.back().id;
}

} // namespace hair::edit
