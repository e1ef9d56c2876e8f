#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hair_strands.h"
#include "units.h"

namespace hair {

//! Output formats for generated strands.
enum class HairFormat { Hair, Obj, Usda };

//! Picks the format from a file name's extension (.hair, .obj, .usda).
//! \throw InvalidInputException for any other extension.
HairFormat hair_format_from_path(const std::string& path);

//! Cem Yuksel's HAIR format: 128-byte little-endian header ("HAIR", strand count, point count,
//! array flags, default segments, thickness, transparency, colour, 88-byte info), then the
//! segments (uint16 per strand), points (float32 xyz) and colour (float32 rgb per point, the
//! wisp's colour) arrays. Strands are in wisp order.
//! \throw IOException when writing fails; InvalidInputException for a strand over 65,535 segments.
void write_hair_file(const HairStrands& strands, const std::string& path,
                     const std::string& info = "Hair Studio");

//! OBJ polylines: one `v` line per point, one `l` line per strand, an `o wisp_<id>` group per wisp.
void write_obj_polylines(const HairStrands& strands, const std::string& path);

//! USD ASCII: one `BasisCurves` prim (type linear) per wisp under `/Hair`, with
//! `curveVertexCounts`, `points`, `widths` and `primvars:displayColor`; stage metadata
//! `upAxis = "Y"`, `metersPerUnit` from `units`, `defaultPrim = "Hair"`.
void write_usda_curves(const HairStrands& strands, const LengthUnit& units, const std::string& path);

//! Writes `strands` in the format its extension names.
void write_hair(const HairStrands& strands, const LengthUnit& units, const std::string& path);

//! Per-wisp statistics of a generation.
struct WispSummary
{
    std::uint32_t wisp_id{0};
    std::uint32_t first_strand{0};
    std::uint32_t strand_count{0};
    double area_cm2{0.0};
    double achieved_density{0.0};  //!< strand_count / area_cm2
    double key_length{0.0};
    double length_mean{0.0}, length_sd{0.0}, length_min{0.0}, length_max{0.0};
};
std::vector<WispSummary> summarize(const HairStrands& strands);

//! JSON (`{"strands":N,"points":N,"wisps":[...]}`) or CSV (one row per wisp), by extension.
void write_summary(const HairStrands& strands, const std::string& path);

} // namespace hair
