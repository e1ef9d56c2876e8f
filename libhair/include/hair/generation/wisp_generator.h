#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hair/base/errors.h"
#include "hair/generation/hair_strands.h"
#include "hair/generation/key_strand.h"
#include "hair/generation/memory_budget.h"
#include "hair/head/head.h"
#include "hair/geometry/root_sampling.h"
#include "hair/style/style_document.h"

namespace hair {

//! Thrown when GenerationOptions::progress asks to stop.
class GenerationCancelled : public HairError
{
public:
    GenerationCancelled() : HairError("generation cancelled") {}
};

//! Options that do not change what a strand looks like, only how much is made and how fast.
struct GenerationOptions
{
    int threads{0};              //!< 0 = all hardware threads; the output never depends on it
    double strand_fraction{1.0}; //!< (0, 1]: preview keeps strands [0, fraction * count)
    //! Refuse (InvalidInputException, before anything is allocated for the strands or the
    //! blue-noise roots) a generation whose estimate (estimate_generation) exceeds this many
    //! bytes; the message gives the estimate, the budget and the wisps that take the most.
    //! Independently of it, a generation is always refused beyond 2^32 - 1 points or strands
    //! (strand offsets are 32-bit).
    std::uint64_t memory_budget_bytes{default_memory_budget_bytes};
    //! Check the budget as if strand_fraction were 1: a preview that must not accept what its
    //! full generation would refuse (the application's edits while a handle is dragged).
    bool budget_in_full{false};
    //! Called from one thread as members are made, with the fraction done in [0, 1]; returning
    //! false cancels: generate_style then throws GenerationCancelled and `out` is left empty.
    std::function<bool(double)> progress{};
    bool override_seed{false};
    std::uint64_t seed{0}; //!< used instead of the style's seed when override_seed
};

//! The memory generate_style (all of `doc`'s wisps) would need with `options`, from the planned
//! strand counts and key strand samples: max_points x generation_bytes_per_point + strands x
//! generation_bytes_per_strand, plus, for blue-noise wisps, their full strand count x
//! blue_noise_bytes_per_strand. Allocates nothing in proportion to the strands.
//! \throw InvalidInputException as generate_style for a wisp that does not fit the head.
GenerationEstimate estimate_generation(const StyleDocument& doc, const Head& head,
                                       const GenerationOptions& options = {});

//! The number of member strands of a wisp: floor(density * area_cm2), plus one more with
//! probability equal to the fractional part (decided by the wisp's WispCount stream).
std::uint32_t wisp_strand_count(const Wisp& wisp, const Head& head, std::uint64_t style_seed);

//! estimate_generation for one wisp of `doc`: what generate_wisp(doc, wisp_id, ...) with
//! `options` checks against options.memory_budget_bytes before it allocates.
//! \throw InvalidInputException for an unknown wisp id, or as estimate_generation.
GenerationEstimate estimate_wisp(const StyleDocument& doc, std::uint32_t wisp_id, const Head& head,
                                 const GenerationOptions& options = {});

//! The roots of members [0, count) of `wisp` exactly as generate_style draws them with
//! `style_seed` (the style's seed, or GenerationOptions::seed when overridden): the position
//! (double; the strand's first point is its float32 rounding) and the triangle it was sampled on.
//! Blue-noise wisps are resampled in full, as their generation does.
//! \throw InvalidInputException naming the wisp for triangles that do not fit the head and for
//! a count over wisp_strand_count.
std::vector<RootSample> member_roots(const Wisp& wisp, const Head& head, std::uint64_t style_seed,
                                     std::uint32_t count);

//! Generates the member strands of every wisp in document order into `out` (reusing its
//! capacity). Member s of a wisp draws everything from its own stream (style seed, wisp id,
//! wisp seed, s), so the result is bit-identical for any thread count and one wisp's edit never
//! changes another's strands:
//!  - root: uniform by area over the wisp's triangles (or blue-noise, see RootSampling);
//!  - length L: truncated normal, mean 0.95 K, sd length_sd * K, within [0.90 K, 1.00 K], K the
//!    key length; the member ends where its own polyline reaches arc length L, the last point
//!    interpolated on that chord; a member that its offsets made shorter than L in full is
//!    continued straight along its last chord to L (its last point moves). Every member's own
//!    arc length is L, to float32 rounding;
//!  - offset (max_offset, offset_growth and shape_variation are cm, converted to head units with
//!    the head's LengthUnit): o0 uniform in the ball of radius max_offset, expressed in the key
//!    strand's RMF
//!    (tangent, normal, binormal). The root stays on the scalp where it was sampled: the offset
//!    ramps from 0 at the root to o0 at control point 1 and then grows by offset_growth per
//!    control point along o0's direction, linearly in the spline parameter;
//!  - shape variation (off when 0): each control point after the root jittered by a vector
//!    uniform in a ball of that radius, added through the uniform Catmull-Rom basis.
//! \throw InvalidInputException naming the wisp for one that does not fit the head (triangles out
//! of range, zero area, a degenerate key strand), and, before allocating, for a generation over
//! options.memory_budget_bytes (naming the estimate, the budget and the wisps that take the most)
//! or over 2^32 - 1 points or strands.
void generate_style(const StyleDocument& doc, const Head& head, HairStrands& out,
                    const GenerationOptions& options = {});

//! Generates only the wisp with id `wisp_id` (same strands as in generate_style).
void generate_wisp(const StyleDocument& doc, std::uint32_t wisp_id, const Head& head,
                   HairStrands& out, const GenerationOptions& options = {});

} // namespace hair
