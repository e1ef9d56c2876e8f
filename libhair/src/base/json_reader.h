#pragma once
// Internal to libhair's .cpp files (it brings nlohmann/json): the one layer through which libhair
// reads JSON documents (style documents, provenance records, sweep definitions), so that every
// reader parses alike (duplicate keys and nesting refused) and its errors name the source and the
// JSON path of the field at fault (`record.json: inputs.style.sha256: must be 64 lowercase hex
// digits, got ...`); and the one pretty-printer its JSON writers share.

#include <cstdint>
#include <initializer_list>
#include <string>

#include <nlohmann/json.hpp>

#include "hair/generation/memory_budget.h"

namespace hair::detail {

// ordered_json keeps the key order, so written files have a fixed, readable field order.
using Json = nlohmann::ordered_json;

class JsonReader
{
public:
    explicit JsonReader(std::string source) : source_(std::move(source)) {}

    const std::string& source() const { return source_; }

    //! Text appended to every later message (a style reader says that the file was migrated).
    void set_note(std::string note) { note_ = std::move(note); }

    //! \throw DocumentException "<source>: <path>: <message><note>".
    [[noreturn]] void fail(const std::string& path, const std::string& message) const;

    //! Parses `text`: syntax errors name the line, column and byte; a key given twice in one
    //! object (nlohmann would keep the last silently) and nesting deeper than `max_depth` are
    //! errors naming the JSON path, and so is a number beyond the range of a double. The document
    //! is counted as it is built: a parse that would take more than `budget_bytes` with the text
    //! is stopped there (a DocumentException giving the estimate), whatever the file's shape.
    Json parse(const std::string& text,
               std::uint64_t budget_bytes = default_memory_budget_bytes) const;
    static constexpr std::size_t max_depth = 100;

    //! Takes the elements of a top-level array as they are parsed, one at a time, so that a
    //! document with a million of them (a style's wisps) never holds them all as JSON.
    class ElementSink
    {
    public:
        virtual ~ElementSink() = default;
        //! The top-level array `key` starts; `so_far` is the document with the keys before it.
        //! Returns whether to take its elements (else the document keeps them as usual).
        virtual bool begin(const std::string& key, const Json& so_far) = 0;
        //! Element `index` of that array, complete; the document's array stays empty.
        virtual void element(std::size_t index, Json&& element) = 0;
    };
    //! parse(text), handing the elements of the top-level arrays that `sink` takes to it.
    Json parse(const std::string& text, ElementSink& sink,
               std::uint64_t budget_bytes = default_memory_budget_bytes) const;

    //! Checks "format" (must equal `format_name`) and "version" (an integer in [1, version]).
    void check_format(const Json& root, const char* format_name, int version,
                      const char* what) const;

    void expect_object(const Json& j, const std::string& path) const;
    void expect_array(const Json& j, const std::string& path) const;
    const Json& required(const Json& obj, const char* key, const std::string& path) const;
    //! Any key not in `known` is an error (a typo must not be silently ignored); with
    //! `allow_extensions`, keys starting "x-" are allowed too.
    void reject_unknown_keys(const Json& obj, const std::string& path,
                             std::initializer_list<const char*> known,
                             bool allow_extensions = false) const;

    std::string string_field(const Json& j, const std::string& path) const;
    //! A string of 64 lowercase hex digits.
    std::string sha256_field(const Json& j, const std::string& path) const;
    double number(const Json& j, const std::string& path) const; //!< finite
    double number_in(const Json& j, const std::string& path, double lo, double hi) const;
    int int_in(const Json& j, const std::string& path, int lo, int hi) const;
    std::uint64_t unsigned_in(const Json& j, const std::string& path, std::uint64_t lo,
                              std::uint64_t hi) const;
    //! An integer up to 2^53 - 1, or a decimal string for any 64-bit value (as style seeds).
    std::uint64_t seed(const Json& j, const std::string& path) const;

    static std::string join(const std::string& path, const std::string& key);
    static std::string index(const std::string& path, std::size_t i);
    //! The value for a message: `null`, `the string "..."`, `an array`, the number, ...
    static std::string describe(const Json& j);

private:
    Json parse(const std::string& text, ElementSink* sink, std::uint64_t budget_bytes) const;

    std::string source_;
    std::string note_;
};

//! `s` as a JSON string literal, for messages (`"fringe"`, escapes included; invalid UTF-8
//! replaced).
std::string json_quoted(const std::string& s);

//! A seed as JSON: a number up to 2^53 - 1 (every JSON reader keeps it exactly), else a string.
Json seed_json(std::uint64_t seed);

//! `j` indented by 2 spaces like the style files: arrays of scalars on one line, doubles in
//! shortest round-trip form; no trailing newline.
std::string pretty_json(const Json& j);

} // namespace hair::detail
