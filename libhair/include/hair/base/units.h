#pragma once

#include <string>

namespace hair {

//! The length unit of a head's coordinates. Every length in libhair (control points, offset
//! radii, growth) is in head units; densities are always strands per square centimetre and are
//! converted through `cm_per_unit`.
struct LengthUnit
{
    std::string name{"cm"};  //!< "mm", "cm", "dm", "m" or "unitless"
    double cm_per_unit{1.0}; //!< centimetres per head unit; > 0 and finite

    bool operator==(const LengthUnit&) const = default;
};

//! Parses "mm", "cm", "dm", "m" (fixed scale) or "unitless" (needs a scale, `cm_per_unit`).
//! \throw InvalidInputException for an unknown name or a non-positive / non-finite scale.
LengthUnit make_length_unit(const std::string& name, double cm_per_unit_for_unitless = 1.0);

} // namespace hair
