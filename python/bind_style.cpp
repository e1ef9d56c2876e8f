// hairstudio.Style, its wisp list, wisps and wisp parameters.
//
// Wisp and WispParams are proxies: they hold the style (shared) and the wisp's id, and look the
// wisp up on every access, so that they never dangle when the wisp list changes. Every write
// goes through libhair's validation (hair::edit, validate_params) or through checks here that
// mirror the style parser's, with messages in libhair's form (`wisp 7 "fringe".density: ...`).

#include "bindings.h"

#include <cmath>
#include <filesystem>
#include <optional>
#include <type_traits>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "hair/base/errors.h"
#include "hair/base/text.h"
#include "hair/head/head.h"
#include "hair/style/open_style.h"
#include "hair/style/style_editing.h"
#include "hair/style/style_json.h"

namespace hairpy {

namespace fs = std::filesystem;

namespace {

struct WispList
{
    std::shared_ptr<Style> style;
};

struct WispRef
{
    std::shared_ptr<Style> style;
    std::uint32_t id{0};

    hair::Wisp& get() const
    {
        hair::Wisp* w = style->doc.find_wisp(id);
        if (!w)
            throw py::key_error("wisp id " + std::to_string(id) + " is no longer in the style");
        return *w;
    }
};

struct WispParams
{
    std::shared_ptr<Style> style;
    std::uint32_t id{0};

    hair::Wisp& wisp() const { return WispRef{style, id}.get(); }
};

std::string shape_text(const py::array& a)
{
    std::string s = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i)
        s += (i ? ", " : "") + std::to_string(a.shape(i));
    return s + (a.ndim() == 1 ? ",)" : ")");
}

glm::dvec3 to_position(const py::handle& value, const std::string& where)
{
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
    if (!a || a.ndim() != 1 || a.shape(0) != 3)
        throw hair::InvalidInputException(where + ": a position must be 3 numbers (x, y, z)");
    return {a.at(0), a.at(1), a.at(2)};
}

// --- parameters -------------------------------------------------------------------------------

struct ParamField
{
    const char* name;
    const char* doc;
};

constexpr ParamField param_fields[] = {
    {"density", "Strands per cm^2 of scalp, a number in [0, 2000]."},
    {"length_sd",
     "Standard deviation of a member's length as a fraction of the key strand's length, in [0, 1] "
     "(lengths are drawn around 0.95 of the key and kept within [0.90, 1.00] of it)."},
    {"max_offset", "Radius of the ball the initial offset is drawn from, cm (any head), >= 0."},
    {"offset_growth",
     "Offset length added per control point after the first, cm (any head), >= 0."},
    {"shape_variation", "Per-control-point jitter radius of each member, cm (any head); 0 = off."},
    {"samples_per_segment", "Polyline points per spline segment, an integer in [1, 64]."},
    {"parameterization", "Catmull-Rom parameterisation: \"uniform\" or \"centripetal\"."},
    {"root_sampling", "How roots spread over the wisp's triangles: \"uniform\" or \"blue_noise\"."},
    {"curl", "Curl operator, a dict: enabled (bool), radius (helix radius, cm, > 0), pitch (key "
             "strand cm per turn, > 0), phase (\"random\" per member or \"shared\"). Assign a "
             "dict of the keys to change (the others stay); off by default."},
    {"wave", "Wave operator, a dict: enabled, amplitude (cm, > 0), wavelength (key strand cm per "
             "period, > 0), phase (\"random\" or \"shared\")."},
    {"twist", "Twist operator, a dict: enabled, turns_per_cm (in [-1000, 1000]; the sign is the "
              "handedness)."},
    {"clump", "Clump operator, a dict: enabled, strength ([0, 1]; 1: the tips meet the key "
              "strand), start (arc length fraction, [0, 1)), exponent ([0.1, 10])."},
    {"frizz", "Frizz operator, a dict: enabled, amplitude (RMS at the tip, cm, > 0), frequency "
              "(mean cycles per cm of key strand, (0, 1000])."},
};

// The numbers of each shape operator, by their names in the style file.
template <class Op>
struct OperatorNumber
{
    const char* name;
    double Op::*member;
};
constexpr OperatorNumber<hair::CurlOperator> curl_numbers[] = {
    {"radius", &hair::CurlOperator::radius}, {"pitch", &hair::CurlOperator::pitch}};
constexpr OperatorNumber<hair::WaveOperator> wave_numbers[] = {
    {"amplitude", &hair::WaveOperator::amplitude}, {"wavelength", &hair::WaveOperator::wavelength}};
constexpr OperatorNumber<hair::TwistOperator> twist_numbers[] = {
    {"turns_per_cm", &hair::TwistOperator::turns_per_cm}};
constexpr OperatorNumber<hair::ClumpOperator> clump_numbers[] = {
    {"strength", &hair::ClumpOperator::strength},
    {"start", &hair::ClumpOperator::start},
    {"exponent", &hair::ClumpOperator::exponent}};
constexpr OperatorNumber<hair::FrizzOperator> frizz_numbers[] = {
    {"amplitude", &hair::FrizzOperator::amplitude}, {"frequency", &hair::FrizzOperator::frequency}};

template <class Op>
constexpr bool has_phase =
    std::is_same_v<Op, hair::CurlOperator> || std::is_same_v<Op, hair::WaveOperator>;

template <class Op, std::size_t N>
py::dict operator_dict(const Op& op, const OperatorNumber<Op> (&numbers)[N])
{
    py::dict d;
    d["enabled"] = op.enabled;
    for (const OperatorNumber<Op>& n : numbers)
        d[n.name] = op.*(n.member);
    if constexpr (has_phase<Op>)
        d["phase"] = hair::to_string(op.phase);
    return d;
}

double number_param(const py::handle& value, const std::string& where);
const char* type_name(const py::handle& value);

// Sets the keys given in `value` (a dict) on `op`; no range check (validate_params does it).
template <class Op, std::size_t N>
void set_operator(Op& op, const OperatorNumber<Op> (&numbers)[N], const py::handle& value,
                  const std::string& field)
{
    if (!py::isinstance<py::dict>(value))
        throw py::type_error(field + ": must be a dict, got " + type_name(value));
    for (const auto& [k, v] : value.cast<py::dict>())
    {
        const std::string key = py::str(k);
        const std::string at = field + "." + key;
        if (key == "enabled")
        {
            if (!py::isinstance<py::bool_>(v))
                throw py::type_error(at + ": must be True or False, got " + type_name(v));
            op.enabled = v.template cast<bool>();
            continue;
        }
        if constexpr (has_phase<Op>)
            if (key == "phase")
            {
                const std::string s =
                    py::isinstance<py::str>(v) ? v.template cast<std::string>() : "";
                if (s == hair::to_string(hair::ShapePhase::Random))
                    op.phase = hair::ShapePhase::Random;
                else if (s == hair::to_string(hair::ShapePhase::Shared))
                    op.phase = hair::ShapePhase::Shared;
                else
                    throw hair::InvalidInputException(
                        at + ": must be \"random\" or \"shared\", got " + std::string(py::repr(v)));
                continue;
            }
        bool found = false;
        for (const OperatorNumber<Op>& n : numbers)
            if (key == n.name)
            {
                op.*(n.member) = number_param(v, at);
                found = true;
            }
        if (!found)
        {
            std::string known = "enabled";
            for (const OperatorNumber<Op>& n : numbers)
                known += std::string(", ") + n.name;
            if constexpr (has_phase<Op>)
                known += ", phase";
            throw hair::InvalidInputException(field + ": unknown key \"" + key + "\" (expected " +
                                              known + ")");
        }
    }
}

py::object get_param(const hair::DistributionParams& p, const std::string& key)
{
    if (key == "density")
        return py::float_(p.density);
    if (key == "length_sd")
        return py::float_(p.length_sd);
    if (key == "max_offset")
        return py::float_(p.max_offset);
    if (key == "offset_growth")
        return py::float_(p.offset_growth);
    if (key == "shape_variation")
        return py::float_(p.shape_variation);
    if (key == "samples_per_segment")
        return py::int_(p.samples_per_segment);
    if (key == "parameterization")
        return py::str(hair::to_string(p.parameterization));
    if (key == "curl")
        return operator_dict(p.shape.curl, curl_numbers);
    if (key == "wave")
        return operator_dict(p.shape.wave, wave_numbers);
    if (key == "twist")
        return operator_dict(p.shape.twist, twist_numbers);
    if (key == "clump")
        return operator_dict(p.shape.clump, clump_numbers);
    if (key == "frizz")
        return operator_dict(p.shape.frizz, frizz_numbers);
    return py::str(hair::to_string(p.root_sampling));
}

const char* type_name(const py::handle& value)
{
    return Py_TYPE(value.ptr())->tp_name;
}

double number_param(const py::handle& value, const std::string& where)
{
    try
    {
        return value.cast<double>();
    }
    catch (const py::cast_error&)
    {
        throw py::type_error(where + ": must be a number, got " + type_name(value));
    }
}

// Sets one field of `p` (no range check: the caller validates the whole set at once).
void set_param(hair::DistributionParams& p, const std::string& key, const py::handle& value,
               const std::string& where)
{
    const std::string field = where + "." + key;
    if (key == "density")
        p.density = number_param(value, field);
    else if (key == "length_sd")
        p.length_sd = number_param(value, field);
    else if (key == "max_offset")
        p.max_offset = number_param(value, field);
    else if (key == "offset_growth")
        p.offset_growth = number_param(value, field);
    else if (key == "shape_variation")
        p.shape_variation = number_param(value, field);
    else if (key == "samples_per_segment")
    {
        long long n = 0;
        try
        {
            n = value.cast<long long>();
        }
        catch (const py::cast_error&)
        {
            throw py::type_error(field + ": must be an integer, got " + type_name(value));
        }
        if (n < 1 || n > 64)
            throw hair::InvalidInputException(field + ": must be an integer in [1, 64], got " +
                                              std::to_string(n));
        p.samples_per_segment = static_cast<int>(n);
    }
    else if (key == "curl")
        set_operator(p.shape.curl, curl_numbers, value, field);
    else if (key == "wave")
        set_operator(p.shape.wave, wave_numbers, value, field);
    else if (key == "twist")
        set_operator(p.shape.twist, twist_numbers, value, field);
    else if (key == "clump")
        set_operator(p.shape.clump, clump_numbers, value, field);
    else if (key == "frizz")
        set_operator(p.shape.frizz, frizz_numbers, value, field);
    else if (key == "parameterization" || key == "root_sampling")
    {
        if (!py::isinstance<py::str>(value))
            throw py::type_error(field + ": must be a string, got " + type_name(value));
        const std::string s = value.cast<std::string>();
        if (key == "parameterization")
        {
            if (s == "uniform")
                p.parameterization = hair::Parameterization::Uniform;
            else if (s == "centripetal")
                p.parameterization = hair::Parameterization::Centripetal;
            else
                throw hair::InvalidInputException(
                    field + ": must be \"uniform\" or \"centripetal\", got \"" + s + "\"");
        }
        else if (s == "uniform")
            p.root_sampling = hair::RootSampling::Uniform;
        else if (s == "blue_noise")
            p.root_sampling = hair::RootSampling::BlueNoise;
        else
            throw hair::InvalidInputException(
                field + ": must be \"uniform\" or \"blue_noise\", got \"" + s + "\"");
    }
    else
        throw hair::InvalidInputException(where + ": unknown parameter \"" + key + "\"");
}

// Applies `values` (name -> value) to the wisp's parameters, all or nothing, through
// hair::edit::set_params (libhair's validate_params).
void update_params(const std::shared_ptr<Style>& style, std::uint32_t id, const py::dict& values)
{
    const hair::Wisp& w = WispRef{style, id}.get();
    hair::DistributionParams p = w.params;
    for (const auto& [key, value] : values)
        set_param(p, py::str(key), value, hair::wisp_label(w));
    hair::edit::set_params(style->doc, id, p);
}

py::dict params_dict(const hair::DistributionParams& p)
{
    py::dict d;
    for (const ParamField& f : param_fields)
        d[f.name] = get_param(p, f.name);
    return d;
}

// --- wisps ------------------------------------------------------------------------------------

void set_control_points(const WispRef& ref, const py::object& value)
{
    hair::Wisp& w = ref.get();
    const std::string where = hair::wisp_label(w) + ".control_points";
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
    if (!a)
        throw hair::InvalidInputException(where + ": must be an array of shape (n, 3)");
    if (a.ndim() != 2 || a.shape(1) != 3)
        throw hair::InvalidInputException(where + ": must be an array of shape (n, 3), got shape " +
                                          shape_text(a));
    const auto n = static_cast<std::size_t>(a.shape(0));
    if (n < 2)
        throw hair::InvalidInputException(where + ": must have at least 2 control points, got " +
                                          std::to_string(n));
    if (n > hair::max_control_points)
        throw hair::InvalidInputException(
            where + ": has " + std::to_string(n) + " control points, more than the " +
            std::to_string(hair::max_control_points) + " a key strand may have");
    std::vector<hair::ControlPoint> points(n);
    for (std::size_t i = 0; i < n; ++i)
    {
        const std::string at = where + "[" + std::to_string(i) + "]";
        const auto r = static_cast<py::ssize_t>(i);
        const glm::dvec3 p(a.at(r, 0), a.at(r, 1), a.at(r, 2));
        for (int k = 0; k < 3; ++k)
        {
            if (!std::isfinite(p[k]))
                throw hair::InvalidInputException(at + ": position has a non-finite coordinate");
            if (std::abs(p[k]) > hair::max_coordinate)
                throw hair::InvalidInputException(at + ": position is beyond 1e9 head units");
        }
        if (i > 0 && p == points[i - 1].position)
            throw hair::InvalidInputException(
                at + ": must differ from the previous control point's position");
        points[i].position = p;
        if (i < w.control_points.size())
            points[i].frame_rotation = w.control_points[i].frame_rotation;
    }
    if (points[0].position != w.control_points[0].position)
        throw hair::InvalidInputException(
            where + "[0]: cannot move control point 0, the root (it sits at the centre of the "
                    "wisp's first triangle)");
    w.control_points = std::move(points);
}

void set_colour(const WispRef& ref, const py::object& value)
{
    hair::Wisp& w = ref.get();
    const std::string where = hair::wisp_label(w) + ".colour";
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
    if (!a || a.ndim() != 1 || a.shape(0) != 3)
        throw hair::InvalidInputException(where + ": must be 3 numbers (r, g, b) in [0, 1]");
    std::array<float, 3> c{};
    for (py::ssize_t i = 0; i < 3; ++i)
    {
        const double v = a.at(i);
        if (!(v >= 0.0 && v <= 1.0))
            throw hair::InvalidInputException(where + "[" + std::to_string(i) +
                                              "]: must be a number in [0, 1], got " +
                                              hair::format_significant(v, 17));
        c[static_cast<std::size_t>(i)] = static_cast<float>(v);
    }
    w.colour = c;
}

WispRef wisp_at(const WispList& list, py::ssize_t index)
{
    const auto n = static_cast<py::ssize_t>(list.style->doc.wisps.size());
    if (index < 0)
        index += n;
    if (index < 0 || index >= n)
        throw py::index_error("wisp index out of range (the style has " + std::to_string(n) +
                              " wisps)");
    return WispRef{list.style, list.style->doc.wisps[static_cast<std::size_t>(index)].id};
}

WispRef wisp_by_id(const std::shared_ptr<Style>& style, std::uint32_t id)
{
    if (!style->doc.find_wisp(id))
        throw py::key_error("no wisp with id " + std::to_string(id));
    return WispRef{style, id};
}

// The head the style names, found and loaded as hairgen and the application find it
// (hair::load_style_head: relative to the style file, in the style's units); not yet fitted to the
// style (generation does that, on a copy).
std::shared_ptr<hair::Head> load_style_head(const Style& style,
                                            const std::optional<fs::path>& scalp)
{
    hair::StyleHeadOptions options;
    options.default_head_path = (data_dir() / "mannequin_head.obj").string();
    if (scalp)
        options.scalp_path = scalp->string();
    return std::make_shared<hair::Head>(
        hair::load_style_head(style.source_path, style.doc, options));
}

} // namespace

void bind_style(py::module_& m)
{
    py::class_<Style, std::shared_ptr<Style>> style_class(
        m, "Style",
        "A hairstyle document (the JSON style file of docs/style-format.md): head reference, "
        "units, scalp, defaults, seed and the wisps. Everything needed to regenerate the same "
        "strands bit for bit.\n\n"
        "Lengths are in the head's units. Edits through this object (wisp parameters, control "
        "points, seeds, ...) are validated as libhair validates them and raise "
        "InvalidInputError with its message.");

    py::class_<WispList>(m, "WispList",
                         "The wisps of a style in document order (a live view: it follows "
                         "edits of the style). Index by position; `by_id` finds a wisp by its "
                         "id.")
        .def("__len__", [](const WispList& l) { return l.style->doc.wisps.size(); })
        .def("__getitem__", &wisp_at, py::arg("index"))
        .def("__iter__",
             [](const WispList& l) {
                 py::list items;
                 for (const hair::Wisp& w : l.style->doc.wisps)
                     items.append(WispRef{l.style, w.id});
                 return py::iter(items);
             })
        .def(
            "by_id", [](const WispList& l, std::uint32_t id) { return wisp_by_id(l.style, id); },
            py::arg("wisp_id"), "The wisp with this id; raises KeyError when there is none.")
        .def(
            "__contains__",
            [](const WispList& l, std::uint32_t id) {
                return l.style->doc.find_wisp(id) != nullptr;
            },
            py::arg("wisp_id"), "Whether a wisp with this id exists.")
        .def_property_readonly(
            "ids",
            [](const WispList& l) {
                std::vector<std::uint32_t> ids;
                for (const hair::Wisp& w : l.style->doc.wisps)
                    ids.push_back(w.id);
                return ids;
            },
            "The wisp ids in document order.")
        .def("__repr__", [](const WispList& l) {
            return "<hairstudio.WispList of " + std::to_string(l.style->doc.wisps.size()) +
                   " wisps>";
        });

    py::class_<WispParams> params_class(
        m, "WispParams",
        "The statistical parameters of one wisp (section 3 of the paper), read and written in "
        "place. Every write is validated by libhair (validate_params): an out-of-range value "
        "raises InvalidInputError naming the wisp and the field, and leaves the wisp unchanged.");
    for (const ParamField& f : param_fields)
    {
        const std::string key = f.name;
        params_class.def_property(
            f.name, [key](const WispParams& p) { return get_param(p.wisp().params, key); },
            [key](const WispParams& p, const py::object& value) {
                py::dict d;
                d[key.c_str()] = value;
                update_params(p.style, p.id, d);
            },
            f.doc);
    }
    params_class
        .def(
            "update",
            [](const WispParams& p, const py::kwargs& values) {
                update_params(p.style, p.id, values);
            },
            "Sets several parameters at once (keyword arguments), validated together: all or "
            "nothing.")
        .def(
            "to_dict", [](const WispParams& p) { return params_dict(p.wisp().params); },
            "The parameters as a dict (name -> value).")
        .def("__repr__", [](const WispParams& p) {
            return "<hairstudio.WispParams of wisp " + std::to_string(p.id) + " " +
                   std::string(py::repr(params_dict(p.wisp().params))) + ">";
        });

    py::class_<WispRef>(
        m, "Wisp",
        "One wisp of a style: scalp triangles and the key strand (Catmull-Rom control points) "
        "that shapes its members. A live proxy: reads and writes go to the style it came from.")
        .def_property_readonly(
            "id", [](const WispRef& r) { return r.get().id; },
            "Unique id in the style, stable across edits.")
        .def_property(
            "name", [](const WispRef& r) { return r.get().name; },
            [](const WispRef& r, const std::string& name) { r.get().name = name; })
        .def_property(
            "colour",
            [](const WispRef& r) {
                const auto& c = r.get().colour;
                return py::make_tuple(c[0], c[1], c[2]);
            },
            &set_colour, "Linear RGB, three numbers in [0, 1] (stored as float32).")
        .def_property_readonly(
            "triangles", [](const WispRef& r) { return readonly_copy(r.get().triangles); },
            "The wisp's scalp triangles, (k,) uint32, the first one roots the key strand (a "
            "read-only copy; change them with set_triangles).")
        .def(
            "set_triangles",
            [](const WispRef& r, const hair::Head& head, std::vector<std::uint32_t> triangles) {
                r.get();
                hair::edit::set_wisp_triangles(r.style->doc, head, r.id, std::move(triangles));
            },
            py::arg("head"), py::arg("triangles"),
            "Replaces the wisp's triangles (scalp triangles of `head`, no repeats); when the first "
            "one changes the key strand moves rigidly to its centre.")
        .def_property(
            "control_points",
            [](const WispRef& r) {
                const hair::Wisp& w = r.get();
                py::array_t<double> a(
                    {static_cast<py::ssize_t>(w.control_points.size()), py::ssize_t{3}});
                auto out = a.mutable_unchecked<2>();
                for (std::size_t i = 0; i < w.control_points.size(); ++i)
                    for (int k = 0; k < 3; ++k)
                        out(static_cast<py::ssize_t>(i), k) = w.control_points[i].position[k];
                a.attr("setflags")(py::arg("write") = false);
                return a;
            },
            &set_control_points,
            "Key strand control points, (n, 3) float64, head units; row 0 is the root.\n\n"
            "Reading gives a read-only copy; assign an (n, 3) array to change them "
            "(2 <= n <= 1000, finite, consecutive points distinct, the root unchanged: it sits "
            "at the centre of the wisp's first triangle). Frame rotations are kept for the "
            "points that remain; new points get the default styling frame.")
        .def_property_readonly(
            "frame_rotations",
            [](const WispRef& r) {
                const hair::Wisp& w = r.get();
                py::array_t<double> a(
                    {static_cast<py::ssize_t>(w.control_points.size()), py::ssize_t{4}});
                auto out = a.mutable_unchecked<2>();
                for (std::size_t i = 0; i < w.control_points.size(); ++i)
                {
                    const glm::dquat& q = w.control_points[i].frame_rotation;
                    const auto row = static_cast<py::ssize_t>(i);
                    out(row, 0) = q.w;
                    out(row, 1) = q.x;
                    out(row, 2) = q.y;
                    out(row, 3) = q.z;
                }
                a.attr("setflags")(py::arg("write") = false);
                return a;
            },
            "Per control point, the rotation of its styling frame as a unit quaternion "
            "(w, x, y, z), (n, 4) float64 (a read-only copy).")
        .def(
            "add_control_point",
            [](const WispRef& r, const py::object& p) {
                hair::edit::add_control_point(r.style->doc, r.get().id,
                                              to_position(p, hair::wisp_label(r.get())));
            },
            py::arg("position"), "Appends a control point at the tip (head units).")
        .def(
            "insert_control_point",
            [](const WispRef& r, std::size_t index, const py::object& p) {
                hair::edit::insert_control_point(r.style->doc, r.get().id, index,
                                                 to_position(p, hair::wisp_label(r.get())));
            },
            py::arg("index"), py::arg("position"),
            "Inserts a control point before `index` (1 <= index <= count - 1).")
        .def(
            "move_control_point",
            [](const WispRef& r, std::size_t index, const py::object& p) {
                hair::edit::move_control_point(r.style->doc, r.get().id, index,
                                               to_position(p, hair::wisp_label(r.get())));
            },
            py::arg("index"), py::arg("position"),
            "Moves control point `index` (>= 1: the root stays where it is).")
        .def(
            "delete_control_point",
            [](const WispRef& r, std::size_t index) {
                hair::edit::delete_control_point(r.style->doc, r.get().id, index);
            },
            py::arg("index"), "Deletes control point `index` (>= 1) while at least 2 remain.")
        .def_property(
            "params",
            [](const WispRef& r) {
                return WispParams{r.style, r.get().id};
            },
            [](const WispRef& r, const py::object& value) {
                r.get();
                if (py::isinstance<WispParams>(value))
                {
                    const WispParams& other = value.cast<const WispParams&>();
                    hair::edit::set_params(r.style->doc, r.id, other.wisp().params);
                }
                else if (py::isinstance<py::dict>(value))
                    update_params(r.style, r.id, value.cast<py::dict>());
                else
                    throw py::type_error("params: assign a WispParams or a dict");
            },
            "The wisp's parameters (WispParams, live). Assign another wisp's params or a dict "
            "of some of them to set several at once, validated together.")
        .def_property(
            "seed", [](const WispRef& r) { return r.get().seed; },
            [](const WispRef& r, std::uint64_t seed) { r.get().seed = seed; },
            "Per-wisp seed (0 <= seed < 2^64), mixed with the style seed: changing it redraws "
            "this wisp's strands only.")
        .def("__repr__", [](const WispRef& r) {
            const hair::Wisp& w = r.get();
            return "<hairstudio.Wisp " + std::to_string(w.id) + " \"" + w.name +
                   "\": " + std::to_string(w.triangles.size()) + " triangles, " +
                   std::to_string(w.control_points.size()) + " control points>";
        });

    style_class
        .def_static(
            "load",
            [](const fs::path& path) {
                auto style = std::make_shared<Style>(
                    Style{hair::load_style(path.string()), path.string(), {}, {}});
                style->loaded = std::make_shared<const hair::StyleDocument>(style->doc);
                style->loaded_sha256 = hair::sha256_file(path.string());
                return style;
            },
            py::arg("path"),
            "Reads and validates a style file.\n\nRaises IOError when it cannot be read, "
            "DocumentError (naming the JSON path at fault) when it is not a valid style.")
        .def_static(
            "parse",
            [](const std::string& text, const std::string& source) {
                return std::make_shared<Style>(Style{hair::parse_style(text, source), {}, {}, {}});
            },
            py::arg("text"), py::arg("source") = "<memory>",
            "Parses and validates a style from JSON text; `source` names it in messages.\n\n"
            "Raises DocumentError naming the JSON path at fault.")
        .def_static(
            "new",
            [](const hair::Head& head, const std::string& name) {
                return std::make_shared<Style>(
                    Style{hair::edit::new_document(head, name), {}, {}, {}});
            },
            py::arg("head"), py::arg("name") = "untitled",
            "An empty style for `head`: its path, hash, units, scalp and fitted symmetry plane.")
        .def(
            "to_json", [](const Style& s) { return hair::serialize_style(s.doc); },
            "The style as JSON text (2-space indent; numbers round-trip exactly).")
        .def(
            "save",
            [](const Style& s, const fs::path& path) { hair::save_style(s.doc, path.string()); },
            py::arg("path"),
            "Writes the style file. Its head path is written as it is (relative paths are "
            "relative to the style file). Raises IOError.")
        .def(
            "validate",
            [](const Style& s, const hair::Head& head) {
                hair::validate_against_head(s.doc, head);
            },
            py::arg("head"),
            "Checks the style against a head (triangle indices, scalp, units, content hash).\n\n"
            "Raises DocumentError naming the wisp and field.")
        .def(
            "load_head",
            [](const Style& s, const std::optional<fs::path>& scalp) {
                return load_style_head(s, scalp);
            },
            py::arg("scalp") = py::none(),
            "Loads the head the style names (a relative path is relative to the style file; "
            "none: the built-in head) in the style's units, as hairgen and Hair Studio find "
            "it.\n\nRaises IOError naming the style and the path tried when that file is not "
            "there; errors of the head file with the style and head in front.")
        .def(
            "copy", [](const Style& s) { return std::make_shared<Style>(s); },
            "An independent copy (edits of one do not reach the other).")
        .def("__copy__", [](const Style& s) { return std::make_shared<Style>(s); })
        .def(
            "__deepcopy__",
            [](const Style& s, const py::dict&) { return std::make_shared<Style>(s); },
            py::arg("memo"))
        .def(
            "__eq__",
            [](const Style& a, const py::object& b) -> py::object {
                if (!py::isinstance<Style>(b))
                    return py::reinterpret_borrow<py::object>(Py_NotImplemented);
                return py::bool_(a.doc == b.cast<const Style&>().doc);
            },
            py::is_operator())
        .def_property(
            "name", [](const Style& s) { return s.doc.name; },
            [](Style& s, const std::string& name) { s.doc.name = name; })
        .def_property(
            "seed", [](const Style& s) { return s.doc.seed; },
            [](Style& s, std::uint64_t seed) { s.doc.seed = seed; },
            "Style seed (0 <= seed < 2^64), mixed into every wisp's streams.")
        .def_property_readonly(
            "units", [](const Style& s) { return s.doc.units.name; },
            "The head's length unit name (every length in the style is in it).")
        .def_property_readonly("cm_per_unit",
                               [](const Style& s) { return s.doc.units.cm_per_unit; })
        .def_property_readonly(
            "head_path", [](const Style& s) { return s.doc.head.path; },
            "The head file as the style names it (relative paths are relative to the style file).")
        .def_property_readonly(
            "head_sha256", [](const Style& s) { return s.doc.head.sha256; },
            "SHA-256 of the head file the style was made on (empty: unchecked).")
        .def_property_readonly(
            "source_path", [](const Style& s) { return s.source_path; },
            "The file it was loaded from (empty for a parsed or new style).")
        .def_property_readonly(
            "scalp", [](const Style& s) { return readonly_copy(s.doc.scalp); },
            "The style's scalp triangles, (k,) uint32, sorted (a read-only copy; empty: the "
            "head's own scalp).")
        .def_property_readonly(
            "wisps", [](const std::shared_ptr<Style>& s) { return WispList{s}; },
            "The wisps (WispList, live).")
        .def(
            "create_wisp",
            [](const std::shared_ptr<Style>& s, const hair::Head& head,
               std::vector<std::uint32_t> triangles, const std::string& name) {
                const std::uint32_t id =
                    hair::edit::create_wisp(s->doc, head, std::move(triangles), name);
                return WispRef{s, id};
            },
            py::arg("head"), py::arg("triangles"), py::arg("name") = "",
            "A new wisp on scalp triangles of `head` (the first roots its key strand at its "
            "centre), grown along the scalp normal with the style's defaults. Returns it.")
        .def(
            "delete_wisp", [](Style& s, std::uint32_t id) { hair::edit::delete_wisp(s.doc, id); },
            py::arg("wisp_id"), "Deletes the wisp with this id.")
        .def("__repr__", [](const Style& s) {
            return "<hairstudio.Style \"" + s.doc.name +
                   "\": " + std::to_string(s.doc.wisps.size()) + " wisps, units " +
                   s.doc.units.name + ", seed " + std::to_string(s.doc.seed) + ">";
        });
}

} // namespace hairpy
