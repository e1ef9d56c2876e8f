#pragma once
// The definition of a sweep, as `hairgen sweep` stores it in its output folder (sweep.json): the
// input files and their hashes, the ranges, the seeds, the statistics settings and the hair
// format. A folder made by one sweep is refused to another (sweep_definition_difference), so that
// runs of different sweeps never mix in one sweep.csv.

#include <optional>
#include <string>
#include <vector>

#include "hair/experiments/parameter_sweep.h"
#include "hair/experiments/provenance.h"

namespace hair {

struct SweepDefinition
{
    static constexpr const char* format_name = "hair-studio-sweep";
    //! Version 2: ranges of length parameters in cm (style format version 3). A version 1 folder
    //! is read as it is on a cm head, and refused on another head when it varies a length.
    //! Version 3: the rows' lengths in cm, their columns named with "_cm" (sweep_row_columns); a
    //! folder whose "columns" are not this build's is refused, its rows would not mix.
    static constexpr int format_version = 3;

    InputFile style;
    InputFile head;
    LengthUnit units;
    std::optional<InputFile> scalp;
    std::vector<ParameterRange> ranges;
    SeedRange seeds;
    StatisticsSettings statistics;
    std::string hair_format; //!< "hair", "obj" or "usda" when each run writes its hair; else empty

    bool operator==(const SweepDefinition&) const = default;
};

//! JSON (`"format":"hair-studio-sweep","version":1`), 2-space indented, ending in a newline: the
//! fields above (ranges and seeds in their canonical text, "1:3") plus, for people, "runs" (the run
//! count) and "columns" (sweep_row_columns).
//! \throw InvalidInputException for ranges that do not form a ParameterGrid.
std::string serialize_sweep_definition(const SweepDefinition& definition);

//! \throw DocumentException naming the JSON path of the first problem.
SweepDefinition parse_sweep_definition(const std::string& json_text,
                                       const std::string& source = "<memory>");

//! Why `stored` and `current` are different sweeps: the first field that differs, with both
//! values (`vary[1]: "100.max_offset=0.1:0.3:0.05" in the folder, "100.max_offset=0.1:0.4:0.05"
//! now`); nothing when they are the same sweep. Paths do not count, only the files' hashes: the
//! same files may be reached by other paths from other machines sharing the folder.
std::optional<std::string> sweep_definition_difference(const SweepDefinition& stored,
                                                       const SweepDefinition& current);

} // namespace hair
