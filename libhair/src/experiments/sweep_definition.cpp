#include "hair/experiments/sweep_definition.h"

#include "hair/base/errors.h"
#include "hair/base/text.h"
#include "base/json_reader.h"
#include "experiments/provenance_json.h"
#include "hair/experiments/sweep_row.h"

namespace hair {

namespace {

using detail::Json;
using detail::JsonReader;

std::string describe_units(const LengthUnit& u)
{
    return detail::json_quoted(u.name) + " (" + format_number(u.cm_per_unit) + " cm per unit)";
}

} // namespace

std::string serialize_sweep_definition(const SweepDefinition& d)
{
    const ParameterGrid grid(d.ranges, d.seeds);
    Json vary = Json::array();
    for (const ParameterRange& r : d.ranges)
        vary.push_back(to_string(r));
    Json j = Json::object();
    j["format"] = SweepDefinition::format_name;
    j["version"] = SweepDefinition::format_version;
    j["inputs"] = detail::inputs_json(d.style, d.head, d.units, d.scalp);
    j["vary"] = std::move(vary);
    j["seeds"] = to_string(d.seeds);
    j["statistics"] = detail::statistics_settings_json(d.statistics);
    j["hair"] = d.hair_format.empty() ? Json(nullptr) : Json(d.hair_format);
    j["runs"] = grid.run_count();
    j["columns"] = sweep_row_columns(grid.targets());
    return detail::pretty_json(j) + "\n";
}

SweepDefinition parse_sweep_definition(const std::string& json_text, const std::string& source)
{
    const JsonReader r(source);
    const Json root = r.parse(json_text);
    r.check_format(root, SweepDefinition::format_name, SweepDefinition::format_version,
                   "a Hair Studio sweep definition");
    r.reject_unknown_keys(
        root, "",
        {"format", "version", "inputs", "vary", "seeds", "statistics", "hair", "runs", "columns"});
    SweepDefinition d;
    const Json& inputs = r.required(root, "inputs", "");
    r.expect_object(inputs, "inputs");
    r.reject_unknown_keys(inputs, "inputs", {"style", "head", "scalp"});
    d.style =
        detail::read_input_file(r, r.required(inputs, "style", "inputs"), "inputs.style", false);
    const Json& head = r.required(inputs, "head", "inputs");
    d.head = detail::read_input_file(r, head, "inputs.head", true);
    d.units = detail::read_units(r, r.required(head, "units", "inputs.head"), "inputs.head.units");
    const Json& scalp = r.required(inputs, "scalp", "inputs");
    if (!scalp.is_null())
        d.scalp = detail::read_input_file(r, scalp, "inputs.scalp", false);

    const Json& vary = r.required(root, "vary", "");
    r.expect_array(vary, "vary");
    for (std::size_t i = 0; i < vary.size(); ++i)
    {
        const std::string path = JsonReader::index("vary", i);
        const std::string text = r.string_field(vary[i], path);
        try
        {
            d.ranges.push_back(parse_parameter_range(text, "range"));
        }
        catch (const InvalidInputException& e)
        {
            r.fail(path, e.what());
        }
    }
    if (root.at("version").get<std::int64_t>() < 2 && d.units.cm_per_unit != 1.0)
        for (std::size_t i = 0; i < d.ranges.size(); ++i)
            if (is_length_parameter(d.ranges[i].target.parameter))
                r.fail(JsonReader::index("vary", i),
                       "varies a length in the head's units (a version 1 sweep), here " +
                           format_number(d.units.cm_per_unit) +
                           " cm per unit; this build sets lengths in cm: start the sweep in a "
                           "new folder");
    const std::string seeds = r.string_field(r.required(root, "seeds", ""), "seeds");
    try
    {
        d.seeds = parse_seed_range(seeds, "seeds");
    }
    catch (const InvalidInputException& e)
    {
        r.fail("seeds", e.what());
    }
    d.statistics =
        detail::read_statistics_settings(r, r.required(root, "statistics", ""), "statistics");
    const Json& hair = r.required(root, "hair", "");
    if (!hair.is_null())
    {
        d.hair_format = r.string_field(hair, "hair");
        if (d.hair_format != "hair" && d.hair_format != "obj" && d.hair_format != "usda")
            r.fail("hair", "must be null, \"hair\", \"obj\" or \"usda\", got " +
                               JsonReader::describe(hair));
    }
    std::uint64_t runs = 0;
    try
    {
        runs = ParameterGrid(d.ranges, d.seeds).run_count();
    }
    catch (const InvalidInputException& e)
    {
        r.fail("vary", e.what());
    }
    // runs and columns are derived; a file where they disagree was edited or is damaged.
    const Json& stored_runs = r.required(root, "runs", "");
    if (!stored_runs.is_number_unsigned() || stored_runs.get<std::uint64_t>() != runs)
        r.fail("runs", "must be " + std::to_string(runs) + " (the runs of vary and seeds), got " +
                           JsonReader::describe(stored_runs));
    const Json& stored_columns = r.required(root, "columns", "");
    r.expect_array(stored_columns, "columns");
    // The rows in the folder have the stored columns; rows of other columns do not mix with this
    // build's (before version 3 the lengths were in head units, named without "_cm").
    const std::vector<std::string> columns =
        sweep_row_columns(ParameterGrid(d.ranges, d.seeds).targets());
    if (stored_columns != Json(columns))
        r.fail("columns",
               "the rows in this folder have other columns than this build writes (a sweep "
               "started by a version before 3, with lengths in head units?): start the sweep in "
               "a new folder");
    return d;
}

std::optional<std::string> sweep_definition_difference(const SweepDefinition& stored,
                                                       const SweepDefinition& current)
{
    const auto differ = [](const std::string& field, const std::string& there,
                           const std::string& here) {
        return field + ": " + there + " in the folder, " + here + " now";
    };
    if (stored.style.sha256 != current.style.sha256)
        return differ("the style file's SHA-256", stored.style.sha256, current.style.sha256);
    if (stored.head.sha256 != current.head.sha256)
        return differ("the head file's SHA-256", stored.head.sha256, current.head.sha256);
    if (!(stored.units == current.units))
        return differ("the head's units", describe_units(stored.units),
                      describe_units(current.units));
    if (stored.scalp.has_value() != current.scalp.has_value() ||
        (stored.scalp && stored.scalp->sha256 != current.scalp->sha256))
        return differ("the scalp file", stored.scalp ? "SHA-256 " + stored.scalp->sha256 : "none",
                      current.scalp ? "SHA-256 " + current.scalp->sha256 : "none");
    if (stored.ranges.size() != current.ranges.size())
        return differ("the number of --vary ranges", std::to_string(stored.ranges.size()),
                      std::to_string(current.ranges.size()));
    for (std::size_t i = 0; i < stored.ranges.size(); ++i)
        if (!(stored.ranges[i] == current.ranges[i]))
            return differ("vary[" + std::to_string(i) + "]",
                          detail::json_quoted(to_string(stored.ranges[i])),
                          detail::json_quoted(to_string(current.ranges[i])));
    if (!(stored.seeds == current.seeds))
        return differ("seeds", detail::json_quoted(to_string(stored.seeds)),
                      detail::json_quoted(to_string(current.seeds)));
    if (stored.statistics.bins != current.statistics.bins)
        return differ("bins", std::to_string(stored.statistics.bins),
                      std::to_string(current.statistics.bins));
    if (!(stored.statistics == current.statistics))
        return differ("statistics settings", "other", "these");
    if (stored.hair_format != current.hair_format)
        return differ(
            "hair", stored.hair_format.empty() ? "none" : detail::json_quoted(stored.hair_format),
            current.hair_format.empty() ? "none" : detail::json_quoted(current.hair_format));
    return std::nullopt;
}

} // namespace hair
