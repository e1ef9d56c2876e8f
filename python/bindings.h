#pragma once

// Shared declarations of the hairstudio Python module: the objects Python holds and the bind_*
// functions that module.cpp calls in order, one per file. A binding of another libhair header
// (e.g. the hair statistics, later) is one more bind_*.cpp with its bind_* function declared here
// and called from module.cpp. Errors found here are thrown as libhair's own exception types,
// so that they reach Python through the same translator (bind_errors.cpp).

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "libhair/hair_strands.h"
#include "libhair/style_document.h"
#include "libhair/units.h"

namespace hairpy {

namespace py = pybind11;

//! A style document as Python holds it (shared by the Style object and every Wisp / WispParams
//! proxy taken from it), with the file it came from so that its relative head path resolves.
struct Style
{
    hair::StyleDocument doc;
    std::string source_path; //!< empty for a parsed or new document
};

//! A generation result. Immutable once made: the numpy arrays handed out view these buffers and
//! keep this object alive through their `base`.
struct Hair
{
    hair::HairStrands strands;
    hair::LengthUnit units;                //!< the head's units (for writing)
    std::vector<std::uint32_t> wisp_ids;   //!< per strand: the id of its wisp
};

//! The data folder (default head, demo styles): $HAIR_STUDIO_DATA if set, else the repository's
//! data/ this module was built from (as hairgen).
std::filesystem::path data_dir();

//! Exception classes and the translator of libhair's typed exceptions (bind_errors.cpp).
void bind_errors(py::module_& m);
//! Head, data paths (bind_head.cpp).
void bind_head(py::module_& m);
//! Style, WispList, Wisp, WispParams (bind_style.cpp).
void bind_style(py::module_& m);
//! Hair, WispRange, generate, generate_wisp, key_strands (bind_generation.cpp). Returns the Hair
//! class so that later bindings (statistics) can add methods to it.
py::class_<Hair> bind_generation(py::module_& m);

//! A read-only numpy array over `data` (no copy) that keeps `owner` alive through its base.
template <class T>
py::array readonly_view(const T* data, std::vector<py::ssize_t> shape,
                        std::vector<py::ssize_t> strides, py::handle owner)
{
    py::array a(py::dtype::of<T>(), std::move(shape), std::move(strides), data, owner);
    a.attr("setflags")(py::arg("write") = false);
    return a;
}

//! A read-only numpy copy of `values` (for data that may change under a view).
template <class T> py::array readonly_copy(const std::vector<T>& values)
{
    py::array_t<T> a(static_cast<py::ssize_t>(values.size()));
    std::copy(values.begin(), values.end(), a.mutable_data());
    a.attr("setflags")(py::arg("write") = false);
    return a;
}

} // namespace hairpy
