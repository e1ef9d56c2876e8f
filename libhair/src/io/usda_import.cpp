// USD ASCII (.usda) BasisCurves reader: a tokenizer for the text format's lexical grammar and
// a recursive-descent parser that walks layer metadata, prims, properties and values, keeping
// what hair needs and skipping the rest (balanced). Not a USD implementation: no composition,
// no value resolution beyond "default, else earliest time sample".

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "hair/base/errors.h"
#include "hair/base/input_file.h"
#include "hair/io/hair_import.h"
#include "io/hair_import_builder.h"

namespace hair {

namespace {

enum class TokenKind
{
    End,
    Identifier,
    Number,
    String,
    Asset,
    Path,
    Punct
};

struct Token
{
    TokenKind kind{TokenKind::End};
    std::string_view text; //!< String, Asset and Path without their delimiters
    std::size_t offset{0};

    bool is(char c) const { return kind == TokenKind::Punct && text.size() == 1 && text[0] == c; }
    bool is_word(std::string_view w) const { return kind == TokenKind::Identifier && text == w; }
};

class UsdaLexer
{
public:
    UsdaLexer(std::string_view text, const std::string& path) : text_(text), path_(path) {}

    const Token& peek()
    {
        if (!peeked_)
        {
            next_ = scan();
            peeked_ = true;
        }
        return next_;
    }
    Token next()
    {
        peek();
        peeked_ = false;
        return next_;
    }

    std::size_t line_of(std::size_t offset) const
    {
        const std::size_t end = std::min(offset, text_.size());
        const auto last = text_.begin() + static_cast<std::ptrdiff_t>(end);
        return 1 + static_cast<std::size_t>(std::count(text_.begin(), last, '\n'));
    }
    FormatException error(std::size_t offset, const std::string& what) const
    {
        return FormatException(path_ + ":" + std::to_string(line_of(offset)) + ": " + what);
    }

private:
    static bool is_space(char c)
    {
        return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
    }
    static bool is_alpha(char c)
    {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    }
    static bool is_digit(char c) { return c >= '0' && c <= '9'; }

    char at(std::size_t i) const { return i < text_.size() ? text_[i] : '\0'; }

    void skip_space_and_comments()
    {
        while (pos_ < text_.size())
        {
            const char c = text_[pos_];
            if (is_space(c))
                ++pos_;
            else if (c == '#' || (c == '/' && at(pos_ + 1) == '/'))
            {
                const std::size_t eol = text_.find('\n', pos_);
                pos_ = eol == std::string_view::npos ? text_.size() : eol + 1;
            }
            else if (c == '/' && at(pos_ + 1) == '*')
            {
                const std::size_t end = text_.find("*/", pos_ + 2);
                if (end == std::string_view::npos)
                    throw error(pos_, "unterminated '/*' comment");
                pos_ = end + 2;
            }
            else
                break;
        }
    }

    Token make(TokenKind kind, std::size_t start, std::size_t text_start, std::size_t text_end,
               std::size_t end)
    {
        pos_ = end;
        return {kind, text_.substr(text_start, text_end - text_start), start};
    }

    Token scan()
    {
        skip_space_and_comments();
        const std::size_t start = pos_;
        if (pos_ >= text_.size())
            return {TokenKind::End, {}, start};
        const char c = text_[pos_];
        if (c == '"' || c == '\'')
        {
            const std::string_view triple = c == '"' ? "\"\"\"" : "'''";
            if (text_.substr(pos_, 3) == triple)
            {
                const std::size_t end = text_.find(triple, pos_ + 3);
                if (end == std::string_view::npos)
                    throw error(start, "unterminated string");
                return make(TokenKind::String, start, start + 3, end, end + 3);
            }
            std::size_t i = pos_ + 1;
            while (i < text_.size() && text_[i] != c && text_[i] != '\n')
                i += text_[i] == '\\' ? 2 : 1;
            if (i >= text_.size() || text_[i] != c)
                throw error(start, "unterminated string");
            return make(TokenKind::String, start, start + 1, i, i + 1);
        }
        if (c == '@')
        {
            if (text_.substr(pos_, 3) == "@@@")
            {
                const std::size_t end = text_.find("@@@", pos_ + 3);
                if (end == std::string_view::npos)
                    throw error(start, "unterminated asset path");
                return make(TokenKind::Asset, start, start + 3, end, end + 3);
            }
            const std::size_t end = text_.find_first_of("@\n", pos_ + 1);
            if (end == std::string_view::npos || text_[end] != '@')
                throw error(start, "unterminated asset path");
            return make(TokenKind::Asset, start, start + 1, end, end + 1);
        }
        if (c == '<')
        {
            const std::size_t end = text_.find_first_of(">\n", pos_ + 1);
            if (end == std::string_view::npos || text_[end] != '>')
                throw error(start, "unterminated path '<'");
            return make(TokenKind::Path, start, start + 1, end, end + 1);
        }
        if (std::string_view("()[]{}=,:;&").find(c) != std::string_view::npos)
            return make(TokenKind::Punct, start, start, start + 1, start + 1);
        const char d = at(pos_ + 1);
        if (is_digit(c) || (c == '.' && is_digit(d)) ||
            ((c == '-' || c == '+') && (is_digit(d) || d == '.' || d == 'i' || d == 'n')))
        {
            std::size_t i = pos_ + 1;
            while (i < text_.size() && (is_digit(text_[i]) || is_alpha(text_[i]) ||
                                        text_[i] == '.' || text_[i] == '-' || text_[i] == '+'))
                ++i;
            return make(TokenKind::Number, start, start, i, i);
        }
        if (is_alpha(c))
        {
            std::size_t i = pos_ + 1;
            while (i < text_.size() &&
                   (is_alpha(text_[i]) || is_digit(text_[i]) || text_[i] == ':' || text_[i] == '.'))
                ++i;
            return make(TokenKind::Identifier, start, start, i, i);
        }
        const unsigned char u = static_cast<unsigned char>(c);
        char hex[8];
        const auto r = std::to_chars(hex, hex + sizeof hex, unsigned{u}, 16);
        throw error(start, "unexpected character " + (u >= 0x20 && u < 0x7f
                                                          ? "'" + std::string(1, c) + "'"
                                                          : "0x" + std::string(hex, r.ptr)));
    }

    std::string_view text_;
    const std::string& path_;
    std::size_t pos_{0};
    Token next_;
    bool peeked_{false};
};

std::string describe(const Token& t)
{
    switch (t.kind)
    {
    case TokenKind::End:
        return "the end of the file";
    case TokenKind::String:
        return "string \"" + std::string(t.text.substr(0, 40)) + "\"";
    case TokenKind::Asset:
        return "asset @" + std::string(t.text.substr(0, 40)) + "@";
    case TokenKind::Path:
        return "path <" + std::string(t.text.substr(0, 40)) + ">";
    default:
        return "'" + std::string(t.text.substr(0, 40)) + "'";
    }
}

// The authored data of one BasisCurves prim.
struct Curves
{
    std::size_t offset{0}; //!< of the prim's `def`
    std::string path;
    std::optional<std::vector<float>> points;
    std::optional<double> points_time; //!< set when points came from a time sample
    std::optional<std::vector<std::uint32_t>> counts;
    std::string type{"cubic"}, basis{"bezier"}, wrap{"nonperiodic"}; // the schema's fallbacks
    std::optional<std::array<float, 3>> colour;
    std::vector<float> colours; //!< a displayColor of one value a curve ("uniform")
    //! `primvars:groom_group_id` (UsdWispGroups::Primvar): the group of every curve, or of all.
    std::optional<std::vector<long long>> group_ids;
};

LengthUnit unit_from_meters_per_unit(double meters_per_unit)
{
    const double cm = 100.0 * meters_per_unit;
    for (const char* name : {"mm", "cm", "dm", "m"})
    {
        const LengthUnit unit = make_length_unit(name);
        if (std::abs(cm - unit.cm_per_unit) <= 1e-9 * unit.cm_per_unit)
            return unit;
    }
    return make_length_unit("unitless", cm);
}

class UsdaReader
{
public:
    //! Deeper nesting or longer prim paths are refused (FormatException); real files stay far
    //! below both.
    static constexpr std::size_t max_prim_depth = 256;
    static constexpr std::size_t max_prim_path = 65536;

    UsdaReader(std::string_view text, const std::string& path, const HairImportOptions& options,
               detail::StrandBuilder& out)
        : lex_(text, path), path_(path), options_(options), out_(out)
    {}

    void read()
    {
        if (lex_.peek().is('('))
        {
            lex_.next();
            metadata(true, "");
        }
        for (;;)
        {
            const Token& t = lex_.peek();
            if (t.kind == TokenKind::End)
                break;
            if (t.is(';'))
                lex_.next();
            else if (t.is_word("def") || t.is_word("over") || t.is_word("class"))
                prim("", true, 1);
            else if (t.is_word("reorder"))
                reorder();
            else
                throw lex_.error(t.offset,
                                 "expected a prim (def, over or class), got " + describe(t));
        }
        if (!meters_per_unit_)
            note("metersPerUnit is not authored: USD's fallback 0.01 (cm) is used");
        out_.file_units = unit_from_meters_per_unit(meters_per_unit_.value_or(0.01));
        for (const auto& [what, count] : counted_notes_)
            out_.notes.push_back(std::to_string(count) + " " + what);
        if (curves_prims_ == 0)
            throw FormatException(path_ + ": no 'def BasisCurves' prim with points (no hair)");
    }

private:
    void note(const std::string& text)
    {
        if (std::find(out_.notes.begin(), out_.notes.end(), text) == out_.notes.end())
            out_.notes.push_back(text);
    }

    // The message is built only on failure: expect runs for every coordinate of every point.
    Token expect(char c, const char* where, const std::string& what = std::string())
    {
        Token t = lex_.next();
        if (!t.is(c))
            throw lex_.error(t.offset, std::string("expected '") + c + "' " + where + what +
                                           ", got " + describe(t));
        return t;
    }

    Token expect_identifier(const char* what)
    {
        Token t = lex_.next();
        if (t.kind != TokenKind::Identifier)
            throw lex_.error(t.offset, std::string(what) + " expected, got " + describe(t));
        return t;
    }

    // After an opening bracket: everything up to its match, nested brackets checked.
    void skip_balanced(const Token& open)
    {
        std::vector<Token> stack{open};
        while (!stack.empty())
        {
            const Token t = lex_.next();
            if (t.kind == TokenKind::End)
                throw lex_.error(stack.back().offset,
                                 "unterminated '" + std::string(stack.back().text) + "'");
            if (t.is('(') || t.is('[') || t.is('{'))
                stack.push_back(t);
            else if (t.is(')') || t.is(']') || t.is('}'))
            {
                const char open_char = stack.back().text[0];
                const char expected = open_char == '(' ? ')' : open_char == '[' ? ']' : '}';
                if (t.text[0] != expected)
                {
                    const std::size_t line = lex_.line_of(stack.back().offset);
                    throw lex_.error(t.offset, "'" + std::string(t.text) +
                                                   "' does not close the '" +
                                                   std::string(1, open_char) + "' of line " +
                                                   std::to_string(line));
                }
                stack.pop_back();
            }
        }
    }

    void skip_value()
    {
        const Token t = lex_.next();
        if (t.is('(') || t.is('[') || t.is('{'))
            skip_balanced(t);
        else if (t.kind == TokenKind::Punct || t.kind == TokenKind::End)
            throw lex_.error(t.offset, "value expected, got " + describe(t));
        else if (t.kind == TokenKind::Asset && lex_.peek().kind == TokenKind::Path)
            lex_.next(); // @layer.usda@</Prim>
    }

    // After '(': `key = value` entries (list ops allowed), doc strings, ';' separators.
    void metadata(bool layer, const std::string& prim_path)
    {
        for (;;)
        {
            const Token t = lex_.next();
            if (t.is(')'))
                return;
            if (t.is(';') || t.kind == TokenKind::String)
                continue;
            if (t.kind != TokenKind::Identifier)
                throw lex_.error(t.offset, "metadata entry expected, got " + describe(t));
            Token key = t;
            if (key.is_word("prepend") || key.is_word("append") || key.is_word("add") ||
                key.is_word("delete") || key.is_word("reorder"))
                key = expect_identifier("metadata key");
            expect('=', "after a metadata key");
            if (layer && key.is_word("upAxis"))
            {
                const Token v = lex_.next();
                if (v.kind != TokenKind::String && v.kind != TokenKind::Identifier)
                    throw lex_.error(v.offset, "upAxis must be a token, got " + describe(v));
                out_.up_axis = std::string(v.text);
            }
            else if (layer && key.is_word("metersPerUnit"))
            {
                const Token v = lex_.next();
                const double value = number<double>(v, "metersPerUnit");
                if (!std::isfinite(value) || value <= 0.0)
                    throw lex_.error(v.offset, "metersPerUnit must be finite and > 0, got " +
                                                   std::string(v.text));
                meters_per_unit_ = value;
            }
            else
            {
                static const std::array<std::string_view, 7> arcs = {
                    "references", "payload",   "inherits",   "specializes",
                    "variants",   "subLayers", "variantSets"};
                if (std::find(arcs.begin(), arcs.end(), key.text) != arcs.end())
                    note("composition (" + std::string(key.text) +
                         (prim_path.empty() ? "" : " on " + prim_path) +
                         ", ...) is not followed: only what this file authors is read");
                skip_value();
            }
        }
    }

    void reorder()
    {
        lex_.next();
        expect_identifier("'nameChildren', 'rootPrims' or 'properties'");
        expect('=', "after reorder");
        skip_value();
    }

    template <typename T>
    T number(const Token& t, const std::string& what)
    {
        // inf and nan are identifiers to the lexer; from_chars reads them, finiteness is the
        // caller's to check.
        if (t.kind != TokenKind::Number &&
            !(t.kind == TokenKind::Identifier && (t.text == "inf" || t.text == "nan")))
            throw lex_.error(t.offset, what + ": number expected, got " + describe(t));
        T value{};
        const auto r = std::from_chars(t.text.data(), t.text.data() + t.text.size(), value);
        if (r.ec != std::errc() || r.ptr != t.text.data() + t.text.size())
            throw lex_.error(t.offset, what + ": '" + std::string(t.text) + "' is not a " +
                                           (std::is_integral_v<T> ? "integer" : "number"));
        return value;
    }

    // `[e, ...]`: `entry()` reads each e (appending it to its output) and is followed by ',' or
    // ']'; `None` reads as no value (false).
    template <typename Entry>
    bool array(const std::string& what, Entry&& entry)
    {
        if (lex_.peek().is_word("None"))
        {
            lex_.next();
            return false;
        }
        expect('[', "to open ", what);
        while (!lex_.peek().is(']'))
        {
            entry();
            if (lex_.peek().is(','))
                lex_.next();
            else if (!lex_.peek().is(']'))
                throw lex_.error(lex_.peek().offset, "expected ',' or ']' in " + what + ", got " +
                                                         describe(lex_.peek()));
        }
        lex_.next();
        return true;
    }

    // `[(x, y, z), ...]`, appended to `out`; `None` reads as no value (false).
    bool vec3_array(std::vector<float>& out, const std::string& what, std::size_t points_before)
    {
        return array(what, [&] {
            expect('(', "to open an entry of ", what);
            for (int k = 0; k < 3; ++k)
            {
                const Token t = lex_.next();
                const float v = number<float>(t, what);
                if (!std::isfinite(v))
                    throw lex_.error(t.offset, what + "[" + std::to_string(out.size() / 3) +
                                                   "] has a non-finite coordinate '" +
                                                   std::string(t.text) + "'");
                out.push_back(v);
                if (k < 2)
                    expect(',', "between coordinates of ", what);
            }
            expect(')', "to close an entry of ", what);
            if (points_before + out.size() / 3 > options_.max_points)
                throw lex_.error(lex_.peek().offset,
                                 what + ": " + std::to_string(points_before + out.size() / 3) +
                                     " points, over the limit of " +
                                     std::to_string(options_.max_points) +
                                     " (HairImportOptions::max_points)");
        });
    }

    // `[i, j, ...]` of integers in [lo, hi] (another is not `kind`), appended to `out`; `None`
    // reads as no value (false).
    template <typename T>
    bool integer_array(std::vector<T>& out, const std::string& what, long long lo, long long hi,
                       const char* kind)
    {
        return array(what, [&] {
            const Token t = lex_.next();
            const long long n = number<long long>(t, what);
            if (n < lo || n > hi)
                throw lex_.error(t.offset, what + "[" + std::to_string(out.size()) + "] is " +
                                               std::string(t.text) + ", not " + kind);
            out.push_back(static_cast<T>(n));
        });
    }

    bool count_array(std::vector<std::uint32_t>& out, const std::string& what)
    {
        return integer_array(out, what, 0, std::numeric_limits<std::uint32_t>::max(),
                             "a vertex count");
    }

    // `[i, j, ...]` of USD ints (32-bit); `None` reads as no value (false).
    bool int_array(std::vector<long long>& out, const std::string& what)
    {
        return integer_array(out, what, std::numeric_limits<std::int32_t>::min(),
                             std::numeric_limits<std::int32_t>::max(), "a 32-bit int");
    }

    std::string token_value(const std::string& what)
    {
        const Token t = lex_.next();
        if (t.kind != TokenKind::String)
            throw lex_.error(t.offset, what + ": a token string expected, got " + describe(t));
        return std::string(t.text);
    }

    // `{ time: value, ... }`: the earliest sample that has a value.
    void points_time_samples(Curves& c)
    {
        expect('{', "to open points.timeSamples");
        while (!lex_.peek().is('}'))
        {
            const Token time_token = lex_.next();
            const double time = number<double>(time_token, c.path + ".points.timeSamples");
            expect(':', "after a time sample's time");
            std::vector<float> sample;
            const bool has_value = vec3_array(sample, c.path + ".points", out_.point_count());
            if (has_value && (!c.points_time || time < *c.points_time) &&
                !(c.points && !c.points_time))
            {
                c.points = std::move(sample);
                c.points_time = time;
            }
            if (lex_.peek().is(','))
                lex_.next();
            else if (!lex_.peek().is('}'))
                throw lex_.error(lex_.peek().offset, "expected ',' or '}' in time samples, got " +
                                                         describe(lex_.peek()));
        }
        lex_.next();
    }

    void property(Curves* curves)
    {
        Token t = lex_.next();
        if (t.is_word("prepend") || t.is_word("append") || t.is_word("add") || t.is_word("delete"))
            t = lex_.next();
        while (t.is_word("custom") || t.is_word("uniform") || t.is_word("varying") ||
               t.is_word("config"))
            t = lex_.next();
        if (t.is_word("rel"))
        {
            expect_identifier("relationship name");
            if (lex_.peek().is('='))
            {
                lex_.next();
                skip_value();
            }
            if (lex_.peek().is('('))
                skip_balanced(lex_.next());
            return;
        }
        if (t.kind != TokenKind::Identifier)
            throw lex_.error(t.offset, "property or prim expected, got " + describe(t));
        if (lex_.peek().is('['))
        {
            lex_.next();
            expect(']', "after '[' of an array type");
        }
        const Token name = expect_identifier("attribute name");
        if (name.text == "xformOpOrder")
            note("xformOps are not applied: points are read in their prim's own space");
        if (lex_.peek().is('='))
        {
            lex_.next();
            if (curves)
                curves_value(*curves, name.text);
            else
                skip_value();
        }
        if (lex_.peek().is('('))
            skip_balanced(lex_.next());
    }

    void curves_value(Curves& c, std::string_view name)
    {
        if (name == "points")
        {
            std::vector<float> points;
            if (vec3_array(points, c.path + ".points", out_.point_count()))
            {
                c.points = std::move(points);
                c.points_time.reset();
            }
        }
        else if (name == "points.timeSamples")
            points_time_samples(c);
        else if (name == "curveVertexCounts")
        {
            std::vector<std::uint32_t> counts;
            if (count_array(counts, c.path + ".curveVertexCounts"))
                c.counts = std::move(counts);
        }
        else if (name == "type")
            c.type = token_value(c.path + ".type");
        else if (name == "basis")
            c.basis = token_value(c.path + ".basis");
        else if (name == "wrap")
            c.wrap = token_value(c.path + ".wrap");
        else if (name == "primvars:displayColor")
        {
            std::vector<float> colours;
            if (lex_.peek().is('('))
            {
                // A single color3f written as a tuple rather than an array.
                skip_value();
            }
            else if (vec3_array(colours, c.path + ".primvars:displayColor", 0))
            {
                if (colours.size() == 3)
                    c.colour = std::array<float, 3>{colours[0], colours[1], colours[2]};
                else
                    c.colours = std::move(colours);
            }
        }
        else if (name == "primvars:groom_group_id")
        {
            std::vector<long long> ids;
            if (int_array(ids, c.path + ".primvars:groom_group_id"))
                c.group_ids = std::move(ids);
        }
        else
            skip_value();
    }

    // `depth`: 1 for a root prim. Prims are parsed recursively, and each keeps its path: the
    // limits keep a hostile nesting from exhausting the stack or, through the paths, memory.
    void prim(const std::string& parent, bool concrete_parent, std::size_t depth)
    {
        const Token specifier = lex_.next();
        if (depth > max_prim_depth)
            throw lex_.error(specifier.offset, "prims nested deeper than " +
                                                   std::to_string(max_prim_depth) + " levels");
        Token t = lex_.next();
        std::string type;
        if (t.kind == TokenKind::Identifier)
        {
            type = std::string(t.text);
            t = lex_.next();
        }
        if (t.kind != TokenKind::String)
            throw lex_.error(t.offset, "prim name (a string) expected, got " + describe(t));
        if (parent.size() + 1 + t.text.size() > max_prim_path)
            throw lex_.error(t.offset, "prim path longer than " + std::to_string(max_prim_path) +
                                           " characters");
        const std::string path = parent + "/" + std::string(t.text);
        const bool concrete = concrete_parent && specifier.is_word("def");
        if (lex_.peek().is('('))
        {
            lex_.next();
            metadata(false, path);
        }
        expect('{', "to open prim ", path);

        std::optional<Curves> curves;
        if (type == "BasisCurves")
        {
            if (concrete)
            {
                curves.emplace();
                curves->offset = specifier.offset;
                curves->path = path;
            }
            else
                ++counted_notes_["BasisCurves prims in 'over' or 'class' specs not read"];
        }
        else if (type == "NurbsCurves" || type == "HermiteCurves")
            ++counted_notes_[type + " prims not read (only BasisCurves)"];

        for (;;)
        {
            const Token& next = lex_.peek();
            if (next.kind == TokenKind::End)
                throw lex_.error(specifier.offset, "prim " + path + " is not closed (missing '}')");
            if (next.is('}'))
            {
                lex_.next();
                break;
            }
            if (next.is(';'))
                lex_.next();
            else if (next.is_word("def") || next.is_word("over") || next.is_word("class"))
                prim(path, concrete, depth + 1);
            else if (next.is_word("variantSet"))
            {
                lex_.next();
                const Token name = lex_.next();
                if (name.kind != TokenKind::String)
                    throw lex_.error(name.offset,
                                     "variant set name expected, got " + describe(name));
                expect('=', "after the variant set name");
                skip_balanced(expect('{', "to open the variant set"));
                note("variant sets are not read");
            }
            else if (next.is_word("reorder"))
                reorder();
            else
                property(curves ? &*curves : nullptr);
        }
        if (curves)
            add_curves(*curves);
    }

    void add_curves(Curves& c)
    {
        if (!c.points && !c.counts)
        {
            ++counted_notes_["BasisCurves prims without points or curveVertexCounts skipped"];
            return;
        }
        if (!c.points)
            throw lex_.error(c.offset, "prim " + c.path + ": curveVertexCounts without points");
        if (!c.counts)
            throw lex_.error(c.offset, "prim " + c.path + ": points without curveVertexCounts");
        std::uint64_t total = 0;
        for (std::uint32_t n : *c.counts)
            total += n;
        const std::size_t points = c.points->size() / 3;
        if (total != points)
            throw lex_.error(c.offset, "prim " + c.path + ": curveVertexCounts sum to " +
                                           std::to_string(total) + " but points has " +
                                           std::to_string(points) + " entries");
        if (c.points_time)
            ++counted_notes_["BasisCurves prims read from their earliest points time sample"];
        if (c.type != "linear")
            ++counted_notes_[c.type + " " + c.basis +
                             " BasisCurves prims read as their control points"];
        if (c.wrap == "periodic")
            ++counted_notes_["periodic BasisCurves prims read as open polylines"];
        const std::size_t curve_count = c.counts->size();
        if (c.group_ids && c.group_ids->size() == curve_count && curve_count > 0)
        {
            add_grouped_curves(c);
            return;
        }
        if (c.group_ids)
            ++counted_notes_["primvars:groom_group_id ignored where it does not have one value a "
                             "curve"];
        out_.groups.push_back(
            {c.path, out_.strand_count(), c.colour.value_or(std::array<float, 3>{}), {}});
        if (out_.points.empty())
            out_.points = std::move(*c.points);
        else
            out_.points.insert(out_.points.end(), c.points->begin(), c.points->end());
        std::uint32_t end = out_.offsets.back();
        for (std::uint32_t n : *c.counts)
        {
            end += n;
            out_.offsets.push_back(end);
        }
        ++curves_prims_;
    }

    // A prim whose curves say their group (UsdWispGroups::Primvar, or a groom from elsewhere):
    // one group per id, in the order the ids first appear, each holding its curves in file order
    // (curves of one id need not be adjacent in the file; in a group they are). Named
    // `<prim path>:groom_group_id=<id>`; the ids are the wisp ids when they are all >= 0 and
    // distinct, as they are.
    void add_grouped_curves(const Curves& c)
    {
        const std::vector<std::uint32_t>& counts = *c.counts;
        const std::vector<long long>& ids = *c.group_ids;
        std::vector<std::size_t> first_point(counts.size() + 1, 0);
        for (std::size_t i = 0; i < counts.size(); ++i)
            first_point[i + 1] = first_point[i] + counts[i];
        std::vector<long long> order_of_ids;
        std::map<long long, std::vector<std::size_t>> curves_of;
        for (std::size_t i = 0; i < ids.size(); ++i)
        {
            auto [it, added] = curves_of.try_emplace(ids[i]);
            if (added)
                order_of_ids.push_back(ids[i]);
            it->second.push_back(i);
        }
        const bool per_curve_colour = c.colours.size() == 3 * counts.size();
        if (!per_curve_colour && !c.colours.empty())
            ++counted_notes_["primvars:displayColor of neither one value nor one a curve ignored"];
        out_.points.reserve(out_.points.size() + c.points->size());
        for (const long long id : order_of_ids)
        {
            const std::vector<std::size_t>& curves = curves_of[id];
            std::array<float, 3> colour = c.colour.value_or(std::array<float, 3>{});
            if (per_curve_colour)
                std::copy_n(c.colours.begin() + 3 * std::ptrdiff_t(curves.front()), 3,
                            colour.begin());
            std::optional<std::uint32_t> wisp_id;
            if (id >= 0)
                wisp_id = static_cast<std::uint32_t>(id);
            out_.groups.push_back({c.path + ":groom_group_id=" + std::to_string(id),
                                   out_.strand_count(), colour, wisp_id});
            for (const std::size_t i : curves)
            {
                out_.points.insert(out_.points.end(),
                                   c.points->begin() + 3 * std::ptrdiff_t(first_point[i]),
                                   c.points->begin() + 3 * std::ptrdiff_t(first_point[i + 1]));
                out_.end_strand();
            }
        }
        ++curves_prims_;
    }

    UsdaLexer lex_;
    const std::string& path_;
    const HairImportOptions& options_;
    detail::StrandBuilder& out_;
    std::optional<double> meters_per_unit_;
    std::map<std::string, std::size_t> counted_notes_;
    std::size_t curves_prims_{0};
};

} // namespace

ImportedHair read_usda_curves(const std::string& path, const HairImportOptions& options)
{
    detail::check_import_options(options);
    // Decided from the first bytes before the file is read (a crate file is binary: named as one
    // before the NUL bytes in it are).
    const std::string first = read_file_prefix(path, 8);
    if (first.empty())
        throw FormatException(path + ": empty file");
    if (first == "PXR-USDC")
        throw FormatException(path + ": byte 0: a binary USD (crate) file; only USD ASCII is "
                                     "read (convert it with usdcat -o FILE.usda)");
    if (first.rfind("#usda", 0) != 0)
        throw FormatException(path + ":1: not a USD ASCII file (no '#usda 1.0' header)");
    const std::string text = detail::read_whole_file(path, "USDA hair");
    detail::StrandBuilder b;
    UsdaReader(text, path, options, b).read();
    return detail::finish_import(std::move(b), HairFileFormat::Usda, path, options);
}

} // namespace hair
