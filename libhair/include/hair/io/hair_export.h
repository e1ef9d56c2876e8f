#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hair/generation/hair_strands.h"
#include "hair/base/units.h"
#include "hair/io/hair_export_options.h"

namespace hair {

struct Provenance; // provenance.h

//! Output formats for generated strands. Every writer (and summarize) expects the layout of
//! hair_strands.h, with wisp ranges covering all strands in order, and finite points; it throws
//! InvalidInputException naming the entry at fault otherwise, before creating the file. A file
//! whose writing fails is removed rather than left truncated.
//!
//! Writers that take a `provenance` record (provenance.h; null = none) keep it where the format
//! has room: an OBJ comment line, USDA customLayerData, a "provenance" object in JSON; and else in
//! a sidecar `<file>.provenance.json` (provenance_embedding.h) written (atomically) after the file: HAIR (its info field
//! then holds hair_info_provenance_reference) and CSV. docs/experiments.md has the layouts.
enum class HairFormat
{
    Hair,
    Obj,
    Usda
};

//! Picks the format from a file name's extension (.hair, .obj, .usda).
//! \throw InvalidInputException for any other extension.
HairFormat hair_format_from_path(const std::string& path);

//! Cem Yuksel's HAIR format: 128-byte little-endian header ("HAIR", strand count, point count,
//! array flags, default segments, thickness, transparency, colour, 88-byte info), then the
//! segments (uint16 per strand), points (float32 xyz) and colour (float32 rgb per point, the
//! wisp's colour) arrays. Strands are in wisp order. Header defaults: the most common segment
//! count (ties: the smallest), thickness 0.005 head units (50 um on a centimetre head; HAIR has no
//! unit), transparency 0, the first wisp's colour. A 1-point strand is written as 0 segments.
//! \throw IOException when writing fails; InvalidInputException for a strand over 65,535 segments
//! or with no point.
void write_hair_file(const HairStrands& strands, const std::string& path,
                     const std::string& info = "Hair Studio");

//! OBJ polylines: an `o wisp_<id>` group per wisp, one `v` line per point, and each strand's
//! line elements as `lines` says: one two-vertex `l` per segment (ObjLines::Segments, the default:
//! what Blender 3.4 and MeshLab read whole) or one `l` with all its vertices (ObjLines::Polylines).
//! Vertex indices are global and 1-based; floats are shortest round-trip text (exact float32).
//! With a record, the header comments end with `# hair-studio-provenance {...}` (its JSON on one
//! line, provenance_json_line).
//! \throw IOException when writing fails; InvalidInputException for a strand under 2 points.
void write_obj_polylines(const HairStrands& strands, const std::string& path,
                         const Provenance* provenance = nullptr,
                         ObjLines lines = ObjLines::Segments);

//! USD ASCII BasisCurves (type linear) under `/Hair`: with UsdWispGroups::Prims one prim per wisp,
//! `/Hair/wisp_<id>`, with a constant `primvars:displayColor`; with UsdWispGroups::Primvar one
//! prim `/Hair/strands` holding every strand, with uniform (one value a curve)
//! `primvars:groom_group_id` (the wisp id) and `primvars:displayColor` (the wisp colour). Every prim
//! has `curveVertexCounts`, `points`, constant `widths` (USD's widths are diameters: 50 um, a human
//! hair's diameter, converted to head units) and an extent that includes half the width. Stage
//! metadata `upAxis = "Y"`, `metersPerUnit` from `units`, `defaultPrim = "Hair"`. A wisp without
//! strands has no prim and no curve (USD needs at least one curve for a meaningful extent).
//! With a record, the layer metadata has `customLayerData = { string hairStudioProvenance =
//! "..." }`, the record's JSON line as a USD string (`\` and `"` escaped with a backslash).
//! \throw IOException when writing fails; InvalidInputException for a strand under 2 points,
//! repeated wisp ids or an invalid `units`.
void write_usda_curves(const HairStrands& strands, const LengthUnit& units, const std::string& path,
                       const Provenance* provenance = nullptr,
                       UsdWispGroups groups = UsdWispGroups::Prims);

//! Writes `strands` in the format its extension names (case-insensitive), laid out as `options`
//! says for that format, with the record where the format keeps it (HAIR: the sidecar and the
//! reference in the info field). A record should say the same layout (record_export_options).
//! \throw InvalidInputException for another extension, and what the writer throws.
void write_hair(const HairStrands& strands, const LengthUnit& units, const std::string& path,
                const Provenance* provenance = nullptr, const HairExportOptions& options = {});

//! Per-wisp statistics of a generation.
struct WispSummary
{
    std::uint32_t wisp_id{0};
    std::uint32_t first_strand{0};
    std::uint32_t strand_count{0};
    double area_cm2{0.0};
    double achieved_density{0.0}; //!< strand_count / area_cm2
    double key_length{0.0};       //!< head units, as the lengths below
    double length_mean{0.0}, length_sd{0.0}, length_min{0.0}, length_max{0.0};
};
//! Length statistics are over HairStrands::lengths, with the population standard deviation;
//! all zero for a wisp without strands. achieved_density is 0 where area_cm2 is 0.
//! \throw InvalidInputException when lengths does not hold one entry per strand.
std::vector<WispSummary> summarize(const HairStrands& strands);

//! JSON (`{"strands":N,"points":N,"units":...,"wisps":[...]}`) or CSV (one row per wisp), by
//! extension, every length in cm (summarize's head units times units.cm_per_unit). The JSON also
//! has `"format":"hair-studio-summary","version":2`; each wisp object and the CSV columns are id,
//! first_strand, strand_count, area_cm2, achieved_density, key_length_cm, length_mean_cm,
//! length_sd_cm, length_min_cm, length_max_cm (version 1 had the lengths in head units, named
//! without "_cm"). A record goes in the JSON as a "provenance" object after "version", and beside
//! a CSV as its sidecar.
//! \throw InvalidInputException for an extension other than .json / .csv or an invalid `units`;
//! IOException.
void write_summary(const HairStrands& strands, const LengthUnit& units, const std::string& path,
                   const Provenance* provenance = nullptr);

} // namespace hair
