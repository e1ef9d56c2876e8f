#pragma once

// STAND-IN for the lead's HeadVolume (issue 13), with exactly its API, so that the scalp fill
// builds and is tested before the real one lands on main. When main has "HeadVolume", take
// main's version of this file, head_volume.cpp and Head::volume().

#include <memory>

#include <glm/vec3.hpp>

#include "hair/geometry/mesh.h"

namespace hair {

class ScalpQuery;

//! The closest point of the head surface to a point, with the outward unit normal there and
//! the signed distance (< 0 inside, head units).
struct HeadDistance
{
    glm::dvec3 closest{0.0};
    glm::dvec3 normal{0.0, 0.0, 1.0};
    double signed_distance{0.0};
};

//! Signed distance / inside queries of a whole head mesh.
class HeadVolume
{
public:
    explicit HeadVolume(const TriangleMesh& mesh);
    ~HeadVolume();
    HeadVolume(const HeadVolume&) = delete;
    HeadVolume& operator=(const HeadVolume&) = delete;

    HeadDistance query(const glm::dvec3& p) const;
    double signed_distance(const glm::dvec3& p) const;
    bool inside(const glm::dvec3& p) const; //!< signed_distance < 0
    //! `p` if its signed distance is >= margin, else closest + margin * normal.
    glm::dvec3 push_out(const glm::dvec3& p, double margin) const;

private:
    std::unique_ptr<ScalpQuery> query_;
};

} // namespace hair
