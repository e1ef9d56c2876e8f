// hairvtk conversions: geometry, ids and colours of the head and strand polydata, and reuse of
// the strand polydata on the drag path. No render window: these run without a display.

#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <gtest/gtest.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataArray.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>

#include "libhair/helpers.h"
#include "vtkHairAxisPointPlacer.h"
#include "vtkHairConversions.h"
#include "vtkHairScalpPicker.h"
#include "vtkHairStylingAxes.h"

namespace {

std::array<unsigned char, 3> CellColour(vtkPolyData* data, vtkIdType cell)
{
    auto* colours = vtkUnsignedCharArray::SafeDownCast(
        data->GetCellData()->GetArray(hairvtk::ColoursArrayName));
    std::array<unsigned char, 3> out{};
    for (int c = 0; c < 3; ++c)
    {
        out[c] = colours->GetTypedComponent(cell, c);
    }
    return out;
}

int Sum(const std::array<unsigned char, 3>& c)
{
    return c[0] + c[1] + c[2];
}

//! `count` strands of `size` points each, in two wisps (first half, second half).
hair::HairStrands MakeStrands(std::uint32_t count, std::uint32_t size, float shift = 0.0f)
{
    hair::HairStrands s;
    s.strand_offsets.push_back(0);
    for (std::uint32_t i = 0; i < count; ++i)
    {
        for (std::uint32_t j = 0; j < size; ++j)
        {
            s.points.push_back(static_cast<float>(i) + shift);
            s.points.push_back(static_cast<float>(j));
            s.points.push_back(0.5f * static_cast<float>(i + j));
        }
        s.strand_offsets.push_back(s.strand_offsets.back() + size);
        s.lengths.push_back(static_cast<float>(size));
    }
    s.wisps.push_back({1, 0, count / 2, 1.0, 1.0, 1.0, {0.8f, 0.1f, 0.1f}});
    s.wisps.push_back({2, count / 2, count - count / 2, 1.0, 1.0, 1.0, {0.1f, 0.2f, 0.9f}});
    return s;
}

} // namespace

TEST(HeadPolyData, HasTheMeshPointsTrianglesAndNormals)
{
    const hair::Head head = hair::test::make_sphere_head(2);
    const hair::TriangleMesh& mesh = head.mesh();
    vtkSmartPointer<vtkPolyData> data = hairvtk::MakeHeadPolyData(head);

    ASSERT_EQ(data->GetNumberOfPoints(), static_cast<vtkIdType>(mesh.vertex_count()));
    ASSERT_EQ(data->GetNumberOfCells(), static_cast<vtkIdType>(mesh.triangle_count()));
    ASSERT_EQ(data->GetNumberOfPolys(), static_cast<vtkIdType>(mesh.triangle_count()));
    vtkDataArray* normals = data->GetPointData()->GetNormals();
    ASSERT_NE(normals, nullptr);
    for (vtkIdType v = 0; v < data->GetNumberOfPoints(); ++v)
    {
        double p[3];
        data->GetPoint(v, p);
        const double* n = normals->GetTuple3(v);
        for (int c = 0; c < 3; ++c)
        {
            EXPECT_EQ(p[c], mesh.positions[v][c]);
            EXPECT_EQ(n[c], head.vertex_normals()[v][c]);
        }
    }
    auto ids = vtkSmartPointer<vtkIdList>::New();
    for (vtkIdType t = 0; t < data->GetNumberOfCells(); ++t)
    {
        data->GetCellPoints(t, ids);
        ASSERT_EQ(ids->GetNumberOfIds(), 3);
        for (int k = 0; k < 3; ++k)
        {
            EXPECT_EQ(ids->GetId(k), static_cast<vtkIdType>(mesh.triangles[t][k]))
                << "triangle " << t;
        }
    }
    EXPECT_STREQ(data->GetCellData()->GetScalars()->GetName(), hairvtk::ColoursArrayName);
}

TEST(HeadPolyData, ScalpIsBrownFaceIsSkinTintsBlendSelectionIsOrange)
{
    const hair::Head head = hair::test::make_sphere_head(2);
    vtkSmartPointer<vtkPolyData> data = hairvtk::MakeHeadPolyData(head);
    const auto skin = hairvtk::ToBytes(hairvtk::SkinColour);
    const auto brown = hairvtk::ToBytes(hairvtk::ScalpColour);
    // The paper's brown, give or take a byte.
    EXPECT_NEAR(brown[0], 0.45 * 255, 1.0);
    EXPECT_NEAR(brown[1], 0.30 * 255, 1.0);
    EXPECT_NEAR(brown[2], 0.18 * 255, 1.0);
    for (std::uint32_t t = 0; t < head.mesh().triangle_count(); ++t)
    {
        EXPECT_EQ(CellColour(data, t), head.is_scalp(t) ? brown : skin) << "triangle " << t;
    }

    const std::vector<std::uint32_t>& scalp = head.scalp_triangles();
    ASSERT_GE(scalp.size(), 10u);
    const std::vector<std::uint32_t> wisp{scalp[2], scalp[3], scalp[4]};
    const std::array<float, 3> tint{0.1f, 0.7f, 0.9f};
    const std::vector<std::uint32_t> selected{scalp[4], scalp[7]};
    hairvtk::SetHeadColours(data, head, {{&wisp, tint}}, selected);

    std::array<float, 3> mixed{};
    for (int c = 0; c < 3; ++c)
    {
        mixed[c] =
            (1.0f - hairvtk::TintWeight) * hairvtk::ScalpColour[c] + hairvtk::TintWeight * tint[c];
    }
    const auto tinted = hairvtk::ToBytes(mixed);
    EXPECT_EQ(CellColour(data, scalp[2]), tinted);
    EXPECT_EQ(CellColour(data, scalp[3]), tinted);
    // Tinted means visibly the wisp's colour: blue-green dominates, unlike the brown.
    EXPECT_GT(tinted[2], tinted[0]);
    EXPECT_GT(tinted[1], tinted[0]);
    // Selected: the selection colour, tinted or not, and far from the brown in every way.
    const auto orange = hairvtk::ToBytes(hairvtk::SelectionColour);
    EXPECT_EQ(CellColour(data, scalp[4]), orange);
    EXPECT_EQ(CellColour(data, scalp[7]), orange);
    EXPECT_GT(orange[0], brown[0] + 100);
    EXPECT_GT(Sum(orange), 1.5 * Sum(brown));
    EXPECT_EQ(CellColour(data, scalp[5]), brown);
    const std::uint32_t face = [&] {
        for (std::uint32_t t = 0;; ++t)
            if (!head.is_scalp(t))
                return t;
    }();
    EXPECT_EQ(CellColour(data, face), skin);
}

TEST(HeadPolyData, DensityColoursMapEachListedTriangleThroughTheColourMap)
{
    const hair::Head head = hair::test::make_sphere_head(2);
    vtkSmartPointer<vtkPolyData> data = hairvtk::MakeHeadPolyData(head);
    const std::vector<std::uint32_t>& scalp = head.scalp_triangles();
    ASSERT_GE(scalp.size(), 10u);
    // A map over three scalp triangles: none, half the range and above it (clamps).
    hair::RootDensityMap map;
    map.triangles = {
        {scalp[1], 0, 0.5, 0.0}, {scalp[2], 20, 0.4, 50.0}, {scalp[3], 90, 0.3, 300.0}};
    vtkSmartPointer<vtkColorTransferFunction> colours = hairvtk::MakeDensityColourMap(100.0);
    const std::vector<std::uint32_t> selected{scalp[3]};
    hairvtk::SetHeadDensityColours(data, head, map, colours, selected);

    const auto mapped = [&](double density) {
        const unsigned char* c = colours->MapValue(density);
        return std::array<unsigned char, 3>{c[0], c[1], c[2]};
    };
    EXPECT_EQ(CellColour(data, scalp[1]), mapped(0.0));
    EXPECT_EQ(CellColour(data, scalp[2]), mapped(50.0));
    // Viridis: dark purple for no roots, teal in the middle, yellow at the top (and above it).
    const auto none = mapped(0.0), middle = mapped(50.0), top = mapped(100.0);
    EXPECT_GT(none[2], none[1]);
    EXPECT_LT(Sum(none), Sum(middle));
    EXPECT_GT(middle[1], middle[0]);
    EXPECT_GT(top[0], 200);
    EXPECT_GT(top[1], 200);
    EXPECT_LT(top[2], 80);
    EXPECT_EQ(mapped(300.0), top);
    // The selected triangle is in the selection colour, not any colour of the map: orange has
    // far more red than green, which no viridis colour has.
    const auto selectedColour = CellColour(data, scalp[3]);
    EXPECT_EQ(selectedColour, hairvtk::ToBytes(hairvtk::SelectionColour));
    for (double d : {0.0, 25.0, 50.0, 75.0, 100.0})
    {
        EXPECT_LT(mapped(d)[0], mapped(d)[1] + 80) << d;
    }
    EXPECT_GT(selectedColour[0], selectedColour[1] + 100);
    // Triangles the map does not list are skin, scalp or not.
    const auto skin = hairvtk::ToBytes(hairvtk::SkinColour);
    EXPECT_EQ(CellColour(data, scalp[5]), skin);
    const std::uint32_t face = [&] {
        for (std::uint32_t t = 0;; ++t)
            if (!head.is_scalp(t))
                return t;
    }();
    EXPECT_EQ(CellColour(data, face), skin);

    // A bad range falls back to [0, 1]; no colour map leaves the colours alone.
    vtkSmartPointer<vtkColorTransferFunction> fallback = hairvtk::MakeDensityColourMap(-3.0);
    double range[2];
    fallback->GetRange(range);
    EXPECT_EQ(range[0], 0.0);
    EXPECT_EQ(range[1], 1.0);
    hairvtk::SetHeadDensityColours(data, head, {}, nullptr, {});
    EXPECT_EQ(CellColour(data, scalp[2]), mapped(50.0));
}

TEST(StrandsPolyData, OnePolylinePerStrandWithItsPointsAndWispColour)
{
    // Strands of different sizes.
    hair::HairStrands s;
    s.strand_offsets = {0, 4, 9, 12};
    for (int i = 0; i < 12; ++i)
    {
        s.points.insert(s.points.end(), {0.25f * static_cast<float>(i), 1.0f, -2.0f});
    }
    s.wisps.push_back({7, 0, 2, 1.0, 1.0, 1.0, {1.0f, 0.5f, 0.0f}});
    s.wisps.push_back({9, 2, 1, 1.0, 1.0, 1.0, {0.0f, 0.0f, 1.0f}});
    vtkSmartPointer<vtkPolyData> data = hairvtk::MakeStrandsPolyData(s);

    ASSERT_EQ(data->GetNumberOfPoints(), 12);
    ASSERT_EQ(data->GetNumberOfLines(), 3);
    ASSERT_EQ(data->GetNumberOfCells(), 3);
    auto ids = vtkSmartPointer<vtkIdList>::New();
    for (vtkIdType c = 0; c < 3; ++c)
    {
        data->GetCellPoints(c, ids);
        ASSERT_EQ(ids->GetNumberOfIds(), static_cast<vtkIdType>(s.strand_size(c)));
        for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
        {
            EXPECT_EQ(ids->GetId(k), s.strand_offsets[c] + k);
        }
    }
    for (vtkIdType p = 0; p < 12; ++p)
    {
        double x[3];
        data->GetPoint(p, x);
        EXPECT_EQ(x[0], 0.25 * static_cast<double>(p));
        EXPECT_EQ(x[2], -2.0);
    }
    const std::array<unsigned char, 3> orange{255, 128, 0}, blue{0, 0, 255};
    EXPECT_EQ(CellColour(data, 0), orange);
    EXPECT_EQ(CellColour(data, 1), orange);
    EXPECT_EQ(CellColour(data, 2), blue);
}

TEST(StrandsPolyData, ReuseKeepsTheObjectAndItsBuffers)
{
    const hair::HairStrands big = MakeStrands(2000, 17);
    vtkSmartPointer<vtkPolyData> data = hairvtk::MakeStrandsPolyData(big);
    vtkPoints* points = data->GetPoints();
    vtkCellArray* lines = data->GetLines();
    const void* pointBuffer = points->GetVoidPointer(0);

    const hair::HairStrands smaller = MakeStrands(1500, 17, 3.0f);
    vtkSmartPointer<vtkPolyData> again = hairvtk::MakeStrandsPolyData(smaller, data);
    EXPECT_EQ(again.Get(), data.Get());
    EXPECT_EQ(again->GetPoints(), points);
    EXPECT_EQ(again->GetLines(), lines);
    EXPECT_EQ(again->GetPoints()->GetVoidPointer(0), pointBuffer) << "shrinking reallocated";
    EXPECT_EQ(again->GetNumberOfLines(), 1500);
    EXPECT_EQ(again->GetNumberOfPoints(), 1500 * 17);
    double x[3];
    again->GetPoint(17 * 10 + 4, x);
    EXPECT_EQ(x[0], 13.0);
    EXPECT_EQ(x[1], 4.0);
    auto ids = vtkSmartPointer<vtkIdList>::New();
    again->GetCellPoints(1499, ids);
    ASSERT_EQ(ids->GetNumberOfIds(), 17);
    EXPECT_EQ(ids->GetId(0), 1499 * 17);
}

TEST(StrandsPolyData, UpdatingTwoThousandStrandsTakesWellUnderFiveMilliseconds)
{
    const hair::HairStrands a = MakeStrands(2000, 17), b = MakeStrands(2000, 17, 0.5f);
    vtkSmartPointer<vtkPolyData> data = hairvtk::MakeStrandsPolyData(a);
    constexpr int rounds = 50;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < rounds; ++i)
    {
        hairvtk::MakeStrandsPolyData(i % 2 ? a : b, data);
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count() /
        rounds;
    std::cout << "[timing] MakeStrandsPolyData reuse, 2000 x 17 points: " << ms << " ms\n";
    RecordProperty("strands_update_ms", std::to_string(ms));
    EXPECT_LT(ms, 5.0);
}

TEST(StrandShadingAttributes, UnitTangentsAlongTheStrandAndRootToTipFromZeroToOne)
{
    // A bent strand (a quarter circle of radius 2, unevenly sampled), a straight one with two
    // coincident points at its root, a single point and an empty strand.
    hair::HairStrands s;
    s.strand_offsets.push_back(0);
    const std::vector<double> angles{0.0, 0.1, 0.35, 0.8, 1.2, 1.5707963};
    for (double a : angles)
    {
        s.points.insert(s.points.end(), {static_cast<float>(2.0 * std::sin(a)),
                                         static_cast<float>(2.0 * std::cos(a)), 1.0f});
    }
    s.strand_offsets.push_back(static_cast<std::uint32_t>(angles.size()));
    for (float y : {0.0f, 0.0f, -1.0f, -3.0f})
    {
        s.points.insert(s.points.end(), {5.0f, y, 0.0f});
    }
    s.strand_offsets.push_back(s.strand_offsets.back() + 4);
    s.points.insert(s.points.end(), {9.0f, 9.0f, 9.0f});
    s.strand_offsets.push_back(s.strand_offsets.back() + 1);
    s.strand_offsets.push_back(s.strand_offsets.back());
    s.wisps.push_back({1, 0, 4, 1.0, 1.0, 1.0, {1.0f, 1.0f, 1.0f}});
    vtkSmartPointer<vtkPolyData> data = hairvtk::MakeStrandsPolyData(s);
    hairvtk::AddStrandShadingAttributes(s, data);

    auto* tangents = vtkFloatArray::SafeDownCast(
        data->GetPointData()->GetArray(hairvtk::StrandTangentsArrayName));
    auto* params = vtkFloatArray::SafeDownCast(
        data->GetPointData()->GetArray(hairvtk::StrandRootToTipArrayName));
    ASSERT_NE(tangents, nullptr);
    ASSERT_NE(params, nullptr);
    EXPECT_EQ(data->GetPointData()->GetNormals(), tangents) << "the lit shaders read them so";
    ASSERT_EQ(tangents->GetNumberOfComponents(), 3);
    ASSERT_EQ(tangents->GetNumberOfTuples(), 11);
    ASSERT_EQ(params->GetNumberOfTuples(), 11);
    auto tangent = [&](vtkIdType p) {
        return glm::dvec3(tangents->GetComponent(p, 0), tangents->GetComponent(p, 1),
                          tangents->GetComponent(p, 2));
    };

    // The arc: unit tangents of the circle (cos a, -sin a, 0) within the chord's error, pointing
    // towards the tip; the parameter is the arc length over the length, 0 at the root, 1 at the
    // tip, increasing.
    double length = 0.0;
    std::vector<double> cumulative{0.0};
    for (std::size_t i = 1; i < angles.size(); ++i)
    {
        length += 4.0 * std::sin(0.5 * (angles[i] - angles[i - 1])); // the chord
        cumulative.push_back(length);
    }
    for (std::size_t i = 0; i < angles.size(); ++i)
    {
        const auto p = static_cast<vtkIdType>(i);
        const glm::dvec3 t = tangent(p);
        EXPECT_NEAR(glm::length(t), 1.0, 1e-6) << "point " << i;
        const glm::dvec3 circle(std::cos(angles[i]), -std::sin(angles[i]), 0.0);
        EXPECT_GT(glm::dot(t, circle), 0.95) << "point " << i;
        EXPECT_NEAR(params->GetValue(p), cumulative[i] / length, 1e-6) << "point " << i;
    }
    EXPECT_EQ(params->GetValue(0), 0.0f);
    EXPECT_EQ(params->GetValue(5), 1.0f);

    // The straight strand: every tangent (0, -1, 0), the coincident root included.
    for (vtkIdType p = 6; p < 10; ++p)
    {
        EXPECT_NEAR(glm::length(tangent(p) - glm::dvec3(0.0, -1.0, 0.0)), 0.0, 1e-6)
            << "point " << p;
    }
    EXPECT_EQ(params->GetValue(6), 0.0f);
    EXPECT_EQ(params->GetValue(7), 0.0f);
    EXPECT_NEAR(params->GetValue(8), 1.0 / 3.0, 1e-6);
    EXPECT_EQ(params->GetValue(9), 1.0f);
    // One tone per strand, in [0, 1), on every point of it; the two strands' differ.
    auto* tones =
        vtkFloatArray::SafeDownCast(data->GetPointData()->GetArray(hairvtk::StrandToneArrayName));
    ASSERT_NE(tones, nullptr);
    ASSERT_EQ(tones->GetNumberOfTuples(), 11);
    for (vtkIdType p = 0; p < 11; ++p)
    {
        EXPECT_GE(tones->GetValue(p), 0.0f);
        EXPECT_LT(tones->GetValue(p), 1.0f);
        EXPECT_EQ(tones->GetValue(p), tones->GetValue(p < 6 ? 0 : p < 10 ? 6 : 10));
    }
    EXPECT_NE(tones->GetValue(0), tones->GetValue(6));
    // A strand of one point has no direction and no length.
    EXPECT_EQ(tangent(10), glm::dvec3(0.0));
    EXPECT_EQ(params->GetValue(10), 0.0f);
}

TEST(StrandShadingAttributes, ReusesItsArraysAndRefusesPolydataOfOtherStrands)
{
    const hair::HairStrands big = MakeStrands(300, 17);
    vtkSmartPointer<vtkPolyData> data = hairvtk::MakeStrandsPolyData(big);
    hairvtk::AddStrandShadingAttributes(big, data);
    vtkDataArray* tangents = data->GetPointData()->GetArray(hairvtk::StrandTangentsArrayName);
    const void* buffer = tangents->GetVoidPointer(0);

    const hair::HairStrands smaller = MakeStrands(200, 17, 1.0f);
    hairvtk::MakeStrandsPolyData(smaller, data);
    EXPECT_THROW(hairvtk::AddStrandShadingAttributes(big, data), std::invalid_argument);
    hairvtk::AddStrandShadingAttributes(smaller, data);
    EXPECT_EQ(data->GetPointData()->GetArray(hairvtk::StrandTangentsArrayName), tangents);
    EXPECT_EQ(tangents->GetVoidPointer(0), buffer) << "shrinking reallocated";
    EXPECT_EQ(tangents->GetNumberOfTuples(), 200 * 17);

    hairvtk::RemoveStrandShadingAttributes(data);
    EXPECT_FALSE(data->GetPointData()->HasArray(hairvtk::StrandTangentsArrayName));
    EXPECT_FALSE(data->GetPointData()->HasArray(hairvtk::StrandRootToTipArrayName));
    EXPECT_FALSE(data->GetPointData()->HasArray(hairvtk::StrandToneArrayName));
    EXPECT_EQ(data->GetPointData()->GetNormals(), nullptr);
}

TEST(KeyStrandPolyData, PolylineAndVertices)
{
    const std::vector<glm::dvec3> pts{{0, 0, 0}, {1, 0, 0}, {1, 2, 0}, {1, 2, 3}};
    vtkSmartPointer<vtkPolyData> line = hairvtk::MakePolyline(pts);
    ASSERT_EQ(line->GetNumberOfLines(), 1);
    ASSERT_EQ(line->GetNumberOfPoints(), 4);
    auto ids = vtkSmartPointer<vtkIdList>::New();
    line->GetCellPoints(0, ids);
    ASSERT_EQ(ids->GetNumberOfIds(), 4);
    for (vtkIdType k = 0; k < 4; ++k)
    {
        EXPECT_EQ(ids->GetId(k), k);
    }
    double x[3];
    line->GetPoint(3, x);
    EXPECT_EQ(x[2], 3.0);

    vtkSmartPointer<vtkPolyData> verts = hairvtk::MakeVertices(pts);
    ASSERT_EQ(verts->GetNumberOfVerts(), 4);
    verts->GetCellPoints(2, ids);
    ASSERT_EQ(ids->GetNumberOfIds(), 1);
    EXPECT_EQ(ids->GetId(0), 2);

    EXPECT_EQ(hairvtk::MakePolyline({{0, 0, 0}})->GetNumberOfLines(), 0);
    EXPECT_EQ(hairvtk::MakeVertices({})->GetNumberOfVerts(), 0);
}

TEST(WidgetClasses, PrintSelfShowsTheirState)
{
    const hair::Head head = hair::test::make_sphere_head(1);
    auto picker = vtkSmartPointer<vtkHairScalpPicker>::New();
    picker->SetHead(&head);
    auto placer = vtkSmartPointer<vtkHairAxisPointPlacer>::New();
    const double origin[3] = {1, 2, 3}, direction[3] = {0, 0, 2};
    placer->SetAxis(origin, direction);
    auto axes = vtkSmartPointer<vtkHairStylingAxes>::New();
    axes->SetActiveAxis(hair::StylingAxis::Cross);

    std::ostringstream p, q, a;
    picker->Print(p);
    placer->Print(q);
    axes->Print(a);
    EXPECT_NE(p.str().find("80 triangles"), std::string::npos) << p.str();
    EXPECT_NE(q.str().find("Direction: (0, 0, 1)"), std::string::npos) << q.str();
    EXPECT_NE(a.str().find("ActiveAxis: Cross"), std::string::npos) << a.str();
    double o[3], d[3];
    placer->GetAxis(o, d);
    EXPECT_EQ(d[2], 1.0);
    // A zero direction keeps the previous one.
    const double zero[3] = {0, 0, 0};
    placer->SetAxis(origin, zero);
    placer->GetAxis(o, d);
    EXPECT_EQ(d[2], 1.0);
}
