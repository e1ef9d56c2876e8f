// hairstudio.generate / generate_wisp / key_strands and their result, hairstudio.Hair.

#include "bindings.h"

#include <cctype>
#include <filesystem>
#include <optional>
#include <sstream>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "hair/base/errors.h"
#include "hair/io/hair_export.h"
#include "hair/head/head.h"
#include "hair/base/units.h"
#include "hair/generation/wisp_generator.h"

namespace hairpy {

namespace fs = std::filesystem;

namespace {

using WispRange = hair::HairStrands::WispRange;

// The unit of `h`'s coordinates, which a figure in cm needs.
const hair::LengthUnit& known_units(const Hair& h, const char* what)
{
    if (!h.units)
        throw hair::InvalidInputException(
            std::string(what) +
            ": the strands' unit is not known (a file without one, read without units): read "
            "them with units= or target_units= to have their lengths in cm");
    return *h.units;
}

hair::GenerationOptions generation_options(int threads, std::optional<std::uint64_t> seed,
                                           double fraction,
                                           std::optional<std::uint64_t> memory_budget)
{
    if (threads < 0)
        throw hair::InvalidInputException("threads: must be >= 0 (0 = all hardware threads), got " +
                                          std::to_string(threads));
    if (!(fraction > 0.0 && fraction <= 1.0))
    {
        std::ostringstream s;
        s << "fraction: must be a number in (0, 1], got " << fraction;
        throw hair::InvalidInputException(s.str());
    }
    hair::GenerationOptions options;
    options.threads = threads;
    options.strand_fraction = fraction;
    if (memory_budget)
        options.memory_budget_bytes = *memory_budget;
    if (seed)
    {
        options.override_seed = true;
        options.seed = *seed;
    }
    return options;
}

// The source of strands generated from `style` (compare's inputs): the style file's SHA-256 only
// while the document is still the one that file holds.
hair::ComparedSource style_source(const Style& style, std::uint64_t seed, double fraction)
{
    hair::ComparedSource src;
    src.kind = "style";
    src.format = "style";
    src.path = style.source_path;
    if (style.is_file_document())
        src.sha256 = style.loaded_sha256;
    src.seed = seed;
    src.preview = fraction;
    return src;
}

// Validates the style against the head and runs `make(doc, head, strands)` with the GIL released,
// on the style's own scalp when it has one that differs from the head's (as hairgen does).
template <class F>
std::unique_ptr<Hair> run(const Style& style, const hair::Head& head,
                          std::optional<std::uint64_t> seed, double fraction,
                          GenerationRecord record, F&& make)
{
    // Copied under the GIL: another Python thread may edit the style while this one generates.
    const hair::StyleDocument doc = style.doc;
    auto out = std::make_unique<Hair>();
    out->seed = seed.value_or(doc.seed);
    out->source = style_source(style, *out->seed, fraction);
    out->record = std::move(record);
    {
        py::gil_scoped_release release;
        hair::validate_against_head(doc, head);
        std::optional<hair::Head> storage;
        make(doc, head_on_style_scalp(doc, head, storage), out->strands);
        out->units = head.units();
        fill_wisp_ids(*out);
    }
    return out;
}

const Hair& hair_of(const py::object& self)
{
    return self.cast<const Hair&>();
}

std::size_t strand_index(const Hair& h, py::ssize_t i)
{
    const auto n = static_cast<py::ssize_t>(h.strands.strand_count());
    if (i < 0)
        i += n;
    if (i < 0 || i >= n)
        throw py::index_error("strand index out of range (there are " + std::to_string(n) +
                              " strands)");
    return static_cast<std::size_t>(i);
}

const WispRange& range_of(const Hair& h, std::uint32_t wisp_id)
{
    for (const WispRange& r : h.strands.wisps)
        if (r.wisp_id == wisp_id)
            return r;
    throw py::key_error("no wisp with id " + std::to_string(wisp_id) + " in this hair");
}

// Points [first, last) as a read-only (n, 3) view.
py::array points_view(const py::object& self, std::size_t first, std::size_t last)
{
    const Hair& h = hair_of(self);
    return readonly_view(h.strands.points.data() + 3 * first,
                         {static_cast<py::ssize_t>(last - first), 3},
                         {3 * sizeof(float), sizeof(float)}, self);
}

hair::LengthUnit units_for_writing(const Hair& h, const std::optional<std::string>& units,
                                   double scale)
{
    if (units)
        return hair::make_length_unit(*units, scale);
    if (!h.units)
        throw hair::InvalidInputException(
            "units: this hair has no length unit (read from a format without one): give units=");
    return *h.units;
}

// Why `h`'s file written in `units` can carry no record of `what` ("" when it can).
std::string write_record_problem(const Hair& h, const hair::LengthUnit& units, bool summary)
{
    if (!h.record.base)
        return h.record.missing.empty()
                   ? "these strands were read, not generated by generate() or key_strands() "
                     "(hairgen writes only what it generates)"
                   : h.record.missing;
    if (!h.source.transform.is_identity())
        return "these strands were transformed since they were generated (hairgen writes them "
               "as generated)";
    if (!h.units || units != *h.units)
        return "units: hairgen writes hair in the head's units (" +
               h.units.value_or(hair::LengthUnit{}).name + "), not in " + units.name;
    if (summary && h.record.keys)
        return "the summary of key strands: hairgen generate --stats summarizes the members";
    return {};
}

} // namespace

void fill_wisp_ids(Hair& h)
{
    const std::size_t n = h.strands.strand_count();
    h.wisp_ids.assign(n, 0);
    for (const WispRange& r : h.strands.wisps)
        if (r.first_strand <= n && r.strand_count <= n - r.first_strand)
            std::fill_n(h.wisp_ids.begin() + r.first_strand, r.strand_count, r.wisp_id);
}

const hair::Head& head_on_style_scalp(const hair::StyleDocument& doc, const hair::Head& head,
                                      std::optional<hair::Head>& storage)
{
    if (doc.scalp.empty() || doc.scalp == head.scalp_triangles())
        return head;
    storage.emplace(head);
    storage->set_scalp(doc.scalp);
    return *storage;
}

py::class_<Hair> bind_generation(py::module_& m)
{
    py::class_<WispRange>(m, "WispRange",
                          "The strands of one wisp in a Hair: strands [first_strand, "
                          "first_strand + strand_count).")
        .def_readonly("id", &WispRange::wisp_id, "The wisp's id in the style.")
        .def_readonly("first_strand", &WispRange::first_strand)
        .def_readonly("strand_count", &WispRange::strand_count)
        .def_readonly("area", &WispRange::area, "Area of the wisp's triangles, head units squared.")
        .def_readonly("area_cm2", &WispRange::area_cm2, "Area of the wisp's triangles, cm^2.")
        .def_readonly("key_length", &WispRange::key_length, "Key strand arc length, head units.")
        .def_property_readonly(
            "colour",
            [](const WispRange& r) {
                return py::make_tuple(r.colour[0], r.colour[1], r.colour[2]);
            },
            "The wisp's linear RGB colour.")
        .def_property_readonly(
            "strands",
            [](const WispRange& r) {
                return py::slice(static_cast<py::ssize_t>(r.first_strand),
                                 static_cast<py::ssize_t>(r.first_strand + r.strand_count), 1);
            },
            "slice(first_strand, first_strand + strand_count), to index per-strand arrays "
            "(hair.lengths[r.strands]).")
        .def("__repr__", [](const WispRange& r) {
            return "<hairstudio.WispRange wisp " + std::to_string(r.wisp_id) + ": strands " +
                   std::to_string(r.first_strand) + ".." +
                   std::to_string(r.first_strand + r.strand_count) + ">";
        });

    py::class_<Hair> hair_class(
        m, "Hair",
        "Generated strands, grouped by wisp in document order (immutable).\n\n"
        "Strand s owns points[strand_offsets[s]:strand_offsets[s + 1]]. Points are float32 xyz in "
        "head units. The array properties are read-only numpy views of the C++ buffers (no "
        "copy); each keeps this Hair alive through its `base`.");
    hair_class
        .def_property_readonly(
            "points",
            [](const py::object& self) {
                return points_view(self, 0, hair_of(self).strands.point_count());
            },
            "All points, (N, 3) float32, head units (read-only view).")
        .def_property_readonly(
            "strand_offsets",
            [](const py::object& self) {
                return vector_view(hair_of(self).strands.strand_offsets, self);
            },
            "(S + 1,) uint32: strand s is points[strand_offsets[s]:strand_offsets[s + 1]] "
            "(read-only view).")
        .def_property_readonly(
            "lengths",
            [](const py::object& self) { return vector_view(hair_of(self).strands.lengths, self); },
            "(S,) float32: each strand's polyline arc length, head units (read-only view).")
        .def_property_readonly(
            "wisp_ids",
            [](const py::object& self) { return vector_view(hair_of(self).wisp_ids, self); },
            "(S,) uint32: the id of each strand's wisp (read-only view).")
        .def(
            "strand",
            [](const py::object& self, py::ssize_t i) {
                const Hair& h = hair_of(self);
                const std::size_t s = strand_index(h, i);
                return points_view(self, h.strands.strand_offsets[s],
                                   h.strands.strand_offsets[s + 1]);
            },
            py::arg("index"), "The points of strand `index`, (n, 3) float32 (read-only view).")
        .def_property_readonly(
            "wisps", [](const Hair& h) { return h.strands.wisps; },
            "Per wisp, in document order, its strand range and sizes (list of WispRange).")
        .def(
            "wisp", [](const Hair& h, std::uint32_t id) { return range_of(h, id); },
            py::arg("wisp_id"), "The WispRange of the wisp with this id; KeyError when absent.")
        .def(
            "wisp_points",
            [](const py::object& self, std::uint32_t id) {
                const Hair& h = hair_of(self);
                const WispRange& r = range_of(h, id);
                return points_view(self, h.strands.strand_offsets[r.first_strand],
                                   h.strands.strand_offsets[r.first_strand + r.strand_count]);
            },
            py::arg("wisp_id"),
            "All points of the wisp with this id, (n, 3) float32 (read-only view).")
        .def_property_readonly("strand_count",
                               [](const Hair& h) { return h.strands.strand_count(); })
        .def_property_readonly("point_count", [](const Hair& h) { return h.strands.point_count(); })
        .def(
            "__len__", [](const Hair& h) { return h.strands.strand_count(); },
            "The number of strands.")
        .def_property_readonly(
            "units",
            [](const Hair& h) {
                return h.units ? std::optional<std::string>(h.units->name) : std::nullopt;
            },
            "The length unit of the coordinates: the head's it was generated on; for read hair "
            "the unit it was read in or converted to (None for a format without one read "
            "without units).")
        .def_property_readonly("cm_per_unit",
                               [](const Hair& h) {
                                   return h.units ? std::optional<double>(h.units->cm_per_unit)
                                                  : std::nullopt;
                               })
        .def_property_readonly(
            "seed", [](const Hair& h) { return h.seed; },
            "The seed it was generated with (the style's, or generate's `seed`); None for read "
            "hair. The statistics of generated hair use it.")
        .def(
            "write",
            [](const Hair& h, const fs::path& path, const std::optional<std::string>& units,
               double scale, const std::optional<bool>& provenance, const std::string& obj_lines,
               const std::string& usd_wisp_groups) {
                const hair::LengthUnit u = units_for_writing(h, units, scale);
                hair::hair_format_from_path(path.string()); // the extension first
                hair::HairExportOptions layout;
                layout.obj_lines = hair::parse_obj_lines(obj_lines, "Hair.write: obj_lines");
                layout.usd_wisp_groups =
                    hair::parse_usd_wisp_groups(usd_wisp_groups, "Hair.write: usd_wisp_groups");
                std::optional<hair::Provenance> record;
                if (want_record(provenance, write_record_problem(h, u, false), "Hair.write"))
                    record = generate_output_record(*h.record.base,
                                                    h.record.keys ? hair::OutputKind::Keys
                                                                  : hair::OutputKind::Hair,
                                                    path, layout);
                py::gil_scoped_release release;
                hair::write_hair(h.strands, u, path.string(), record ? &*record : nullptr, layout);
            },
            py::arg("path"), py::arg("units") = py::none(), py::arg("scale") = 1.0,
            py::arg("provenance") = py::none(), py::arg("obj_lines") = "segments",
            py::arg("usd_wisp_groups") = "prims",
            "Writes the strands as .hair (Cem Yuksel's HAIR), .obj (polylines) or .usda (USD "
            "BasisCurves), by extension. `units` (default: the head's; \"unitless\" takes "
            "`scale`, cm per unit) sets USD's metersPerUnit.\n\n"
            "obj_lines: \"segments\" (default: one two-vertex 'l' per segment, what Blender and "
            "MeshLab read whole) or \"polylines\" (one 'l' per strand), as hairgen generate's "
            "--obj-lines. usd_wisp_groups: \"prims\" (default: one BasisCurves prim per wisp) or "
            "\"primvar\" (one prim, each curve's wisp id in primvars:groom_group_id), as "
            "--usd-wisp-groups. Each applies to its format only.\n\n"
            "provenance: None (default) writes the record `hairgen generate` writes with this "
            "file (in the OBJ's comment, the USDA's metadata, beside a HAIR file in its sidecar) "
            "whenever one can be made: strands from generate() or key_strands() of a style "
            "loaded from a file and unedited since, on a head loaded from a file with its own "
            "scalp, not transformed, in the head's units; `hairgen reproduce` then writes the "
            "same bytes. Otherwise the file has no record. True: a record, or InvalidInputError "
            "saying why there can be none. False: no record.\n\nRaises InvalidInputError for "
            "another extension or layout, IOError when writing fails.")
        .def(
            "write_summary",
            [](const Hair& h, const fs::path& path, const std::optional<bool>& provenance) {
                std::optional<hair::Provenance> record;
                const hair::LengthUnit u = h.units.value_or(hair::LengthUnit{});
                std::string ext = path.extension().string();
                for (char& ch : ext)
                    ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
                // Another extension: write_summary says so.
                if ((ext == ".json" || ext == ".csv") &&
                    want_record(provenance, write_record_problem(h, u, true), "Hair.write_summary"))
                    record =
                        generate_output_record(*h.record.base, hair::OutputKind::Summary, path);
                const hair::LengthUnit& units = known_units(h, "Hair.write_summary");
                py::gil_scoped_release release;
                hair::write_summary(h.strands, units, path.string(), record ? &*record : nullptr);
            },
            py::arg("path"), py::arg("provenance") = py::none(),
            "Writes the per-wisp summary as .json or .csv (as `hairgen generate --stats`; lengths "
            "in cm, so the strands need a known unit), with its record (in the JSON's "
            "\"provenance\" object, beside a CSV in its sidecar) under "
            "the rule of write's `provenance`.")
        .def(
            "summary",
            [](const Hair& h) {
                const hair::LengthUnit& u = known_units(h, "Hair.summary");
                py::list rows;
                for (const hair::WispSummary& s : hair::summarize(h.strands))
                {
                    py::dict d;
                    d["id"] = s.wisp_id;
                    d["first_strand"] = s.first_strand;
                    d["strand_count"] = s.strand_count;
                    d["area_cm2"] = s.area_cm2;
                    d["achieved_density"] = s.achieved_density;
                    d["key_length_cm"] = hair::to_cm(s.key_length, u);
                    d["length_mean_cm"] = hair::to_cm(s.length_mean, u);
                    d["length_sd_cm"] = hair::to_cm(s.length_sd, u);
                    d["length_min_cm"] = hair::to_cm(s.length_min, u);
                    d["length_max_cm"] = hair::to_cm(s.length_max, u);
                    rows.append(d);
                }
                return rows;
            },
            "Per-wisp statistics (libhair's summarize), one dict per wisp in document order with "
            "the keys of the JSON summary: id, first_strand, strand_count, area_cm2, "
            "achieved_density (strands / cm^2), key_length_cm, length_mean_cm, length_sd_cm "
            "(population), length_min_cm, length_max_cm (cm, whatever the head's unit).\n\n"
            "Raises InvalidInputError for strands of no known unit.")
        .def("__repr__", [](const Hair& h) {
            return "<hairstudio.Hair: " + std::to_string(h.strands.wisps.size()) + " wisps, " +
                   std::to_string(h.strands.strand_count()) + " strands, " +
                   std::to_string(h.strands.point_count()) + " points, units " +
                   (h.units ? h.units->name : std::string("none")) + ">";
        });

    m.def(
        "generate",
        [](const Style& style, const hair::Head& head, int threads,
           std::optional<std::uint64_t> seed, double fraction,
           std::optional<std::uint64_t> memory_budget) {
            const hair::GenerationOptions options =
                generation_options(threads, seed, fraction, memory_budget);
            return run(
                style, head, seed, fraction,
                generation_record(style, head, seed, fraction, threads),
                [&](const hair::StyleDocument& doc, const hair::Head& on, hair::HairStrands& out) {
                    hair::generate_style(doc, on, out, options);
                });
        },
        py::arg("style"), py::arg("head"), py::arg("threads") = 0, py::arg("seed") = py::none(),
        py::arg("fraction") = 1.0, py::arg("memory_budget") = py::none(),
        "Generates every wisp's member strands (the GIL is released meanwhile).\n\n"
        "threads: worker threads, 0 = all; the result is bit-identical for any count.\n"
        "seed: used instead of the style's seed when given.\n"
        "fraction: in (0, 1]; keeps the first ceil(fraction * count) strands of each wisp, "
        "exactly a prefix of the full generation.\n"
        "memory_budget: bytes (default 4 GiB); a generation estimated to need more is refused "
        "before anything is allocated (InvalidInputError giving the estimate).\n\n"
        "The style is validated against the head first (DocumentError); a wisp that does not "
        "fit raises InvalidInputError naming it.");
    m.def(
        "generate_wisp",
        [](const Style& style, std::uint32_t wisp_id, const hair::Head& head, int threads,
           std::optional<std::uint64_t> seed, double fraction,
           std::optional<std::uint64_t> memory_budget) {
            const hair::GenerationOptions options =
                generation_options(threads, seed, fraction, memory_budget);
            GenerationRecord none;
            none.missing = "generate_wisp's strands: hairgen generates whole styles";
            return run(
                style, head, seed, fraction, std::move(none),
                [&](const hair::StyleDocument& doc, const hair::Head& on, hair::HairStrands& out) {
                    hair::generate_wisp(doc, wisp_id, on, out, options);
                });
        },
        py::arg("style"), py::arg("wisp_id"), py::arg("head"), py::arg("threads") = 0,
        py::arg("seed") = py::none(), py::arg("fraction") = 1.0,
        py::arg("memory_budget") = py::none(),
        "Generates only the wisp with this id: the same strands it has in generate().");
    m.def(
        "key_strands",
        [](const Style& style, const hair::Head& head) {
            GenerationRecord record = generation_record(style, head, std::nullopt, 1.0, 0);
            record.keys = true;
            std::unique_ptr<Hair> keys =
                run(style, head, std::nullopt, 1.0, std::move(record),
                    [](const hair::StyleDocument& doc, const hair::Head& on,
                       hair::HairStrands& out) { hair::key_strands(doc, on, out); });
            // Key strands are drawn from no seed.
            keys->seed.reset();
            keys->source.seed.reset();
            keys->source.preview.reset();
            return keys;
        },
        py::arg("style"), py::arg("head"),
        "One strand per wisp: its key strand sampled exactly like its members.");

    return hair_class;
}

} // namespace hairpy
