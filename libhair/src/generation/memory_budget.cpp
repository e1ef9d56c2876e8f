#include "hair/generation/memory_budget.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <utility>

#include "hair/base/errors.h"

namespace hair {

namespace {

std::uint64_t saturating_add(std::uint64_t a, std::uint64_t b)
{
    return a > UINT64_MAX - b ? UINT64_MAX : a + b;
}

std::uint64_t saturating_mul(std::uint64_t a, std::uint64_t b)
{
    return b != 0 && a > UINT64_MAX / b ? UINT64_MAX : a * b;
}

// The wisps that take the most, largest first: what a refusal names.
std::string largest_wisps(const GenerationEstimate& e)
{
    std::vector<const GenerationEstimate::WispEstimate*> order;
    for (const GenerationEstimate::WispEstimate& w : e.wisps)
        order.push_back(&w);
    std::stable_sort(order.begin(), order.end(),
                     [](const auto* a, const auto* b) { return a->bytes > b->bytes; });
    std::string list;
    const std::size_t shown = std::min<std::size_t>(order.size(), 3);
    for (std::size_t k = 0; k < shown; ++k)
    {
        const GenerationEstimate::WispEstimate& w = *order[k];
        list += (k == 0 ? "" : ", ") + std::string("wisp ") + std::to_string(w.wisp_id) +
                (w.name.empty() ? "" : " \"" + w.name + "\"") + " " + format_bytes(w.bytes) + " (" +
                std::to_string(w.strands) + " strands of up to " +
                std::to_string(w.strands == 0 ? 0 : w.max_points / w.strands) + " points)";
    }
    if (order.size() > shown)
        list += " and " + std::to_string(order.size() - shown) + " more";
    return list;
}

} // namespace

GenerationEstimate::WispEstimate estimate_wisp_bytes(std::uint32_t wisp_id, std::string name,
                                                     std::uint64_t strands, std::uint64_t samples,
                                                     std::uint64_t blue_noise_strands)
{
    GenerationEstimate::WispEstimate w;
    w.wisp_id = wisp_id;
    w.name = std::move(name);
    w.strands = strands;
    w.max_points = saturating_mul(strands, samples);
    w.blue_noise_strands = blue_noise_strands;
    w.bytes =
        saturating_add(saturating_add(saturating_mul(w.max_points, generation_bytes_per_point),
                                      saturating_mul(w.strands, generation_bytes_per_strand)),
                       saturating_mul(w.blue_noise_strands, blue_noise_bytes_per_strand));
    return w;
}

void add_wisp_estimate(GenerationEstimate& e, GenerationEstimate::WispEstimate w)
{
    e.strands = saturating_add(e.strands, w.strands);
    e.blue_noise_strands = saturating_add(e.blue_noise_strands, w.blue_noise_strands);
    e.max_points = saturating_add(e.max_points, w.max_points);
    e.bytes = saturating_add(e.bytes, w.bytes);
    e.wisps.push_back(std::move(w));
}

void check_memory_budget(const GenerationEstimate& e, std::uint64_t budget_bytes)
{
    if (e.max_points > UINT32_MAX || e.strands >= UINT32_MAX)
        throw InvalidInputException(
            "the style asks for " + std::to_string(e.strands) + " strands of up to " +
            std::to_string(e.max_points) + " points in all, beyond the 4294967295 a generation " +
            "can hold (32-bit strand offsets); most of it: " + largest_wisps(e) +
            ": lower their density or samples per segment");
    if (e.bytes <= budget_bytes)
        return;
    throw InvalidInputException(
        "the style needs about " + format_bytes(e.bytes) +
        " (estimate: " + std::to_string(e.max_points) + " points x " +
        std::to_string(generation_bytes_per_point) + " bytes + " + std::to_string(e.strands) +
        " strands x " + std::to_string(generation_bytes_per_strand) + " bytes" +
        (e.blue_noise_strands > 0
             ? " + " + std::to_string(e.blue_noise_strands) + " blue-noise strands x " +
                   std::to_string(blue_noise_bytes_per_strand) + " bytes"
             : std::string()) +
        " = " + std::to_string(e.bytes) + " bytes), over the memory budget of " +
        format_bytes(budget_bytes) + " (" + std::to_string(budget_bytes) +
        " bytes; GenerationOptions::memory_budget_bytes, hairgen --memory-budget); most of it: " +
        largest_wisps(e) + ": lower their density or samples per segment, or raise the budget");
}

std::string format_bytes(std::uint64_t bytes)
{
    static const char* units[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    if (bytes < 1024)
        return std::to_string(bytes) + " bytes";
    double v = static_cast<double>(bytes);
    int u = -1;
    while (v >= 1024.0 && u < 5)
    {
        v /= 1024.0;
        ++u;
    }
    char text[32];
    std::snprintf(text, sizeof text, v < 10.0 ? "%.2f %s" : (v < 100.0 ? "%.1f %s" : "%.0f %s"), v,
                  units[u]);
    return text;
}

std::optional<std::uint64_t> parse_byte_size(std::string_view text)
{
    const auto space = [](char c) { return c == ' ' || c == '\t'; };
    while (!text.empty() && space(text.front()))
        text.remove_prefix(1);
    while (!text.empty() && space(text.back()))
        text.remove_suffix(1);
    std::size_t i = 0;
    while (i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.'))
        ++i;
    const std::string_view number = text.substr(0, i);
    if (number.empty() || number == "." || std::count(number.begin(), number.end(), '.') > 1)
        return std::nullopt;
    std::string_view rest = text.substr(i);
    while (!rest.empty() && space(rest.front()))
        rest.remove_prefix(1);
    std::string unit(rest);
    for (char& c : unit)
        c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    if (unit == "BYTES" || unit == "BYTE")
        unit = "B";
    if ((unit.size() == 3 && unit.compare(1, 2, "IB") == 0) || (unit.size() == 2 && unit[1] == 'B'))
        unit.resize(1); // KiB, KB -> K
    double scale = 1.0;
    if (unit == "K")
        scale = 1024.0;
    else if (unit == "M")
        scale = 1024.0 * 1024.0;
    else if (unit == "G")
        scale = 1024.0 * 1024.0 * 1024.0;
    else if (unit == "T")
        scale = 1024.0 * 1024.0 * 1024.0 * 1024.0;
    else if (!unit.empty() && unit != "B")
        return std::nullopt;
    double value = 0.0;
    const auto [end, error] = std::from_chars(number.data(), number.data() + number.size(), value);
    if (error != std::errc() || end != number.data() + number.size())
        return std::nullopt;
    value *= scale;
    if (!(value >= 1.0) || value >= 18446744073709551615.0)
        return std::nullopt;
    return static_cast<std::uint64_t>(value);
}

} // namespace hair
