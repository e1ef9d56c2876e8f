#include "hair/analysis/statistics_export.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>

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

// Lengths are in cm ("_cm" after each length's name); relative lengths have no unit.
constexpr const char* cm = "_cm";
constexpr const char* no_unit = "";

// The head-unit area is left out: area_cm2 is the same area in the unit of the densities.
Json to_json(const DensityFigures& d)
{
    return {{"strand_count", d.strand_count},
            {"area_cm2", d.area_cm2},
            {"requested_density", d.requested_density},
            {"achieved_density", d.achieved_density},
            {"expected_strand_count", d.expected_strand_count}};
}

Json to_json(const KolmogorovSmirnovFit& ks)
{
    return {{"count", ks.count},
            {"statistic", figure_json(ks.statistic)},
            {"p_value", figure_json(ks.p_value)}};
}

Json to_json(const Histogram& h, const GoodnessOfFit& fit, const char* unit)
{
    const std::string lower = std::string("lower") + unit, upper = std::string("upper") + unit;
    Json bins = Json::array();
    for (int i = 0; i < h.bins(); ++i)
    {
        const auto k = static_cast<std::size_t>(i);
        bins.push_back(
            {{lower, h.bin_lower(i)},
             {upper, h.bin_upper(i)},
             {"count", h.counts[k]},
             {"expected", h.expected.empty() ? Json(nullptr) : figure_json(h.expected[k])}});
    }
    return {{lower, h.lower},
            {upper, h.upper},
            {"below", h.below},
            {"above", h.above},
            {"bins", std::move(bins)},
            {"fit",
             {{"chi_square", fit.chi_square},
              {"degrees_of_freedom", fit.degrees_of_freedom},
              {"groups", fit.groups},
              {"p_value", figure_json(fit.p_value)}}}};
}

Json to_json(const OffsetProfile& p, const LinearFit& fit)
{
    Json cps = Json::array();
    for (std::size_t i = 0; i < p.offset.size(); ++i)
        cps.push_back({{"index", i},
                       {"offset", sample_statistics_json(p.offset[i], cm)},
                       {"key_distance", sample_statistics_json(p.key_distance[i], cm)}});
    return {{"control_points", std::move(cps)},
            {"growth_fit",
             {{"slope_cm_per_control_point", figure_json(fit.slope)},
              {"intercept_cm", figure_json(fit.intercept)},
              {"points", fit.points}}}};
}

Json to_json(const RootDensityMap& m)
{
    Json triangles = Json::array();
    for (const TriangleRoots& t : m.triangles)
        triangles.push_back({{"triangle", t.triangle},
                             {"roots", t.roots},
                             {"area_cm2", t.area_cm2},
                             {"density", t.density}});
    return {{"roots", m.roots},
            {"domain_area_cm2", m.domain_area_cm2},
            {"max_root_distance_cm", m.max_root_distance},
            {"off_scalp_strands", m.off_scalp_strands},
            {"triangles", std::move(triangles)}};
}

Json to_json(const DistributionParams& p)
{
    return {{"density", p.density},
            {"length_sd", p.length_sd},
            {"max_offset_cm", p.max_offset},
            {"offset_growth_cm", p.offset_growth},
            {"shape_variation_cm", p.shape_variation},
            {"samples_per_segment", p.samples_per_segment},
            {"parameterization", to_string(p.parameterization)},
            {"root_sampling", to_string(p.root_sampling)}};
}

// Shape operators (issue 13): written only for wisps (and styles) that have one enabled, so that
// the statistics of the paper's model are written as before.
Json to_json(const ShapeOperators& s)
{
    Json j = Json::object();
    if (s.curl.enabled)
        j["curl"] = {{"radius_cm", s.curl.radius},
                     {"pitch_cm", s.curl.pitch},
                     {"phase", to_string(s.curl.phase)}};
    if (s.wave.enabled)
        j["wave"] = {{"amplitude_cm", s.wave.amplitude},
                     {"wavelength_cm", s.wave.wavelength},
                     {"phase", to_string(s.wave.phase)}};
    if (s.twist.enabled)
        j["twist"] = {{"turns_per_cm", s.twist.turns_per_cm}};
    if (s.clump.enabled)
        j["clump"] = {{"strength", s.clump.strength},
                      {"start", s.clump.start},
                      {"exponent", s.clump.exponent}};
    if (s.frizz.enabled)
        j["frizz"] = {{"amplitude_cm", s.frizz.amplitude}, {"frequency_per_cm", s.frizz.frequency}};
    return j;
}

Json to_json(const ShapeFigures& f)
{
    return {{"members", f.members},
            {"points", f.points},
            {"residual_rms_cm", f.residual_rms},
            {"curl_radius_cm", f.curl_radius},
            {"curl_pitch_cm", f.curl_pitch},
            {"wave_amplitude_cm", f.wave_amplitude},
            {"frizz_amplitude_cm", f.frizz_amplitude},
            {"twist_turns_per_cm", f.twist},
            {"clump_ratio", f.clump_ratio}};
}

bool any_shape(const StyleStatistics& st)
{
    return std::any_of(st.wisps.begin(), st.wisps.end(),
                       [](const WispStatistics& w) { return w.params.shape.any_enabled(); });
}

// One CSV table: scope,wisp_id,figure,index,value.
using CsvTable = detail::FigureCsv;
constexpr const char* csv_header = "scope,wisp_id,figure,index,value";

void csv_density(CsvTable& t, const DensityFigures& d)
{
    t.row("strand_count", d.strand_count);
    t.row("area_cm2", d.area_cm2);
    t.row("requested_density", d.requested_density);
    t.row("achieved_density", d.achieved_density);
    t.row("expected_strand_count", d.expected_strand_count);
}

void csv_histogram(CsvTable& t, const std::string& name, const Histogram& h,
                   const GoodnessOfFit& fit, const char* unit)
{
    const std::string hist = name + "_histogram";
    for (int i = 0; i < h.bins(); ++i)
    {
        const auto k = static_cast<std::size_t>(i);
        t.row(hist + "_lower" + unit, k, h.bin_lower(i));
        t.row(hist + "_upper" + unit, k, h.bin_upper(i));
        t.row_int((hist + "_count").c_str(), k, h.counts[k]);
        t.row((hist + "_expected").c_str(), k, h.expected.empty() ? std::nan("") : h.expected[k]);
    }
    t.row((hist + "_below").c_str(), h.below);
    t.row((hist + "_above").c_str(), h.above);
    t.row((name + "_chi_square").c_str(), fit.chi_square);
    t.row((name + "_chi_square_df").c_str(), static_cast<std::uint64_t>(fit.degrees_of_freedom));
    t.row((name + "_chi_square_groups").c_str(), static_cast<std::uint64_t>(fit.groups));
    t.row((name + "_chi_square_p").c_str(), fit.p_value);
}

void csv_offsets(CsvTable& t, const OffsetProfile& p, const LinearFit& fit)
{
    for (std::size_t i = 0; i < p.offset.size(); ++i)
    {
        t.statistics("offset", i, p.offset[i], cm);
        t.statistics("key_distance", i, p.key_distance[i], cm);
    }
    t.row("offset_growth_slope_cm_per_control_point", fit.slope);
    t.row("offset_growth_intercept_cm", fit.intercept);
    t.row("offset_growth_points", static_cast<std::uint64_t>(fit.points));
}

void csv_roots(CsvTable& t, const RootDensityMap& m)
{
    t.row("roots", m.roots);
    t.row("root_domain_area_cm2", m.domain_area_cm2);
    t.row("root_max_distance_cm", m.max_root_distance);
    t.row("roots_off_scalp", static_cast<std::uint64_t>(m.off_scalp_strands.size()));
    for (std::size_t k = 0; k < m.off_scalp_strands.size(); ++k)
        t.row_int("root_off_scalp_strand", k, m.off_scalp_strands[k]);
    for (const TriangleRoots& r : m.triangles)
    {
        t.row_int("root_count", r.triangle, r.roots);
        t.row("root_triangle_area_cm2", r.triangle, r.area_cm2);
        t.row("root_density", r.triangle, r.density);
    }
}

void csv_shape(CsvTable& t, const ShapeFigures& f)
{
    t.row("shape_members", f.members);
    t.row("shape_points", f.points);
    t.row("shape_residual_rms_cm", f.residual_rms);
    t.row("shape_curl_radius_cm", f.curl_radius);
    t.row("shape_curl_pitch_cm", f.curl_pitch);
    t.row("shape_wave_amplitude_cm", f.wave_amplitude);
    t.row("shape_frizz_amplitude_cm", f.frizz_amplitude);
    t.row("shape_twist_turns_per_cm", f.twist);
    t.row("shape_clump_ratio", f.clump_ratio);
}

void csv_wisp(CsvTable& t, const WispStatistics& w)
{
    t.scope("wisp", std::to_string(w.wisp_id));
    t.row("first_strand", static_cast<std::uint64_t>(w.first_strand));
    csv_density(t, w.density);
    t.row("requested_length_sd", w.params.length_sd);
    t.row("requested_max_offset_cm", w.params.max_offset);
    t.row("requested_offset_growth_cm", w.params.offset_growth);
    t.row("key_length_cm", w.key_length);
    t.statistics("length", w.length, cm);
    csv_histogram(t, "length", w.length_histogram, w.length_fit, cm);
    csv_offsets(t, w.offsets, w.offset_growth_fit);
    csv_roots(t, w.root_density);
    if (w.params.shape.any_enabled())
        csv_shape(t, w.shape);
    if (w.points_pushed > 0)
    {
        t.row("head_points_pushed", w.points_pushed);
        t.row("head_max_push_cm", w.max_push_cm);
    }
}

// Keeping hair out of the head: written only when the style has it on, so that the figures of
// styles without it are written as before.
Json head_json(const StyleStatistics& st)
{
    return {{"margin_cm", st.head_margin_cm},         {"points_checked", st.head.points_checked},
            {"points_inside", st.head.points_inside}, {"deepest_cm", st.head.deepest_cm},
            {"points_pushed", st.head.points_pushed}, {"max_push_cm", st.head.max_push_cm}};
}

} // namespace

std::string statistics_json(const StyleStatistics& st, const Provenance* provenance)
{
    Json style = {
        {"wisp_count", st.wisps.size()},
        {"point_count", st.point_count},
        {"density", to_json(st.density)},
        {"key_length", sample_statistics_json(st.key_length, cm)},
        {"length", sample_statistics_json(st.length, cm)},
        {"relative_length", sample_statistics_json(st.relative_length, no_unit)},
        {"relative_length_histogram",
         to_json(st.relative_length_histogram, st.relative_length_fit, no_unit)},
        {"relative_length_ks", to_json(st.relative_length_ks)},
        {"offsets", to_json(st.offsets, st.offset_growth_fit)},
        {"root_density", to_json(st.root_density)},
    };
    if (any_shape(st))
        style["shape"] = to_json(st.shape);
    if (st.head_collision)
        style["head"] = head_json(st);
    Json wisps = Json::array();
    for (const WispStatistics& w : st.wisps)
    {
        Json requested = to_json(w.params);
        if (w.params.shape.any_enabled())
            requested["shape"] = to_json(w.params.shape);
        wisps.push_back({{"id", w.wisp_id},
                         {"name", w.name},
                         {"first_strand", w.first_strand},
                         {"requested", std::move(requested)},
                         {"density", to_json(w.density)},
                         {"key_length_cm", w.key_length},
                         {"length", sample_statistics_json(w.length, cm)},
                         {"length_histogram", to_json(w.length_histogram, w.length_fit, cm)},
                         {"length_ks", to_json(w.length_ks)},
                         {"offsets", to_json(w.offsets, w.offset_growth_fit)},
                         {"root_density", to_json(w.root_density)}});
        if (w.params.shape.any_enabled())
            wisps.back()["shape"] = to_json(w.shape);
        if (st.head_collision)
            wisps.back()["head"] = {{"points_pushed", w.points_pushed},
                                    {"max_push_cm", w.max_push_cm}};
    }
    Json doc;
    doc["format"] = "hair-studio-stats";
    // Version 2: every length in cm (version 1 wrote them in head units).
    doc["version"] = 2;
    if (provenance)
        doc["provenance"] = Json::parse(provenance_json_line(*provenance));
    doc["style_name"] = st.style_name;
    doc["seed"] = st.seed;
    doc["units"] = detail::figure_units_json(st.units);
    doc["options"] = {{"bins", st.options.bins},
                      {"min_expected", st.options.min_expected},
                      {"off_scalp_tolerance_cm", st.options.off_scalp_tolerance_cm}};
    doc["style"] = std::move(style);
    doc["wisps"] = std::move(wisps);
    return detail::pretty_json(doc) + "\n";
}

std::string statistics_csv(const StyleStatistics& st)
{
    CsvTable t(csv_header);
    t.scope("style", "");
    t.row("wisp_count", static_cast<std::uint64_t>(st.wisps.size()));
    t.row("point_count", st.point_count);
    csv_density(t, st.density);
    t.statistics("key_length", st.key_length, cm);
    t.statistics("length", st.length, cm);
    t.statistics("relative_length", st.relative_length, no_unit);
    csv_histogram(t, "relative_length", st.relative_length_histogram, st.relative_length_fit,
                  no_unit);
    csv_offsets(t, st.offsets, st.offset_growth_fit);
    csv_roots(t, st.root_density);
    if (any_shape(st))
        csv_shape(t, st.shape);
    if (st.head_collision)
    {
        t.row("head_margin_cm", st.head_margin_cm);
        t.row("head_points_checked", st.head.points_checked);
        t.row("head_points_inside", st.head.points_inside);
        t.row("head_deepest_cm", st.head.deepest_cm);
        t.row("head_points_pushed", st.head.points_pushed);
        t.row("head_max_push_cm", st.head.max_push_cm);
    }
    for (const WispStatistics& w : st.wisps)
        csv_wisp(t, w);
    return t.take();
}

std::string wisp_statistics_csv(const WispStatistics& stats)
{
    CsvTable t(csv_header);
    csv_wisp(t, stats);
    return t.take();
}

std::string reference_statistics_csv(const ReferenceStatistics& s)
{
    CsvTable t(csv_header);
    t.scope("reference", "");
    t.row("strand_count", s.strand_count);
    t.row("point_count", s.point_count);
    t.row("cm_per_unit", s.units.cm_per_unit);
    t.statistics("length", s.length, cm);
    const Histogram& h = s.length_histogram;
    for (int i = 0; i < h.bins(); ++i)
    {
        const auto k = static_cast<std::size_t>(i);
        t.row("length_bin_lower_cm", k, h.bin_lower(i));
        t.row("length_bin_upper_cm", k, h.bin_upper(i));
        t.row_int("length_bin_count", k, h.counts[k]);
    }
    t.row("length_below", h.below);
    t.row("length_above", h.above);
    const RootDensityMap& m = s.root_density;
    t.row("scalp_area_cm2", m.domain_area_cm2);
    t.row("roots", m.roots);
    t.row("off_scalp_roots", static_cast<std::uint64_t>(m.off_scalp_strands.size()));
    t.row("max_root_distance_cm", m.max_root_distance);
    for (const TriangleRoots& r : m.triangles)
    {
        t.row_int("triangle_roots", r.triangle, r.roots);
        t.row("triangle_area_cm2", r.triangle, r.area_cm2);
        t.row("triangle_density", r.triangle, r.density);
    }
    return t.take();
}

void write_statistics(const StyleStatistics& stats, const std::string& path,
                      const Provenance* provenance)
{
    const std::string ext = detail::json_or_csv_extension(path, "statistics");
    if (ext == ".json")
    {
        write_file_atomically(path, statistics_json(stats, provenance));
        return;
    }
    write_file_atomically(path, statistics_csv(stats));
    if (provenance)
        write_provenance_sidecar(path, *provenance);
}

void write_wisp_statistics_csv(const WispStatistics& stats, const std::string& path)
{
    if (lower_extension(path) != ".csv")
        throw InvalidInputException(
            "wisp statistics output '" + path +
            "': unknown extension (a wisp's statistics are written as .csv)");
    write_file_atomically(path, wisp_statistics_csv(stats));
}

void write_reference_statistics_csv(const ReferenceStatistics& stats, const std::string& path)
{
    if (lower_extension(path) != ".csv")
        throw InvalidInputException("reference statistics output '" + path +
                                    "': unknown extension (the statistics of reference hair are "
                                    "written as .csv)");
    write_file_atomically(path, reference_statistics_csv(stats));
}

} // namespace hair
