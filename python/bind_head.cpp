// hairstudio.Head and the paths of the data folder.

#include "bindings.h"

#include <filesystem>
#include <limits>
#include <optional>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <dlfcn.h>

#include "hair/base/data_folder.h"
#include "hair/base/errors.h"
#include "hair/head/head.h"

namespace hairpy {

namespace fs = std::filesystem;

fs::path data_dir()
{
    // Found from this module's own file, not from the interpreter's executable: dladdr of an
    // object of the module names the shared object that holds it.
    static const char anchor = 0;
    Dl_info info{};
    if (::dladdr(&anchor, &info) == 0 || !info.dli_fname || !*info.dli_fname)
        return hair::data_folder();
    return hair::data_folder_for(info.dli_fname);
}

namespace {

fs::path demo_style_path(const std::string& name)
{
    const fs::path styles = data_dir() / "styles";
    const fs::path path = styles / (name + ".json");
    std::error_code ec;
    if (name.empty() || name.find('/') != std::string::npos || !fs::is_regular_file(path, ec))
    {
        std::string known;
        for (const fs::directory_entry& e : fs::directory_iterator(styles, ec))
            if (e.path().extension() == ".json")
                known += (known.empty() ? "" : ", ") + e.path().stem().string();
        throw hair::InvalidInputException("demo style \"" + name + "\": no such style in " +
                                          styles.string() + " (there are: " + known + ")");
    }
    return path;
}

// (n, 3) array of `T` from any array-like, or InvalidInputError naming `what`.
template <class T>
py::array_t<T, py::array::c_style | py::array::forcecast> n_by_3(const py::object& values,
                                                                 const char* what)
{
    auto a = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(values);
    if (!a || a.ndim() != 2 || a.shape(1) != 3)
        throw hair::InvalidInputException(std::string("head mesh: ") + what +
                                          " must be an array of shape (n, 3)");
    return a;
}

} // namespace

void bind_head(py::module_& m)
{
    m.def("data_dir", &data_dir,
          "The data folder: $HAIR_STUDIO_DATA if set, else share/hairstudio/data in the nearest "
          "folder above this module's file that has one (the build tree's or the installation's)."
          "\n\nRaises IOError when HAIR_STUDIO_DATA is not a folder or no data folder is found.");
    m.def(
        "default_head_path", [] { return data_dir() / "mannequin_head.obj"; },
        "Path of the built-in mannequin head (OBJ, centimetres, Y up, face +Z), whose scalp "
        "sidecar mannequin_head.scalp.txt lies beside it.");
    m.def("demo_style_path", &demo_style_path, py::arg("name") = "smooth_medium",
          "Path of a demo style of the data folder by name: \"smooth_medium\" or "
          "\"curly_short\".\n\nRaises InvalidInputError for a name that is not there.");

    py::class_<hair::Head, std::shared_ptr<hair::Head>>(
        m, "Head",
        "A head mesh in its own length units, with its scalp triangles (immutable).\n\n"
        "Heads are Y-up with the face towards +Z. Coordinates are in head units; areas in head "
        "units squared unless the name says cm2. Array properties are read-only views of the "
        "head's own buffers.")
        .def(py::init([](const py::object& vertices, const py::object& triangles,
                         const std::string& units, double scale,
                         std::optional<std::vector<std::uint32_t>> scalp) {
                 const auto v = n_by_3<double>(vertices, "vertices");
                 const auto t = n_by_3<std::int64_t>(triangles, "triangles");
                 hair::TriangleMesh mesh;
                 mesh.positions.resize(static_cast<std::size_t>(v.shape(0)));
                 for (py::ssize_t i = 0; i < v.shape(0); ++i)
                     mesh.positions[static_cast<std::size_t>(i)] = {v.at(i, 0), v.at(i, 1),
                                                                    v.at(i, 2)};
                 mesh.triangles.resize(static_cast<std::size_t>(t.shape(0)));
                 for (py::ssize_t i = 0; i < t.shape(0); ++i)
                     for (py::ssize_t k = 0; k < 3; ++k)
                     {
                         const std::int64_t index = t.at(i, k);
                         if (index < 0 || index > std::numeric_limits<std::uint32_t>::max())
                             throw hair::InvalidInputException(
                                 "head mesh: triangle " + std::to_string(i) + " refers to vertex " +
                                 std::to_string(index) + ", out of range (" +
                                 std::to_string(v.shape(0)) + " vertices)");
                         mesh.triangles[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] =
                             static_cast<std::uint32_t>(index);
                     }
                 return std::make_shared<hair::Head>(std::move(mesh),
                                                     hair::make_length_unit(units, scale),
                                                     scalp.value_or(std::vector<std::uint32_t>{}));
             }),
             py::arg("vertices"), py::arg("triangles"), py::arg("units") = "cm",
             py::arg("scale") = 1.0, py::arg("scalp") = py::none(),
             "A head from arrays: vertices (n, 3) in head units, triangles (m, 3) vertex indices "
             "(counter-clockwise seen from outside), units \"mm\", \"cm\", \"dm\", \"m\" or "
             "\"unitless\" (then `scale` is cm per unit), scalp triangle indices (None: libhair's "
             "default scalp rule).\n\nRaises InvalidInputError for a mesh or scalp libhair "
             "refuses.")
        .def_static(
            "load",
            [](const fs::path& path, const std::string& units, double scale,
               const std::optional<fs::path>& scalp) {
                std::optional<std::string> scalp_file;
                if (scalp)
                    scalp_file = scalp->string();
                return std::make_shared<hair::Head>(hair::Head::load(
                    path.string(), hair::make_length_unit(units, scale), scalp_file));
            },
            py::arg("path"), py::arg("units") = "cm", py::arg("scale") = 1.0,
            py::arg("scalp") = py::none(),
            "Loads a head file (OBJ, PLY, STL, OFF).\n\n"
            "units: \"mm\", \"cm\", \"dm\", \"m\" or \"unitless\" (then `scale` is cm per unit).\n"
            "scalp: a scalp file (triangle indices, or file vertex indices when its name ends in "
            "_vertices.txt); None: the sidecar <stem>.scalp.txt or <stem>_scalp_vertices.txt "
            "beside the mesh, else libhair's default scalp rule.\n\n"
            "Raises IOError / MeshError for a file that cannot be read or is no usable mesh, "
            "InvalidInputError for unknown units.")
        .def_property_readonly("vertex_count",
                               [](const hair::Head& h) { return h.mesh().vertex_count(); })
        .def_property_readonly("triangle_count",
                               [](const hair::Head& h) { return h.mesh().triangle_count(); })
        .def_property_readonly(
            "vertices",
            [](py::object self) {
                const hair::Head& h = self.cast<const hair::Head&>();
                static_assert(sizeof(glm::dvec3) == 3 * sizeof(double));
                return readonly_view(reinterpret_cast<const double*>(h.mesh().positions.data()),
                                     {static_cast<py::ssize_t>(h.mesh().vertex_count()), 3},
                                     {sizeof(glm::dvec3), sizeof(double)}, self);
            },
            "Vertex positions, (n, 3) float64, head units (read-only view).")
        .def_property_readonly(
            "triangles",
            [](py::object self) {
                const hair::Head& h = self.cast<const hair::Head&>();
                static_assert(sizeof(hair::Triangle) == 3 * sizeof(std::uint32_t));
                return readonly_view(
                    reinterpret_cast<const std::uint32_t*>(h.mesh().triangles.data()),
                    {static_cast<py::ssize_t>(h.mesh().triangle_count()), 3},
                    {sizeof(hair::Triangle), sizeof(std::uint32_t)}, self);
            },
            "Triangles, (m, 3) uint32 vertex indices, counter-clockwise seen from outside "
            "(read-only view).")
        .def_property_readonly(
            "vertex_normals",
            [](py::object self) {
                const hair::Head& h = self.cast<const hair::Head&>();
                return readonly_view(reinterpret_cast<const double*>(h.vertex_normals().data()),
                                     {static_cast<py::ssize_t>(h.vertex_normals().size()), 3},
                                     {sizeof(glm::dvec3), sizeof(double)}, self);
            },
            "Area-weighted unit vertex normals, (n, 3) float64 (read-only view).")
        .def_property_readonly(
            "triangle_areas",
            [](py::object self) {
                const hair::Head& h = self.cast<const hair::Head&>();
                return readonly_view(h.triangle_areas().data(),
                                     {static_cast<py::ssize_t>(h.triangle_areas().size())},
                                     {sizeof(double)}, self);
            },
            "Area of each triangle, (m,) float64, head units squared (read-only view).")
        .def_property_readonly(
            "scalp_triangles",
            [](py::object self) {
                const hair::Head& h = self.cast<const hair::Head&>();
                return readonly_view(h.scalp_triangles().data(),
                                     {static_cast<py::ssize_t>(h.scalp_triangles().size())},
                                     {sizeof(std::uint32_t)}, self);
            },
            "Sorted, unique scalp triangle indices, (k,) uint32 (read-only view).")
        .def_property_readonly("scalp_triangle_count",
                               [](const hair::Head& h) { return h.scalp_triangles().size(); })
        .def_property_readonly("scalp_area", &hair::Head::scalp_area,
                               "Scalp area in head units squared.")
        .def_property_readonly("scalp_area_cm2", &hair::Head::scalp_area_cm2,
                               "Scalp area in square centimetres.")
        .def_property_readonly(
            "units", [](const hair::Head& h) { return h.units().name; },
            "Length unit name: \"mm\", \"cm\", \"dm\", \"m\" or \"unitless\".")
        .def_property_readonly(
            "cm_per_unit", [](const hair::Head& h) { return h.units().cm_per_unit; },
            "Centimetres per head unit.")
        .def_property_readonly(
            "source_path", [](const hair::Head& h) { return h.source_path(); },
            "The file it was loaded from (empty for a head made from arrays).")
        .def_property_readonly(
            "content_hash", [](const hair::Head& h) { return h.content_hash(); },
            "SHA-256 of the file's bytes, 64 hex digits (empty for a head made from arrays).")
        .def("__repr__", [](const hair::Head& h) {
            return "<hairstudio.Head " +
                   (h.source_path().empty() ? std::string("(from arrays)") : h.source_path()) +
                   ": " + std::to_string(h.mesh().vertex_count()) + " vertices, " +
                   std::to_string(h.mesh().triangle_count()) + " triangles, " +
                   std::to_string(h.scalp_triangles().size()) + " scalp triangles, units " +
                   h.units().name + ">";
        });
}

} // namespace hairpy
