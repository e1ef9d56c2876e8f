#pragma once

// Shared declarations of the hairstudio Python module: the objects Python holds and the bind_*
// functions that module.cpp calls in order, one per file. A binding of another libhair header is
// one more bind_*.cpp with its bind_* function declared here and called from module.cpp. Errors
// found here are thrown as libhair's own exception types, so that they reach Python through the
// same translator (bind_errors.cpp).

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "hair/analysis/comparison_export.h"
#include "hair/io/hair_import.h"
#include "hair/generation/hair_strands.h"
#include "hair/head/head.h"
#include "hair/experiments/provenance.h"
#include "hair/style/style_document.h"
#include "hair/base/units.h"

namespace hairpy {

namespace py = pybind11;

//! A style document as Python holds it (shared by the Style object and every Wisp / WispParams
//! proxy taken from it), with the file it came from so that its relative head path resolves.
struct Style
{
    hair::StyleDocument doc;
    std::string source_path; //!< empty for a parsed or new document
    //! The document as loaded from source_path and that file's SHA-256 (null / empty for a
    //! parsed or new document): while `doc` equals it, the file describes `doc` (provenance and
    //! comparison records name the file).
    std::shared_ptr<const hair::StyleDocument> loaded;
    std::string loaded_sha256;

    //! Whether `doc` is still the document of the file source_path.
    bool is_file_document() const { return loaded && *loaded == doc; }
};

//! The provenance record that `hairgen generate` would give strands generated from a style on a
//! head (records.cpp), without its output (kind, format, command): or why there can be none.
struct GenerationRecord
{
    std::optional<hair::Provenance> base;
    std::string missing; //!< why there is no record ("" when there is one)
    bool keys{false};    //!< key strands (hairgen generate --keys), not members
};

//! Strands as Python holds them: a generation result, or hair read from a file (ImportedHair).
//! Immutable once made: the numpy arrays handed out view these buffers and keep this object alive
//! through their `base`.
struct Hair
{
    Hair() = default;
    Hair(const Hair&) = default;
    Hair(Hair&&) = default;
    Hair& operator=(const Hair&) = default;
    Hair& operator=(Hair&&) = default;
    //! Polymorphic, so that pybind11 hands an ImportedHair to Python as one.
    virtual ~Hair() = default;

    hair::HairStrands strands;
    //! Generated: the head's units. Read: the unit of the coordinates (ImportedHair::units),
    //! nothing for a format without one read without units.
    std::optional<hair::LengthUnit> units;
    std::vector<std::uint32_t> wisp_ids; //!< per strand: the id of its wisp (range)
    //! Generated: the seed it was generated with (the style's, or generate's `seed`), which the
    //! statistics of generated hair need. Nothing for read hair.
    std::optional<std::uint64_t> seed;
    //! Where the strands came from, as `hairgen compare` records its inputs: kind "style" (path,
    //! SHA-256 of the style file when the style is the file's, seed, preview) or "hair" (path,
    //! SHA-256, format, file unit), and every transform applied since.
    hair::ComparedSource source;
    //! The record of the generation these strands are, as `hairgen generate` made them (the
    //! style file, the head file, seeds, fraction, threads); none for read hair, generate_wisp's
    //! strands, or a style or head a record cannot name. Hair.transformed keeps it for compare
    //! (source.transform says what moved); files of moved strands carry none.
    GenerationRecord record;
    //! Read hair: whether hairgen reads the file into the same strands (false when
    //! keep_single_points kept what hairgen drops).
    bool read_as_hairgen{true};
};

//! Hair read from a file (hs.read_hair): the strands and what libhair's reader says about them.
struct ImportedHair : Hair
{
    hair::HairFileFormat format{hair::HairFileFormat::Hair};
    std::vector<std::string> group_names;
    std::vector<float> point_colours;
    std::string up_axis;
    std::string info;
    std::uint64_t file_strands{0};
    std::uint64_t dropped_strands{0};
    std::vector<std::string> notes;
};

//! Fills `h.wisp_ids` from `h.strands.wisps`.
void fill_wisp_ids(Hair& h);

//! The head that a style's strands are generated and measured on: `head` itself, or, when the
//! style has its own scalp that differs from the head's, a copy of it made in `storage` with that
//! scalp (as hairgen sets it up).
const hair::Head& head_on_style_scalp(const hair::StyleDocument& doc, const hair::Head& head,
                                      std::optional<hair::Head>& storage);

//! Why a provenance record cannot name `style` ("" when it can): not loaded from a file, or
//! edited since (records.cpp).
std::string style_record_problem(const Style& style);
//! Why a provenance record cannot name `head` ("" when it can): not loaded from a file, or its
//! scalp is not the one its file gives without a scalp file (hairgen without --scalp).
std::string head_record_problem(const hair::Head& head);
//! The record base of generating `style` on `head` with generate's options (seed = its `seed`
//! argument: the override, or none), or why there is none.
GenerationRecord generation_record(const Style& style, const hair::Head& head,
                                   std::optional<std::uint64_t> seed, double fraction, int threads);
//! The record `hairgen generate` writes for one output at `out` of kind Hair, Keys or Summary
//! (the format from the extension; the command names --out, --keys or --stats as hairgen's, and
//! for an OBJ or USDA output its `layout` option, --obj-lines or --usd-wisp-groups).
hair::Provenance generate_output_record(const hair::Provenance& base, hair::OutputKind kind,
                                        const std::filesystem::path& out,
                                        const hair::HairExportOptions& layout = {});
//! The record `hairgen stats --style S --head H --units U [--scale C] --out OUT --bins B
//! [--seed N] --threads T` writes, from the base of the generation it measured.
hair::Provenance stats_output_record(const hair::Provenance& base,
                                     const hair::StatisticsSettings& settings,
                                     const std::filesystem::path& out);
//! "auto" (None: a record when one can be made), true (a record, else InvalidInputError saying
//! why not) or false (none): the `provenance` argument of the writers. Returns whether to write
//! one; throws when true was asked and `missing` says why there can be none.
bool want_record(const std::optional<bool>& provenance, const std::string& missing,
                 const std::string& what);

//! The data folder (default head, demo styles): hair::data_folder_for() of this module's own
//! shared object ($HAIR_STUDIO_DATA if set, else the build tree's or the installation's).
std::filesystem::path data_dir();

//! Exception classes and the translator of libhair's typed exceptions (bind_errors.cpp).
void bind_errors(py::module_& m);
//! Head, data paths (bind_head.cpp).
void bind_head(py::module_& m);
//! Style, WispList, Wisp, WispParams (bind_style.cpp).
void bind_style(py::module_& m);
//! Hair, WispRange, generate, generate_wisp, key_strands (bind_generation.cpp). Returns the Hair
//! class so that later bindings can derive from it and add methods to it.
py::class_<Hair> bind_generation(py::module_& m);
//! ImportedHair, SimilarityTransform, read_hair, unit_conversion, Hair.transformed
//! (bind_import.cpp).
void bind_import(py::module_& m, py::class_<Hair>& hair_class);
//! A unit given as a name (with `scale` for "unitless") or as a Head (its units); `what` names
//! the argument in the TypeError for anything else (bind_import.cpp).
hair::LengthUnit unit_of(const py::object& units, double scale, const char* what);

//! The statistics of hair_statistics.h and statistics_export.h (bind_statistics.cpp).
void bind_statistics(py::module_& m, py::class_<Hair>& hair_class);
//! The comparison of hair_compare.h and comparison_export.h (bind_compare.cpp).
void bind_compare(py::module_& m);
//! Parameter sweeps: parameter_sweep.h and sweep_row.h (bind_sweep.cpp).
void bind_sweep(py::module_& m);
//! Fitting wisps to captured hair: fit/style_fit.h (bind_fit.cpp).
void bind_fit(py::module_& m);

//! A read-only numpy array over `data` (no copy) that keeps `owner` alive through its base.
template <class T>
py::array readonly_view(const T* data, std::vector<py::ssize_t> shape,
                        std::vector<py::ssize_t> strides, py::handle owner)
{
    py::array a(py::dtype::of<T>(), std::move(shape), std::move(strides), data, owner);
    a.attr("setflags")(py::arg("write") = false);
    return a;
}

//! A read-only (n,) view of `v` (no copy) that keeps `owner` alive.
template <class T>
py::array vector_view(const std::vector<T>& v, py::handle owner)
{
    return readonly_view(v.data(), {static_cast<py::ssize_t>(v.size())}, {sizeof(T)}, owner);
}

//! A read-only (n,) view of one field of every element of `v` (strided, no copy), e.g. the means
//! of a vector of SampleStatistics, keeping `owner` alive.
template <class S, class T>
py::array field_view(const std::vector<S>& v, T S::*field, py::handle owner)
{
    static const S probe{};
    const T* first = v.empty() ? &(probe.*field) : &(v.front().*field);
    return readonly_view(first, {static_cast<py::ssize_t>(v.size())},
                         {static_cast<py::ssize_t>(sizeof(S))}, owner);
}

//! A property getter of `Owner`: the read-only view of its vector `values`.
template <class Owner, class T>
auto vector_getter(std::vector<T> Owner::*values)
{
    return [values](const py::object& self) {
        return vector_view(self.cast<const Owner&>().*values, self);
    };
}

//! A property getter of `Owner`: the read-only view of `field` of every element of its vector
//! `values` (e.g. the triangle indices of a RootDensityMap's per-triangle structs).
template <class Owner, class S, class T>
auto field_getter(std::vector<S> Owner::*values, T S::*field)
{
    return [values, field](const py::object& self) {
        return field_view(self.cast<const Owner&>().*values, field, self);
    };
}

//! A read-only numpy copy of `values` (for data that may change under a view).
template <class T>
py::array readonly_copy(const std::vector<T>& values)
{
    py::array_t<T> a(static_cast<py::ssize_t>(values.size()));
    std::copy(values.begin(), values.end(), a.mutable_data());
    a.attr("setflags")(py::arg("write") = false);
    return a;
}

} // namespace hairpy
