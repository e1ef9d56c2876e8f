#pragma once

#include <string>

namespace hair {

//! The length unit of a head's coordinates. Geometry (the head mesh, control points, generated
//! strands) is in head units. Every length a user sets as a parameter (DistributionParams' offset
//! radii, growth and shape variation, StyleDefaults::new_wisp_length) is in centimetres, so the
//! same numbers mean the same hair on a head in any unit; libhair converts them to head units
//! with `to_head_units` where it uses them (the wisp generator, create_wisp). Densities are
//! strands per square centimetre, converted through `cm_per_unit` likewise.
struct LengthUnit
{
    std::string name{"cm"};  //!< "mm", "cm", "dm", "m" or "unitless"
    double cm_per_unit{1.0}; //!< centimetres per head unit; > 0 and finite

    bool operator==(const LengthUnit&) const = default;
};

//! `cm` centimetres in the head units of `unit` (on a "cm" head: `cm` itself, bit for bit).
inline double to_head_units(double cm, const LengthUnit& unit)
{
    return cm / unit.cm_per_unit;
}

//! `head_units` of `unit` in centimetres.
inline double to_cm(double head_units, const LengthUnit& unit)
{
    return head_units * unit.cm_per_unit;
}

//! Parses "mm", "cm", "dm", "m" (fixed scale) or "unitless" (needs a scale, `cm_per_unit`).
//! \throw InvalidInputException for an unknown name or a non-positive / non-finite scale.
LengthUnit make_length_unit(const std::string& name, double cm_per_unit_for_unitless = 1.0);

} // namespace hair
