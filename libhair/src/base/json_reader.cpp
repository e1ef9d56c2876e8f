#include "base/json_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <system_error>
#include <vector>

#include "hair/base/errors.h"
#include "hair/base/text.h"
#include "hair/generation/memory_budget.h"

namespace hair::detail {

namespace {

constexpr std::uint64_t max_exact_json_integer = (std::uint64_t{1} << 53) - 1;

bool is_scalar(const Json& j)
{
    return !j.is_object() && !j.is_array();
}

// nlohmann's pretty printer puts every number on its own line; arrays of scalars (positions,
// triangle lists) read far better on one line. Doubles are printed shortest-round-trip (with ".0"
// on whole numbers and "-0.0" kept).
void write_pretty(const Json& j, int indent, std::string& out)
{
    const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
    if (j.is_object() && !j.empty())
    {
        out += "{\n";
        bool first = true;
        for (const auto& [key, value] : j.items())
        {
            out += first ? "" : ",\n";
            first = false;
            out += pad + json_quoted(key) + ": ";
            write_pretty(value, indent + 2, out);
        }
        out += "\n" + std::string(static_cast<std::size_t>(indent), ' ') + "}";
    }
    else if (j.is_array() && !j.empty())
    {
        const bool flat = std::all_of(j.begin(), j.end(), is_scalar);
        out += flat ? "[" : "[\n";
        bool first = true;
        for (const auto& value : j)
        {
            out += first ? "" : (flat ? ", " : ",\n");
            first = false;
            if (!flat)
                out += pad;
            write_pretty(value, indent + 2, out);
        }
        out += flat ? "]" : "\n" + std::string(static_cast<std::size_t>(indent), ' ') + "]";
    }
    else
        out += j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

// What the tree nlohmann builds takes, counted as it is built (64-bit libstdc++, ordered_json):
// an array element is a 16-byte value and an object entry a 48-byte key and value, each counted
// twice for the slack of a growing vector; every object and array is a 24-byte heap block
// (with malloc's 16), a string or key longer than the short-string buffer (15) a block of its
// own; the check's set of an open object's keys takes 80 bytes a key more, until the object ends.
// Measured against malloc's count: 1.4 to 2.2 times what the tree takes (docs/reliability.md).
constexpr std::uint64_t json_array_element_bytes = 32;
constexpr std::uint64_t json_object_entry_bytes = 96;
constexpr std::uint64_t json_container_bytes = 40;
constexpr std::uint64_t json_key_set_bytes = 80;

std::uint64_t heap_string_bytes(std::size_t length)
{
    return length > 15 ? length + 1 + 16 : 0;
}

// nlohmann keeps the last of two equal keys silently; a duplicated key is as much a typo as an
// unknown one, so the parse callback tracks the keys of every open object and its JSON path.
// It also counts the memory of the tree being built and stops the parse when it would not fit
// the budget, whatever the shape of the file.
class DuplicateKeyCheck
{
public:
    DuplicateKeyCheck(const JsonReader& reader, std::uint64_t budget_bytes)
        : reader_(reader), budget_(budget_bytes)
    {}

    bool operator()(int /*depth*/, nlohmann::json::parse_event_t event, Json& parsed)
    {
        using Event = nlohmann::json::parse_event_t;
        switch (event)
        {
        case Event::object_start:
        case Event::array_start:
            // Every open value keeps its JSON path: bounded depth keeps that memory (and any
            // recursion over the document) small, whatever the file nests.
            if (frames_.size() >= JsonReader::max_depth)
                reader_.fail(child_path_(), "nested deeper than " +
                                                std::to_string(JsonReader::max_depth) + " levels");
            count_(element_bytes_() + json_container_bytes);
            frames_.push_back(Frame{event == Event::array_start, child_path_(), {}, {}, 0, 0});
            break;
        case Event::object_end:
        case Event::array_end:
            bytes_ -= frames_.back().key_set_bytes;
            frames_.pop_back();
            after_value_();
            break;
        case Event::key:
            key_(parsed.get<std::string>());
            break;
        case Event::value:
            count_(element_bytes_() +
                   (parsed.is_string()
                        ? heap_string_bytes(parsed.get_ref<const std::string&>().size())
                        : 0));
            after_value_();
            break;
        }
        return true;
    }

    //! What the tree read so far is estimated to take, the open objects' key sets included.
    std::uint64_t bytes() const { return bytes_; }

    // The JSON path of the value being read, for errors nlohmann reports without one.
    std::string current_path() const { return child_path_(); }

private:
    void key_(const std::string& k)
    {
        Frame& f = frames_.back();
        if (!f.keys.insert(k).second)
            reader_.fail(JsonReader::join(f.path, k), "duplicate key");
        f.key = k;
        const std::uint64_t in_set = json_key_set_bytes + heap_string_bytes(k.size());
        f.key_set_bytes += in_set;
        count_(json_object_entry_bytes + heap_string_bytes(k.size()) + in_set);
    }

    // A value's slot in its array (an object's entry is counted with its key).
    std::uint64_t element_bytes_() const
    {
        return !frames_.empty() && frames_.back().array ? json_array_element_bytes : 0;
    }

    void count_(std::uint64_t bytes)
    {
        bytes_ += bytes;
        if (bytes_ > budget_)
            reader_.fail(child_path_(), "parsing it would take more than the memory budget allows "
                                        "(" +
                                            format_bytes(bytes_) +
                                            " estimated for the values "
                                            "up to here, " +
                                            format_bytes(budget_) +
                                            " left of the budget after its text)");
    }

    struct Frame
    {
        bool array;
        std::string path;
        std::set<std::string> keys;
        std::string key;
        std::size_t count;
        std::uint64_t key_set_bytes;
    };

    std::string child_path_() const
    {
        if (frames_.empty())
            return "";
        const Frame& f = frames_.back();
        if (f.array)
            return JsonReader::index(f.path, f.count);
        return JsonReader::join(f.path, f.key);
    }

    void after_value_()
    {
        if (!frames_.empty() && frames_.back().array)
            ++frames_.back().count;
    }

    const JsonReader& reader_;
    std::vector<Frame> frames_;
    std::uint64_t budget_;
    std::uint64_t bytes_{0};
};

} // namespace

std::string pretty_json(const Json& j)
{
    std::string out;
    write_pretty(j, 0, out);
    return out;
}

std::string json_quoted(const std::string& s)
{
    return Json(s).dump(-1, ' ', false, Json::error_handler_t::replace);
}

Json seed_json(std::uint64_t seed)
{
    if (seed <= max_exact_json_integer)
        return seed;
    return std::to_string(seed);
}

void JsonReader::fail(const std::string& path, const std::string& message) const
{
    if (path.empty())
        throw DocumentException(source_ + ": " + message + note_);
    throw DocumentException(source_ + ": " + path + ": " + message + note_);
}

Json JsonReader::parse(const std::string& text, std::uint64_t budget_bytes) const
{
    DuplicateKeyCheck duplicates(*this,
                                 budget_bytes > text.size() ? budget_bytes - text.size() : 0);
    try
    {
        return Json::parse(text, std::ref(duplicates));
    }
    catch (const nlohmann::json::parse_error& e)
    {
        // nlohmann reports a byte offset; people want line and column.
        const std::size_t byte = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
        std::size_t line = 1, column = 1;
        for (std::size_t i = 0; i < byte; ++i)
        {
            if (text[i] == '\n')
            {
                ++line;
                column = 1;
            }
            else
                ++column;
        }
        std::string detail = e.what();
        // Drop nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 2: ".
        if (const auto pos = detail.find("column "); pos != std::string::npos)
            if (const auto colon = detail.find(": ", pos); colon != std::string::npos)
                detail = detail.substr(colon + 2);
        fail("", "not valid JSON at line " + std::to_string(line) + ", column " +
                     std::to_string(column) + " (byte " + std::to_string(byte) + "): " + detail);
    }
    catch (const nlohmann::json::out_of_range& e)
    {
        // Thrown for a number beyond double range such as 1e400.
        std::string detail = e.what();
        if (const auto pos = detail.find("] "); pos != std::string::npos)
            detail = detail.substr(pos + 2);
        fail(duplicates.current_path(),
             "must be a finite number, got a number too large to represent (" + detail + ")");
    }
}

void JsonReader::check_format(const Json& root, const char* format_name, int version,
                              const char* what) const
{
    if (!root.is_object())
        fail("", std::string("the top level must be a JSON object, got ") + describe(root));
    const Json& format = required(root, "format", "");
    if (!format.is_string() || format.get<std::string>() != format_name)
        fail("format", std::string("must be \"") + format_name + "\" (not " + what + "?), got " +
                           describe(format));
    const Json& v = required(root, "version", "");
    if (!v.is_number_integer())
        fail("version", "must be an integer, got " + describe(v));
    if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(version))
        fail("version", "needs a Hair Studio that reads version " + v.dump() + " (this one reads " +
                            std::to_string(version) + ")");
    if (v.get<std::int64_t>() < 1)
        fail("version", "must be at least 1, got " + v.dump());
}

void JsonReader::expect_object(const Json& j, const std::string& path) const
{
    if (!j.is_object())
        fail(path, "must be an object, got " + describe(j));
}

void JsonReader::expect_array(const Json& j, const std::string& path) const
{
    if (!j.is_array())
        fail(path, "must be an array, got " + describe(j));
}

const Json& JsonReader::required(const Json& obj, const char* key, const std::string& path) const
{
    const auto it = obj.find(key);
    if (it == obj.end())
        fail(join(path, key), "missing required field");
    return *it;
}

void JsonReader::reject_unknown_keys(const Json& obj, const std::string& path,
                                     std::initializer_list<const char*> known,
                                     bool allow_extensions) const
{
    for (const auto& item : obj.items())
    {
        // Not a structured binding: clang before 16 cannot capture one in the lambda below.
        const std::string& key = item.key();
        if (allow_extensions && key.rfind("x-", 0) == 0)
            continue;
        if (std::find_if(known.begin(), known.end(), [&](const char* k) { return key == k; }) !=
            known.end())
            continue;
        std::string list;
        for (const char* k : known)
            list += (list.empty() ? "" : ", ") + std::string(k);
        fail(join(path, key), "unknown key (expected one of: " + list +
                                  (allow_extensions ? "; or an \"x-\" extension key" : "") + ")");
    }
}

std::string JsonReader::string_field(const Json& j, const std::string& path) const
{
    if (!j.is_string())
        fail(path, "must be a string, got " + describe(j));
    return j.get<std::string>();
}

std::string JsonReader::sha256_field(const Json& j, const std::string& path) const
{
    const std::string s = string_field(j, path);
    const bool hex = std::all_of(s.begin(), s.end(), [](char c) {
        return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
    });
    if (s.size() != 64 || !hex)
        fail(path, "must be 64 lowercase hex digits (a SHA-256), got " + describe(j));
    return s;
}

double JsonReader::number(const Json& j, const std::string& path) const
{
    if (!j.is_number())
        fail(path, "must be a number, got " + describe(j));
    const double v = j.get<double>();
    if (!std::isfinite(v))
        fail(path, "must be a finite number, got " + describe(j));
    return v;
}

double JsonReader::number_in(const Json& j, const std::string& path, double lo, double hi) const
{
    const double v = number(j, path);
    if (!(v >= lo && v <= hi))
        fail(path, "must be a number in [" + format_number(lo) + ", " + format_number(hi) +
                       "], got " + describe(j));
    return v;
}

int JsonReader::int_in(const Json& j, const std::string& path, int lo, int hi) const
{
    const std::string range =
        "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (!j.is_number_integer())
        fail(path, range + ", got " + describe(j));
    // Non-negative numbers parse as unsigned, negative ones as signed.
    const bool out = j.is_number_unsigned()
                         ? (j.get<std::uint64_t>() > static_cast<std::uint64_t>(hi) ||
                            (lo > 0 && j.get<std::uint64_t>() < static_cast<std::uint64_t>(lo)))
                         : (j.get<std::int64_t>() < lo || j.get<std::int64_t>() > hi);
    if (out)
        fail(path, range + ", got " + describe(j));
    return j.get<int>();
}

std::uint64_t JsonReader::unsigned_in(const Json& j, const std::string& path, std::uint64_t lo,
                                      std::uint64_t hi) const
{
    const std::string range =
        "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (!j.is_number_unsigned())
        fail(path, range + ", got " + describe(j));
    const auto v = j.get<std::uint64_t>();
    if (v < lo || v > hi)
        fail(path, range + ", got " + describe(j));
    return v;
}

std::uint64_t JsonReader::seed(const Json& j, const std::string& path) const
{
    if (j.is_string())
    {
        if (const std::optional<std::uint64_t> v = parse_unsigned(j.get<std::string>()))
            return *v;
        fail(path, "must be a decimal integer in [0, 18446744073709551615], got " + describe(j));
    }
    if (j.is_number_unsigned() && j.get<std::uint64_t>() <= max_exact_json_integer)
        return j.get<std::uint64_t>();
    if (j.is_number_unsigned())
        fail(path, "seeds above 2^53-1 must be written as a decimal string (a JSON number "
                   "that large may already have been rounded), got " +
                       describe(j));
    fail(path, "must be an integer in [0, 2^53-1] or a decimal string, got " + describe(j));
}

std::string JsonReader::join(const std::string& path, const std::string& key)
{
    return path.empty() ? key : path + "." + key;
}

std::string JsonReader::index(const std::string& path, std::size_t i)
{
    return path + "[" + std::to_string(i) + "]";
}

std::string JsonReader::describe(const Json& j)
{
    switch (j.type())
    {
    case Json::value_t::null:
        return "null";
    case Json::value_t::boolean:
        return j.get<bool>() ? "true" : "false";
    case Json::value_t::string:
    {
        std::string s = j.get<std::string>();
        if (s.size() > 40)
            s = s.substr(0, 40) + "...";
        return "the string " + json_quoted(s);
    }
    case Json::value_t::array:
        return "an array";
    case Json::value_t::object:
        return "an object";
    case Json::value_t::number_float:
        // strtod turns 1e400 into inf; the file had a number, just too large for a double.
        if (!std::isfinite(j.get<double>()))
            return "a number too large to represent";
        return j.dump();
    default:
        return j.dump();
    }
}

} // namespace hair::detail
