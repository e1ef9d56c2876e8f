#pragma once
// Parameter sweeps: the grammar of one varied parameter (`WISP.PARAM=START:STOP:STEP`), the values
// it stands for, the grid of runs (every combination of the values and the seeds, numbered), and
// setting a wisp parameter of a style by name. `hairgen sweep` is built on it;
// docs/experiments.md describes the grammar, how values are computed and how runs are numbered.
// Nothing here prints; everything is the same on every machine.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hair/style/style_document.h"

namespace hair {

//! A numeric field of DistributionParams that a sweep can set.
enum class SweepParameter
{
    Density,
    LengthSd,
    MaxOffset,
    OffsetGrowth,
    ShapeVariation,
    SamplesPerSegment, //!< an integer: every value must be a whole number
    // The shape operators' numbers (ShapeOperators): setting one turns its operator on in the
    // wisps it targets, so that a sweep of it shapes the hair (an operator that is off ignores
    // its numbers). Lengths in cm, frequencies per cm.
    CurlRadius,
    CurlPitch,
    WaveAmplitude,
    WaveWavelength,
    TwistTurnsPerCm,
    ClumpStrength,
    ClumpStart,
    ClumpExponent,
    FrizzAmplitude,
    FrizzFrequency,
};

//! The name in sweeps and provenance: the field's name in the style file ("density", "length_sd",
//! "max_offset", "offset_growth", "shape_variation", "samples_per_segment") or, for a shape
//! operator's number, the operator and the field joined by "_" ("curl_radius", "curl_pitch",
//! "wave_amplitude", "wave_wavelength", "twist_turns_per_cm", "clump_strength", "clump_start",
//! "clump_exponent", "frizz_amplitude", "frizz_frequency").
const char* to_string(SweepParameter p);

//! Every name above, comma-separated, for messages.
std::string sweep_parameter_list();

//! Whether the parameter is a length that older files gave in head units (max_offset,
//! offset_growth, shape_variation): in cm since style format version 3, provenance and sweep
//! definition version 2; in head units before. The shape operators' numbers came later and are
//! always in cm: false for them.
bool is_length_parameter(SweepParameter p);

//! The parameter named `name` (the names above), or nothing.
std::optional<SweepParameter> sweep_parameter_from_string(std::string_view name);

//! A parameter of one wisp, or of every wisp.
struct ParameterTarget
{
    std::optional<std::uint32_t> wisp; //!< a wisp id; nothing = every wisp of the style ("all")
    SweepParameter parameter{SweepParameter::Density};

    bool operator==(const ParameterTarget&) const = default;
};

//! "100.density", "all.length_sd".
std::string to_string(const ParameterTarget& target);

//! One varied parameter: a target and an inclusive range of values.
struct ParameterRange
{
    ParameterTarget target;
    double start{0.0};
    double stop{0.0}; //!< >= start
    double step{0.0}; //!< > 0; 0 when the range is a single value (start == stop)

    bool operator==(const ParameterRange&) const = default;
};

//! The canonical text of a range: "100.density=80:160:20", or "100.density=80" for one value.
//! Numbers are written in their shortest round-trip form, so parsing the text gives the range back.
std::string to_string(const ParameterRange& range);

//! Most values one range may stand for.
constexpr std::uint64_t max_range_values = 100000;
//! Most runs a sweep may have.
constexpr std::uint64_t max_sweep_runs = 10000000;

//! Parses `WISP.PARAM`, a range's target (the part before '='): WISP a wisp id (decimal, at most
//! 2^32 - 1) or `all`, PARAM a SweepParameter name.
//! \throw InvalidInputException "<where>: ..." saying what is wrong (`expected WISP.PARAM`, `the
//! wisp must be a wisp id or "all", got "x1"`, `unknown parameter "thickness" (expected one of:
//! ...)`).
ParameterTarget parse_parameter_target(std::string_view text, const std::string& where);

//! Parses `WISP.PARAM=START:STOP:STEP` or `WISP.PARAM=VALUE`. WISP is a wisp id (decimal) or `all`;
//! PARAM a SweepParameter name; the numbers are decimal (as strtod reads them), finite, with
//! STOP >= START and STEP > 0, and STOP must be START + n STEP for a whole n to within 1e-6 STEP
//! (so 0.1:0.3:0.05 is accepted although (0.3 - 0.1) / 0.05 is 3.9999999999999996 in binary).
//! A range may stand for at most max_range_values values.
//! \throw InvalidInputException naming `option` and the text (`--vary 100.density=80:160:0: the
//! step must be a number > 0`).
ParameterRange parse_parameter_range(const std::string& text, const std::string& option = "--vary");

//! The values of a range in order: n + 1 values, n = round((stop - start) / step) (0 for a single
//! value). Value 0 is start and value n is stop, as typed; value i in between is start + i * step
//! computed in double precision, then rounded to 12 significant decimal digits (the double nearest
//! to that decimal), so 0.1:0.3:0.05 gives 0.1, 0.15, 0.2, 0.25, 0.3 as typed, not
//! 0.15000000000000002. The same on every machine (IEEE-754 doubles, correctly rounded
//! conversions).
//! \throw InvalidInputException when two neighbouring values come out equal (a step below the 12
//! digits) or the range fails parse_parameter_range's rules.
std::vector<double> range_values(const ParameterRange& range);

//! Inclusive range of seeds.
struct SeedRange
{
    std::uint64_t first{1};
    std::uint64_t last{1}; //!< >= first

    std::uint64_t count() const { return last - first + 1; }
    bool operator==(const SeedRange&) const = default;
};

//! Parses `A:B` (A <= B) or `A`: decimal integers in [0, 2^64 - 1].
//! \throw InvalidInputException naming `option` and the text.
SeedRange parse_seed_range(const std::string& text, const std::string& option = "--seeds");

//! "1:3", or "7" for one seed.
std::string to_string(const SeedRange& seeds);

//! One parameter set to one value.
struct ParameterSetting
{
    ParameterTarget target;
    double value{0.0};

    bool operator==(const ParameterSetting&) const = default;
};

//! Sets the parameter of the targeted wisp (every wisp for `all`) of `doc` to the value.
//! \throw InvalidInputException starting with `where` (e.g. "--vary 100.density=80:160:20") when
//! the wisp does not exist, when samples_per_segment gets a value that is not a whole number, and
//! when validate_params refuses the value (naming the wisp and the parameter); `doc` is then
//! unchanged.
void apply_parameter(StyleDocument& doc, const ParameterSetting& setting, const std::string& where);

//! One run of a sweep: its index, its seed and the value of each range, in range order.
struct SweepRun
{
    std::uint64_t index{0};
    std::uint64_t seed{0};
    std::vector<ParameterSetting> settings;
};

//! The grid of a sweep: the cartesian product of the ranges' values and the seeds. Runs are
//! numbered like nested loops written in the order given, the first range outermost and the seeds
//! innermost: with range value indices i_0 .. i_{m-1}, counts n_0 .. n_{m-1}, seed index s of S,
//! index = ((i_0 n_1 + i_1) n_2 + ... + i_{m-1}) S + s.
class ParameterGrid
{
public:
    //! \throw InvalidInputException naming the range for a target given twice, for an `all` range
    //! after a range of one wisp with the same parameter (it would overwrite it), and for more than
    //! max_sweep_runs runs.
    ParameterGrid(std::vector<ParameterRange> ranges, SeedRange seeds);

    const std::vector<ParameterRange>& ranges() const { return ranges_; }
    //! range_values of each range.
    const std::vector<std::vector<double>>& values() const { return values_; }
    const SeedRange& seeds() const { return seeds_; }
    std::uint64_t run_count() const { return run_count_; }

    //! \throw InvalidInputException for index >= run_count().
    SweepRun run(std::uint64_t index) const;

    //! The targets of the ranges, in order.
    std::vector<ParameterTarget> targets() const;

    //! Checks every value of every range against `doc` before any run: the wisps exist, whole
    //! numbers for samples_per_segment, validate_params' ranges.
    //! \throw InvalidInputException naming the range's text ("--vary 100.density=...: ...").
    void validate(const StyleDocument& doc) const;

private:
    std::vector<ParameterRange> ranges_;
    std::vector<std::vector<double>> values_;
    SeedRange seeds_;
    std::uint64_t run_count_{0};
};

//! The wisp ids `targets` name (not `all`), each once, in the order they first appear.
std::vector<std::uint32_t> varied_wisps(const std::vector<ParameterTarget>& targets);

//! `doc` with the settings applied in order (a later setting wins where two set the same field).
//! \throw InvalidInputException as apply_parameter.
StyleDocument apply_settings(const StyleDocument& doc,
                             const std::vector<ParameterSetting>& settings);

} // namespace hair
