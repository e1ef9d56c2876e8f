#include "hair/experiments/parameter_sweep.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

#include "hair/base/errors.h"
#include "hair/base/text.h"

namespace hair {

namespace {

constexpr std::array<std::pair<SweepParameter, const char*>, 16> parameter_names = {{
    {SweepParameter::Density, "density"},
    {SweepParameter::LengthSd, "length_sd"},
    {SweepParameter::MaxOffset, "max_offset"},
    {SweepParameter::OffsetGrowth, "offset_growth"},
    {SweepParameter::ShapeVariation, "shape_variation"},
    {SweepParameter::SamplesPerSegment, "samples_per_segment"},
    {SweepParameter::CurlRadius, "curl_radius"},
    {SweepParameter::CurlPitch, "curl_pitch"},
    {SweepParameter::WaveAmplitude, "wave_amplitude"},
    {SweepParameter::WaveWavelength, "wave_wavelength"},
    {SweepParameter::TwistTurnsPerCm, "twist_turns_per_cm"},
    {SweepParameter::ClumpStrength, "clump_strength"},
    {SweepParameter::ClumpStart, "clump_start"},
    {SweepParameter::ClumpExponent, "clump_exponent"},
    {SweepParameter::FrizzAmplitude, "frizz_amplitude"},
    {SweepParameter::FrizzFrequency, "frizz_frequency"},
}};

// How far STOP may be from START + n STEP, in steps: decimal steps such as 0.05 are not exact in
// binary, so (STOP - START) / STEP is only nearly whole.
constexpr double whole_steps_tolerance = 1e-6;
constexpr int value_digits = 12;

std::optional<double> parse_double(std::string_view s)
{
    double v = 0.0;
    const auto result = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || result.ec != std::errc() || result.ptr != s.data() + s.size() ||
        !std::isfinite(v))
        return std::nullopt;
    return v;
}

// The double nearest to the `value_digits`-significant-digit decimal of v.
double round_to_digits(double v)
{
    char buffer[64];
    const auto printed =
        std::to_chars(buffer, buffer + sizeof(buffer), v, std::chars_format::general, value_digits);
    double rounded = v;
    std::from_chars(buffer, printed.ptr, rounded);
    return rounded;
}

std::uint64_t value_count(const ParameterRange& r, const std::string& where)
{
    if (!std::isfinite(r.start) || !std::isfinite(r.stop) || !std::isfinite(r.step))
        throw InvalidInputException(where + ": the numbers must be finite");
    if (r.stop < r.start)
        throw InvalidInputException(where + ": STOP (" + format_number(r.stop) +
                                    ") must not be below START (" + format_number(r.start) + ")");
    if (r.stop == r.start)
        return 1;
    if (!(r.step > 0.0))
        throw InvalidInputException(where + ": STEP must be a number > 0, got " +
                                    format_number(r.step));
    const double steps = (r.stop - r.start) / r.step;
    if (!(steps < static_cast<double>(max_range_values)))
        throw InvalidInputException(where + ": stands for more than " +
                                    std::to_string(max_range_values) + " values");
    const double whole = std::round(steps);
    if (std::abs(steps - whole) > whole_steps_tolerance)
        throw InvalidInputException(where +
                                    ": STOP must be START + n STEP for a whole n, but (STOP - "
                                    "START) / STEP is " +
                                    format_number(steps));
    return static_cast<std::uint64_t>(whole) + 1;
}

// Sets one field; the caller validates.
void set_field(DistributionParams& p, SweepParameter parameter, double value)
{
    switch (parameter)
    {
    case SweepParameter::Density:
        p.density = value;
        return;
    case SweepParameter::LengthSd:
        p.length_sd = value;
        return;
    case SweepParameter::MaxOffset:
        p.max_offset = value;
        return;
    case SweepParameter::OffsetGrowth:
        p.offset_growth = value;
        return;
    case SweepParameter::ShapeVariation:
        p.shape_variation = value;
        return;
    case SweepParameter::SamplesPerSegment:
        p.samples_per_segment = static_cast<int>(value);
        return;
    case SweepParameter::CurlRadius:
        p.shape.curl.enabled = true;
        p.shape.curl.radius = value;
        return;
    case SweepParameter::CurlPitch:
        p.shape.curl.enabled = true;
        p.shape.curl.pitch = value;
        return;
    case SweepParameter::WaveAmplitude:
        p.shape.wave.enabled = true;
        p.shape.wave.amplitude = value;
        return;
    case SweepParameter::WaveWavelength:
        p.shape.wave.enabled = true;
        p.shape.wave.wavelength = value;
        return;
    case SweepParameter::TwistTurnsPerCm:
        p.shape.twist.enabled = true;
        p.shape.twist.turns_per_cm = value;
        return;
    case SweepParameter::ClumpStrength:
        p.shape.clump.enabled = true;
        p.shape.clump.strength = value;
        return;
    case SweepParameter::ClumpStart:
        p.shape.clump.enabled = true;
        p.shape.clump.start = value;
        return;
    case SweepParameter::ClumpExponent:
        p.shape.clump.enabled = true;
        p.shape.clump.exponent = value;
        return;
    case SweepParameter::FrizzAmplitude:
        p.shape.frizz.enabled = true;
        p.shape.frizz.amplitude = value;
        return;
    case SweepParameter::FrizzFrequency:
        p.shape.frizz.enabled = true;
        p.shape.frizz.frequency = value;
        return;
    }
}

// The params `wisp` would have with the setting, validated.
DistributionParams set_checked(const Wisp& wisp, const ParameterSetting& s,
                               const std::string& where)
{
    const double v = s.value;
    if (s.target.parameter == SweepParameter::SamplesPerSegment &&
        !(v == std::floor(v) && v >= std::numeric_limits<int>::min() &&
          v <= std::numeric_limits<int>::max()))
        throw InvalidInputException(where + ": samples_per_segment must be a whole number, got " +
                                    format_number(v));
    DistributionParams p = wisp.params;
    set_field(p, s.target.parameter, v);
    try
    {
        validate_params(p, "");
    }
    catch (const InvalidInputException& e)
    {
        throw InvalidInputException(where + ": " + wisp_label(wisp) + ": " + e.what());
    }
    return p;
}

// The wisps a target names (const or not, as `doc`).
template <class Doc>
auto targeted_wisps(Doc& doc, const ParameterTarget& t, const std::string& where)
{
    std::vector<decltype(&doc.wisps.front())> out;
    if (!t.wisp)
    {
        for (auto& w : doc.wisps)
            out.push_back(&w);
        return out;
    }
    const auto w = doc.find_wisp(*t.wisp);
    if (!w)
        throw InvalidInputException(where + ": the style has no wisp with id " +
                                    std::to_string(*t.wisp));
    out.push_back(w);
    return out;
}

} // namespace

const char* to_string(SweepParameter p)
{
    for (const auto& [parameter, name] : parameter_names)
        if (parameter == p)
            return name;
    return "unknown";
}

std::string sweep_parameter_list()
{
    std::string list;
    for (const auto& [p, name] : parameter_names)
        list += (list.empty() ? "" : ", ") + std::string(name);
    return list;
}

bool is_length_parameter(SweepParameter p)
{
    return p == SweepParameter::MaxOffset || p == SweepParameter::OffsetGrowth ||
           p == SweepParameter::ShapeVariation;
}

std::optional<SweepParameter> sweep_parameter_from_string(std::string_view name)
{
    for (const auto& [parameter, n] : parameter_names)
        if (name == n)
            return parameter;
    return std::nullopt;
}

std::string to_string(const ParameterTarget& target)
{
    return (target.wisp ? std::to_string(*target.wisp) : std::string("all")) + "." +
           to_string(target.parameter);
}

std::string to_string(const ParameterRange& range)
{
    std::string text = to_string(range.target) + "=" + format_number(range.start);
    if (range.step != 0.0 || range.stop != range.start)
        text += ":" + format_number(range.stop) + ":" + format_number(range.step);
    return text;
}

ParameterTarget parse_parameter_target(std::string_view text, const std::string& where)
{
    const auto fail = [&](const std::string& what) -> ParameterTarget {
        throw InvalidInputException(where + ": " + what);
    };
    const std::size_t dot = text.find('.');
    if (dot == std::string_view::npos)
        return fail("expected WISP.PARAM (WISP a wisp id or \"all\")");
    ParameterTarget target;
    const std::string_view wisp = text.substr(0, dot);
    const std::string_view name = text.substr(dot + 1);
    if (wisp != "all")
    {
        const std::optional<std::uint64_t> id = parse_unsigned(wisp);
        if (!id || *id > std::numeric_limits<std::uint32_t>::max())
            return fail("the wisp must be a wisp id or \"all\", got \"" + std::string(wisp) + "\"");
        target.wisp = static_cast<std::uint32_t>(*id);
    }
    const std::optional<SweepParameter> parameter = sweep_parameter_from_string(name);
    if (!parameter)
        return fail("unknown parameter \"" + std::string(name) +
                    "\" (expected one of: " + sweep_parameter_list() + ")");
    target.parameter = *parameter;
    return target;
}

ParameterRange parse_parameter_range(const std::string& text, const std::string& option)
{
    const std::string where = option + " " + text;
    const auto fail = [&](const std::string& what) -> ParameterRange {
        throw InvalidInputException(where + ": " + what);
    };
    const std::size_t eq = text.find('=');
    const std::size_t dot = text.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot > eq)
        return fail("expected WISP.PARAM=START:STOP:STEP or WISP.PARAM=VALUE (WISP a wisp id or "
                    "\"all\")");
    ParameterRange r;
    const std::string_view view(text);
    r.target = parse_parameter_target(view.substr(0, eq), where);

    std::vector<std::string_view> parts;
    std::string_view rest = view.substr(eq + 1);
    for (;;)
    {
        const std::size_t colon = rest.find(':');
        parts.push_back(rest.substr(0, colon));
        if (colon == std::string_view::npos)
            break;
        rest = rest.substr(colon + 1);
    }
    if (parts.size() != 1 && parts.size() != 3)
        return fail("expected START:STOP:STEP or one VALUE after '=', got " +
                    std::to_string(parts.size()) + " numbers");
    std::array<double, 3> numbers{};
    for (std::size_t i = 0; i < parts.size(); ++i)
    {
        const std::optional<double> v = parse_double(parts[i]);
        if (!v)
            return fail("\"" + std::string(parts[i]) + "\" is not a finite decimal number");
        numbers[i] = *v;
    }
    r.start = numbers[0];
    r.stop = parts.size() == 3 ? numbers[1] : numbers[0];
    r.step = parts.size() == 3 ? numbers[2] : 0.0;
    if (parts.size() == 3 && !(r.step > 0.0))
        return fail("STEP must be a number > 0, got " + format_number(r.step));
    value_count(r, where);
    return r;
}

std::vector<double> range_values(const ParameterRange& range)
{
    const std::string where = to_string(range);
    const std::uint64_t n = value_count(range, where);
    std::vector<double> values(static_cast<std::size_t>(n));
    for (std::uint64_t i = 0; i < n; ++i)
        values[i] = i == 0 ? range.start
                    : i == n - 1
                        ? range.stop
                        : round_to_digits(range.start + static_cast<double>(i) * range.step);
    for (std::size_t i = 1; i < values.size(); ++i)
        if (!(values[i] > values[i - 1]))
            throw InvalidInputException(
                where + ": values " + std::to_string(i - 1) + " and " + std::to_string(i) +
                " are both " + format_number(values[i]) + " to " + std::to_string(value_digits) +
                " significant digits: the step is too small");
    return values;
}

SeedRange parse_seed_range(const std::string& text, const std::string& option)
{
    const std::string where = option + " " + text;
    const std::size_t colon = text.find(':');
    const std::string_view view(text);
    const std::optional<std::uint64_t> first = parse_unsigned(view.substr(0, colon));
    const std::optional<std::uint64_t> last =
        colon == std::string::npos ? first : parse_unsigned(view.substr(colon + 1));
    if (!first || !last)
        throw InvalidInputException(where + ": expected A:B or A, decimal integers in [0, " +
                                    std::to_string(std::numeric_limits<std::uint64_t>::max()) +
                                    "]");
    if (*last < *first)
        throw InvalidInputException(where + ": the last seed must not be below the first");
    if (*last - *first >= max_sweep_runs)
        throw InvalidInputException(where + ": more than " + std::to_string(max_sweep_runs) +
                                    " seeds");
    return SeedRange{*first, *last};
}

std::string to_string(const SeedRange& seeds)
{
    if (seeds.first == seeds.last)
        return std::to_string(seeds.first);
    return std::to_string(seeds.first) + ":" + std::to_string(seeds.last);
}

void apply_parameter(StyleDocument& doc, const ParameterSetting& setting, const std::string& where)
{
    const std::vector<Wisp*> wisps = targeted_wisps(doc, setting.target, where);
    std::vector<DistributionParams> params;
    params.reserve(wisps.size());
    for (const Wisp* w : wisps)
        params.push_back(set_checked(*w, setting, where));
    for (std::size_t i = 0; i < wisps.size(); ++i)
        wisps[i]->params = params[i];
}

ParameterGrid::ParameterGrid(std::vector<ParameterRange> ranges, SeedRange seeds)
    : ranges_(std::move(ranges)), seeds_(seeds)
{
    if (seeds_.last < seeds_.first || seeds_.last - seeds_.first >= max_sweep_runs)
        throw InvalidInputException("seeds " + to_string(seeds_) +
                                    ": must be A:B with A <= B and at most " +
                                    std::to_string(max_sweep_runs) + " seeds");
    std::uint64_t runs = seeds_.count();
    for (std::size_t j = 0; j < ranges_.size(); ++j)
    {
        const ParameterRange& r = ranges_[j];
        const std::string where = "--vary " + to_string(r);
        for (std::size_t i = 0; i < j; ++i)
        {
            const ParameterTarget& earlier = ranges_[i].target;
            if (earlier == r.target)
                throw InvalidInputException(where + ": " + to_string(r.target) +
                                            " is already varied by --vary " +
                                            to_string(ranges_[i]));
            if (!r.target.wisp && earlier.wisp && earlier.parameter == r.target.parameter)
                throw InvalidInputException(
                    where + ": would overwrite --vary " + to_string(ranges_[i]) +
                    " (give the \"all\" range first, then the ranges of single wisps)");
        }
        values_.push_back(range_values(r));
        const std::uint64_t n = values_.back().size();
        if (runs > max_sweep_runs / n)
            throw InvalidInputException(where + ": the sweep would have more than " +
                                        std::to_string(max_sweep_runs) + " runs");
        runs *= n;
    }
    run_count_ = runs;
}

SweepRun ParameterGrid::run(std::uint64_t index) const
{
    if (index >= run_count_)
        throw InvalidInputException(
            "sweep run " + std::to_string(index) + " is out of range (the sweep has " +
            std::to_string(run_count_) + " runs, 0 to " + std::to_string(run_count_ - 1) + ")");
    SweepRun run;
    run.index = index;
    std::uint64_t rest = index;
    run.seed = seeds_.first + rest % seeds_.count();
    rest /= seeds_.count();
    run.settings.resize(ranges_.size());
    for (std::size_t k = ranges_.size(); k-- > 0;)
    {
        const std::uint64_t n = values_[k].size();
        run.settings[k] = ParameterSetting{ranges_[k].target, values_[k][rest % n]};
        rest /= n;
    }
    return run;
}

std::vector<ParameterTarget> ParameterGrid::targets() const
{
    std::vector<ParameterTarget> out;
    for (const ParameterRange& r : ranges_)
        out.push_back(r.target);
    return out;
}

std::vector<std::uint32_t> varied_wisps(const std::vector<ParameterTarget>& targets)
{
    std::vector<std::uint32_t> ids;
    for (const ParameterTarget& t : targets)
        if (t.wisp && std::find(ids.begin(), ids.end(), *t.wisp) == ids.end())
            ids.push_back(*t.wisp);
    return ids;
}

void ParameterGrid::validate(const StyleDocument& doc) const
{
    for (std::size_t k = 0; k < ranges_.size(); ++k)
    {
        const std::string where = "--vary " + to_string(ranges_[k]);
        for (const Wisp* w : targeted_wisps(doc, ranges_[k].target, where))
            for (const double v : values_[k])
                set_checked(*w, ParameterSetting{ranges_[k].target, v}, where);
    }
}

StyleDocument apply_settings(const StyleDocument& doc,
                             const std::vector<ParameterSetting>& settings)
{
    StyleDocument out = doc;
    for (const ParameterSetting& s : settings)
        apply_parameter(out, s, to_string(s.target) + "=" + format_number(s.value));
    return out;
}

} // namespace hair
