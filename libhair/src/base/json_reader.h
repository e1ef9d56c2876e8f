#pragma once
// Internal to libhair's .cpp files (it brings nlohmann/json): reading the fields of a JSON document
// with errors that name the source and the JSON path of the field at fault, as the style document
// reader does (`record.json: inputs.style.sha256: must be 64 lowercase hex digits, got ...`).
// Used for provenance records and sweep definitions.

#include <cstdint>
#include <initializer_list>
#include <string>

#include <nlohmann/json.hpp>

namespace hair::detail {

// ordered_json keeps the key order, so written files have a fixed, readable field order.
using Json = nlohmann::ordered_json;

class JsonReader
{
public:
    explicit JsonReader(std::string source) : source_(std::move(source)) {}

    const std::string& source() const { return source_; }

    //! \throw DocumentException "<source>: <path>: <message>".
    [[noreturn]] void fail(const std::string& path, const std::string& message) const;

    //! Parses `text`; syntax errors name the line and column.
    Json parse(const std::string& text) const;

    //! Checks "format" (must equal `format_name`) and "version" (an integer in [1, version]).
    void check_format(const Json& root, const char* format_name, int version,
                      const char* what) const;

    void expect_object(const Json& j, const std::string& path) const;
    void expect_array(const Json& j, const std::string& path) const;
    const Json& required(const Json& obj, const char* key, const std::string& path) const;
    //! Any key not in `known` is an error (a typo must not be silently ignored).
    void reject_unknown_keys(const Json& obj, const std::string& path,
                             std::initializer_list<const char*> known) const;

    std::string string_field(const Json& j, const std::string& path) const;
    //! A string of 64 lowercase hex digits.
    std::string sha256_field(const Json& j, const std::string& path) const;
    double number(const Json& j, const std::string& path) const; //!< finite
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
    std::string source_;
};

//! A seed as JSON: a number up to 2^53 - 1 (every JSON reader keeps it exactly), else a string.
Json seed_json(std::uint64_t seed);

//! `j` indented by 2 spaces like the style files: arrays of scalars on one line, doubles in
//! shortest round-trip form; no trailing newline.
std::string pretty_json(const Json& j);

//! Shortest text that reads back to `v` ("80", "0.15", "1e-07"); "nan", "inf", "-inf".
std::string format_double(double v);

} // namespace hair::detail
