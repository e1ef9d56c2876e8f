#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "hair/geometry/mesh.h"
#include "hair/head/head_volume.h"
#include "hair/head/mesh_io.h"
#include "hair/geometry/scalp_query.h"
#include "hair/base/units.h"

namespace hair {

//! A plane through `point` with unit `normal`; mirroring reflects across it.
struct Plane
{
    glm::dvec3 point{0.0};
    glm::dvec3 normal{1.0, 0.0, 0.0};
    bool operator==(const Plane&) const = default;
};

//! How the scalp region of a head was chosen.
enum class ScalpSource
{
    SidecarTriangles,
    VertexList,
    DefaultRule,
    Explicit
};

//! A loaded head: mesh in head units, its scalp triangles and the derived data every query
//! needs (areas, normals, an AABB tree over the scalp). Heads are Y-up with the face towards +Z.
class Head
{
public:
    //! Builds a head from a mesh already in memory. `scalp` empty = use the default rule (the
    //! whole mesh where the rule selects nothing).
    //! \throw InvalidInputException for scalp indices out of range.
    Head(TriangleMesh mesh, LengthUnit units, std::vector<std::uint32_t> scalp = {});

    const TriangleMesh& mesh() const { return mesh_; }
    const LengthUnit& units() const { return units_; }
    const std::vector<glm::dvec3>& vertex_normals() const { return vertex_normals_; }
    const std::vector<double>& triangle_areas() const { return areas_; }

    //! Sorted, unique scalp triangle indices.
    const std::vector<std::uint32_t>& scalp_triangles() const { return scalp_; }
    bool is_scalp(std::uint32_t triangle) const;
    ScalpSource scalp_source() const { return scalp_source_; }
    //! Replaces the scalp region (rebuilds the AABB tree).
    //! \throw InvalidInputException for an empty list or indices out of range.
    void set_scalp(std::vector<std::uint32_t> triangles,
                   ScalpSource source = ScalpSource::Explicit);

    //! Scalp area in head units squared, and in cm^2.
    double scalp_area() const;
    double scalp_area_cm2() const;

    //! Closest scalp point and smooth normal (AABB tree, built once per scalp).
    SurfacePoint closest_scalp_point(const glm::dvec3& p) const;
    //! The scalp triangle whose centroid is nearest to the closest scalp point of `p`.
    std::uint32_t scalp_triangle_at(const glm::dvec3& p) const;

    //! Signed distance and inside queries of the whole head mesh (not only the scalp), built on
    //! first use (thread-safe) and shared by copies of this head.
    const HeadVolume& volume() const;

    //! The left/right symmetry plane: x = area-weighted centroid x, normal +X.
    const Plane& symmetry_plane() const { return symmetry_; }
    void set_symmetry_plane(const Plane& plane);

    //! Where it came from (empty for in-memory heads) and the SHA-256 of that file's bytes.
    const std::string& source_path() const { return source_path_; }
    const std::string& content_hash() const { return content_hash_; }
    const MeshLoadReport& load_report() const { return report_; }

    //! The default scalp rule. With the mesh's bounding box, `depth` = its z extent and the
    //! cranium height `h` = min(y extent, depth) (so a neck or shoulders do not count), a triangle
    //! is scalp when its centroid lies on or above the plane
    //! `y = y_max - h + h * (0.28 + 0.60 * f)`, f = (z - z_min) / depth (0 at the back, 1 at the
    //! front, +Z), i.e. 88% of `h` at the front and 28% at the back, and its face normal has
    //! y > -0.5 (not facing down). Zero-area triangles are never scalp.
    static std::vector<std::uint32_t> default_scalp_rule(const TriangleMesh& mesh);

    //! Loads a head file (see load_mesh). The scalp comes, in this order, from `scalp_file` if
    //! given, else from a sidecar `<stem>.scalp.txt` (triangle indices) or
    //! `<stem>_scalp_vertices.txt` (file vertex indices; a triangle is scalp when all three of its
    //! vertices are listed) beside the mesh, else from the default rule. A `scalp_file` whose name
    //! ends in `_vertices.txt` is read as file vertex indices, any other as triangle indices of
    //! the loaded mesh (after triangulation and dropping degenerate triangles).
    //! \throw IOException / MeshException as load_mesh, and for a malformed scalp file.
    static Head load(const std::string& path, const LengthUnit& units,
                     const std::optional<std::string>& scalp_file = std::nullopt);

private:
    void rebuild_scalp_();

    TriangleMesh mesh_;
    LengthUnit units_;
    std::vector<glm::dvec3> vertex_normals_;
    std::vector<double> areas_;
    std::vector<std::uint32_t> scalp_;
    std::vector<std::uint8_t> scalp_flag_;
    ScalpSource scalp_source_{ScalpSource::DefaultRule};
    std::shared_ptr<ScalpQuery> scalp_query_;
    struct VolumeSlot;
    std::shared_ptr<VolumeSlot> volume_;
    Plane symmetry_;
    std::string source_path_;
    std::string content_hash_;
    MeshLoadReport report_;
};

//! Reads a scalp file: one 0-based index a line, `#` starts a comment, blank lines ignored.
//! \throw IOException naming the file and line for anything that is not an index.
std::vector<std::uint32_t> read_index_list(const std::string& path);

//! SHA-256 of a file's bytes as 64 lowercase hex digits.
//! \throw IOException when the file cannot be read.
std::string sha256_file(const std::string& path);

//! SHA-256 of `bytes` as 64 lowercase hex digits. \throw IOException when OpenSSL fails.
std::string sha256_hex(std::string_view bytes);

} // namespace hair
