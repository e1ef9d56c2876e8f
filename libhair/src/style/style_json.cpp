#include "hair/style/style_json.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>
#include <unordered_map>
#include <utility>

#include <glm/geometric.hpp>

#include "base/json_reader.h"
#include "hair/base/atomic_file.h"
#include "hair/base/errors.h"
#include "hair/base/input_file.h"
#include "hair/base/text.h"

namespace hair {

namespace {

using detail::Json;
using detail::json_quoted;

// Lengths and coordinates beyond this many head units are garbage (or would overflow once
// squared), whatever the unit: they are rejected even though they are finite.
constexpr double max_magnitude = max_coordinate;
constexpr double unit_tolerance = 1e-6;
constexpr int max_new_wisp_control_points = 1000;

// Reads one document through the shared JSON layer; every error carries the source name and
// the JSON path.
class StyleReader : public detail::JsonReader
{
public:
    using JsonReader::JsonReader;

    //! Parses and reads a document; the wisps are read as the parser reaches them (WispStream).
    StyleDocument read(const std::string& text);
    //! The format and version checks; returns the file's version.
    int check_version(const Json& root) const;
    //! One migration step at a time up to the current version (see migrate_style_json).
    Json migrate(Json root, int from_version);

private:
    // The wisps, read one at a time as the parser completes each (JsonReader::ElementSink), so
    // that no more than one wisp exists as JSON: a million-wisp file is read in the memory of its
    // text and its document. It needs the version and the defaults, so it takes the wisps of a
    // current-version file whose "format", "version" and "defaults" come before "wisps" (as
    // save_style writes them); any other file is read from the whole document, as before.
    // The first error is kept, not thrown, and read() throws it where the loop over the wisps
    // would have: after every check of the rest of the document, which is parsed whole first.
    class WispStream : public ElementSink
    {
    public:
        explicit WispStream(const StyleReader& reader) : reader_(reader) {}

        bool begin(const std::string& key, const Json& so_far) override
        {
            if (key != "wisps")
                return false;
            try
            {
                if (reader_.check_version(so_far) != StyleDocument::format_version)
                    return false;
                const auto it = so_far.find("defaults");
                if (it == so_far.end())
                    return false;
                defaults_ = reader_.defaults(*it, "defaults");
            }
            catch (const HairError&)
            {
                return false; // read() reports it, in its order
            }
            active_ = true;
            return true;
        }

        void element(std::size_t i, Json&& j) override
        {
            if (error_)
                return;
            try
            {
                reader_.add_wisp(wisps_, ids_, j, i, defaults_);
            }
            catch (const DocumentException& e)
            {
                error_ = e;
            }
        }

        const StyleReader& reader_;
        bool active_{false};
        StyleDefaults defaults_;
        std::vector<Wisp> wisps_;
        std::unordered_map<std::uint32_t, std::size_t> ids_;
        std::optional<DocumentException> error_;
    };

    StyleDocument read(const Json& root, WispStream* stream);
    //! validate_symmetry_links, its message naming the file.
    void check_symmetry_links(const StyleDocument& doc) const;

    //! Reads wisps[i] and appends it to `wisps`; `ids` maps the ids so far to their wisps
    //! (a hash map: linear in the wisps). \throw DocumentException naming both wisps for an id
    //! used twice.
    void add_wisp(std::vector<Wisp>& wisps, std::unordered_map<std::uint32_t, std::size_t>& ids,
                  const Json& j, std::size_t i, const StyleDefaults& defaults) const
    {
        std::string label;
        Wisp w = wisp(j, index("wisps", i), defaults, label);
        if (const auto [it, fresh] = ids.emplace(w.id, i); !fresh)
            fail(join(label, "id"), "duplicate wisp id " + std::to_string(w.id) +
                                        ", already used by " +
                                        wisp_label(it->second, wisps[it->second]));
        wisps.push_back(std::move(w));
    }

    //! `wisps[i] (id N "name")`, as messages name a wisp.
    static std::string wisp_label(std::size_t i, const Wisp& w)
    {
        return index("wisps", i) + " (id " + std::to_string(w.id) + " " + json_quoted(w.name) + ")";
    }

    glm::dvec3 vec3(const Json& j, const std::string& path) const
    {
        if (!j.is_array() || j.size() != 3)
            fail(path,
                 "must be an array of 3 numbers, got " +
                     (j.is_array() ? "an array of " + std::to_string(j.size()) : describe(j)));
        glm::dvec3 v;
        for (int i = 0; i < 3; ++i)
            v[i] =
                number_in(j[static_cast<std::size_t>(i)], index(path, static_cast<std::size_t>(i)),
                          -max_magnitude, max_magnitude);
        return v;
    }

    // Unit within the tolerance is required. A value already unit to rounding is kept bit for
    // bit (so saved documents round-trip exactly); a slightly longer or shorter one is
    // normalised.
    template <typename V>
    V unit(V v, const std::string& path, const char* what) const
    {
        const double len2 = glm::dot(v, v);
        const double len = std::sqrt(len2);
        if (!(std::abs(len - 1.0) <= unit_tolerance))
            fail(path, std::string("must be a unit ") + what +
                           " (length within 1e-6 of 1), got length " + format_number(len));
        if (std::abs(len2 - 1.0) > 8.0 * std::numeric_limits<double>::epsilon())
            v = v / len;
        return v;
    }

    std::vector<std::uint32_t> triangle_list(const Json& j, const std::string& path) const
    {
        expect_array(j, path);
        std::vector<std::uint32_t> list;
        list.reserve(j.size());
        for (std::size_t i = 0; i < j.size(); ++i)
            list.push_back(static_cast<std::uint32_t>(
                unsigned_in(j[i], index(path, i), 0, std::numeric_limits<std::uint32_t>::max())));
        return list;
    }

    LengthUnit units(const Json& j, const std::string& path) const;
    HeadReference head(const Json& j, const std::string& path) const;
    DistributionParams params(const Json& j, const std::string& path,
                              const DistributionParams& defaults, bool all_required) const;
    ShapeOperators shape(const Json& j, const std::string& path,
                         const ShapeOperators& defaults) const;
    StyleDefaults defaults(const Json& j, const std::string& path) const;
    Wisp wisp(const Json& j, const std::string& path, const StyleDefaults& defaults,
              std::string& label) const;
    ControlPoint control_point(const Json& j, const std::string& path) const;
};

LengthUnit StyleReader::units(const Json& j, const std::string& path) const
{
    expect_object(j, path);
    reject_unknown_keys(j, path, {"name", "cm_per_unit"});
    const std::string name = string_field(required(j, "name", path), join(path, "name"));
    const bool fixed = name != "unitless";
    double scale = 1.0;
    if (const auto it = j.find("cm_per_unit"); it != j.end())
    {
        scale = number(*it, join(path, "cm_per_unit"));
        if (!(scale > 0.0 && scale <= max_magnitude))
            fail(join(path, "cm_per_unit"), "must be a number in (0, 1e9], got " + describe(*it));
    }
    else if (!fixed)
        fail(join(path, "cm_per_unit"), "missing required field (needed for \"unitless\")");
    LengthUnit unit;
    try
    {
        unit = make_length_unit(name, scale);
    }
    catch (const InvalidInputException& e)
    {
        fail(join(path, "name"), e.what());
    }
    if (fixed && j.contains("cm_per_unit") && scale != unit.cm_per_unit)
        fail(join(path, "cm_per_unit"), "must be " + format_number(unit.cm_per_unit) + " for " +
                                            json_quoted(name) + ", got " + format_number(scale));
    return unit;
}

HeadReference StyleReader::head(const Json& j, const std::string& path) const
{
    expect_object(j, path);
    reject_unknown_keys(j, path, {"path", "units", "sha256", "symmetry_plane"});
    HeadReference ref;
    ref.path = string_field(required(j, "path", path), join(path, "path"));
    if (const auto it = j.find("sha256"); it != j.end())
    {
        ref.sha256 = string_field(*it, join(path, "sha256"));
        const bool hex = std::all_of(ref.sha256.begin(), ref.sha256.end(), [](char c) {
            return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
        });
        if (!ref.sha256.empty() && (ref.sha256.size() != 64 || !hex))
            fail(join(path, "sha256"),
                 "must be empty or 64 lowercase hex digits, got " + describe(*it));
    }
    const std::string plane_path = join(path, "symmetry_plane");
    const Json& plane = required(j, "symmetry_plane", path);
    expect_object(plane, plane_path);
    reject_unknown_keys(plane, plane_path, {"point", "normal"});
    ref.symmetry_plane.point =
        vec3(required(plane, "point", plane_path), join(plane_path, "point"));
    const std::string normal_path = join(plane_path, "normal");
    ref.symmetry_plane.normal =
        unit(vec3(required(plane, "normal", plane_path), normal_path), normal_path, "vector");
    return ref;
}

DistributionParams StyleReader::params(const Json& j, const std::string& path,
                                       const DistributionParams& defaults, bool all_required) const
{
    expect_object(j, path);
    reject_unknown_keys(j, path,
                        {"density", "length_sd", "max_offset", "offset_growth", "shape_variation",
                         "samples_per_segment", "parameterization", "root_sampling", "shape"});
    DistributionParams p = defaults;
    auto field = [&](const char* key) -> const Json* {
        if (all_required)
            return &required(j, key, path);
        const auto it = j.find(key);
        return it == j.end() ? nullptr : &*it;
    };
    // Types here; ranges in validate_params, shared with the editing API.
    if (const Json* v = field("density"))
        p.density = number(*v, join(path, "density"));
    if (const Json* v = field("length_sd"))
        p.length_sd = number(*v, join(path, "length_sd"));
    if (const Json* v = field("max_offset"))
        p.max_offset = number(*v, join(path, "max_offset"));
    if (const Json* v = field("offset_growth"))
        p.offset_growth = number(*v, join(path, "offset_growth"));
    if (const Json* v = field("shape_variation"))
        p.shape_variation = number(*v, join(path, "shape_variation"));
    if (const Json* v = field("samples_per_segment"))
        p.samples_per_segment = int_in(*v, join(path, "samples_per_segment"), 1, 64);
    if (const Json* v = field("parameterization"))
    {
        const std::string s = string_field(*v, join(path, "parameterization"));
        if (s == to_string(Parameterization::Uniform))
            p.parameterization = Parameterization::Uniform;
        else if (s == to_string(Parameterization::Centripetal))
            p.parameterization = Parameterization::Centripetal;
        else
            fail(join(path, "parameterization"),
                 "must be \"uniform\" or \"centripetal\", got " + describe(*v));
    }
    if (const Json* v = field("root_sampling"))
    {
        const std::string s = string_field(*v, join(path, "root_sampling"));
        if (s == to_string(RootSampling::Uniform))
            p.root_sampling = RootSampling::Uniform;
        else if (s == to_string(RootSampling::BlueNoise))
            p.root_sampling = RootSampling::BlueNoise;
        else
            fail(join(path, "root_sampling"),
                 "must be \"uniform\" or \"blue_noise\", got " + describe(*v));
    }
    // Optional in every version: absent = the defaults' operators (for the defaults: all off).
    if (const auto it = j.find("shape"); it != j.end())
        p.shape = shape(*it, join(path, "shape"), defaults.shape);
    try
    {
        validate_params(p, path);
    }
    catch (const InvalidInputException& e)
    {
        fail("", e.what());
    }
    return p;
}

// Each operator is an optional object whose fields are optional too: a field that is absent keeps
// `defaults`' value, and an operator object without "enabled" is enabled (writing it turns it on).
ShapeOperators StyleReader::shape(const Json& j, const std::string& path,
                                  const ShapeOperators& defaults) const
{
    expect_object(j, path);
    reject_unknown_keys(j, path, {"curl", "wave", "twist", "clump", "frizz"});
    ShapeOperators shape = defaults;
    const auto op = [&](const char* name, std::initializer_list<const char*> known, bool& enabled,
                        std::initializer_list<std::pair<const char*, double*>> numbers,
                        ShapePhase* phase) {
        const auto it = j.find(name);
        if (it == j.end())
            return;
        const std::string op_path = join(path, name);
        expect_object(*it, op_path);
        reject_unknown_keys(*it, op_path, known);
        enabled = true;
        if (const auto e = it->find("enabled"); e != it->end())
        {
            if (!e->is_boolean())
                fail(join(op_path, "enabled"), "must be true or false, got " + describe(*e));
            enabled = e->get<bool>();
        }
        for (const auto& [key, value] : numbers)
            if (const auto v = it->find(key); v != it->end())
                *value = number(*v, join(op_path, key));
        if (phase)
            if (const auto v = it->find("phase"); v != it->end())
            {
                const std::string s = string_field(*v, join(op_path, "phase"));
                if (s == to_string(ShapePhase::Random))
                    *phase = ShapePhase::Random;
                else if (s == to_string(ShapePhase::Shared))
                    *phase = ShapePhase::Shared;
                else
                    fail(join(op_path, "phase"),
                         "must be \"random\" or \"shared\", got " + describe(*v));
            }
    };
    op("curl", {"enabled", "radius", "pitch", "phase"}, shape.curl.enabled,
       {{"radius", &shape.curl.radius}, {"pitch", &shape.curl.pitch}}, &shape.curl.phase);
    op("wave", {"enabled", "amplitude", "wavelength", "phase"}, shape.wave.enabled,
       {{"amplitude", &shape.wave.amplitude}, {"wavelength", &shape.wave.wavelength}},
       &shape.wave.phase);
    op("twist", {"enabled", "turns_per_cm"}, shape.twist.enabled,
       {{"turns_per_cm", &shape.twist.turns_per_cm}}, nullptr);
    op("clump", {"enabled", "strength", "start", "exponent"}, shape.clump.enabled,
       {{"strength", &shape.clump.strength},
        {"start", &shape.clump.start},
        {"exponent", &shape.clump.exponent}},
       nullptr);
    op("frizz", {"enabled", "amplitude", "frequency"}, shape.frizz.enabled,
       {{"amplitude", &shape.frizz.amplitude}, {"frequency", &shape.frizz.frequency}}, nullptr);
    return shape;
}

StyleDefaults StyleReader::defaults(const Json& j, const std::string& path) const
{
    expect_object(j, path);
    reject_unknown_keys(j, path, {"params", "new_wisp_length", "new_wisp_control_points"});
    StyleDefaults d;
    d.params =
        params(required(j, "params", path), join(path, "params"), DistributionParams{}, true);
    d.new_wisp_length = number(required(j, "new_wisp_length", path), join(path, "new_wisp_length"));
    if (!(d.new_wisp_length > 0.0 && d.new_wisp_length <= max_magnitude))
        fail(join(path, "new_wisp_length"),
             "must be a number in (0, 1e9], got " + format_number(d.new_wisp_length));
    d.new_wisp_control_points =
        int_in(required(j, "new_wisp_control_points", path), join(path, "new_wisp_control_points"),
               2, max_new_wisp_control_points);
    return d;
}

ControlPoint StyleReader::control_point(const Json& j, const std::string& path) const
{
    expect_object(j, path);
    reject_unknown_keys(j, path, {"position", "frame_rotation"});
    ControlPoint cp;
    cp.position = vec3(required(j, "position", path), join(path, "position"));
    if (const auto it = j.find("frame_rotation"); it != j.end())
    {
        const std::string rpath = join(path, "frame_rotation");
        if (!it->is_array() || it->size() != 4)
            fail(rpath, "must be an array of 4 numbers [w, x, y, z], got " +
                            (it->is_array() ? "an array of " + std::to_string(it->size())
                                            : describe(*it)));
        double c[4];
        for (std::size_t i = 0; i < 4; ++i)
            c[i] = number((*it)[i], index(rpath, i));
        cp.frame_rotation = unit(glm::dquat(c[0], c[1], c[2], c[3]), rpath, "quaternion");
    }
    return cp;
}

Wisp StyleReader::wisp(const Json& j, const std::string& index_path, const StyleDefaults& defaults,
                       std::string& label) const
{
    label = index_path;
    expect_object(j, label);
    Wisp w;
    // id and name first, so every later message can name the wisp.
    w.id = static_cast<std::uint32_t>(unsigned_in(required(j, "id", label), join(label, "id"), 0,
                                                  std::numeric_limits<std::uint32_t>::max()));
    label = index_path + " (id " + std::to_string(w.id) + ")";
    w.name = string_field(required(j, "name", label), join(label, "name"));
    label = index_path + " (id " + std::to_string(w.id) + " " + json_quoted(w.name) + ")";
    // (wisp_label gives the same for an earlier wisp)
    reject_unknown_keys(
        j, label,
        {"id", "name", "colour", "triangles", "control_points", "params", "seed", "mirror_of"});

    const std::string colour_path = join(label, "colour");
    const Json& colour = required(j, "colour", label);
    if (!colour.is_array() || colour.size() != 3)
        fail(colour_path, "must be an array of 3 numbers [r, g, b], got " +
                              (colour.is_array() ? "an array of " + std::to_string(colour.size())
                                                 : describe(colour)));
    for (std::size_t i = 0; i < 3; ++i)
        w.colour[i] = static_cast<float>(number_in(colour[i], index(colour_path, i), 0.0, 1.0));

    const std::string tri_path = join(label, "triangles");
    w.triangles = triangle_list(required(j, "triangles", label), tri_path);
    if (w.triangles.empty())
        fail(tri_path, "must list at least one scalp triangle");
    // Order matters (the first triangle roots the key strand), so duplicates are an error rather
    // than something to sort away.
    {
        std::unordered_map<std::uint32_t, std::size_t> first_at;
        first_at.reserve(w.triangles.size());
        for (std::size_t i = 0; i < w.triangles.size(); ++i)
            if (const auto [it, fresh] = first_at.emplace(w.triangles[i], i); !fresh)
                fail(index(tri_path, i), "triangle " + std::to_string(w.triangles[i]) +
                                             " is listed twice (also at " +
                                             index(tri_path, it->second) + ")");
    }

    const std::string cp_path = join(label, "control_points");
    const Json& cps = required(j, "control_points", label);
    expect_array(cps, cp_path);
    if (cps.size() < 2)
        fail(cp_path, "must have at least 2 control points, got " + std::to_string(cps.size()));
    if (cps.size() > max_control_points)
        fail(cp_path, "has " + std::to_string(cps.size()) + " control points, more than the " +
                          std::to_string(max_control_points) + " a key strand may have");
    for (std::size_t i = 0; i < cps.size(); ++i)
    {
        w.control_points.push_back(control_point(cps[i], index(cp_path, i)));
        // A zero-length segment has no tangent, so no styling frame.
        if (i > 0 && w.control_points[i].position == w.control_points[i - 1].position)
            fail(join(index(cp_path, i), "position"),
                 "must differ from the previous control point's position");
    }

    if (const auto it = j.find("params"); it != j.end())
        w.params = params(*it, join(label, "params"), defaults.params, false);
    else
        w.params = defaults.params;

    w.seed = seed(required(j, "seed", label), join(label, "seed"));
    // Live symmetry (optional): the mirror twin's id; the links are checked once every wisp is
    // read (check_symmetry_links).
    if (const auto it = j.find("mirror_of"); it != j.end())
        w.mirror_of = static_cast<std::uint32_t>(unsigned_in(
            *it, join(label, "mirror_of"), 0, std::numeric_limits<std::uint32_t>::max()));
    return w;
}

int StyleReader::check_version(const Json& root) const
{
    if (!root.is_object())
        fail("", "the top level must be a JSON object, got " + describe(root));

    // Format and version first: a newer file may legitimately have keys this build does not
    // know, and "too new" is the useful message then.
    const Json& format = required(root, "format", "");
    if (!format.is_string() || format.get<std::string>() != StyleDocument::format_name)
        fail("format", std::string("must be \"") + StyleDocument::format_name +
                           "\" (not a Hair Studio style file?), got " + describe(format));
    const Json& version = required(root, "version", "");
    if (!version.is_number_integer())
        fail("version", "must be an integer, got " + describe(version));
    const std::string reads = "this build reads versions " +
                              std::to_string(StyleDocument::oldest_format_version) + " to " +
                              std::to_string(StyleDocument::format_version);
    if (version.is_number_unsigned() &&
        version.get<std::uint64_t>() > static_cast<std::uint64_t>(StyleDocument::format_version))
        fail("version",
             "needs Hair Studio supporting format version " + version.dump() + "; " + reads);
    const std::int64_t v = version.get<std::int64_t>();
    if (v < StyleDocument::oldest_format_version)
        fail("version", "unknown format version " + version.dump() + "; " + reads);
    return static_cast<int>(v);
}

// The parameter lengths that format version 3 keeps in centimetres and version 2 in head units.
constexpr const char* param_length_keys[] = {"max_offset", "offset_growth", "shape_variation"};

Json StyleReader::migrate(Json root, int from_version)
{
    const int original_version = from_version;
    if (from_version == 1)
    {
        // 1 -> 2: the length unit describes the head's coordinates; it moves into `head`.
        const Json& units = required(root, "units", "");
        expect_object(units, "units");
        Json& head = root["head"];
        if (head.is_null())
            fail("head", "missing required field");
        expect_object(head, "head");
        if (head.contains("units"))
            fail("head.units",
                 "not allowed in a format version 1 file (its unit is the top-level `units`)");
        head["units"] = units;
        root.erase("units");
        from_version = 2;
    }
    if (from_version == 2)
    {
        // 2 -> 3: the parameter lengths were head units; they become centimetres, so that the
        // same numbers mean the same hair on every head. Converted with the file's own unit;
        // a value that is not a number is left for the reader to name.
        // What this step reads is where an earlier step put it: say so, as the reader does.
        if (original_version < 2)
            set_note(" (in the file as migrated from format version " +
                     std::to_string(original_version) + " to " +
                     std::to_string(StyleDocument::format_version) + ")");
        const Json& head = required(root, "head", "");
        expect_object(head, "head");
        const double cm_per_unit = units(required(head, "units", "head"), "head.units").cm_per_unit;
        const auto to_cm_in = [cm_per_unit](Json& object, const char* key) {
            if (!object.is_object())
                return;
            if (const auto it = object.find(key); it != object.end() && it->is_number())
                *it = it->get<double>() * cm_per_unit;
        };
        if (const auto d = root.find("defaults"); d != root.end() && d->is_object())
        {
            to_cm_in(*d, "new_wisp_length");
            if (const auto p = d->find("params"); p != d->end())
                for (const char* key : param_length_keys)
                    to_cm_in(*p, key);
        }
        if (const auto wisps = root.find("wisps"); wisps != root.end() && wisps->is_array())
            for (Json& w : *wisps)
                if (w.is_object())
                    if (const auto p = w.find("params"); p != w.end())
                        for (const char* key : param_length_keys)
                            to_cm_in(*p, key);
        from_version = 3;
    }
    root["version"] = from_version;
    return root;
}

StyleDocument StyleReader::read(const std::string& text)
{
    WispStream stream(*this);
    const Json root = parse(text, stream);
    return read(root, &stream);
}

StyleDocument StyleReader::read(const Json& file, WispStream* stream)
{
    const int version = check_version(file);
    Json migrated;
    if (version < StyleDocument::format_version)
    {
        migrated = migrate(file, version);
        // After a migration, paths are those of the current version: say so.
        set_note(" (in the file as migrated from format version " + std::to_string(version) +
                 " to " + std::to_string(StyleDocument::format_version) + ")");
    }
    const Json& root = version < StyleDocument::format_version ? migrated : file;

    reject_unknown_keys(root, "",
                        {"format", "version", "name", "seed", "head", "scalp", "defaults",
                         "head_collision", "live_symmetry", "wisps"},
                        true);

    StyleDocument doc;
    doc.name = string_field(required(root, "name", ""), "name");
    doc.seed = seed(required(root, "seed", ""), "seed");
    doc.head = head(required(root, "head", ""), "head");
    doc.units = units(required(root.at("head"), "units", "head"), "head.units");
    // The scalp is a set; duplicates or order carry no meaning, so they are normalised away.
    doc.scalp = triangle_list(required(root, "scalp", ""), "scalp");
    std::sort(doc.scalp.begin(), doc.scalp.end());
    doc.scalp.erase(std::unique(doc.scalp.begin(), doc.scalp.end()), doc.scalp.end());
    doc.defaults = defaults(required(root, "defaults", ""), "defaults");
    if (const auto c = root.find("head_collision"); c != root.end())
    {
        expect_object(*c, "head_collision");
        reject_unknown_keys(*c, "head_collision", {"enabled", "margin"});
        const Json& enabled = required(*c, "enabled", "head_collision");
        if (!enabled.is_boolean())
            fail("head_collision.enabled", "must be true or false, got " + describe(enabled));
        doc.collision.enabled = enabled.get<bool>();
        doc.collision.margin = number_in(required(*c, "margin", "head_collision"),
                                         "head_collision.margin", 0.0, max_head_margin_cm);
    }

    // Live symmetry (optional, on when absent).
    if (const auto it = root.find("live_symmetry"); it != root.end())
    {
        if (!it->is_boolean())
            fail("live_symmetry", "must be true or false, got " + describe(*it));
        doc.live_symmetry = it->get<bool>();
    }

    const Json& wisps = required(root, "wisps", "");
    expect_array(wisps, "wisps");
    if (stream && stream->active_)
    {
        if (stream->error_)
            throw *stream->error_;
        doc.wisps = std::move(stream->wisps_);
        check_symmetry_links(doc);
        return doc;
    }
    std::unordered_map<std::uint32_t, std::size_t> wisp_of_id;
    wisp_of_id.reserve(wisps.size());
    doc.wisps.reserve(wisps.size());
    for (std::size_t i = 0; i < wisps.size(); ++i)
        add_wisp(doc.wisps, wisp_of_id, wisps[i], i, doc.defaults);
    check_symmetry_links(doc);
    return doc;
}

void StyleReader::check_symmetry_links(const StyleDocument& doc) const
{
    try
    {
        validate_symmetry_links(doc);
    }
    catch (const DocumentException& e)
    {
        fail("", e.what());
    }
}

Json shape_json(const ShapeOperators& s)
{
    Json j = Json::object();
    j["curl"] = {{"enabled", s.curl.enabled},
                 {"radius", s.curl.radius},
                 {"pitch", s.curl.pitch},
                 {"phase", to_string(s.curl.phase)}};
    j["wave"] = {{"enabled", s.wave.enabled},
                 {"amplitude", s.wave.amplitude},
                 {"wavelength", s.wave.wavelength},
                 {"phase", to_string(s.wave.phase)}};
    j["twist"] = {{"enabled", s.twist.enabled}, {"turns_per_cm", s.twist.turns_per_cm}};
    j["clump"] = {{"enabled", s.clump.enabled},
                  {"strength", s.clump.strength},
                  {"start", s.clump.start},
                  {"exponent", s.clump.exponent}};
    j["frizz"] = {{"enabled", s.frizz.enabled},
                  {"amplitude", s.frizz.amplitude},
                  {"frequency", s.frizz.frequency}};
    return j;
}

// `with_shape`: write the shape operators (whole, disabled ones included, so that their values
// survive). A style whose operators all have their default values is written without them, byte
// for byte as before they existed.
Json params_json(const DistributionParams& p, bool with_shape)
{
    Json j = Json::object();
    j["density"] = p.density;
    j["length_sd"] = p.length_sd;
    j["max_offset"] = p.max_offset;
    j["offset_growth"] = p.offset_growth;
    j["shape_variation"] = p.shape_variation;
    j["samples_per_segment"] = p.samples_per_segment;
    j["parameterization"] = to_string(p.parameterization);
    j["root_sampling"] = to_string(p.root_sampling);
    if (with_shape)
        j["shape"] = shape_json(p.shape);
    return j;
}

Json vec3_json(const glm::dvec3& v)
{
    return Json::array({v.x, v.y, v.z});
}

// The double nearest the shortest decimal of `f`, so a colour reads 0.35 rather than
// 0.3499999940395355 in the file. Reading it back rounds the double to float, which gives `f`
// again; the check guards the (theoretical) double-rounding case by falling back to the exact
// value.
double float_for_json(float f)
{
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof(buffer), f);
    double d = 0.0;
    std::from_chars(buffer, result.ptr, d);
    return static_cast<float>(d) == f ? d : static_cast<double>(f);
}

} // namespace

StyleDocument parse_style(const std::string& json_text, const std::string& source)
{
    if (std::all_of(json_text.begin(), json_text.end(),
                    [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }))
        throw DocumentException(source + ": empty file (expected a Hair Studio style JSON object)");

    StyleReader reader(source);
    return reader.read(json_text);
}

std::string migrate_style_json(const std::string& json_text, int from_version,
                               const std::string& source)
{
    StyleReader reader(source);
    Json root = reader.parse(json_text);
    const int version = reader.check_version(root);
    if (version != from_version)
        reader.fail("version",
                    "is " + std::to_string(version) + ", not " + std::to_string(from_version));
    return reader.migrate(std::move(root), from_version).dump(2);
}

StyleDocument load_style(const std::string& path)
{
    // A FIFO, /dev/zero or a sparse file is refused before its bytes are read, and a style
    // whose parsed document would not fit the memory budget from its size.
    return parse_style(
        read_file_bounded(path, {"style", json_memory_per_byte, default_memory_budget_bytes, true}),
        path);
}

std::string serialize_style(const StyleDocument& doc)
{
    Json j = Json::object();
    j["format"] = StyleDocument::format_name;
    j["version"] = StyleDocument::format_version;
    j["name"] = doc.name;
    j["seed"] = detail::seed_json(doc.seed);
    j["head"] = {{"path", doc.head.path},
                 {"units", {{"name", doc.units.name}, {"cm_per_unit", doc.units.cm_per_unit}}},
                 {"sha256", doc.head.sha256},
                 {"symmetry_plane",
                  {{"point", vec3_json(doc.head.symmetry_plane.point)},
                   {"normal", vec3_json(doc.head.symmetry_plane.normal)}}}};
    j["scalp"] = doc.scalp;
    // A wisp writes its operators whenever the defaults have any, or it would read them back.
    const bool default_shape = doc.defaults.params.shape != ShapeOperators{};
    j["defaults"] = {{"params", params_json(doc.defaults.params, default_shape)},
                     {"new_wisp_length", doc.defaults.new_wisp_length},
                     {"new_wisp_control_points", doc.defaults.new_wisp_control_points}};
    // Written only when it differs from what a file without it means, so that styles made
    // before it existed are written byte for byte as before.
    if (!(doc.collision == HeadCollision{}))
        j["head_collision"] = {{"enabled", doc.collision.enabled},
                               {"margin", doc.collision.margin}};
    Json wisps = Json::array();
    for (const Wisp& w : doc.wisps)
    {
        Json jw = Json::object();
        jw["id"] = w.id;
        jw["name"] = w.name;
        jw["colour"] = Json::array({float_for_json(w.colour[0]), float_for_json(w.colour[1]),
                                    float_for_json(w.colour[2])});
        jw["triangles"] = w.triangles;
        Json cps = Json::array();
        for (const ControlPoint& cp : w.control_points)
        {
            const glm::dquat& q = cp.frame_rotation;
            cps.push_back({{"position", vec3_json(cp.position)},
                           {"frame_rotation", Json::array({q.w, q.x, q.y, q.z})}});
        }
        jw["control_points"] = std::move(cps);
        jw["params"] = params_json(w.params, default_shape || w.params.shape != ShapeOperators{});
        jw["seed"] = detail::seed_json(w.seed);
        if (w.mirror_of)
            jw["mirror_of"] = *w.mirror_of;
        wisps.push_back(std::move(jw));
    }
    // Live symmetry: written only where it says something (a style without links and with the
    // default setting is written as before).
    const bool linked = std::any_of(doc.wisps.begin(), doc.wisps.end(),
                                    [](const Wisp& w) { return w.mirror_of.has_value(); });
    if (linked || !doc.live_symmetry)
        j["live_symmetry"] = doc.live_symmetry;
    j["wisps"] = std::move(wisps);

    return detail::pretty_json(j) + "\n";
}

void save_style(const StyleDocument& doc, const std::string& path)
{
    write_file_atomically(path, serialize_style(doc));
}

} // namespace hair
