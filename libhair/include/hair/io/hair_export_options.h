#pragma once
// How the text writers of hair_export.h lay out what other programs read: OBJ's line elements and
// USD's grouping of strands by wisp. Apart from hair_export.h so that provenance records, which
// keep these choices, need not include the writers. docs/hair-formats.md has the layouts.

#include <string>
#include <string_view>

namespace hair {

//! How write_obj_polylines writes a strand's line elements.
enum class ObjLines
{
    //! One two-vertex `l` element per segment (`l 1 2`, `l 2 3`, `l 3 4`): the default, because it is
    //! what every OBJ reader with line elements reads whole. Blender 3.4's importer and MeshLab's
    //! (vcglib) keep only the first segment of a longer `l` element. read_obj_polylines joins the
    //! segments back into strands (an `l` that starts where the one before ended continues it).
    Segments,
    //! One `l` element per strand with all its vertices (`l 1 2 3 4`), as the OBJ specification
    //! defines a polyline: about 18% smaller, read whole by readers that follow the
    //! specification (ours too) but not by Blender 3.4; the only layout before these options.
    Polylines,
};

//! How write_usda_curves groups the strands of each wisp.
enum class UsdWispGroups
{
    //! One BasisCurves prim per wisp, `/Hair/wisp_<id>`: the default, the layout before these
    //! options existed.
    Prims,
    //! One BasisCurves prim `/Hair/strands` holding every strand, with the wisp id of each curve in
    //! `int[] primvars:groom_group_id` (interpolation "uniform": one value a curve), the name of
    //! the per-curve group id in Unreal Engine's groom schema, and each curve's wisp colour in a
    //! uniform `primvars:displayColor`: one groom with a group id per curve, as game engines and
    //! groom tools ask for, instead of a prim per wisp.
    Primvar,
};

//! The layouts of the text formats; the HAIR writer has no choice to make.
struct HairExportOptions
{
    ObjLines obj_lines{ObjLines::Segments};
    UsdWispGroups usd_wisp_groups{UsdWispGroups::Prims};

    bool operator==(const HairExportOptions&) const = default;
};

//! "segments", "polylines".
const char* to_string(ObjLines lines);
//! "prims", "primvar".
const char* to_string(UsdWispGroups groups);

//! The choice `text` names (to_string's words). `what` names the option in the message.
//! \throw InvalidInputException listing the choices for any other text.
ObjLines parse_obj_lines(std::string_view text, const std::string& what);
//! \copydoc parse_obj_lines
UsdWispGroups parse_usd_wisp_groups(std::string_view text, const std::string& what);

} // namespace hair
