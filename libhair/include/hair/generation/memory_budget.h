#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hair {

//! What a generation is estimated to hold in memory, for GenerationOptions::memory_budget_bytes:
//! per planned point (an upper bound: every member has at most as many points as its key strand)
//! its float32 xyz; per planned strand its offset, length and wisp index; per blue-noise strand
//! (all of a wisp's members are resampled, whatever the fraction) the candidates, their
//! neighbour lists and the elimination heap while its roots are drawn (measured on this
//! implementation: docs/reliability.md).
constexpr std::uint64_t generation_bytes_per_point = 12;
constexpr std::uint64_t generation_bytes_per_strand = 12;
constexpr std::uint64_t blue_noise_bytes_per_strand = 4096;
//! The default memory budget: 4 GiB.
constexpr std::uint64_t default_memory_budget_bytes = std::uint64_t{4} << 30;

//! The planned size of a generation: per wisp (document order) and in total.
struct GenerationEstimate
{
    struct WispEstimate
    {
        std::uint32_t wisp_id{0};
        std::string name;
        std::uint64_t strands{0};            //!< generated (after strand_fraction)
        std::uint64_t max_points{0};         //!< strands x points of the key strand
        std::uint64_t blue_noise_strands{0}; //!< the whole wisp's strands when blue-noise, else 0
        std::uint64_t bytes{0};
    };
    std::vector<WispEstimate> wisps;
    std::uint64_t strands{0};
    std::uint64_t max_points{0};
    std::uint64_t blue_noise_strands{0};
    std::uint64_t bytes{0};
};

//! The estimate of one wisp: `strands` members of at most `samples` points each, plus the
//! blue-noise candidates of its `blue_noise_strands` (its whole strand count when its roots are
//! blue-noise, else 0). Saturates at 2^64 - 1 instead of wrapping.
GenerationEstimate::WispEstimate estimate_wisp_bytes(std::uint32_t wisp_id, std::string name,
                                                     std::uint64_t strands, std::uint64_t samples,
                                                     std::uint64_t blue_noise_strands);

//! Adds a wisp's estimate to the totals of `estimate` (saturating) and to its list.
void add_wisp_estimate(GenerationEstimate& estimate, GenerationEstimate::WispEstimate wisp);

//! Refuses an estimate over `budget_bytes` (GenerationOptions::memory_budget_bytes), or beyond
//! 2^32 - 1 points or strands, exactly as generate_style does before it allocates.
//! \throw InvalidInputException giving the estimate (points, strands and bytes), the budget and
//! the (at most three) wisps that take the most.
void check_memory_budget(const GenerationEstimate& estimate, std::uint64_t budget_bytes);

//! "12.79 GiB", "512 MiB", "900 bytes": a byte count for messages (binary units).
std::string format_bytes(std::uint64_t bytes);

//! A byte count as people write one (a memory budget on a command line or in a dialog): a number
//! (a fraction allowed) and an optional unit K, M, G or T (powers of 1024, case-insensitive,
//! optionally followed by "iB" or "B"), or "B"/"bytes": "512M", "4G", "1.5GiB", "1000000",
//! "900 bytes". Spaces around the number and before the unit are allowed. Nullopt for anything
//! else, 0, or more than 2^64 - 1 bytes. Reads back what format_bytes writes (to its rounding).
std::optional<std::uint64_t> parse_byte_size(std::string_view text);

} // namespace hair
