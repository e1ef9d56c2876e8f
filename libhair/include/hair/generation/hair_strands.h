#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <new>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace hair {

//! Memory for a point buffer. Blocks of 2 MiB or more are aligned to 2 MiB and advised as
//! transparent huge pages (Linux madvise(MADV_HUGEPAGE); elsewhere plain memory), so that the
//! first touch of a 100,000-strand buffer takes about 20 page faults instead of 10,000; and such
//! blocks, when freed, are kept (at most two, at most 1 GiB) for the next buffer that fits, so
//! that a new HairStrands in the same process reuses pages already there (docs/performance.md).
//! \throw std::bad_alloc when the memory is not there.
void* allocate_point_block(std::size_t bytes);
void free_point_block(void* block, std::size_t bytes) noexcept;
//! Gives the kept blocks back to the system (e.g. after closing a large style).
void release_point_blocks() noexcept;

//! The allocator of HairStrands::points. Growing the buffer leaves the new elements
//! uninitialised (default-initialised, like `new float[n]`) instead of writing zeros: the
//! generator sizes the buffer for the most points it may write and fills it in parallel, so a
//! zero fill would be one more single-threaded pass over all of it (and its page faults).
template <class T>
struct PointAllocator
{
    using value_type = T;

    PointAllocator() noexcept = default;
    template <class U>
    PointAllocator(const PointAllocator<U>&) noexcept
    {}

    T* allocate(std::size_t n)
    {
        if (n > std::size_t(-1) / sizeof(T))
            throw std::bad_array_new_length();
        return static_cast<T*>(allocate_point_block(n * sizeof(T)));
    }
    void deallocate(T* p, std::size_t n) noexcept { free_point_block(p, n * sizeof(T)); }

    template <class U>
    void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>)
    {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args)
    {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }

    template <class U>
    bool operator==(const PointAllocator<U>&) const noexcept
    {
        return true;
    }
};

//! Float32 xyz triples (see PointAllocator: growing it does not write zeros).
using PointBuffer = std::vector<float, PointAllocator<float>>;

//! Generated strands of a whole style, grouped by wisp in document order. Points are float32
//! xyz in head units, stored contiguously; strand `s` owns points
//! [strand_offsets[s], strand_offsets[s + 1]). Buffers keep their capacity between generations.
struct HairStrands
{
    PointBuffer points;                        //!< 3 floats per point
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
        //! Keeping hair out of the head (StyleDocument::collision): member points moved out, and
        //! the largest move, head units; 0 when it is off.
        std::uint64_t points_pushed{0};
        double max_push{0.0};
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
