#pragma once
// Depth offsets for what the user must always see (shader replacements on an actor's vertex
// shader, VTK 9.1's vtkShaderProperty): only the depth a vertex is drawn at changes, never where
// it is on screen, so picking and the picture's layout stay as they were.

class vtkActor;
class vtkCamera;

namespace hairvtk {

//! Draws `actor` in front of everything else of its renderer, whatever the order: its depths are
//! squeezed into the nearest 1/2000 of the depth range, keeping their order among themselves
//! (the styling arrows, the selected control point).
void DrawInFrontOfAll(vtkActor* actor);

//! Draws `actor` (lines or points, unlit: lighting is turned off) as if each vertex were up to
//! a set distance nearer the eye along its line of sight (SetEyeBias), at most half way, so that
//! it wins the depth test against what lies just in front of it but not against what is far in
//! front (the key strands over the hair around them, behind the head).
void InstallEyeBias(vtkActor* actor);
//! The distance (world units) for this frame, with the camera's clipping range of this frame.
void SetEyeBias(vtkActor* actor, vtkCamera* camera, double distance);

} // namespace hairvtk
