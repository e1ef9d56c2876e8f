#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "hair/geometry/mesh.h"

namespace hair {

//! Closest point on a set of triangles, with the smooth (vertex-normal interpolated) normal.
struct SurfacePoint
{
    glm::dvec3 position{0.0};
    glm::dvec3 normal{0.0, 0.0, 1.0}; //!< unit, outward
    std::uint32_t triangle{0};        //!< triangle index in the mesh
};

//! Closest-point queries against a subset of a mesh's triangles (CGAL AABB tree, built once in
//! the constructor). It copies the geometry it needs, so it does not refer to the mesh afterwards.
class ScalpQuery
{
public:
    //! \throw InvalidInputException when `triangles` is empty or holds an index out of range.
    ScalpQuery(const TriangleMesh& mesh, const std::vector<glm::dvec3>& vertex_normals,
               const std::vector<std::uint32_t>& triangles);
    ~ScalpQuery();
    ScalpQuery(const ScalpQuery&) = delete;
    ScalpQuery& operator=(const ScalpQuery&) = delete;

    SurfacePoint closest(const glm::dvec3& p) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace hair
