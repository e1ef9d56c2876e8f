#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "hair/head/head.h"
#include "hair/style/style_document.h"

namespace hair {

//! Fill the scalp in one step (issue 13): the scalp split into N contiguous wisps of near-equal
//! area, each with a key strand combed by a direction field (gravity, a parting, a flow) and
//! draped over the head without entering it. Everything here is deterministic: the same head,
//! triangles and options give the same wisps on every machine and thread count.

//! Where the parting line runs.
enum class PartingPreset
{
    None,   //!< no parting: hair falls away from the crown
    Centre, //!< along the middle of the head, front hairline to crown
    Left,   //!< on the subject's left (+X), a third of the way from the middle to the side
    Right   //!< on the subject's right (-X)
};

//! "none", "centre", "left", "right".
const char* to_string(PartingPreset p);
//! Parses "none", "centre" (or "center"), "left", "right".
//! \throw InvalidInputException naming the accepted values.
PartingPreset parse_parting_preset(const std::string& text);

//! The overall flow: "down" (0, -1, 0), "back" (0, 0, -1), "forward" (0, 0, 1) or "X,Y,Z"
//! (any non-zero finite vector, normalised).
//! \throw InvalidInputException for anything else.
glm::dvec3 parse_flow(const std::string& text);

//! How the key strands are combed and the scalp divided.
struct FillOptions
{
    int wisps{400};         //!< number of wisps, >= 1 and <= the number of scalp triangles
    double length_cm{10.0}; //!< key strand length, cm (converted with the head's units)
    int control_points{0};  //!< per key strand; 0 = the style default, more for long hair
    PartingPreset parting{PartingPreset::Centre};
    //! A parting line the user drew: points on (or near) the scalp in head units, in order.
    //! Two or more points replace the preset.
    std::vector<glm::dvec3> parting_line;
    glm::dvec3 flow{0.0, 0.0, -1.0}; //!< overall flow direction (normalised; zero = none)
    double gravity_weight{1.0};      //!< weight of gravity (-Y) in the direction field
    double parting_weight{1.5};      //!< weight of "away from the parting", strongest at it
    double flow_weight{0.6};         //!< weight of the overall flow
    double margin_cm{0.2};           //!< how far outside the head the key strands stay, cm
    std::uint64_t seed{1};           //!< seeds the partition (same seed, same wisps)
    //! With FillMode::ReplaceAll, a piece of the scalp (connected over shared edges) whose area
    //! is below this fraction of the mean wisp area (the scalp's area / wisps) gets no wisp and
    //! stays bare: a wisp there could not be near the others' area (MakeHuman's scalp has a piece
    //! of 3% of a wisp). 0 gives every piece a wisp. In [0, 1]; the largest piece is always
    //! filled. FillMode::FreeScalp fills every gap the wisps there leave.
    double min_piece_fraction{0.25};
};

//! Checks the options' ranges. \throw InvalidInputException naming the option.
void validate_fill_options(const FillOptions& options);

//! The scalp divided: each wisp's triangles, the first the one nearest its area centroid (it
//! roots the key strand), the others ascending.
struct ScalpPartition
{
    std::vector<std::vector<std::uint32_t>> wisps;
    std::vector<double> areas; //!< each wisp's area, head units squared
    int components{0};         //!< connected pieces of the scalp (over shared edges)
};

//! Splits `triangles` (scalp triangles of `head`, each at most once) into `count` wisps that
//! are each connected over shared edges and of near-equal area: seeds by area-weighted
//! k-means++ on the centroids, Lloyd iterations of geodesic (Dijkstra over the triangle graph)
//! Voronoi regions, additive weights that balance the areas, then boundary triangles moved from
//! larger to smaller neighbours while both stay connected. Disconnected pieces of the scalp get
//! wisps in proportion to their area (at least one each while there are wisps to give). Every
//! triangle ends in exactly one wisp. Balance is limited by the triangles themselves: a wisp
//! is never smaller than its largest triangle.
//! \throw InvalidInputException for count < 1, more wisps than triangles, an empty list, a
//! triangle that is not on the scalp or is listed twice.
ScalpPartition partition_scalp(const Head& head, const std::vector<std::uint32_t>& triangles,
                               int count, std::uint64_t seed);

//! The parting line of a preset on this head: points on the scalp from the front hairline to
//! the crown (empty for PartingPreset::None).
std::vector<glm::dvec3> parting_line(const Head& head, PartingPreset preset);

//! A parting line the user drew as a strip of triangles (painted with the selection brush, or a
//! list of indices): the triangles' centroids ordered along their principal axis (area-weighted;
//! pointing to the face, +Z, where the axis allows, else up, +Y, else +X), averaged in bins about
//! 1 cm long (2 to 64 of them; empty bins skipped) and each average moved to the closest scalp
//! point. For a strip that runs one way (a parting), the polyline follows it in order.
//! 	hrow InvalidInputException for a triangle out of range, fewer than 2 distinct triangles,
//! or triangles whose centroids do not spread along a line (all at one place).
std::vector<glm::dvec3> parting_line_from_triangles(const Head& head,
                                                    const std::vector<std::uint32_t>& triangles);

//! The direction field of the options on this head, evaluated at surface points.
class CombField
{
public:
    CombField(const Head& head, const FillOptions& options);
    //! The combing direction at `p` with the outward normal `normal` (unit, not projected).
    glm::dvec3 direction(const glm::dvec3& p, const glm::dvec3& normal) const;
    const std::vector<glm::dvec3>& parting() const { return parting_; }

private:
    FillOptions options_;
    std::vector<glm::dvec3> parting_;
    glm::dvec3 flow_{0.0};
    glm::dvec3 crown_{0.0};
    double falloff_{1.0};
};

//! A key strand for a wisp rooted at the centre of `root_triangle`: traced in small steps along
//! the field (projected onto the surface near the head), each step pushed out of the head by
//! the margin (head.volume()), then resampled at `control_points` points with equal chords so
//! that the control polygon is `length_cm` long; control points are pushed further out where
//! the Catmull-Rom spline between them (`params`' parameterisation, at the samples the
//! generator takes: samples_per_segment a segment) would come within a quarter of the margin
//! of the surface.
std::vector<ControlPoint> comb_key_strand(const Head& head, const CombField& field,
                                          std::uint32_t root_triangle, double length_cm,
                                          int control_points, double margin_cm,
                                          const DistributionParams& params);

//! The control points a key strand of `length_cm` gets: at least `minimum`, and one every
//! 1.5 cm of length (so that the spline follows the head), at most max_control_points.
int fill_control_point_count(double length_cm, int minimum);

//! What fill_document does with the wisps already there.
enum class FillMode
{
    ReplaceAll, //!< remove every wisp, fill the whole scalp
    FreeScalp   //!< keep the wisps, fill only the scalp triangles no wisp covers
};

//! The new wisps of a fill of `doc` (not added): ids from doc.next_wisp_id() on, named
//! "fill <id>", distinct colours, the document's default parameters, key strands of
//! `options.length_cm`. The scalp is the document's own scalp list when it has one, else the
//! head's; with FreeScalp only its triangles no wisp of `doc` has.
//! \throw InvalidInputException for bad options, no free scalp, or too many wisps.
std::vector<Wisp> fill_wisps(const StyleDocument& doc, const Head& head, const FillOptions& options,
                             FillMode mode);

//! fill_wisps applied: ReplaceAll replaces doc.wisps, FreeScalp appends.
void fill_document(StyleDocument& doc, const Head& head, const FillOptions& options, FillMode mode);

//! The figures of a fill (for tests, the benchmark and `hairgen fill`).
struct FillReport
{
    double scalp_area{0.0};   //!< head units squared
    double covered_area{0.0}; //!< area of the scalp triangles in some wisp
    double mean_area{0.0};
    double min_area_ratio{0.0};      //!< smallest wisp area / mean
    double max_area_ratio{0.0};      //!< largest wisp area / mean
    std::size_t shared_triangles{0}; //!< triangles in more than one wisp
    std::size_t disconnected_wisps{0};
    double min_key_strand_distance{0.0}; //!< smallest signed distance of a spline sample
};

//! Measures `wisps` against the scalp `scalp` (triangle list) of `head`; key strand splines
//! sampled as the generator samples them (each wisp's samples per segment), the root (on the
//! surface) left out.
FillReport measure_fill(const Head& head, const std::vector<std::uint32_t>& scalp,
                        const std::vector<Wisp>& wisps);

} // namespace hair
