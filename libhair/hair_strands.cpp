#include "hair_strands.h"

#include <string>

#include "errors.h"

namespace hair {

namespace {

std::string wisp_label(const HairStrands& strands, std::size_t w)
{
    return "wisps[" + std::to_string(w) + "] (id " + std::to_string(strands.wisps[w].wisp_id) + ")";
}

} // namespace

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
            throw InvalidInputException(
                "hair strands: strand_offsets ends at " +
                std::to_string(strands.strand_offsets.back()) + " but there are " +
                std::to_string(strands.point_count()) + " points");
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
                                        " starts at strand " +
                                        std::to_string(range.first_strand) + ", expected " +
                                        std::to_string(next) + " (wisps must cover strands in order)");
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

} // namespace hair
