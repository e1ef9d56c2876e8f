#include "vtkHairScalpPicker.h"

#include <algorithm>

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkCellPicker.h>
#include <vtkDataSet.h>
#include <vtkMapper.h>
#include <vtkObjectFactory.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkRenderer.h>
#include <vtkStaticCellLocator.h>

#include "hair/geometry/mesh.h"

vtkStandardNewMacro(vtkHairScalpPicker);

vtkHairScalpPicker::vtkHairScalpPicker() : CellPicker(vtkSmartPointer<vtkCellPicker>::New())
{
    // Triangles are intersected exactly; the tolerance only matters for lines and points, which
    // the head has none of.
    this->CellPicker->SetTolerance(1e-6);
    this->CellPicker->PickFromListOn();
}

vtkHairScalpPicker::~vtkHairScalpPicker() = default;

void vtkHairScalpPicker::SetHead(const hair::Head* head)
{
    this->Head = head;
    this->Modified();
}

void vtkHairScalpPicker::SetHeadActor(vtkActor* actor)
{
    this->HeadActor = actor;
    this->CellPicker->InitializePickList();
    if (actor)
    {
        this->CellPicker->AddPickList(actor);
    }
    this->Modified();
}

void vtkHairScalpPicker::SetRenderer(vtkRenderer* renderer)
{
    this->Renderer = renderer;
    this->Modified();
}

void vtkHairScalpPicker::UpdateLocator(vtkDataSet* data)
{
    if (!data)
    {
        return;
    }
    // Only the geometry counts: recolouring the head (every selection change) must not rebuild.
    vtkMTimeType geometryTime = data->GetMTime();
    if (auto* poly = vtkPolyData::SafeDownCast(data))
    {
        geometryTime = poly->GetPoints() ? poly->GetPoints()->GetMTime() : 0;
        geometryTime = std::max(geometryTime, poly->GetPolys()->GetMTime());
    }
    if (this->Locator && this->Locator->GetDataSet() == data &&
        this->LocatorBuildTime >= geometryTime)
    {
        return;
    }
    if (this->Locator)
    {
        this->CellPicker->RemoveLocator(this->Locator);
    }
    this->Locator = vtkSmartPointer<vtkStaticCellLocator>::New();
    this->Locator->SetDataSet(data);
    this->Locator->BuildLocator();
    this->LocatorBuildTime = geometryTime;
    this->CellPicker->AddLocator(this->Locator);
}

std::optional<vtkHairScalpPicker::Hit> vtkHairScalpPicker::PickAnyTriangle(double displayX,
                                                                           double displayY)
{
    vtkActor* actor = this->HeadActor;
    vtkRenderer* renderer = this->Renderer;
    if (!this->Head || !actor || !renderer || !actor->GetMapper())
    {
        return std::nullopt;
    }
    this->UpdateLocator(actor->GetMapper()->GetInput());
    if (!this->CellPicker->Pick(displayX, displayY, 0.0, renderer) ||
        this->CellPicker->GetActor() != actor)
    {
        return std::nullopt;
    }
    const vtkIdType cell = this->CellPicker->GetCellId();
    if (cell < 0 || static_cast<std::size_t>(cell) >= this->Head->mesh().triangle_count())
    {
        return std::nullopt;
    }
    double p[3];
    this->CellPicker->GetPickPosition(p);
    return Hit{static_cast<std::uint32_t>(cell), glm::dvec3(p[0], p[1], p[2])};
}

std::optional<vtkHairScalpPicker::Hit> vtkHairScalpPicker::Pick(double displayX, double displayY)
{
    const std::optional<Hit> hit = this->PickAnyTriangle(displayX, displayY);
    if (!hit || !this->Head->is_scalp(hit->triangle))
    {
        return std::nullopt;
    }
    return hit;
}

std::vector<std::uint32_t> vtkHairScalpPicker::ScalpTrianglesWithin(const glm::dvec3& centre,
                                                                    double radius) const
{
    std::vector<std::uint32_t> out;
    if (!this->Head || !(radius >= 0.0))
    {
        return out;
    }
    // A linear scan: about 0.1 ms for 6,000 scalp triangles, and always in step with the head's
    // current scalp (a cached index would have to notice set_scalp).
    const hair::TriangleMesh& mesh = this->Head->mesh();
    const double r2 = radius * radius;
    for (std::uint32_t t : this->Head->scalp_triangles())
    {
        const hair::Triangle& tri = mesh.triangles[t];
        const glm::dvec3& a = mesh.positions[tri[0]];
        const glm::dvec3& b = mesh.positions[tri[1]];
        const glm::dvec3& c = mesh.positions[tri[2]];
        const double dx = (a.x + b.x + c.x) / 3.0 - centre.x;
        const double dy = (a.y + b.y + c.y) / 3.0 - centre.y;
        const double dz = (a.z + b.z + c.z) / 3.0 - centre.z;
        if (dx * dx + dy * dy + dz * dz <= r2)
        {
            out.push_back(t);
        }
    }
    return out;
}

std::vector<std::uint32_t> vtkHairScalpPicker::PickBrush(double displayX, double displayY,
                                                         double radius)
{
    const std::optional<Hit> hit = this->Pick(displayX, displayY);
    if (!hit)
    {
        return {};
    }
    return this->ScalpTrianglesWithin(hit->position, radius);
}

void vtkHairScalpPicker::PrintSelf(ostream& os, vtkIndent indent)
{
    this->Superclass::PrintSelf(os, indent);
    os << indent << "Head: " << this->Head;
    if (this->Head)
    {
        os << " (" << this->Head->mesh().triangle_count() << " triangles, "
           << this->Head->scalp_triangles().size() << " scalp)";
    }
    os << "\n";
    os << indent << "HeadActor: " << static_cast<vtkActor*>(this->HeadActor) << "\n";
    os << indent << "Renderer: " << static_cast<vtkRenderer*>(this->Renderer) << "\n";
    os << indent << "Tolerance: " << this->CellPicker->GetTolerance() << "\n";
}
