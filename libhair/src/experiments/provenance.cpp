#include "hair/experiments/provenance.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hair/base/atomic_file.h"
#include "hair/base/errors.h"
#include "hair/base/text.h"
#include "hair/analysis/hair_compare.h"
#include "hair/analysis/hair_statistics.h"
#include "hair/head/head.h"
#include "base/json_reader.h"
#include "experiments/provenance_json.h"

namespace hair {

namespace {

using detail::Json;
using detail::JsonReader;

constexpr std::array<std::pair<OutputKind, const char*>, 6> kind_names = {{
    {OutputKind::Hair, "hair"},
    {OutputKind::Keys, "keys"},
    {OutputKind::Summary, "summary"},
    {OutputKind::Statistics, "statistics"},
    {OutputKind::SweepRow, "sweep_row"},
    {OutputKind::Compare, "compare"},
}};

bool is_sha256(const std::string& s)
{
    return s.size() == 64 && std::all_of(s.begin(), s.end(), [](char c) {
               return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
           });
}

[[noreturn]] void invalid(const std::string& field, const std::string& message)
{
    throw InvalidInputException("provenance record: " + field + ": " + message);
}

bool finite(double v)
{
    return std::isfinite(v);
}

// One compared set of a compare record (inputs.a or inputs.b).
void validate_compared_source(const ComparedSource& s, const std::string& field)
{
    if (s.kind != "hair" && s.kind != "style")
        invalid(field + ".kind", "must be \"hair\" or \"style\", got \"" + s.kind + "\"");
    if (s.path.empty())
        invalid(field + ".path", "must not be empty");
    if (!is_sha256(s.sha256))
        invalid(field + ".sha256", "must be 64 lowercase hex digits");
    if (s.kind == "style")
    {
        if (s.format != "style")
            invalid(field + ".format", "must be \"style\" for a style");
        if (!s.seed)
            invalid(field + ".seed", "a style's set has the seed it was generated with");
        if (!s.preview || !(*s.preview > 0.0 && *s.preview <= 1.0))
            invalid(field + ".preview", "a style's set has a preview in (0, 1]");
        if (s.file_units)
            invalid(field + ".file_units", "must be null for a style");
    }
    else
    {
        if (s.format.empty())
            invalid(field + ".format", "must name the hair file's format");
        if (s.seed || s.preview)
            invalid(field + (s.seed ? ".seed" : ".preview"), "must be null for a hair file");
        if (s.file_units && !(s.file_units->cm_per_unit > 0.0 && finite(s.file_units->cm_per_unit)))
            invalid(field + ".file_units.cm_per_unit", "must be finite and > 0");
    }
    const SimilarityTransform& t = s.transform;
    if (!(t.scale > 0.0 && finite(t.scale)))
        invalid(field + ".transform.scale", "must be finite and > 0");
    if (!(finite(t.rotation.w) && finite(t.rotation.x) && finite(t.rotation.y) &&
          finite(t.rotation.z) && finite(t.translation.x) && finite(t.translation.y) &&
          finite(t.translation.z)))
        invalid(field + ".transform", "must be finite");
}

} // namespace

namespace detail {

Json input_file_json(const InputFile& f)
{
    return {{"path", f.path}, {"sha256", f.sha256}};
}

Json inputs_json(const InputFile& style, const InputFile& head, const LengthUnit& units,
                 const std::optional<InputFile>& scalp)
{
    Json inputs = Json::object();
    inputs["style"] = input_file_json(style);
    Json h = input_file_json(head);
    h["units"] = {{"name", units.name}, {"cm_per_unit", units.cm_per_unit}};
    inputs["head"] = std::move(h);
    inputs["scalp"] = scalp ? input_file_json(*scalp) : Json(nullptr);
    return inputs;
}

Json compared_source_json(const ComparedSource& s)
{
    const SimilarityTransform& t = s.transform;
    return {{"kind", s.kind},
            {"path", s.path},
            {"sha256", s.sha256},
            {"format", s.format},
            {"seed", s.seed ? seed_json(*s.seed) : Json(nullptr)},
            {"preview", s.preview ? Json(*s.preview) : Json(nullptr)},
            {"file_units", s.file_units ? Json{{"name", s.file_units->name},
                                               {"cm_per_unit", s.file_units->cm_per_unit}}
                                        : Json(nullptr)},
            {"transform",
             {{"scale", t.scale},
              {"rotation", {t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z}},
              {"translation", {t.translation.x, t.translation.y, t.translation.z}}}}};
}

Json statistics_settings_json(const StatisticsSettings& s)
{
    return {{"bins", s.bins},
            {"min_expected", s.min_expected},
            {"off_scalp_tolerance_cm", s.off_scalp_tolerance_cm}};
}

InputFile read_input_file(const JsonReader& reader, const Json& j, const std::string& path,
                          bool with_units)
{
    reader.expect_object(j, path);
    if (with_units)
        reader.reject_unknown_keys(j, path, {"path", "sha256", "units"});
    else
        reader.reject_unknown_keys(j, path, {"path", "sha256"});
    InputFile f;
    f.path = reader.string_field(reader.required(j, "path", path), JsonReader::join(path, "path"));
    if (f.path.empty())
        reader.fail(JsonReader::join(path, "path"), "must not be empty");
    f.sha256 =
        reader.sha256_field(reader.required(j, "sha256", path), JsonReader::join(path, "sha256"));
    return f;
}

LengthUnit read_units(const JsonReader& reader, const Json& j, const std::string& path)
{
    reader.expect_object(j, path);
    reader.reject_unknown_keys(j, path, {"name", "cm_per_unit"});
    const std::string name =
        reader.string_field(reader.required(j, "name", path), JsonReader::join(path, "name"));
    const double scale = reader.number(reader.required(j, "cm_per_unit", path),
                                       JsonReader::join(path, "cm_per_unit"));
    LengthUnit u;
    try
    {
        u = make_length_unit(name, scale);
    }
    catch (const InvalidInputException& e)
    {
        reader.fail(path, e.what());
    }
    if (u.cm_per_unit != scale)
        reader.fail(JsonReader::join(path, "cm_per_unit"),
                    "must be " + format_number(u.cm_per_unit) + " for \"" + name + "\", got " +
                        format_number(scale));
    return u;
}

StatisticsSettings read_statistics_settings(const JsonReader& reader, const Json& j,
                                            const std::string& path)
{
    using R = JsonReader;
    reader.expect_object(j, path);
    reader.reject_unknown_keys(j, path, {"bins", "min_expected", "off_scalp_tolerance_cm"});
    StatisticsSettings s;
    s.bins = reader.int_in(reader.required(j, "bins", path), R::join(path, "bins"), 1,
                           max_histogram_bins);
    s.min_expected =
        reader.number(reader.required(j, "min_expected", path), R::join(path, "min_expected"));
    if (!(s.min_expected > 0.0))
        reader.fail(R::join(path, "min_expected"), "must be a number > 0");
    s.off_scalp_tolerance_cm = reader.number(reader.required(j, "off_scalp_tolerance_cm", path),
                                             R::join(path, "off_scalp_tolerance_cm"));
    if (!(s.off_scalp_tolerance_cm >= 0.0))
        reader.fail(R::join(path, "off_scalp_tolerance_cm"), "must be a number >= 0");
    return s;
}

} // namespace detail

namespace {

Json record_json(const Provenance& r)
{
    validate_provenance(r);
    Json inputs = detail::inputs_json(r.style, r.head, r.units, r.scalp);
    if (r.compare)
    {
        inputs["style"] = nullptr;
        inputs["a"] = detail::compared_source_json(r.compare->a);
        inputs["b"] = detail::compared_source_json(r.compare->b);
    }

    Json parameters = Json::object();
    parameters["preview"] = r.compare ? Json(nullptr) : Json(r.preview);
    parameters["statistics"] =
        r.statistics ? detail::statistics_settings_json(*r.statistics) : Json(nullptr);
    if (r.sweep)
    {
        Json settings = Json::array();
        for (const ParameterSetting& s : r.sweep->settings)
            settings.push_back({{"wisp", s.target.wisp ? Json(*s.target.wisp) : Json("all")},
                                {"parameter", to_string(s.target.parameter)},
                                {"value", s.value}});
        parameters["sweep"] = {
            {"run", r.sweep->run}, {"runs", r.sweep->runs}, {"settings", std::move(settings)}};
    }
    else
        parameters["sweep"] = nullptr;
    // Records of other outputs keep the layout they had before compare records existed, and
    // compare records without a point match the layout they had before it existed.
    if (r.compare)
    {
        parameters["compare"] = {{"samples", r.compare->samples},
                                 {"off_scalp_tolerance_cm", r.compare->off_scalp_tolerance_cm}};
        if (r.compare->point_match)
        {
            Json thresholds = Json::array();
            for (const PointMatchThreshold& t : r.compare->point_match->thresholds)
                thresholds.push_back({{"distance_cm", t.distance_cm}, {"angle_deg", t.angle_deg}});
            parameters["compare"]["point_match"] = {
                {"spacing_cm", r.compare->point_match->spacing_cm},
                {"thresholds", std::move(thresholds)}};
        }
    }

    // Only records of OBJ and USDA outputs have the key, so the others keep their layout.
    if (r.obj_lines)
        parameters["export"] = {{"obj_lines", to_string(*r.obj_lines)}};
    if (r.usd_wisp_groups)
        parameters["export"] = {{"usd_wisp_groups", to_string(*r.usd_wisp_groups)}};

    Json j = Json::object();
    j["format"] = Provenance::format_name;
    j["version"] = Provenance::format_version;
    j["program"] = {{"name", r.program.name},
                    {"version", r.program.version},
                    {"git_commit", r.program.git_commit}};
    j["command"] = r.command;
    j["output"] = {{"kind", to_string(r.output)}, {"format", r.output_format}};
    j["inputs"] = std::move(inputs);
    if (r.compare)
        j["seeds"] = nullptr; // each style set has its own (inputs.a.seed, inputs.b.seed)
    else
        j["seeds"] = {
            {"style", detail::seed_json(r.style_seed)},
            {"override", r.seed_override ? detail::seed_json(*r.seed_override) : Json(nullptr)}};
    j["parameters"] = std::move(parameters);
    j["threads"] = r.threads;
    return j;
}

class RecordReader : public JsonReader
{
public:
    using JsonReader::JsonReader;

    Provenance read(const Json& root) const
    {
        check_format(root, Provenance::format_name, Provenance::format_version,
                     "a Hair Studio provenance record");
        reject_unknown_keys(root, "",
                            {"format", "version", "program", "command", "output", "inputs", "seeds",
                             "parameters", "threads"});
        Provenance r;

        const Json& program = required(root, "program", "");
        expect_object(program, "program");
        reject_unknown_keys(program, "program", {"name", "version", "git_commit"});
        r.program.name = string_field(required(program, "name", "program"), "program.name");
        r.program.version =
            string_field(required(program, "version", "program"), "program.version");
        r.program.git_commit =
            string_field(required(program, "git_commit", "program"), "program.git_commit");

        const Json& command = required(root, "command", "");
        expect_array(command, "command");
        if (command.empty())
            fail("command", "must name at least the subcommand");
        for (std::size_t i = 0; i < command.size(); ++i)
            r.command.push_back(string_field(command[i], index("command", i)));

        const Json& output = required(root, "output", "");
        expect_object(output, "output");
        reject_unknown_keys(output, "output", {"kind", "format"});
        const Json& kind = required(output, "kind", "output");
        const std::string kind_name = string_field(kind, "output.kind");
        const auto k = std::find_if(kind_names.begin(), kind_names.end(),
                                    [&](const auto& p) { return kind_name == p.second; });
        if (k == kind_names.end())
            fail("output.kind", "must be \"hair\", \"keys\", \"summary\", \"statistics\", "
                                "\"sweep_row\" or \"compare\", got " +
                                    describe(kind));
        r.output = k->first;
        const Json& format = required(output, "format", "output");
        r.output_format = string_field(format, "output.format");
        if (!output_format_allowed(r.output, r.output_format))
            fail("output.format",
                 "is not a format of a " + kind_name + " output, got " + describe(format));

        const bool compare = r.output == OutputKind::Compare;
        const Json& inputs = required(root, "inputs", "");
        expect_object(inputs, "inputs");
        if (compare)
            reject_unknown_keys(inputs, "inputs", {"style", "head", "scalp", "a", "b"});
        else
            reject_unknown_keys(inputs, "inputs", {"style", "head", "scalp"});
        const Json& style = required(inputs, "style", "inputs");
        if (compare)
        {
            if (!style.is_null())
                fail("inputs.style", "must be null for a compare output (its sets are inputs.a "
                                     "and inputs.b)");
            r.compare = CompareSettings{};
            r.compare->a = compared_source(required(inputs, "a", "inputs"), "inputs.a");
            r.compare->b = compared_source(required(inputs, "b", "inputs"), "inputs.b");
        }
        else
            r.style = detail::read_input_file(*this, style, "inputs.style", false);
        const Json& head = required(inputs, "head", "inputs");
        r.head = detail::read_input_file(*this, head, "inputs.head", true);
        r.units =
            detail::read_units(*this, required(head, "units", "inputs.head"), "inputs.head.units");
        const Json& scalp = required(inputs, "scalp", "inputs");
        if (!scalp.is_null())
            r.scalp = detail::read_input_file(*this, scalp, "inputs.scalp", false);

        const Json& seeds = required(root, "seeds", "");
        if (compare)
        {
            if (!seeds.is_null())
                fail("seeds", "must be null for a compare output (a style set has its seed)");
        }
        else
        {
            expect_object(seeds, "seeds");
            reject_unknown_keys(seeds, "seeds", {"style", "override"});
            r.style_seed = seed(required(seeds, "style", "seeds"), "seeds.style");
            const Json& override_seed = required(seeds, "override", "seeds");
            if (!override_seed.is_null())
                r.seed_override = seed(override_seed, "seeds.override");
        }

        const Json& parameters = required(root, "parameters", "");
        expect_object(parameters, "parameters");
        if (compare)
            reject_unknown_keys(parameters, "parameters",
                                {"preview", "statistics", "sweep", "compare"});
        else
            reject_unknown_keys(parameters, "parameters",
                                {"preview", "statistics", "sweep", "export"});
        const Json& preview = required(parameters, "preview", "parameters");
        if (compare)
        {
            if (!preview.is_null())
                fail("parameters.preview", "must be null for a compare output (a style set has its "
                                           "preview)");
            const Json& c = required(parameters, "compare", "parameters");
            expect_object(c, "parameters.compare");
            reject_unknown_keys(c, "parameters.compare",
                                {"samples", "off_scalp_tolerance_cm", "point_match"});
            r.compare->samples =
                int_in(required(c, "samples", "parameters.compare"), "parameters.compare.samples",
                       min_compare_samples, max_compare_samples);
            r.compare->off_scalp_tolerance_cm =
                number(required(c, "off_scalp_tolerance_cm", "parameters.compare"),
                       "parameters.compare.off_scalp_tolerance_cm");
            if (!(r.compare->off_scalp_tolerance_cm >= 0.0))
                fail("parameters.compare.off_scalp_tolerance_cm", "must be a number >= 0");
            if (c.contains("point_match"))
                r.compare->point_match =
                    point_match_settings(c.at("point_match"), "parameters.compare.point_match");
        }
        else
        {
            r.preview = number(preview, "parameters.preview");
            if (!(r.preview > 0.0 && r.preview <= 1.0))
                fail("parameters.preview",
                     "must be a number in (0, 1], got " + format_number(r.preview));
        }
        const Json& statistics = required(parameters, "statistics", "parameters");
        if (!statistics.is_null())
            r.statistics =
                detail::read_statistics_settings(*this, statistics, "parameters.statistics");
        const Json& sweep = required(parameters, "sweep", "parameters");
        if (!sweep.is_null())
        {
            r.sweep = sweep_settings(sweep, "parameters.sweep");
            if (root.at("version").get<std::int64_t>() < 2 && r.units.cm_per_unit != 1.0)
                for (std::size_t i = 0; i < r.sweep->settings.size(); ++i)
                    if (is_length_parameter(r.sweep->settings[i].target.parameter))
                        fail(join(index("parameters.sweep.settings", i), "value"),
                             "is a length in the head's units (a version 1 record), here " +
                                 format_number(r.units.cm_per_unit) +
                                 " cm per unit; this build sets lengths in cm, so it cannot "
                                 "redo this run: run it again to record it");
        }

        if (!compare && parameters.contains("export"))
            read_export(parameters.at("export"), r);

        r.threads = int_in(required(root, "threads", ""), "threads", 0, 1 << 20);

        try
        {
            validate_provenance(r);
        }
        catch (const InvalidInputException& e)
        {
            fail("", e.what());
        }
        return r;
    }

private:
    // `parameters.export`: the one layout of the output's format (validate_provenance checks
    // which).
    void read_export(const Json& j, Provenance& r) const
    {
        const std::string path = "parameters.export";
        expect_object(j, path);
        reject_unknown_keys(j, path, {"obj_lines", "usd_wisp_groups"});
        if (j.contains("obj_lines"))
        {
            const std::string field = join(path, "obj_lines");
            const std::string text = string_field(j.at("obj_lines"), field);
            if (text != to_string(ObjLines::Segments) && text != to_string(ObjLines::Polylines))
                fail(field, "must be \"segments\" or \"polylines\", got \"" + text + "\"");
            r.obj_lines = parse_obj_lines(text, field);
        }
        if (j.contains("usd_wisp_groups"))
        {
            const std::string field = join(path, "usd_wisp_groups");
            const std::string text = string_field(j.at("usd_wisp_groups"), field);
            if (text != to_string(UsdWispGroups::Prims) &&
                text != to_string(UsdWispGroups::Primvar))
                fail(field, "must be \"prims\" or \"primvar\", got \"" + text + "\"");
            r.usd_wisp_groups = parse_usd_wisp_groups(text, field);
        }
        if (j.empty())
            fail(path, "must name the layout of the output (obj_lines or usd_wisp_groups)");
    }

    PointMatchOptions point_match_settings(const Json& j, const std::string& path) const
    {
        expect_object(j, path);
        reject_unknown_keys(j, path, {"spacing_cm", "thresholds"});
        PointMatchOptions o;
        o.spacing_cm = number(required(j, "spacing_cm", path), join(path, "spacing_cm"));
        const Json& thresholds = required(j, "thresholds", path);
        const std::string at = join(path, "thresholds");
        expect_array(thresholds, at);
        o.thresholds.clear();
        for (std::size_t k = 0; k < thresholds.size(); ++k)
        {
            const Json& t = thresholds[k];
            const std::string tk = index(at, k);
            expect_object(t, tk);
            reject_unknown_keys(t, tk, {"distance_cm", "angle_deg"});
            o.thresholds.push_back({number(required(t, "distance_cm", tk), join(tk, "distance_cm")),
                                    number(required(t, "angle_deg", tk), join(tk, "angle_deg"))});
        }
        try
        {
            validate_point_match_options(o);
        }
        catch (const InvalidInputException& e)
        {
            fail(path, e.what());
        }
        return o;
    }

    ComparedSource compared_source(const Json& j, const std::string& path) const
    {
        expect_object(j, path);
        reject_unknown_keys(
            j, path,
            {"kind", "path", "sha256", "format", "seed", "preview", "file_units", "transform"});
        ComparedSource s;
        const Json& kind = required(j, "kind", path);
        s.kind = string_field(kind, join(path, "kind"));
        if (s.kind != "hair" && s.kind != "style")
            fail(join(path, "kind"), "must be \"hair\" or \"style\", got " + describe(kind));
        s.path = string_field(required(j, "path", path), join(path, "path"));
        if (s.path.empty())
            fail(join(path, "path"), "must not be empty");
        s.sha256 = sha256_field(required(j, "sha256", path), join(path, "sha256"));
        s.format = string_field(required(j, "format", path), join(path, "format"));
        if (const Json& v = required(j, "seed", path); !v.is_null())
            s.seed = seed(v, join(path, "seed"));
        if (const Json& v = required(j, "preview", path); !v.is_null())
            s.preview = number(v, join(path, "preview"));
        if (const Json& v = required(j, "file_units", path); !v.is_null())
            s.file_units = detail::read_units(*this, v, join(path, "file_units"));
        const std::string tp = join(path, "transform");
        const Json& t = required(j, "transform", path);
        expect_object(t, tp);
        reject_unknown_keys(t, tp, {"scale", "rotation", "translation"});
        s.transform.scale = number(required(t, "scale", tp), join(tp, "scale"));
        const auto numbers = [&](const char* key, std::size_t n) {
            const std::string p = join(tp, key);
            const Json& a = required(t, key, tp);
            expect_array(a, p);
            if (a.size() != n)
                fail(p, "must have " + std::to_string(n) + " numbers, got " +
                            std::to_string(a.size()));
            std::vector<double> v;
            for (std::size_t i = 0; i < n; ++i)
                v.push_back(number(a[i], index(p, i)));
            return v;
        };
        const std::vector<double> q = numbers("rotation", 4);
        s.transform.rotation = glm::dquat(q[0], q[1], q[2], q[3]);
        const std::vector<double> x = numbers("translation", 3);
        s.transform.translation = glm::dvec3(x[0], x[1], x[2]);
        return s;
    }

    SweepRunSettings sweep_settings(const Json& j, const std::string& path) const
    {
        expect_object(j, path);
        reject_unknown_keys(j, path, {"run", "runs", "settings"});
        SweepRunSettings s;
        s.runs = unsigned_in(required(j, "runs", path), join(path, "runs"), 1, max_sweep_runs);
        s.run = unsigned_in(required(j, "run", path), join(path, "run"), 0, s.runs - 1);
        const std::string settings_path = join(path, "settings");
        const Json& settings = required(j, "settings", path);
        expect_array(settings, settings_path);
        for (std::size_t i = 0; i < settings.size(); ++i)
        {
            const std::string p = index(settings_path, i);
            const Json& e = settings[i];
            expect_object(e, p);
            reject_unknown_keys(e, p, {"wisp", "parameter", "value"});
            ParameterSetting setting;
            const Json& wisp = required(e, "wisp", p);
            if (wisp.is_string() && wisp.get<std::string>() == "all")
                setting.target.wisp = std::nullopt;
            else if (wisp.is_number_unsigned() && wisp.get<std::uint64_t>() <= UINT32_MAX)
                setting.target.wisp = static_cast<std::uint32_t>(wisp.get<std::uint64_t>());
            else
                fail(join(p, "wisp"), "must be a wisp id or \"all\", got " + describe(wisp));
            const Json& parameter = required(e, "parameter", p);
            const std::optional<SweepParameter> sp =
                sweep_parameter_from_string(string_field(parameter, join(p, "parameter")));
            if (!sp)
                fail(join(p, "parameter"), "must be a numeric wisp parameter (" +
                                               sweep_parameter_list() + "), got " +
                                               describe(parameter));
            setting.target.parameter = *sp;
            setting.value = number(required(e, "value", p), join(p, "value"));
            s.settings.push_back(setting);
        }
        return s;
    }
};

} // namespace

const char* to_string(OutputKind kind)
{
    for (const auto& [k, name] : kind_names)
        if (k == kind)
            return name;
    return "unknown";
}

bool output_format_allowed(OutputKind kind, const std::string& format)
{
    switch (kind)
    {
    case OutputKind::Hair:
    case OutputKind::Keys:
        return format == "hair" || format == "obj" || format == "usda";
    case OutputKind::Summary:
    case OutputKind::Statistics:
        return format == "json" || format == "csv";
    case OutputKind::SweepRow:
        return format == "csv";
    case OutputKind::Compare:
        return format == "json" || format == "csv";
    }
    return false;
}

void validate_provenance(const Provenance& r)
{
    if (r.command.empty())
        invalid("command", "must name at least the subcommand");
    if (!output_format_allowed(r.output, r.output_format))
        invalid("output.format", "\"" + r.output_format + "\" is not a format of a " +
                                     to_string(r.output) + " output");
    const bool compare = r.output == OutputKind::Compare;
    if (compare != r.compare.has_value())
        invalid("parameters.compare",
                compare ? "is required for a compare output"
                        : "must be absent for a " + std::string(to_string(r.output)) + " output");
    if (compare)
    {
        if (!r.style.path.empty() || !r.style.sha256.empty())
            invalid("inputs.style", "must be empty for a compare output (its sets are inputs.a and "
                                    "inputs.b)");
        if (r.seed_override || r.style_seed != 0)
            invalid("seeds", "must be empty for a compare output (a style set has its seed)");
        if (r.preview != 1.0)
            invalid("parameters.preview", "must be 1 for a compare output (a style set has its "
                                          "preview)");
        validate_compared_source(r.compare->a, "inputs.a");
        validate_compared_source(r.compare->b, "inputs.b");
        if (r.compare->samples < min_compare_samples || r.compare->samples > max_compare_samples)
            invalid("parameters.compare.samples", "must be in [" +
                                                      std::to_string(min_compare_samples) + ", " +
                                                      std::to_string(max_compare_samples) + "]");
        if (!(r.compare->off_scalp_tolerance_cm >= 0.0 &&
              finite(r.compare->off_scalp_tolerance_cm)))
            invalid("parameters.compare.off_scalp_tolerance_cm", "must be finite and >= 0");
        if (r.compare->point_match)
        {
            try
            {
                validate_point_match_options(*r.compare->point_match);
            }
            catch (const InvalidInputException& e)
            {
                invalid("parameters.compare.point_match", e.what());
            }
        }
    }
    else
    {
        if (r.style.path.empty())
            invalid("inputs.style.path", "must not be empty");
        if (!is_sha256(r.style.sha256))
            invalid("inputs.style.sha256", "must be 64 lowercase hex digits");
    }
    if (r.head.path.empty())
        invalid("inputs.head.path", "must not be empty");
    if (!is_sha256(r.head.sha256))
        invalid("inputs.head.sha256", "must be 64 lowercase hex digits");
    if (r.scalp && (r.scalp->path.empty() || !is_sha256(r.scalp->sha256)))
        invalid("inputs.scalp", "must have a path and 64 lowercase hex digits");
    if (!(r.units.cm_per_unit > 0.0 && std::isfinite(r.units.cm_per_unit)))
        invalid("inputs.head.units.cm_per_unit", "must be finite and > 0");
    if (!(r.preview > 0.0 && r.preview <= 1.0))
        invalid("parameters.preview", "must be in (0, 1]");
    const bool measured = r.output == OutputKind::Statistics || r.output == OutputKind::SweepRow;
    if (measured != r.statistics.has_value())
        invalid("parameters.statistics",
                measured ? "is required for a statistics or sweep_row output"
                         : "must be null for a " + std::string(to_string(r.output)) + " output");
    if (r.statistics)
    {
        const StatisticsSettings& s = *r.statistics;
        if (s.bins < 1 || s.bins > max_histogram_bins)
            invalid("parameters.statistics.bins",
                    "must be in [1, " + std::to_string(max_histogram_bins) + "]");
        if (!(s.min_expected > 0.0 && std::isfinite(s.min_expected)))
            invalid("parameters.statistics.min_expected", "must be finite and > 0");
        if (!(s.off_scalp_tolerance_cm >= 0.0 && std::isfinite(s.off_scalp_tolerance_cm)))
            invalid("parameters.statistics.off_scalp_tolerance_cm", "must be finite and >= 0");
    }
    if (r.output == OutputKind::SweepRow && !r.sweep)
        invalid("parameters.sweep", "is required for a sweep_row output");
    if (r.sweep && (r.sweep->runs < 1 || r.sweep->run >= r.sweep->runs))
        invalid("parameters.sweep.run", "must be below parameters.sweep.runs");
    if (r.sweep && !r.seed_override)
        invalid("seeds.override", "a sweep run always has its seed");
    const bool strands_output = r.output == OutputKind::Hair || r.output == OutputKind::Keys;
    if (r.obj_lines && !(strands_output && r.output_format == "obj"))
        invalid("parameters.export.obj_lines", "is only for an OBJ hair or keys output, not a " +
                                                   r.output_format + " " + to_string(r.output) +
                                                   " output");
    if (r.usd_wisp_groups && !(strands_output && r.output_format == "usda"))
        invalid("parameters.export.usd_wisp_groups",
                "is only for a USDA hair or keys output, not a " + r.output_format + " " +
                    to_string(r.output) + " output");
    if (r.threads < 0)
        invalid("threads", "must be >= 0");
}

void record_export_options(Provenance& record, const HairExportOptions& options)
{
    record.obj_lines.reset();
    record.usd_wisp_groups.reset();
    if (record.output != OutputKind::Hair && record.output != OutputKind::Keys)
        return;
    if (record.output_format == "obj")
        record.obj_lines = options.obj_lines;
    else if (record.output_format == "usda")
        record.usd_wisp_groups = options.usd_wisp_groups;
}

HairExportOptions recorded_export_options(const Provenance& record)
{
    HairExportOptions options;
    options.obj_lines = record.obj_lines.value_or(ObjLines::Polylines);
    options.usd_wisp_groups = record.usd_wisp_groups.value_or(UsdWispGroups::Prims);
    return options;
}

Provenance statistics_provenance(const ProgramInfo& program, const InputFile& style,
                                 const InputFile& head, const LengthUnit& units,
                                 const std::optional<InputFile>& scalp, std::uint64_t style_seed,
                                 std::optional<std::uint64_t> seed,
                                 const StatisticsSettings& settings, int threads,
                                 const std::string& out)
{
    namespace fs = std::filesystem;
    Provenance p;
    p.program = program;
    p.style = {fs::path(style.path).lexically_normal().string(), style.sha256};
    p.head = {fs::path(head.path).lexically_normal().string(), head.sha256};
    p.units = units;
    if (scalp)
        p.scalp = InputFile{fs::path(scalp->path).lexically_normal().string(), scalp->sha256};
    p.style_seed = style_seed;
    p.seed_override = seed;
    p.statistics = settings;
    p.threads = threads;
    p.output = OutputKind::Statistics;
    p.output_format = lower_extension(out);
    if (!p.output_format.empty())
        p.output_format.erase(0, 1);
    p.command = {"stats", "--style", p.style.path, "--head", p.head.path, "--units", units.name};
    if (units.name == "unitless")
        p.command.insert(p.command.end(), {"--scale", format_number(units.cm_per_unit)});
    if (p.scalp)
        p.command.insert(p.command.end(), {"--scalp", p.scalp->path});
    p.command.insert(p.command.end(), {"--out", fs::path(out).lexically_normal().string(), "--bins",
                                       std::to_string(settings.bins)});
    if (seed)
        p.command.insert(p.command.end(), {"--seed", std::to_string(*seed)});
    p.command.insert(p.command.end(), {"--threads", std::to_string(threads)});
    validate_provenance(p);
    return p;
}

std::string serialize_provenance(const Provenance& record)
{
    return detail::pretty_json(record_json(record)) + "\n";
}

std::string provenance_json_line(const Provenance& record)
{
    return record_json(record).dump(-1, ' ', false, Json::error_handler_t::replace);
}

namespace detail {

Provenance read_record(const Json& root, const std::string& source)
{
    return RecordReader(source).read(root);
}

} // namespace detail

Provenance parse_provenance(const std::string& json_text, const std::string& source)
{
    const RecordReader reader(source);
    return reader.read(reader.parse(json_text));
}

void check_input_file(const InputFile& recorded, const std::string& path, const std::string& what)
{
    const std::string actual = sha256_file(path);
    if (actual != recorded.sha256)
        throw InvalidInputException(
            what + " file " + path + " has SHA-256 " + actual +
            " but the record was made from one with SHA-256 " + recorded.sha256 +
            (path == recorded.path ? "" : " (recorded path " + recorded.path + ")"));
}

} // namespace hair
