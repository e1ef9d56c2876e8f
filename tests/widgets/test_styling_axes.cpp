// vtkHairStylingAxes: clicking an arrow's shaft picks that arrow and makes it active (red, the
// others yellow); the arrows follow the frame, and rotating the active arrow with libhair's
// rotate_about_axis keeps the frame orthonormal.

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtx/quaternion.hpp>
#include <gtest/gtest.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkMatrix4x4.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>

#include "libhair/helpers.h"
#include "hair/style/styling_frame.h"
#include "scene.h"
#include "vtkHairStylingAxes.h"

namespace {

using hair::StylingAxis;
using hairvtk::test::SceneTest;

constexpr std::array<StylingAxis, 3> AllAxes{StylingAxis::Tangent, StylingAxis::Normal,
                                             StylingAxis::Cross};

std::array<double, 3> Colour(vtkActor* actor)
{
    const double* c = actor->GetProperty()->GetColor();
    return {c[0], c[1], c[2]};
}

//! The world direction (unit) and start of an arrow actor, from its full matrix.
void ActorArrow(vtkActor* actor, glm::dvec3& start, glm::dvec3& direction, double& length)
{
    vtkMatrix4x4* m = actor->GetMatrix();
    double x[4] = {1, 0, 0, 0}, o[4] = {0, 0, 0, 1}, dx[4], wo[4];
    m->MultiplyPoint(x, dx);
    m->MultiplyPoint(o, wo);
    start = {wo[0], wo[1], wo[2]};
    const glm::dvec3 d(dx[0], dx[1], dx[2]);
    length = glm::length(d);
    direction = d / length;
}

double OrthonormalityError(const hair::StylingFrame& f)
{
    double e = 0.0;
    for (int i = 0; i < 3; ++i)
    {
        for (int j = 0; j < 3; ++j)
        {
            e = std::max(e, std::abs(glm::dot(f.axes[i], f.axes[j]) - (i == j ? 1.0 : 0.0)));
        }
    }
    return std::max(e, glm::length(glm::cross(f.axes[0], f.axes[1]) - f.axes[2]));
}

class StylingAxesTest : public SceneTest
{
protected:
    void SetUp() override
    {
        SceneTest::SetUp();
        if (IsSkipped() || HasFatalFailure())
        {
            return;
        }
        // A frame seen from the camera with all three arrows equally foreshortened: (1,1,1) of the
        // frame points at the viewer.
        const glm::dquat q =
            glm::rotation(glm::normalize(glm::dvec3(1, 1, 1)), glm::dvec3(0, 0, 1));
        for (int a = 0; a < 3; ++a)
        {
            glm::dvec3 e(0.0);
            e[a] = 1.0;
            this->Frame.axes[a] = q * e;
        }
        this->Axes = vtkSmartPointer<vtkHairStylingAxes>::New();
        this->Axes->SetRenderer(this->Renderer);
        this->Axes->SetFrame(this->Origin, this->Frame, this->Length);
        this->Window->Render();
    }

    //! Display position of the point `fraction` of the way along an arrow's shaft.
    glm::dvec3 OnShaft(StylingAxis axis, double fraction) const
    {
        const glm::dvec3 p = hairvtk::ToGlm(this->Origin) +
                             fraction * this->Length * this->Frame.axes[static_cast<int>(axis)];
        return this->ToDisplay(p);
    }

    void ExpectColours(StylingAxis active) const
    {
        for (StylingAxis a : AllAxes)
        {
            const std::array<double, 3> expected =
                a == active ? std::array<double, 3>{1, 0, 0} : std::array<double, 3>{1, 1, 0};
            EXPECT_EQ(Colour(this->Axes->GetArrowActor(a)), expected)
                << "axis " << static_cast<int>(a) << ", active " << static_cast<int>(active);
        }
    }

    double Origin[3] = {1.0, -0.5, 2.0};
    double Length = 6.0;
    hair::StylingFrame Frame;
    vtkSmartPointer<vtkHairStylingAxes> Axes;
};

TEST_F(StylingAxesTest, ActiveArrowIsRedTheOthersYellow)
{
    EXPECT_EQ(this->Axes->GetActiveAxis(), StylingAxis::Tangent);
    this->ExpectColours(StylingAxis::Tangent);
    for (StylingAxis a : {StylingAxis::Cross, StylingAxis::Normal, StylingAxis::Tangent})
    {
        this->Axes->SetActiveAxis(a);
        EXPECT_EQ(this->Axes->GetActiveAxis(), a);
        this->ExpectColours(a);
    }
}

TEST_F(StylingAxesTest, ClickingAYellowArrowPicksItAndMakesItActive)
{
    for (StylingAxis target : {StylingAxis::Normal, StylingAxis::Cross, StylingAxis::Tangent})
    {
        for (double fraction : {0.3, 0.5, 0.65})
        {
            const glm::dvec3 d = this->OnShaft(target, fraction);
            const auto picked = this->Axes->PickAxis(std::round(d.x), std::round(d.y));
            ASSERT_TRUE(picked.has_value())
                << "axis " << static_cast<int>(target) << " at " << fraction;
            EXPECT_EQ(*picked, target);
        }
    }

    // Through the interactor, as the application wires it: a press on a yellow arrow activates it.
    auto interactor = vtkSmartPointer<vtkRenderWindowInteractor>::New();
    interactor->SetRenderWindow(this->Window);
    auto observer = vtkSmartPointer<vtkCallbackCommand>::New();
    observer->SetClientData(this->Axes.Get());
    observer->SetCallback([](vtkObject* caller, unsigned long, void* data, void*) {
        auto* axes = static_cast<vtkHairStylingAxes*>(data);
        const int* pos = static_cast<vtkRenderWindowInteractor*>(caller)->GetEventPosition();
        if (const auto axis = axes->PickAxis(pos[0], pos[1]))
        {
            axes->SetActiveAxis(*axis);
        }
    });
    interactor->AddObserver(vtkCommand::LeftButtonPressEvent, observer);
    this->Axes->SetActiveAxis(StylingAxis::Tangent);
    for (StylingAxis target : {StylingAxis::Cross, StylingAxis::Normal})
    {
        const glm::dvec3 d = this->OnShaft(target, 0.5);
        interactor->SetEventInformation(static_cast<int>(std::lround(d.x)),
                                        static_cast<int>(std::lround(d.y)));
        interactor->InvokeEvent(vtkCommand::LeftButtonPressEvent);
        // A whole click: the interactor style grabs the mouse on a press until the release.
        interactor->InvokeEvent(vtkCommand::LeftButtonReleaseEvent);
        EXPECT_EQ(this->Axes->GetActiveAxis(), target);
        this->ExpectColours(target);
    }
}

TEST_F(StylingAxesTest, BackgroundAndHiddenArrowsPickNothing)
{
    EXPECT_FALSE(this->Axes->PickAxis(5, 5).has_value());
    // Between the arrows' images, away from the origin.
    const glm::dvec3 a = this->OnShaft(StylingAxis::Tangent, 0.8);
    const glm::dvec3 b = this->OnShaft(StylingAxis::Normal, 0.8);
    EXPECT_FALSE(this->Axes->PickAxis(0.5 * (a.x + b.x), 0.5 * (a.y + b.y)).has_value());

    const glm::dvec3 d = this->OnShaft(StylingAxis::Normal, 0.5);
    ASSERT_TRUE(this->Axes->PickAxis(d.x, d.y).has_value());
    this->Axes->SetVisibility(false);
    EXPECT_FALSE(this->Axes->GetVisibility());
    for (StylingAxis axis : AllAxes)
    {
        EXPECT_FALSE(this->Axes->GetArrowActor(axis)->GetVisibility());
    }
    EXPECT_FALSE(this->Axes->PickAxis(d.x, d.y).has_value());
    this->Axes->SetVisibility(true);
    EXPECT_TRUE(this->Axes->PickAxis(d.x, d.y).has_value());
}

//! The frame `base` turned by `rotation` in its own coordinates, as hair::styling_frame does.
hair::StylingFrame Turned(const hair::StylingFrame& base, const glm::dquat& rotation)
{
    const glm::dmat3 r = glm::mat3_cast(rotation);
    hair::StylingFrame out;
    for (int a = 0; a < 3; ++a)
    {
        out.axes[a] = r[a].x * base.axes[0] + r[a].y * base.axes[1] + r[a].z * base.axes[2];
    }
    return out;
}

TEST_F(StylingAxesTest, DraggingTheRedArrowTurnsItTowardsTheMouseAboutTheArrowFacingTheViewer)
{
    // Tangent at the camera (+z), normal up the screen, cross = tangent x normal to the left.
    hair::StylingFrame f;
    f.axes = {glm::dvec3(0, 0, 1), glm::dvec3(0, 1, 0), glm::dvec3(-1, 0, 0)};
    const double origin[3] = {0.0, 0.0, 0.0};
    this->Axes->SetFrame(origin, f, this->Length);
    this->Axes->SetActiveAxis(StylingAxis::Normal);
    ASSERT_EQ(this->Axes->GetTurnAxis(), StylingAxis::Tangent);

    const glm::dvec3 centre = this->ToDisplay(glm::dvec3(0.0));
    const glm::dvec3 up = this->ToDisplay(glm::dvec3(0, 4, 0));
    const double from[2] = {up.x, up.y};
    for (double degrees : {30.0, 90.0, -45.0, 170.0})
    {
        // The mouse swept `degrees` counter-clockwise on screen around the arrows' origin.
        const double a = degrees * M_PI / 180.0;
        const double dx = up.x - centre.x, dy = up.y - centre.y;
        const double to[2] = {centre.x + dx * std::cos(a) - dy * std::sin(a),
                              centre.y + dx * std::sin(a) + dy * std::cos(a)};
        const double angle = this->Axes->GetTurnAngle(StylingAxis::Tangent, from, to);
        EXPECT_NEAR(angle, a, 1e-9) << degrees;
        // Given to libhair, the red arrow points where the mouse is, the turn axis stays, and the
        // frame stays orthonormal.
        const hair::StylingFrame t =
            Turned(f, hair::rotate_about_axis(glm::dquat(1, 0, 0, 0), StylingAxis::Tangent, angle));
        EXPECT_NEAR(glm::length(t.axes[1] - glm::dvec3(-std::sin(a), std::cos(a), 0.0)), 0.0, 1e-9);
        EXPECT_NEAR(glm::length(t.axes[0] - f.axes[0]), 0.0, 1e-12);
        EXPECT_LT(OrthonormalityError(t), 1e-12);
    }

    // Seen from behind, the same screen sweep is the opposite turn about the same arrow.
    f.axes = {glm::dvec3(0, 0, -1), glm::dvec3(0, 1, 0), glm::dvec3(1, 0, 0)};
    this->Axes->SetFrame(origin, f, this->Length);
    ASSERT_EQ(this->Axes->GetTurnAxis(), StylingAxis::Tangent);
    const double left[2] = {centre.x - 50.0, centre.y};
    EXPECT_NEAR(this->Axes->GetTurnAngle(StylingAxis::Tangent, from, left), -M_PI / 2, 1e-9);
    // A position on the origin gives no turn.
    const double atCentre[2] = {centre.x, centre.y};
    EXPECT_EQ(this->Axes->GetTurnAngle(StylingAxis::Tangent, from, atCentre), 0.0);

    // With the cross arrow at the viewer and the normal active, the turn is about the cross one.
    f.axes = {glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1)};
    this->Axes->SetFrame(origin, f, this->Length);
    EXPECT_EQ(this->Axes->GetTurnAxis(), StylingAxis::Cross);
    // Hidden arrows have no turn axis.
    this->Axes->SetVisibility(false);
    EXPECT_FALSE(this->Axes->GetTurnAxis().has_value());
}

TEST(StylingAxesRotation, RotatingTheActiveArrowKeepsTheFrameOrthonormal)
{
    // No render window: the arrows' matrices are checked, not pixels.
    const hair::Head head = hair::test::make_sphere_head(3);
    const std::uint32_t root = head.scalp_triangles()[head.scalp_triangles().size() / 2];
    hair::Wisp wisp = hair::test::make_wisp(head, 1, {root}, 5);
    constexpr std::size_t index = 2;
    auto axes = vtkSmartPointer<vtkHairStylingAxes>::New();
    double origin[3];
    hairvtk::ToVtk(wisp.control_points[index].position, origin);

    StylingAxis active = StylingAxis::Tangent;
    hair::StylingFrame frame = hair::styling_frame(wisp, head, index);
    for (int step = 0; step < 500; ++step)
    {
        // Rotate the active arrow about one of the non-active ones (figure 5), by uneven angles.
        const StylingAxis about = AllAxes[(static_cast<int>(active) + 1 + step % 2) % 3];
        const double angle = 0.05 + 0.37 * std::sin(1.3 * step);
        glm::dquat& rotation = wisp.control_points[index].frame_rotation;
        rotation = hair::rotate_about_axis(rotation, about, angle);
        const hair::StylingFrame next = hair::styling_frame(wisp, head, index);

        ASSERT_LT(OrthonormalityError(next), 1e-12) << "step " << step;
        // The axis rotated about stays put, the active one turns by the angle about it.
        const glm::dvec3& fixed = frame.axis(about);
        EXPECT_LT(glm::length(next.axis(about) - fixed), 1e-12) << "step " << step;
        const glm::dvec3& before = frame.axis(active);
        const glm::dvec3& after = next.axis(active);
        const double turned =
            std::atan2(glm::dot(glm::cross(before, after), fixed), glm::dot(before, after));
        EXPECT_NEAR(turned, angle, 1e-12) << "step " << step;

        axes->SetFrame(origin, next, 2.5);
        for (StylingAxis a : AllAxes)
        {
            glm::dvec3 start, direction;
            double length = 0.0;
            ActorArrow(axes->GetArrowActor(a), start, direction, length);
            EXPECT_LT(glm::length(direction - next.axis(a)), 1e-12);
            EXPECT_LT(glm::length(start - wisp.control_points[index].position), 1e-12);
            EXPECT_NEAR(length, 2.5, 1e-12);
        }
        frame = next;
        if (step % 50 == 49)
        {
            active = AllAxes[(static_cast<int>(active) + 1) % 3];
            axes->SetActiveAxis(active);
        }
    }
}

} // namespace
