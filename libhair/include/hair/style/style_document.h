#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "hair/geometry/catmull_rom.h"
#include "hair/head/head.h"
#include "hair/base/text.h"
#include "hair/base/units.h"

namespace hair {

//! Limits shared by the parser and the editing API, so that whatever can be edited can be saved
//! and loaded again.
constexpr std::size_t max_control_points = 1000; //!< per key strand
constexpr double max_coordinate = 1e9; //!< |coordinate| in head units, and parameter lengths in cm
constexpr double max_head_margin_cm = 5.0; //!< HeadCollision::margin

//! How member roots are spread over a wisp's triangles.
enum class RootSampling
{
    Uniform,
    BlueNoise
};

//! How the phase of a curl or a wave is chosen.
enum class ShapePhase
{
    Random, //!< drawn per member (its own stream), so the members' curls are out of step
    Shared  //!< drawn once per wisp, so the members curl in step
};

//! Curl: each member winds on a helix about the key strand, in the key strand's
//! rotation-minimising frame. Grows in over the first segment as the offsets do.
struct CurlOperator
{
    bool enabled{false};
    double radius{0.4}; //!< helix radius, cm, in (0, 1e9]
    double pitch{1.2};  //!< key strand arc length per turn, cm, in (0, 1e9]
    ShapePhase phase{ShapePhase::Random};

    bool operator==(const CurlOperator&) const = default;
};

//! Wave: a planar sinusoid across the key strand, in a plane drawn once per wisp.
struct WaveOperator
{
    bool enabled{false};
    double amplitude{0.5};  //!< cm, in (0, 1e9]
    double wavelength{4.0}; //!< key strand arc length per period, cm, in (0, 1e9]
    ShapePhase phase{ShapePhase::Shared};

    bool operator==(const WaveOperator&) const = default;
};

//! Twist: the members' offsets rotate about the key strand as it goes.
struct TwistOperator
{
    bool enabled{false};
    double turns_per_cm{0.1}; //!< turns per cm of key strand, in [-1e3, 1e3] (sign = handedness)

    bool operator==(const TwistOperator&) const = default;
};

//! Clump: members are drawn towards the key strand near the tips. At key strand arc length
//! fraction f the distance from the key strand is scaled by 1 - strength * profile(f), profile(f) =
//! 0 before `start`, ((f - start) / (1 - start))^exponent after it.
struct ClumpOperator
{
    bool enabled{false};
    double strength{0.5}; //!< in [0, 1]; 1 = the tips meet the key strand
    double start{0.3};    //!< arc length fraction where the clump begins, in [0, 1)
    double exponent{1.0}; //!< profile exponent, in [0.1, 10]

    bool operator==(const ClumpOperator&) const = default;
};

//! Frizz: smooth noise across the key strand, growing linearly from the root to the tip, where its
//! RMS is `amplitude`. A sum of 4 sinusoids per direction, frequencies in [0.5, 1.5] frequency.
struct FrizzOperator
{
    bool enabled{false};
    double amplitude{0.1}; //!< RMS at the tip, cm, in (0, 1e9]
    double frequency{1.0}; //!< mean cycles per cm of key strand, in (0, 1e3]

    bool operator==(const FrizzOperator&) const = default;
};

//! Shape operators of a wisp (issue 13), all off by default: the paper's model. Applied to each
//! member after its offsets, in this order: twist, curl, wave, frizz, clump; then the member is
//! cut at its drawn length (so its own arc length stays the drawn length).
struct ShapeOperators
{
    CurlOperator curl;
    WaveOperator wave;
    TwistOperator twist;
    ClumpOperator clump;
    FrizzOperator frizz;

    //! True when at least one operator is enabled.
    bool any_enabled() const
    {
        return curl.enabled || wave.enabled || twist.enabled || clump.enabled || frizz.enabled;
    }
    bool operator==(const ShapeOperators&) const = default;
};

//! The statistical parameters of one wisp (section 3 of the paper). Lengths in centimetres
//! whatever the head's units (see units.h): the generator converts them to head units with the
//! head's LengthUnit, so a wisp with the same parameters is the same physical hair on any head.
struct DistributionParams
{
    double density{120.0};       //!< strands per cm^2 of scalp, in [0, 2000]
    double length_sd{0.02};      //!< std. deviation of member length / key length, in [0, 1]
    double max_offset{0.15};     //!< radius of the ball the initial offset is drawn from, cm
    double offset_growth{0.05};  //!< offset length added per control point, cm
    double shape_variation{0.0}; //!< per-control-point jitter radius, cm; 0 = off
    int samples_per_segment{4};  //!< polyline points per spline segment, in [1, 64]
    Parameterization parameterization{Parameterization::Uniform};
    RootSampling root_sampling{RootSampling::Uniform};
    ShapeOperators shape; //!< curl, wave, twist, clump, frizz; all off by default

    bool operator==(const DistributionParams&) const = default;
};

//! One control point of a key strand and the user's rotation of its styling frame.
struct ControlPoint
{
    glm::dvec3 position{0.0};
    //! Rotation applied to the default styling frame, in that frame's own coordinates
    //! (x = tangent, y = scalp normal, z = their cross product). Identity = default frame.
    glm::dquat frame_rotation{1.0, 0.0, 0.0, 0.0};

    bool operator==(const ControlPoint&) const = default;
};

//! A wisp: a group of scalp triangles and the key strand that shapes its members.
struct Wisp
{
    std::uint32_t id{0}; //!< unique in the document, stable across edits
    std::string name;
    std::array<float, 3> colour{0.35f, 0.22f, 0.12f}; //!< linear RGB in [0, 1]
    std::vector<std::uint32_t> triangles;     //!< scalp triangles; the first roots the key strand
    std::vector<ControlPoint> control_points; //!< at least 2; [0] is the root
    DistributionParams params;
    std::uint64_t seed{0}; //!< per-wisp seed, mixed with the style seed
    //! Live symmetry: the id of the wisp's mirror twin, or none. A link is symmetric (the twin's
    //! mirror_of names this wisp) and validate_symmetry_links checks it; generation does not
    //! read it.
    std::optional<std::uint32_t> mirror_of;

    bool operator==(const Wisp&) const = default;
};

//! The wisp for messages: `wisp 3 "fringe"`, or `wisp 3` when it has no name.
inline std::string wisp_label(const Wisp& wisp)
{
    return wisp_label(wisp.id, wisp.name);
}

//! Defaults for new wisps.
struct StyleDefaults
{
    DistributionParams params;
    double new_wisp_length{3.0};    //!< key strand length of a new wisp, cm (any head's units)
    int new_wisp_control_points{4}; //!< control points of a new wisp (>= 2)

    bool operator==(const StyleDefaults&) const = default;
};

//! Keeping hair out of the head (issue 13). When enabled, every member point after the root
//! that lies inside the head or closer to its surface than `margin` is moved out along the
//! surface normal (Head::volume) to `margin`, the moved points are relaxed once towards their
//! neighbours, and the member is then cut to its drawn length as always, so the length model stays
//! exact and the output bit-reproducible. Key strand control points that an edit puts inside are
//! moved out to `margin` as well (style_editing.h).
struct HeadCollision
{
    bool enabled{false}; //!< off where a style file does not say (older styles); on in new styles
    double margin{0.1};  //!< cm, in [0, max_head_margin_cm]

    bool operator==(const HeadCollision&) const = default;
};

//! Which head a style was made on.
struct HeadReference
{
    std::string path;     //!< as written; relative paths are relative to the style file
    std::string sha256;   //!< content hash of the head file, empty = unchecked
    Plane symmetry_plane; //!< mirror plane

    bool operator==(const HeadReference&) const = default;
};

//! A hairstyle: everything needed to regenerate the same strands bit for bit. Read and written
//! as JSON by style_json.h.
struct StyleDocument
{
    static constexpr const char* format_name = "hair-studio-style";
    //! The version written. Version 3 has the parameter lengths (`max_offset`, `offset_growth`,
    //! `shape_variation`, `new_wisp_length`) in centimetres; version 2 had them in head units.
    //! Version 2 keeps the length unit with the head it describes (`head.units`); version 1 had
    //! it at the top level (`units`). Older versions are read through migrate_style_json.
    static constexpr int format_version = 3;
    static constexpr int oldest_format_version = 1;

    std::string name;
    HeadReference head;
    LengthUnit units;                 //!< the head's units
    std::vector<std::uint32_t> scalp; //!< scalp triangles (sorted, unique)
    StyleDefaults defaults;
    std::uint64_t seed{1}; //!< style seed
    HeadCollision collision;
    std::vector<Wisp> wisps;
    //! Live symmetry: while on, an edit of a linked wisp (Wisp::mirror_of) is followed by its
    //! twin through the head's symmetry plane (edit::propagate_symmetry); off keeps the links
    //! without following them.
    bool live_symmetry{true};

    bool operator==(const StyleDocument&) const = default;

    const Wisp* find_wisp(std::uint32_t id) const;
    Wisp* find_wisp(std::uint32_t id);
    //! Smallest id not used by any wisp.
    std::uint32_t next_wisp_id() const;
};

//! Checks the document against a head: triangle and scalp indices in range, every wisp triangle
//! on the scalp (the document's own scalp list when it has one, else the head's), units equal,
//! hash equal (when both are known).
//! \throw DocumentException naming the wisp and field.
void validate_against_head(const StyleDocument& doc, const Head& head);

//! Checks the mirror twin links: each Wisp::mirror_of names another wisp of the document whose
//! own mirror_of names this one (so no wisp is in two links and none is linked to itself).
//! \throw DocumentException naming the wisp (`wisps[i] (id N "name").mirror_of`).
void validate_symmetry_links(const StyleDocument& doc);

//! Parameter ranges, shared by validation and the editing API.
//! \throw InvalidInputException naming `where` and the parameter.
void validate_params(const DistributionParams& params, const std::string& where);

const char* to_string(Parameterization p);
const char* to_string(RootSampling r);
const char* to_string(ShapePhase p);

} // namespace hair
