#pragma once
// Where one compared set of a comparison came from: a hair file that was read, or a style that
// was generated on the head. The comparison's JSON output lists it ("inputs"), and its provenance
// record holds it (inputs.a, inputs.b), so that `hairgen reproduce` can read or generate the set
// again.

#include <cstdint>
#include <optional>
#include <string>

#include "hair/io/hair_transform.h"
#include "hair/base/units.h"

namespace hair {

//! One compared set's origin.
struct ComparedSource
{
    std::string kind;   //!< "hair" (a hair file that was read) or "style" (a style generated)
    std::string path;   //!< as the caller was given it
    std::string sha256; //!< of the file's bytes (64 lowercase hex digits), or empty
    std::string format; //!< hair files: hair_file_format_name; styles: "style"
    std::optional<std::uint64_t> seed;    //!< styles: the seed the strands were generated with
    std::optional<double> preview;        //!< styles: the fraction of strands generated
    std::optional<LengthUnit> file_units; //!< the unit the file was read in, when one was given
    SimilarityTransform transform{};      //!< applied to the set after reading, in head units

    bool operator==(const ComparedSource&) const = default;
};

//! The inputs of a comparison: the two sets and the head (path and SHA-256, may be empty).
struct ComparisonSources
{
    ComparedSource a;
    ComparedSource b;
    std::string head_path;
    std::string head_sha256;

    bool operator==(const ComparisonSources&) const = default;
};

} // namespace hair
