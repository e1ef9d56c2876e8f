#include "hair/geometry/catmull_rom.h"

#include <cmath>
#include <string>

#include <glm/geometric.hpp>

#include "hair/base/errors.h"

namespace hair {

namespace {

// (b - a) / dt, or zero for coincident knots: a zero-length chord contributes no direction.
glm::dvec3 slope(const glm::dvec3& a, const glm::dvec3& b, double dt)
{
    return dt > 0.0 ? (b - a) / dt : glm::dvec3(0.0);
}

} // namespace

CatmullRomSpline::CatmullRomSpline(std::vector<glm::dvec3> control_points,
                                   Parameterization parameterization)
    : points_(std::move(control_points))
{
    if (points_.size() < 2)
        throw InvalidInputException("Catmull-Rom spline needs at least 2 control points, got " +
                                    std::to_string(points_.size()));
    for (std::size_t i = 0; i < points_.size(); ++i)
        for (int c = 0; c < 3; ++c)
            if (!std::isfinite(points_[i][c]))
                throw InvalidInputException("Catmull-Rom control point " + std::to_string(i) +
                                            " has a non-finite coordinate");

    const std::size_t n = points_.size();
    // Phantom end points keep the end tangents pointing along the end chords.
    std::vector<glm::dvec3> p(n + 2);
    p[0] = 2.0 * points_[0] - points_[1];
    for (std::size_t i = 0; i < n; ++i)
        p[i + 1] = points_[i];
    p[n + 1] = 2.0 * points_[n - 1] - points_[n - 2];

    // Knots: uniform t_i = i; centripetal t_{i+1} = t_i + |P_{i+1} - P_i|^(1/2).
    std::vector<double> knot(n + 2, 0.0);
    for (std::size_t i = 1; i < n + 2; ++i)
    {
        const double step = parameterization == Parameterization::Uniform
                                ? 1.0
                                : std::sqrt(glm::length(p[i] - p[i - 1]));
        knot[i] = knot[i - 1] + step;
    }

    segments_.resize(n - 1);
    for (std::size_t s = 0; s + 1 < n; ++s)
    {
        const glm::dvec3 &p0 = p[s], &p1 = p[s + 1], &p2 = p[s + 2], &p3 = p[s + 3];
        const double t0 = knot[s], t1 = knot[s + 1], t2 = knot[s + 2], t3 = knot[s + 3];
        const double span = t2 - t1;
        // Hermite tangents of the Barry-Goldman pyramid, scaled to the local parameter. With
        // uniform knots they reduce to (P2 - P0) / 2 and (P3 - P1) / 2: the paper's matrix.
        const glm::dvec3 m1 =
            parameterization == Parameterization::Uniform
                ? 0.5 * (p2 - p0)
                : span * (slope(p0, p1, t1 - t0) - slope(p0, p2, t2 - t0) + slope(p1, p2, t2 - t1));
        const glm::dvec3 m2 =
            parameterization == Parameterization::Uniform
                ? 0.5 * (p3 - p1)
                : span * (slope(p1, p2, t2 - t1) - slope(p1, p3, t3 - t1) + slope(p2, p3, t3 - t2));
        segments_[s] = Hermite{p1, p2, m1, m2, span};
    }
}

glm::dvec3 CatmullRomSpline::evaluate(std::size_t segment, double t) const
{
    const Hermite& h = segments_[segment];
    const double t2 = t * t, t3 = t2 * t;
    const double h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    const double h10 = t3 - 2.0 * t2 + t;
    const double h01 = -2.0 * t3 + 3.0 * t2;
    const double h11 = t3 - t2;
    return h00 * h.p0 + h10 * h.m0 + h01 * h.p1 + h11 * h.m1;
}

glm::dvec3 CatmullRomSpline::derivative(std::size_t segment, double t) const
{
    const Hermite& h = segments_[segment];
    const double t2 = t * t;
    const double d00 = 6.0 * t2 - 6.0 * t;
    const double d10 = 3.0 * t2 - 4.0 * t + 1.0;
    const double d01 = -6.0 * t2 + 6.0 * t;
    const double d11 = 3.0 * t2 - 2.0 * t;
    return d00 * h.p0 + d10 * h.m0 + d01 * h.p1 + d11 * h.m1;
}

glm::dvec3 CatmullRomSpline::knot_derivative(std::size_t segment, double t) const
{
    const double span = segments_[segment].knot_span;
    return span > 0.0 ? derivative(segment, t) / span : glm::dvec3(0.0);
}

glm::dvec3 CatmullRomSpline::tangent_at_control_point(std::size_t i) const
{
    const glm::dvec3 d = i + 1 < points_.size() ? derivative(i, 0.0) : derivative(i - 1, 1.0);
    const double len = glm::length(d);
    if (len > 0.0)
        return d / len;
    // Only for coincident control points; fall back to the first non-zero chord.
    for (std::size_t k = 0; k + 1 < points_.size(); ++k)
    {
        const glm::dvec3 chord = points_[k + 1] - points_[k];
        if (glm::length(chord) > 0.0)
            return glm::normalize(chord);
    }
    return {0.0, 1.0, 0.0};
}

SampledCurve sample_curve(const CatmullRomSpline& spline, int samples_per_segment)
{
    if (samples_per_segment < 1)
        throw InvalidInputException("samples per segment must be >= 1, got " +
                                    std::to_string(samples_per_segment));
    const std::size_t segments = spline.segment_count();
    const std::size_t count = segments * static_cast<std::size_t>(samples_per_segment) + 1;
    SampledCurve curve;
    curve.positions.reserve(count);
    curve.tangents.reserve(count);
    curve.parameter.reserve(count);
    curve.arc_length.reserve(count);
    const double inv = 1.0 / samples_per_segment;
    for (std::size_t s = 0; s < segments; ++s)
    {
        const int last = s + 1 == segments ? samples_per_segment : samples_per_segment - 1;
        for (int k = 0; k <= last; ++k)
        {
            const double t = k * inv;
            // Interpolating spline: the sample at t = 0 is exactly control point s.
            curve.positions.push_back(spline.evaluate(s, t));
            glm::dvec3 d = spline.derivative(s, t);
            const double len = glm::length(d);
            curve.tangents.push_back(len > 0.0 ? d / len : glm::dvec3(0.0));
            curve.parameter.push_back(static_cast<double>(s) + t);
        }
    }
    // A zero derivative (coincident points) has no direction: borrow the previous sample's.
    for (std::size_t i = 0; i < curve.tangents.size(); ++i)
        if (curve.tangents[i] == glm::dvec3(0.0))
            curve.tangents[i] = i > 0 ? curve.tangents[i - 1] : spline.tangent_at_control_point(0);
    double acc = 0.0;
    curve.arc_length.push_back(0.0);
    for (std::size_t i = 1; i < curve.positions.size(); ++i)
    {
        acc += glm::length(curve.positions[i] - curve.positions[i - 1]);
        curve.arc_length.push_back(acc);
    }
    return curve;
}

} // namespace hair
