#include "hair/generation/key_strand.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <glm/geometric.hpp>

#include "hair/base/errors.h"
#include "hair/base/text.h"

namespace hair {

CatmullRomSpline key_strand_spline(const Wisp& wisp)
{
    std::vector<glm::dvec3> points;
    points.reserve(wisp.control_points.size());
    for (const ControlPoint& c : wisp.control_points)
        points.push_back(c.position);
    return CatmullRomSpline(std::move(points), wisp.params.parameterization);
}

int member_samples_per_segment(const Wisp& wisp, const LengthUnit& units)
{
    const DistributionParams& p = wisp.params;
    const ShapeOperators& shape = p.shape;
    // The shortest feature along the strand, cm.
    double feature = std::numeric_limits<double>::infinity();
    if (shape.curl.enabled)
        feature = std::min(feature, shape.curl.pitch);
    if (shape.wave.enabled)
        feature = std::min(feature, shape.wave.wavelength);
    if (shape.frizz.enabled)
        feature = std::min(feature, 1.0 / (1.5 * shape.frizz.frequency));
    if (shape.twist.enabled && shape.twist.turns_per_cm != 0.0)
        feature = std::min(feature, 1.0 / std::abs(shape.twist.turns_per_cm));
    if (!std::isfinite(feature) || wisp.control_points.size() < 2)
        return p.samples_per_segment;
    double polygon = 0.0;
    for (std::size_t i = 1; i < wisp.control_points.size(); ++i)
        polygon +=
            glm::length(wisp.control_points[i].position - wisp.control_points[i - 1].position);
    const double segment_cm =
        polygon * units.cm_per_unit / static_cast<double>(wisp.control_points.size() - 1);
    const double needed = std::ceil(12.0 * segment_cm / feature);
    constexpr int most = 256;
    if (!(needed < most))
        return std::max(p.samples_per_segment, most);
    return std::max(p.samples_per_segment, static_cast<int>(needed));
}

KeyStrand build_key_strand(const Wisp& wisp, const Head& head)
{
    if (wisp.control_points.size() < 2)
        throw InvalidInputException(wisp_label(wisp) +
                                    ": a key strand needs at least 2 control points");
    const CatmullRomSpline spline = key_strand_spline(wisp);
    KeyStrand key;
    key.curve = sample_curve(spline, member_samples_per_segment(wisp, head.units()));
    const glm::dvec3 root_normal = head.closest_scalp_point(wisp.control_points[0].position).normal;
    key.frames = rotation_minimizing_frames(key.curve.positions, key.curve.tangents, root_normal);
    key.length = key.curve.arc_length.back();
    if (!(key.length > 0.0))
        throw InvalidInputException(wisp_label(wisp) + ": the key strand has zero length");
    return key;
}

void key_strands(const StyleDocument& doc, const Head& head, HairStrands& out)
{
    out.clear();
    out.strand_offsets.push_back(0);
    std::uint32_t points = 0;
    for (const Wisp& w : doc.wisps)
    {
        const KeyStrand key = build_key_strand(w, head);
        HairStrands::WispRange range;
        range.wisp_id = w.id;
        range.first_strand = static_cast<std::uint32_t>(out.lengths.size());
        range.strand_count = 1;
        range.key_length = key.length;
        range.colour = w.colour;
        for (std::uint32_t t : w.triangles)
        {
            if (t >= head.triangle_areas().size())
                throw InvalidInputException(wisp_label(w) + ": triangle " + std::to_string(t) +
                                            " is out of range");
            range.area += head.triangle_areas()[t];
        }
        range.area_cm2 = range.area * head.units().cm_per_unit * head.units().cm_per_unit;
        out.wisps.push_back(range);
        for (const glm::dvec3& p : key.curve.positions)
        {
            out.points.push_back(static_cast<float>(p.x));
            out.points.push_back(static_cast<float>(p.y));
            out.points.push_back(static_cast<float>(p.z));
        }
        points += static_cast<std::uint32_t>(key.curve.positions.size());
        out.strand_offsets.push_back(points);
        out.lengths.push_back(static_cast<float>(key.length));
    }
}

} // namespace hair
