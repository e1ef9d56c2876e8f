#include "hair/analysis/reference_statistics.h"

#include <algorithm>
#include <cmath>

#include "analysis/figures_in_cm.h"

namespace hair {

ReferenceStatistics reference_statistics(const HairStrands& strands, const Head& head,
                                         const StatisticsOptions& options)
{
    validate_statistics_options(options);
    ReferenceStatistics stats;
    stats.strand_count = strands.strand_count();
    stats.point_count = strands.point_count();
    stats.units = head.units();
    const StrandSpan all = all_strands(strands);
    stats.length = length_statistics(strands, all);
    double lower = stats.length.min, upper = stats.length.max;
    if (!(upper > lower))
    {
        // A histogram needs a range: one length gets 1 % of it (1 unit for length 0) about it.
        const double half = std::max(std::abs(lower) * 0.005, 0.5);
        lower -= half;
        upper += half;
    }
    stats.length_histogram = length_histogram(strands, all, lower, upper, options.bins);
    stats.root_density = root_density_map(strands, head, all, options);
    // Measured in head units, reported in cm.
    const double cm = head.units().cm_per_unit;
    detail::lengths_to_cm(stats.length, cm);
    detail::lengths_to_cm(stats.length_histogram, cm);
    detail::lengths_to_cm(stats.root_density, cm);
    return stats;
}

} // namespace hair
