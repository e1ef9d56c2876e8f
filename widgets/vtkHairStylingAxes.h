#pragma once

#include <array>
#include <optional>

#include <vtkObject.h>
#include <vtkSmartPointer.h>

#include "libhair/styling_frame.h"

class vtkActor;
class vtkPropPicker;
class vtkRenderer;

//! The three styling arrows at a control point (figure 4 of the paper): tangent, scalp normal and
//! their cross product, the active one red and the others yellow. Click an arrow to make it
//! active (PickAxis); the frame itself comes from libhair (hair::styling_frame).
class vtkHairStylingAxes : public vtkObject
{
public:
  static vtkHairStylingAxes* New();
  vtkTypeMacro(vtkHairStylingAxes, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  //! Adds/removes the three arrow actors.
  void SetRenderer(vtkRenderer* renderer);
  //! Places the arrows at `origin` along the frame's axes, `length` long (world units).
  void SetFrame(const double origin[3], const hair::StylingFrame& frame, double length);
  void SetActiveAxis(hair::StylingAxis axis);
  hair::StylingAxis GetActiveAxis() const { return this->ActiveAxis; }
  void SetVisibility(bool visible);

  //! The arrow under the display position, if any.
  std::optional<hair::StylingAxis> PickAxis(double displayX, double displayY);
  //! The actor of an arrow (tests check colours and pick positions through it).
  vtkActor* GetArrowActor(hair::StylingAxis axis) const;

protected:
  vtkHairStylingAxes();
  ~vtkHairStylingAxes() override;

private:
  vtkHairStylingAxes(const vtkHairStylingAxes&) = delete;
  void operator=(const vtkHairStylingAxes&) = delete;
  void UpdateColours();

  std::array<vtkSmartPointer<vtkActor>, 3> Arrows;
  vtkSmartPointer<vtkPropPicker> Picker;
  vtkRenderer* Renderer = nullptr;
  hair::StylingAxis ActiveAxis = hair::StylingAxis::Tangent;
};
