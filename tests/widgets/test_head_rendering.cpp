// The sphere head rendered with its colours: the projected centre of a scalp triangle is brown,
// that of a face triangle skin, both shaded by the headlight. The image is saved beside the test
// binary (head_colours.png) for a person to look at.

#include <cmath>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <vtkActor.h>
#include <vtkImageData.h>
#include <vtkPNGWriter.h>
#include <vtkPolyDataMapper.h>
#include <vtkWindowToImageFilter.h>

#include "scene.h"

namespace {

using hairvtk::test::SceneTest;

class HeadRenderingTest : public SceneTest
{
protected:
    vtkSmartPointer<vtkImageData> Grab() const
    {
        auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
        grab->SetInput(this->Window);
        grab->SetInputBufferTypeToRGB();
        grab->ReadFrontBufferOff();
        grab->Update();
        vtkSmartPointer<vtkImageData> image = grab->GetOutput();
        return image;
    }

    std::array<int, 3> Pixel(vtkImageData* image, const glm::dvec3& display) const
    {
        const int x = static_cast<int>(std::floor(display.x));
        const int y = static_cast<int>(std::floor(display.y));
        const auto* p = static_cast<const unsigned char*>(image->GetScalarPointer(x, y, 0));
        return {p[0], p[1], p[2]};
    }

    //! What the default headlight makes of a colour on a surface with normal `n`: diffuse only,
    //! light along the view direction (-Z here).
    static std::array<double, 3> Shaded(const std::array<float, 3>& rgb, const glm::dvec3& n)
    {
        const double lambert = std::max(0.0, glm::normalize(n).z);
        return {255.0 * rgb[0] * lambert, 255.0 * rgb[1] * lambert, 255.0 * rgb[2] * lambert};
    }
};

TEST_F(HeadRenderingTest, ScalpRendersBrownFaceRendersSkin)
{
    this->AddHead();
    // One selected scalp triangle, to show it in the selection colour in the saved picture.
    const std::uint32_t selected = this->TriangleTowards({0.35, 0.55, 0.75}, true);
    const std::vector<std::uint32_t> tinted{this->TriangleTowards({-0.4, 0.6, 0.7}, true)};
    hairvtk::SetHeadColours(this->HeadData, *this->Head, {{&tinted, {0.2f, 0.5f, 1.0f}}},
                            {selected});
    this->Window->Render();

    auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
    grab->SetInput(this->Window);
    grab->SetInputBufferTypeToRGB();
    grab->ReadFrontBufferOff();
    grab->Update();
    vtkImageData* image = grab->GetOutput();
    const std::string path = std::string(HAIR_WIDGETS_TEST_OUTPUT_DIR) + "/head_colours.png";
    auto writer = vtkSmartPointer<vtkPNGWriter>::New();
    writer->SetFileName(path.c_str());
    writer->SetInputConnection(grab->GetOutputPort());
    writer->Write();
    RecordProperty("image", path);

    int dims[3];
    image->GetDimensions(dims);
    ASSERT_EQ(dims[0], hairvtk::test::WindowSize);
    ASSERT_EQ(dims[1], hairvtk::test::WindowSize);

    const hair::TriangleMesh& mesh = this->Head->mesh();
    const std::uint32_t scalp = this->TriangleTowards({0.0, 0.6, 0.8}, true);
    const std::uint32_t face = this->TriangleTowards({0.0, -0.3, 1.0}, false);
    constexpr double tolerance = 12.0; // bytes: rasterisation and normal interpolation
    const struct
    {
        std::uint32_t triangle;
        std::array<float, 3> colour;
        const char* what;
    } cases[] = {{scalp, hairvtk::ScalpColour, "scalp"}, {face, hairvtk::SkinColour, "face"}};
    for (const auto& c : cases)
    {
        const glm::dvec3 centroid = hair::triangle_centroid(mesh, c.triangle);
        const auto pixel = this->Pixel(image, this->ToDisplay(centroid));
        // On the sphere the interpolated normal at the centroid is nearly its direction.
        const auto expected = Shaded(c.colour, centroid);
        for (int k = 0; k < 3; ++k)
        {
            EXPECT_NEAR(pixel[k], expected[k], tolerance) << c.what << " channel " << k;
        }
    }
    // And the two are told apart: brown is much darker and redder than skin.
    const auto brown = this->Pixel(image, this->ToDisplay(hair::triangle_centroid(mesh, scalp)));
    const auto skin = this->Pixel(image, this->ToDisplay(hair::triangle_centroid(mesh, face)));
    EXPECT_LT(brown[0] + brown[1] + brown[2], 0.7 * (skin[0] + skin[1] + skin[2]));
    EXPECT_GT(static_cast<double>(brown[0]) / brown[2], 2.0);
    // The selected triangle stands out from the plain scalp next to it (lit from another angle):
    // far redder and orange, with no blue left.
    const auto marked =
        this->Pixel(image, this->ToDisplay(hair::triangle_centroid(mesh, selected)));
    EXPECT_GT(marked[0], 1.3 * brown[0]);
    EXPECT_GT(marked[0], marked[2] + 100);
    EXPECT_LT(marked[2], 0.5 * brown[2]);
    // Background stays background.
    const auto corner = this->Pixel(image, {2.0, 2.0, 0.0});
    EXPECT_NEAR(corner[0], 0.1 * 255, 2.0);
}

TEST_F(HeadRenderingTest, ReusedStrandPolyDataIsRedrawnAfterAnUpdate)
{
    // A dense curtain of red strands over x in [-5, 5]; then the same strands moved to x >= 3.
    auto curtain = [](float shift) {
        hair::HairStrands s;
        s.strand_offsets.push_back(0);
        for (int i = 0; i <= 400; ++i)
        {
            for (int j = 0; j < 17; ++j)
            {
                s.points.insert(s.points.end(), {-5.0f + 0.025f * static_cast<float>(i) + shift,
                                                 -3.0f + 0.375f * static_cast<float>(j), 0.0f});
            }
            s.strand_offsets.push_back(s.strand_offsets.back() + 17);
        }
        s.wisps.push_back({1, 0, 401, 1.0, 1.0, 1.0, {1.0f, 0.0f, 0.0f}});
        return s;
    };
    vtkSmartPointer<vtkPolyData> data = hairvtk::MakeStrandsPolyData(curtain(0.0f));
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(data);
    mapper->SetScalarModeToUseCellData();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    this->Renderer->AddActor(actor);
    this->Window->Render();

    const glm::dvec3 probe = this->ToDisplay({-3.0, 0.1, 0.0});
    const auto before = this->Pixel(this->Grab(), probe);
    EXPECT_GT(before[0], 150);
    EXPECT_LT(before[1], 60);

    hairvtk::MakeStrandsPolyData(curtain(8.0f), data);
    this->Window->Render();
    const auto after = this->Pixel(this->Grab(), probe);
    EXPECT_NEAR(after[0], 0.1 * 255, 2.0) << "the old strands are still drawn";
    const auto moved = this->Pixel(this->Grab(), this->ToDisplay({5.0, 0.1, 0.0}));
    EXPECT_GT(moved[0], 150);
}

} // namespace
