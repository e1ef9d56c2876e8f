#pragma once
// The point match's options (hair_compare.h: point_match, CompareOptions::point_match), apart so
// that provenance records can hold them without the comparison's header.

#include <cstddef>
#include <vector>

namespace hair {

//! One pair of thresholds of the point match (point_match): a point matches when a point of the
//! other set lies within `distance_cm` of it and their directions differ by at most `angle_deg`.
struct PointMatchThreshold
{
    double distance_cm{0.2}; //!< d, cm; finite and > 0
    double angle_deg{20.0};  //!< theta, degrees; in [0, 180]

    bool operator==(const PointMatchThreshold&) const = default;
};

//! The thresholds strand-reconstruction papers report: (2 mm, 20 deg), (3 mm, 30 deg) and
//! (4 mm, 40 deg), i.e. {0.2, 20}, {0.3, 30}, {0.4, 40} in cm and degrees.
std::vector<PointMatchThreshold> default_point_match_thresholds();

//! Most thresholds of one point match (PointMatchOptions::thresholds).
constexpr std::size_t max_point_match_thresholds = 16;

//! Options of the point match (point_match, CompareOptions::point_match).
struct PointMatchOptions
{
    //! h: the points are taken every h of arc length along each strand, from its root (cm); 0
    //! takes the strands' own points instead. Finite and >= 0. A fixed spacing makes sets with
    //! different point counts (a capture at 100 points a strand, a generator at 33) compare
    //! fairly. The default, 0.2 cm, is the smallest default distance: two strands along the same
    //! curve sampled from different starting points have every point within 0.1 cm (h / 2) of
    //! one of the other's.
    double spacing_cm{0.2};
    //! The (d, theta) pairs to score, in this order; 1 to max_point_match_thresholds of them.
    std::vector<PointMatchThreshold> thresholds = default_point_match_thresholds();

    bool operator==(const PointMatchOptions&) const = default;
};

//! \throw InvalidInputException naming the option out of range (a spacing that is negative or not
//! finite, no thresholds or more than max_point_match_thresholds, a distance that is not finite
//! and > 0, an angle outside [0, 180]).
void validate_point_match_options(const PointMatchOptions& options);

} // namespace hair
