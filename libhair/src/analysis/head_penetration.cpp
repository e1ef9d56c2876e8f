#include "hair/analysis/head_penetration.h"

#include <algorithm>
#include <string>

#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "hair/base/errors.h"

namespace hair {

namespace {

HeadPenetration combine(HeadPenetration a, const HeadPenetration& b)
{
    a.points_checked += b.points_checked;
    a.points_inside += b.points_inside;
    a.deepest_cm = std::max(a.deepest_cm, b.deepest_cm);
    return a;
}

HeadPenetration measure_strand(const HairStrands& strands, const HeadVolume& volume, std::size_t s,
                               double cm_per_unit)
{
    HeadPenetration r;
    const std::uint32_t n = strands.strand_size(s);
    const float* p = strands.strand_points(s);
    HeadDistance last;
    bool have_last = false;
    double bound = 0.0; // a lower bound on the signed distance at the previous point
    for (std::uint32_t i = 1; i < n; ++i)
    {
        const glm::dvec3 q(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
        const glm::dvec3 prev(p[3 * i - 3], p[3 * i - 2], p[3 * i - 1]);
        ++r.points_checked;
        bound -= glm::length(q - prev);
        if (have_last && bound >= 0.0)
            continue;
        last = have_last ? volume.query(q, last) : volume.query(q);
        have_last = true;
        bound = last.signed_distance;
        if (last.signed_distance < 0.0)
        {
            ++r.points_inside;
            r.deepest_cm = std::max(r.deepest_cm, -last.signed_distance * cm_per_unit);
        }
    }
    return r;
}

} // namespace

HeadPenetration measure_head_penetration(const HairStrands& strands, const Head& head,
                                         std::size_t first, std::size_t count)
{
    if (first > strands.strand_count() || count > strands.strand_count() - first)
        throw InvalidInputException("head penetration: strands [" + std::to_string(first) + ", " +
                                    std::to_string(first + count) + ") out of range (" +
                                    std::to_string(strands.strand_count()) + " strands)");
    const HeadVolume& volume = head.volume();
    const double cm = head.units().cm_per_unit;
    HeadPenetration r = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(first, first + count, 256), HeadPenetration{},
        [&](const tbb::blocked_range<std::size_t>& range, HeadPenetration acc) {
            for (std::size_t s = range.begin(); s != range.end(); ++s)
                acc = combine(acc, measure_strand(strands, volume, s, cm));
            return acc;
        },
        combine);
    for (const HairStrands::WispRange& w : strands.wisps)
        if (w.first_strand < first + count && first < std::size_t{w.first_strand} + w.strand_count)
        {
            r.points_pushed += w.points_pushed;
            r.max_push_cm = std::max(r.max_push_cm, w.max_push * cm);
        }
    return r;
}

HeadPenetration measure_head_penetration(const HairStrands& strands, const Head& head)
{
    return measure_head_penetration(strands, head, 0, strands.strand_count());
}

} // namespace hair
