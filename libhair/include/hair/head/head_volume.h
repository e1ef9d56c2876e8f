#pragma once

#include <memory>

#include <glm/vec3.hpp>

#include "hair/geometry/mesh.h"

namespace hair {

//! The answer of a HeadVolume query for a point p.
struct HeadDistance
{
    glm::dvec3 closest{0.0};          //!< the closest point of the head's surface
    glm::dvec3 normal{0.0, 0.0, 1.0}; //!< unit, outward: the pseudo-normal at `closest`
    double signed_distance{0.0};      //!< |p - closest|, negative inside the head; head units
};

//! Inside/outside and signed distance queries of a whole head mesh: the closest point on a CGAL
//! AABB tree over all its triangles, signed by the angle-weighted pseudo-normal of the feature
//! (face, edge or vertex) the closest point lies on (Baerentzen and Aanaes 2005). The sign is
//! exact for a closed, consistently oriented mesh (counter-clockwise seen from outside) and, for
//! an open one (a head cut at the neck), is that of the nearest surface, which is what keeping
//! hair out of the head needs. Queries are const and thread-safe; the answer for a point never
//! depends on the thread or on earlier queries.
class HeadVolume
{
public:
    //! Copies the geometry it needs. Zero-area triangles are left out.
    //! \throw InvalidInputException for a mesh without any triangle of positive area, or indices
    //! out of range.
    explicit HeadVolume(const TriangleMesh& mesh);
    ~HeadVolume();
    HeadVolume(const HeadVolume&) = delete;
    HeadVolume& operator=(const HeadVolume&) = delete;

    //! \throw InvalidInputException for a point that is not finite.
    HeadDistance query(const glm::dvec3& p) const;
    double signed_distance(const glm::dvec3& p) const { return query(p).signed_distance; }
    //! signed_distance(p) < 0.
    bool inside(const glm::dvec3& p) const { return signed_distance(p) < 0.0; }
    //! `p` itself when it is at least `margin` outside; else the closest surface point moved
    //! `margin` along its outward normal (the surface itself when margin is 0).
    glm::dvec3 push_out(const glm::dvec3& p, double margin) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace hair
