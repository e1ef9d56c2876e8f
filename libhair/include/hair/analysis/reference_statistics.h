#pragma once

// The figures of hair without a style to measure it against (imported reference hair), as the
// Statistics dock's reference scope shows them and reference_statistics_csv (statistics_export.h)
// writes them: hair_statistics.h's figures of any hair, bundled. docs/statistics.md, "Reference
// hair", lists them.

#include <cstdint>

#include "hair/analysis/hair_statistics.h"
#include "hair/base/units.h"
#include "hair/generation/hair_strands.h"
#include "hair/head/head.h"

namespace hair {

//! The size of a hair set, its length distribution and where its roots fall on a head's scalp.
struct ReferenceStatistics
{
    std::uint64_t strand_count{0};
    std::uint64_t point_count{0};
    LengthUnit units; //!< the head's, which the figures were measured in
    //! length_statistics over every strand, in cm (head units times units.cm_per_unit)
    SampleStatistics length;
    //! length_histogram over [length.min, length.max] (when every strand has one length, a range
    //! of 1 % of it, at least 1 head unit, centred on it), StatisticsOptions::bins bins; its
    //! range in cm
    Histogram length_histogram;
    //! root_density_map over the head's scalp: each root on its nearest scalp triangle, off the
    //! scalp beyond StatisticsOptions::off_scalp_tolerance_cm; root distances in cm
    RootDensityMap root_density;
};

//! The figures of `strands`, in `head`'s units and frame (converted and aligned already), on
//! `head`, every length reported in cm. The same for any thread count; touches nothing but its arguments.
//! \throw InvalidInputException for options out of range (validate_statistics_options), and as
//! length_histogram and root_density_map (e.g. strands without points, lengths not finite).
ReferenceStatistics reference_statistics(const HairStrands& strands, const Head& head,
                                         const StatisticsOptions& options = {});

} // namespace hair
