#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>
#include <vtkObject.h>
#include <vtkSmartPointer.h>
#include <vtkWeakPointer.h>

#include "hair/head/head.h"

class vtkActor;
class vtkCellPicker;
class vtkDataSet;
class vtkRenderer;
class vtkStaticCellLocator;

//! Picks scalp triangles of a head actor at display positions (VTK display coordinates, origin
//! bottom-left). Only scalp triangles are ever returned; a pick that hits nothing, or hits the
//! face, returns nothing. Only the head actor is considered (other props in front of it, such as
//! the hair, are looked through). The actor's input must be the head's polydata with cell i =
//! triangle i (hairvtk::MakeHeadPolyData); a cell locator over it is built on the first pick and
//! rebuilt when that polydata changes.
class vtkHairScalpPicker : public vtkObject
{
public:
    static vtkHairScalpPicker* New();
    vtkTypeMacro(vtkHairScalpPicker, vtkObject) void PrintSelf(ostream& os,
                                                               vtkIndent indent) override;

    //! The head the actor shows (cell i = triangle i). Not owned; must outlive the picker (or be
    //! replaced with SetHead before it dies).
    void SetHead(const hair::Head* head);
    //! Weak references: a destroyed actor or renderer makes every pick miss.
    void SetHeadActor(vtkActor* actor);
    void SetRenderer(vtkRenderer* renderer);

    //! The scalp triangle under the display position, and the picked world point.
    struct Hit
    {
        std::uint32_t triangle;
        glm::dvec3 position;
    };
    std::optional<Hit> Pick(double displayX, double displayY);

    //! Any triangle of the head under the display position (scalp or not), for tools that need
    //! to know what was clicked on the face too.
    std::optional<Hit> PickAnyTriangle(double displayX, double displayY);

    //! Scalp triangles whose centroid lies within `radius` (head units, inclusive) of the picked
    //! point: the brush. Sorted ascending. Empty when the pick misses the scalp.
    std::vector<std::uint32_t> PickBrush(double displayX, double displayY, double radius);

    //! The brush around a known world point (no picking): scalp triangles whose centroid is within
    //! `radius` of `centre`, sorted ascending.
    std::vector<std::uint32_t> ScalpTrianglesWithin(const glm::dvec3& centre, double radius) const;

protected:
    vtkHairScalpPicker();
    ~vtkHairScalpPicker() override;

private:
    vtkHairScalpPicker(const vtkHairScalpPicker&) = delete;
    void operator=(const vtkHairScalpPicker&) = delete;
    void UpdateLocator(vtkDataSet* data);

    const hair::Head* Head = nullptr;
    vtkWeakPointer<vtkActor> HeadActor;
    vtkWeakPointer<vtkRenderer> Renderer;
    vtkSmartPointer<vtkCellPicker> CellPicker;
    vtkSmartPointer<vtkStaticCellLocator> Locator;
    vtkMTimeType LocatorBuildTime = 0;
};
