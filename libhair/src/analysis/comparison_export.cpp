#include "hair/analysis/comparison_export.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "hair/base/atomic_file.h"
#include "hair/base/errors.h"
#include "hair/base/text.h"
#include "analysis/figure_csv.h"
#include "analysis/figure_json.h"
#include "base/json_reader.h"
#include "hair/experiments/provenance.h"
#include "hair/experiments/provenance_embedding.h"

namespace hair {

namespace {

using detail::figure_json;
using detail::Json;
using detail::sample_statistics_json;

// Lengths are in cm ("_cm" after each length's name), as compare_hair reports them.

Json to_json(const DistanceSummary& s)
{
    return {{"count", s.count},
            {"mean_cm", figure_json(s.mean)},
            {"median_cm", figure_json(s.median)},
            {"p90_cm", figure_json(s.p90)},
            {"p95_cm", figure_json(s.p95)},
            {"max_cm", figure_json(s.max)}};
}

Json to_json(const NearestStrands& n)
{
    Json distance = Json::array();
    for (double d : n.distance)
        distance.push_back(figure_json(d));
    return {{"summary", to_json(n.summary)},
            {"nearest", n.nearest},
            {"distance_cm", std::move(distance)}};
}

// `unit` after the Wasserstein distance's name: "_cm" for lengths, "" for relative lengths.
Json to_json(const DistributionDistance& d, const char* unit)
{
    return {{"count_a", d.count_a},
            {"count_b", d.count_b},
            {"ks_statistic", figure_json(d.ks_statistic)},
            {"ks_p_value", figure_json(d.ks_p_value)},
            {std::string("wasserstein") + unit, figure_json(d.wasserstein)}};
}

Json to_json(const ComparedSource& s)
{
    Json j = {{"kind", s.kind}, {"path", s.path}, {"sha256", s.sha256}, {"format", s.format}};
    if (s.seed)
        j["seed"] = *s.seed;
    if (s.preview)
        j["preview"] = *s.preview;
    if (s.file_units)
        j["file_units"] = detail::length_unit_json(*s.file_units);
    const SimilarityTransform& t = s.transform;
    j["transform"] = {{"scale", t.scale},
                      {"rotation", {t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z}},
                      {"translation", {t.translation.x, t.translation.y, t.translation.z}}};
    return j;
}

Json to_json(const RootCoverage& c)
{
    Json triangles = Json::array();
    for (const TriangleCoverage& t : c.triangles)
        triangles.push_back({{"triangle", t.triangle},
                             {"area_cm2", t.area_cm2},
                             {"roots_a", t.roots_a},
                             {"roots_b", t.roots_b},
                             {"density_a", t.density_a},
                             {"density_b", t.density_b},
                             {"density_difference", t.density_difference}});
    return {{"scalp_area_cm2", c.scalp_area_cm2},
            {"covered_a_cm2", c.covered_a_cm2},
            {"covered_b_cm2", c.covered_b_cm2},
            {"covered_both_cm2", c.covered_both_cm2},
            {"covered_either_cm2", c.covered_either_cm2},
            {"fraction_a", c.fraction_a},
            {"fraction_b", c.fraction_b},
            {"fraction_both", c.fraction_both},
            {"jaccard", figure_json(c.jaccard)},
            {"roots_a", c.roots_a},
            {"roots_b", c.roots_b},
            {"off_scalp_a", c.off_scalp_a},
            {"off_scalp_b", c.off_scalp_b},
            {"max_root_distance_a_cm", c.max_root_distance_a},
            {"max_root_distance_b_cm", c.max_root_distance_b},
            {"triangles", std::move(triangles)}};
}

Json to_json(const PointMatchOptions& o)
{
    Json thresholds = Json::array();
    for (const PointMatchThreshold& t : o.thresholds)
        thresholds.push_back({{"distance_cm", t.distance_cm}, {"angle_deg", t.angle_deg}});
    return {{"spacing_cm", o.spacing_cm}, {"thresholds", std::move(thresholds)}};
}

Json to_json(const PointMatch& m)
{
    Json scores = Json::array();
    for (const PointMatchScore& s : m.scores)
        scores.push_back({{"distance_cm", s.threshold.distance_cm},
                          {"angle_deg", s.threshold.angle_deg},
                          {"matched_a", s.matched_a},
                          {"matched_b", s.matched_b},
                          {"precision", figure_json(s.precision)},
                          {"recall", figure_json(s.recall)},
                          {"f1", figure_json(s.f1)}});
    return {{"spacing_cm", m.spacing_cm},
            {"points_a", m.points_a},
            {"points_b", m.points_b},
            {"scores", std::move(scores)}};
}

// One CSV table: scope,figure,index,value.
using CsvTable = detail::FigureCsv;
constexpr const char* csv_header = "scope,figure,index,value";

void csv_summary(CsvTable& t, const DistanceSummary& s)
{
    t.row_int("distance_count", s.count);
    t.row("distance_mean_cm", s.mean);
    t.row("distance_median_cm", s.median);
    t.row("distance_p90_cm", s.p90);
    t.row("distance_p95_cm", s.p95);
    t.row("distance_max_cm", s.max);
}

void csv_nearest(CsvTable& t, const NearestStrands& n)
{
    csv_summary(t, n.summary);
    for (std::size_t s = 0; s < n.nearest.size(); ++s)
        t.row_int("nearest", s, n.nearest[s]);
    for (std::size_t s = 0; s < n.distance.size(); ++s)
        t.row("distance_cm", s, n.distance[s]);
}

void csv_distribution(CsvTable& t, const DistributionDistance& d, const char* unit)
{
    t.row_int("count_a", d.count_a);
    t.row_int("count_b", d.count_b);
    t.row("ks_statistic", d.ks_statistic);
    t.row("ks_p_value", d.ks_p_value);
    t.row(std::string("wasserstein") + unit, d.wasserstein);
}

} // namespace

std::string comparison_json(const HairComparison& c, const ComparisonSources& sources,
                            const Provenance* provenance)
{
    const StrandDistances& d = c.distances;
    Json doc;
    doc["format"] = "hair-studio-compare";
    // Version 2: every length in cm (version 1 wrote them in head units).
    doc["version"] = 2;
    if (provenance)
        doc["provenance"] = Json::parse(provenance_json_line(*provenance));
    doc["inputs"] = {{"a", to_json(sources.a)},
                     {"b", to_json(sources.b)},
                     {"head", {{"path", sources.head_path}, {"sha256", sources.head_sha256}}}};
    doc["units"] = detail::figure_units_json(c.units);
    doc["options"] = {{"samples", c.options.samples},
                      {"off_scalp_tolerance_cm", c.options.off_scalp_tolerance_cm}};
    // Absent when the point match was left out, as in the files written before it existed (so
    // that their records reproduce them byte for byte).
    if (c.options.point_match)
        doc["options"]["point_match"] = to_json(*c.options.point_match);
    doc["a"] = {{"strands", c.strands_a},
                {"points", c.points_a},
                {"length", sample_statistics_json(c.lengths.a, "_cm")}};
    doc["b"] = {{"strands", c.strands_b},
                {"points", c.points_b},
                {"length", sample_statistics_json(c.lengths.b, "_cm")}};
    doc["strand_distance"] = {{"samples", d.samples},
                              {"symmetric", to_json(d.symmetric)},
                              {"hausdorff_cm", figure_json(d.hausdorff)},
                              {"a_to_b", to_json(d.a_to_b)},
                              {"b_to_a", to_json(d.b_to_a)}};
    if (c.point_match)
        doc["point_match"] = to_json(*c.point_match);
    doc["length"] = {{"absolute", to_json(c.lengths.absolute, "_cm")},
                     {"relative", to_json(c.lengths.relative, "")}};
    doc["root_coverage"] = to_json(c.coverage);
    return detail::pretty_json(doc) + "\n";
}

std::string comparison_csv(const HairComparison& c)
{
    CsvTable t(csv_header);
    t.scope("a");
    t.row_int("strand_count", c.strands_a);
    t.row_int("point_count", c.points_a);
    t.statistics("length", c.lengths.a, "_cm");
    t.scope("b");
    t.row_int("strand_count", c.strands_b);
    t.row_int("point_count", c.points_b);
    t.statistics("length", c.lengths.b, "_cm");
    t.scope("symmetric");
    t.row_int("samples", static_cast<std::uint64_t>(c.distances.samples));
    csv_summary(t, c.distances.symmetric);
    t.row("hausdorff_cm", c.distances.hausdorff);
    t.scope("a_to_b");
    csv_nearest(t, c.distances.a_to_b);
    t.scope("b_to_a");
    csv_nearest(t, c.distances.b_to_a);
    if (c.point_match)
    {
        const PointMatch& m = *c.point_match;
        t.scope("point_match");
        t.row("spacing_cm", m.spacing_cm);
        t.row_int("points_a", m.points_a);
        t.row_int("points_b", m.points_b);
        for (std::size_t k = 0; k < m.scores.size(); ++k)
        {
            const PointMatchScore& score = m.scores[k];
            t.row("distance_cm", k, score.threshold.distance_cm);
            t.row("angle_deg", k, score.threshold.angle_deg);
            t.row_int("matched_a", k, score.matched_a);
            t.row_int("matched_b", k, score.matched_b);
            t.row("precision", k, score.precision);
            t.row("recall", k, score.recall);
            t.row("f1", k, score.f1);
        }
    }
    t.scope("length");
    csv_distribution(t, c.lengths.absolute, "_cm");
    t.scope("relative_length");
    csv_distribution(t, c.lengths.relative, "");
    const RootCoverage& r = c.coverage;
    t.scope("coverage");
    t.row("scalp_area_cm2", r.scalp_area_cm2);
    t.row("covered_a_cm2", r.covered_a_cm2);
    t.row("covered_b_cm2", r.covered_b_cm2);
    t.row("covered_both_cm2", r.covered_both_cm2);
    t.row("covered_either_cm2", r.covered_either_cm2);
    t.row("fraction_a", r.fraction_a);
    t.row("fraction_b", r.fraction_b);
    t.row("fraction_both", r.fraction_both);
    t.row("jaccard", r.jaccard);
    t.row_int("roots_a", r.roots_a);
    t.row_int("roots_b", r.roots_b);
    t.row_int("off_scalp_a", r.off_scalp_a);
    t.row_int("off_scalp_b", r.off_scalp_b);
    t.row("max_root_distance_a_cm", r.max_root_distance_a);
    t.row("max_root_distance_b_cm", r.max_root_distance_b);
    t.scope("triangle");
    for (const TriangleCoverage& tri : r.triangles)
    {
        t.row("area_cm2", tri.triangle, tri.area_cm2);
        t.row_int("roots_a", tri.triangle, tri.roots_a);
        t.row_int("roots_b", tri.triangle, tri.roots_b);
        t.row("density_a", tri.triangle, tri.density_a);
        t.row("density_b", tri.triangle, tri.density_b);
        t.row("density_difference", tri.triangle, tri.density_difference);
    }
    return t.take();
}

void write_comparison(const HairComparison& comparison, const ComparisonSources& sources,
                      const std::string& path, const Provenance* provenance)
{
    const std::string ext = detail::json_or_csv_extension(path, "comparison");
    if (provenance &&
        (provenance->output != OutputKind::Compare || "." + provenance->output_format != ext))
        throw InvalidInputException("comparison output '" + path +
                                    "': its provenance record is "
                                    "of a " +
                                    provenance->output_format + " " +
                                    to_string(provenance->output) + " output, not a " +
                                    ext.substr(1) + " compare output");
    write_file_atomically(path, ext == ".json" ? comparison_json(comparison, sources, provenance)
                                               : comparison_csv(comparison));
    if (provenance && ext == ".csv")
        write_provenance_sidecar(path, *provenance);
}

namespace {

// The options of one set in `hairgen compare`'s canonical command.
void set_arguments(std::vector<std::string>& command, const ComparedSource& s, bool reference)
{
    if (s.kind == "style")
    {
        command.insert(command.end(), {reference ? "--reference-style" : "--style", s.path,
                                       reference ? "--reference-seed" : "--seed",
                                       std::to_string(s.seed.value_or(0)),
                                       reference ? "--reference-preview" : "--preview",
                                       format_number(s.preview.value_or(1.0))});
    }
    else
    {
        command.insert(command.end(), {reference ? "--reference" : "--hair", s.path});
        if (s.file_units)
            command.insert(command.end(),
                           {reference ? "--reference-units" : "--hair-units", s.file_units->name});
    }
    if (!s.transform.is_identity())
    {
        const SimilarityTransform& t = s.transform;
        command.push_back(reference ? "--reference-transform" : "--hair-transform");
        for (const double v : {t.scale, t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z,
                               t.translation.x, t.translation.y, t.translation.z})
            command.push_back(format_number(v));
    }
}

void check_source(const ComparedSource& s, const char* name)
{
    if (s.path.empty() || s.sha256.empty())
        throw InvalidInputException(
            std::string(name) + ": a provenance record names the " +
            (s.kind == "style" ? "style" : "hair") + " file and its SHA-256, and this set " +
            (s.path.empty() ? "was not read or generated from a file"
                            : "(" + s.path +
                                  ") is not that file's content (e.g. a style edited "
                                  "since it was loaded: save it and load it again)"));
}

} // namespace

Provenance comparison_provenance(const ProgramInfo& program, const ComparisonSources& sources,
                                 const LengthUnit& head_units,
                                 const std::optional<InputFile>& scalp,
                                 const CompareOptions& options, const std::string& out_path)
{
    const std::string ext = detail::json_or_csv_extension(out_path, "comparison");
    check_source(sources.a, "A");
    check_source(sources.b, "B");
    if (sources.head_path.empty() || sources.head_sha256.empty())
        throw InvalidInputException("head: a provenance record names the head file, and this head "
                                    "was not loaded from one");
    Provenance p;
    p.program = program;
    p.output = OutputKind::Compare;
    p.output_format = ext.substr(1);
    p.head = {sources.head_path, sources.head_sha256};
    p.units = head_units;
    p.scalp = scalp;
    p.compare = CompareSettings{sources.a, sources.b, options.samples,
                                options.off_scalp_tolerance_cm, options.point_match};
    p.threads = options.threads;
    p.command = {"compare"};
    set_arguments(p.command, sources.a, false);
    set_arguments(p.command, sources.b, true);
    p.command.insert(p.command.end(), {"--head", sources.head_path, "--units", head_units.name});
    if (head_units.name == "unitless")
        p.command.insert(p.command.end(), {"--scale", format_number(head_units.cm_per_unit)});
    if (scalp)
        p.command.insert(p.command.end(), {"--scalp", scalp->path});
    p.command.insert(p.command.end(),
                     {"--samples", std::to_string(options.samples), "--off-scalp-tolerance",
                      format_number(options.off_scalp_tolerance_cm)});
    if (options.point_match)
    {
        p.command.insert(p.command.end(),
                         {"--point-spacing", format_number(options.point_match->spacing_cm)});
        for (const PointMatchThreshold& t : options.point_match->thresholds)
            p.command.insert(p.command.end(), {"--point-threshold", format_number(t.distance_cm),
                                               format_number(t.angle_deg)});
    }
    else
        p.command.push_back("--no-point-match");
    p.command.insert(p.command.end(),
                     {"--threads", std::to_string(options.threads), "--out",
                      std::filesystem::path(out_path).lexically_normal().string()});
    validate_provenance(p);
    return p;
}

} // namespace hair
