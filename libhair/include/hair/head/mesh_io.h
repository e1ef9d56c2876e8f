#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hair/geometry/mesh.h"

namespace hair {

//! What loading did to the file's data, so that per-vertex input (a scalp vertex list) given
//! in the file's own numbering can be mapped onto the loaded mesh.
struct MeshLoadReport
{
    std::size_t file_vertices{0};      //!< vertices as stored in the file
    std::size_t file_polygons{0};      //!< polygons as stored in the file
    std::size_t merged_vertices{0};    //!< duplicates merged away
    std::size_t dropped_degenerate{0}; //!< zero-area / repeated-index triangles dropped
    std::size_t flipped_triangles{0};  //!< triangles reversed to orient consistently outward
    //! For each file vertex, its index in the loaded mesh (every file vertex survives merging).
    std::vector<std::uint32_t> file_to_mesh_vertex;
};

//! Loads an OBJ, PLY (ASCII or binary), STL (ASCII or binary) or OFF file; triangulates polygons
//! (fan from the first vertex), merges duplicate vertices, drops degenerate triangles, orients the
//! soup consistently and then outward (by signed volume about the area centroid, which also works
//! for neck-open meshes).
//!
//! OBJ and STL are read with CGAL's polygon soup readers, after checks of our own that keep
//! hostile files from them: an STL file is ASCII when it starts with `solid` and is all text (then
//! it must end with `endsolid`), else binary of exactly 84 + 50 n bytes (NUL or whitespace padding
//! aside); no polygon may claim more vertices than the file has bytes. PLY (ASCII and binary:
//! every element walked; x, y, z of `vertex` of any numeric type; the integer `vertex_indices`
//! lists of `face`; the file must end with its last element) and OFF (`[ST][C][N][4]OFF`, ASCII or
//! plain BINARY; positions and faces, the rest skipped) are read here: fuzzing found undefined
//! behaviour in CGAL 5.5's PLY and OFF readers on hostile files. OBJ, OFF and ASCII PLY errors
//! name the line or the item.
//! Nothing is allocated from a count before it is checked against the file's size.
//! \throw IOException naming the file (and line, element or polygon) when it cannot be opened,
//! its format is unknown, or its bytes are malformed, truncated or longer than their header says.
//! \throw MeshException when it has no triangles, non-finite coordinates or out-of-range indices.
TriangleMesh load_mesh(const std::string& path, MeshLoadReport* report = nullptr);

} // namespace hair
