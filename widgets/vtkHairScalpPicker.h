#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>
#include <vtkObject.h>
#include <vtkSmartPointer.h>

#include "libhair/head.h"

class vtkActor;
class vtkCellPicker;
class vtkRenderer;

//! Picks scalp triangles of a head actor at display positions (VTK display coordinates, origin
//! bottom-left). Only scalp triangles are ever returned; a pick that hits nothing, or hits the
//! face, returns nothing.
class vtkHairScalpPicker : public vtkObject
{
public:
  static vtkHairScalpPicker* New();
  vtkTypeMacro(vtkHairScalpPicker, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  //! The head the actor shows (cell i = triangle i). Not owned; must outlive the picker.
  void SetHead(const hair::Head* head);
  void SetHeadActor(vtkActor* actor);
  void SetRenderer(vtkRenderer* renderer);

  //! The scalp triangle under the display position, and the picked world point.
  struct Hit
  {
    std::uint32_t triangle;
    glm::dvec3 position;
  };
  std::optional<Hit> Pick(double displayX, double displayY);

  //! Scalp triangles whose centroid lies within `radius` (head units) of the picked point: the
  //! brush. Empty when the pick misses the scalp.
  std::vector<std::uint32_t> PickBrush(double displayX, double displayY, double radius);

protected:
  vtkHairScalpPicker();
  ~vtkHairScalpPicker() override;

private:
  vtkHairScalpPicker(const vtkHairScalpPicker&) = delete;
  void operator=(const vtkHairScalpPicker&) = delete;

  const hair::Head* Head = nullptr;
  vtkActor* HeadActor = nullptr;
  vtkRenderer* Renderer = nullptr;
  vtkSmartPointer<vtkCellPicker> CellPicker;
};
