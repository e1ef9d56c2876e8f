// vtkHairScalpPicker on the sphere head seen from the front: clicks at the projected centre of
// known triangles select exactly those; face and background clicks select nothing; the brush is
// the brute-force set of scalp triangles within the radius.

#include <chrono>
#include <cmath>
#include <iostream>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkRenderWindowInteractor.h>

#include "scene.h"
#include "vtkHairScalpPicker.h"

namespace {

using hairvtk::test::SceneTest;

class ScalpPickerTest : public SceneTest
{
protected:
    void SetUp() override
    {
        SceneTest::SetUp();
        if (IsSkipped() || HasFatalFailure())
        {
            return;
        }
        this->AddHead(this->Levels());
        this->Window->Render();
        this->Picker = vtkSmartPointer<vtkHairScalpPicker>::New();
        this->Picker->SetHead(this->Head.get());
        this->Picker->SetHeadActor(this->HeadActor);
        this->Picker->SetRenderer(this->Renderer);
    }

    virtual int Levels() const { return 3; }

    //! The display pixel (integer, as a mouse event has) at the projected centroid of `t`.
    std::array<int, 2> PixelAt(std::uint32_t t) const
    {
        const glm::dvec3 d = this->ToDisplay(hair::triangle_centroid(this->Head->mesh(), t));
        return {static_cast<int>(std::lround(d.x)), static_cast<int>(std::lround(d.y))};
    }

    //! Triangles facing the camera well enough that a pixel at their centre is surely inside.
    std::vector<std::uint32_t> FrontFacing(bool scalp) const
    {
        std::vector<std::uint32_t> out;
        for (std::uint32_t t = 0; t < this->Head->mesh().triangle_count(); ++t)
        {
            if (this->Head->is_scalp(t) == scalp &&
                hair::triangle_normal(this->Head->mesh(), t).z > 0.5)
            {
                out.push_back(t);
            }
        }
        return out;
    }

    std::vector<std::uint32_t> BruteForceBrush(const glm::dvec3& centre, double radius) const
    {
        std::vector<std::uint32_t> out;
        for (std::uint32_t t = 0; t < this->Head->mesh().triangle_count(); ++t)
        {
            if (this->Head->is_scalp(t) &&
                glm::length(hair::triangle_centroid(this->Head->mesh(), t) - centre) <= radius)
            {
                out.push_back(t);
            }
        }
        return out;
    }

    vtkSmartPointer<vtkHairScalpPicker> Picker;
};

TEST_F(ScalpPickerTest, ClickAtATrianglesCentreSelectsThatScalpTriangle)
{
    const std::uint32_t target = this->TriangleTowards({0.0, 0.6, 0.8}, true);
    const auto px = this->PixelAt(target);
    const auto hit = this->Picker->Pick(px[0], px[1]);
    ASSERT_TRUE(hit.has_value());
    EXPECT_EQ(hit->triangle, target);
    // The picked point is on that triangle's plane, on the sphere's surface (within a chord).
    const hair::TriangleMesh& mesh = this->Head->mesh();
    const glm::dvec3 a = mesh.positions[mesh.triangles[target][0]];
    EXPECT_NEAR(glm::dot(hit->position - a, hair::triangle_normal(mesh, target)), 0.0, 1e-6);
    EXPECT_NEAR(glm::length(hit->position), 9.0, 0.2);

    // Every front-facing scalp triangle, clicked at its centre.
    const std::vector<std::uint32_t> front = this->FrontFacing(true);
    ASSERT_GT(front.size(), 50u);
    for (std::uint32_t t : front)
    {
        const auto p = this->PixelAt(t);
        const auto h = this->Picker->Pick(p[0], p[1]);
        ASSERT_TRUE(h.has_value()) << "triangle " << t;
        EXPECT_EQ(h->triangle, t);
    }
}

TEST_F(ScalpPickerTest, FaceAndBackgroundClicksSelectNothing)
{
    const std::uint32_t face = this->TriangleTowards({0.0, -0.3, 1.0}, false);
    ASSERT_FALSE(this->Head->is_scalp(face));
    const auto px = this->PixelAt(face);
    EXPECT_FALSE(this->Picker->Pick(px[0], px[1]).has_value());
    // The head is there: the unrestricted pick sees the face triangle.
    const auto any = this->Picker->PickAnyTriangle(px[0], px[1]);
    ASSERT_TRUE(any.has_value());
    EXPECT_EQ(any->triangle, face);
    for (std::uint32_t t : this->FrontFacing(false))
    {
        const auto p = this->PixelAt(t);
        EXPECT_FALSE(this->Picker->Pick(p[0], p[1]).has_value()) << "face triangle " << t;
    }
    // Corners of the window: background.
    EXPECT_FALSE(this->Picker->Pick(5, 5).has_value());
    EXPECT_FALSE(this->Picker->Pick(395, 395).has_value());
    EXPECT_TRUE(this->Picker->PickBrush(5, 5, 3.0).empty());
    EXPECT_TRUE(this->Picker->PickBrush(px[0], px[1], 3.0).empty());
}

TEST_F(ScalpPickerTest, BrushSelectsExactlyTheScalpTrianglesWithinTheRadius)
{
    for (const glm::dvec3 direction : {glm::dvec3(0.0, 0.6, 0.8), glm::dvec3(0.3, 0.35, 0.9)})
    {
        const std::uint32_t centre = this->TriangleTowards(direction, true);
        const auto px = this->PixelAt(centre);
        const auto hit = this->Picker->Pick(px[0], px[1]);
        ASSERT_TRUE(hit.has_value());
        for (double radius : {0.5, 2.0, 4.0, 7.0})
        {
            const std::vector<std::uint32_t> brush = this->Picker->PickBrush(px[0], px[1], radius);
            EXPECT_EQ(brush, this->BruteForceBrush(hit->position, radius)) << "radius " << radius;
            EXPECT_FALSE(brush.empty());
            for (std::uint32_t t : brush)
            {
                EXPECT_TRUE(this->Head->is_scalp(t));
            }
        }
    }
    // A large brush near the scalp's edge reaches face triangles' centroids, but keeps none.
    const std::uint32_t edge = this->TriangleTowards({0.0, 0.25, 1.0}, true);
    const auto px = this->PixelAt(edge);
    const auto brush = this->Picker->PickBrush(px[0], px[1], 5.0);
    ASSERT_FALSE(brush.empty());
    for (std::uint32_t t : brush)
    {
        EXPECT_TRUE(this->Head->is_scalp(t));
    }
}

TEST_F(ScalpPickerTest, ClickEventOnTheInteractorSelects)
{
    // What the application does: an observer on the interactor picks at the event position.
    auto interactor = vtkSmartPointer<vtkRenderWindowInteractor>::New();
    interactor->SetRenderWindow(this->Window);
    struct State
    {
        vtkHairScalpPicker* picker;
        vtkRenderWindowInteractor* interactor;
        std::optional<vtkHairScalpPicker::Hit> hit;
    } state{this->Picker, interactor, std::nullopt};
    auto observer = vtkSmartPointer<vtkCallbackCommand>::New();
    observer->SetClientData(&state);
    observer->SetCallback([](vtkObject*, unsigned long, void* data, void*) {
        auto* s = static_cast<State*>(data);
        const int* pos = s->interactor->GetEventPosition();
        s->hit = s->picker->Pick(pos[0], pos[1]);
    });
    interactor->AddObserver(vtkCommand::LeftButtonPressEvent, observer);

    const std::uint32_t target = this->TriangleTowards({-0.2, 0.5, 0.85}, true);
    const auto px = this->PixelAt(target);
    interactor->SetEventInformation(px[0], px[1]);
    interactor->InvokeEvent(vtkCommand::LeftButtonPressEvent);
    interactor->InvokeEvent(vtkCommand::LeftButtonReleaseEvent);
    ASSERT_TRUE(state.hit.has_value());
    EXPECT_EQ(state.hit->triangle, target);
}

// 20,480 triangles, about 8,000 of them scalp: denser than the default head's scalp.
class DenseScalpPickerTest : public ScalpPickerTest
{
protected:
    int Levels() const override { return 5; }
};

TEST_F(DenseScalpPickerTest, PickAndBrushTimings)
{
    auto* picker = this->Picker.Get();
    auto& scene = *this;
    const glm::dvec3 d = scene.ToDisplay(9.0 * glm::normalize(glm::dvec3(0.0, 0.6, 0.8)));
    ASSERT_TRUE(picker->Pick(d.x, d.y).has_value()); // builds the locator
    std::cout << "[timing] scalp triangles: " << scene.Head->scalp_triangles().size() << " of "
              << scene.Head->mesh().triangle_count() << "\n";

    constexpr int rounds = 200;
    auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < rounds; ++i)
    {
        ASSERT_TRUE(picker->Pick(d.x + i % 7, d.y + i % 5).has_value());
    }
    const double pickMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count() /
        rounds;
    start = std::chrono::steady_clock::now();
    for (int i = 0; i < rounds; ++i)
    {
        ASSERT_FALSE(picker->PickBrush(d.x + i % 7, d.y + i % 5, 2.0).empty());
    }
    const double brushMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count() /
        rounds;
    std::cout << "[timing] Pick: " << pickMs << " ms, PickBrush (r = 2): " << brushMs << " ms\n";
    RecordProperty("pick_ms", std::to_string(pickMs));
    RecordProperty("brush_ms", std::to_string(brushMs));
    EXPECT_LT(pickMs, 5.0);
    EXPECT_LT(brushMs, 5.0);
}

} // namespace
