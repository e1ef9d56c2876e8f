#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hair/generation/hair_strands.h"
#include "hair/io/hair_transform.h"
#include "hair/base/units.h"

namespace hair {

//! Hair file formats that can be read (docs/hair-formats.md has each layout and the subset).
enum class HairFileFormat
{
    Hair,    //!< Cem Yuksel's HAIR (.hair)
    UscData, //!< USC-HairSalon (.data)
    TressFx, //!< AMD TressFX 3 or 4 (.tfx)
    Obj,     //!< OBJ polylines (.obj)
    Usda,    //!< USD ASCII BasisCurves (.usda; .usd when it is text)
};

//! "HAIR", "USC-HairSalon data", "TressFX", "OBJ" or "USDA".
const char* hair_file_format_name(HairFileFormat format);

//! Picks the format from a file name's extension, case-insensitive: .hair, .data, .tfx, .obj,
//! .usda or .usd.
//! \throw InvalidInputException for any other extension, naming the path and the known ones.
HairFileFormat hair_file_format_from_path(const std::string& path);

//! How to read, and where to put, imported hair.
struct HairImportOptions
{
    //! Strands of fewer than 2 points (HAIR strands of 0 segments, USC-HairSalon's 1-point
    //! placeholders for scalp positions without hair, USD curves of 1 vertex) are not polylines:
    //! false (the default) drops them and counts them in ImportedHair::dropped_strands, so the
    //! result can be written to every format; true keeps the 1-point ones (0-point strands are
    //! always dropped).
    bool keep_single_point_strands{false};
    //! Refuse (FormatException, before allocating) a file that announces or holds more points
    //! than this: 12 bytes each in memory. At most 2^32 - 1 (strand offsets are 32-bit).
    std::uint64_t max_points{500'000'000};
    //! The file's own length unit. Default: USD's `metersPerUnit` (its fallback 0.01, cm, when
    //! not authored); other formats have no unit, and their coordinates are taken as they are
    //! (in `target_units` when that is given).
    std::optional<LengthUnit> file_units{};
    //! Convert the coordinates to this unit (the head's); default: keep the file's unit.
    std::optional<LengthUnit> target_units{};
    //! Applied after the unit conversion, in the result's unit: aligns the hair with the head.
    SimilarityTransform transform{};
};

//! Hair read from a file, in HairStrands' layout (hair_strands.h): float32 points, strand
//! offsets, `lengths` = each polyline's arc length (recomputed, after any transform), and one
//! wisp range per group where the format has groups (OBJ `o`/`g`, USD BasisCurves prims; a group
//! without strands makes no range), else one range for the whole file. A range's `area`,
//! `area_cm2` and `key_length` are 0 (imported hair has no scalp area and no key strand); its
//! `colour` is the file's where the format has one (HAIR's default colour, a USD prim's constant
//! displayColor), else black. A range's `wisp_id` is N when every group is named `wisp_N`
//! (what hair_export writes) with distinct N, else the group's index in file order.
struct ImportedHair
{
    HairStrands strands;
    HairFileFormat format{HairFileFormat::Hair};
    //! One per wisp range: the OBJ group name ("" before the first `o`/`g`), the USD prim path
    //! (e.g. "/Hair/wisp_3"), or "" for formats without groups.
    std::vector<std::string> group_names;
    //! RGB per point (3 floats a point, same order as `strands.points`) where the file has
    //! per-point colours (HAIR's colour array); else empty.
    std::vector<float> point_colours;
    //! The unit of the returned coordinates: `target_units`, else `file_units`, else USD's
    //! metersPerUnit as a LengthUnit ("mm", "cm", "dm", "m" when it is one of those, else
    //! "unitless" with its scale); empty for a unitless format read without units.
    std::optional<LengthUnit> units;
    std::string up_axis;           //!< USD `upAxis` ("Y", "Z") where authored; else empty
    std::string info;              //!< HAIR's info field (up to its first NUL); else empty
    std::uint64_t file_strands{0}; //!< strands stored in the file, dropped ones included
    std::uint64_t dropped_strands{0};
    //! What was read but not used, in plain words (faces ignored, cubic curves read as their
    //! control points, time samples, thickness arrays, ...), for a caller to show.
    std::vector<std::string> notes;
};

//! Reads a HAIR file (http://www.cemyuksel.com/research/hairmodels/): 128-byte little-endian
//! header ("HAIR", strand count, point count, array flags, default segments, thickness,
//! transparency, colour, 88-byte info), then the arrays the flags announce. Without a segments
//! array every strand has the default segment count. Points are required; a colour array is
//! kept in `point_colours`; thickness and transparency are skipped (noted). The file size must
//! equal the header's announcement exactly.
//! \throw IOException when the file cannot be opened or read; FormatException (naming the file,
//! the byte offset or strand, and the problem) for a short or empty file, a wrong signature,
//! unknown flags, no points array, counts that do not match the file size or each other, more
//! than options.max_points points, or a non-finite coordinate; InvalidInputException for bad
//! options. Every count is checked against the file size before anything is allocated.
ImportedHair read_hair_file(const std::string& path, const HairImportOptions& options = {});

//! Reads a USC-HairSalon `.data` file: little-endian int32 strand count, then per strand an
//! int32 point count and that many float32 xyz. 1-point strands are the dataset's empty scalp
//! positions: dropped unless options.keep_single_point_strands.
//! \throw IOException, FormatException (as read_hair_file: negative or oversized counts, a
//! strand running past the end of the file, trailing bytes, non-finite coordinates),
//! InvalidInputException.
ImportedHair read_usc_data(const std::string& path, const HairImportOptions& options = {});

//! Reads an AMD TressFX `.tfx` file, version 3.x or 4.x by its first field (float version).
//! TressFX 4: TressFXTFXFileHeader (float version, uint32 numHairStrands, numVerticesPerStrand,
//! offsetVertexPosition, offsetStrandUV, offsetVertexUV, offsetStrandThickness,
//! offsetVertexColor, 32 reserved uint32; 160 bytes, little-endian), then numHairStrands *
//! numVerticesPerStrand float4 positions at offsetVertexPosition; the fourth component
//! (TressFX's inverse mass) and the optional UV, thickness and colour arrays are ignored.
//! TressFX 3: TressFXFileObject (float version, uint32 numGuideHairStrands,
//! numVerticesPerStrand, numFollowHairsPerGuideHair, bothEndsImmovable, 31 reserved, then at
//! byte 144 the uint32 offsets verticesOffset, perStrandThicknessOffset, perStrandTexCoordOffset,
//! perVertexColorOffset, guideHairStrandOffset, perVertexTexCoordOffset, 32 reserved; 296
//! bytes), then numGuideHairStrands * numVerticesPerStrand float3 positions at verticesOffset;
//! the other arrays are ignored. Both versions store guide strands only (TressFX makes the
//! follow strands at load time): the stored strands are read, no follow strand is made (a note
//! gives TressFX 3's numFollowHairsPerGuideHair when it is not 0).
//! \throw IOException, FormatException (short header, a version other than 3.x and 4.x, fewer
//! than 2 vertices per strand, a position array outside the file or overlapping the header,
//! more than max_points points, non-finite coordinates), InvalidInputException.
ImportedHair read_tressfx(const std::string& path, const HairImportOptions& options = {});

//! Reads OBJ polylines: `v x y z [w]` (extra colour columns ignored), `l i j ...` with 1-based
//! or negative (relative) indices to vertices already defined, `v/vt` references, `o` and `g`
//! groups (the first name of a `g`), `\` continuation lines and `#` comments. Faces, points,
//! texture coordinates, normals, materials and free-form curves are ignored (a note counts the
//! faces). A strand's points are copies of the vertices it references.
//! \throw IOException, FormatException naming the line (a `v` without 3 finite numbers, an `l`
//! with fewer than 2 indices, a bad or out-of-range index, no `l` at all: a mesh has no hair,
//! more than max_points points), InvalidInputException.
ImportedHair read_obj_polylines(const std::string& path, const HairImportOptions& options = {});

//! Reads USD ASCII: stage metadata (`upAxis`, `metersPerUnit`) and every `def BasisCurves` prim
//! (nested in `def` prims of any type) with its `points` (the default value, else the earliest
//! time sample) and the default values of `curveVertexCounts`, `type`, `basis`, `wrap` and a
//! constant `primvars:displayColor`. Everything else (other prims, attributes, relationships, metadata,
//! variant sets, `over`/`class` prims, composition arcs, xformOps) is parsed and skipped; a
//! hand-written tokenizer for the text format's grammar, not a USD implementation (no
//! composition, no transforms; cubic curves are read as their control points, noted).
//! \throw IOException, FormatException naming the line (not `#usda`, binary crate `.usd`,
//! unbalanced or unterminated syntax, a BasisCurves prim whose curveVertexCounts do not sum to
//! its point count or hold a negative count, non-finite points, no BasisCurves prim, more than
//! max_points points, prims nested deeper than 256 levels or a prim path over 65,536
//! characters), InvalidInputException.
ImportedHair read_usda_curves(const std::string& path, const HairImportOptions& options = {});

//! Reads `path` in the format its extension names (hair_file_format_from_path), then converts
//! units and applies options.transform.
//! \throw what hair_file_format_from_path and the reader throw.
ImportedHair read_hair(const std::string& path, const HairImportOptions& options = {});

} // namespace hair
