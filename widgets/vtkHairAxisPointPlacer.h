#pragma once

#include <vtkPointPlacer.h>

class vtkRenderer;

//! Constrains a handle to a line (the active styling axis through the control point): the
//! placed position is the point of the line nearest to the mouse ray, so the handle stays under
//! the cursor while it can only move along the axis. Use with vtkPointHandleRepresentation3D
//! (SetPointPlacer); vtkSphereHandleRepresentation ignores placers in VTK 9.1. Turn the
//! representation's SmoothMotion off: with it on, the display position handed to the placer is
//! the handle moved by the mouse's motion in the focal plane, not the mouse, so the handle lags
//! behind the cursor (it still stays on the axis). Leave the representation unconstrained
//! (ConstrainedOff, the default): its own axis constraint bypasses the placer.
//!
//! The mouse ray is the line through the display point at the near and far clipping planes
//! (display z = 0 and 1), so it works for perspective and parallel projection alike. When the
//! ray is parallel to the axis (the axis points at the viewer) no point is nearest: the version
//! with a reference position keeps that position, the other one fails (returns 0), which makes
//! the handle representation keep its position.
//!
//! With ScreenPlane on (a free drag) the handle moves instead in the plane through the axis
//! origin facing the camera (normal: the camera's direction of projection): the placed position
//! is where the mouse ray meets that plane, so the handle stays exactly under the cursor. It
//! fails the same way when the ray runs within 1e-12 of parallel to the plane.
class vtkHairAxisPointPlacer : public vtkPointPlacer
{
public:
    static vtkHairAxisPointPlacer* New();
    vtkTypeMacro(vtkHairAxisPointPlacer, vtkPointPlacer) void PrintSelf(ostream& os,
                                                                        vtkIndent indent) override;

    //! The line: a point on it and its direction (normalised internally; a zero direction is
    //! ignored and the previous one kept).
    void SetAxis(const double origin[3], const double direction[3]);
    void GetAxis(double origin[3], double direction[3]) const;

    //! Free drag: the plane through the axis origin facing the camera instead of the axis.
    vtkSetMacro(ScreenPlane, bool);
    vtkGetMacro(ScreenPlane, bool);
    vtkBooleanMacro(ScreenPlane, bool);

    //! The point where the line through `rayOrigin` along `rayDirection` meets the plane through
    //! the axis origin with normal `planeNormal` (need not be unit). Returns false (leaving
    //! `worldPos` untouched) when they are parallel to within 1e-12.
    bool IntersectPlane(const double rayOrigin[3], const double rayDirection[3],
                        const double planeNormal[3], double worldPos[3]) const;

    //! The mouse ray at a display position: a point on it (at the near plane) and its unit
    //! direction, away from the viewer. Returns false without a renderer or for a degenerate ray.
    static bool ComputeDisplayRay(vtkRenderer* ren, const double displayPos[2], double rayOrigin[3],
                                  double rayDirection[3]);

    //! The point of the axis nearest to the line through `rayOrigin` along `rayDirection`.
    //! Returns false (leaving `worldPos` untouched) when the two are parallel to within 1e-12.
    bool ClosestPointToRay(const double rayOrigin[3], const double rayDirection[3],
                           double worldPos[3]) const;

    int ComputeWorldPosition(vtkRenderer* ren, double displayPos[2], double worldPos[3],
                             double worldOrient[9]) override;
    int ComputeWorldPosition(vtkRenderer* ren, double displayPos[2], double refWorldPos[3],
                             double worldPos[3], double worldOrient[9]) override;
    //! Always 1: the representation's SetWorldPosition goes through these, and the application
    //! may put the handle on a control point before it sets the axis through it.
    int ValidateWorldPosition(double worldPos[3]) override;
    int ValidateWorldPosition(double worldPos[3], double worldOrient[9]) override;

protected:
    vtkHairAxisPointPlacer();
    ~vtkHairAxisPointPlacer() override;

private:
    vtkHairAxisPointPlacer(const vtkHairAxisPointPlacer&) = delete;
    void operator=(const vtkHairAxisPointPlacer&) = delete;

    double Origin[3] = {0, 0, 0};
    double Direction[3] = {1, 0, 0};
    bool ScreenPlane = false;
};
