#include "hair/style/style_document.h"

#include <algorithm>
#include <string>
#include <unordered_map>

#include "base/json_reader.h"
#include "hair/base/errors.h"
#include "hair/base/text.h"

namespace hair {

namespace {

using detail::json_quoted;

std::string format_param_error(const std::string& where, const char* name, const std::string& what)
{
    return (where.empty() ? std::string(name) : where + "." + name) + ": " + what;
}

void check_range(const std::string& where, const char* name, double v, double lo, double hi)
{
    if (!(v >= lo && v <= hi))
        throw InvalidInputException(format_param_error(where, name,
                                                       "must be a number in [" + format_number(lo) +
                                                           ", " + format_number(hi) + "], got " +
                                                           format_number(v)));
}

} // namespace

const Wisp* StyleDocument::find_wisp(std::uint32_t id) const
{
    const auto it =
        std::find_if(wisps.begin(), wisps.end(), [id](const Wisp& w) { return w.id == id; });
    return it == wisps.end() ? nullptr : &*it;
}

Wisp* StyleDocument::find_wisp(std::uint32_t id)
{
    const auto it =
        std::find_if(wisps.begin(), wisps.end(), [id](const Wisp& w) { return w.id == id; });
    return it == wisps.end() ? nullptr : &*it;
}

std::uint32_t StyleDocument::next_wisp_id() const
{
    std::vector<std::uint32_t> ids;
    ids.reserve(wisps.size());
    for (const Wisp& w : wisps)
        ids.push_back(w.id);
    std::sort(ids.begin(), ids.end());
    std::uint32_t candidate = 0;
    for (const std::uint32_t id : ids)
    {
        if (id > candidate)
            break;
        if (id == candidate)
            ++candidate;
    }
    return candidate;
}

void validate_against_head(const StyleDocument& doc, const Head& head)
{
    if (!(doc.units == head.units()))
        throw DocumentException("head.units: the style is in " + json_quoted(doc.units.name) +
                                " (" + format_number(doc.units.cm_per_unit) +
                                " cm per unit) but the head is in " +
                                json_quoted(head.units().name) + " (" +
                                format_number(head.units().cm_per_unit) + " cm per unit)");
    if (!doc.head.sha256.empty() && !head.content_hash().empty() &&
        doc.head.sha256 != head.content_hash())
        throw DocumentException("head.sha256: the style was made on a head file with hash " +
                                doc.head.sha256 + " but this head's file has hash " +
                                head.content_hash());
    const std::size_t count = head.mesh().triangle_count();
    const auto out_of_range = [count](std::uint32_t t) {
        return "triangle " + std::to_string(t) + " is out of range (the head has " +
               std::to_string(count) + " triangles)";
    };
    for (std::size_t i = 0; i < doc.scalp.size(); ++i)
        if (doc.scalp[i] >= count)
            throw DocumentException("scalp[" + std::to_string(i) +
                                    "]: " + out_of_range(doc.scalp[i]));
    for (std::size_t i = 0; i < doc.wisps.size(); ++i)
    {
        const Wisp& w = doc.wisps[i];
        for (std::size_t k = 0; k < w.triangles.size(); ++k)
        {
            const std::uint32_t t = w.triangles[k];
            // Named only for a message: a string per triangle would cost more than the checks.
            const auto where = [&] {
                return "wisps[" + std::to_string(i) + "] (id " + std::to_string(w.id) + " " +
                       json_quoted(w.name) + ").triangles[" + std::to_string(k) + "]: ";
            };
            if (t >= count)
                throw DocumentException(where() + out_of_range(t));
            const bool on_scalp = doc.scalp.empty()
                                      ? head.is_scalp(t)
                                      : std::binary_search(doc.scalp.begin(), doc.scalp.end(), t);
            if (!on_scalp)
                throw DocumentException(where() + "triangle " + std::to_string(t) +
                                        " is not on the " +
                                        (doc.scalp.empty() ? "head's" : "style's") + " scalp");
        }
    }
}

void validate_symmetry_links(const StyleDocument& doc)
{
    std::unordered_map<std::uint32_t, std::size_t> index_of;
    index_of.reserve(doc.wisps.size());
    for (std::size_t i = 0; i < doc.wisps.size(); ++i)
        index_of.emplace(doc.wisps[i].id, i);
    for (std::size_t i = 0; i < doc.wisps.size(); ++i)
    {
        const Wisp& w = doc.wisps[i];
        if (!w.mirror_of)
            continue;
        const std::string where = "wisps[" + std::to_string(i) + "] (id " + std::to_string(w.id) +
                                  " " + json_quoted(w.name) + ").mirror_of: ";
        const std::uint32_t twin = *w.mirror_of;
        if (twin == w.id)
            throw DocumentException(where + "a wisp cannot be its own mirror twin");
        const auto it = index_of.find(twin);
        if (it == index_of.end())
            throw DocumentException(where + "no wisp has id " + std::to_string(twin));
        const Wisp& other = doc.wisps[it->second];
        if (other.mirror_of != w.id)
            throw DocumentException(
                where + "wisp " + std::to_string(twin) +
                " is not linked back to it (its mirror_of " +
                (other.mirror_of ? "is " + std::to_string(*other.mirror_of) : "is not set") +
                "); a wisp has at most one mirror twin");
    }
}

namespace {

// A length that must be positive: (0, max_coordinate].
void check_positive(const std::string& where, const char* name, double v, double hi)
{
    if (!(v > 0.0 && v <= hi))
        throw InvalidInputException(format_param_error(
            where, name,
            "must be a number in (0, " + format_number(hi) + "], got " + format_number(v)));
}

void check_phase(const std::string& where, const char* name, ShapePhase p)
{
    if (p != ShapePhase::Random && p != ShapePhase::Shared)
        throw InvalidInputException(
            format_param_error(where, name, "must be \"random\" or \"shared\""));
}

// Checked whether or not an operator is enabled: a disabled one keeps its values for when it is
// turned on again, and they are saved.
void validate_shape(const ShapeOperators& shape, const std::string& where)
{
    check_positive(where, "shape.curl.radius", shape.curl.radius, max_coordinate);
    check_positive(where, "shape.curl.pitch", shape.curl.pitch, max_coordinate);
    check_phase(where, "shape.curl.phase", shape.curl.phase);
    check_positive(where, "shape.wave.amplitude", shape.wave.amplitude, max_coordinate);
    check_positive(where, "shape.wave.wavelength", shape.wave.wavelength, max_coordinate);
    check_phase(where, "shape.wave.phase", shape.wave.phase);
    check_range(where, "shape.twist.turns_per_cm", shape.twist.turns_per_cm, -1e3, 1e3);
    check_range(where, "shape.clump.strength", shape.clump.strength, 0.0, 1.0);
    if (!(shape.clump.start >= 0.0 && shape.clump.start < 1.0))
        throw InvalidInputException(format_param_error(where, "shape.clump.start",
                                                       "must be a number in [0, 1), got " +
                                                           format_number(shape.clump.start)));
    check_range(where, "shape.clump.exponent", shape.clump.exponent, 0.1, 10.0);
    check_positive(where, "shape.frizz.amplitude", shape.frizz.amplitude, max_coordinate);
    check_positive(where, "shape.frizz.frequency", shape.frizz.frequency, 1e3);
}

} // namespace

void validate_params(const DistributionParams& params, const std::string& where)
{
    check_range(where, "density", params.density, 0.0, 2000.0);
    check_range(where, "length_sd", params.length_sd, 0.0, 1.0);
    check_range(where, "max_offset", params.max_offset, 0.0, max_coordinate);
    check_range(where, "offset_growth", params.offset_growth, 0.0, max_coordinate);
    check_range(where, "shape_variation", params.shape_variation, 0.0, max_coordinate);
    if (params.samples_per_segment < 1 || params.samples_per_segment > 64)
        throw InvalidInputException(format_param_error(
            where, "samples_per_segment",
            "must be an integer in [1, 64], got " + std::to_string(params.samples_per_segment)));
    if (params.parameterization != Parameterization::Uniform &&
        params.parameterization != Parameterization::Centripetal)
        throw InvalidInputException(format_param_error(where, "parameterization",
                                                       "must be \"uniform\" or \"centripetal\""));
    if (params.root_sampling != RootSampling::Uniform &&
        params.root_sampling != RootSampling::BlueNoise)
        throw InvalidInputException(
            format_param_error(where, "root_sampling", "must be \"uniform\" or \"blue_noise\""));
    validate_shape(params.shape, where);
}

const char* to_string(ShapePhase p)
{
    switch (p)
    {
    case ShapePhase::Random:
        return "random";
    case ShapePhase::Shared:
        return "shared";
    }
    return "unknown";
}

const char* to_string(Parameterization p)
{
    switch (p)
    {
    case Parameterization::Uniform:
        return "uniform";
    case Parameterization::Centripetal:
        return "centripetal";
    }
    return "unknown";
}

const char* to_string(RootSampling r)
{
    switch (r)
    {
    case RootSampling::Uniform:
        return "uniform";
    case RootSampling::BlueNoise:
        return "blue_noise";
    }
    return "unknown";
}

} // namespace hair
