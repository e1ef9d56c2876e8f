#include "hair/style/brushes.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "hair/base/errors.h"
#include "hair/style/style_editing.h"

namespace hair::edit {

namespace {

bool finite(const glm::dvec2& v)
{
    return std::isfinite(v.x) && std::isfinite(v.y);
}

bool finite(const glm::dvec3& v)
{
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Distance from `p` to the segment a-b (a point when they are equal).
double distance_to_segment(const glm::dvec2& p, const glm::dvec2& a, const glm::dvec2& b)
{
    const glm::dvec2 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * ab));
}

} // namespace

const char* to_string(BrushKind kind)
{
    switch (kind)
    {
    case BrushKind::Comb:
        return "comb";
    case BrushKind::Length:
        return "length";
    case BrushKind::Smooth:
        return "smooth";
    }
    return "unknown";
}

double brush_weight(const BrushSettings& settings, double distance)
{
    return settings.strength * proportional_falloff(distance / settings.radius);
}

std::map<std::uint32_t, std::vector<glm::dvec3>>
brush_step(const StyleDocument& doc, const std::vector<std::uint32_t>& wisps,
           const BrushSettings& settings, const BrushView& view, const glm::dvec2& from,
           const glm::dvec2& to)
{
    if (!(settings.radius > 0.0) || !std::isfinite(settings.radius))
        throw InvalidInputException("brush: the radius must be a finite number of pixels > 0");
    if (!(settings.strength > 0.0 && settings.strength <= 1.0))
        throw InvalidInputException("brush: the strength must be in (0, 1]");
    if (!finite(from) || !finite(to))
        throw InvalidInputException("brush: the stroke's positions are not finite");
    if (!view.project)
        throw InvalidInputException("brush: the view has no projection");
    if (settings.kind == BrushKind::Comb && !view.unproject_motion)
        throw InvalidInputException("brush: combing needs the view's unprojection");

    const glm::dvec2 motion = to - from;
    const double travel = glm::length(motion);
    std::map<std::uint32_t, std::vector<glm::dvec3>> out;
    for (std::uint32_t id : wisps)
    {
        const Wisp* w = doc.find_wisp(id);
        if (!w || w->control_points.size() < 2)
            continue;
        const std::size_t n = w->control_points.size();
        std::vector<glm::dvec3> before(n);
        for (std::size_t i = 0; i < n; ++i)
            before[i] = w->control_points[i].position;
        std::vector<double> weight(n, 0.0);
        double largest = 0.0;
        for (std::size_t i = 1; i < n; ++i)
        {
            if (view.reachable && !view.reachable(before[i]))
                continue;
            const glm::dvec2 s = view.project(before[i]);
            if (!finite(s))
                continue;
            weight[i] = brush_weight(settings, distance_to_segment(s, from, to));
            largest = std::max(largest, weight[i]);
        }
        if (largest == 0.0)
            continue;

        std::vector<glm::dvec3> after = before;
        switch (settings.kind)
        {
        case BrushKind::Comb:
        {
            if (travel == 0.0)
                continue;
            for (std::size_t i = 1; i < n; ++i)
                if (weight[i] > 0.0)
                    after[i] += weight[i] * view.unproject_motion(before[i], motion);
            // Keep each segment's length: the strand turns where it is combed.
            for (std::size_t i = 1; i < n; ++i)
            {
                const double length = glm::length(before[i] - before[i - 1]);
                const glm::dvec3 d = after[i] - after[i - 1];
                const double now = glm::length(d);
                if (now > 0.0 && std::isfinite(now))
                    after[i] = after[i - 1] + (length / now) * d;
            }
            break;
        }
        case BrushKind::Length:
        {
            if (travel == 0.0)
                continue;
            double scale = 1.0 + largest * travel / settings.radius;
            if (settings.invert)
                scale = 1.0 / scale;
            for (std::size_t i = 1; i < n; ++i)
                after[i] = before[0] + scale * (before[i] - before[0]);
            break;
        }
        case BrushKind::Smooth:
            for (std::size_t i = 1; i + 1 < n; ++i)
                after[i] = before[i] +
                           0.5 * weight[i] * (0.5 * (before[i - 1] + before[i + 1]) - before[i]);
            break;
        }
        after[0] = before[0];
        if (view.constrain)
            for (std::size_t i = 1; i < n; ++i)
                if (after[i] != before[i])
                    after[i] = view.constrain(after[i]);
        bool usable = after != before;
        for (std::size_t i = 1; i < n && usable; ++i)
            usable = finite(after[i]) && after[i] != after[i - 1];
        if (usable)
            out.emplace(id, std::move(after));
    }
    return out;
}

} // namespace hair::edit
