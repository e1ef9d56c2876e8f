#pragma once
// Internal to libhair's .cpp files: the bundles users see (wisp_statistics, style_statistics,
// reference_statistics, compare_hair) measure in head units and report every length in cm. These
// multiply the length fields of a figure by the head's cm_per_unit, once, where a bundle is made;
// counts, ratios, p-values, areas in cm^2 and densities per cm^2 stay as they are. On a "cm" head
// the factor is 1, so the values are the measured ones bit for bit.

#include <vector>

#include "hair/analysis/hair_statistics.h"

namespace hair::detail {

inline void lengths_to_cm(SampleStatistics& s, double cm_per_unit)
{
    s.mean *= cm_per_unit;
    s.sd *= cm_per_unit;
    s.min *= cm_per_unit;
    s.max *= cm_per_unit;
}

inline void lengths_to_cm(std::vector<SampleStatistics>& v, double cm_per_unit)
{
    for (SampleStatistics& s : v)
        lengths_to_cm(s, cm_per_unit);
}

//! A histogram of lengths: its range (the counts and expected counts stay).
inline void lengths_to_cm(Histogram& h, double cm_per_unit)
{
    h.lower *= cm_per_unit;
    h.upper *= cm_per_unit;
}

inline void lengths_to_cm(OffsetProfile& p, double cm_per_unit)
{
    lengths_to_cm(p.key_distance, cm_per_unit);
    lengths_to_cm(p.offset, cm_per_unit);
}

inline void lengths_to_cm(LinearFit& f, double cm_per_unit)
{
    f.slope *= cm_per_unit;
    f.intercept *= cm_per_unit;
}

inline void lengths_to_cm(RootDensityMap& m, double cm_per_unit)
{
    for (double& d : m.root_distance)
        d *= cm_per_unit;
    m.max_root_distance *= cm_per_unit;
}

inline void lengths_to_cm(std::vector<double>& v, double cm_per_unit)
{
    for (double& d : v)
        d *= cm_per_unit;
}

} // namespace hair::detail
