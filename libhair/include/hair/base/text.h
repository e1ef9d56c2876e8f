#pragma once
// Small text helpers that libhair, hairgen and the Python module share, so that a number, a file
// extension or a wisp reads the same in every message and file they write.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace hair {

//! The shortest text that reads back to `v` exactly ("80", "0.15", "1e-07"); "NaN", "inf" and
//! "-inf" for the values that are not finite.
std::string format_number(double v);

//! `v` with at most `digits` significant digits, as printf's "%.*g" ("0.333333" for 6 digits);
//! "nan", "inf", "-inf" as printf writes them. For figures in messages and short descriptions,
//! where the shortest exact text would be noise.
std::string format_significant(double v, int digits);

//! `v` for a CSV cell: the shortest exact text, or empty when `v` is not finite (a figure that
//! does not exist).
std::string format_csv_number(double v);

//! `text` read whole as a non-negative decimal integer; nullopt for anything else (empty, a sign,
//! spaces, a fraction, a value above 2^64 - 1).
std::optional<std::uint64_t> parse_unsigned(std::string_view text);

//! The extension of `path` with its dot, in lower case (".obj" for "Head.OBJ"); empty when none.
std::string lower_extension(const std::filesystem::path& path);

//! A wisp for messages: `wisp 3 "fringe"`, or `wisp 3` when it has no name.
std::string wisp_label(std::uint32_t id, const std::string& name);

} // namespace hair
