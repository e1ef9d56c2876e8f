// The statistics of hair (hair/analysis/hair_statistics.h) and their JSON/CSV files
// (hair/analysis/statistics_export.h): one Python function per figure function, the bundles
// wisp_statistics / style_statistics, and the provenance record `hairgen stats` writes.
//
// Results are the C++ structs, immutable in Python; their arrays are read-only numpy views of the
// structs' own vectors (per-bin counts, per-control-point statistics, per-triangle roots), which
// keep the result alive through their base. A sub-result (stats.wisps[0].length_histogram) keeps
// its parent alive in turn.

#include "bindings.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <optional>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "hair/base/build_info.h"
#include "hair/base/errors.h"
#include "hair/base/text.h"
#include "hair/analysis/hair_statistics.h"
#include "hair/experiments/provenance.h"
#include "hair/experiments/provenance_embedding.h"
#include "hair/analysis/statistics_export.h"

namespace hairpy {

namespace fs = std::filesystem;

namespace {

using hair::SampleStatistics;

// The per-control-point statistics of an OffsetProfile as columns, viewing the profile's vector.
struct StatisticsColumns
{
    py::object owner; // the OffsetProfile that holds `values`, kept alive
    const std::vector<SampleStatistics>* values{nullptr};
};

constexpr auto internal = py::return_value_policy::reference_internal;

// A property getter of StatisticsColumns: the view of one field of every SampleStatistics.
template <class T>
auto column_getter(T SampleStatistics::*field)
{
    return [field](const py::object& self) {
        return field_view(*self.cast<const StatisticsColumns&>().values, field, self);
    };
}

// The strands a figure of any hair covers: None = all, a WispRange, or a slice with step 1.
hair::StrandSpan span_of(const Hair& h, const py::object& strands)
{
    if (strands.is_none())
        return hair::all_strands(h.strands);
    if (py::isinstance<hair::HairStrands::WispRange>(strands))
        return hair::wisp_strands(strands.cast<const hair::HairStrands::WispRange&>());
    if (py::isinstance<py::slice>(strands))
    {
        py::ssize_t start = 0, stop = 0, step = 0, length = 0;
        if (!strands.cast<py::slice>().compute(static_cast<py::ssize_t>(h.strands.strand_count()),
                                               &start, &stop, &step, &length))
            throw py::error_already_set();
        if (step != 1)
            throw hair::InvalidInputException("strands: a slice of strands must have step 1");
        return hair::StrandSpan{static_cast<std::uint32_t>(start),
                                static_cast<std::uint32_t>(length)};
    }
    throw py::type_error("strands: expected None (every strand), a WispRange or a slice");
}

hair::StatisticsOptions statistics_options(const Hair& h, int bins, double min_expected,
                                           double off_scalp_tolerance_cm,
                                           std::optional<std::uint64_t> seed)
{
    hair::StatisticsOptions options;
    options.bins = bins;
    options.min_expected = min_expected;
    options.off_scalp_tolerance_cm = off_scalp_tolerance_cm;
    options.seed = seed ? seed : h.seed;
    hair::validate_statistics_options(options);
    return options;
}

// Runs `f(doc, head, strands, options)` for generated hair against its style, with the GIL
// released, on the style's scalp (as the strands were generated).
template <class F>
auto of_style(const Style& style, const hair::Head& head, const Hair& h, int bins,
              double min_expected, double off_scalp_tolerance_cm, std::optional<std::uint64_t> seed,
              F&& f)
{
    const hair::StyleDocument doc = style.doc; // under the GIL: Python may edit the style
    const hair::StatisticsOptions options =
        statistics_options(h, bins, min_expected, off_scalp_tolerance_cm, seed);
    py::gil_scoped_release release;
    std::optional<hair::Head> storage;
    return f(doc, head_on_style_scalp(doc, head, storage), h.strands, options);
}

// The keyword arguments every figure of generated hair takes, and their documentation.
#define HAIR_STATISTICS_ARGS                                                                       \
    py::arg("bins") = 20, py::arg("min_expected") = 5.0, py::arg("off_scalp_tolerance_cm") = 0.01, \
    py::arg("seed") = py::none()

const char* const options_doc =
    "\n\nbins: length histogram bins, [1, 100000]; min_expected: least expected count of a "
    "chi-square group; off_scalp_tolerance_cm: a root farther than this from its triangle is off "
    "the scalp; seed: the seed the strands were generated with (default: the one `hair` was "
    "generated with).\n\nRaises InvalidInputError naming the wisp (and strand) when `hair` is "
    "not this style's generation, and for bad options.";

std::string with_options(const char* doc)
{
    return std::string(doc) + options_doc;
}

py::dict params_dict(const hair::DistributionParams& p)
{
    py::dict d;
    d["density"] = p.density;
    d["length_sd"] = p.length_sd;
    d["max_offset"] = p.max_offset;
    d["offset_growth"] = p.offset_growth;
    d["shape_variation"] = p.shape_variation;
    d["samples_per_segment"] = p.samples_per_segment;
    d["parameterization"] = hair::to_string(p.parameterization);
    d["root_sampling"] = hair::to_string(p.root_sampling);
    return d;
}

std::optional<hair::Provenance> record_of(const std::optional<std::string>& record)
{
    if (!record)
        return std::nullopt;
    return hair::parse_provenance(*record, "record");
}

// The record `hairgen stats --style S --head H --units U [--scale C] --out OUT --bins B
// [--seed N] --threads T` writes (hairgen/stats_command.cpp, base_provenance).
std::string hairgen_stats_record(const Style& style, const hair::Head& head, const fs::path& out,
                                 int bins, std::optional<std::uint64_t> seed, int threads)
{
    if (threads < 0)
        throw hair::InvalidInputException("threads: must be >= 0 (0 = all hardware threads), got " +
                                          std::to_string(threads));
    hair::validate_statistics_options(hair::StatisticsOptions{bins, 5.0, 0.01, seed});
    const GenerationRecord g = generation_record(style, head, seed, 1.0, threads);
    if (!g.base)
        throw hair::InvalidInputException(g.missing);
    return hair::serialize_provenance(
        stats_output_record(*g.base, hair::StatisticsSettings{bins, 5.0, 0.01}, out));
}

// Why the statistics `stats` of `h` (measured against `style` on `head`) can carry no record of
// `hairgen stats` ("" when they can): `h` must be generate()'s strands of that same style file
// on that same head file, untransformed, measured with the seed they were generated with.
std::string statistics_record_problem(const Style& style, const hair::Head& head, const Hair& h,
                                      const hair::StyleStatistics& stats)
{
    if (!h.record.base)
        return h.record.missing.empty() ? "the strands were not generated by generate()"
                                        : h.record.missing;
    if (h.record.keys)
        return "key strands: hairgen stats measures the generated members";
    if (!h.source.transform.is_identity())
        return "the strands were transformed since they were generated";
    const hair::Provenance& base = *h.record.base;
    if (const std::string problem = style_record_problem(style); !problem.empty())
        return problem;
    if (fs::path(style.source_path).lexically_normal().string() != base.style.path ||
        style.loaded_sha256 != base.style.sha256)
        return "style: " + style.source_path +
               " is not the style file the strands were "
               "generated from (" +
               base.style.path + ")";
    if (fs::path(head.source_path()).lexically_normal().string() != base.head.path ||
        head.content_hash() != base.head.sha256 || head.units() != base.units)
        return "head: " + head.source_path() +
               " is not the head (file and units) the strands "
               "were generated on (" +
               base.head.path + ")";
    if (stats.seed != base.seed())
        return "seed: the statistics were measured with seed " + std::to_string(stats.seed) +
               ", the strands generated with " + std::to_string(base.seed());
    return {};
}

// `stats` handed to Python with what its files' records need: the generation's record base (a
// capsule in `_record_base`) or why there is none (`_record_missing`).
py::object with_record(hair::StyleStatistics stats, const Style& style, const hair::Head& head,
                       const Hair& h)
{
    const std::string missing = statistics_record_problem(style, head, h, stats);
    py::object o = py::cast(std::move(stats));
    if (missing.empty())
        o.attr("_record_base") = py::capsule(new hair::Provenance(*h.record.base), [](void* p) {
            delete static_cast<hair::Provenance*>(p);
        });
    else
        o.attr("_record_missing") = missing;
    return o;
}

// A figure of one wisp of generated hair (hair::wisp_density, ...) and of the whole style
// (hair::style_density, ...).
template <class Result>
using WispFigure = Result (*)(const hair::StyleDocument&, const hair::Head&,
                              const hair::HairStrands&, std::uint32_t,
                              const hair::StatisticsOptions&);
template <class Result>
using StyleFigure = Result (*)(const hair::StyleDocument&, const hair::Head&,
                               const hair::HairStrands&, const hair::StatisticsOptions&);

// Binds `figure` as `name`(style, head, hair, wisp_id, bins, min_expected,
// off_scalp_tolerance_cm, seed), run by of_style, documented by `doc` and the options.
template <class Result>
void def_wisp_figure(py::module_& m, const char* name, WispFigure<Result> figure, const char* doc)
{
    m.def(
        name,
        [figure](const Style& style, const hair::Head& head, const Hair& h, std::uint32_t wisp_id,
                 int bins, double min_expected, double tol, std::optional<std::uint64_t> seed) {
            return of_style(style, head, h, bins, min_expected, tol, seed,
                            [&](const auto& d, const auto& hd, const auto& s, const auto& o) {
                                return figure(d, hd, s, wisp_id, o);
                            });
        },
        py::arg("style"), py::arg("head"), py::arg("hair"), py::arg("wisp_id"),
        HAIR_STATISTICS_ARGS, with_options(doc).c_str());
}

// Binds `figure` as `name`(style, head, hair, bins, min_expected, off_scalp_tolerance_cm, seed),
// run by of_style, documented by `doc` and the options.
template <class Result>
void def_style_figure(py::module_& m, const char* name, StyleFigure<Result> figure, const char* doc)
{
    m.def(
        name,
        [figure](const Style& style, const hair::Head& head, const Hair& h, int bins,
                 double min_expected, double tol, std::optional<std::uint64_t> seed) {
            return of_style(style, head, h, bins, min_expected, tol, seed,
                            [&](const auto& d, const auto& hd, const auto& s, const auto& o) {
                                return figure(d, hd, s, o);
                            });
        },
        py::arg("style"), py::arg("head"), py::arg("hair"), HAIR_STATISTICS_ARGS,
        with_options(doc).c_str());
}

// Every figure of the style and of each wisp with its record (with_record): style_statistics and
// Hair.statistics.
py::object recorded_style_statistics(const Style& style, const hair::Head& head, const Hair& h,
                                     int bins, double min_expected, double tol,
                                     std::optional<std::uint64_t> seed)
{
    return with_record(of_style(style, head, h, bins, min_expected, tol, seed,
                                [](const auto& d, const auto& hd, const auto& s, const auto& o) {
                                    return hair::style_statistics(d, hd, s, o);
                                }),
                       style, head, h);
}

// A property getter of RootDensityMap: one field of every triangle.
template <class T>
auto roots_of(T hair::TriangleRoots::*field)
{
    return field_getter(&hair::RootDensityMap::triangles, field);
}

void bind_results(py::module_& m)
{
    py::class_<SampleStatistics>(
        m, "SampleStatistics",
        "Count, mean, population standard deviation, minimum and maximum of a set of values "
        "(NaN but the count for no values).")
        .def_readonly("count", &SampleStatistics::count)
        .def_readonly("mean", &SampleStatistics::mean)
        .def_readonly("sd", &SampleStatistics::sd,
                      "Population standard deviation (divides by count).")
        .def_readonly("min", &SampleStatistics::min)
        .def_readonly("max", &SampleStatistics::max)
        .def("__repr__", [](const SampleStatistics& s) {
            return "<hairstudio.SampleStatistics count " + std::to_string(s.count) + ", mean " +
                   hair::format_significant(s.mean, 6) + ", sd " +
                   hair::format_significant(s.sd, 6) + ", min " +
                   hair::format_significant(s.min, 6) + ", max " +
                   hair::format_significant(s.max, 6) + ">";
        });

    py::class_<StatisticsColumns>(
        m, "StatisticsColumns",
        "SampleStatistics per control point index (0 = the root) as columns: count, mean, sd, "
        "min, max are (n,) read-only views; [i] is the SampleStatistics of index i.")
        .def("__len__", [](const StatisticsColumns& c) { return c.values->size(); })
        .def("__getitem__",
             [](const StatisticsColumns& c, py::ssize_t i) {
                 const auto n = static_cast<py::ssize_t>(c.values->size());
                 if (i < 0)
                     i += n;
                 if (i < 0 || i >= n)
                     throw py::index_error("control point index out of range (there are " +
                                           std::to_string(n) + ")");
                 return (*c.values)[static_cast<std::size_t>(i)];
             })
        .def_property_readonly("count", column_getter(&SampleStatistics::count), "(n,) uint64")
        .def_property_readonly("mean", column_getter(&SampleStatistics::mean),
                               "(n,) float64, the profile's unit")
        .def_property_readonly("sd", column_getter(&SampleStatistics::sd),
                               "(n,) float64, the profile's unit (population)")
        .def_property_readonly("min", column_getter(&SampleStatistics::min),
                               "(n,) float64, the profile's unit")
        .def_property_readonly("max", column_getter(&SampleStatistics::max),
                               "(n,) float64, the profile's unit");

    py::class_<hair::Histogram>(
        m, "Histogram",
        "Equal-width bins over [lower, upper] (the last bin closed), with the counts a model "
        "expects where there is one. Arrays are read-only views.")
        .def_readonly("lower", &hair::Histogram::lower)
        .def_readonly("upper", &hair::Histogram::upper)
        .def_property_readonly("bins", &hair::Histogram::bins)
        .def_readonly("below", &hair::Histogram::below, "Values under the range.")
        .def_readonly("above", &hair::Histogram::above, "Values over the range.")
        .def_property_readonly("counts", vector_getter(&hair::Histogram::counts),
                               "(bins,) uint64: the count of each bin.")
        .def_property_readonly(
            "expected", vector_getter(&hair::Histogram::expected),
            "(bins,) float64: the count each bin expects under the model; empty without one.")
        .def_property_readonly(
            "edges",
            [](const hair::Histogram& h) {
                std::vector<double> edges(static_cast<std::size_t>(h.bins()) + 1);
                for (int i = 0; i < h.bins(); ++i)
                    edges[static_cast<std::size_t>(i)] = h.bin_lower(i);
                edges.back() = h.upper;
                return readonly_copy(edges);
            },
            "(bins + 1,) float64: the bin edges, lower to upper (a copy).")
        .def("bin_lower", &hair::Histogram::bin_lower, py::arg("i"))
        .def("bin_upper", &hair::Histogram::bin_upper, py::arg("i"))
        .def("bin_of", &hair::Histogram::bin_of, py::arg("value"),
             "The bin of `value`: -1 below the range, bins above it (values within 8 float32 "
             "ulps of the range count in the end bins).")
        .def("__repr__", [](const hair::Histogram& h) {
            return "<hairstudio.Histogram " + std::to_string(h.bins()) + " bins over [" +
                   hair::format_significant(h.lower, 6) + ", " +
                   hair::format_significant(h.upper, 6) + "]" +
                   (h.expected.empty() ? "" : ", with expected counts") + ">";
        });

    py::class_<hair::TruncatedNormal>(
        m, "TruncatedNormal", "N(mean, sd^2) truncated to [lower, upper] (sd 0: a point mass).")
        .def(py::init([](double mean, double sd, double lower, double upper) {
                 return hair::TruncatedNormal{mean, sd, lower, upper};
             }),
             py::arg("mean"), py::arg("sd"), py::arg("lower"), py::arg("upper"))
        .def_readonly("mean", &hair::TruncatedNormal::mean)
        .def_readonly("sd", &hair::TruncatedNormal::sd)
        .def_readonly("lower", &hair::TruncatedNormal::lower)
        .def_readonly("upper", &hair::TruncatedNormal::upper)
        .def("probability", &hair::TruncatedNormal::probability, py::arg("a"), py::arg("b"),
             "P([a, b]), [a, b] clipped to [lower, upper].")
        .def("__repr__", [](const hair::TruncatedNormal& t) {
            return "<hairstudio.TruncatedNormal mean " + hair::format_significant(t.mean, 6) +
                   ", sd " + hair::format_significant(t.sd, 6) + " on [" +
                   hair::format_significant(t.lower, 6) + ", " +
                   hair::format_significant(t.upper, 6) + "]>";
        });

    py::class_<hair::GoodnessOfFit>(
        m, "GoodnessOfFit",
        "Pearson's chi-square test of a histogram against its expected counts (no test: 0 "
        "degrees of freedom and a NaN p-value).")
        .def_readonly("chi_square", &hair::GoodnessOfFit::chi_square)
        .def_readonly("degrees_of_freedom", &hair::GoodnessOfFit::degrees_of_freedom)
        .def_readonly("groups", &hair::GoodnessOfFit::groups, "Bins after merging.")
        .def_readonly("p_value", &hair::GoodnessOfFit::p_value)
        .def("__repr__", [](const hair::GoodnessOfFit& g) {
            return "<hairstudio.GoodnessOfFit chi_square " +
                   hair::format_significant(g.chi_square, 6) + ", df " +
                   std::to_string(g.degrees_of_freedom) + ", p " +
                   hair::format_significant(g.p_value, 6) + ">";
        });

    py::class_<hair::LinearFit>(
        m, "LinearFit",
        "Weighted least-squares line through the mean offsets per control point index i >= 1: "
        "mean_i ~ intercept + slope (i - 1).")
        .def_readonly("slope", &hair::LinearFit::slope,
                      "Per control point: cm in WispStatistics / StyleStatistics, head units "
                      "from fit_offset_growth of a single-figure profile.")
        .def_readonly("intercept", &hair::LinearFit::intercept, "At index 1, in the same unit.")
        .def_readonly("points", &hair::LinearFit::points, "Indices used (the slope needs 2).")
        .def("__repr__", [](const hair::LinearFit& f) {
            return "<hairstudio.LinearFit slope " + hair::format_significant(f.slope, 6) +
                   ", intercept " + hair::format_significant(f.intercept, 6) + ", " +
                   std::to_string(f.points) + " points>";
        });

    py::class_<hair::ShapeFigures>(
        m, "ShapeFigures",
        "What the shape operators (curl, wave, twist, clump, frizz) do to a wisp's members, "
        "measured from their points relative to the key strand in its frame; lengths in cm "
        "(docs/statistics.md). Each figure reads as its operator's parameter when that operator "
        "alone shapes the wisp.")
        .def_readonly("members", &hair::ShapeFigures::members, "Members measured.")
        .def_readonly("points", &hair::ShapeFigures::points, "Points measured.")
        .def_readonly("residual_rms", &hair::ShapeFigures::residual_rms,
                      "RMS of the offsets' residual from their line along the key strand, cm.")
        .def_readonly("curl_radius", &hair::ShapeFigures::curl_radius, "= residual_rms, cm.")
        .def_readonly("curl_pitch", &hair::ShapeFigures::curl_pitch,
                      "Key strand arc length per turn of the residual, cm.")
        .def_readonly("wave_amplitude", &hair::ShapeFigures::wave_amplitude,
                      "sqrt(2) residual_rms, cm.")
        .def_readonly("frizz_amplitude", &hair::ShapeFigures::frizz_amplitude,
                      "The residual's RMS at the tips (growing linearly from the root), cm.")
        .def_readonly("twist", &hair::ShapeFigures::twist,
                      "Turns per cm of the offsets about the key strand (signed).")
        .def_readonly("clump_ratio", &hair::ShapeFigures::clump_ratio,
                      "Distance across the key strand at the tips over that halfway.")
        .def("__repr__", [](const hair::ShapeFigures& f) {
            return "<hairstudio.ShapeFigures " + std::to_string(f.members) +
                   " members, curl radius " + hair::format_significant(f.curl_radius, 6) +
                   " cm, pitch " + hair::format_significant(f.curl_pitch, 6) + " cm, clump ratio " +
                   hair::format_significant(f.clump_ratio, 6) + ">";
        });

    py::class_<hair::OffsetProfile>(
        m, "OffsetProfile",
        "Per control point index i (0 = the root), over the member points at that control "
        "point (a member's last point never counts): key_distance, |p_j - k_j|; offset, the "
        "offset with the root shift taken out. Both StatisticsColumns: cm in WispStatistics / "
        "StyleStatistics, head units from wisp_offset_profile / style_offset_profile.")
        .def_property_readonly("key_distance",
                               [](const py::object& self) {
                                   return StatisticsColumns{
                                       self, &self.cast<const hair::OffsetProfile&>().key_distance};
                               })
        .def_property_readonly(
            "offset",
            [](const py::object& self) {
                return StatisticsColumns{self, &self.cast<const hair::OffsetProfile&>().offset};
            })
        .def(
            "__len__", [](const hair::OffsetProfile& p) { return p.offset.size(); },
            "The number of control point indices.");

    py::class_<hair::RootDensityMap>(
        m, "RootDensityMap",
        "Strands rooted per head triangle over a domain (the scalp, or a wisp's triangles). Per "
        "triangle (sorted by index; every triangle of the domain and any other that got roots): "
        "triangles, triangle_roots, triangle_area_cm2, triangle_density (strands / cm^2). Per "
        "strand: root_triangle (no_root_triangle for a strand without points) and root_distance "
        "(cm in WispStatistics / StyleStatistics, head units from the "
        "single-figure functions). All read-only views.")
        .def_property_readonly("triangles", roots_of(&hair::TriangleRoots::triangle),
                               "(k,) uint32: triangle indices in the head's mesh.")
        .def_property_readonly("triangle_roots", roots_of(&hair::TriangleRoots::roots),
                               "(k,) uint32: strands rooted on each triangle.")
        .def_property_readonly("triangle_area_cm2", roots_of(&hair::TriangleRoots::area_cm2),
                               "(k,) float64, cm^2.")
        .def_property_readonly(
            "triangle_density", roots_of(&hair::TriangleRoots::density),
            "(k,) float64: roots / area, strands per cm^2 (0 for a zero-area triangle).")
        .def_readonly("domain_area_cm2", &hair::RootDensityMap::domain_area_cm2)
        .def_readonly("roots", &hair::RootDensityMap::roots, "Strands with a root.")
        .def_property_readonly(
            "root_triangle", vector_getter(&hair::RootDensityMap::root_triangle),
            "(S,) uint32: per strand of the span, the triangle its root is attributed to.")
        .def_property_readonly(
            "root_distance", vector_getter(&hair::RootDensityMap::root_distance),
            "(S,) float64: per strand, its first point's distance from that triangle (cm in a "
            "bundle, head units from a single-figure function).")
        .def_property_readonly(
            "off_scalp_strands", vector_getter(&hair::RootDensityMap::off_scalp_strands),
            "Indices of the strands whose root is farther than the tolerance from its triangle.")
        .def_readonly("max_root_distance", &hair::RootDensityMap::max_root_distance,
                      "In the unit of root_distance.")
        .def("__repr__", [](const hair::RootDensityMap& r) {
            return "<hairstudio.RootDensityMap " + std::to_string(r.triangles.size()) +
                   " triangles, " + std::to_string(r.roots) + " roots, " +
                   std::to_string(r.off_scalp_strands.size()) + " off the scalp>";
        });
    m.attr("no_root_triangle") = hair::no_root_triangle;

    py::class_<hair::DensityFigures>(m, "DensityFigures",
                                     "Strand count, area and densities of a wisp or a style.")
        .def_readonly("strand_count", &hair::DensityFigures::strand_count)
        .def_readonly("area", &hair::DensityFigures::area,
                      "Head units squared (area_cm2 is the same area in cm^2; files hold only "
                      "area_cm2).")
        .def_readonly("area_cm2", &hair::DensityFigures::area_cm2)
        .def_readonly("requested_density", &hair::DensityFigures::requested_density,
                      "Strands / cm^2: the wisp's density; a style's area-weighted mean.")
        .def_readonly("achieved_density", &hair::DensityFigures::achieved_density,
                      "strand_count / area_cm2.")
        .def_readonly("expected_strand_count", &hair::DensityFigures::expected_strand_count,
                      "requested_density * area_cm2.")
        .def("__repr__", [](const hair::DensityFigures& d) {
            return "<hairstudio.DensityFigures " + std::to_string(d.strand_count) + " strands on " +
                   hair::format_significant(d.area_cm2, 6) + " cm^2: requested " +
                   hair::format_significant(d.requested_density, 6) + ", achieved " +
                   hair::format_significant(d.achieved_density, 6) + " / cm^2>";
        });

    py::class_<hair::WispStatistics>(
        m, "WispStatistics",
        "Every figure of one wisp, every length in cm whatever the head's unit (the "
        "single-figure functions give head units).")
        .def_readonly("wisp_id", &hair::WispStatistics::wisp_id)
        .def_readonly("name", &hair::WispStatistics::name)
        .def_property_readonly(
            "params", [](const hair::WispStatistics& w) { return params_dict(w.params); },
            "What was requested: the wisp's parameters as a dict.")
        .def_readonly("first_strand", &hair::WispStatistics::first_strand)
        .def_readonly("density", &hair::WispStatistics::density)
        .def_readonly("key_length", &hair::WispStatistics::key_length, "cm.")
        .def_readonly("length", &hair::WispStatistics::length, "Member lengths, cm.")
        .def_readonly("length_histogram", &hair::WispStatistics::length_histogram,
                      "cm over [0.90 K, 1.00 K], with expected counts.")
        .def_readonly("length_fit", &hair::WispStatistics::length_fit)
        .def_readonly("offsets", &hair::WispStatistics::offsets)
        .def_readonly("offset_growth_fit", &hair::WispStatistics::offset_growth_fit,
                      "Compare its slope with params['offset_growth'].")
        .def_readonly("root_density", &hair::WispStatistics::root_density,
                      "Over the wisp's triangles.")
        .def_readonly("shape", &hair::WispStatistics::shape,
                      "The shape operators' figures (ShapeFigures), cm.")
        .def("to_csv", &hair::wisp_statistics_csv,
             "The wisp's rows of the style's CSV table, with its header (the statistics dock's "
             "wisp export).")
        .def(
            "write",
            [](const hair::WispStatistics& w, const fs::path& path) {
                py::gil_scoped_release release;
                hair::write_wisp_statistics_csv(w, path.string());
            },
            py::arg("path"),
            "Writes to_csv() to a .csv file.\n\nRaises InvalidInputError for another extension, "
            "IOError when writing fails.")
        .def("__repr__", [](const hair::WispStatistics& w) {
            return "<hairstudio.WispStatistics wisp " + std::to_string(w.wisp_id) + ": " +
                   std::to_string(w.density.strand_count) + " strands>";
        });

    // dynamic_attr: style_statistics() keeps what the files' records need on the object.
    py::class_<hair::StyleStatistics>(
        m, "StyleStatistics",
        "Every figure of a whole style and of each wisp (what `hairgen stats` writes), every "
        "length in cm whatever the head's unit (units / cm_per_unit: the head's).",
        py::dynamic_attr())
        .def_readonly("style_name", &hair::StyleStatistics::style_name)
        .def_readonly("seed", &hair::StyleStatistics::seed,
                      "The seed the strands were generated with.")
        .def_property_readonly(
            "units", [](const hair::StyleStatistics& s) { return s.units.name; },
            "The head's unit, which the strands were measured in (the figures are in cm).")
        .def_property_readonly("cm_per_unit",
                               [](const hair::StyleStatistics& s) { return s.units.cm_per_unit; })
        .def_property_readonly(
            "options",
            [](const hair::StyleStatistics& s) {
                py::dict d;
                d["bins"] = s.options.bins;
                d["min_expected"] = s.options.min_expected;
                d["off_scalp_tolerance_cm"] = s.options.off_scalp_tolerance_cm;
                return d;
            },
            "bins, min_expected, off_scalp_tolerance_cm.")
        .def_readonly("point_count", &hair::StyleStatistics::point_count)
        .def_readonly("density", &hair::StyleStatistics::density)
        .def_readonly("key_length", &hair::StyleStatistics::key_length, "Over the wisps, cm.")
        .def_readonly("length", &hair::StyleStatistics::length, "All strands, cm.")
        .def_readonly("relative_length", &hair::StyleStatistics::relative_length,
                      "All strands, L / K.")
        .def_readonly("relative_length_histogram",
                      &hair::StyleStatistics::relative_length_histogram,
                      "L / K over [0.90, 1.00], with the pooled expected counts.")
        .def_readonly("relative_length_fit", &hair::StyleStatistics::relative_length_fit)
        .def_readonly("offsets", &hair::StyleStatistics::offsets, "Pooled per control point index.")
        .def_readonly("offset_growth_fit", &hair::StyleStatistics::offset_growth_fit)
        .def_readonly("root_density", &hair::StyleStatistics::root_density, "Over the scalp.")
        .def_readonly("shape", &hair::StyleStatistics::shape,
                      "The shape operators' figures pooled over the wisps (ShapeFigures), cm.")
        .def_property_readonly(
            "wisps",
            [](const py::object& self) {
                py::list l;
                for (const hair::WispStatistics& w :
                     self.cast<const hair::StyleStatistics&>().wisps)
                    l.append(py::cast(&w, internal, self));
                return l;
            },
            "WispStatistics of each wisp, in document order.")
        .def(
            "wisp",
            [](const py::object& self, std::uint32_t id) -> py::object {
                for (const hair::WispStatistics& w :
                     self.cast<const hair::StyleStatistics&>().wisps)
                    if (w.wisp_id == id)
                        return py::cast(&w, internal, self);
                throw py::key_error("no wisp with id " + std::to_string(id) +
                                    " in these statistics");
            },
            py::arg("wisp_id"),
            "The WispStatistics of the wisp with this id; KeyError when absent.")
        .def(
            "to_json",
            [](const hair::StyleStatistics& s, const std::optional<std::string>& record) {
                const std::optional<hair::Provenance> p = record_of(record);
                return hair::statistics_json(s, p ? &*p : nullptr);
            },
            py::arg("record") = py::none(),
            "The JSON text `hairgen stats --out X.json` writes; `record` (a provenance record's "
            "JSON text, e.g. hairgen_stats_record) goes in its \"provenance\" object.")
        .def("to_csv", &hair::statistics_csv,
             "The CSV text `hairgen stats --out X.csv` writes (scope,wisp_id,figure,index,value).")
        .def(
            "write",
            [](const py::object& self, const fs::path& path,
               const std::optional<std::string>& record, const std::optional<bool>& provenance) {
                const hair::StyleStatistics& s = self.cast<const hair::StyleStatistics&>();
                std::optional<hair::Provenance> p = record_of(record);
                std::string ext = path.extension().string();
                for (char& ch : ext)
                    ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
                // Another extension: write_statistics says so.
                if (!record && (ext == ".json" || ext == ".csv"))
                {
                    std::string missing = "these statistics were not computed by "
                                          "style_statistics() or Hair.statistics()";
                    if (py::hasattr(self, "_record_missing"))
                        missing = self.attr("_record_missing").cast<std::string>();
                    else if (py::hasattr(self, "_record_base"))
                        missing.clear();
                    if (want_record(provenance, missing, "StyleStatistics.write"))
                        p = stats_output_record(
                            *self.attr("_record_base")
                                 .cast<py::capsule>()
                                 .get_pointer<hair::Provenance>(),
                            hair::StatisticsSettings{s.options.bins, s.options.min_expected,
                                                     s.options.off_scalp_tolerance_cm},
                            path);
                }
                py::gil_scoped_release release;
                hair::write_statistics(s, path.string(), p ? &*p : nullptr);
            },
            py::arg("path"), py::arg("record") = py::none(), py::arg("provenance") = py::none(),
            "Writes .json or .csv by extension, as `hairgen stats` does, with a provenance "
            "record in the JSON's \"provenance\" object, or beside a CSV in its sidecar "
            "<file>.provenance.json. The record is `record` (JSON text) when given; else, with "
            "provenance None (default), the record `hairgen stats` writes with this file whenever "
            "one can be made (statistics of generate()'s strands of a style loaded from a file "
            "and unedited, on a head loaded from a file with its own scalp, measured with the "
            "seed they were generated with: `hairgen reproduce` then writes the same bytes), "
            "else none; provenance True: that record or InvalidInputError saying why there can "
            "be none; False: no record.\n\nRaises InvalidInputError for another extension, "
            "DocumentError for a malformed record, IOError when writing fails.")
        .def("__repr__", [](const hair::StyleStatistics& s) {
            return "<hairstudio.StyleStatistics \"" + s.style_name +
                   "\": " + std::to_string(s.wisps.size()) + " wisps, " +
                   std::to_string(s.density.strand_count) + " strands, seed " +
                   std::to_string(s.seed) + ">";
        });
}

} // namespace

void bind_statistics(py::module_& m, py::class_<Hair>& hair_class)
{
    bind_results(m);
    m.attr("max_histogram_bins") = hair::max_histogram_bins;

    // Building blocks.
    m.def(
        "make_histogram",
        [](double lower, double upper, int bins, const std::optional<std::vector<double>>& values) {
            hair::Histogram h = hair::make_histogram(lower, upper, bins);
            if (values)
                for (const double v : *values)
                    h.add(v);
            return h;
        },
        py::arg("lower"), py::arg("upper"), py::arg("bins"), py::arg("values") = py::none(),
        "A histogram of `bins` equal bins over [lower, upper], with `values` counted.\n\nRaises "
        "InvalidInputError for bins outside [1, max_histogram_bins] or a range that is not "
        "finite with lower < upper.");
    m.def(
        "requested_length_distribution",
        [](const py::object& params, double key_length) {
            hair::DistributionParams p;
            p.length_sd = py::hasattr(params, "length_sd") ? params.attr("length_sd").cast<double>()
                                                           : params.cast<double>();
            return hair::requested_length_distribution(p, key_length);
        },
        py::arg("params"), py::arg("key_length"),
        "The member length distribution the generator draws for a key strand of length K (head "
        "units): N(0.95 K, (length_sd K)^2) on [0.90 K, 1.00 K]. `params` is a wisp's params (its "
        "length_sd is used) or length_sd itself.");
    m.def(
        "add_expected_counts",
        [](const hair::Histogram& h, const hair::TruncatedNormal& model, double n, double scale) {
            hair::Histogram out = h;
            hair::add_expected_counts(out, model, n, scale);
            return out;
        },
        py::arg("histogram"), py::arg("model"), py::arg("n"), py::arg("scale") = 1.0,
        "A copy of `histogram` with the counts of n draws from `model` added to its expected "
        "counts (the histogram counts length / scale). The argument is unchanged.\n\nRaises "
        "InvalidInputError for n < 0, scale <= 0 or expected counts of another size.");
    m.def("chi_square_fit", &hair::chi_square_fit, py::arg("histogram"),
          py::arg("min_expected") = 5.0,
          "Pearson's chi-square test of the counts against the expected counts, neighbouring "
          "bins merged until each group expects min_expected.\n\nRaises InvalidInputError "
          "without one expected count per bin.");
    m.def("fit_offset_growth", &hair::fit_offset_growth, py::arg("profile"),
          "The weighted line through an OffsetProfile's offset means (LinearFit).");

    // Figures of any hair.
    m.def(
        "length_statistics",
        [](const Hair& h, const py::object& strands) {
            return hair::length_statistics(h.strands, span_of(h, strands));
        },
        py::arg("hair"), py::arg("strands") = py::none(),
        "SampleStatistics of the strand lengths (head units) of any hair, generated or read; "
        "`strands`: None (all), a WispRange or a slice of strands.");
    m.def(
        "length_histogram",
        [](const Hair& h, double lower, double upper, int bins, const py::object& strands) {
            return hair::length_histogram(h.strands, span_of(h, strands), lower, upper, bins);
        },
        py::arg("hair"), py::arg("lower"), py::arg("upper"), py::arg("bins") = 20,
        py::arg("strands") = py::none(),
        "Histogram of the strand lengths (head units) over [lower, upper], no expected counts.");
    m.def(
        "relative_length_statistics",
        [](const Hair& h) { return hair::relative_length_statistics(h.strands); }, py::arg("hair"),
        "SampleStatistics of L / K, K the key length of each strand's wisp.\n\nRaises "
        "InvalidInputError for a wisp with strands and no key length (read hair has none).");
    m.def(
        "relative_length_histogram",
        [](const Hair& h, double lower, double upper, int bins) {
            return hair::relative_length_histogram(h.strands, lower, upper, bins);
        },
        py::arg("hair"), py::arg("lower") = 0.9, py::arg("upper") = 1.0, py::arg("bins") = 20,
        "Histogram of L / K over [lower, upper].");
    m.def(
        "root_density_map",
        [](const Hair& h, const hair::Head& head, const py::object& strands,
           double off_scalp_tolerance_cm) {
            hair::StatisticsOptions options;
            options.off_scalp_tolerance_cm = off_scalp_tolerance_cm;
            const hair::StrandSpan span = span_of(h, strands);
            py::gil_scoped_release release;
            return hair::root_density_map(h.strands, head, span, options);
        },
        py::arg("hair"), py::arg("head"), py::arg("strands") = py::none(),
        py::arg("off_scalp_tolerance_cm") = 0.01,
        "Roots attributed to their nearest scalp triangle of `head` (for any hair, e.g. read "
        "hair aligned with the head); a root farther than the tolerance (cm) is listed in "
        "off_scalp_strands.");

    // Figures of generated hair against its style.
    def_wisp_figure(m, "wisp_density", &hair::wisp_density,
                    "DensityFigures of one wisp of generated hair.");
    def_style_figure(m, "style_density", &hair::style_density,
                     "DensityFigures of the whole style.");
    m.def(
        "key_length_statistics",
        [](const Style& style, const hair::Head& head) {
            const hair::StyleDocument doc = style.doc;
            py::gil_scoped_release release;
            std::optional<hair::Head> storage;
            return hair::key_length_statistics(doc, head_on_style_scalp(doc, head, storage));
        },
        py::arg("style"), py::arg("head"),
        "SampleStatistics of the key strand lengths over the style's wisps (head units).");
    def_wisp_figure(m, "wisp_length_histogram", &hair::wisp_length_histogram,
                    "A wisp's member lengths in `bins` bins over [0.90 K, 1.00 K] (head units), "
                    "with the counts expected from its requested truncated Gaussian.");
    def_style_figure(m, "style_length_histogram", &hair::style_length_histogram,
                     "Relative lengths L / K of all strands over [0.90, 1.00], with the pooled "
                     "expected counts of every wisp.");
    def_wisp_figure(m, "wisp_offset_profile", &hair::wisp_offset_profile,
                    "OffsetProfile of a wisp's members per control point index.");
    def_style_figure(m, "style_offset_profile", &hair::style_offset_profile,
                     "OffsetProfile pooled over every wisp per control point index.");
    def_wisp_figure(m, "wisp_root_density_map", &hair::wisp_root_density_map,
                    "A wisp's roots per triangle over its own triangles, each on the triangle "
                    "it was sampled on.");
    def_style_figure(m, "style_root_density_map", &hair::style_root_density_map,
                     "Every wisp's roots per triangle over the scalp (overlapping wisps add up).");
    def_wisp_figure(m, "wisp_statistics", &hair::wisp_statistics,
                    "Every figure of one wisp (WispStatistics).");
    m.def("style_statistics", &recorded_style_statistics, py::arg("style"), py::arg("head"),
          py::arg("hair"), HAIR_STATISTICS_ARGS,
          with_options("Every figure of the style and of each wisp (StyleStatistics): what "
                       "`hairgen stats` computes, the same values as the single-figure "
                       "functions.")
              .c_str());

    m.def("hairgen_stats_record", &hairgen_stats_record, py::arg("style"), py::arg("head"),
          py::arg("out"), py::arg("bins") = 20, py::arg("seed") = py::none(),
          py::arg("threads") = 0,
          "The provenance record (JSON text) that `hairgen stats --style <style file> --head "
          "<head file> --units <units> --out <out> --bins <bins> [--seed <seed>] --threads "
          "<threads>` writes: program hairgen of this build, the style and head files as they "
          "were loaded (paths lexically normalised, SHA-256), the seeds, the statistics "
          "settings. Pass it to StyleStatistics.write/to_json to get that command's bytes; "
          "`hairgen reproduce` accepts the file.\n\nRaises InvalidInputError when the style was "
          "not loaded from a file or was edited since, or the head was not loaded from a file "
          "(the record could not name them), or the head's scalp was given rather than its file's "
          "own (hairgen --scalp is not supported).");
    m.def(
        "read_provenance",
        [](const fs::path& path) {
            return hair::serialize_provenance(hair::read_provenance(path.string()));
        },
        py::arg("path"),
        "The provenance record of an output file wherever it is kept (a record file, a JSON "
        "output's \"provenance\" object, an OBJ comment, USDA metadata, a HAIR or CSV file's "
        "sidecar), as JSON text.\n\nRaises IOError when there is none, DocumentError when it is "
        "malformed.");

    hair_class.def(
        "statistics",
        [](const Hair& h, const Style& style, const hair::Head& head, int bins, double min_expected,
           double tol, std::optional<std::uint64_t> seed) {
            return recorded_style_statistics(style, head, h, bins, min_expected, tol, seed);
        },
        py::arg("style"), py::arg("head"), HAIR_STATISTICS_ARGS,
        "hs.style_statistics(style, head, self, ...).");
}

} // namespace hairpy
