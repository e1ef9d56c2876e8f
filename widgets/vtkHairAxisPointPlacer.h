#pragma once

#include <vtkPointPlacer.h>

//! Constrains a handle to a line (the active styling axis through the control point): the
//! placed position is the point of the line nearest to the mouse ray, so the handle stays under
//! the cursor while it can only move along the axis. Use with vtkPointHandleRepresentation3D.
class vtkHairAxisPointPlacer : public vtkPointPlacer
{
public:
  static vtkHairAxisPointPlacer* New();
  vtkTypeMacro(vtkHairAxisPointPlacer, vtkPointPlacer);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  //! The line: a point on it and its direction (normalised internally).
  void SetAxis(const double origin[3], const double direction[3]);
  void GetAxis(double origin[3], double direction[3]) const;

  int ComputeWorldPosition(vtkRenderer* ren, double displayPos[2], double worldPos[3],
    double worldOrient[9]) override;
  int ComputeWorldPosition(vtkRenderer* ren, double displayPos[2], double refWorldPos[3],
    double worldPos[3], double worldOrient[9]) override;
  int ValidateWorldPosition(double worldPos[3]) override;
  int ValidateWorldPosition(double worldPos[3], double worldOrient[9]) override;

protected:
  vtkHairAxisPointPlacer();
  ~vtkHairAxisPointPlacer() override;

private:
  vtkHairAxisPointPlacer(const vtkHairAxisPointPlacer&) = delete;
  void operator=(const vtkHairAxisPointPlacer&) = delete;

  double Origin[3] = { 0, 0, 0 };
  double Direction[3] = { 1, 0, 0 };
};
