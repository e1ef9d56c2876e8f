#pragma once
// The one adapter between libhair's types (GLM, hair::TriangleMesh, hair::HairStrands) and VTK's.

#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>
#include <vtkSmartPointer.h>

#include "hair/analysis/hair_statistics.h"
#include "hair/generation/hair_strands.h"
#include "hair/head/head.h"

class vtkColorTransferFunction;
class vtkPolyData;
class vtkScalarsToColors;

namespace hairvtk {

inline glm::dvec3 ToGlm(const double p[3])
{
    return {p[0], p[1], p[2]};
}
inline void ToVtk(const glm::dvec3& v, double out[3])
{
    out[0] = v.x;
    out[1] = v.y;
    out[2] = v.z;
}

//! Name of the per-cell unsigned char RGB array on head and strand polydata (the cell scalars).
inline constexpr const char* ColoursArrayName = "Colors";

//! Head colours, RGB in [0, 1]. Skin for non-scalp triangles, brown for the scalp (figure 1).
inline constexpr std::array<float, 3> SkinColour{0.93f, 0.76f, 0.64f};
inline constexpr std::array<float, 3> ScalpColour{0.45f, 0.30f, 0.18f};
//! A wisp's tint replaces this fraction of the base colour of its triangles.
inline constexpr float TintWeight = 0.6f;
//! Selected triangles are drawn in this colour, whatever they would be otherwise: an orange (as
//! selections are in Blender) far from the scalp's brown, the skin, every colour of the density
//! map (viridis) and the reference hair's cyan, in hue and in lightness (CIE76 Delta E > 60 from
//! each; WCAG contrast ratio 3.2 against the scalp).
inline constexpr std::array<float, 3> SelectionColour{1.0f, 0.55f, 0.0f};
//! Strands outside every wisp range.
inline constexpr std::array<float, 3> DefaultStrandColour{0.25f, 0.18f, 0.12f};

//! [0, 1] RGB to the bytes stored in "Colors" (rounded, clamped).
std::array<unsigned char, 3> ToBytes(const std::array<float, 3>& rgb);

//! The head as triangles (cell i = hair::TriangleMesh triangle i, point j = vertex j), with
//! point normals (the head's vertex normals) and a per-cell unsigned char RGB array "Colors" set
//! as the cell scalars, initialised by SetHeadColours with no tints and no selection.
vtkSmartPointer<vtkPolyData> MakeHeadPolyData(const hair::Head& head);

//! Colours of the head: skin, scalp brown (figure 1 of the paper), each wisp's triangles tinted
//! with its colour (TintWeight of the tint over the base colour; a later tint wins over an
//! earlier one), selected triangles in SelectionColour. `tints` pairs triangle lists with
//! RGB in [0, 1]. Indices out of range are ignored. Rewrites "Colors" in place (creating it when
//! missing or of the wrong size) and marks it modified.
struct TriangleTint
{
    const std::vector<std::uint32_t>* triangles;
    std::array<float, 3> colour;
};
void SetHeadColours(vtkPolyData* headData, const hair::Head& head,
                    const std::vector<TriangleTint>& tints,
                    const std::vector<std::uint32_t>& selected);

//! The colour map of root densities (strands per cm^2) over [0, maxDensity]: viridis, dark purple
//! at 0 (scalp without roots) to yellow at maxDensity; values above it clamp to yellow. A
//! maxDensity that is not positive and finite is taken as 1.
vtkSmartPointer<vtkColorTransferFunction> MakeDensityColourMap(double maxDensity);

//! Colours the head by a root density map (hair::style_root_density_map or
//! hair::wisp_root_density_map): every triangle the map lists gets `colours`'s colour of its
//! density (MapValue, RGB), every other triangle stays skin; selected triangles are in
//! SelectionColour. Indices out of range are ignored. Rewrites "Colors" in place as
//! SetHeadColours does. Nothing happens without `colours`.
void SetHeadDensityColours(vtkPolyData* headData, const hair::Head& head,
                           const hair::RootDensityMap& map, vtkScalarsToColors* colours,
                           const std::vector<std::uint32_t>& selected);

//! Strands as polylines (cell s = strand s, float points copied from `strands.points`) with a
//! per-cell RGB "Colors" array from the wisp colours (DefaultStrandColour outside every wisp).
//! Reuses `target` when given: the same object is returned, its points, 32-bit cell arrays and
//! colours are resized in place (no reallocation once they are large enough). This is on the
//! interactive drag path: a plain copy of the buffers, no per-point VTK calls.
vtkSmartPointer<vtkPolyData> MakeStrandsPolyData(const hair::HairStrands& strands,
                                                 vtkPolyData* target = nullptr);

//! Names of the per-point float arrays AddStrandShadingAttributes writes on strand polydata.
inline constexpr const char* StrandTangentsArrayName = "HairTangents";
inline constexpr const char* StrandRootToTipArrayName = "HairRootToTip";
inline constexpr const char* StrandToneArrayName = "HairStrandTone";

//! The per-point data lit hair needs (vtkHairStrandShading), on polydata that MakeStrandsPolyData
//! made of the same `strands` (point p of the polydata is point p of `strands`):
//! "HairTangents", 3 floats, the unit tangent of the strand at the point, pointing towards the tip
//! (the chord between its neighbours; at the root and the tip the first and last segment; (0, 0,
//! 0) on a strand without length; set as the point normals, the attribute through which VTK's lit
//! drawing of lines takes a per-point direction to its shaders); "HairRootToTip", 1 float, the arc
//! length from the root over the strand's length: 0 at the root, 1 at the tip (0 on a strand without length), and
//! "HairStrandTone", 1 float, one value in [0, 1) per strand (every point of it), a hash of its
//! root's coordinates: lit hair varies each strand's shade by it, as real strands differ. Reuses
//! the arrays in place as MakeStrandsPolyData does (no reallocation once they are large enough)
//! and marks them modified. \throw std::invalid_argument when `data` has another number of points
//! than `strands`.
void AddStrandShadingAttributes(const hair::HairStrands& strands, vtkPolyData* data);
//! Removes the arrays AddStrandShadingAttributes writes (flat drawing needs none).
void RemoveStrandShadingAttributes(vtkPolyData* data);

//! A polyline through `points` (the sampled key strand; no cell when fewer than two points)
//! and, separately, its control points as one vertex cell per point (draw them as squares with
//! a point size).
vtkSmartPointer<vtkPolyData> MakePolyline(const std::vector<glm::dvec3>& points);
vtkSmartPointer<vtkPolyData> MakeVertices(const std::vector<glm::dvec3>& points);

} // namespace hairvtk
