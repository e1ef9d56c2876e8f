#pragma once

// A small orthographic software rasterizer for the tools' preview pictures (the project has no
// graphics library outside the application): z-buffered Lambert-shaded triangles, z-buffered
// line segments for hair, several views composited side by side, PNG / PPM output.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "hair/geometry/mesh.h"

namespace preview {

//! RGB in [0, 1] (values outside are clamped when written).
using Rgb = glm::dvec3;

struct Image
{
    Image(int w, int h, const Rgb& background);
    int width{0}, height{0};
    std::vector<std::uint8_t> rgb; //!< 3 bytes per pixel, rows top to bottom

    void set(int x, int y, const Rgb& colour);
};

//! An orthographic camera. `right` and `up` span the image plane (orthonormal); the viewer looks
//! along -cross(right, up). `extent` is the world size of the square tile's side.
struct Camera
{
    glm::dvec3 right{1.0, 0.0, 0.0};
    glm::dvec3 up{0.0, 1.0, 0.0};
    glm::dvec3 centre{0.0};
    double extent{1.0};

    glm::dvec3 towards_viewer() const;
};

//! Named views of a Y-up head facing +Z. Side looks from -X, so the face points right.
enum class View
{
    Front,
    Side,
    Back,
    Top,
    ThreeQuarter
};
Camera make_camera(View view, const glm::dvec3& centre, double extent);
//! "front", "side", "back", "top", "three-quarter"; nullopt for anything else.
std::optional<View> parse_view(const std::string& name);

//! One square tile of an image with its own depth buffer, so that the meshes and lines drawn
//! into it hide one another. Tiles of one image may be drawn from different threads.
class Canvas
{
public:
    Canvas(Image& image, int x0, int y0, int size, const Camera& camera);

    const Camera& camera() const { return camera_; }
    //! The key light every shading here uses: from the viewer, above and to the left.
    const glm::dvec3& light() const { return light_; }

    //! Front faces only, Lambert with the light() and an ambient floor, smooth vertex normals.
    void draw_mesh(const hair::TriangleMesh& mesh, const std::vector<glm::dvec3>& vertex_normals,
                   const std::vector<Rgb>& triangle_colours);

    //! How segments are drawn. Depth darkening multiplies the colour by
    //! 1 - depth_darkening * (distance behind the camera box's front, as a fraction of extent),
    //! which separates the outer layer of hair from what shows through it.
    struct LineStyle
    {
        int width{1}; //!< 1 or 2 pixels
        double depth_darkening{0.0};
        //! Towards the viewer, world units: strands lying on the skin should not z-fight with it.
        double depth_bias{0.0};
    };
    void set_line_style(const LineStyle& style) { line_ = style; }
    void draw_segment(const glm::dvec3& a, const glm::dvec3& b, const Rgb& colour);

private:
    glm::dvec3 to_screen_(const glm::dvec3& p) const;
    void plot_(int px, int py, double z, const Rgb& colour);

    Image& image_;
    int x0_, y0_, size_;
    Camera camera_;
    glm::dvec3 towards_viewer_;
    glm::dvec3 light_;
    double scale_;
    std::vector<double> depth_;
    LineStyle line_;
};

//! PNG (8-bit RGB, zlib level 9, one filter per row chosen by the usual minimum-sum heuristic).
//! \throw std::runtime_error when compression or writing fails.
void write_png(const Image& image, const std::string& path);
//! Binary PPM (P6), handy for comparing pixels without a PNG decoder.
void write_ppm(const Image& image, const std::string& path);
//! PPM for a `.ppm` path, PNG otherwise.
void write_image(const Image& image, const std::string& path);

} // namespace preview
