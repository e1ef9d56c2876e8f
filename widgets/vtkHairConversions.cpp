#include "vtkHairConversions.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkColorTransferFunction.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTypeInt32Array.h>
#include <vtkUnsignedCharArray.h>

namespace hairvtk {
namespace {

// One cell array of `count` cells of `size` points each, 0..count*size-1 in order.
vtkSmartPointer<vtkCellArray> MakeSequentialCells(vtkIdType count, vtkIdType size)
{
    auto offsets = vtkSmartPointer<vtkTypeInt32Array>::New();
    auto connectivity = vtkSmartPointer<vtkTypeInt32Array>::New();
    offsets->SetNumberOfValues(count + 1);
    connectivity->SetNumberOfValues(count * size);
    for (vtkIdType i = 0; i <= count; ++i)
    {
        offsets->SetValue(i, static_cast<vtkTypeInt32>(i * size));
    }
    for (vtkIdType i = 0; i < count * size; ++i)
    {
        connectivity->SetValue(i, static_cast<vtkTypeInt32>(i));
    }
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    cells->SetData(offsets, connectivity);
    return cells;
}

vtkSmartPointer<vtkPoints> MakeDoublePoints(const std::vector<glm::dvec3>& points)
{
    auto coords = vtkSmartPointer<vtkDoubleArray>::New();
    coords->SetNumberOfComponents(3);
    coords->SetNumberOfTuples(static_cast<vtkIdType>(points.size()));
    double* out = coords->GetPointer(0);
    for (const glm::dvec3& p : points)
    {
        *out++ = p.x;
        *out++ = p.y;
        *out++ = p.z;
    }
    auto vtkpoints = vtkSmartPointer<vtkPoints>::New();
    vtkpoints->SetData(coords);
    return vtkpoints;
}

vtkUnsignedCharArray* CellColours(vtkPolyData* data, vtkIdType cells)
{
    auto* colours =
        vtkUnsignedCharArray::SafeDownCast(data->GetCellData()->GetArray(ColoursArrayName));
    if (!colours || colours->GetNumberOfComponents() != 3)
    {
        auto created = vtkSmartPointer<vtkUnsignedCharArray>::New();
        created->SetName(ColoursArrayName);
        created->SetNumberOfComponents(3);
        data->GetCellData()->AddArray(created);
        colours = created;
    }
    if (colours->GetNumberOfTuples() != cells)
    {
        colours->SetNumberOfTuples(cells);
    }
    data->GetCellData()->SetActiveScalars(ColoursArrayName);
    return colours;
}

// Paints the selected triangles of `rgb` in SelectionColour (one colour per head triangle) and writes it as bytes.
void WriteHeadColours(vtkPolyData* headData, std::vector<std::array<float, 3>>& rgb,
                      const std::vector<std::uint32_t>& selected);

} // namespace

std::array<unsigned char, 3> ToBytes(const std::array<float, 3>& rgb)
{
    std::array<unsigned char, 3> out{};
    for (int c = 0; c < 3; ++c)
    {
        const float v = std::clamp(rgb[c], 0.0f, 1.0f);
        out[c] = static_cast<unsigned char>(std::lround(v * 255.0f));
    }
    return out;
}

vtkSmartPointer<vtkPolyData> MakeHeadPolyData(const hair::Head& head)
{
    const hair::TriangleMesh& mesh = head.mesh();
    auto data = vtkSmartPointer<vtkPolyData>::New();
    data->SetPoints(MakeDoublePoints(mesh.positions));

    const auto triangleCount = static_cast<vtkIdType>(mesh.triangle_count());
    auto offsets = vtkSmartPointer<vtkTypeInt32Array>::New();
    auto connectivity = vtkSmartPointer<vtkTypeInt32Array>::New();
    offsets->SetNumberOfValues(triangleCount + 1);
    connectivity->SetNumberOfValues(3 * triangleCount);
    vtkTypeInt32* off = offsets->GetPointer(0);
    vtkTypeInt32* conn = connectivity->GetPointer(0);
    for (vtkIdType t = 0; t <= triangleCount; ++t)
    {
        off[t] = static_cast<vtkTypeInt32>(3 * t);
    }
    for (const hair::Triangle& t : mesh.triangles)
    {
        *conn++ = static_cast<vtkTypeInt32>(t[0]);
        *conn++ = static_cast<vtkTypeInt32>(t[1]);
        *conn++ = static_cast<vtkTypeInt32>(t[2]);
    }
    auto polys = vtkSmartPointer<vtkCellArray>::New();
    polys->SetData(offsets, connectivity);
    data->SetPolys(polys);

    auto normals = vtkSmartPointer<vtkDoubleArray>::New();
    normals->SetName("Normals");
    normals->SetNumberOfComponents(3);
    normals->SetNumberOfTuples(static_cast<vtkIdType>(head.vertex_normals().size()));
    double* n = normals->GetPointer(0);
    for (const glm::dvec3& v : head.vertex_normals())
    {
        *n++ = v.x;
        *n++ = v.y;
        *n++ = v.z;
    }
    data->GetPointData()->SetNormals(normals);

    SetHeadColours(data, head, {}, {});
    return data;
}

void SetHeadColours(vtkPolyData* headData, const hair::Head& head,
                    const std::vector<TriangleTint>& tints,
                    const std::vector<std::uint32_t>& selected)
{
    if (!headData)
    {
        return;
    }
    const std::size_t count = head.mesh().triangle_count();
    // Work in floats, then write bytes once: blending and darkening compose without rounding.
    std::vector<std::array<float, 3>> rgb(count, SkinColour);
    for (std::uint32_t t : head.scalp_triangles())
    {
        if (t < count)
        {
            rgb[t] = ScalpColour;
        }
    }
    for (const TriangleTint& tint : tints)
    {
        if (!tint.triangles)
        {
            continue;
        }
        for (std::uint32_t t : *tint.triangles)
        {
            if (t >= count)
            {
                continue;
            }
            for (int c = 0; c < 3; ++c)
            {
                rgb[t][c] = (1.0f - TintWeight) * rgb[t][c] + TintWeight * tint.colour[c];
            }
        }
    }
    WriteHeadColours(headData, rgb, selected);
}

vtkSmartPointer<vtkColorTransferFunction> MakeDensityColourMap(double maxDensity)
{
    if (!(maxDensity > 0.0) || !std::isfinite(maxDensity))
    {
        maxDensity = 1.0;
    }
    // Viridis (matplotlib's, CC0) at nine evenly spaced stops, interpolated in RGB.
    static constexpr double stops[9][3] = {
        {0.267, 0.005, 0.329}, {0.283, 0.141, 0.458}, {0.230, 0.322, 0.546},
        {0.173, 0.449, 0.558}, {0.128, 0.567, 0.551}, {0.158, 0.684, 0.502},
        {0.369, 0.789, 0.383}, {0.678, 0.864, 0.190}, {0.993, 0.906, 0.144}};
    auto map = vtkSmartPointer<vtkColorTransferFunction>::New();
    map->SetColorSpaceToRGB();
    for (int i = 0; i < 9; ++i)
    {
        map->AddRGBPoint(maxDensity * i / 8.0, stops[i][0], stops[i][1], stops[i][2]);
    }
    map->ClampingOn();
    return map;
}

void SetHeadDensityColours(vtkPolyData* headData, const hair::Head& head,
                           const hair::RootDensityMap& map, vtkScalarsToColors* colours,
                           const std::vector<std::uint32_t>& selected)
{
    if (!headData || !colours)
    {
        return;
    }
    const std::size_t count = head.mesh().triangle_count();
    std::vector<std::array<float, 3>> rgb(count, SkinColour);
    for (const hair::TriangleRoots& t : map.triangles)
    {
        if (t.triangle < count)
        {
            const unsigned char* c = colours->MapValue(t.density);
            rgb[t.triangle] = {c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f};
        }
    }
    WriteHeadColours(headData, rgb, selected);
}

vtkSmartPointer<vtkPolyData> MakeStrandsPolyData(const hair::HairStrands& strands,
                                                 vtkPolyData* target)
{
    vtkSmartPointer<vtkPolyData> data = target;
    if (!data)
    {
        data = vtkSmartPointer<vtkPolyData>::New();
    }
    const auto pointCount = static_cast<vtkIdType>(strands.point_count());
    const auto strandCount = static_cast<vtkIdType>(strands.strand_count());

    // Points: float32 like libhair's buffer, one memcpy.
    vtkPoints* points = data->GetPoints();
    if (!points || points->GetDataType() != VTK_FLOAT)
    {
        auto created = vtkSmartPointer<vtkPoints>::New();
        created->SetDataType(VTK_FLOAT);
        data->SetPoints(created);
        points = created;
    }
    points->SetNumberOfPoints(pointCount);
    if (pointCount > 0)
    {
        auto* coords = vtkFloatArray::SafeDownCast(points->GetData());
        std::memcpy(coords->GetPointer(0), strands.points.data(),
                    static_cast<std::size_t>(pointCount) * 3 * sizeof(float));
    }
    points->Modified();

    // Lines: 32-bit offsets are libhair's strand offsets; connectivity is 0..n-1 (strands are
    // contiguous). Arrays are kept and resized, so a drag does not reallocate.
    vtkCellArray* lines = data->GetLines();
    if (!lines || lines->IsStorage64Bit())
    {
        auto created = vtkSmartPointer<vtkCellArray>::New();
        created->Use32BitStorage();
        data->SetLines(created);
        lines = created;
    }
    vtkTypeInt32Array* offsets = lines->GetOffsetsArray32();
    vtkTypeInt32Array* connectivity = lines->GetConnectivityArray32();
    offsets->SetNumberOfValues(strandCount + 1);
    connectivity->SetNumberOfValues(pointCount);
    vtkTypeInt32* off = offsets->GetPointer(0);
    if (strandCount > 0)
    {
        for (vtkIdType s = 0; s <= strandCount; ++s)
        {
            off[s] = static_cast<vtkTypeInt32>(strands.strand_offsets[static_cast<std::size_t>(s)]);
        }
    }
    else
    {
        off[0] = 0;
    }
    vtkTypeInt32* conn = connectivity->GetPointer(0);
    std::iota(conn, conn + pointCount, vtkTypeInt32{0});
    offsets->Modified();
    connectivity->Modified();
    lines->Modified();

    vtkUnsignedCharArray* colours = CellColours(data, strandCount);
    unsigned char* rgb = colours->GetPointer(0);
    const auto fallback = ToBytes(DefaultStrandColour);
    for (vtkIdType s = 0; s < strandCount; ++s)
    {
        std::memcpy(rgb + 3 * s, fallback.data(), 3);
    }
    for (const hair::HairStrands::WispRange& wisp : strands.wisps)
    {
        const auto bytes = ToBytes(wisp.colour);
        const vtkIdType first = std::min<vtkIdType>(wisp.first_strand, strandCount);
        const vtkIdType last = std::min<vtkIdType>(first + wisp.strand_count, strandCount);
        for (vtkIdType s = first; s < last; ++s)
        {
            std::memcpy(rgb + 3 * s, bytes.data(), 3);
        }
    }
    colours->Modified();
    data->Modified();
    return data;
}

namespace {

// The float point array `name` of `data` with `components` components and `count` tuples, kept
// (and its memory) when it is there.
vtkFloatArray* PointFloats(vtkPolyData* data, const char* name, int components, vtkIdType count)
{
    auto* array = vtkFloatArray::SafeDownCast(data->GetPointData()->GetArray(name));
    if (!array || array->GetNumberOfComponents() != components)
    {
        auto created = vtkSmartPointer<vtkFloatArray>::New();
        created->SetName(name);
        created->SetNumberOfComponents(components);
        data->GetPointData()->AddArray(created);
        array = created;
    }
    if (array->GetNumberOfTuples() != count)
    {
        array->SetNumberOfTuples(count);
    }
    return array;
}

} // namespace

void AddStrandShadingAttributes(const hair::HairStrands& strands, vtkPolyData* data)
{
    const auto pointCount = static_cast<vtkIdType>(strands.point_count());
    if (data->GetNumberOfPoints() != pointCount)
    {
        throw std::invalid_argument("AddStrandShadingAttributes: the polydata has " +
                                    std::to_string(data->GetNumberOfPoints()) +
                                    " points, the strands " + std::to_string(pointCount) +
                                    " (make it with MakeStrandsPolyData of the same strands)");
    }
    vtkFloatArray* tangentArray = PointFloats(data, StrandTangentsArrayName, 3, pointCount);
    vtkFloatArray* paramArray = PointFloats(data, StrandRootToTipArrayName, 1, pointCount);
    float* tangents = pointCount > 0 ? tangentArray->GetPointer(0) : nullptr;
    vtkFloatArray* toneArray = PointFloats(data, StrandToneArrayName, 1, pointCount);
    float* params = pointCount > 0 ? paramArray->GetPointer(0) : nullptr;
    float* tones = pointCount > 0 ? toneArray->GetPointer(0) : nullptr;
    const float* points = strands.points.data();
    for (std::size_t s = 0; s < strands.strand_count(); ++s)
    {
        const std::size_t first = strands.strand_offsets[s];
        const std::size_t n = strands.strand_size(s);
        if (n == 0)
        {
            continue;
        }
        const float* p = points + 3 * first;
        float* t = tangents + 3 * first;
        float* u = params + first;
        // The tone: a hash of the root's coordinates (the same strand, the same tone, whatever
        // else is drawn with it), in [0, 1).
        std::uint32_t bits[3];
        std::memcpy(bits, p, sizeof(bits));
        std::uint32_t h = bits[0] * 0x9E3779B1u ^ bits[1] * 0x85EBCA77u ^ bits[2] * 0xC2B2AE3Du;
        h ^= h >> 15;
        h *= 0x2C1B3C6Du;
        h ^= h >> 12;
        const float tone = static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
        std::fill(tones + first, tones + first + n, tone);
        // Arc length first (into u), then the chord tangents.
        float length = 0.0f;
        u[0] = 0.0f;
        for (std::size_t i = 1; i < n; ++i)
        {
            const float dx = p[3 * i] - p[3 * i - 3];
            const float dy = p[3 * i + 1] - p[3 * i - 2];
            const float dz = p[3 * i + 2] - p[3 * i - 1];
            length += std::sqrt(dx * dx + dy * dy + dz * dz);
            u[i] = length;
        }
        const float inverse = length > 0.0f ? 1.0f / length : 0.0f;
        for (std::size_t i = 0; i < n; ++i)
        {
            u[i] *= inverse;
        }
        if (length > 0.0f)
        {
            u[n - 1] = 1.0f; // exactly, whatever the rounding of the sum
        }
        for (std::size_t i = 0; i < n; ++i)
        {
            const std::size_t a = i > 0 ? i - 1 : 0;
            const std::size_t b = i + 1 < n ? i + 1 : n - 1;
            float dx = p[3 * b] - p[3 * a];
            float dy = p[3 * b + 1] - p[3 * a + 1];
            float dz = p[3 * b + 2] - p[3 * a + 2];
            const float norm = std::sqrt(dx * dx + dy * dy + dz * dz);
            if (norm > 0.0f)
            {
                dx /= norm;
                dy /= norm;
                dz /= norm;
            }
            else if (i > 0)
            {
                // Coincident neighbours: the tangent before them.
                dx = t[3 * i - 3];
                dy = t[3 * i - 2];
                dz = t[3 * i - 1];
            }
            t[3 * i] = dx;
            t[3 * i + 1] = dy;
            t[3 * i + 2] = dz;
        }
        // Coincident points at the root: the first tangent after them.
        for (std::size_t i = n - 1; i-- > 0;)
        {
            if (t[3 * i] == 0.0f && t[3 * i + 1] == 0.0f && t[3 * i + 2] == 0.0f)
            {
                std::memcpy(t + 3 * i, t + 3 * i + 3, 3 * sizeof(float));
            }
        }
    }
    data->GetPointData()->SetNormals(tangentArray);
    tangentArray->Modified();
    paramArray->Modified();
    toneArray->Modified();
    data->Modified();
}

void RemoveStrandShadingAttributes(vtkPolyData* data)
{
    if (data->GetPointData()->HasArray(StrandTangentsArrayName) ||
        data->GetPointData()->HasArray(StrandRootToTipArrayName) ||
        data->GetPointData()->HasArray(StrandToneArrayName))
    {
        data->GetPointData()->RemoveArray(StrandTangentsArrayName);
        data->GetPointData()->RemoveArray(StrandRootToTipArrayName);
        data->GetPointData()->RemoveArray(StrandToneArrayName);
        data->Modified();
    }
}

vtkSmartPointer<vtkPolyData> MakePolyline(const std::vector<glm::dvec3>& points)
{
    auto data = vtkSmartPointer<vtkPolyData>::New();
    data->SetPoints(MakeDoublePoints(points));
    const auto n = static_cast<vtkIdType>(points.size());
    data->SetLines(n >= 2 ? MakeSequentialCells(1, n) : vtkSmartPointer<vtkCellArray>::New());
    return data;
}

vtkSmartPointer<vtkPolyData> MakeVertices(const std::vector<glm::dvec3>& points)
{
    auto data = vtkSmartPointer<vtkPolyData>::New();
    data->SetPoints(MakeDoublePoints(points));
    data->SetVerts(MakeSequentialCells(static_cast<vtkIdType>(points.size()), 1));
    return data;
}

namespace {

void WriteHeadColours(vtkPolyData* headData, std::vector<std::array<float, 3>>& rgb,
                      const std::vector<std::uint32_t>& selected)
{
    const std::size_t count = rgb.size();
    std::vector<std::uint8_t> isSelected(count, 0);
    for (std::uint32_t t : selected)
    {
        if (t < count && !isSelected[t])
        {
            isSelected[t] = 1;
            rgb[t] = SelectionColour;
        }
    }
    vtkUnsignedCharArray* colours = CellColours(headData, static_cast<vtkIdType>(count));
    unsigned char* out = colours->GetPointer(0);
    for (const auto& c : rgb)
    {
        const auto bytes = ToBytes(c);
        *out++ = bytes[0];
        *out++ = bytes[1];
        *out++ = bytes[2];
    }
    colours->Modified();
}

} // namespace

} // namespace hairvtk
