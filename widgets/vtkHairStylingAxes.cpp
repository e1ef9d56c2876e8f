#include "vtkHairStylingAxes.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include <vtkActor.h>
#include <vtkArrowSource.h>
#include <vtkCamera.h>
#include <vtkCellPicker.h>
#include <vtkInteractorObserver.h>
#include <vtkMatrix4x4.h>
#include <vtkObjectFactory.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

vtkStandardNewMacro(vtkHairStylingAxes);

namespace {
int Index(hair::StylingAxis axis)
{
    return static_cast<int>(axis);
}
} // namespace

vtkHairStylingAxes::vtkHairStylingAxes()
    : Source(vtkSmartPointer<vtkArrowSource>::New()), Picker(vtkSmartPointer<vtkCellPicker>::New())
{
    this->Source->SetTipResolution(24);
    this->Source->SetShaftResolution(16);
    this->Source->SetTipLength(0.25);
    this->Source->SetTipRadius(0.08);
    this->Source->SetShaftRadius(0.03);

    this->Picker->SetTolerance(1e-6);
    this->Picker->PickFromListOn();
    for (auto& arrow : this->Arrows)
    {
        auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
        mapper->SetInputConnection(this->Source->GetOutputPort());
        arrow = vtkSmartPointer<vtkActor>::New();
        arrow->SetMapper(mapper);
        // Flat, bright colours: the arrows must read as red/yellow whatever the lighting.
        arrow->GetProperty()->SetAmbient(0.4);
        arrow->GetProperty()->SetDiffuse(0.6);
        arrow->GetProperty()->SetSpecular(0.0);
        this->Picker->AddPickList(arrow);
    }
    this->SetFrame(this->Origin, this->Frame, this->Length);
    this->UpdateColours();
}

vtkHairStylingAxes::~vtkHairStylingAxes()
{
    this->SetRenderer(nullptr);
}

void vtkHairStylingAxes::SetRenderer(vtkRenderer* renderer)
{
    if (renderer == this->Renderer)
    {
        return;
    }
    if (vtkRenderer* previous = this->Renderer)
    {
        for (auto& arrow : this->Arrows)
        {
            previous->RemoveActor(arrow);
        }
    }
    this->Renderer = renderer;
    if (renderer)
    {
        for (auto& arrow : this->Arrows)
        {
            renderer->AddActor(arrow);
        }
    }
    this->Modified();
}

void vtkHairStylingAxes::SetFrame(const double origin[3], const hair::StylingFrame& frame,
                                  double length)
{
    this->Frame = frame;
    this->Length = length;
    for (int i = 0; i < 3; ++i)
    {
        this->Origin[i] = origin[i];
    }
    for (int a = 0; a < 3; ++a)
    {
        // Columns: the arrow's x along axis a, its y and z along the next two axes in cyclic order
        // (right-handed, so the arrow is not mirrored), all scaled by the length.
        const glm::dvec3& x = frame.axes[static_cast<std::size_t>(a)];
        const glm::dvec3& y = frame.axes[static_cast<std::size_t>((a + 1) % 3)];
        const glm::dvec3& z = frame.axes[static_cast<std::size_t>((a + 2) % 3)];
        auto m = vtkSmartPointer<vtkMatrix4x4>::New();
        for (int r = 0; r < 3; ++r)
        {
            m->SetElement(r, 0, length * x[r]);
            m->SetElement(r, 1, length * y[r]);
            m->SetElement(r, 2, length * z[r]);
            m->SetElement(r, 3, origin[r]);
        }
        this->Arrows[static_cast<std::size_t>(a)]->SetUserMatrix(m);
    }
    this->Modified();
}

void vtkHairStylingAxes::GetOrigin(double origin[3]) const
{
    for (int i = 0; i < 3; ++i)
    {
        origin[i] = this->Origin[i];
    }
}

void vtkHairStylingAxes::SetActiveAxis(hair::StylingAxis axis)
{
    this->ActiveAxis = axis;
    this->UpdateColours();
    this->Modified();
}

void vtkHairStylingAxes::SetVisibility(bool visible)
{
    this->Visible = visible;
    for (auto& arrow : this->Arrows)
    {
        arrow->SetVisibility(visible);
    }
    this->Modified();
}

std::optional<hair::StylingAxis> vtkHairStylingAxes::PickAxis(double displayX, double displayY)
{
    vtkRenderer* renderer = this->Renderer;
    if (!renderer || !this->Visible || !this->Picker->Pick(displayX, displayY, 0.0, renderer))
    {
        return std::nullopt;
    }
    vtkActor* picked = this->Picker->GetActor();
    for (int a = 0; a < 3; ++a)
    {
        if (picked == this->Arrows[static_cast<std::size_t>(a)])
        {
            return static_cast<hair::StylingAxis>(a);
        }
    }
    return std::nullopt;
}

std::optional<hair::StylingAxis> vtkHairStylingAxes::GetTurnAxis() const
{
    vtkRenderer* renderer = this->Renderer;
    if (!renderer || !this->Visible || !renderer->GetActiveCamera())
    {
        return std::nullopt;
    }
    double eye[3];
    renderer->GetActiveCamera()->GetPosition(eye);
    const glm::dvec3 sight = glm::dvec3(this->Origin[0], this->Origin[1], this->Origin[2]) -
                             glm::dvec3(eye[0], eye[1], eye[2]);
    const int active = Index(this->ActiveAxis);
    const auto first = static_cast<hair::StylingAxis>((active + 1) % 3);
    const auto second = static_cast<hair::StylingAxis>((active + 2) % 3);
    const double a =
        std::abs(glm::dot(this->Frame.axes[static_cast<std::size_t>(Index(first))], sight));
    const double b =
        std::abs(glm::dot(this->Frame.axes[static_cast<std::size_t>(Index(second))], sight));
    return a >= b ? first : second;
}

double vtkHairStylingAxes::GetTurnAngle(hair::StylingAxis about, const double from[2],
                                        const double to[2]) const
{
    vtkRenderer* renderer = this->Renderer;
    if (!renderer || !renderer->GetActiveCamera())
    {
        return 0.0;
    }
    double centre[3];
    vtkInteractorObserver::ComputeWorldToDisplay(renderer, this->Origin[0], this->Origin[1],
                                                 this->Origin[2], centre);
    const glm::dvec2 u(from[0] - centre[0], from[1] - centre[1]);
    const glm::dvec2 v(to[0] - centre[0], to[1] - centre[1]);
    if (glm::dot(u, u) == 0.0 || glm::dot(v, v) == 0.0)
    {
        return 0.0;
    }
    // Display y is up, so a positive atan2 is counter-clockwise on screen: a right-handed turn
    // about an axis that points at the viewer.
    const double screen = std::atan2(u.x * v.y - u.y * v.x, glm::dot(u, v));
    double eye[3];
    renderer->GetActiveCamera()->GetPosition(eye);
    const glm::dvec3 towardViewer = glm::dvec3(eye[0], eye[1], eye[2]) -
                                    glm::dvec3(this->Origin[0], this->Origin[1], this->Origin[2]);
    const glm::dvec3& b = this->Frame.axes[static_cast<std::size_t>(Index(about))];
    return glm::dot(b, towardViewer) >= 0.0 ? screen : -screen;
}

vtkActor* vtkHairStylingAxes::GetArrowActor(hair::StylingAxis axis) const
{
    const int a = Index(axis);
    return (a >= 0 && a < 3) ? this->Arrows[static_cast<std::size_t>(a)].Get() : nullptr;
}

void vtkHairStylingAxes::UpdateColours()
{
    for (int a = 0; a < 3; ++a)
    {
        const auto& c = (a == Index(this->ActiveAxis)) ? ActiveColour : InactiveColour;
        this->Arrows[static_cast<std::size_t>(a)]->GetProperty()->SetColor(c[0], c[1], c[2]);
    }
}

void vtkHairStylingAxes::PrintSelf(ostream& os, vtkIndent indent)
{
    this->Superclass::PrintSelf(os, indent);
    os << indent << "Origin: (" << this->Origin[0] << ", " << this->Origin[1] << ", "
       << this->Origin[2] << ")\n";
    os << indent << "Length: " << this->Length << "\n";
    static const char* names[3] = {"Tangent", "Normal", "Cross"};
    for (int a = 0; a < 3; ++a)
    {
        const glm::dvec3& v = this->Frame.axes[static_cast<std::size_t>(a)];
        os << indent << names[a] << ": (" << v.x << ", " << v.y << ", " << v.z << ")\n";
    }
    os << indent << "ActiveAxis: " << names[Index(this->ActiveAxis)] << "\n";
    os << indent << "Visible: " << this->Visible << "\n";
    os << indent << "Renderer: " << static_cast<vtkRenderer*>(this->Renderer) << "\n";
}
