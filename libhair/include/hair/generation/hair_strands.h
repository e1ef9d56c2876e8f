#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace hair {

//! Generated strands of a whole style, grouped by wisp in document order. Points are float32
//! xyz in head units, stored contiguously; strand `s` owns points
//! [strand_offsets[s], strand_offsets[s + 1]). Buffers keep their capacity between generations.
struct HairStrands
{
    std::vector<float> points;                 //!< 3 floats per point
    std::vector<std::uint32_t> strand_offsets; //!< strand_count() + 1 entries, first is 0
    std::vector<float>
        lengths; //!< arc length of each strand's polyline (its drawn length), head units
    //! Per wisp (document order): its id and the strands [first_strand, first_strand + count).
    struct WispRange
    {
        std::uint32_t wisp_id{0};
        std::uint32_t first_strand{0};
        std::uint32_t strand_count{0};
        double area{0.0}; //!< wisp area, head units squared
        double area_cm2{0.0};
        double key_length{0.0}; //!< key strand arc length, head units
        std::array<float, 3> colour{0.0f, 0.0f, 0.0f};
    };
    std::vector<WispRange> wisps;

    std::size_t strand_count() const
    {
        return strand_offsets.empty() ? 0 : strand_offsets.size() - 1;
    }
    std::size_t point_count() const { return points.size() / 3; }
    std::uint32_t strand_size(std::size_t s) const
    {
        return strand_offsets[s + 1] - strand_offsets[s];
    }
    const float* strand_points(std::size_t s) const
    {
        return points.data() + 3 * strand_offsets[s];
    }
    void clear()
    {
        points.clear();
        strand_offsets.clear();
        lengths.clear();
        wisps.clear();
    }
};

//! The wisp range `w` for messages: `wisps[2] (id 7)`. Precondition: w < strands.wisps.size().
std::string wisp_label(const HairStrands& strands, std::size_t w);

//! Checks the point buffers: points a multiple of 3, strand_offsets empty (no strands, no points)
//! or starting at 0, non-decreasing and ending at the point count. `lengths` and `wisps` are not
//! checked. \throw InvalidInputException naming the entry at fault.
void check_strand_offsets(const HairStrands& strands);

//! check_strand_offsets, and wisp ranges that cover all strands in order without gaps (strands
//! grouped by wisp): the layout every writer relies on.
//! \throw InvalidInputException naming the entry at fault.
void check_strand_layout(const HairStrands& strands);

//! Appends the strands of `more` to `out`: its points, strand offsets (shifted by out's point
//! count), lengths and wisp ranges (first_strand shifted by out's strand count). Appending
//! generate_wisp results in document order gives generate_style's output, byte for byte.
//! `out` keeps its capacity; `out` empty (no strand_offsets) starts the layout.
//! \throw InvalidInputException when `more` fails check_strand_layout, `out`'s ends do not fit
//! (strand_offsets from 0 to its point count, its last wisp range ending at its strand count; the
//! rest of `out` is not checked again, so appending n wisps one by one is linear), a lengths array
//! does not hold one entry per strand, or the result would have more than 2^32 - 1 points or
//! strands; `out` is unchanged then.
void append_strands(HairStrands& out, const HairStrands& more);

} // namespace hair
