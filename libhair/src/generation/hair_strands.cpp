#include "hair/generation/hair_strands.h"

#include <cstdint>
#include <limits>
#include <string>

#include "hair/base/errors.h"

namespace hair {

std::string wisp_label(const HairStrands& strands, std::size_t w)
{
    return "wisps[" + std::to_string(w) + "] (id " + std::to_string(strands.wisps[w].wisp_id) + ")";
}

void check_strand_offsets(const HairStrands& strands)
{
    if (strands.points.size() % 3 != 0)
        throw InvalidInputException("hair strands: points holds " +
                                    std::to_string(strands.points.size()) +
                                    " floats, not a multiple of 3");
    const std::size_t strand_count = strands.strand_count();
    if (strands.strand_offsets.empty())
    {
        if (!strands.points.empty())
            throw InvalidInputException("hair strands: points without strand_offsets");
    }
    else
    {
        if (strands.strand_offsets.front() != 0)
            throw InvalidInputException("hair strands: strand_offsets[0] is " +
                                        std::to_string(strands.strand_offsets.front()) +
                                        ", expected 0");
        for (std::size_t s = 0; s < strand_count; ++s)
            if (strands.strand_offsets[s + 1] < strands.strand_offsets[s])
                throw InvalidInputException("hair strands: strand_offsets[" +
                                            std::to_string(s + 1) + "] is smaller than entry " +
                                            std::to_string(s));
        if (strands.strand_offsets.back() != strands.point_count())
            throw InvalidInputException("hair strands: strand_offsets ends at " +
                                        std::to_string(strands.strand_offsets.back()) +
                                        " but there are " + std::to_string(strands.point_count()) +
                                        " points");
    }
}

void check_strand_layout(const HairStrands& strands)
{
    check_strand_offsets(strands);
    const std::size_t strand_count = strands.strand_count();
    std::size_t next = 0;
    for (std::size_t w = 0; w < strands.wisps.size(); ++w)
    {
        const HairStrands::WispRange& range = strands.wisps[w];
        if (range.first_strand != next)
            throw InvalidInputException("hair strands: " + wisp_label(strands, w) +
                                        " starts at strand " + std::to_string(range.first_strand) +
                                        ", expected " + std::to_string(next) +
                                        " (wisps must cover strands in order)");
        next += range.strand_count;
        if (next > strand_count)
            throw InvalidInputException("hair strands: " + wisp_label(strands, w) +
                                        " ends at strand " + std::to_string(next) +
                                        " past the strand count " + std::to_string(strand_count));
    }
    if (next != strand_count)
        throw InvalidInputException("hair strands: wisps cover " + std::to_string(next) +
                                    " strands of " + std::to_string(strand_count));
}

void append_strands(HairStrands& out, const HairStrands& more)
{
    const auto lengths = [](const HairStrands& s, const char* which) {
        if (s.lengths.size() != s.strand_count())
            throw InvalidInputException(std::string("append strands: ") + which + " has " +
                                        std::to_string(s.lengths.size()) + " lengths for " +
                                        std::to_string(s.strand_count()) + " strands");
    };
    // `more` in full; `out` only at its ends, so that appending many wisps one by one stays
    // linear (what earlier appends made is consistent by construction).
    try
    {
        check_strand_layout(more);
    }
    catch (const InvalidInputException& e)
    {
        throw InvalidInputException(std::string("append strands: the strands appended: ") +
                                    e.what());
    }
    lengths(more, "the strands appended");
    lengths(out, "the target");
    if (out.points.size() % 3 != 0 || (out.strand_offsets.empty() && !out.points.empty()) ||
        (!out.strand_offsets.empty() &&
         (out.strand_offsets.front() != 0 || out.strand_offsets.back() != out.point_count())))
        throw InvalidInputException("append strands: the target's strand_offsets do not start at 0 "
                                    "and end at its point count " +
                                    std::to_string(out.point_count()));
    const std::size_t covered = out.wisps.empty() ? 0
                                                  : std::size_t{out.wisps.back().first_strand} +
                                                        out.wisps.back().strand_count;
    if (covered != out.strand_count())
        throw InvalidInputException("append strands: the target's wisps cover " +
                                    std::to_string(covered) + " strands of " +
                                    std::to_string(out.strand_count()));
    constexpr std::size_t limit = std::numeric_limits<std::uint32_t>::max();
    const std::size_t points = out.point_count(), strands = out.strand_count();
    if (points + more.point_count() > limit || strands + more.strand_count() > limit)
        throw InvalidInputException("append strands: the result would have " +
                                    std::to_string(points + more.point_count()) + " points and " +
                                    std::to_string(strands + more.strand_count()) +
                                    " strands (at most " + std::to_string(limit) + " each)");
    const auto point_shift = static_cast<std::uint32_t>(points);
    const auto strand_shift = static_cast<std::uint32_t>(strands);
    if (!more.strand_offsets.empty())
    {
        out.points.insert(out.points.end(), more.points.begin(), more.points.end());
        if (out.strand_offsets.empty())
            out.strand_offsets.push_back(0);
        out.strand_offsets.reserve(out.strand_offsets.size() + more.strand_count());
        for (std::size_t s = 1; s < more.strand_offsets.size(); ++s)
            out.strand_offsets.push_back(more.strand_offsets[s] + point_shift);
        out.lengths.insert(out.lengths.end(), more.lengths.begin(), more.lengths.end());
    }
    for (HairStrands::WispRange range : more.wisps)
    {
        range.first_strand += strand_shift;
        out.wisps.push_back(range);
    }
}

} // namespace hair
