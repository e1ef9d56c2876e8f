#include "hair/fit/fit_export.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hair/base/atomic_file.h"
#include "base/json_reader.h"
#include "experiments/provenance_json.h"
#include "hair/base/text.h"
#include "hair/style/style_json.h"

namespace hair {

namespace {

using detail::Json;

Json units_json(const LengthUnit& u)
{
    return {{"name", u.name}, {"cm_per_unit", u.cm_per_unit}};
}

std::string csv_text(const std::string& s)
{
    if (s.find_first_of(",\"\r\n") == std::string::npos)
        return s;
    std::string out = "\"";
    for (char c : s)
    {
        if (c == '"')
            out += '"';
        out += c;
    }
    return out + "\"";
}

} // namespace

std::string fit_record_json(const FitRecord& record, const FitReport& report)
{
    const FitOptions& o = record.options;
    Json j = Json::object();
    j["format"] = FitRecord::format_name;
    j["version"] = FitRecord::format_version;
    j["program"] = {{"name", record.program.name},
                    {"version", record.program.version},
                    {"git_commit", record.program.git_commit}};
    j["command"] = record.command;
    j["reference"] = detail::compared_source_json(record.reference);
    Json head = detail::input_file_json(record.head);
    head["units"] = units_json(record.units);
    j["head"] = std::move(head);
    j["parameters"] = {{"wisps", o.wisps},
                       {"seed", detail::seed_json(o.seed)},
                       {"root_tolerance_cm", o.root_tolerance_cm},
                       {"snap_roots", o.snap_roots},
                       {"key", to_string(o.key)},
                       {"key_tolerance_cm", o.key_tolerance_cm},
                       {"samples", o.samples},
                       {"key_samples", o.key_samples},
                       {"max_key_control_points", o.max_key_control_points},
                       {"shape_weight", o.shape_weight},
                       {"restarts", o.restarts},
                       {"threads", o.threads}};
    const RootAttachment& r = report.roots;
    j["result"] = {{"reference_strands", report.reference_strands},
                   {"used_strands", r.used.size()},
                   {"fitted_strands", report.fitted_strands},
                   {"short_strands", r.short_strands.size()},
                   {"zero_length_strands", r.zero_length.size()},
                   {"off_scalp_strands", r.off_scalp.size()},
                   {"snapped_strands", r.snapped ? r.off_scalp.size() : 0},
                   {"unreached_strands", report.unreached.size()},
                   {"max_root_distance_cm", r.max_root_distance_cm},
                   {"wisps", report.wisps.size()},
                   {"energy_cm2", report.energy_cm2},
                   {"key_rms_mean_cm", report.key_rms_mean_cm},
                   {"key_rms_max_cm", report.key_rms_max_cm},
                   {"keys_over_tolerance", report.keys_over_tolerance},
                   {"densities_clamped", report.densities_clamped}};
    return detail::pretty_json(j);
}

std::string serialize_fitted_style(const StyleDocument& doc, const FitRecord& record,
                                   const FitReport& report)
{
    // The style's own bytes, then the record as its last key, one level in: the record's text has
    // no raw line break inside a string (JSON escapes them), so indenting its lines is exact.
    std::string style = serialize_style(doc);
    const std::string end = "\n}\n";
    if (style.size() < end.size() || style.compare(style.size() - end.size(), end.size(), end) != 0)
        throw InvalidInputException("fit: the style's JSON does not end as expected");
    style.resize(style.size() - end.size());
    std::string extension = fit_record_json(record, report);
    std::string indented;
    indented.reserve(extension.size() + extension.size() / 16);
    for (char c : extension)
    {
        indented += c;
        if (c == '\n')
            indented += "  ";
    }
    return style + ",\n  \"x-fit\": " + indented + end;
}

void save_fitted_style(const StyleDocument& doc, const FitRecord& record, const FitReport& report,
                       const std::string& path)
{
    write_file_atomically(path, serialize_fitted_style(doc, record, report));
}

std::string fit_table_csv(const std::vector<FitTableRow>& rows)
{
    std::string out =
        "wisps,style,seed,reference_strands,used_strands,fitted_strands,short_strands,"
        "zero_length_strands,off_scalp_strands,snapped_strands,unreached_strands,"
        "max_root_distance_cm,energy_cm2,control_points_mean,key_rms_mean_cm,key_rms_max_cm,"
        "keys_over_tolerance,density_mean,density_min,density_max,densities_clamped,"
        "length_sd_mean,max_offset_mean_cm,offset_growth_mean_cm,lateral_rms_mean_cm,"
        "connecting_triangles,distance_mean_cm,distance_median_cm,distance_p95_cm,hausdorff_cm,"
        "length_ks,length_wasserstein_cm,coverage_jaccard";
    // Point precision, recall and F1 at the default thresholds (hair_compare.h, point_match).
    const std::vector<PointMatchThreshold> thresholds = default_point_match_thresholds();
    for (const PointMatchThreshold& t : thresholds)
    {
        const std::string at = "_" + format_csv_number(10.0 * t.distance_cm) + "mm_" +
                               format_csv_number(t.angle_deg) + "deg";
        out += ",point_precision" + at + ",point_recall" + at + ",point_f1" + at;
    }
    out += "\n";
    const auto num = [](double v) { return format_csv_number(v); };
    for (const FitTableRow& row : rows)
    {
        const FitReport& r = row.report;
        const RootAttachment& a = r.roots;
        double cps = 0.0, density = 0.0, sd = 0.0, offset = 0.0, growth = 0.0, lateral = 0.0;
        double dmin = std::numeric_limits<double>::quiet_NaN(), dmax = dmin;
        std::uint64_t connecting = 0;
        for (const WispFit& w : r.wisps)
        {
            cps += w.control_points;
            density += w.density;
            sd += w.length_sd;
            offset += w.max_offset_cm;
            growth += w.offset_growth_cm;
            lateral += w.lateral_rms_cm;
            dmin = std::isnan(dmin) ? w.density : std::min(dmin, w.density);
            dmax = std::isnan(dmax) ? w.density : std::max(dmax, w.density);
            connecting += w.connecting_triangles;
        }
        const double n = static_cast<double>(r.wisps.size());
        const auto mean = [&](double sum) {
            return n > 0.0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
        };
        out += std::to_string(row.options.wisps) + "," + csv_text(row.style) + "," +
               std::to_string(row.options.seed) + "," + std::to_string(r.reference_strands) + "," +
               std::to_string(a.used.size()) + "," + std::to_string(r.fitted_strands) + "," +
               std::to_string(a.short_strands.size()) + "," + std::to_string(a.zero_length.size()) +
               "," + std::to_string(a.off_scalp.size()) + "," +
               std::to_string(a.snapped ? a.off_scalp.size() : 0) + "," +
               std::to_string(r.unreached.size()) + "," + num(a.max_root_distance_cm) + "," +
               num(r.energy_cm2) + "," + num(mean(cps)) + "," + num(r.key_rms_mean_cm) + "," +
               num(r.key_rms_max_cm) + "," + std::to_string(r.keys_over_tolerance) + "," +
               num(mean(density)) + "," + num(dmin) + "," + num(dmax) + "," +
               std::to_string(r.densities_clamped) + "," + num(mean(sd)) + "," + num(mean(offset)) +
               "," + num(mean(growth)) + "," + num(mean(lateral)) + "," +
               std::to_string(connecting);
        if (row.comparison)
        {
            const HairComparison& c = *row.comparison;
            out += "," + num(c.distances.symmetric.mean) + "," + num(c.distances.symmetric.median) +
                   "," + num(c.distances.symmetric.p95) + "," + num(c.distances.hausdorff) + "," +
                   num(c.lengths.absolute.ks_statistic) + "," +
                   num(c.lengths.absolute.wasserstein) + "," + num(c.coverage.jaccard);
        }
        else
            out += ",,,,,,,";
        // The scores at the default thresholds, where the comparison measured them.
        for (const PointMatchThreshold& t : thresholds)
        {
            const PointMatchScore* score = nullptr;
            if (row.comparison && row.comparison->point_match)
                for (const PointMatchScore& s : row.comparison->point_match->scores)
                    if (s.threshold == t)
                        score = &s;
            out += score ? "," + num(score->precision) + "," + num(score->recall) + "," +
                               num(score->f1)
                         : std::string(",,,");
        }
        out += "\n";
    }
    return out;
}

} // namespace hair
