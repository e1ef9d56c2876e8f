#pragma once
// A known scene for widget tests: a 400 x 400 off-screen render window, a fixed perspective
// camera on +Z looking at the origin (heads face +Z), and the sphere head of libhair's tests.

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <gtest/gtest.h>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include "hair/head/head.h"
#include "libhair/helpers.h"
#include "vtkHairConversions.h"

namespace hairvtk::test {

inline constexpr int WindowSize = 400;

//! True when an X display is there; render windows abort the process without one.
inline bool HaveDisplay()
{
    const char* display = std::getenv("DISPLAY");
    return display && *display;
}

//! True on a CI runner (CI=true, as GitHub Actions, GitLab CI and most services set it): there a
//! missing display is a broken runner, and skipping would hide it.
inline bool OnCi()
{
    const char* ci = std::getenv("CI");
    return ci && (std::strcmp(ci, "true") == 0 || std::strcmp(ci, "1") == 0);
}

class SceneTest : public ::testing::Test
{
protected:
    void SetUp() override
    {
        if (!HaveDisplay() && OnCi())
        {
            GTEST_FAIL() << "CI=true, so the window tests must run, but DISPLAY is unset: VTK "
                            "render windows need an X server (run under xvfb-run -a -s "
                            "\"-screen 0 1280x1024x24\")";
        }
        if (!HaveDisplay())
        {
            GTEST_SKIP() << "DISPLAY is unset: VTK render windows need an X server "
                            "(run under xvfb-run -a -s \"-screen 0 1280x1024x24\")";
        }
        this->Window = vtkSmartPointer<vtkRenderWindow>::New();
        this->Window->SetOffScreenRendering(1);
        this->Window->SetSize(WindowSize, WindowSize);
        this->Renderer = vtkSmartPointer<vtkRenderer>::New();
        this->Renderer->SetBackground(0.1, 0.1, 0.12);
        this->Window->AddRenderer(this->Renderer);
        vtkCamera* camera = this->Renderer->GetActiveCamera();
        camera->SetPosition(0.0, 0.0, 40.0);
        camera->SetFocalPoint(0.0, 0.0, 0.0);
        camera->SetViewUp(0.0, 1.0, 0.0);
        camera->SetViewAngle(30.0);
        camera->SetClippingRange(10.0, 80.0);
    }

    //! The sphere head (radius 9, scalp = centroid y > 2) as an actor in the scene.
    void AddHead(int levels = 3)
    {
        this->Head = std::make_unique<hair::Head>(hair::test::make_sphere_head(levels));
        this->HeadData = MakeHeadPolyData(*this->Head);
        auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
        mapper->SetInputData(this->HeadData);
        mapper->SetScalarModeToUseCellData();
        this->HeadActor = vtkSmartPointer<vtkActor>::New();
        this->HeadActor->SetMapper(mapper);
        this->Renderer->AddActor(this->HeadActor);
    }

    //! World to VTK display coordinates (origin bottom-left, pixels).
    glm::dvec3 ToDisplay(const glm::dvec3& p) const
    {
        this->Renderer->SetWorldPoint(p.x, p.y, p.z, 1.0);
        this->Renderer->WorldToDisplay();
        double d[3];
        this->Renderer->GetDisplayPoint(d);
        return {d[0], d[1], d[2]};
    }

    //! The triangle of the head whose centroid direction is nearest to `direction`, among
    //! scalp (`scalp` true) or non-scalp triangles.
    std::uint32_t TriangleTowards(const glm::dvec3& direction, bool scalp) const
    {
        const hair::TriangleMesh& mesh = this->Head->mesh();
        const glm::dvec3 d = glm::normalize(direction);
        std::uint32_t best = 0;
        double bestDot = -2.0;
        for (std::uint32_t t = 0; t < mesh.triangle_count(); ++t)
        {
            if (this->Head->is_scalp(t) != scalp)
            {
                continue;
            }
            const double dot = glm::dot(glm::normalize(hair::triangle_centroid(mesh, t)), d);
            if (dot > bestDot)
            {
                bestDot = dot;
                best = t;
            }
        }
        return best;
    }

    vtkSmartPointer<vtkRenderWindow> Window;
    vtkSmartPointer<vtkRenderer> Renderer;
    std::unique_ptr<hair::Head> Head;
    vtkSmartPointer<vtkPolyData> HeadData;
    vtkSmartPointer<vtkActor> HeadActor;
};

} // namespace hairvtk::test
