#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "hair/generation/hair_strands.h"
#include "hair/base/units.h"

namespace hair {

//! A similarity transform `p' = scale * rotation * p + translation`: what aligns hair captured
//! or exported elsewhere with a head (its unit, its orientation, its placement). `translation`
//! is in the units of the result.
struct SimilarityTransform
{
    double scale{1.0};                       //!< > 0 and finite
    glm::dquat rotation{1.0, 0.0, 0.0, 0.0}; //!< unit quaternion (w, x, y, z)
    glm::dvec3 translation{0.0, 0.0, 0.0};   //!< finite

    bool is_identity() const
    {
        return scale == 1.0 && rotation == glm::dquat(1.0, 0.0, 0.0, 0.0) &&
               translation == glm::dvec3(0.0);
    }

    bool operator==(const SimilarityTransform&) const = default;
};

//! The transform `b * a`: `a` first, then `b`.
SimilarityTransform compose(const SimilarityTransform& b, const SimilarityTransform& a);

//! The scale that converts lengths in `from` into lengths in `to` (from.cm_per_unit /
//! to.cm_per_unit), no rotation, no translation.
//! \throw InvalidInputException when a unit's cm_per_unit is not finite and > 0.
SimilarityTransform unit_conversion(const LengthUnit& from, const LengthUnit& to);

//! Checks `t` as transform_strands does, without applying it.
//! \throw InvalidInputException for a scale that is not finite and > 0, a rotation whose norm is
//! more than 1e-9 away from 1, or a non-finite translation.
void check_similarity(const SimilarityTransform& t);

//! Sets `strands.lengths` to each strand's polyline arc length (sum of its chord lengths,
//! accumulated in double from the float32 points, stored as float; 0 for a 1-point strand).
//! \throw InvalidInputException when strand_offsets does not fit `points` (check_strand_offsets).
void compute_strand_lengths(HairStrands& strands);

//! Applies `t` to every point (in double, rounded once to float32) and recomputes the lengths.
//! Wisp ids, ranges and colours are unchanged; each wisp's `key_length` is multiplied by
//! `scale` and `area` by scale^2; `area_cm2` is left as it is (a physical area: a change of unit
//! keeps it, and a real resize is the caller's to account for).
//! \throw InvalidInputException for a scale that is not finite and > 0, a rotation whose norm is
//! more than 1e-9 away from 1, a non-finite translation, a strand_offsets that does not fit
//! `points`, or a point that does not stay finite in float32 (naming strand and point); `strands`
//! is unchanged then.
void transform_strands(HairStrands& strands, const SimilarityTransform& t);

} // namespace hair
