#include "hair/head/head.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <unordered_set>

#include <glm/geometric.hpp>
#include <openssl/evp.h>

#include "hair/base/errors.h"
#include "hair/base/input_file.h"

namespace hair {

namespace {

// The default scalp rule's plane, as fractions of the cranium height measured up from
// `crown - height`, and the lowest normal.y a scalp triangle may have. Fitted to the vertex lists
// of the three shared real heads (area IoU 0.88-0.89 on each; 62%/42% of the bounding-box height
// gave 0.69-0.78 and took in the shoulders of the head-and-shoulders scan).
constexpr double kScalpBackLevel = 0.28;
constexpr double kScalpFrontLevel = 0.88;
constexpr double kScalpMinNormalY = -0.5;

bool is_finite(const glm::dvec3& p)
{
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

struct PositionHash
{
    std::size_t operator()(const glm::dvec3& p) const
    {
        std::size_t h = 0;
        for (int k = 0; k < 3; ++k)
        {
            const double c = p[k] + 0.0; // -0.0 and +0.0 compare equal, so hash them alike
            std::uint64_t bits = 0;
            std::memcpy(&bits, &c, sizeof bits);
            h ^= std::hash<std::uint64_t>()(bits) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
        }
        return h;
    }
};

bool ends_with(const std::string& s, const std::string& suffix)
{
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Scalp triangles from a list of file vertex indices: a triangle is scalp when all three of its
// vertices are listed.
std::vector<std::uint32_t> triangles_from_vertex_list(const TriangleMesh& mesh,
                                                      const MeshLoadReport& report,
                                                      const std::string& list_path)
{
    const std::vector<std::uint32_t> listed = read_index_list(list_path);
    if (listed.empty())
        throw IOException(list_path + ": no vertex indices");
    std::vector<std::uint8_t> flag(mesh.positions.size(), 0);
    std::unordered_set<glm::dvec3, PositionHash> listed_positions;
    for (std::uint32_t i : listed)
    {
        if (i >= report.file_to_mesh_vertex.size())
            throw IOException(list_path + ": vertex index " + std::to_string(i) +
                              " is out of range (the mesh file has " +
                              std::to_string(report.file_to_mesh_vertex.size()) + " vertices)");
        const std::uint32_t v = report.file_to_mesh_vertex[i];
        flag[v] = 1;
        listed_positions.insert(mesh.positions[v]);
    }
    // Orienting can split a non-manifold vertex into copies that no file index maps to; a copy
    // has its original's coordinates, so it is listed when they are.
    const std::size_t mapped = report.file_vertices - report.merged_vertices;
    for (std::size_t v = mapped; v < mesh.positions.size(); ++v)
        if (listed_positions.count(mesh.positions[v]))
            flag[v] = 1;

    std::vector<std::uint32_t> scalp;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    {
        const Triangle& tri = mesh.triangles[t];
        if (flag[tri[0]] && flag[tri[1]] && flag[tri[2]])
            scalp.push_back(static_cast<std::uint32_t>(t));
    }
    if (scalp.empty())
        throw IOException(list_path + ": no triangle has all three of its vertices listed");
    return scalp;
}

std::vector<std::uint32_t> triangles_from_triangle_list(const TriangleMesh& mesh,
                                                        const std::string& list_path)
{
    std::vector<std::uint32_t> scalp = read_index_list(list_path);
    if (scalp.empty())
        throw IOException(list_path + ": no triangle indices");
    for (std::uint32_t t : scalp)
        if (t >= mesh.triangles.size())
            throw IOException(list_path + ": triangle index " + std::to_string(t) +
                              " is out of range (the mesh has " +
                              std::to_string(mesh.triangles.size()) + " triangles)");
    return scalp;
}

} // namespace

struct Head::VolumeSlot
{
    std::once_flag once;
    std::unique_ptr<HeadVolume> volume;
};

Head::Head(TriangleMesh mesh, LengthUnit units, std::vector<std::uint32_t> scalp)
    : mesh_(std::move(mesh)), units_(std::move(units))
{
    if (!std::isfinite(units_.cm_per_unit) || units_.cm_per_unit <= 0.0)
        throw InvalidInputException("head units: cm_per_unit must be finite and > 0, got " +
                                    std::to_string(units_.cm_per_unit));
    if (mesh_.triangles.empty())
        throw InvalidInputException("head mesh: no triangles");
    for (std::size_t v = 0; v < mesh_.positions.size(); ++v)
        if (!is_finite(mesh_.positions[v]))
            throw InvalidInputException("head mesh: vertex " + std::to_string(v) +
                                        " has a non-finite coordinate");
    for (std::size_t t = 0; t < mesh_.triangles.size(); ++t)
        for (std::uint32_t v : mesh_.triangles[t])
            if (v >= mesh_.positions.size())
                throw InvalidInputException("head mesh: triangle " + std::to_string(t) +
                                            " refers to vertex " + std::to_string(v) +
                                            ", out of range (" +
                                            std::to_string(mesh_.positions.size()) + " vertices)");

    volume_ = std::make_shared<VolumeSlot>();
    vertex_normals_ = hair::vertex_normals(mesh_);
    areas_.resize(mesh_.triangles.size());
    double total = 0.0;
    glm::dvec3 weighted(0.0);
    for (std::size_t t = 0; t < mesh_.triangles.size(); ++t)
    {
        areas_[t] = triangle_area(mesh_, t);
        total += areas_[t];
        weighted += areas_[t] * triangle_centroid(mesh_, t);
    }
    const glm::dvec3 centroid =
        total > 0.0 ? weighted / total : mesh_.positions[mesh_.triangles[0][0]];
    symmetry_ = Plane{glm::dvec3(centroid.x, 0.0, 0.0), glm::dvec3(1.0, 0.0, 0.0)};

    if (scalp.empty())
    {
        scalp = default_scalp_rule(mesh_);
        // A mesh the rule finds nothing on (a flat patch facing down, say) still needs a scalp
        // for queries to work; the whole surface is the only choice that is not arbitrary.
        if (scalp.empty())
            for (std::size_t t = 0; t < mesh_.triangles.size(); ++t)
                scalp.push_back(static_cast<std::uint32_t>(t));
        set_scalp(std::move(scalp), ScalpSource::DefaultRule);
    }
    else
        set_scalp(std::move(scalp), ScalpSource::Explicit);
}

bool Head::is_scalp(std::uint32_t triangle) const
{
    return triangle < scalp_flag_.size() && scalp_flag_[triangle] != 0;
}

void Head::set_scalp(std::vector<std::uint32_t> triangles, ScalpSource source)
{
    if (triangles.empty())
        throw InvalidInputException("scalp: empty triangle list");
    for (std::size_t i = 0; i < triangles.size(); ++i)
        if (triangles[i] >= mesh_.triangles.size())
            throw InvalidInputException("scalp: triangle index " + std::to_string(triangles[i]) +
                                        " (entry " + std::to_string(i) + ") is out of range (" +
                                        std::to_string(mesh_.triangles.size()) + " triangles)");
    std::sort(triangles.begin(), triangles.end());
    triangles.erase(std::unique(triangles.begin(), triangles.end()), triangles.end());
    // Build the query first so that a failure leaves the head as it was.
    std::vector<std::uint32_t> previous = std::move(scalp_);
    scalp_ = std::move(triangles);
    try
    {
        rebuild_scalp_();
    }
    catch (...)
    {
        scalp_ = std::move(previous);
        throw;
    }
    scalp_source_ = source;
}

void Head::rebuild_scalp_()
{
    // Zero-area triangles carry no hair and no well-defined closest point; keep them in the
    // list but out of the tree.
    std::vector<std::uint32_t> solid;
    solid.reserve(scalp_.size());
    for (std::uint32_t t : scalp_)
        if (areas_[t] > 0.0)
            solid.push_back(t);
    if (solid.empty())
        throw InvalidInputException("scalp: all " + std::to_string(scalp_.size()) +
                                    " triangles have zero area");
    auto query = std::make_shared<ScalpQuery>(mesh_, vertex_normals_, solid);
    std::vector<std::uint8_t> flag(mesh_.triangles.size(), 0);
    for (std::uint32_t t : scalp_)
        flag[t] = 1;
    scalp_query_ = std::move(query);
    scalp_flag_ = std::move(flag);
}

double Head::scalp_area() const
{
    double a = 0.0;
    for (std::uint32_t t : scalp_)
        a += areas_[t];
    return a;
}

double Head::scalp_area_cm2() const
{
    return scalp_area() * units_.cm_per_unit * units_.cm_per_unit;
}

const HeadVolume& Head::volume() const
{
    VolumeSlot& slot = *volume_;
    std::call_once(slot.once, [&] { slot.volume = std::make_unique<HeadVolume>(mesh_); });
    return *slot.volume;
}

SurfacePoint Head::closest_scalp_point(const glm::dvec3& p) const
{
    if (!is_finite(p))
        throw InvalidInputException("closest_scalp_point: query point is not finite");
    return scalp_query_->closest(p);
}

std::uint32_t Head::scalp_triangle_at(const glm::dvec3& p) const
{
    const glm::dvec3 q = closest_scalp_point(p).position;
    // A linear scan: the query is for picking, not for inner loops, and the scalp is small.
    std::uint32_t best = scalp_.front();
    double best_d2 = std::numeric_limits<double>::infinity();
    for (std::uint32_t t : scalp_)
    {
        const glm::dvec3 d = triangle_centroid(mesh_, t) - q;
        const double d2 = glm::dot(d, d);
        if (d2 < best_d2)
        {
            best_d2 = d2;
            best = t;
        }
    }
    return best;
}

void Head::set_symmetry_plane(const Plane& plane)
{
    const double len = glm::length(plane.normal);
    if (!is_finite(plane.point) || !is_finite(plane.normal) || !(len > 0.0))
        throw InvalidInputException("symmetry plane: point and normal must be finite and the "
                                    "normal non-zero");
    symmetry_ = Plane{plane.point, plane.normal / len};
}

std::vector<std::uint32_t> Head::default_scalp_rule(const TriangleMesh& mesh)
{
    std::vector<std::uint32_t> scalp;
    if (mesh.triangles.empty())
        return scalp;
    glm::dvec3 lo(std::numeric_limits<double>::infinity());
    glm::dvec3 hi(-std::numeric_limits<double>::infinity());
    for (const Triangle& t : mesh.triangles)
        for (std::uint32_t v : t)
        {
            lo = glm::min(lo, mesh.positions[v]);
            hi = glm::max(hi, mesh.positions[v]);
        }
    const double depth = hi.z - lo.z;
    // A cranium is about as tall as it is deep; whatever lies lower (neck, shoulders) must not
    // stretch the plane down.
    const double height = depth > 0.0 ? std::min(hi.y - lo.y, depth) : hi.y - lo.y;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    {
        const glm::dvec3 c = triangle_centroid(mesh, t);
        const glm::dvec3 n = triangle_normal(mesh, t);
        if (n == glm::dvec3(0.0))
            continue;
        const double front = depth > 0.0 ? (c.z - lo.z) / depth : 0.5;
        const double level =
            hi.y - height +
            height * (kScalpBackLevel + (kScalpFrontLevel - kScalpBackLevel) * front);
        if (c.y >= level && n.y > kScalpMinNormalY)
            scalp.push_back(static_cast<std::uint32_t>(t));
    }
    return scalp;
}

Head Head::load(const std::string& path, const LengthUnit& units,
                const std::optional<std::string>& scalp_file)
{
    MeshLoadReport report;
    TriangleMesh mesh = load_mesh(path, &report);

    std::vector<std::uint32_t> scalp;
    ScalpSource source = ScalpSource::DefaultRule;
    const std::filesystem::path p(path);
    const std::string stem = (p.parent_path() / p.stem()).string();
    if (scalp_file)
    {
        if (ends_with(*scalp_file, "_vertices.txt"))
        {
            scalp = triangles_from_vertex_list(mesh, report, *scalp_file);
            source = ScalpSource::VertexList;
        }
        else
        {
            scalp = triangles_from_triangle_list(mesh, *scalp_file);
            source = ScalpSource::Explicit;
        }
    }
    else if (std::filesystem::exists(stem + ".scalp.txt"))
    {
        scalp = triangles_from_triangle_list(mesh, stem + ".scalp.txt");
        source = ScalpSource::SidecarTriangles;
    }
    else if (std::filesystem::exists(stem + "_scalp_vertices.txt"))
    {
        scalp = triangles_from_vertex_list(mesh, report, stem + "_scalp_vertices.txt");
        source = ScalpSource::VertexList;
    }

    Head head(std::move(mesh), units, std::move(scalp));
    head.scalp_source_ = source;
    head.source_path_ = path;
    head.content_hash_ = sha256_file(path);
    head.report_ = std::move(report);
    return head;
}

std::vector<std::uint32_t> read_index_list(const std::string& path)
{
    // Each index takes at least 2 bytes ("1\n") and is held in 4.
    const std::string text =
        read_file_bounded(path, {"scalp index list", 3, default_memory_budget_bytes, true});
    std::vector<std::uint32_t> out;
    std::size_t line_no = 0;
    for (std::size_t pos = 0; pos < text.size();)
    {
        const std::size_t eol = std::min(text.find('\n', pos), text.size());
        std::string line = text.substr(pos, eol - pos);
        pos = eol + 1;
        ++line_no;
        const std::size_t hash = line.find('#');
        if (hash != std::string::npos)
            line.erase(hash);
        const char* ws = " \t\r\f\v";
        const std::size_t first = line.find_first_not_of(ws);
        if (first == std::string::npos)
            continue;
        const std::string token = line.substr(first, line.find_last_not_of(ws) - first + 1);
        const std::string where = path + ":" + std::to_string(line_no) + ": ";
        if (token[0] == '-')
            throw IOException(where + "negative index '" + token + "'");
        std::uint64_t value = 0;
        const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
        if (ec == std::errc::result_out_of_range ||
            (ec == std::errc() && value > std::numeric_limits<std::uint32_t>::max()))
            throw IOException(where + "index '" + token + "' is too large");
        if (ec != std::errc() || end != token.data() + token.size())
            throw IOException(where + "not an index: '" + token + "'");
        out.push_back(static_cast<std::uint32_t>(value));
    }
    return out;
}

namespace {

std::string hex_digest(const unsigned char* digest, unsigned int length)
{
    static const char* hex = "0123456789abcdef";
    std::string out;
    out.reserve(2 * length);
    for (unsigned int i = 0; i < length; ++i)
    {
        out.push_back(hex[digest[i] >> 4]);
        out.push_back(hex[digest[i] & 0xf]);
    }
    return out;
}

} // namespace

std::string sha256_file(const std::string& path)
{
    regular_file_size(path); // /dev/zero would be hashed forever
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw IOException(path + ": cannot open for hashing");
    std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), &EVP_MD_CTX_free);
    if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1)
        throw IOException(path + ": cannot initialise SHA-256");
    std::array<char, 1 << 16> buffer{};
    while (in)
    {
        in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
        const std::streamsize got = in.gcount();
        if (got > 0 &&
            EVP_DigestUpdate(ctx.get(), buffer.data(), static_cast<std::size_t>(got)) != 1)
            throw IOException(path + ": SHA-256 update failed");
    }
    if (in.bad())
        throw IOException(path + ": read failed while hashing");
    std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
    unsigned int length = 0;
    if (EVP_DigestFinal_ex(ctx.get(), digest.data(), &length) != 1)
        throw IOException(path + ": SHA-256 finalisation failed");
    return hex_digest(digest.data(), length);
}

std::string sha256_hex(std::string_view bytes)
{
    std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
    unsigned int length = 0;
    // EVP_Digest is a one-shot init/update/final; it only fails when OpenSSL cannot allocate.
    if (EVP_Digest(bytes.data(), bytes.size(), digest.data(), &length, EVP_sha256(), nullptr) != 1)
        throw IOException("SHA-256 of " + std::to_string(bytes.size()) + " bytes failed");
    return hex_digest(digest.data(), length);
}

} // namespace hair
