#include "vtkHairAxisPointPlacer.h"

#include <cmath>

#include <vtkCamera.h>
#include <vtkMath.h>
#include <vtkObjectFactory.h>
#include <vtkRenderer.h>

vtkStandardNewMacro(vtkHairAxisPointPlacer);

vtkHairAxisPointPlacer::vtkHairAxisPointPlacer() = default;
vtkHairAxisPointPlacer::~vtkHairAxisPointPlacer() = default;

void vtkHairAxisPointPlacer::SetAxis(const double origin[3], const double direction[3])
{
    double d[3] = {direction[0], direction[1], direction[2]};
    const double length = vtkMath::Normalize(d);
    for (int i = 0; i < 3; ++i)
    {
        this->Origin[i] = origin[i];
        if (length > 0.0 && std::isfinite(length))
        {
            this->Direction[i] = d[i];
        }
    }
    this->Modified();
}

void vtkHairAxisPointPlacer::GetAxis(double origin[3], double direction[3]) const
{
    for (int i = 0; i < 3; ++i)
    {
        origin[i] = this->Origin[i];
        direction[i] = this->Direction[i];
    }
}

bool vtkHairAxisPointPlacer::ComputeDisplayRay(vtkRenderer* ren, const double displayPos[2],
                                               double rayOrigin[3], double rayDirection[3])
{
    if (!ren)
    {
        return false;
    }
    double ends[2][3];
    for (int e = 0; e < 2; ++e)
    {
        ren->SetDisplayPoint(displayPos[0], displayPos[1], static_cast<double>(e));
        ren->DisplayToWorld();
        double w[4];
        ren->GetWorldPoint(w);
        if (w[3] == 0.0)
        {
            return false;
        }
        for (int i = 0; i < 3; ++i)
        {
            ends[e][i] = w[i] / w[3];
        }
    }
    for (int i = 0; i < 3; ++i)
    {
        rayOrigin[i] = ends[0][i];
        rayDirection[i] = ends[1][i] - ends[0][i];
    }
    const double length = vtkMath::Normalize(rayDirection);
    return length > 0.0 && std::isfinite(length);
}

bool vtkHairAxisPointPlacer::ClosestPointToRay(const double rayOrigin[3],
                                               const double rayDirection[3],
                                               double worldPos[3]) const
{
    // Closest points of the lines O + s u (axis, |u| = 1) and P + t d: with w = O - P,
    // b = u.d, c = d.d, e = u.w, f = d.w, s = (b f - c e) / (c - b^2).
    const double* u = this->Direction;
    const double w[3] = {this->Origin[0] - rayOrigin[0], this->Origin[1] - rayOrigin[1],
                         this->Origin[2] - rayOrigin[2]};
    const double b = vtkMath::Dot(u, rayDirection);
    const double c = vtkMath::Dot(rayDirection, rayDirection);
    const double e = vtkMath::Dot(u, w);
    const double f = vtkMath::Dot(rayDirection, w);
    const double denominator = c - b * b; // = c sin^2(angle between the lines)
    if (!(denominator > 1e-12 * c))
    {
        return false;
    }
    const double s = (b * f - c * e) / denominator;
    for (int i = 0; i < 3; ++i)
    {
        worldPos[i] = this->Origin[i] + s * u[i];
    }
    return true;
}

bool vtkHairAxisPointPlacer::IntersectPlane(const double rayOrigin[3], const double rayDirection[3],
                                            const double planeNormal[3], double worldPos[3]) const
{
    // O + t d on the plane (X - C).n = 0: t = (C - O).n / d.n.
    const double dn = vtkMath::Dot(rayDirection, planeNormal);
    const double scale = vtkMath::Norm(rayDirection) * vtkMath::Norm(planeNormal);
    if (!(std::abs(dn) > 1e-12 * scale))
    {
        return false;
    }
    const double w[3] = {this->Origin[0] - rayOrigin[0], this->Origin[1] - rayOrigin[1],
                         this->Origin[2] - rayOrigin[2]};
    const double t = vtkMath::Dot(w, planeNormal) / dn;
    for (int i = 0; i < 3; ++i)
    {
        worldPos[i] = rayOrigin[i] + t * rayDirection[i];
    }
    return true;
}

int vtkHairAxisPointPlacer::ComputeWorldPosition(vtkRenderer* ren, double displayPos[2],
                                                 double worldPos[3], double worldOrient[9])
{
    double rayOrigin[3], rayDirection[3];
    if (!ComputeDisplayRay(ren, displayPos, rayOrigin, rayDirection))
    {
        return 0;
    }
    if (this->ScreenPlane)
    {
        double normal[3];
        ren->GetActiveCamera()->GetDirectionOfProjection(normal);
        if (!this->IntersectPlane(rayOrigin, rayDirection, normal, worldPos))
        {
            return 0;
        }
    }
    else if (!this->ClosestPointToRay(rayOrigin, rayDirection, worldPos))
    {
        return 0;
    }
    if (worldOrient)
    {
        // Identity: the handle has no orientation of its own.
        for (int i = 0; i < 9; ++i)
        {
            worldOrient[i] = (i % 4 == 0) ? 1.0 : 0.0;
        }
    }
    return 1;
}

int vtkHairAxisPointPlacer::ComputeWorldPosition(vtkRenderer* ren, double displayPos[2],
                                                 double refWorldPos[3], double worldPos[3],
                                                 double worldOrient[9])
{
    if (this->ComputeWorldPosition(ren, displayPos, worldPos, worldOrient))
    {
        return 1;
    }
    if (!ren || !refWorldPos)
    {
        return 0;
    }
    for (int i = 0; i < 3; ++i)
    {
        worldPos[i] = refWorldPos[i];
    }
    if (worldOrient)
    {
        for (int i = 0; i < 9; ++i)
        {
            worldOrient[i] = (i % 4 == 0) ? 1.0 : 0.0;
        }
    }
    return 1;
}

int vtkHairAxisPointPlacer::ValidateWorldPosition(double*)
{
    return 1;
}

int vtkHairAxisPointPlacer::ValidateWorldPosition(double*, double*)
{
    return 1;
}

void vtkHairAxisPointPlacer::PrintSelf(ostream& os, vtkIndent indent)
{
    this->Superclass::PrintSelf(os, indent);
    os << indent << "Origin: (" << this->Origin[0] << ", " << this->Origin[1] << ", "
       << this->Origin[2] << ")\n";
    os << indent << "Direction: (" << this->Direction[0] << ", " << this->Direction[1] << ", "
       << this->Direction[2] << ")\n";
    os << indent << "ScreenPlane: " << (this->ScreenPlane ? "On" : "Off") << "\n";
}
