#pragma once
// Finer scalp triangles for wisps finer than a head's mesh (issue 13): a scalp of a few hundred
// triangles cannot be divided into 400 wisps of near-equal area, since a wisp is made of whole
// triangles. Refining splits the scalp's triangles at their edge midpoints; the surface does not
// move (every new vertex lies on an old edge), the mesh stays conforming (no vertex in the middle
// of another triangle's edge) and the same input gives the same mesh, vertex for vertex.

#include <cstdint>
#include <vector>

#include "hair/geometry/mesh.h"

namespace hair {

//! A mesh with its scalp triangles refined, and which of its triangles are the scalp.
struct RefinedScalp
{
    TriangleMesh mesh;
    std::vector<std::uint32_t> scalp; //!< ascending
    int levels{0};
};

//! Most levels refine_scalp does (each multiplies the scalp's triangle count by 4).
constexpr int max_scalp_refine_levels = 4;

//! `levels` rounds of refinement: each splits every scalp triangle into 4 at its edge midpoints,
//! and each other triangle that shares a split edge into 2 (one split edge), 3 (two) or 4 (three)
//! so that no T-junction is left; the pieces keep their triangle's orientation. The old vertices
//! keep their indices, new ones follow in the order their edges are first met (triangles in
//! order, edges 01, 12, 20); the triangles are written in order, each replaced by its pieces (so
//! the indices of later triangles shift). Level 0 copies the input.
//! \throw InvalidInputException for levels outside [0, max_scalp_refine_levels], a scalp index
//! out of range, or a result over 2^32 - 1 vertices or triangles.
RefinedScalp refine_scalp(const TriangleMesh& mesh, const std::vector<std::uint32_t>& scalp,
                          int levels);

//! The fewest levels (at most max_scalp_refine_levels) that give a scalp of `triangles`
//! triangles at least `per_wisp` triangles for each of `wisps` wisps.
int scalp_refine_levels_for(std::size_t triangles, int wisps, int per_wisp = 16);

} // namespace hair
