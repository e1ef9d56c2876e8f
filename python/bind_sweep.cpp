// Parameter sweeps (hair/experiments/parameter_sweep.h, hair/experiments/sweep_row.h): the range grammar and its
// values, the grid of runs and their numbering, setting a wisp parameter by name, and the figures
// of one run, so that Python runs exactly the runs of `hairgen sweep` and gets its rows.

#include "bindings.h"

#include <cmath>
#include <limits>
#include <variant>

#include <pybind11/operators.h>
#include <pybind11/stl.h>

#include "hair/base/errors.h"
#include "hair/base/text.h"
#include "hair/experiments/parameter_sweep.h"
#include "hair/experiments/sweep_row.h"

namespace hairpy {

namespace {

// "100.density" or "all.length_sd" (the WISP.PARAM part of --vary), as libhair parses it.
hair::ParameterTarget parse_target(const std::string& text)
{
    return hair::parse_parameter_target(text, "parameter target \"" + text + "\"");
}

using TargetArg = std::variant<hair::ParameterTarget, std::string>;
using RangeArg = std::variant<hair::ParameterRange, std::string>;
using SeedsArg = std::variant<hair::SeedRange, std::string, std::uint64_t>;

hair::ParameterTarget target_of(const TargetArg& t)
{
    if (const auto* s = std::get_if<std::string>(&t))
        return parse_target(*s);
    return std::get<hair::ParameterTarget>(t);
}

std::vector<hair::ParameterTarget> targets_of(const std::vector<TargetArg>& targets)
{
    std::vector<hair::ParameterTarget> out;
    for (const TargetArg& t : targets)
        out.push_back(target_of(t));
    return out;
}

hair::SeedRange seeds_of(const SeedsArg& seeds)
{
    if (const auto* s = std::get_if<std::string>(&seeds))
        return hair::parse_seed_range(*s, "seeds");
    if (const auto* n = std::get_if<std::uint64_t>(&seeds))
        return hair::SeedRange{*n, *n};
    return std::get<hair::SeedRange>(seeds);
}

// The row as {column: value}, in sweep_csv_line's order: ints for the integer columns, floats
// (NaN where the CSV cell is empty) for the others.
py::dict row_dict(const hair::SweepRow& row)
{
    std::vector<hair::ParameterTarget> targets;
    for (const hair::ParameterSetting& s : row.settings)
        targets.push_back(s.target);
    const std::vector<std::string> columns = hair::sweep_row_columns(targets);
    const std::vector<hair::SweepValue> values = hair::sweep_row_values(row);
    if (columns.size() != values.size())
        throw hair::HairError("sweep row " + std::to_string(row.run) + ": " +
                              std::to_string(values.size()) + " values for " +
                              std::to_string(columns.size()) + " columns");
    py::dict d;
    for (std::size_t i = 0; i < columns.size(); ++i)
        d[py::str(columns[i])] =
            std::visit([](auto v) -> py::object { return py::cast(v); }, values[i]);
    return d;
}

std::shared_ptr<Style> with_doc(const Style& style, hair::StyleDocument doc)
{
    auto out = std::make_shared<Style>(style);
    out->doc = std::move(doc);
    return out;
}

} // namespace

void bind_sweep(py::module_& m)
{
    m.attr("sweep_parameters") = py::cast(std::vector<std::string>{
        "density", "length_sd", "max_offset", "offset_growth", "shape_variation",
        "samples_per_segment", "curl_radius", "curl_pitch", "wave_amplitude", "wave_wavelength",
        "twist_turns_per_cm", "clump_strength", "clump_start", "clump_exponent", "frizz_amplitude",
        "frizz_frequency"});
    m.attr("max_range_values") = hair::max_range_values;
    m.attr("max_sweep_runs") = hair::max_sweep_runs;

    py::class_<hair::ParameterTarget>(
        m, "ParameterTarget",
        "A numeric wisp parameter of one wisp (wisp = its id) or of every wisp (wisp = None, "
        "\"all\"): str() is \"100.density\" / \"all.length_sd\".")
        .def(py::init(&parse_target), py::arg("text"),
             "From \"WISP.PARAM\"; raises InvalidInputError naming the text.")
        .def_readonly("wisp", &hair::ParameterTarget::wisp)
        .def_property_readonly(
            "parameter",
            [](const hair::ParameterTarget& t) { return hair::to_string(t.parameter); })
        .def("__str__", [](const hair::ParameterTarget& t) { return hair::to_string(t); })
        .def("__repr__",
             [](const hair::ParameterTarget& t) {
                 return "<hairstudio.ParameterTarget " + hair::to_string(t) + ">";
             })
        .def(py::self == py::self)
        .def("__hash__",
             [](const hair::ParameterTarget& t) { return py::hash(py::str(hair::to_string(t))); });

    py::class_<hair::ParameterRange>(
        m, "ParameterRange",
        "One varied parameter: a target and an inclusive range START:STOP:STEP (or one value); "
        "str() is its canonical text.")
        .def(py::init([](const std::string& text) {
                 return hair::parse_parameter_range(text, "range");
             }),
             py::arg("text"),
             "Parses WISP.PARAM=START:STOP:STEP or WISP.PARAM=VALUE (parse_parameter_range).")
        .def_readonly("target", &hair::ParameterRange::target)
        .def_readonly("start", &hair::ParameterRange::start)
        .def_readonly("stop", &hair::ParameterRange::stop)
        .def_readonly("step", &hair::ParameterRange::step, "0 for a single value.")
        .def("values", &hair::range_values,
             "The values, the same on every machine: start, start + i step rounded to 12 "
             "significant digits, ..., stop as typed.")
        .def("__str__", [](const hair::ParameterRange& r) { return hair::to_string(r); })
        .def("__repr__",
             [](const hair::ParameterRange& r) {
                 return "<hairstudio.ParameterRange " + hair::to_string(r) + ">";
             })
        .def(py::self == py::self);
    m.def("parse_parameter_range", &hair::parse_parameter_range, py::arg("text"),
          py::arg("option") = "--vary",
          "Parses WISP.PARAM=START:STOP:STEP or WISP.PARAM=VALUE (a ParameterRange).\n\nRaises "
          "InvalidInputError starting with `option` and the text.");
    m.def("range_values", &hair::range_values, py::arg("range"),
          "The values of a ParameterRange, as hairgen sweep computes them.");

    py::class_<hair::SeedRange>(m, "SeedRange", "An inclusive range of seeds, first:last.")
        .def(
            py::init([](const std::string& text) { return hair::parse_seed_range(text, "seeds"); }),
            py::arg("text"), "Parses \"A:B\" or \"A\".")
        .def_readonly("first", &hair::SeedRange::first)
        .def_readonly("last", &hair::SeedRange::last)
        .def_property_readonly("count", &hair::SeedRange::count)
        .def("__str__", [](const hair::SeedRange& s) { return hair::to_string(s); })
        .def("__repr__", [](const hair::SeedRange& s) {
            return "<hairstudio.SeedRange " + hair::to_string(s) + ">";
        });
    m.def("parse_seed_range", &hair::parse_seed_range, py::arg("text"),
          py::arg("option") = "--seeds", "Parses \"A:B\" (A <= B) or \"A\" (a SeedRange).");

    py::class_<hair::ParameterSetting>(m, "ParameterSetting", "One parameter set to one value.")
        .def(py::init([](const TargetArg& target, double value) {
                 return hair::ParameterSetting{target_of(target), value};
             }),
             py::arg("target"), py::arg("value"))
        .def_readonly("target", &hair::ParameterSetting::target)
        .def_readonly("value", &hair::ParameterSetting::value)
        .def("__repr__",
             [](const hair::ParameterSetting& s) {
                 return "<hairstudio.ParameterSetting " + hair::to_string(s.target) + "=" +
                        hair::format_number(s.value) + ">";
             })
        .def(py::self == py::self);

    py::class_<hair::SweepRun>(m, "SweepRun", "One run of a sweep: index, seed, the settings.")
        .def_readonly("index", &hair::SweepRun::index)
        .def_readonly("seed", &hair::SweepRun::seed)
        .def_readonly("settings", &hair::SweepRun::settings,
                      "A ParameterSetting per range, in order.")
        .def("__repr__", [](const hair::SweepRun& r) {
            std::string values;
            for (const hair::ParameterSetting& s : r.settings)
                values += ", " + hair::to_string(s.target) + "=" + hair::format_number(s.value);
            return "<hairstudio.SweepRun " + std::to_string(r.index) + ": seed " +
                   std::to_string(r.seed) + values + ">";
        });

    py::class_<hair::ParameterGrid>(
        m, "ParameterGrid",
        "The runs of a sweep: every combination of the ranges' values and the seeds, numbered "
        "like nested loops in the order given (the first range outermost, the seeds innermost), "
        "as `hairgen sweep --vary ... --seeds A:B` numbers them.")
        .def(py::init([](const std::vector<RangeArg>& ranges, const SeedsArg& seeds) {
                 std::vector<hair::ParameterRange> parsed;
                 for (const RangeArg& r : ranges)
                 {
                     if (const auto* s = std::get_if<std::string>(&r))
                         parsed.push_back(hair::parse_parameter_range(*s, "--vary"));
                     else
                         parsed.push_back(std::get<hair::ParameterRange>(r));
                 }
                 return hair::ParameterGrid(std::move(parsed), seeds_of(seeds));
             }),
             py::arg("ranges"), py::arg("seeds") = std::string("1"),
             "ranges: texts (\"100.density=80:160:20\") or ParameterRange; seeds: \"A:B\", one "
             "seed, or a SeedRange.\n\nRaises InvalidInputError for a bad range, a target "
             "given twice, an `all` range after a range of one wisp with the same parameter, "
             "or too many runs.")
        .def_property_readonly("ranges", &hair::ParameterGrid::ranges)
        .def_property_readonly("values", &hair::ParameterGrid::values,
                               "range_values of each range.")
        .def_property_readonly("seeds", &hair::ParameterGrid::seeds)
        .def_property_readonly("run_count", &hair::ParameterGrid::run_count)
        .def("__len__", &hair::ParameterGrid::run_count)
        .def("run", &hair::ParameterGrid::run, py::arg("index"),
             "The run with this index.\n\nRaises InvalidInputError for index >= run_count.")
        .def("__getitem__",
             [](const hair::ParameterGrid& g, std::int64_t i) {
                 const auto n = static_cast<std::int64_t>(g.run_count());
                 if (i < 0)
                     i += n;
                 if (i < 0 || i >= n)
                     throw py::index_error("run index out of range (the grid has " +
                                           std::to_string(n) + " runs)");
                 return g.run(static_cast<std::uint64_t>(i));
             })
        .def_property_readonly("targets", &hair::ParameterGrid::targets)
        .def_property_readonly(
            "columns",
            [](const hair::ParameterGrid& g) { return hair::sweep_row_columns(g.targets()); },
            "The columns of this sweep's rows (sweep.csv's header).")
        .def(
            "validate", [](const hair::ParameterGrid& g, const Style& s) { g.validate(s.doc); },
            py::arg("style"),
            "Checks every value of every range against the style before any run (the wisps "
            "exist, whole numbers for samples_per_segment, libhair's parameter ranges).\n\n"
            "Raises InvalidInputError naming the range.")
        .def("__repr__", [](const hair::ParameterGrid& g) {
            return "<hairstudio.ParameterGrid " + std::to_string(g.ranges().size()) +
                   " ranges, seeds " + hair::to_string(g.seeds()) + ": " +
                   std::to_string(g.run_count()) + " runs>";
        });

    m.def(
        "apply_parameter",
        [](Style& style, const TargetArg& target, double value,
           const std::optional<std::string>& where) {
            const hair::ParameterTarget t = target_of(target);
            hair::apply_parameter(style.doc, hair::ParameterSetting{t, value},
                                  where.value_or(hair::to_string(t)));
        },
        py::arg("style"), py::arg("target"), py::arg("value"), py::arg("where") = py::none(),
        "Sets the parameter of the targeted wisp (\"100.density\"; every wisp for "
        "\"all.density\") of `style`, in place.\n\nRaises InvalidInputError starting with "
        "`where` (default: the target) for a wisp that does not exist, a samples_per_segment "
        "that is not whole, or a value libhair's validate_params refuses; the style is then "
        "unchanged.");
    m.def(
        "apply_settings",
        [](const Style& style, const std::vector<hair::ParameterSetting>& settings) {
            return with_doc(style, hair::apply_settings(style.doc, settings));
        },
        py::arg("style"), py::arg("settings"),
        "A copy of `style` with the settings (a run's) applied in order.");
    m.def(
        "varied_wisps",
        [](const std::vector<TargetArg>& targets) {
            return hair::varied_wisps(targets_of(targets));
        },
        py::arg("targets"), "The wisp ids the targets name (not `all`), each once, in order.");
    m.def(
        "sweep_row_columns",
        [](const std::vector<TargetArg>& targets) {
            return hair::sweep_row_columns(targets_of(targets));
        },
        py::arg("targets"),
        "The column names of the rows of a sweep with these range targets (docs/experiments.md).");
    m.def(
        "sweep_csv_header",
        [](const std::vector<TargetArg>& targets) {
            return hair::sweep_csv_header(targets_of(targets));
        },
        py::arg("targets"), "The CSV header line of sweep_row_columns, with its newline.");

    py::class_<hair::SweepWispFigures>(m, "SweepWispFigures",
                                       "The figures of one varied wisp in a row.")
        .def_readonly("wisp_id", &hair::SweepWispFigures::wisp_id)
        .def_readonly("strand_count", &hair::SweepWispFigures::strand_count)
        .def_readonly("requested_density", &hair::SweepWispFigures::requested_density)
        .def_readonly("achieved_density", &hair::SweepWispFigures::achieved_density)
        .def_readonly("key_length", &hair::SweepWispFigures::key_length, "cm.")
        .def_readonly("length_mean", &hair::SweepWispFigures::length_mean, "cm.")
        .def_readonly("length_sd", &hair::SweepWispFigures::length_sd, "cm.")
        .def_readonly("length_fit", &hair::SweepWispFigures::length_fit)
        .def_readonly("offset_growth_fit", &hair::SweepWispFigures::offset_growth_fit,
                      "cm per control point, cm at index 1.");

    py::class_<hair::SweepRow>(m, "SweepRow",
                               "The figures of one run: a row of sweep.csv (docs/experiments.md).")
        .def_readonly("run", &hair::SweepRow::run)
        .def_readonly("seed", &hair::SweepRow::seed)
        .def_readonly("settings", &hair::SweepRow::settings)
        .def_readonly("strand_count", &hair::SweepRow::strand_count)
        .def_readonly("point_count", &hair::SweepRow::point_count)
        .def_readonly("requested_density", &hair::SweepRow::requested_density)
        .def_readonly("achieved_density", &hair::SweepRow::achieved_density)
        .def_readonly("length_mean", &hair::SweepRow::length_mean, "cm.")
        .def_readonly("length_sd", &hair::SweepRow::length_sd, "cm.")
        .def_readonly("relative_length_mean", &hair::SweepRow::relative_length_mean)
        .def_readonly("relative_length_sd", &hair::SweepRow::relative_length_sd)
        .def_readonly("relative_length_fit", &hair::SweepRow::relative_length_fit)
        .def_readonly("offset_growth_fit", &hair::SweepRow::offset_growth_fit,
                      "cm per control point, cm at index 1.")
        .def_readonly("wisps", &hair::SweepRow::wisps, "SweepWispFigures of each varied wisp.")
        .def("to_dict", &row_dict,
             "{column: value} in the CSV's column order: ints for run, seed, counts and degrees "
             "of freedom, floats for the rest (NaN where the CSV cell is empty).")
        .def("csv_line", &hair::sweep_csv_line,
             "The row as sweep.csv writes it (shortest round-trip doubles, with its newline).")
        .def("__repr__", [](const hair::SweepRow& r) {
            return "<hairstudio.SweepRow run " + std::to_string(r.run) + ", seed " +
                   std::to_string(r.seed) + ": " + std::to_string(r.strand_count) + " strands>";
        });

    m.def("sweep_row", &hair::sweep_row, py::arg("run"), py::arg("statistics"),
          "The row of `run` from the StyleStatistics of its strands.\n\nRaises "
          "InvalidInputError naming a varied wisp the statistics do not have.");
    m.def(
        "measure_sweep_run",
        [](const Style& style, const hair::Head& head, const hair::SweepRun& run, int bins,
           double min_expected, double off_scalp_tolerance_cm, int threads) {
            if (threads < 0)
                throw hair::InvalidInputException(
                    "threads: must be >= 0 (0 = all hardware threads), got " +
                    std::to_string(threads));
            hair::StatisticsOptions options;
            options.bins = bins;
            options.min_expected = min_expected;
            options.off_scalp_tolerance_cm = off_scalp_tolerance_cm;
            hair::validate_statistics_options(options);
            const hair::StyleDocument doc = style.doc;
            py::gil_scoped_release release;
            hair::validate_against_head(doc, head);
            std::optional<hair::Head> storage;
            hair::HairStrands strands;
            return hair::measure_sweep_run(doc, head_on_style_scalp(doc, head, storage), run,
                                           options, threads, strands);
        },
        py::arg("style"), py::arg("head"), py::arg("run"), py::arg("bins") = 20,
        py::arg("min_expected") = 5.0, py::arg("off_scalp_tolerance_cm") = 0.01,
        py::arg("threads") = 0,
        "One run as `hairgen sweep` runs it: the run's settings applied to a copy of the style, "
        "generated with the run's seed, measured (style_statistics with `bins`), its SweepRow. "
        "The same row for any thread count; the GIL is released meanwhile.");
}

} // namespace hairpy
