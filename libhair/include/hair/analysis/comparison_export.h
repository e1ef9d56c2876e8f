#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "hair/analysis/compared_source.h"
#include "hair/analysis/hair_compare.h"
#include "hair/experiments/provenance.h"

namespace hair {

//! A comparison as JSON text (`"format":"hair-studio-compare","version":2`), laid out as
//! docs/compare.md says: inputs, options, units, both sets' sizes and lengths, the strand
//! distances with every strand's nearest strand and distance, the point match (when computed:
//! its options under "options", its scores in "point_match"; both absent otherwise), the length
//! distances and the root coverage with every scalp triangle. NaN figures are null; doubles read back exactly. A
//! provenance record (null = none; a "compare" record, comparison_provenance) goes in a
//! "provenance" object after "version".
std::string comparison_json(const HairComparison& comparison, const ComparisonSources& sources,
                            const Provenance* provenance = nullptr);

//! The same figures as one tidy CSV table, one value a row: `scope,figure,index,value` (scope
//! `a`, `b`, `a_to_b`, `b_to_a`, `symmetric`, `point_match` (when computed), `length`,
//! `relative_length`, `coverage`, `triangle`; index = strand, threshold or triangle, empty for a
//! single value; value empty for NaN).
//! Figure names in docs/compare.md. The inputs are not in it.
std::string comparison_csv(const HairComparison& comparison);

//! Writes comparison_json or comparison_csv by the extension of `path` (.json or .csv, any case),
//! atomically (write_file_atomically). A record goes in the JSON, or beside the CSV in its sidecar
//! `<file>.provenance.json` (written atomically after the CSV), as write_statistics does.
//! \throw InvalidInputException for another extension or a record that is not a valid "compare"
//! record; IOException when writing fails.
void write_comparison(const HairComparison& comparison, const ComparisonSources& sources,
                      const std::string& path, const Provenance* provenance = nullptr);

//! The provenance record of `hairgen compare` writing `out_path` (output kind "compare", format
//! "json" or "csv" by its extension): `program`, the head (sources.head_path and head_sha256, as
//! the comparison named them, with `head_units`), the --scalp file, both sets (sources.a, b: their
//! paths as given, SHA-256, file units, transform, a style's seed and preview), the comparison
//! options (samples, off-scalp tolerance, threads) and the canonical command. `hairgen
//! reproduce` reads or generates both sets again from it and writes the same bytes.
//! \throw InvalidInputException when the record cannot describe the comparison: a set or the
//! head without a file SHA-256 (e.g. a style edited since it was loaded, a head built in
//! memory), naming it; or an extension other than .json / .csv.
Provenance comparison_provenance(const ProgramInfo& program, const ComparisonSources& sources,
                                 const LengthUnit& head_units,
                                 const std::optional<InputFile>& scalp,
                                 const CompareOptions& options, const std::string& out_path);

} // namespace hair
