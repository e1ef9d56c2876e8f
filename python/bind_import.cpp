// Real hair in: hairstudio.read_hair (hair/io/hair_import.h) and its result, ImportedHair (a Hair
// with what the reader says about the file); similarity transforms and Hair.transformed
// (hair/io/hair_transform.h), to align hair from elsewhere with a head.

#include "bindings.h"

#include <array>
#include <filesystem>
#include <optional>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "hair/base/errors.h"
#include "hair/io/hair_import.h"
#include "hair/io/hair_transform.h"
#include "hair/head/head.h"
#include "hair/base/units.h"

namespace hairpy {

namespace fs = std::filesystem;

namespace {

using hair::SimilarityTransform;

SimilarityTransform make_transform(double scale, const std::array<double, 4>& rotation,
                                   const std::array<double, 3>& translation)
{
    SimilarityTransform t;
    t.scale = scale;
    t.rotation = glm::dquat(rotation[0], rotation[1], rotation[2], rotation[3]);
    t.translation = glm::dvec3(translation[0], translation[1], translation[2]);
    hair::check_similarity(t);
    return t;
}

std::unique_ptr<Hair> copy_of(const Hair& h)
{
    if (const auto* imported = dynamic_cast<const ImportedHair*>(&h))
        return std::make_unique<ImportedHair>(*imported);
    return std::make_unique<Hair>(h);
}

} // namespace

hair::LengthUnit unit_of(const py::object& units, double scale, const char* what)
{
    if (py::isinstance<hair::Head>(units))
        return units.cast<const hair::Head&>().units();
    if (py::isinstance<py::str>(units))
        return hair::make_length_unit(units.cast<std::string>(), scale);
    throw py::type_error(std::string(what) +
                         ": expected a unit name (\"mm\", \"cm\", \"dm\", \"m\", \"unitless\") "
                         "or a Head");
}

void bind_import(py::module_& m, py::class_<Hair>& hair_class)
{
    py::class_<SimilarityTransform>(
        m, "SimilarityTransform",
        "p' = scale * rotation * p + translation: aligns hair from elsewhere with a head. "
        "rotation is a unit quaternion (w, x, y, z); translation is in the units of the result. "
        "a @ b is `b` first, then `a`.")
        .def(py::init(&make_transform), py::arg("scale") = 1.0,
             py::arg("rotation") = std::array<double, 4>{1.0, 0.0, 0.0, 0.0},
             py::arg("translation") = std::array<double, 3>{0.0, 0.0, 0.0},
             "Raises InvalidInputError for a scale that is not finite and > 0, a rotation whose "
             "norm is more than 1e-9 away from 1, or a non-finite translation.")
        .def_readonly("scale", &SimilarityTransform::scale)
        .def_property_readonly(
            "rotation",
            [](const SimilarityTransform& t) {
                return py::make_tuple(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z);
            },
            "(w, x, y, z)")
        .def_property_readonly("translation",
                               [](const SimilarityTransform& t) {
                                   return py::make_tuple(t.translation.x, t.translation.y,
                                                         t.translation.z);
                               })
        .def_property_readonly("is_identity", &SimilarityTransform::is_identity)
        .def("__matmul__", &hair::compose, py::arg("first"),
             "self @ first: `first`, then self (libhair's compose).")
        .def("__repr__", [](const SimilarityTransform& t) {
            return "<hairstudio.SimilarityTransform scale " + std::to_string(t.scale) +
                   ", rotation (" + std::to_string(t.rotation.w) + ", " +
                   std::to_string(t.rotation.x) + ", " + std::to_string(t.rotation.y) + ", " +
                   std::to_string(t.rotation.z) + "), translation (" +
                   std::to_string(t.translation.x) + ", " + std::to_string(t.translation.y) + ", " +
                   std::to_string(t.translation.z) + ")>";
        });
    m.def(
        "unit_conversion",
        [](const py::object& from, const py::object& to, double from_scale, double to_scale) {
            return hair::unit_conversion(unit_of(from, from_scale, "from_units"),
                                         unit_of(to, to_scale, "to_units"));
        },
        py::arg("from_units"), py::arg("to_units"), py::arg("from_scale") = 1.0,
        py::arg("to_scale") = 1.0,
        "The SimilarityTransform that converts lengths in one unit into another (a name, with "
        "its scale in cm per unit for \"unitless\", or a Head).");

    py::class_<ImportedHair, Hair>(
        m, "ImportedHair",
        "Hair read from a file (read_hair): a Hair (the same read-only views: points, "
        "strand_offsets, lengths, wisp_ids, wisps) with what the reader says about the file. One "
        "wisp range per group where the format has groups (OBJ o/g, USD BasisCurves prims), else "
        "one for the whole file; a range's area, area_cm2 and key_length are 0.")
        .def_property_readonly(
            "format", [](const ImportedHair& h) { return hair::hair_file_format_name(h.format); },
            "\"HAIR\", \"USC-HairSalon data\", \"TressFX\", \"OBJ\" or \"USDA\".")
        .def_property_readonly(
            "path", [](const ImportedHair& h) { return h.source.path; }, "The file, as given.")
        .def_property_readonly(
            "sha256", [](const ImportedHair& h) { return h.source.sha256; },
            "SHA-256 of the file's bytes.")
        .def_readonly("group_names", &ImportedHair::group_names,
                      "Per wisp range: the OBJ group name, the USD prim path, or \"\" for formats "
                      "without groups.")
        .def_property_readonly(
            "point_colours",
            [](const py::object& self) {
                const ImportedHair& h = self.cast<const ImportedHair&>();
                const std::vector<float>& c = h.point_colours;
                return readonly_view(c.data(), {static_cast<py::ssize_t>(c.size() / 3), 3},
                                     {3 * sizeof(float), sizeof(float)}, self);
            },
            "(N, 3) float32 RGB per point where the file has per-point colours (HAIR's colour "
            "array), else (0, 3) (read-only view).")
        .def_readonly("up_axis", &ImportedHair::up_axis, "USD upAxis where authored, else \"\".")
        .def_readonly("info", &ImportedHair::info, "HAIR's info field, else \"\".")
        .def_readonly("file_strands", &ImportedHair::file_strands,
                      "Strands stored in the file, dropped ones included.")
        .def_readonly("dropped_strands", &ImportedHair::dropped_strands,
                      "Strands of fewer than 2 points that were dropped.")
        .def_readonly("notes", &ImportedHair::notes, "What was read but not used, in plain words.")
        .def("__repr__", [](const ImportedHair& h) {
            return "<hairstudio.ImportedHair " +
                   std::string(hair::hair_file_format_name(h.format)) + " " + h.source.path + ": " +
                   std::to_string(h.strands.wisps.size()) + " groups, " +
                   std::to_string(h.strands.strand_count()) + " strands, " +
                   std::to_string(h.strands.point_count()) + " points, units " +
                   (h.units ? h.units->name : std::string("none")) + ">";
        });

    m.def(
        "read_hair",
        [](const fs::path& path, const std::optional<std::string>& units, double scale,
           const py::object& target_units, double target_scale,
           const std::optional<SimilarityTransform>& transform, bool keep_single_points,
           std::uint64_t max_points) {
            hair::HairImportOptions options;
            options.keep_single_point_strands = keep_single_points;
            options.max_points = max_points;
            if (units)
                options.file_units = hair::make_length_unit(*units, scale);
            if (!target_units.is_none())
                options.target_units = unit_of(target_units, target_scale, "target_units");
            if (transform)
                options.transform = *transform;
            auto out = std::make_unique<ImportedHair>();
            {
                py::gil_scoped_release release;
                hair::ImportedHair read = hair::read_hair(path.string(), options);
                out->strands = std::move(read.strands);
                out->units = read.units;
                out->format = read.format;
                out->group_names = std::move(read.group_names);
                out->point_colours = std::move(read.point_colours);
                out->up_axis = std::move(read.up_axis);
                out->info = std::move(read.info);
                out->file_strands = read.file_strands;
                out->dropped_strands = read.dropped_strands;
                out->notes = std::move(read.notes);
                fill_wisp_ids(*out);
                hair::ComparedSource& src = out->source;
                src.kind = "hair";
                src.path = path.string();
                src.sha256 = hair::sha256_file(path.string());
                src.format = hair::hair_file_format_name(read.format);
                src.file_units = options.file_units;
                src.transform = options.transform;
                out->read_as_hairgen = !options.keep_single_point_strands;
            }
            return out;
        },
        py::arg("path"), py::arg("units") = py::none(), py::arg("scale") = 1.0,
        py::arg("target_units") = py::none(), py::arg("target_scale") = 1.0,
        py::arg("transform") = py::none(), py::arg("keep_single_points") = false,
        py::arg("max_points") = 500'000'000,
        "Reads captured or exported hair: HAIR (.hair), USC-HairSalon (.data), TressFX 3 or 4 "
        "(.tfx), OBJ polylines (.obj), USD ASCII BasisCurves (.usda, text .usd), by extension "
        "(docs/hair-formats.md). Returns an ImportedHair.\n\n"
        "units: the file's unit (with `scale`, cm per unit, for \"unitless\"); default: USD's "
        "metersPerUnit, none for the other formats. target_units: convert to this unit (a name "
        "with target_scale, or a Head: its units), e.g. the head's. transform: a "
        "SimilarityTransform applied after the conversion, in the result's unit. Strands of "
        "fewer than 2 points are dropped unless keep_single_points (1-point ones kept). "
        "max_points: refuse a file with more points.\n\n"
        "Raises InvalidInputError for an unknown extension or bad options, IOError naming the "
        "file (and the byte, line, strand or prim) when it cannot be read or is broken.");
    m.def(
        "hair_file_format",
        [](const fs::path& path) {
            return hair::hair_file_format_name(hair::hair_file_format_from_path(path.string()));
        },
        py::arg("path"),
        "The format read_hair reads `path` in, by its extension (\"HAIR\", \"OBJ\", ...).\n\n"
        "Raises InvalidInputError for another extension.");

    hair_class.def_property_readonly(
        "source", [](const Hair& h) { return &h.source; },
        py::return_value_policy::reference_internal,
        "Where the strands came from (a ComparedSource, what compare's JSON records): a style "
        "file (with the seed and preview) or a hair file (with its format and unit), and the "
        "transforms applied since.");
    hair_class.def(
        "transformed",
        [](const Hair& h, const SimilarityTransform& t) {
            std::unique_ptr<Hair> out = copy_of(h);
            {
                py::gil_scoped_release release;
                hair::transform_strands(out->strands, t);
            }
            out->source.transform = hair::compose(t, out->source.transform);
            return out;
        },
        py::arg("transform"),
        "A copy with `transform` applied to every point (in double, rounded once to float32) and "
        "the lengths recomputed; each wisp's key_length scales with it, area with its square "
        "(area_cm2 is kept). Its units are this hair's: a transform aligns, it does not change "
        "the unit (read_hair's target_units does). Same class as this one.\n\nRaises "
        "InvalidInputError for a bad transform or a point that does not stay finite in float32.");
}

} // namespace hairpy
