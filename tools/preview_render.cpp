#include "preview_render.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <zlib.h>

namespace preview {

using glm::dvec3;

Image::Image(int w, int h, const Rgb& background) : width(w), height(h)
{
    if (w <= 0 || h <= 0)
        throw std::runtime_error("image size must be positive");
    rgb.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            set(x, y, background);
}

void Image::set(int x, int y, const Rgb& colour)
{
    const dvec3 c = glm::clamp(colour, 0.0, 1.0);
    const std::size_t o = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                           static_cast<std::size_t>(x)) *
                          3;
    rgb[o + 0] = static_cast<std::uint8_t>(c.x * 255.0 + 0.5);
    rgb[o + 1] = static_cast<std::uint8_t>(c.y * 255.0 + 0.5);
    rgb[o + 2] = static_cast<std::uint8_t>(c.z * 255.0 + 0.5);
}

dvec3 Camera::towards_viewer() const
{
    return glm::cross(right, up);
}

Camera make_camera(View view, const dvec3& centre, double extent)
{
    switch (view)
    {
    case View::Front:
        return {{1, 0, 0}, {0, 1, 0}, centre, extent};
    case View::Side:
        return {{0, 0, 1}, {0, 1, 0}, centre, extent};
    case View::Back:
        return {{-1, 0, 0}, {0, 1, 0}, centre, extent};
    case View::Top:
        return {{-1, 0, 0}, {0, 0, 1}, centre, extent};
    case View::ThreeQuarter:
    {
        const double a = 0.7;
        return {{std::cos(a), 0, -std::sin(a)}, {0, 1, 0}, centre, extent};
    }
    }
    throw std::runtime_error("unknown view");
}

std::optional<View> parse_view(const std::string& name)
{
    if (name == "front")
        return View::Front;
    if (name == "side")
        return View::Side;
    if (name == "back")
        return View::Back;
    if (name == "top")
        return View::Top;
    if (name == "three-quarter")
        return View::ThreeQuarter;
    return std::nullopt;
}

Canvas::Canvas(Image& image, int x0, int y0, int size, const Camera& camera)
    : image_(image), x0_(x0), y0_(y0), size_(size), camera_(camera),
      towards_viewer_(camera.towards_viewer()),
      light_(glm::normalize(towards_viewer_ * 1.0 + camera.up * 0.6 + camera.right * -0.4)),
      scale_(size / camera.extent),
      depth_(static_cast<std::size_t>(size) * static_cast<std::size_t>(size),
             -std::numeric_limits<double>::infinity())
{
    if (x0 < 0 || y0 < 0 || size <= 0 || x0 + size > image.width || y0 + size > image.height)
        throw std::runtime_error("canvas tile outside the image");
}

dvec3 Canvas::to_screen_(const dvec3& p) const
{
    const dvec3 q = p - camera_.centre;
    return {size_ * 0.5 + glm::dot(q, camera_.right) * scale_,
            size_ * 0.5 - glm::dot(q, camera_.up) * scale_, glm::dot(q, towards_viewer_)};
}

void Canvas::draw_mesh(const hair::TriangleMesh& m, const std::vector<dvec3>& normals,
                       const std::vector<Rgb>& triangle_colours)
{
    if (normals.size() != m.positions.size() || triangle_colours.size() != m.triangle_count())
        throw std::runtime_error(
            "draw_mesh: one normal per vertex and one colour per triangle needed");
    for (std::size_t t = 0; t < m.triangle_count(); ++t)
    {
        const hair::Triangle& tri = m.triangles[t];
        std::array<dvec3, 3> s;
        for (int k = 0; k < 3; ++k)
            s[k] = to_screen_(m.positions[tri[k]]);
        const double area =
            (s[1].x - s[0].x) * (s[2].y - s[0].y) - (s[2].x - s[0].x) * (s[1].y - s[0].y);
        if (area >= 0.0) // back-facing (screen y points down, so front faces have negative area)
            continue;
        const int xmin =
            std::max(0, static_cast<int>(std::floor(std::min({s[0].x, s[1].x, s[2].x}))));
        const int xmax =
            std::min(size_ - 1, static_cast<int>(std::ceil(std::max({s[0].x, s[1].x, s[2].x}))));
        const int ymin =
            std::max(0, static_cast<int>(std::floor(std::min({s[0].y, s[1].y, s[2].y}))));
        const int ymax =
            std::min(size_ - 1, static_cast<int>(std::ceil(std::max({s[0].y, s[1].y, s[2].y}))));
        for (int py = ymin; py <= ymax; ++py)
            for (int px = xmin; px <= xmax; ++px)
            {
                const double cx = px + 0.5, cy = py + 0.5;
                const double w0 =
                    ((s[1].x - cx) * (s[2].y - cy) - (s[2].x - cx) * (s[1].y - cy)) / area;
                const double w1 =
                    ((s[2].x - cx) * (s[0].y - cy) - (s[0].x - cx) * (s[2].y - cy)) / area;
                const double w2 = 1.0 - w0 - w1;
                if (w0 < 0.0 || w1 < 0.0 || w2 < 0.0)
                    continue;
                const double z = w0 * s[0].z + w1 * s[1].z + w2 * s[2].z;
                const std::size_t idx =
                    static_cast<std::size_t>(py) * static_cast<std::size_t>(size_) +
                    static_cast<std::size_t>(px);
                if (z <= depth_[idx])
                    continue;
                depth_[idx] = z;
                const dvec3 n = glm::normalize(w0 * normals[tri[0]] + w1 * normals[tri[1]] +
                                               w2 * normals[tri[2]]);
                const double diffuse = std::max(glm::dot(n, light_), 0.0);
                const double shade = 0.18 + 0.82 * diffuse;
                image_.set(x0_ + px, y0_ + py, triangle_colours[t] * shade);
            }
    }
}

void Canvas::plot_(int px, int py, double z, const Rgb& colour)
{
    if (px < 0 || py < 0 || px >= size_ || py >= size_)
        return;
    const std::size_t idx = static_cast<std::size_t>(py) * static_cast<std::size_t>(size_) +
                            static_cast<std::size_t>(px);
    const double biased = z + line_.depth_bias;
    if (biased <= depth_[idx])
        return;
    depth_[idx] = biased;
    const double behind = std::clamp((0.5 * camera_.extent - z) / camera_.extent, 0.0, 1.0);
    image_.set(x0_ + px, y0_ + py, colour * (1.0 - line_.depth_darkening * behind));
}

void Canvas::draw_segment(const dvec3& a, const dvec3& b, const Rgb& colour)
{
    const dvec3 sa = to_screen_(a);
    const dvec3 sb = to_screen_(b);
    // Entirely off one side of the tile: nothing to do (also keeps absurd segments cheap).
    const double lo = -2.0, hi = size_ + 2.0;
    if ((sa.x < lo && sb.x < lo) || (sa.x > hi && sb.x > hi) || (sa.y < lo && sb.y < lo) ||
        (sa.y > hi && sb.y > hi) || !std::isfinite(sa.x + sa.y + sb.x + sb.y))
        return;
    const double dx = sb.x - sa.x, dy = sb.y - sa.y;
    const double longest = std::max(std::abs(dx), std::abs(dy));
    const int steps = std::max(1, static_cast<int>(std::ceil(std::min(longest, 4.0 * size_))));
    // The second pixel of a 2-pixel line goes across the major axis, so the line keeps its width
    // whatever its slope.
    const bool x_major = std::abs(dx) >= std::abs(dy);
    for (int i = 0; i <= steps; ++i)
    {
        const double t = static_cast<double>(i) / steps;
        const int px = static_cast<int>(std::floor(sa.x + t * dx));
        const int py = static_cast<int>(std::floor(sa.y + t * dy));
        const double z = sa.z + t * (sb.z - sa.z);
        plot_(px, py, z, colour);
        if (line_.width >= 2)
            plot_(x_major ? px : px + 1, x_major ? py + 1 : py, z, colour);
    }
}

namespace {

void put32(std::vector<std::uint8_t>& v, std::uint32_t x)
{
    for (int s = 24; s >= 0; s -= 8)
        v.push_back(static_cast<std::uint8_t>(x >> s));
}

void put_chunk(std::vector<std::uint8_t>& out, const char* type,
               const std::vector<std::uint8_t>& data)
{
    put32(out, static_cast<std::uint32_t>(data.size()));
    std::vector<std::uint8_t> body(type, type + 4);
    body.insert(body.end(), data.begin(), data.end());
    out.insert(out.end(), body.begin(), body.end());
    put32(out, static_cast<std::uint32_t>(crc32(0L, body.data(), static_cast<uInt>(body.size()))));
}

std::uint8_t paeth(int a, int b, int c)
{
    const int p = a + b - c;
    const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
    return static_cast<std::uint8_t>(pa <= pb && pa <= pc ? a : pb <= pc ? b : c);
}

//! Filters one row with each of the five PNG filters and keeps the one with the smallest sum of
//! absolute (signed) residuals: hair pictures are noisy, and this roughly halves their size.
void filter_row(const std::uint8_t* row, const std::uint8_t* prev, std::size_t n,
                std::vector<std::uint8_t>& out)
{
    constexpr std::size_t bpp = 3;
    std::array<std::vector<std::uint8_t>, 5> cand;
    std::array<long, 5> cost{};
    for (int f = 0; f < 5; ++f)
    {
        cand[static_cast<std::size_t>(f)].resize(n);
        for (std::size_t i = 0; i < n; ++i)
        {
            const int a = i >= bpp ? row[i - bpp] : 0;
            const int b = prev ? prev[i] : 0;
            const int c = prev && i >= bpp ? prev[i - bpp] : 0;
            int predicted = 0;
            switch (f)
            {
            case 1:
                predicted = a;
                break;
            case 2:
                predicted = b;
                break;
            case 3:
                predicted = (a + b) / 2;
                break;
            case 4:
                predicted = paeth(a, b, c);
                break;
            default:
                break;
            }
            const auto v = static_cast<std::uint8_t>(row[i] - predicted);
            cand[static_cast<std::size_t>(f)][i] = v;
            cost[static_cast<std::size_t>(f)] += v < 128 ? v : 256 - v;
        }
    }
    const auto best =
        static_cast<std::size_t>(std::min_element(cost.begin(), cost.end()) - cost.begin());
    out.push_back(static_cast<std::uint8_t>(best));
    out.insert(out.end(), cand[best].begin(), cand[best].end());
}

void write_bytes(const std::vector<std::uint8_t>& bytes, const std::string& path)
{
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f)
        throw std::runtime_error(path + ": cannot open for writing");
    const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    if (std::fclose(f) != 0 || !ok)
        throw std::runtime_error(path + ": write failed");
}

} // namespace

void write_png(const Image& img, const std::string& path)
{
    std::vector<std::uint8_t> raw;
    const std::size_t row = static_cast<std::size_t>(img.width) * 3;
    raw.reserve((row + 1) * static_cast<std::size_t>(img.height));
    for (int y = 0; y < img.height; ++y)
    {
        const std::uint8_t* cur = img.rgb.data() + row * static_cast<std::size_t>(y);
        filter_row(cur, y > 0 ? cur - row : nullptr, row, raw);
    }
    uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
    std::vector<std::uint8_t> packed(packed_size);
    if (compress2(packed.data(), &packed_size, raw.data(), static_cast<uLong>(raw.size()), 9) !=
        Z_OK)
        throw std::runtime_error("zlib compression failed");
    packed.resize(packed_size);
    std::vector<std::uint8_t> out{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    std::vector<std::uint8_t> header;
    put32(header, static_cast<std::uint32_t>(img.width));
    put32(header, static_cast<std::uint32_t>(img.height));
    header.insert(header.end(), {8, 2, 0, 0, 0}); // 8-bit RGB
    put_chunk(out, "IHDR", header);
    put_chunk(out, "IDAT", packed);
    put_chunk(out, "IEND", {});
    write_bytes(out, path);
}

void write_ppm(const Image& img, const std::string& path)
{
    const std::string header =
        "P6\n" + std::to_string(img.width) + " " + std::to_string(img.height) + "\n255\n";
    std::vector<std::uint8_t> out(header.begin(), header.end());
    out.insert(out.end(), img.rgb.begin(), img.rgb.end());
    write_bytes(out, path);
}

void write_image(const Image& img, const std::string& path)
{
    if (path.size() > 4 && path.substr(path.size() - 4) == ".ppm")
        write_ppm(img, path);
    else
        write_png(img, path);
}

} // namespace preview
