// render_style: generates every strand of a style and renders the head with its hair, in one or
// more orthographic views side by side, to a PNG. For looking at styles without the application
// (documentation pictures, checking the demo styles' shapes).
//
//   render_style --style FILE [--head FILE] --out FILE.png [--views front,side,back,top]
//                [--size N] [--preview FRACTION] [--line-width 1|2]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include <glm/common.hpp>
#include <glm/exponential.hpp>
#include <glm/geometric.hpp>

#include "hair/base/errors.h"
#include "hair/head/head.h"
#include "hair/base/random.h"
#include "hair/style/open_style.h"
#include "hair/style/style_document.h"
#include "hair/style/style_json.h"
#include "hair/generation/wisp_generator.h"

#include "preview_render.h"

namespace fs = std::filesystem;
using glm::dvec3;

namespace {

// Same colours as the default head's preview and the paper's figure 1: skin, brown scalp.
const preview::Rgb skin_colour{0.93, 0.86, 0.80};
const preview::Rgb scalp_colour{0.55, 0.36, 0.22};

std::vector<preview::View> parse_views(const std::string& list)
{
    std::vector<preview::View> views;
    std::stringstream in(list);
    std::string name;
    while (std::getline(in, name, ','))
    {
        const auto v = preview::parse_view(name);
        if (!v)
            throw hair::InvalidInputException("--views: unknown view '" + name +
                                              "' (front, side, back, top, three-quarter)");
        views.push_back(*v);
    }
    if (views.empty())
        throw hair::InvalidInputException("--views: no view given");
    return views;
}

struct Bounds
{
    dvec3 lo{1e300}, hi{-1e300};
    void add(const dvec3& p)
    {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
};

// Wisp colours are linear RGB; the picture is viewed as sRGB, and without the encoding dark hair
// would come out as a flat black mass.
preview::Rgb display_colour(const std::array<float, 3>& linear)
{
    return glm::pow(glm::clamp(dvec3{linear[0], linear[1], linear[2]}, 0.0, 1.0), dvec3{1.0 / 2.2});
}

void draw_hair(preview::Canvas& canvas, const hair::HairStrands& strands)
{
    const dvec3 light = canvas.light();
    const dvec3 half = glm::normalize(light + canvas.camera().towards_viewer());
    for (const auto& wisp : strands.wisps)
    {
        const preview::Rgb base = display_colour(wisp.colour);
        for (std::uint32_t s = wisp.first_strand; s < wisp.first_strand + wisp.strand_count; ++s)
        {
            // A little brightness variation per strand makes a wisp read as many hairs rather
            // than one flat ribbon; hashed from the index, so the picture is deterministic.
            const double variation =
                0.8 + 0.4 * static_cast<double>(hair::mix64(s) >> 11) * 0x1.0p-53;
            const float* p = strands.strand_points(s);
            const std::uint32_t n = strands.strand_size(s);
            for (std::uint32_t i = 0; i + 1 < n; ++i)
            {
                const dvec3 a{p[3 * i], p[3 * i + 1], p[3 * i + 2]};
                const dvec3 b{p[3 * i + 3], p[3 * i + 4], p[3 * i + 5]};
                const dvec3 d = b - a;
                const double len = glm::length(d);
                if (!(len > 0.0))
                    continue;
                // Kajiya-Kay: a hair is lit by the sine of the tangent-light angle, and its
                // highlight follows the tangent-half-vector sine.
                const dvec3 t = d / len;
                const double tl = glm::dot(t, light);
                const double th = glm::dot(t, half);
                const double diffuse = std::sqrt(std::max(0.0, 1.0 - tl * tl));
                const double specular = std::pow(std::sqrt(std::max(0.0, 1.0 - th * th)), 80.0);
                const preview::Rgb colour =
                    base * variation * (0.25 + 0.75 * diffuse) + dvec3{0.22 * specular};
                canvas.draw_segment(a, b, colour);
            }
        }
    }
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"render_style: render a style's generated hair on its head to a PNG"};
    std::string style_file, head_file, out_file, views_option = "front,side,back";
    int size = 480;
    int line_width = 1;
    double fraction = 1.0;
    app.add_option("--style", style_file, "style document (JSON)")->required();
    app.add_option("--head", head_file, "head mesh; default: the style's head");
    app.add_option("--out", out_file, "output picture (.png, or .ppm)")->required();
    app.add_option("--views", views_option,
                   "comma-separated: front, side, back, top, three-quarter");
    app.add_option("--size", size, "pixels per view (square)")->check(CLI::Range(32, 4096));
    app.add_option("--preview", fraction, "fraction of each wisp's strands to generate, (0, 1]")
        ->check(CLI::Range(1e-6, 1.0));
    app.add_option("--line-width", line_width, "strand width in pixels")->check(CLI::Range(1, 2));
    try
    {
        app.parse(argc, argv);
    }
    catch (const CLI::ParseError& e)
    {
        return app.exit(e);
    }

    try
    {
        const auto views = parse_views(views_option);
        const fs::path style_path = style_file;
        // --head, else the style's own head, found and fitted as every front end does.
        hair::StyleHeadOptions head_options;
        head_options.head_path = head_file;
        const hair::StyleOnHead opened = hair::open_style(style_path, head_options);
        const hair::StyleDocument& doc = opened.doc;
        const hair::Head& head = opened.head;

        hair::GenerationOptions gen;
        gen.strand_fraction = fraction;
        hair::HairStrands strands;
        const auto t0 = std::chrono::steady_clock::now();
        hair::generate_style(doc, head, strands, gen);
        const auto t1 = std::chrono::steady_clock::now();

        // One framing for every view, so that they share a scale: the head and all its hair.
        Bounds box;
        for (const dvec3& p : head.mesh().positions)
            box.add(p);
        for (std::size_t i = 0; i < strands.point_count(); ++i)
            box.add({strands.points[3 * i], strands.points[3 * i + 1], strands.points[3 * i + 2]});
        const dvec3 centre = 0.5 * (box.lo + box.hi);
        const dvec3 dims = box.hi - box.lo;
        const double extent = 1.06 * std::max({dims.x, dims.y, dims.z});

        std::vector<preview::Rgb> triangle_colours(head.mesh().triangle_count());
        for (std::uint32_t t = 0; t < triangle_colours.size(); ++t)
            triangle_colours[t] = head.is_scalp(t) ? scalp_colour : skin_colour;

        preview::Image image(size * static_cast<int>(views.size()), size, {1.0, 1.0, 1.0});
        // Views are independent tiles with their own depth buffers: one thread each.
        std::vector<std::thread> workers;
        for (std::size_t v = 0; v < views.size(); ++v)
            workers.emplace_back([&, v] {
                preview::Canvas canvas(image, static_cast<int>(v) * size, 0, size,
                                       preview::make_camera(views[v], centre, extent));
                canvas.draw_mesh(head.mesh(), head.vertex_normals(), triangle_colours);
                canvas.set_line_style({line_width, 0.55, 0.02});
                draw_hair(canvas, strands);
            });
        for (auto& w : workers)
            w.join();
        preview::write_image(image, out_file);
        const auto t2 = std::chrono::steady_clock::now();

        const auto ms = [](auto d) { return std::chrono::duration<double, std::milli>(d).count(); };
        std::printf("%s: %zu wisps, %zu strands, %zu points; generated in %.0f ms, rendered %zu "
                    "view(s) in %.0f ms -> %s\n",
                    style_file.c_str(), strands.wisps.size(), strands.strand_count(),
                    strands.point_count(), ms(t1 - t0), views.size(), ms(t2 - t1),
                    out_file.c_str());
        return 0;
    }
    catch (const hair::HairError& e)
    {
        std::fprintf(stderr, "render_style: %s\n", e.what());
        return 3;
    }
    catch (const std::exception& e)
    {
        std::fprintf(stderr, "render_style: %s\n", e.what());
        return 1;
    }
}
