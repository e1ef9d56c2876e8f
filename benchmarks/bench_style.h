#pragma once
// The benchmarks' style on the default head (bench_generation, bench_compare): about one wisp per
// 24 scalp triangles, the density set for a given strand count.

#include <algorithm>
#include <string>

#include <glm/geometric.hpp>

#include "hair/head/head.h"
#include "hair/style/style_editing.h"
#include "hair/generation/wisp_generator.h"

namespace bench {

inline const hair::Head& default_head()
{
    static const hair::Head head =
        hair::Head::load(std::string(HAIR_DATA_DIR) + "/mannequin_head.obj", {"cm", 1.0});
    return head;
}

// About one wisp per 24 scalp triangles, each key strand leaving along the scalp normal and
// bending backwards and down, with the density set to give `strands` in total.
inline hair::StyleDocument make_style(const hair::Head& head, int strands, int control_points,
                                      int sps)
{
    hair::StyleDocument doc = hair::edit::new_document(head, "bench");
    const auto& scalp = head.scalp_triangles();
    const double density = strands / head.scalp_area_cm2();
    for (std::size_t first = 0; first < scalp.size(); first += 24)
    {
        hair::Wisp w;
        w.id = static_cast<std::uint32_t>(doc.wisps.size() + 1);
        for (std::size_t t = first; t < std::min(first + 24, scalp.size()); ++t)
            w.triangles.push_back(scalp[t]);
        const glm::dvec3 root = hair::triangle_centroid(head.mesh(), w.triangles[0]);
        const glm::dvec3 n = head.closest_scalp_point(root).normal;
        for (int i = 0; i < control_points; ++i)
        {
            const double s = 1.5 * i;
            w.control_points.push_back(
                {root + s * n + glm::dvec3(0.0, -0.04 * s * s, -0.02 * s * s), {1, 0, 0, 0}});
        }
        w.params.density = density;
        w.params.samples_per_segment = sps;
        w.params.max_offset = 0.2;
        w.params.offset_growth = 0.05;
        w.params.length_sd = 0.02;
        doc.wisps.push_back(std::move(w));
    }
    return doc;
}

} // namespace bench
