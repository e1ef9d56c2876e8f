#pragma once

#include <string>

#include "hair/analysis/hair_statistics.h"
#include "hair/analysis/reference_statistics.h"

namespace hair {

struct Provenance; // provenance.h

//! The statistics of a style as JSON text (`"format":"hair-studio-stats","version":1`), every
//! figure of StyleStatistics nested as docs/statistics.md lays out; NaN figures are null. Doubles
//! are written so that they read back exactly. A provenance record (null = none) goes in a
//! "provenance" object after "version".
std::string statistics_json(const StyleStatistics& stats, const Provenance* provenance = nullptr);

//! The same figures as one tidy CSV table, one value a row: `scope,wisp_id,figure,index,value`
//! (scope `style` or `wisp`; wisp_id empty for the style; index = bin, control point index or
//! triangle, empty for a single value; value empty for NaN). Figure names in docs/statistics.md.
std::string statistics_csv(const StyleStatistics& stats);

//! One wisp's figures in the same table: the header, then exactly the rows statistics_csv writes
//! for that wisp (scope `wisp`), in the same order, so a wisp's file is a slice of its style's.
std::string wisp_statistics_csv(const WispStatistics& stats);

//! Writes statistics_json or statistics_csv by the extension of `path` (.json or .csv, any case).
//! A file whose writing fails is removed. A record goes in the JSON, or beside the CSV in its
//! sidecar `<file>.provenance.json` (written atomically after the CSV), so that the CSV stays one
//! numeric table.
//! \throw InvalidInputException for another extension; IOException when writing fails.
void write_statistics(const StyleStatistics& stats, const std::string& path,
                      const Provenance* provenance = nullptr);

//! Writes wisp_statistics_csv to `path`. A file whose writing fails is removed.
//! \throw InvalidInputException for an extension other than .csv (any case); IOException when
//! writing fails.
void write_wisp_statistics_csv(const WispStatistics& stats, const std::string& path);

//! The figures of reference hair (reference_statistics.h) in the same table layout, scope
//! `reference` and an empty wisp_id: `strand_count`, `point_count`, `cm_per_unit`, `length_*`
//! (count, mean, sd, min, max), per bin `length_bin_lower` / `_upper` / `_count`, `length_below`,
//! `length_above`, `scalp_area_cm2`, `roots`, `off_scalp_roots`, `max_root_distance`, per scalp
//! triangle `triangle_roots` / `triangle_area_cm2` / `triangle_density` (docs/statistics.md).
std::string reference_statistics_csv(const ReferenceStatistics& stats);

//! Writes reference_statistics_csv to `path` atomically (the old file or the new one).
//! \throw InvalidInputException for an extension other than .csv (any case); IOException when
//! writing fails.
void write_reference_statistics_csv(const ReferenceStatistics& stats, const std::string& path);

} // namespace hair
