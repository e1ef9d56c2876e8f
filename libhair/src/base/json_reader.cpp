#include "base/json_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <unordered_set>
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

// Builds the document from nlohmann's SAX events, in time and memory linear in its size.
// nlohmann's own builders do not do both jobs this reader needs: the plain one keeps the last of
// two equal keys silently (a duplicated key is as much a typo as an unknown one), and the one with
// a parse callback, which could see them, scans the whole parent array after every object it
// closes (quadratic: 100,000 wisps took seconds, a million minutes). Objects are appended to
// directly: ordered_map's own insertion searches all earlier keys, quadratic in a large object;
// the duplicate check here is a short scan for the few keys of ordinary objects and a hash set
// beyond. Every open value keeps its JSON path for the messages; bounded depth keeps that memory
// (and any recursion over the document) small, whatever the file nests.
// What the document takes, counted as it is built (64-bit libstdc++, ordered_json):
// an array element is a 16-byte value and an object entry a 48-byte key and value, each counted
// twice for the slack of a growing vector; every object and array is a 24-byte heap block
// (with malloc's 16), a string or key longer than the short-string buffer (15) a block of its
// own; a large object's set of keys takes up to 80 bytes a key more, until the object ends.
// Measured against malloc's count: 1.4 to 2.2 times what the tree takes (docs/reliability.md).
constexpr std::uint64_t json_array_element_bytes = 32;
constexpr std::uint64_t json_object_entry_bytes = 96;
constexpr std::uint64_t json_container_bytes = 40;
constexpr std::uint64_t json_key_set_bytes = 80;

std::uint64_t heap_string_bytes(std::size_t length)
{
    return length > 15 ? length + 1 + 16 : 0;
}

class DocumentBuilder
{
public:
    DocumentBuilder(const JsonReader& reader, JsonReader::ElementSink* sink,
                    std::uint64_t budget_bytes)
        : reader_(reader), sink_(sink), budget_(budget_bytes)
    {}

    Json take() { return std::move(root_); }

    // The JSON path of the value being read, for errors nlohmann reports without one.
    std::string current_path() const { return child_path_(); }

    bool null() { return put_(Json(nullptr)); }
    bool boolean(bool value) { return put_(Json(value)); }
    bool number_integer(Json::number_integer_t value) { return put_(Json(value)); }
    bool number_unsigned(Json::number_unsigned_t value) { return put_(Json(value)); }
    bool number_float(Json::number_float_t value, const Json::string_t& /*text*/)
    {
        return put_(Json(value));
    }
    bool string(Json::string_t& value) { return put_(Json(std::move(value))); }
    bool binary(Json::binary_t& value) { return put_(Json::binary(std::move(value))); }
    bool start_object(std::size_t /*elements*/) { return open_(Json::object(), false); }
    bool start_array(std::size_t /*elements*/) { return open_(Json::array(), true); }
    bool end_object() { return close_(); }
    bool end_array() { return close_(); }

    bool key(Json::string_t& k)
    {
        Frame& f = frames_.back();
        Members& members = f.value->get_ref<Json::object_t&>();
        bool duplicate = false;
        if (members.size() < hashed_from)
            duplicate = std::any_of(members.begin(), members.end(),
                                    [&k](const auto& member) { return member.first == k; });
        else
        {
            if (f.keys.empty())
                for (const auto& member : members)
                    f.keys.insert(member.first);
            duplicate = !f.keys.insert(k).second;
        }
        if (duplicate)
            reader_.fail(JsonReader::join(path_of_(frames_.size() - 1), k), "duplicate key");
        const std::uint64_t key_bytes = heap_string_bytes(k.size());
        f.key_set_bytes += json_key_set_bytes + key_bytes;
        members.emplace_back(std::move(k), nullptr);
        count_(json_object_entry_bytes + key_bytes + json_key_set_bytes + key_bytes);
        return true;
    }

    // nlohmann's parser reports syntax errors (parse_error) and numbers beyond a double
    // (out_of_range) here; JsonReader::parse catches them as the plain parse throws them.
    template <class Exception>
    bool parse_error(std::size_t /*position*/, const std::string& /*token*/, const Exception& e)
    {
        throw e;
    }

private:
    using Members = Json::object_t::Container;
    static constexpr std::size_t hashed_from = 16;

    struct Frame
    {
        Json* value;
        bool array;
        bool streamed;                        // a top-level array whose elements go to the sink
        std::size_t count;                    // elements of an array so far
        std::unordered_set<std::string> keys; // a large object's keys
        std::uint64_t key_set_bytes;          // counted for them (an upper bound) until it ends
    };

    // A value's slot in its array (an object's entry is counted with its key).
    std::uint64_t element_bytes_() const
    {
        return !frames_.empty() && frames_.back().array ? json_array_element_bytes : 0;
    }

    // Counts what the document being built takes and stops the parse when it would not fit the
    // budget, whatever the shape of the file.
    void count_(std::uint64_t bytes)
    {
        bytes_ += bytes;
        if (bytes_ > budget_)
            reader_.fail(child_path_(),
                         "parsing it would take more than the memory budget allows (" +
                             format_bytes(bytes_) +
                             " estimated for the values up to "
                             "here, " +
                             format_bytes(budget_) + " left of the budget after its text)");
    }

    // Where the next value goes: the root, the array's next element, the object's last key.
    Json* slot_()
    {
        if (frames_.empty())
            return &root_;
        Frame& f = frames_.back();
        if (f.array)
        {
            ++f.count;
            return &f.value->get_ref<Json::array_t&>().emplace_back();
        }
        return &f.value->get_ref<Json::object_t&>().back().second;
    }

    bool put_(Json&& value)
    {
        count_(element_bytes_() +
               (value.is_string() ? heap_string_bytes(value.get_ref<const std::string&>().size())
                                  : 0));
        *slot_() = std::move(value);
        hand_over_();
        return true;
    }

    // A complete element of a streamed array goes to the sink and out of the document.
    void hand_over_()
    {
        if (frames_.empty() || !frames_.back().streamed)
            return;
        Frame& f = frames_.back();
        Json::array_t& elements = f.value->get_ref<Json::array_t&>();
        sink_->element(f.count - 1, std::move(elements.back()));
        elements.pop_back();
    }

    bool open_(Json&& empty, bool array)
    {
        if (frames_.size() >= JsonReader::max_depth)
            reader_.fail(child_path_(),
                         "nested deeper than " + std::to_string(JsonReader::max_depth) + " levels");
        bool streamed = false;
        if (array && sink_ && frames_.size() == 1 && !frames_.back().array)
        {
            const Members& members = frames_.back().value->get_ref<const Json::object_t&>();
            streamed = sink_->begin(members.back().first, root_);
        }
        count_(element_bytes_() + json_container_bytes);
        Json* value = slot_();
        *value = std::move(empty);
        frames_.push_back(Frame{value, array, streamed, 0, {}, 0});
        return true;
    }

    bool close_()
    {
        bytes_ -= frames_.back().key_set_bytes;
        frames_.pop_back();
        hand_over_();
        return true;
    }

    // The JSON path of the value that frame `depth` holds, or, for depth == frames_.size(), of
    // the value being read. Built only for a message: a string per value would cost more than
    // the parse. While a value is open, its parent's last element or key is the one it fills.
    std::string path_of_(std::size_t depth) const
    {
        std::string path;
        for (std::size_t d = 0; d < depth; ++d)
        {
            const Frame& f = frames_[d];
            const bool open_child = d + 1 < frames_.size();
            if (f.array)
                path = JsonReader::index(path, open_child ? f.count - 1 : f.count);
            else if (const Members& members = f.value->get_ref<const Json::object_t&>();
                     !members.empty())
                path = JsonReader::join(path, members.back().first);
        }
        return path;
    }

    std::string child_path_() const { return path_of_(frames_.size()); }

    const JsonReader& reader_;
    JsonReader::ElementSink* sink_;
    Json root_;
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
    return parse(text, nullptr, budget_bytes);
}

Json JsonReader::parse(const std::string& text, ElementSink& sink, std::uint64_t budget_bytes) const
{
    return parse(text, &sink, budget_bytes);
}

Json JsonReader::parse(const std::string& text, ElementSink* sink, std::uint64_t budget_bytes) const
{
    DocumentBuilder builder(*this, sink,
                            budget_bytes > text.size() ? budget_bytes - text.size() : 0);
    try
    {
        Json::sax_parse(text, &builder);
        return builder.take();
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
        fail(builder.current_path(),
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
