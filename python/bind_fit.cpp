// Fitting wisps to captured hair from Python: hairstudio.fit_style (hair/fit/style_fit.h) and
// its report as plain dicts and lists (docs/fit.md).

#include "bindings.h"

#include <pybind11/stl.h>

#include "hair/fit/style_fit.h"

namespace hairpy {

namespace {

py::list indices(const std::vector<std::uint32_t>& v)
{
    py::list out;
    for (std::uint32_t i : v)
        out.append(i);
    return out;
}

py::dict wisp_dict(const hair::WispFit& w)
{
    py::dict d;
    d["wisp_id"] = w.wisp_id;
    d["members"] = w.members;
    d["triangles"] = w.triangles;
    d["connecting_triangles"] = w.connecting_triangles;
    d["area_cm2"] = w.area_cm2;
    d["density"] = w.density;
    d["key_length_cm"] = w.key_length_cm;
    d["mean_length_cm"] = w.mean_length_cm;
    d["length_ratio_sd"] = w.length_ratio_sd;
    d["lengths_outside"] = w.lengths_outside;
    d["length_sd"] = w.length_sd;
    d["max_offset_cm"] = w.max_offset_cm;
    d["offset_growth_cm"] = w.offset_growth_cm;
    d["lateral_rms_cm"] = w.lateral_rms_cm;
    d["control_points"] = w.control_points;
    d["key_rms_cm"] = w.key_rms_cm;
    d["medoid"] = w.medoid ? py::object(py::int_(*w.medoid)) : py::object(py::none());
    return d;
}

py::dict report_dict(const hair::FitReport& r)
{
    py::dict roots;
    roots["tolerance_cm"] = r.roots.tolerance_cm;
    roots["snapped"] = r.roots.snapped;
    roots["used"] = r.roots.used.size();
    roots["short_strands"] = indices(r.roots.short_strands);
    roots["zero_length"] = indices(r.roots.zero_length);
    roots["off_scalp"] = indices(r.roots.off_scalp);
    roots["max_root_distance_cm"] = r.roots.max_root_distance_cm;
    py::dict d;
    d["reference_strands"] = r.reference_strands;
    d["roots"] = roots;
    d["unreached"] = indices(r.unreached);
    d["fitted_strands"] = r.fitted_strands;
    d["energy_cm2"] = r.energy_cm2;
    d["restart"] = r.restart;
    d["key_rms_mean_cm"] = r.key_rms_mean_cm;
    d["key_rms_max_cm"] = r.key_rms_max_cm;
    d["keys_over_tolerance"] = r.keys_over_tolerance;
    d["densities_clamped"] = r.densities_clamped;
    py::list wisps;
    for (const hair::WispFit& w : r.wisps)
        wisps.append(wisp_dict(w));
    d["wisps"] = wisps;
    return d;
}

} // namespace

void bind_fit(py::module_& m)
{
    m.def(
        "fit_style",
        [](const Hair& reference, const hair::Head& head, int wisps, std::uint64_t seed,
           double root_tolerance_cm, bool snap_roots, const std::string& key,
           double key_tolerance_cm, int samples, int key_samples, int max_key_control_points,
           double shape_weight, int restarts, int threads, const std::string& name) {
            hair::FitOptions o;
            o.wisps = wisps;
            o.seed = seed;
            o.root_tolerance_cm = root_tolerance_cm;
            o.snap_roots = snap_roots;
            o.key = hair::parse_key_estimate(key);
            o.key_tolerance_cm = key_tolerance_cm;
            o.samples = samples;
            o.key_samples = key_samples;
            o.max_key_control_points = max_key_control_points;
            o.shape_weight = shape_weight;
            o.restarts = restarts;
            o.threads = threads;
            o.name = name;
            hair::StyleFit fit = [&] {
                py::gil_scoped_release release;
                return hair::fit_style(reference.strands, head, o);
            }();
            auto style = std::make_shared<Style>();
            style->doc = std::move(fit.document);
            return py::make_tuple(style, report_dict(fit.report));
        },
        py::arg("reference"), py::arg("head"), py::arg("wisps") = 64, py::arg("seed") = 1,
        py::arg("root_tolerance_cm") = 0.1, py::arg("snap_roots") = false, py::arg("key") = "mean",
        py::arg("key_tolerance_cm") = 0.02, py::arg("samples") = 16, py::arg("key_samples") = 64,
        py::arg("max_key_control_points") = 32, py::arg("shape_weight") = 1.0,
        py::arg("restarts") = 4, py::arg("threads") = 0, py::arg("name") = "fit",
        "Fits a style of `wisps` wisps to `reference` (a Hair: read_hair's, already in the head's "
        "units and frame, e.g. .transformed(...), or generate's), as `hairgen fit` does "
        "(docs/fit.md): roots attached to the scalp (`root_tolerance_cm`; off-scalp strands left "
        "out or, with `snap_roots`, moved onto it), clustering by root and shape into connected "
        "wisps (`seed`, `restarts`, `shape_weight`, `samples`), key strands by least squares to "
        "each wisp's `key` strand (\"mean\" or \"medoid\") within `key_tolerance_cm` RMS, and "
        "density, length_sd, max_offset and offset_growth inverted from the generator's laws. "
        "Returns (style, report): a new Style on `head` (not saved) and a dict of the fit's "
        "figures (roots, fitted strands, energy_cm2, key RMS, and per wisp its members, area, "
        "density, lengths, offsets, control points and key RMS; lengths in cm). The same inputs "
        "give the same style, bit for bit, for any `threads`. Raises InvalidInputError for bad "
        "options or hair (K larger than the usable strands, a non-finite point, ...).");
}

} // namespace hairpy
