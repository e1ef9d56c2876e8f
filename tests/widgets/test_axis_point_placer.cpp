// vtkHairAxisPointPlacer: placed points lie on the axis and are nearest to the mouse ray; a
// vtkHandleWidget dragged by synthesized interactor events moves only along the axis.

#include <chrono>
#include <cmath>
#include <iostream>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkHandleWidget.h>
#include <vtkInteractorObserver.h>
#include <vtkPointHandleRepresentation3D.h>
#include <vtkRenderWindowInteractor.h>

#include "scene.h"
#include "vtkHairAxisPointPlacer.h"

namespace {

using hairvtk::test::SceneTest;

double OffAxisDistance(const glm::dvec3& p, const glm::dvec3& origin, const glm::dvec3& unit)
{
    const glm::dvec3 v = p - origin;
    return glm::length(v - glm::dot(v, unit) * unit);
}

class AxisPlacerTest : public SceneTest
{
protected:
    void SetUp() override
    {
        SceneTest::SetUp();
        if (IsSkipped() || HasFatalFailure())
        {
            return;
        }
        this->AddHead();
        this->Window->Render();
        this->Placer = vtkSmartPointer<vtkHairAxisPointPlacer>::New();
        this->SetAxis({2.0, 5.0, 6.0}, {1.0, 2.0, -0.5});
    }

    void SetAxis(const glm::dvec3& origin, const glm::dvec3& direction)
    {
        this->Origin = origin;
        this->Unit = glm::normalize(direction);
        double o[3], d[3];
        hairvtk::ToVtk(origin, o);
        hairvtk::ToVtk(direction, d);
        this->Placer->SetAxis(o, d);
    }

    //! The mouse ray computed independently of the placer: from the camera's eye through the
    //! display point unprojected at mid depth.
    void EyeRay(double x, double y, glm::dvec3& from, glm::dvec3& direction) const
    {
        double eye[3], world[4];
        this->Renderer->GetActiveCamera()->GetPosition(eye);
        vtkInteractorObserver::ComputeDisplayToWorld(this->Renderer, x, y, 0.5, world);
        from = hairvtk::ToGlm(eye);
        direction = glm::normalize(glm::dvec3(world[0], world[1], world[2]) - from);
    }

    //! The point of the axis nearest to a line, by the common perpendicular n = u x d: the plane
    //! through the line containing n cuts the axis there.
    glm::dvec3 NearestOnAxis(const glm::dvec3& from, const glm::dvec3& direction) const
    {
        const glm::dvec3 n = glm::cross(this->Unit, direction);
        const glm::dvec3 planeNormal = glm::cross(direction, n);
        const double s =
            glm::dot(from - this->Origin, planeNormal) / glm::dot(this->Unit, planeNormal);
        return this->Origin + s * this->Unit;
    }

    vtkSmartPointer<vtkHairAxisPointPlacer> Placer;
    glm::dvec3 Origin{0.0}, Unit{1.0, 0.0, 0.0};
};

TEST_F(AxisPlacerTest, PlacedPointIsOnTheAxisAndNearestToTheMouseRay)
{
    int checked = 0;
    for (double x = 7.0; x < 400.0; x += 29.5)
    {
        for (double y = 3.0; y < 400.0; y += 31.25)
        {
            double display[2] = {x, y}, world[3], orient[9];
            ASSERT_EQ(this->Placer->ComputeWorldPosition(this->Renderer, display, world, orient),
                      1);
            const glm::dvec3 p = hairvtk::ToGlm(world);
            const double move = glm::length(p - this->Origin);
            EXPECT_LE(OffAxisDistance(p, this->Origin, this->Unit), 1e-9 * std::max(move, 1e-3))
                << "at " << x << ", " << y;

            glm::dvec3 from, direction;
            this->EyeRay(x, y, from, direction);
            const glm::dvec3 expected = this->NearestOnAxis(from, direction);
            EXPECT_LE(glm::length(p - expected), 1e-7 * std::max(1.0, move))
                << "at " << x << ", " << y;
            // Nearest indeed: moving along the axis either way only gets further from the ray.
            auto rayDistance = [&](const glm::dvec3& q) {
                const glm::dvec3 v = q - from;
                return glm::length(v - glm::dot(v, direction) * direction);
            };
            const double here = rayDistance(p);
            EXPECT_LE(here, rayDistance(p + 1e-3 * this->Unit) + 1e-12);
            EXPECT_LE(here, rayDistance(p - 1e-3 * this->Unit) + 1e-12);
            ++checked;
        }
    }
    EXPECT_GT(checked, 150);
}

TEST_F(AxisPlacerTest, PointOnTheAxisProjectsBackUnderTheCursor)
{
    // Where the mouse is over the axis' image, the placed point is drawn under the mouse.
    for (double s : {-6.0, -2.5, 0.0, 1.0, 4.0})
    {
        const glm::dvec3 onAxis = this->Origin + s * this->Unit;
        const glm::dvec3 d = this->ToDisplay(onAxis);
        double display[2] = {d.x, d.y}, world[3];
        ASSERT_EQ(this->Placer->ComputeWorldPosition(this->Renderer, display, world, nullptr), 1);
        EXPECT_LE(glm::length(hairvtk::ToGlm(world) - onAxis), 1e-6) << "s = " << s;
    }
}

TEST_F(AxisPlacerTest, AxisAlongTheViewKeepsTheReferencePosition)
{
    this->Renderer->GetActiveCamera()->ParallelProjectionOn();
    this->Renderer->GetActiveCamera()->SetParallelScale(12.0);
    this->SetAxis({1.0, 1.0, 1.0}, {0.0, 0.0, 1.0});
    double display[2] = {150.0, 220.0}, world[3] = {0, 0, 0}, orient[9];
    double reference[3] = {1.0, 1.0, 2.5};
    EXPECT_EQ(this->Placer->ComputeWorldPosition(this->Renderer, display, world, orient), 0);
    ASSERT_EQ(this->Placer->ComputeWorldPosition(this->Renderer, display, reference, world, orient),
              1);
    for (int i = 0; i < 3; ++i)
    {
        EXPECT_EQ(world[i], reference[i]);
    }
    EXPECT_EQ(this->Placer->ValidateWorldPosition(world), 1);
}

TEST_F(AxisPlacerTest, ScreenPlanePutsThePointUnderTheCursorInThePlaneFacingTheCamera)
{
    // A free drag: anywhere on screen, the placed point lies in the plane through the axis
    // origin facing the camera and projects back exactly where the mouse is.
    this->Placer->ScreenPlaneOn();
    double dop[3];
    this->Renderer->GetActiveCamera()->GetDirectionOfProjection(dop);
    const glm::dvec3 normal = hairvtk::ToGlm(dop);
    int checked = 0;
    for (double x = 11.0; x < 400.0; x += 47.5)
    {
        for (double y = 5.0; y < 400.0; y += 43.25)
        {
            double display[2] = {x, y}, world[3], orient[9];
            ASSERT_EQ(this->Placer->ComputeWorldPosition(this->Renderer, display, world, orient),
                      1);
            const glm::dvec3 p = hairvtk::ToGlm(world);
            const double move = glm::length(p - this->Origin);
            EXPECT_LE(std::abs(glm::dot(p - this->Origin, normal)), 1e-9 * std::max(move, 1.0))
                << "at " << x << ", " << y;
            const glm::dvec3 back = this->ToDisplay(p);
            EXPECT_NEAR(back.x, x, 1e-6);
            EXPECT_NEAR(back.y, y, 1e-6);
            ++checked;
        }
    }
    EXPECT_GT(checked, 50);
    // Off again: back on the axis.
    this->Placer->ScreenPlaneOff();
    double display[2] = {123.0, 321.0}, world[3];
    ASSERT_EQ(this->Placer->ComputeWorldPosition(this->Renderer, display, world, nullptr), 1);
    EXPECT_LE(OffAxisDistance(hairvtk::ToGlm(world), this->Origin, this->Unit),
              1e-9 * std::max(glm::length(hairvtk::ToGlm(world) - this->Origin), 1.0));
}

TEST_F(AxisPlacerTest, ARayAlongThePlaneFindsNoPoint)
{
    // A plane seen edge-on: the ray never meets it.
    const double origin[3] = {0.0, 0.0, 5.0}, along[3] = {1.0, 0.0, 0.0}, normal[3] = {0, 0, 2};
    double world[3] = {7.0, 7.0, 7.0};
    EXPECT_FALSE(this->Placer->IntersectPlane(origin, along, normal, world));
    EXPECT_EQ(world[0], 7.0);
    const double down[3] = {0.0, 0.0, -1.0};
    ASSERT_TRUE(this->Placer->IntersectPlane(origin, down, normal, world));
    // The plane through the axis origin (2, 5, 6) with normal z: z = 6.
    EXPECT_DOUBLE_EQ(world[0], 0.0);
    EXPECT_DOUBLE_EQ(world[1], 0.0);
    EXPECT_DOUBLE_EQ(world[2], 6.0);
}

class HandleDragTest : public AxisPlacerTest
{
protected:
    void SetUp() override
    {
        AxisPlacerTest::SetUp();
        if (IsSkipped() || HasFatalFailure())
        {
            return;
        }
        this->Interactor = vtkSmartPointer<vtkRenderWindowInteractor>::New();
        this->Interactor->SetRenderWindow(this->Window);
        this->Representation = vtkSmartPointer<vtkPointHandleRepresentation3D>::New();
        this->Representation->SetPointPlacer(this->Placer);
        // The requested position is the mouse itself, not the focus moved by the mouse's motion
        // in the focal plane: the handle then sits exactly where the placer puts the cursor.
        this->Representation->SmoothMotionOff();
        this->Representation->SetHandleSize(40.0);
        double o[3];
        hairvtk::ToVtk(this->Origin, o);
        this->Representation->SetWorldPosition(o);
        this->Widget = vtkSmartPointer<vtkHandleWidget>::New();
        this->Widget->SetInteractor(this->Interactor);
        this->Widget->SetRepresentation(this->Representation);
        this->Widget->EnabledOn();
        this->Window->Render();
    }

    void Event(int x, int y, unsigned long event)
    {
        this->Interactor->SetEventInformation(x, y);
        this->Interactor->InvokeEvent(event);
    }

    glm::dvec3 HandlePosition() const
    {
        double p[3];
        this->Representation->GetWorldPosition(p);
        return hairvtk::ToGlm(p);
    }

    vtkSmartPointer<vtkRenderWindowInteractor> Interactor;
    vtkSmartPointer<vtkPointHandleRepresentation3D> Representation;
    vtkSmartPointer<vtkHandleWidget> Widget;
};

TEST_F(HandleDragTest, DragMovesTheHandleOnlyAlongTheAxis)
{
    const glm::dvec3 start = this->ToDisplay(this->Origin);
    const int x0 = static_cast<int>(std::lround(start.x));
    const int y0 = static_cast<int>(std::lround(start.y));
    this->Event(x0, y0, vtkCommand::MouseMoveEvent);
    this->Event(x0, y0, vtkCommand::LeftButtonPressEvent);
    ASSERT_EQ(this->Widget->GetWidgetState(), vtkHandleWidget::Active)
        << "the press at the handle did not grab it";

    // Count renders during the drag: the widget asks the interactor to render after each move.
    int renders = 0;
    auto counter = vtkSmartPointer<vtkCallbackCommand>::New();
    counter->SetClientData(&renders);
    counter->SetCallback(
        [](vtkObject*, unsigned long, void* data, void*) { ++*static_cast<int*>(data); });
    this->Window->AddObserver(vtkCommand::StartEvent, counter);

    // A wiggly path, mostly across the axis' image.
    double maxMove = 0.0;
    int x = x0, y = y0;
    std::chrono::duration<double, std::milli> total{0};
    int steps = 0;
    for (int k = 1; k <= 40; ++k)
    {
        x = x0 + 3 * k;
        y = y0 + ((k % 3) - 1) * 7 + k;
        const auto t0 = std::chrono::steady_clock::now();
        this->Event(x, y, vtkCommand::MouseMoveEvent);
        total += std::chrono::steady_clock::now() - t0;
        ++steps;
        const glm::dvec3 p = this->HandlePosition();
        const double move = glm::length(p - this->Origin);
        maxMove = std::max(maxMove, move);
        EXPECT_LE(OffAxisDistance(p, this->Origin, this->Unit), 1e-9 * std::max(move, 1e-6))
            << "step " << k;
    }
    this->Event(x, y, vtkCommand::LeftButtonReleaseEvent);
    std::cout << "[timing] handle drag step (mouse event to placed handle, " << renders
              << " renders in " << steps << " steps): " << total.count() / steps << " ms\n";
    RecordProperty("drag_step_ms", std::to_string(total.count() / steps));

    EXPECT_GT(maxMove, 1.0) << "the handle did not follow the mouse";
    // After the drag the handle is where the placer puts the last mouse position.
    double display[2] = {static_cast<double>(x), static_cast<double>(y)}, world[3];
    ASSERT_EQ(this->Placer->ComputeWorldPosition(this->Renderer, display, world, nullptr), 1);
    const glm::dvec3 end = this->HandlePosition();
    EXPECT_LE(glm::length(end - hairvtk::ToGlm(world)), 1e-9 * glm::length(end - this->Origin));
    EXPECT_LE(OffAxisDistance(end, this->Origin, this->Unit),
              1e-9 * glm::length(end - this->Origin));
    EXPECT_EQ(this->Widget->GetWidgetState(), vtkHandleWidget::Start);

    // A mouse move after the release does not move it.
    this->Event(x + 30, y - 30, vtkCommand::MouseMoveEvent);
    EXPECT_EQ(this->HandlePosition(), end);
}

TEST_F(HandleDragTest, NewAxisConstrainsTheNextDrag)
{
    // The application changes the active axis between drags: only SetAxis is needed.
    this->SetAxis(this->Origin, {0.0, -1.0, 2.0});
    const glm::dvec3 start = this->ToDisplay(this->Origin);
    const int x0 = static_cast<int>(std::lround(start.x));
    const int y0 = static_cast<int>(std::lround(start.y));
    this->Event(x0, y0, vtkCommand::LeftButtonPressEvent);
    ASSERT_EQ(this->Widget->GetWidgetState(), vtkHandleWidget::Active);
    // Without the per-move render: what the widget layer itself costs per drag step.
    this->Interactor->EnableRenderOff();
    std::chrono::duration<double, std::milli> total{0};
    for (int k = 1; k <= 20; ++k)
    {
        const auto t0 = std::chrono::steady_clock::now();
        this->Event(x0 - 2 * k, y0 - 5 * k, vtkCommand::MouseMoveEvent);
        total += std::chrono::steady_clock::now() - t0;
        const glm::dvec3 p = this->HandlePosition();
        EXPECT_LE(OffAxisDistance(p, this->Origin, this->Unit),
                  1e-9 * std::max(glm::length(p - this->Origin), 1e-6));
    }
    std::cout << "[timing] handle drag step without rendering: " << total.count() / 20 << " ms\n";
    RecordProperty("drag_step_no_render_ms", std::to_string(total.count() / 20));
    this->Event(x0 - 40, y0 - 100, vtkCommand::LeftButtonReleaseEvent);
    EXPECT_GT(glm::length(this->HandlePosition() - this->Origin), 1.0);
}

} // namespace
