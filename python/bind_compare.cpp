// Comparing two sets of strands (hair/analysis/hair_compare.h) and the comparison's JSON/CSV files
// (hair/analysis/comparison_export.h): hairstudio.compare and one function per figure. As in
// bind_statistics.cpp, results are the C++ structs, immutable, their arrays read-only views.

#include "bindings.h"

#include <filesystem>
#include <optional>
#include <utility>
#include <vector>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "hair/base/build_info.h"
#include "hair/analysis/comparison_export.h"
#include "hair/base/errors.h"
#include "hair/base/text.h"
#include "hair/analysis/hair_compare.h"

namespace hairpy {

namespace fs = std::filesystem;

namespace {

//! A comparison and the inputs it was made from (for the JSON's "inputs").
struct Comparison
{
    hair::HairComparison result;
    hair::ComparisonSources sources;
    std::string record_missing; //!< why its files can carry no record ("" when they can)
};

// The record of `hairgen compare` writing `c` to `out`.
hair::Provenance comparison_record(const Comparison& c, const fs::path& out)
{
    return hair::comparison_provenance(
        hair::ProgramInfo{"hairgen", hair::build_version(), hair::build_git_commit()}, c.sources,
        c.result.units, std::nullopt, c.result.options, out.string());
}

// Why `h`, compared on `head` as set `name`, is no set `hairgen compare` reads or generates the
// same ("" when it is).
std::string set_record_problem(const Hair& h, const hair::Head& head, const std::string& name)
{
    const hair::ComparedSource& s = h.source;
    if (s.kind == "style")
    {
        if (!h.record.base || h.record.keys)
            return name + ": " +
                   (h.record.missing.empty() ? "not generate()'s strands" : h.record.missing);
        if (h.record.base->head.sha256 != head.content_hash() ||
            h.record.base->units != head.units())
            return name + ": generated on another head (or in other units) than the comparison's "
                          "(hairgen compare generates a style on the comparison's head)";
        return {};
    }
    if (s.kind != "hair" || s.path.empty() || s.sha256.empty())
        return name + ": neither read from a hair file nor generated from a style file";
    if (!h.read_as_hairgen)
        return name + ": read with keep_single_points (hairgen compare drops 1-point strands)";
    if (h.units && *h.units != head.units())
        return name + ": in " + h.units->name + ", not in the head's units " + head.units().name +
               " (hairgen compare reads a hair file into the head's units: read_hair's "
               "target_units=head)";
    return {};
}

// The point match's options from Python: a spacing (cm) and (distance_cm, angle_deg) pairs, none
// for the defaults.
hair::PointMatchOptions
point_match_options(double spacing_cm,
                    const std::optional<std::vector<std::pair<double, double>>>& thresholds)
{
    hair::PointMatchOptions o;
    o.spacing_cm = spacing_cm;
    if (thresholds)
    {
        o.thresholds.clear();
        for (const auto& [distance_cm, angle_deg] : *thresholds)
            o.thresholds.push_back({distance_cm, angle_deg});
    }
    return o;
}

hair::CompareOptions compare_options(int samples, int threads, double off_scalp_tolerance_cm,
                                     std::optional<hair::PointMatchOptions> point_match = {})
{
    hair::CompareOptions options;
    options.samples = samples;
    options.threads = threads;
    options.off_scalp_tolerance_cm = off_scalp_tolerance_cm;
    options.point_match = std::move(point_match);
    hair::validate_compare_options(options);
    return options;
}

py::object point_match_options_of(const std::optional<hair::PointMatchOptions>& o)
{
    if (!o)
        return py::none();
    py::dict d;
    d["spacing_cm"] = o->spacing_cm;
    py::list thresholds;
    for (const hair::PointMatchThreshold& t : o->thresholds)
        thresholds.append(py::make_tuple(t.distance_cm, t.angle_deg));
    d["thresholds"] = thresholds;
    return d;
}

// (K, 3) float64 C-contiguous array of a strand's matched samples.
py::array_t<double, py::array::c_style | py::array::forcecast> samples_of(const py::object& values,
                                                                          const char* name)
{
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
    if (!a || a.ndim() != 2 || a.shape(1) != 3)
        throw hair::InvalidInputException(
            std::string(name) + ": must be an array of shape (K, 3), the samples of a strand");
    return a;
}

// A property getter of RootCoverage: one field of every scalp triangle.
template <class T>
auto coverage_of(T hair::TriangleCoverage::*field)
{
    return field_getter(&hair::RootCoverage::triangles, field);
}

void bind_results(py::module_& m)
{
    py::class_<hair::DistanceSummary>(
        m, "DistanceSummary",
        "Count, mean, median, 90th and 95th percentiles (numpy's linear interpolation) and "
        "maximum of distances (NaN but the count for none): in cm in a Comparison "
        "(compare_hair), in head units from strand_distances.")
        .def_readonly("count", &hair::DistanceSummary::count)
        .def_readonly("mean", &hair::DistanceSummary::mean)
        .def_readonly("median", &hair::DistanceSummary::median)
        .def_readonly("p90", &hair::DistanceSummary::p90)
        .def_readonly("p95", &hair::DistanceSummary::p95)
        .def_readonly("max", &hair::DistanceSummary::max)
        .def("__repr__", [](const hair::DistanceSummary& d) {
            return "<hairstudio.DistanceSummary count " + std::to_string(d.count) + ", mean " +
                   hair::format_significant(d.mean, 6) + ", median " +
                   hair::format_significant(d.median, 6) + ", max " +
                   hair::format_significant(d.max, 6) + ">";
        });

    py::class_<hair::NearestStrands>(
        m, "NearestStrands",
        "For each strand of one set, the nearest strand of the other at matched arc lengths: "
        "nearest (S,) uint32 indices and distance (S,) float64 RMS distances (read-only views), "
        "and their summary: cm in a Comparison, head units from strand_distances.")
        .def_property_readonly("nearest", vector_getter(&hair::NearestStrands::nearest))
        .def_property_readonly("distance", vector_getter(&hair::NearestStrands::distance))
        .def_readonly("summary", &hair::NearestStrands::summary);

    py::class_<hair::StrandDistances>(
        m, "StrandDistances",
        "Nearest-strand distances both ways (cm in a Comparison, head "
        "units from strand_distances).")
        .def_readonly("samples", &hair::StrandDistances::samples, "K, samples per strand.")
        .def_readonly("a_to_b", &hair::StrandDistances::a_to_b)
        .def_readonly("b_to_a", &hair::StrandDistances::b_to_a)
        .def_readonly("symmetric", &hair::StrandDistances::symmetric,
                      "Over all n_A + n_B distances of both directions.")
        .def_readonly("hausdorff", &hair::StrandDistances::hausdorff,
                      "max of both directions' maxima.");

    py::class_<hair::PointMatchScore>(
        m, "PointMatchScore",
        "The point match at one threshold: distance_cm (d) and angle_deg (theta), the points of "
        "A and of B with a match in the other set (matched_a, matched_b), precision = matched_a "
        "/ points_a, recall = matched_b / points_b and their harmonic mean f1.")
        .def_property_readonly(
            "distance_cm", [](const hair::PointMatchScore& s) { return s.threshold.distance_cm; })
        .def_property_readonly("angle_deg",
                               [](const hair::PointMatchScore& s) { return s.threshold.angle_deg; })
        .def_readonly("matched_a", &hair::PointMatchScore::matched_a)
        .def_readonly("matched_b", &hair::PointMatchScore::matched_b)
        .def_readonly("precision", &hair::PointMatchScore::precision)
        .def_readonly("recall", &hair::PointMatchScore::recall)
        .def_readonly("f1", &hair::PointMatchScore::f1)
        .def("__repr__", [](const hair::PointMatchScore& s) {
            return "<hairstudio.PointMatchScore " + hair::format_number(s.threshold.distance_cm) +
                   " cm, " + hair::format_number(s.threshold.angle_deg) + " deg: precision " +
                   hair::format_significant(s.precision, 6) + ", recall " +
                   hair::format_significant(s.recall, 6) + ", F1 " +
                   hair::format_significant(s.f1, 6) + ">";
        });

    py::class_<hair::PointMatch>(
        m, "PointMatch",
        "Point precision, recall and F1 of A against the reference B (docs/compare.md): a point "
        "matches when a point of the other set is within d of it and their directions (unit "
        "tangents, root to tip) differ by at most theta. spacing_cm (0: the strands' own "
        "points), points_a, points_b, and one PointMatchScore per threshold in scores.")
        .def_readonly("spacing_cm", &hair::PointMatch::spacing_cm)
        .def_readonly("points_a", &hair::PointMatch::points_a)
        .def_readonly("points_b", &hair::PointMatch::points_b)
        .def_readonly("scores", &hair::PointMatch::scores)
        .def("__repr__", [](const hair::PointMatch& p) {
            std::string f1;
            for (const hair::PointMatchScore& s : p.scores)
                f1 += (f1.empty() ? "" : ", ") + hair::format_significant(s.f1, 4);
            return "<hairstudio.PointMatch " + std::to_string(p.points_a) + " / " +
                   std::to_string(p.points_b) + " points, F1 " + f1 + ">";
        });

    py::class_<hair::DirectedPoints>(
        m, "DirectedPoints",
        "Points along strands (positions (N, 3) float32, head units) and the unit tangent at "
        "each (directions (N, 3) float32, root to tip; 0 0 0 where a strand has no direction), "
        "as the point match takes them (read-only views).")
        .def("__len__", &hair::DirectedPoints::size)
        .def_property_readonly("positions",
                               [](const py::object& self) {
                                   const auto& p = self.cast<const hair::DirectedPoints&>();
                                   return readonly_view(p.positions.data(),
                                                        {static_cast<py::ssize_t>(p.size()), 3},
                                                        {3 * sizeof(float), sizeof(float)}, self);
                               })
        .def_property_readonly("directions", [](const py::object& self) {
            const auto& p = self.cast<const hair::DirectedPoints&>();
            return readonly_view(p.directions.data(), {static_cast<py::ssize_t>(p.size()), 3},
                                 {3 * sizeof(float), sizeof(float)}, self);
        });

    py::class_<hair::DistributionDistance>(
        m, "DistributionDistance",
        "Two-sample Kolmogorov-Smirnov statistic with its asymptotic p-value, and the "
        "1-Wasserstein distance (in the values' unit).")
        .def_readonly("count_a", &hair::DistributionDistance::count_a)
        .def_readonly("count_b", &hair::DistributionDistance::count_b)
        .def_readonly("ks_statistic", &hair::DistributionDistance::ks_statistic)
        .def_readonly("ks_p_value", &hair::DistributionDistance::ks_p_value)
        .def_readonly("wasserstein", &hair::DistributionDistance::wasserstein)
        .def("__repr__", [](const hair::DistributionDistance& d) {
            return "<hairstudio.DistributionDistance KS " +
                   hair::format_significant(d.ks_statistic, 6) + " (p " +
                   hair::format_significant(d.ks_p_value, 6) + "), Wasserstein " +
                   hair::format_significant(d.wasserstein, 6) + ">";
        });

    py::class_<hair::LengthComparison>(m, "LengthComparison", "The two length distributions.")
        .def_readonly("a", &hair::LengthComparison::a,
                      "A's lengths (SampleStatistics): cm in a Comparison, head units "
                      "from length_comparison.")
        .def_readonly("b", &hair::LengthComparison::b)
        .def_readonly("absolute", &hair::LengthComparison::absolute,
                      "Of the lengths; wasserstein in their unit (cm in a Comparison).")
        .def_readonly("relative", &hair::LengthComparison::relative,
                      "Of L / mean(L), each set over its own mean.");

    py::class_<hair::RootCoverage>(
        m, "RootCoverage",
        "How the roots of A and B cover the head's scalp (areas in cm^2, fractions of the "
        "scalp's area). Per scalp triangle (sorted, read-only views): triangles, "
        "triangle_area_cm2, triangle_roots_a/_b, triangle_density_a/_b, "
        "triangle_density_difference (strands / cm^2).")
        .def_readonly("scalp_area_cm2", &hair::RootCoverage::scalp_area_cm2)
        .def_readonly("covered_a_cm2", &hair::RootCoverage::covered_a_cm2)
        .def_readonly("covered_b_cm2", &hair::RootCoverage::covered_b_cm2)
        .def_readonly("covered_both_cm2", &hair::RootCoverage::covered_both_cm2)
        .def_readonly("covered_either_cm2", &hair::RootCoverage::covered_either_cm2)
        .def_readonly("fraction_a", &hair::RootCoverage::fraction_a)
        .def_readonly("fraction_b", &hair::RootCoverage::fraction_b)
        .def_readonly("fraction_both", &hair::RootCoverage::fraction_both)
        .def_readonly("jaccard", &hair::RootCoverage::jaccard)
        .def_readonly("roots_a", &hair::RootCoverage::roots_a)
        .def_readonly("roots_b", &hair::RootCoverage::roots_b)
        .def_readonly("off_scalp_a", &hair::RootCoverage::off_scalp_a)
        .def_readonly("off_scalp_b", &hair::RootCoverage::off_scalp_b)
        .def_readonly("max_root_distance_a", &hair::RootCoverage::max_root_distance_a)
        .def_readonly("max_root_distance_b", &hair::RootCoverage::max_root_distance_b)
        .def_property_readonly("triangles", coverage_of(&hair::TriangleCoverage::triangle))
        .def_property_readonly("triangle_area_cm2", coverage_of(&hair::TriangleCoverage::area_cm2))
        .def_property_readonly("triangle_roots_a", coverage_of(&hair::TriangleCoverage::roots_a))
        .def_property_readonly("triangle_roots_b", coverage_of(&hair::TriangleCoverage::roots_b))
        .def_property_readonly("triangle_density_a",
                               coverage_of(&hair::TriangleCoverage::density_a))
        .def_property_readonly("triangle_density_b",
                               coverage_of(&hair::TriangleCoverage::density_b))
        .def_property_readonly("triangle_density_difference",
                               coverage_of(&hair::TriangleCoverage::density_difference));

    py::class_<hair::ComparedSource>(
        m, "ComparedSource",
        "Where a compared set came from, as the comparison's JSON records it: kind \"hair\" "
        "(path, sha256, format, file_units) or \"style\" (path, sha256 of the style file while "
        "the style is that file's document, else \"\", seed, preview), and the transform applied "
        "since.")
        .def_readonly("kind", &hair::ComparedSource::kind)
        .def_readonly("path", &hair::ComparedSource::path)
        .def_readonly("sha256", &hair::ComparedSource::sha256)
        .def_readonly("format", &hair::ComparedSource::format)
        .def_readonly("seed", &hair::ComparedSource::seed)
        .def_readonly("preview", &hair::ComparedSource::preview)
        .def_property_readonly("file_units",
                               [](const hair::ComparedSource& s) {
                                   return s.file_units
                                              ? std::optional<std::string>(s.file_units->name)
                                              : std::nullopt;
                               })
        .def_readonly("transform", &hair::ComparedSource::transform);

    py::class_<Comparison>(m, "Comparison",
                           "Every figure of hair A against a reference B on one head (compare).")
        .def_property_readonly("options",
                               [](const Comparison& c) {
                                   py::dict d;
                                   d["samples"] = c.result.options.samples;
                                   d["off_scalp_tolerance_cm"] =
                                       c.result.options.off_scalp_tolerance_cm;
                                   d["threads"] = c.result.options.threads;
                                   d["point_match"] =
                                       point_match_options_of(c.result.options.point_match);
                                   return d;
                               })
        .def_property_readonly(
            "units", [](const Comparison& c) { return c.result.units.name; },
            "The head's unit, which the strands were measured in; every length of the "
            "comparison is in cm.")
        .def_property_readonly("cm_per_unit",
                               [](const Comparison& c) { return c.result.units.cm_per_unit; })
        .def_property_readonly("strands_a", [](const Comparison& c) { return c.result.strands_a; })
        .def_property_readonly("strands_b", [](const Comparison& c) { return c.result.strands_b; })
        .def_property_readonly("points_a", [](const Comparison& c) { return c.result.points_a; })
        .def_property_readonly("points_b", [](const Comparison& c) { return c.result.points_b; })
        .def_property_readonly(
            "distances", [](const Comparison& c) { return &c.result.distances; },
            py::return_value_policy::reference_internal)
        .def_property_readonly(
            "point_match",
            [](const Comparison& c) -> const hair::PointMatch* {
                return c.result.point_match ? &*c.result.point_match : nullptr;
            },
            py::return_value_policy::reference_internal,
            "The PointMatch (precision, recall, F1), or None when compare was given "
            "point_match=False.")
        .def_property_readonly(
            "lengths", [](const Comparison& c) { return &c.result.lengths; },
            py::return_value_policy::reference_internal)
        .def_property_readonly(
            "coverage", [](const Comparison& c) { return &c.result.coverage; },
            py::return_value_policy::reference_internal)
        .def_property_readonly(
            "source_a", [](const Comparison& c) { return &c.sources.a; },
            py::return_value_policy::reference_internal)
        .def_property_readonly(
            "source_b", [](const Comparison& c) { return &c.sources.b; },
            py::return_value_policy::reference_internal)
        .def_property_readonly("head_path", [](const Comparison& c) { return c.sources.head_path; })
        .def_property_readonly("head_sha256",
                               [](const Comparison& c) { return c.sources.head_sha256; })
        .def(
            "to_json",
            [](const Comparison& c, const std::optional<std::string>& record) {
                std::optional<hair::Provenance> p;
                if (record)
                    p = hair::parse_provenance(*record, "record");
                return hair::comparison_json(c.result, c.sources, p ? &*p : nullptr);
            },
            py::arg("record") = py::none(),
            "The JSON text `hairgen compare --out X.json` writes (with the inputs); `record` (a "
            "provenance record's JSON text, e.g. provenance_record(\"X.json\")) goes in its "
            "\"provenance\" object.")
        .def(
            "provenance_record",
            [](const Comparison& c, const fs::path& out) {
                if (!c.record_missing.empty())
                    throw hair::InvalidInputException("no record can be made: " + c.record_missing);
                return hair::serialize_provenance(comparison_record(c, out));
            },
            py::arg("out"),
            "The provenance record (JSON text) `hairgen compare ... --out <out>` writes with this "
            "comparison: what write() puts in the file or its sidecar.\n\nRaises "
            "InvalidInputError saying why when no record can be made (see write).")
        .def(
            "to_csv", [](const Comparison& c) { return hair::comparison_csv(c.result); },
            "The CSV text `hairgen compare --out X.csv` writes (scope,figure,index,value).")
        .def(
            "write",
            [](const Comparison& c, const fs::path& path, const std::optional<bool>& provenance) {
                std::optional<hair::Provenance> record;
                if (want_record(provenance, c.record_missing, "Comparison.write"))
                    record = comparison_record(c, path);
                py::gil_scoped_release release;
                hair::write_comparison(c.result, c.sources, path.string(),
                                       record ? &*record : nullptr);
            },
            py::arg("path"), py::arg("provenance") = py::none(),
            "Writes .json or .csv by extension, atomically, as `hairgen compare` does, with the "
            "record `hairgen compare` writes with this file (in the JSON's \"provenance\" object, "
            "beside a CSV in its sidecar) whenever one can be made: both sets read from hair "
            "files into the head's units (read_hair target_units=head) or generated by "
            "generate() from style files unedited since, on this head, any transform applied "
            "through read_hair or Hair.transformed; the head loaded from a file with its own "
            "scalp. `hairgen reproduce` then writes the same bytes. provenance True: that "
            "record or InvalidInputError saying why there can be none; False: no record.\n\n"
            "Raises InvalidInputError for another extension, IOError when writing fails.")
        .def("__repr__", [](const Comparison& c) {
            return "<hairstudio.Comparison A " + std::to_string(c.result.strands_a) +
                   " strands, B " + std::to_string(c.result.strands_b) + " strands: mean A->B " +
                   hair::format_significant(c.result.distances.a_to_b.summary.mean, 6) +
                   ", Hausdorff " + hair::format_significant(c.result.distances.hausdorff, 6) +
                   " cm>";
        });

    py::class_<hair::ResampledStrands>(
        m, "ResampledStrands",
        "Strands resampled at K matched arc-length fractions i / (K - 1): coordinates "
        "(S, K, 3) float64, head units (read-only view).")
        .def_readonly("samples", &hair::ResampledStrands::samples)
        .def_property_readonly("strand_count", &hair::ResampledStrands::strand_count)
        .def("__len__", &hair::ResampledStrands::strand_count)
        .def_property_readonly("coordinates", [](const py::object& self) {
            const hair::ResampledStrands& r = self.cast<const hair::ResampledStrands&>();
            const auto k = static_cast<py::ssize_t>(r.samples);
            return readonly_view(r.coordinates.data(),
                                 {static_cast<py::ssize_t>(r.strand_count()), k, 3},
                                 {static_cast<py::ssize_t>(3 * sizeof(double)) * k,
                                  static_cast<py::ssize_t>(3 * sizeof(double)),
                                  static_cast<py::ssize_t>(sizeof(double))},
                                 self);
        });
}

} // namespace

void bind_compare(py::module_& m)
{
    bind_results(m);
    m.attr("min_compare_samples") = hair::min_compare_samples;
    m.attr("max_compare_samples") = hair::max_compare_samples;

    m.def(
        "compare",
        [](const Hair& a, const Hair& b, const hair::Head& head, int samples, int threads,
           double off_scalp_tolerance_cm, bool point_match, double point_spacing_cm,
           const std::optional<std::vector<std::pair<double, double>>>& point_thresholds) {
            std::optional<hair::PointMatchOptions> matching;
            if (point_match)
                matching = point_match_options(point_spacing_cm, point_thresholds);
            const hair::CompareOptions options =
                compare_options(samples, threads, off_scalp_tolerance_cm, matching);
            auto out = std::make_unique<Comparison>();
            out->sources = {a.source, b.source, head.source_path(), head.content_hash()};
            out->record_missing = head_record_problem(head);
            if (out->record_missing.empty())
                out->record_missing = set_record_problem(a, head, "A");
            if (out->record_missing.empty())
                out->record_missing = set_record_problem(b, head, "B");
            py::gil_scoped_release release;
            out->result = hair::compare_hair(a.strands, b.strands, head, options);
            return out;
        },
        py::arg("a"), py::arg("b"), py::arg("head"), py::arg("samples") = 16,
        py::arg("threads") = 0, py::arg("off_scalp_tolerance_cm") = 0.01,
        py::arg("point_match") = true,
        py::arg("point_spacing_cm") = hair::PointMatchOptions{}.spacing_cm,
        py::arg("point_thresholds") = py::none(),
        "Every figure of hair A against a reference B on `head` (a Comparison): nearest-strand "
        "RMS distances at `samples` matched arc lengths both ways, the point precision, recall "
        "and F1 (point_match; points every point_spacing_cm of arc length, 0 = the strands' own, "
        "at each (distance_cm, angle_deg) of point_thresholds, default (0.2, 20), (0.3, 30), "
        "(0.4, 40); point_match=False leaves it out, as hairgen compare --no-point-match), the "
        "length distributions' KS and Wasserstein distances, the roots' coverage of the head's "
        "scalp. A and B must be in the head's units and frame (read_hair's target_units and "
        "transform, Hair.transformed). The same values, bit for bit, for any `threads` (0 = "
        "all); the GIL is released meanwhile.\n\nRaises InvalidInputError for samples outside "
        "[2, 1024], a negative tolerance or thread count, a bad point spacing or threshold, and "
        "a set without strands or with a non-finite point (naming A or B and the strand).");
    m.def(
        "point_match",
        [](const Hair& a, const Hair& b, const py::object& units, double scale, double spacing_cm,
           const std::optional<std::vector<std::pair<double, double>>>& thresholds, int threads) {
            hair::LengthUnit unit;
            if (!units.is_none())
                unit = unit_of(units, scale, "units");
            else if (a.units)
                unit = *a.units;
            else
                throw hair::InvalidInputException(
                    "point_match: A has no unit (read without one): give units, a unit name or "
                    "a Head");
            const hair::CompareOptions options =
                compare_options(16, threads, 0.01, point_match_options(spacing_cm, thresholds));
            py::gil_scoped_release release;
            return hair::point_match(a.strands, b.strands, unit, options);
        },
        py::arg("a"), py::arg("b"), py::arg("units") = py::none(), py::arg("scale") = 1.0,
        py::arg("spacing_cm") = hair::PointMatchOptions{}.spacing_cm,
        py::arg("thresholds") = py::none(), py::arg("threads") = 0,
        "Point precision, recall and F1 of A against the reference B (PointMatch), in the same "
        "units and frame. units: theirs (a unit name, `scale` cm per unit for \"unitless\", or "
        "a Head); default A's. spacing_cm and the (distance_cm, angle_deg) thresholds in cm and "
        "degrees, as compare's point_spacing_cm and point_thresholds.");
    m.def(
        "directed_points",
        [](const Hair& h, double spacing, const std::string& name) {
            py::gil_scoped_release release;
            return hair::directed_points(h.strands, spacing, name.c_str());
        },
        py::arg("hair"), py::arg("spacing"), py::arg("name") = "hair",
        "The points every `spacing` (head units; 0 = the strands' own points) along each strand "
        "with their unit tangents (DirectedPoints), as the point match takes them.");
    m.def(
        "default_point_match_thresholds",
        [] {
            py::list out;
            for (const hair::PointMatchThreshold& t : hair::default_point_match_thresholds())
                out.append(py::make_tuple(t.distance_cm, t.angle_deg));
            return out;
        },
        "The point match's default (distance_cm, angle_deg) thresholds: (0.2, 20), (0.3, 30), "
        "(0.4, 40).");
    m.def(
        "strand_distances",
        [](const Hair& a, const Hair& b, int samples, int threads) {
            const hair::CompareOptions options = compare_options(samples, threads, 0.01);
            py::gil_scoped_release release;
            return hair::strand_distances(a.strands, b.strands, options);
        },
        py::arg("a"), py::arg("b"), py::arg("samples") = 16, py::arg("threads") = 0,
        "Nearest-strand distances both ways (StrandDistances).");
    m.def(
        "length_comparison",
        [](const Hair& a, const Hair& b) { return hair::length_comparison(a.strands, b.strands); },
        py::arg("a"), py::arg("b"), "The two length distributions (LengthComparison).");
    m.def(
        "root_coverage",
        [](const Hair& a, const Hair& b, const hair::Head& head, double off_scalp_tolerance_cm) {
            const hair::CompareOptions options = compare_options(16, 0, off_scalp_tolerance_cm);
            py::gil_scoped_release release;
            return hair::root_coverage(a.strands, b.strands, head, options);
        },
        py::arg("a"), py::arg("b"), py::arg("head"), py::arg("off_scalp_tolerance_cm") = 0.01,
        "How the roots of A and B cover the head's scalp (RootCoverage).");
    m.def(
        "resample_strands",
        [](const Hair& h, int samples, const std::string& name) {
            py::gil_scoped_release release;
            return hair::resample_strands(h.strands, samples, name.c_str());
        },
        py::arg("hair"), py::arg("samples") = 16, py::arg("name") = "hair",
        "Every strand resampled at `samples` matched arc lengths (ResampledStrands); `name` "
        "starts the error messages.");
    m.def(
        "nearest_strands",
        [](const hair::ResampledStrands& from, const hair::ResampledStrands& to, int threads) {
            py::gil_scoped_release release;
            return hair::nearest_strands(from, to, threads);
        },
        py::arg("from_strands"), py::arg("to_strands"), py::arg("threads") = 0,
        "The exact nearest strand of `to_strands` for every strand of `from_strands` "
        "(NearestStrands); both resampled with the same K.");
    m.def(
        "matched_rms_distance",
        [](const py::object& a, const py::object& b) {
            const auto sa = samples_of(a, "a");
            const auto sb = samples_of(b, "b");
            if (sa.shape(0) != sb.shape(0) || sa.shape(0) < 1)
                throw hair::InvalidInputException(
                    "a and b must have the same number of samples, at least 1");
            return hair::matched_rms_distance(sa.data(), sb.data(), static_cast<int>(sa.shape(0)));
        },
        py::arg("a"), py::arg("b"),
        "The RMS distance of two strands' (K, 3) matched samples (head units).");
    m.def("summarize_distances", &hair::summarize_distances, py::arg("distances"),
          "DistanceSummary of distances.\n\nRaises InvalidInputError for a negative or "
          "non-finite distance, naming its index.");
    m.def("distribution_distance", &hair::distribution_distance, py::arg("a"), py::arg("b"),
          "KS statistic, its p-value and the Wasserstein distance of two samples "
          "(DistributionDistance).\n\nRaises InvalidInputError for an empty sample or a "
          "non-finite value.");
    m.def("kolmogorov_survival", &hair::kolmogorov_survival, py::arg("x"),
          "Kolmogorov's limiting distribution's survival function Q(x) = P(K > x).");
}

} // namespace hairpy
