#pragma once

#include <array>
#include <optional>

#include <vtkObject.h>
#include <vtkSmartPointer.h>
#include <vtkWeakPointer.h>

#include "hair/style/styling_frame.h"

class vtkActor;
class vtkArrowSource;
class vtkCellPicker;
class vtkRenderer;

//! The three styling arrows at a control point (figure 4 of the paper): tangent, scalp normal and
//! their cross product, the active one red and the others yellow. Click an arrow to make it
//! active (PickAxis); the frame itself comes from libhair (hair::styling_frame).
//!
//! Each arrow is one vtkArrowSource (from 0 to 1 along x) placed by its actor's user matrix: the
//! arrow's x goes along its frame axis, scaled by `length`, starting at the origin. Picking is
//! geometric (a vtkCellPicker limited to the three arrows), so it needs no extra render pass.
class vtkHairStylingAxes : public vtkObject
{
public:
    static vtkHairStylingAxes* New();
    vtkTypeMacro(vtkHairStylingAxes, vtkObject) void PrintSelf(ostream& os,
                                                               vtkIndent indent) override;

    //! Adds the three arrow actors to `renderer` (and removes them from the previous one). A weak
    //! reference.
    void SetRenderer(vtkRenderer* renderer);
    //! Places the arrows at `origin` along the frame's axes, `length` long (world units).
    void SetFrame(const double origin[3], const hair::StylingFrame& frame, double length);
    const hair::StylingFrame& GetFrame() const { return this->Frame; }
    void GetOrigin(double origin[3]) const;
    double GetLength() const { return this->Length; }

    void SetActiveAxis(hair::StylingAxis axis);
    hair::StylingAxis GetActiveAxis() const { return this->ActiveAxis; }
    void SetVisibility(bool visible);
    bool GetVisibility() const { return this->Visible; }

    //! The arrow under the display position, if any (nothing while hidden).
    std::optional<hair::StylingAxis> PickAxis(double displayX, double displayY);
    //! Turning the active arrow by drag (figure 5): the non-active arrow it turns about is the one
    //! that points most nearly along the line of sight from the renderer's camera to the origin,
    //! so that the active arrow sweeps across the screen. Nothing while hidden or without a
    //! renderer.
    std::optional<hair::StylingAxis> GetTurnAxis() const;
    //! The angle (radians, right-handed about the arrow `about`, normally GetTurnAxis() at the
    //! drag's start: turning about it leaves it where it is) of a drag from display position
    //! `from` to `to`: the signed angle between the two directions from the origin's display
    //! position, negated when `about` points away from the viewer. In (-pi, pi]; 0 when either
    //! position is on the origin, or without a renderer.
    double GetTurnAngle(hair::StylingAxis about, const double from[2], const double to[2]) const;

    //! The actor of an arrow (tests check colours and pick positions through it).
    vtkActor* GetArrowActor(hair::StylingAxis axis) const;

    //! Arrow colours, RGB in [0, 1].
    static constexpr std::array<double, 3> ActiveColour{1.0, 0.0, 0.0};
    static constexpr std::array<double, 3> InactiveColour{1.0, 1.0, 0.0};

protected:
    vtkHairStylingAxes();
    ~vtkHairStylingAxes() override;

private:
    vtkHairStylingAxes(const vtkHairStylingAxes&) = delete;
    void operator=(const vtkHairStylingAxes&) = delete;
    void UpdateColours();

    std::array<vtkSmartPointer<vtkActor>, 3> Arrows;
    vtkSmartPointer<vtkArrowSource> Source;
    vtkSmartPointer<vtkCellPicker> Picker;
    vtkWeakPointer<vtkRenderer> Renderer;
    hair::StylingAxis ActiveAxis = hair::StylingAxis::Tangent;
    hair::StylingFrame Frame{{glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1)}};
    double Origin[3] = {0, 0, 0};
    double Length = 1.0;
    bool Visible = true;
};
