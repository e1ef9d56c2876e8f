// Lit hair (vtkHairStrandShading) rendered: a curtain of strands bent over a cylinder towards the
// camera, drawn flat and lit. Flat is one colour along every strand; lit goes from the root colour
// to the tip colour, has a highlight band, and switching back gives the flat colours again. The
// images are saved beside the test binary (strands_flat.png, strands_lit.png) for a person to look
// at.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <vtkActor.h>
#include <vtkImageData.h>
#include <vtkOpenGLPolyDataMapper.h>
#include <vtkPNGWriter.h>
#include <vtkProperty.h>
#include <vtkWindowToImageFilter.h>

#include "scene.h"
#include "vtkHairStrandShading.h"

namespace {

using hairvtk::HairShadingSettings;
using hairvtk::HairStrandShading;
using hairvtk::test::SceneTest;

// Strands from the top (root, angle +75 degrees) over a cylinder of radius 6 about the x axis to
// the bottom (tip, -75 degrees), 201 of them side by side from x = -5 to 5: a solid sheet.
constexpr double Radius = 6.0;
constexpr double RootAngle = 75.0 * 3.14159265358979323846 / 180.0;
constexpr int Samples = 41;

glm::dvec3 OnSheet(double x, double u)
{
    const double a = RootAngle * (1.0 - 2.0 * u);
    return {x, Radius * std::sin(a), Radius * std::cos(a) - Radius};
}

hair::HairStrands Sheet()
{
    hair::HairStrands s;
    s.strand_offsets.push_back(0);
    for (int i = 0; i <= 200; ++i)
    {
        const double x = -5.0 + 0.05 * i;
        for (int j = 0; j < Samples; ++j)
        {
            const glm::dvec3 p = OnSheet(x, j / double(Samples - 1));
            s.points.insert(s.points.end(), {float(p.x), float(p.y), float(p.z)});
        }
        s.strand_offsets.push_back(s.strand_offsets.back() + Samples);
    }
    s.wisps.push_back({1, 0, 201, 1.0, 1.0, 1.0, {0.2f, 0.8f, 0.3f}});
    return s;
}

class StrandShadingTest : public SceneTest
{
protected:
    void SetUp() override
    {
        SceneTest::SetUp();
        if (this->IsSkipped() || this->HasFatalFailure())
        {
            return;
        }
        this->Strands = Sheet();
        this->Data = hairvtk::MakeStrandsPolyData(this->Strands);
        hairvtk::AddStrandShadingAttributes(this->Strands, this->Data);
        auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
        mapper->SetInputData(this->Data);
        this->Actor = vtkSmartPointer<vtkActor>::New();
        this->Actor->SetMapper(mapper);
        this->Actor->GetProperty()->SetLighting(false);
        this->Renderer->AddActor(this->Actor);
        this->Renderer->SetBackground(0.0, 0.0, 0.0);
        this->Volume.centre = {0.0, 0.0, -Radius};
        this->Volume.radius = Radius;
    }

    vtkSmartPointer<vtkImageData> Render(const std::string& png)
    {
        this->Window->Render();
        auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
        grab->SetInput(this->Window);
        grab->SetInputBufferTypeToRGB();
        grab->ReadFrontBufferOff();
        grab->Update();
        vtkSmartPointer<vtkImageData> image = grab->GetOutput();
        auto writer = vtkSmartPointer<vtkPNGWriter>::New();
        writer->SetFileName((std::string(HAIR_WIDGETS_TEST_OUTPUT_DIR) + "/" + png).c_str());
        writer->SetInputData(image);
        writer->Write();
        return image;
    }

    //! The mean colour of the 5 x 5 pixels around the image of the sheet's point (x, u).
    std::array<double, 3> Colour(vtkImageData* image, double x, double u) const
    {
        const glm::dvec3 d = this->ToDisplay(OnSheet(x, u));
        std::array<double, 3> sum{0.0, 0.0, 0.0};
        for (int dy = -2; dy <= 2; ++dy)
            for (int dx = -2; dx <= 2; ++dx)
            {
                const auto* p = static_cast<const unsigned char*>(image->GetScalarPointer(
                    static_cast<int>(d.x) + dx, static_cast<int>(d.y) + dy, 0));
                for (int c = 0; c < 3; ++c)
                    sum[c] += p[c] / 25.0;
            }
        return sum;
    }
    static double Brightness(const std::array<double, 3>& c) { return c[0] + c[1] + c[2]; }

    hair::HairStrands Strands;
    vtkSmartPointer<vtkPolyData> Data;
    vtkSmartPointer<vtkActor> Actor;
    hairvtk::HairVolume Volume;
};

TEST_F(StrandShadingTest, FlatIsTheWispColourLitHasTheGradientAndAHighlight)
{
    HairShadingSettings flat;
    flat.mode = HairShadingSettings::Mode::PerWispColour;
    HairStrandShading::Apply(this->Actor, flat, this->Volume);
    EXPECT_FALSE(HairStrandShading::IsLit(this->Actor));
    vtkSmartPointer<vtkImageData> image = this->Render("strands_flat.png");
    // Flat: the wisp's green (0.2, 0.8, 0.3) unlit, the same at root, middle and tip.
    for (double u : {0.1, 0.5, 0.7})
    {
        const auto c = this->Colour(image, 0.0, u);
        EXPECT_NEAR(c[0], 0.2 * 255, 3.0) << "u " << u;
        EXPECT_NEAR(c[1], 0.8 * 255, 3.0) << "u " << u;
        EXPECT_NEAR(c[2], 0.3 * 255, 3.0) << "u " << u;
    }

    // Lit, blue roots to red tips, the highlights white and red.
    HairShadingSettings lit;
    lit.rootColour = {0.1f, 0.1f, 0.8f};
    lit.tipColour = {0.8f, 0.1f, 0.1f};
    HairStrandShading::Apply(this->Actor, lit, this->Volume);
    EXPECT_TRUE(HairStrandShading::IsLit(this->Actor));
    image = this->Render("strands_lit.png");
    std::vector<double> along;
    for (int k = 1; k <= 19; ++k)
        along.push_back(Brightness(this->Colour(image, 0.0, k / 20.0)));
    const auto [lo, hi] = std::minmax_element(along.begin(), along.end());
    EXPECT_GT(*hi - *lo, 120.0) << "no brightness gradient along the strand";
    // A highlight: somewhere brighter than the brightest the unlit tip colour could be.
    EXPECT_GT(*hi, 1.05 * 255 * (0.8 + 0.1 + 0.1));
    // The gradient: blue at the root, red towards the tip; neither is the wisp's green.
    const auto root = this->Colour(image, 0.0, 0.15);
    const auto tip = this->Colour(image, 0.0, 0.7);
    EXPECT_GT(root[2], root[0] + 10.0) << root[0] << " " << root[1] << " " << root[2];
    EXPECT_GT(tip[0], tip[2] + 10.0) << tip[0] << " " << tip[1] << " " << tip[2];
    EXPECT_LT(root[1], root[2]);
    EXPECT_LT(tip[1], tip[0]);
    // Darker at the root than in the middle (self-shadowing of the inner layers).
    EXPECT_LT(Brightness(root), Brightness(this->Colour(image, 0.0, 0.45)));

    // Changing only colours keeps the shaders; back to flat gives the wisp colour again.
    lit.tipColour = {0.1f, 0.8f, 0.1f};
    HairStrandShading::Apply(this->Actor, lit, this->Volume);
    image = this->Render("strands_lit_green_tips.png");
    const auto greenTip = this->Colour(image, 0.0, 0.7);
    EXPECT_GT(greenTip[1], greenTip[0] + 10.0);
    HairStrandShading::Apply(this->Actor, flat, this->Volume);
    image = this->Render("strands_flat_again.png");
    const auto again = this->Colour(image, 0.0, 0.5);
    EXPECT_NEAR(again[1], 0.8 * 255, 3.0);
    EXPECT_NEAR(again[0], 0.2 * 255, 3.0);
}

TEST(HairShadingSettings, ClampedKeepsValuesInRangeAndReplacesNonNumbers)
{
    HairShadingSettings s;
    s.rootColour = {-1.0f, 0.5f, 2.0f};
    s.primary = {5.0f, 90.0f, 0.0f};
    s.secondary = {std::nanf(""), -45.0f, 1e9f};
    const HairShadingSettings c = s.Clamped();
    EXPECT_EQ(c.rootColour, (std::array<float, 3>{0.0f, 0.5f, 1.0f}));
    EXPECT_EQ(c.primary.strength, HairShadingSettings::maxStrength);
    EXPECT_EQ(c.primary.shiftDegrees, HairShadingSettings::maxShiftDegrees);
    EXPECT_EQ(c.primary.exponent, HairShadingSettings::minExponent);
    EXPECT_EQ(c.secondary.strength, HairShadingSettings().secondary.strength);
    EXPECT_EQ(c.secondary.shiftDegrees, -HairShadingSettings::maxShiftDegrees);
    EXPECT_EQ(c.secondary.exponent, HairShadingSettings::maxExponent);
}

} // namespace
