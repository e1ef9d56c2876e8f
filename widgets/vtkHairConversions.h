#pragma once
// The one adapter between libhair's types (GLM, hair::TriangleMesh, hair::HairStrands) and VTK's.

#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>
#include <vtkSmartPointer.h>

#include "libhair/hair_strands.h"
#include "libhair/head.h"

class vtkPolyData;

namespace hairvtk
{

inline glm::dvec3 ToGlm(const double p[3]) { return {p[0], p[1], p[2]}; }
inline void ToVtk(const glm::dvec3& v, double out[3])
{
  out[0] = v.x;
  out[1] = v.y;
  out[2] = v.z;
}

//! The head as triangles (cell i = hair::TriangleMesh triangle i), with point normals and a
//! per-cell unsigned char RGB array "Colors" set by SetHeadColours.
vtkSmartPointer<vtkPolyData> MakeHeadPolyData(const hair::Head& head);

//! Colours of the head: skin, scalp brown (figure 1 of the paper), each wisp's triangles tinted
//! with its colour, selected triangles darker. `tints` pairs triangle lists with linear RGB.
struct TriangleTint
{
  const std::vector<std::uint32_t>* triangles;
  std::array<float, 3> colour;
};
void SetHeadColours(vtkPolyData* headData, const hair::Head& head,
  const std::vector<TriangleTint>& tints, const std::vector<std::uint32_t>& selected);

//! Strands as polylines (one cell per strand) with a per-cell RGB "Colors" array from the wisp
//! colours. Reuses `target` when given (its arrays are resized in place).
vtkSmartPointer<vtkPolyData> MakeStrandsPolyData(
  const hair::HairStrands& strands, vtkPolyData* target = nullptr);

//! A polyline through `points` (the sampled key strand) and, separately, its control points as
//! vertices.
vtkSmartPointer<vtkPolyData> MakePolyline(const std::vector<glm::dvec3>& points);
vtkSmartPointer<vtkPolyData> MakeVertices(const std::vector<glm::dvec3>& points);

} // namespace hairvtk
