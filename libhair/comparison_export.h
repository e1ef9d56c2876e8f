#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "hair_compare.h"
#include "hair_transform.h"
#include "units.h"

namespace hair {

//! Where one compared set came from, for the "inputs" object of the JSON file.
struct ComparedSource
{
    std::string kind;    //!< "hair" (a hair file that was read) or "style" (a style generated)
    std::string path;    //!< as the caller was given it
    std::string sha256;  //!< of the file's bytes (64 lowercase hex digits), or empty
    std::string format;  //!< hair files: hair_file_format_name; styles: "style"
    std::optional<std::uint64_t> seed;      //!< styles: the seed the strands were generated with
    std::optional<double> preview;          //!< styles: the fraction of strands generated
    std::optional<LengthUnit> file_units;   //!< the unit the file was read in, when one was given
    SimilarityTransform transform{};        //!< applied to the set after reading, in head units
};

//! The inputs of a comparison: the two sets and the head (path and SHA-256, may be empty).
struct ComparisonSources
{
    ComparedSource a;
    ComparedSource b;
    std::string head_path;
    std::string head_sha256;
};

//! A comparison as JSON text (`"format":"hair-studio-compare","version":1`), laid out as
//! docs/compare.md says: inputs, options, units, both sets' sizes and lengths, the strand
//! distances with every strand's nearest strand and distance, the length distances and the root
//! coverage with every scalp triangle. NaN figures are null; doubles read back exactly.
std::string comparison_json(const HairComparison& comparison, const ComparisonSources& sources);

//! The same figures as one tidy CSV table, one value a row: `scope,figure,index,value` (scope
//! `a`, `b`, `a_to_b`, `b_to_a`, `symmetric`, `length`, `relative_length`, `coverage`,
//! `triangle`; index = strand or triangle, empty for a single value; value empty for NaN).
//! Figure names in docs/compare.md. The inputs are not in it.
std::string comparison_csv(const HairComparison& comparison);

//! Writes comparison_json or comparison_csv by the extension of `path` (.json or .csv, any case),
//! atomically (write_file_atomically).
//! \throw InvalidInputException for another extension; IOException when writing fails.
void write_comparison(const HairComparison& comparison, const ComparisonSources& sources,
                      const std::string& path);

} // namespace hair
