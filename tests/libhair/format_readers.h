#pragma once

// Small readers for the formats hair_export writes, written from the format descriptions and
// not from the writers, so that a test can check an exported file on its own terms. They throw
// std::runtime_error naming the file and what is wrong; they are strict about sizes and
// tolerant about layout (whitespace, comments, unknown OBJ statements or USD fields).

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace hair::test {

namespace detail {

inline std::string read_bytes(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw std::runtime_error("cannot open '" + path + "'");
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline float parse_float(std::string_view text, const std::string& where)
{
    float value = 0.0f;
    const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
    if (result.ec != std::errc() || result.ptr != text.data() + text.size())
        throw std::runtime_error(where + ": '" + std::string(text) + "' is not a float");
    return value;
}

inline double parse_double(std::string_view text, const std::string& where)
{
    double value = 0.0;
    const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
    if (result.ec != std::errc() || result.ptr != text.data() + text.size())
        throw std::runtime_error(where + ": '" + std::string(text) + "' is not a number");
    return value;
}

inline long long parse_integer(std::string_view text, const std::string& where)
{
    long long value = 0;
    const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
    if (result.ec != std::errc() || result.ptr != text.data() + text.size())
        throw std::runtime_error(where + ": '" + std::string(text) + "' is not an integer");
    return value;
}

} // namespace detail

// ---------------------------------------------------------------------------------------------
// HAIR (http://www.cemyuksel.com/research/hairmodels/)

//! A HAIR file: its header fields and arrays. Absent arrays are empty.
struct HairFileData
{
    std::uint32_t strand_count{0};
    std::uint32_t point_count{0};
    std::uint32_t flags{0};
    std::uint32_t default_segments{0};
    float default_thickness{0.0f};
    float default_transparency{0.0f};
    std::array<float, 3> default_colour{0.0f, 0.0f, 0.0f};
    std::string info;                        //!< the info field up to its first NUL
    std::vector<std::uint32_t> strand_sizes; //!< points per strand (segments + 1), always filled
    std::vector<std::uint16_t> segments;     //!< the segments array as stored
    std::vector<float> points;               //!< xyz per point
    std::vector<float> thickness;            //!< per point
    std::vector<float> transparency;         //!< per point
    std::vector<float> colours;              //!< rgb per point
};

inline HairFileData parse_hair(const std::string& bytes, const std::string& where = "HAIR data")
{
    constexpr std::size_t header_size = 128;
    if (bytes.size() < header_size)
        throw std::runtime_error(where + ": " + std::to_string(bytes.size()) +
                                 " bytes, shorter than the 128-byte header");
    if (bytes.compare(0, 4, "HAIR") != 0)
        throw std::runtime_error(where + ": signature is not 'HAIR'");
    std::size_t pos = 4;
    auto u32 = [&] {
        std::uint32_t v = 0;
        for (int i = 0; i < 4; ++i)
            v |= std::uint32_t{static_cast<unsigned char>(bytes[pos + i])} << (8 * i);
        pos += 4;
        return v;
    };
    auto u16 = [&] {
        const auto v = static_cast<std::uint16_t>(static_cast<unsigned char>(bytes[pos]) |
                                                  static_cast<unsigned char>(bytes[pos + 1]) << 8);
        pos += 2;
        return v;
    };
    auto f32 = [&] {
        const std::uint32_t bits = u32();
        float v = 0.0f;
        std::memcpy(&v, &bits, sizeof v);
        return v;
    };

    HairFileData data;
    data.strand_count = u32();
    data.point_count = u32();
    data.flags = u32();
    data.default_segments = u32();
    data.default_thickness = f32();
    data.default_transparency = f32();
    for (float& c : data.default_colour)
        c = f32();
    const std::string info_field = bytes.substr(pos, 88);
    data.info = info_field.substr(0, info_field.find('\0'));
    pos = header_size;

    if (data.flags & ~std::uint32_t{0x1f})
        throw std::runtime_error(where + ": unknown bits in the array flags");
    const bool has_segments = data.flags & 1u, has_points = data.flags & 2u,
               has_thickness = data.flags & 4u, has_transparency = data.flags & 8u,
               has_colours = data.flags & 16u;
    const std::size_t n = data.point_count;
    const std::size_t expected = header_size +
                                 (has_segments ? 2 * std::size_t{data.strand_count} : 0) +
                                 (has_points ? 12 * n : 0) + (has_thickness ? 4 * n : 0) +
                                 (has_transparency ? 4 * n : 0) + (has_colours ? 12 * n : 0);
    if (bytes.size() != expected)
        throw std::runtime_error(where + ": " + std::to_string(bytes.size()) +
                                 " bytes, the header announces " + std::to_string(expected));

    std::size_t total = 0;
    for (std::uint32_t s = 0; s < data.strand_count; ++s)
    {
        const std::uint32_t segments = has_segments ? u16() : data.default_segments;
        if (has_segments)
            data.segments.push_back(static_cast<std::uint16_t>(segments));
        data.strand_sizes.push_back(segments + 1);
        total += segments + 1;
    }
    if (total != n)
        throw std::runtime_error(where + ": strands hold " + std::to_string(total) +
                                 " points, the header says " + std::to_string(n));
    auto floats = [&](bool present, std::size_t count, std::vector<float>& out) {
        if (!present)
            return;
        out.resize(count);
        for (float& v : out)
            v = f32();
    };
    floats(has_points, 3 * n, data.points);
    floats(has_thickness, n, data.thickness);
    floats(has_transparency, n, data.transparency);
    floats(has_colours, 3 * n, data.colours);
    return data;
}

inline HairFileData read_hair_file(const std::string& path)
{
    return parse_hair(detail::read_bytes(path), path);
}

// ---------------------------------------------------------------------------------------------
// OBJ polylines

//! An `o` statement and the `l` elements that follow it.
struct ObjObject
{
    std::string name;
    std::uint32_t first_element{0};
    std::uint32_t element_count{0};
};

//! The `v` and `l` statements of an OBJ file as written, one entry per `l` element (a strand or,
//! in the segments layout, one segment of one); faces and other statements are ignored.
struct ObjPolylines
{
    std::vector<float> points;                //!< xyz per `v`
    std::vector<std::uint32_t> element_sizes; //!< indices per `l`
    std::vector<std::uint32_t> indices;       //!< 0-based vertex indices of all `l`, in order
    std::vector<ObjObject> objects;           //!< in file order
    std::vector<std::string> comments;        //!< `#` lines without the `#`
    std::size_t point_count() const { return points.size() / 3; }
};

inline ObjPolylines parse_obj(const std::string& text, const std::string& where = "OBJ data")
{
    ObjPolylines obj;
    std::istringstream lines(text);
    std::string line;
    std::size_t line_number = 0;
    while (std::getline(lines, line))
    {
        ++line_number;
        const std::string at = where + ":" + std::to_string(line_number);
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        std::vector<std::string_view> words;
        std::string_view rest = line;
        if (!rest.empty() && rest.front() == '#')
        {
            obj.comments.emplace_back(rest.substr(1));
            continue;
        }
        while (!rest.empty())
        {
            const std::size_t start = rest.find_first_not_of(" \t");
            if (start == std::string_view::npos)
                break;
            rest.remove_prefix(start);
            const std::size_t end = std::min(rest.find_first_of(" \t"), rest.size());
            words.push_back(rest.substr(0, end));
            rest.remove_prefix(end);
        }
        if (words.empty())
            continue;
        if (words[0] == "v")
        {
            // A fourth (w) coordinate is allowed by OBJ and ignored here.
            if (words.size() != 4 && words.size() != 5)
                throw std::runtime_error(at + ": 'v' needs 3 coordinates");
            for (int k = 1; k <= 3; ++k)
                obj.points.push_back(detail::parse_float(words[k], at));
        }
        else if (words[0] == "l")
        {
            if (words.size() < 3)
                throw std::runtime_error(at + ": 'l' needs at least 2 vertices");
            for (std::size_t k = 1; k < words.size(); ++k)
            {
                // `l v/vt` references keep only the vertex; negative ones count back from the end.
                const std::string_view ref = words[k].substr(0, words[k].find('/'));
                const long long i = detail::parse_integer(ref, at);
                const long long count = static_cast<long long>(obj.point_count());
                const long long zero_based = i > 0 ? i - 1 : count + i;
                if (i == 0 || zero_based < 0 || zero_based >= count)
                    throw std::runtime_error(at + ": vertex index " + std::string(ref) +
                                             " out of range (" + std::to_string(count) +
                                             " vertices so far)");
                obj.indices.push_back(static_cast<std::uint32_t>(zero_based));
            }
            obj.element_sizes.push_back(static_cast<std::uint32_t>(words.size() - 1));
            if (!obj.objects.empty())
                ++obj.objects.back().element_count;
        }
        else if (words[0] == "o")
        {
            obj.objects.push_back({words.size() > 1 ? std::string(words[1]) : std::string(),
                                   static_cast<std::uint32_t>(obj.element_sizes.size()), 0});
        }
    }
    return obj;
}

inline ObjPolylines read_obj_polylines(const std::string& path)
{
    return parse_obj(detail::read_bytes(path), path);
}

// ---------------------------------------------------------------------------------------------
// USDA: a tolerant reader of the subset hair_export writes (stage metadata, nested `def`s,
// attributes with scalar, tuple and array values and their metadata). Not a USD implementation:
// no composition, variants, time samples or relationships' targets.

//! A parsed value. Numbers keep their text so they can be read back as float or double exactly.
struct UsdaValue
{
    enum class Kind
    {
        Number,
        String,
        Token,
        Path,
        Tuple,
        Array,
        Dictionary
    };
    Kind kind{Kind::Token};
    std::string text;             //!< Number, String (unquoted), Token or Path
    std::vector<UsdaValue> items; //!< Tuple and Array elements

    float as_float() const { return detail::parse_float(text, "usda value"); }
    double as_double() const { return detail::parse_double(text, "usda value"); }
    //! The floats of a number, a tuple or an array of either, flattened.
    std::vector<float> floats() const
    {
        std::vector<float> out;
        append_floats(out);
        return out;
    }

private:
    void append_floats(std::vector<float>& out) const
    {
        if (kind == Kind::Number)
            out.push_back(as_float());
        else if (kind == Kind::Tuple || kind == Kind::Array)
            for (const UsdaValue& item : items)
                item.append_floats(out);
        else
            throw std::runtime_error("usda value '" + text + "' is not numeric");
    }
};

using UsdaMetadata = std::map<std::string, UsdaValue>;

struct UsdaAttribute
{
    bool uniform{false};
    std::string type; //!< e.g. "point3f[]"
    std::string name; //!< e.g. "primvars:displayColor"
    std::optional<UsdaValue> value;
    UsdaMetadata metadata;
};

struct UsdaPrim
{
    std::string specifier; //!< def, over or class
    std::string type;      //!< may be empty
    std::string name;
    UsdaMetadata metadata;
    std::vector<UsdaAttribute> attributes;
    std::vector<UsdaPrim> children;

    const UsdaAttribute* attribute(const std::string& attribute_name) const
    {
        for (const UsdaAttribute& a : attributes)
            if (a.name == attribute_name)
                return &a;
        return nullptr;
    }
};

struct UsdaStage
{
    UsdaMetadata metadata;
    std::vector<UsdaPrim> prims;
};

namespace detail {

class UsdaParser
{
public:
    UsdaParser(const std::string& text, std::string where) : text_(text), where_(std::move(where))
    {}

    UsdaStage parse()
    {
        if (text_.rfind("#usda 1.0", 0) != 0)
            throw error("does not start with '#usda 1.0'");
        pos_ = text_.find('\n');
        UsdaStage stage;
        if (peek() == "(")
            stage.metadata = metadata();
        while (!peek().empty())
            stage.prims.push_back(prim());
        return stage;
    }

private:
    std::runtime_error error(const std::string& what) const
    {
        const auto line =
            1 +
            std::count(text_.begin(),
                       text_.begin() + static_cast<std::ptrdiff_t>(std::min(pos_, text_.size())),
                       '\n');
        return std::runtime_error(where_ + ":" + std::to_string(line) + ": " + what);
    }

    static bool is_punct(char c)
    {
        return c == '(' || c == ')' || c == '[' || c == ']' || c == '{' || c == '}' || c == '=' ||
               c == ',' || c == ';';
    }

    void skip_space()
    {
        while (pos_ < text_.size())
        {
            const char c = text_[pos_];
            if (c == '#')
                pos_ = std::min(text_.find('\n', pos_), text_.size());
            else if (c == ' ' || c == '\t' || c == '\n' || c == '\r')
                ++pos_;
            else
                break;
        }
    }

    // Tokens: punctuation, "strings" (returned with their quotes), <paths>, and words (anything
    // else up to whitespace or punctuation: identifiers, numbers, namespaced names).
    std::string_view scan(std::size_t& end)
    {
        skip_space();
        if (pos_ >= text_.size())
        {
            end = pos_;
            return {};
        }
        const char c = text_[pos_];
        std::size_t e = pos_ + 1;
        if (c == '"' || c == '\'')
        {
            while (e < text_.size() && text_[e] != c)
                e += text_[e] == '\\' ? 2 : 1;
            if (e >= text_.size())
                throw error("unterminated string");
            ++e;
        }
        else if (c == '<')
        {
            e = text_.find('>', pos_);
            if (e == std::string::npos)
                throw error("unterminated path");
            ++e;
        }
        else if (!is_punct(c))
        {
            while (e < text_.size() && !is_punct(text_[e]) && text_[e] != ' ' && text_[e] != '\t' &&
                   text_[e] != '\n' && text_[e] != '\r' && text_[e] != '"')
                ++e;
        }
        end = e;
        return std::string_view(text_).substr(pos_, e - pos_);
    }
    std::string_view peek()
    {
        std::size_t end = 0;
        return scan(end);
    }
    std::string next()
    {
        std::size_t end = 0;
        const std::string token(scan(end));
        pos_ = end;
        return token;
    }
    void expect(std::string_view token)
    {
        const std::string got = next();
        if (got != token)
            throw error("expected '" + std::string(token) + "', got '" + got + "'");
    }
    static bool is_string(std::string_view t)
    {
        return !t.empty() && (t[0] == '"' || t[0] == '\'');
    }
    static std::string unquote(std::string_view t)
    {
        return std::string(t.substr(1, t.size() - 2));
    }

    UsdaValue value()
    {
        const std::string t = next();
        UsdaValue v;
        if (t.empty())
            throw error("value expected at end of file");
        if (t == "(" || t == "[")
        {
            v.kind = t == "(" ? UsdaValue::Kind::Tuple : UsdaValue::Kind::Array;
            const std::string close = t == "(" ? ")" : "]";
            while (peek() != close)
            {
                v.items.push_back(value());
                if (peek() == ",")
                    next();
                else if (peek() != close)
                    throw error("expected ',' or '" + close + "' in a list");
            }
            next();
        }
        else if (t == "{")
        {
            // Dictionaries and time samples are skipped, balanced.
            v.kind = UsdaValue::Kind::Dictionary;
            for (int depth = 1; depth > 0;)
            {
                const std::string inner = next();
                if (inner.empty())
                    throw error("unterminated '{'");
                depth += inner == "{" ? 1 : inner == "}" ? -1 : 0;
            }
        }
        else if (is_string(t))
        {
            v.kind = UsdaValue::Kind::String;
            v.text = unquote(t);
        }
        else if (t[0] == '<')
        {
            v.kind = UsdaValue::Kind::Path;
            v.text = t.substr(1, t.size() - 2);
        }
        else if (is_punct(t[0]))
        {
            throw error("unexpected '" + t + "'");
        }
        else
        {
            const char c = t[0];
            const bool number = (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' ||
                                t == "inf" || t == "nan";
            v.kind = number ? UsdaValue::Kind::Number : UsdaValue::Kind::Token;
            v.text = t;
        }
        return v;
    }

    // `( key = value ... )`; a bare string is the doc string; list-op keywords are dropped.
    UsdaMetadata metadata()
    {
        expect("(");
        UsdaMetadata meta;
        while (peek() != ")")
        {
            std::string key = next();
            if (key.empty())
                throw error("unterminated metadata");
            if (is_string(key))
            {
                meta["doc"] = UsdaValue{UsdaValue::Kind::String, unquote(key), {}};
                continue;
            }
            if (key == "prepend" || key == "append" || key == "add" || key == "delete" ||
                key == "reorder")
                key = next();
            expect("=");
            meta[key] = value();
            if (peek() == ";" || peek() == ",")
                next();
        }
        next();
        return meta;
    }

    UsdaPrim prim()
    {
        UsdaPrim p;
        p.specifier = next();
        if (p.specifier != "def" && p.specifier != "over" && p.specifier != "class")
            throw error("expected def, over or class, got '" + p.specifier + "'");
        std::string t = next();
        if (!is_string(t))
        {
            p.type = t;
            t = next();
        }
        if (!is_string(t))
            throw error("prim name expected, got '" + t + "'");
        p.name = unquote(t);
        if (peek() == "(")
            p.metadata = metadata();
        expect("{");
        while (peek() != "}")
        {
            const std::string_view head = peek();
            if (head.empty())
                throw error("unterminated prim '" + p.name + "'");
            if (head == "def" || head == "over" || head == "class")
                p.children.push_back(prim());
            else
                p.attributes.push_back(attribute());
        }
        next();
        return p;
    }

    UsdaAttribute attribute()
    {
        UsdaAttribute a;
        std::string t = next();
        while (t == "custom" || t == "uniform" || t == "varying")
        {
            a.uniform = a.uniform || t == "uniform";
            t = next();
        }
        if (t == "rel")
            a.type = t;
        else
        {
            a.type = t;
            if (peek() == "[")
            {
                next();
                expect("]");
                a.type += "[]";
            }
        }
        a.name = next();
        if (a.name.empty() || is_punct(a.name[0]) || is_string(a.name))
            throw error("attribute name expected after '" + a.type + "'");
        if (peek() == "=")
        {
            next();
            a.value = value();
        }
        if (peek() == "(")
            a.metadata = metadata();
        return a;
    }

    const std::string& text_;
    std::string where_;
    std::size_t pos_{0};
};

} // namespace detail

inline UsdaStage parse_usda(const std::string& text, const std::string& where = "USDA data")
{
    return detail::UsdaParser(text, where).parse();
}

inline UsdaStage read_usda(const std::string& path)
{
    return parse_usda(detail::read_bytes(path), path);
}

//! One BasisCurves prim, its arrays flattened. Absent attributes are empty.
struct UsdaCurves
{
    std::string path; //!< e.g. "/Hair/wisp_3"
    std::string name;
    std::string type; //!< the `type` token, e.g. "linear"
    std::vector<std::uint32_t> curve_vertex_counts;
    std::vector<float> points; //!< xyz
    std::vector<float> widths;
    std::string widths_interpolation;
    std::vector<float> display_color; //!< rgb
    std::string display_color_interpolation;
    std::vector<long long> groom_group_id; //!< primvars:groom_group_id
    std::string groom_group_id_interpolation;
    std::vector<float> extent;           //!< min xyz, max xyz
    std::vector<std::string> attributes; //!< every attribute's name, in file order
};

//! The stage metadata hair_export writes and every BasisCurves prim, in depth-first file order.
struct UsdaCurvesFile
{
    std::string default_prim;
    std::string up_axis;
    std::optional<double> meters_per_unit;
    std::vector<std::string> root_prims; //!< names of the top-level prims
    std::vector<UsdaCurves> curves;
};

namespace detail {

inline void collect_curves(const UsdaPrim& prim, const std::string& parent,
                           std::vector<UsdaCurves>& out)
{
    const std::string path = parent + "/" + prim.name;
    if (prim.type == "BasisCurves")
    {
        UsdaCurves c;
        c.path = path;
        c.name = prim.name;
        const std::string where = "prim " + path;
        if (const UsdaAttribute* a = prim.attribute("type"); a && a->value)
            c.type = a->value->text;
        if (const UsdaAttribute* a = prim.attribute("curveVertexCounts"); a && a->value)
            for (const UsdaValue& v : a->value->items)
            {
                const long long n = parse_integer(v.text, where + " curveVertexCounts");
                if (n < 0)
                    throw std::runtime_error(where + ": negative curveVertexCounts entry");
                c.curve_vertex_counts.push_back(static_cast<std::uint32_t>(n));
            }
        if (const UsdaAttribute* a = prim.attribute("points"); a && a->value)
            c.points = a->value->floats();
        if (const UsdaAttribute* a = prim.attribute("widths"); a && a->value)
        {
            c.widths = a->value->floats();
            if (auto it = a->metadata.find("interpolation"); it != a->metadata.end())
                c.widths_interpolation = it->second.text;
        }
        if (const UsdaAttribute* a = prim.attribute("primvars:displayColor"); a && a->value)
        {
            c.display_color = a->value->floats();
            if (auto it = a->metadata.find("interpolation"); it != a->metadata.end())
                c.display_color_interpolation = it->second.text;
        }
        if (const UsdaAttribute* a = prim.attribute("primvars:groom_group_id"); a && a->value)
        {
            for (const UsdaValue& v : a->value->items)
                c.groom_group_id.push_back(parse_integer(v.text, where + " groom_group_id"));
            if (auto it = a->metadata.find("interpolation"); it != a->metadata.end())
                c.groom_group_id_interpolation = it->second.text;
        }
        if (const UsdaAttribute* a = prim.attribute("extent"); a && a->value)
            c.extent = a->value->floats();
        for (const UsdaAttribute& a : prim.attributes)
            c.attributes.push_back(a.name);
        std::size_t total = 0;
        for (std::uint32_t n : c.curve_vertex_counts)
            total += n;
        if (3 * total != c.points.size())
            throw std::runtime_error(where + ": curveVertexCounts sum to " + std::to_string(total) +
                                     " but points has " + std::to_string(c.points.size() / 3) +
                                     " entries");
        out.push_back(std::move(c));
    }
    for (const UsdaPrim& child : prim.children)
        collect_curves(child, path, out);
}

} // namespace detail

inline UsdaCurvesFile read_usda_curves(const std::string& path)
{
    const UsdaStage stage = read_usda(path);
    UsdaCurvesFile file;
    if (auto it = stage.metadata.find("defaultPrim"); it != stage.metadata.end())
        file.default_prim = it->second.text;
    if (auto it = stage.metadata.find("upAxis"); it != stage.metadata.end())
        file.up_axis = it->second.text;
    if (auto it = stage.metadata.find("metersPerUnit"); it != stage.metadata.end())
        file.meters_per_unit = it->second.as_double();
    for (const UsdaPrim& prim : stage.prims)
    {
        file.root_prims.push_back(prim.name);
        detail::collect_curves(prim, "", file.curves);
    }
    return file;
}

} // namespace hair::test
