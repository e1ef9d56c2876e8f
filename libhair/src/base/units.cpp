#include "hair/base/units.h"

#include <cmath>

#include "hair/base/errors.h"

namespace hair {

LengthUnit make_length_unit(const std::string& name, double cm_per_unit_for_unitless)
{
    if (name == "mm")
        return {"mm", 0.1};
    if (name == "cm")
        return {"cm", 1.0};
    if (name == "dm")
        return {"dm", 10.0};
    if (name == "m")
        return {"m", 100.0};
    if (name == "unitless")
    {
        if (!std::isfinite(cm_per_unit_for_unitless) || cm_per_unit_for_unitless <= 0.0)
            throw InvalidInputException("unit scale must be a finite number > 0 cm per unit, got " +
                                        std::to_string(cm_per_unit_for_unitless));
        return {"unitless", cm_per_unit_for_unitless};
    }
    throw InvalidInputException("unknown length unit '" + name +
                                "' (expected mm, cm, dm, m or unitless)");
}

} // namespace hair
