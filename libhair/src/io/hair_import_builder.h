#pragma once
// Internal to the hair readers (hair_import.cpp, usda_import.cpp): strands as a file gives them,
// before short strands are dropped, groups become wisp ranges and units are applied.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hair/io/hair_import.h"

namespace hair::detail {

struct ImportGroup
{
    std::string name;
    std::size_t first_strand{0};
    std::array<float, 3> colour{0.0f, 0.0f, 0.0f};
    //! The wisp id the file gives the group itself (USD's primvars:groom_group_id); without
    //! one, finish_import reads it from a `wisp_N` name.
    std::optional<std::uint32_t> wisp_id;
};

//! Strands in file order: points (xyz), strand offsets (first is 0), per-point colours (empty
//! or 3 floats a point), and groups, each owning the strands from its first_strand to the next
//! group's. A reader checks every count it allocates from and the finiteness of every point.
struct StrandBuilder
{
    std::vector<float> points;
    std::vector<std::uint32_t> offsets{0};
    std::vector<float> colours;
    std::vector<ImportGroup> groups;
    std::vector<std::string> notes;
    std::optional<LengthUnit> file_units; //!< the unit the file itself declares (USD)
    std::string up_axis;
    std::string info;

    std::size_t strand_count() const { return offsets.size() - 1; }
    std::size_t point_count() const { return points.size() / 3; }
    void end_strand() { offsets.push_back(static_cast<std::uint32_t>(point_count())); }
};

//! Checks the options every reader shares.
//! \throw InvalidInputException for max_points over 2^32 - 1 or invalid units.
void check_import_options(const HairImportOptions& options);

//! Drops short strands (options.keep_single_point_strands), turns groups with strands into wisp
//! ranges (ids from the groups' wisp_id or `wisp_N` names), computes lengths, converts units and applies the transform.
//! \throw FormatException naming `path` when no strand is left; InvalidInputException from
//! transform_strands.
ImportedHair finish_import(StrandBuilder&& built, HairFileFormat format, const std::string& path,
                           const HairImportOptions& options);

//! The whole text file as bytes, for the text formats (`what`: "OBJ hair", "USDA hair"); its size
//! is checked against the memory budget before it is read (hair_text_memory_per_byte).
//! \throw IOException when it is missing, not a regular file, over the budget, holds a NUL byte or
//! cannot be read; FormatException when it is empty.
std::string read_whole_file(const std::string& path, const std::string& what);

//! An upper bound of what importing a text hair file takes per byte of it: the densest text is
//! "v 0 0 0" lines of 8 bytes a point, each point held as 3 floats while parsing, in the builder
//! and in the imported strands (36 bytes), plus the text itself.
constexpr std::uint64_t hair_text_memory_per_byte = 6;

} // namespace hair::detail
