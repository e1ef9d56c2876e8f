#pragma once

#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>

namespace hair {

//! How a key strand's Catmull-Rom spline is parameterised.
enum class Parameterization
{
    Uniform,
    Centripetal
};

//! A Catmull-Rom spline through its control points (at least 2). Segment i runs from control
//! point i to i+1; the end segments use phantom points P(-1) = 2 P0 - P1 and
//! P(n) = 2 P(n-1) - P(n-2). Uniform parameterisation is the paper's formula (with its printed
//! `0.2 * P1` read as `2 * P1`); centripetal (alpha = 1/2, Barry-Goldman knots) has no cusps
//! or self-intersections within a segment. Both are evaluated in cubic Hermite form.
class CatmullRomSpline
{
public:
    //! \throw InvalidInputException for fewer than 2 points or a non-finite coordinate.
    CatmullRomSpline(std::vector<glm::dvec3> control_points, Parameterization parameterization);

    std::size_t segment_count() const { return points_.size() - 1; }
    const std::vector<glm::dvec3>& control_points() const { return points_; }

    //! Position on segment `segment` at local parameter t in [0, 1].
    glm::dvec3 evaluate(std::size_t segment, double t) const;
    //! Derivative with respect to the local parameter t.
    glm::dvec3 derivative(std::size_t segment, double t) const;
    //! Derivative with respect to the global knot parameter (C1-continuous across joins).
    glm::dvec3 knot_derivative(std::size_t segment, double t) const;
    //! Unit tangent at control point i (direction of the derivative there).
    glm::dvec3 tangent_at_control_point(std::size_t i) const;

private:
    struct Hermite
    {
        glm::dvec3 p0, p1, m0, m1;
        double knot_span;
    };
    std::vector<glm::dvec3> points_;
    std::vector<Hermite> segments_;
};

//! A spline sampled at equally spaced local parameter values.
struct SampledCurve
{
    std::vector<glm::dvec3> positions;
    std::vector<glm::dvec3> tangents; //!< unit tangents of the spline at each sample
    std::vector<double> parameter;    //!< global parameter u = segment + t, in [0, n-1]
    std::vector<double> arc_length;   //!< cumulative polyline length, arc_length[0] = 0
};

//! Samples `samples_per_segment` points per segment (t = k / samples_per_segment) plus the end
//! point: (n - 1) * samples_per_segment + 1 points. Arc length is first-order (chord sums).
//! \throw InvalidInputException when samples_per_segment < 1.
SampledCurve sample_curve(const CatmullRomSpline& spline, int samples_per_segment);

} // namespace hair
