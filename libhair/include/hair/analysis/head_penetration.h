#pragma once

#include <cstddef>
#include <cstdint>

#include "hair/generation/hair_strands.h"
#include "hair/head/head.h"

namespace hair {

//! How much of the hair lies inside the head, measured (Head::volume), with what keeping it out
//! did (StyleDocument::collision) as the generator reported it.
struct HeadPenetration
{
    std::uint64_t points_checked{0}; //!< member points after the root
    std::uint64_t points_inside{0};  //!< of them, with signed distance < 0
    double deepest_cm{0.0};          //!< the largest depth of a point inside, cm (0 if none)
    std::uint64_t points_pushed{0};  //!< moved out by the generator (WispRange::points_pushed)
    double max_push_cm{0.0};         //!< the generator's largest move, cm
};

//! Measures the strands [first, first + count) of `strands` against the head: every point after
//! each strand's root (the root lies on the scalp) is inside when its signed distance is < 0.
//! Exact, and cheaper than one query a point: a point is queried only where the previous answer
//! minus the chords since it (the signed distance is 1-Lipschitz) cannot rule it out. The
//! generator's figures are summed over the wisp ranges that overlap the strands.
//! \throw InvalidInputException for strands out of range.
HeadPenetration measure_head_penetration(const HairStrands& strands, const Head& head,
                                         std::size_t first, std::size_t count);

//! measure_head_penetration over all strands.
HeadPenetration measure_head_penetration(const HairStrands& strands, const Head& head);

} // namespace hair
