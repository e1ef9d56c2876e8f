#include "head/mesh_soup.h"

#include <charconv>
#include <limits>
#include <system_error>

#include "hair/base/errors.h"

namespace hair::detail {

thread_local std::size_t SoupPolygon::limit = 0;

std::string printable(std::string_view token, std::size_t max)
{
    std::string out;
    for (std::size_t i = 0; i < token.size() && i < max; ++i)
    {
        const auto c = static_cast<unsigned char>(token[i]);
        if (c >= 0x20 && c < 0x7f)
            out += static_cast<char>(c);
        else
        {
            static const char* hex = "0123456789abcdef";
            out += "\\x";
            out += hex[c >> 4];
            out += hex[c & 15];
        }
    }
    if (token.size() > max)
        out += "...";
    return out;
}

std::optional<double> number_token(std::string_view token)
{
    if (!token.empty() && token[0] == '+')
        token.remove_prefix(1);
    double v = 0.0;
    const auto r = std::from_chars(token.data(), token.data() + token.size(), v);
    if (token.empty() || r.ptr != token.data() + token.size())
        return std::nullopt;
    if (r.ec == std::errc::result_out_of_range)
    {
        const std::size_t e = token.find_first_of("eE");
        const bool tiny =
            e != std::string_view::npos && e + 1 < token.size() && token[e + 1] == '-';
        if (tiny)
            return 0.0;
        return token[0] == '-' ? -std::numeric_limits<double>::infinity()
                               : std::numeric_limits<double>::infinity();
    }
    if (r.ec != std::errc())
        return std::nullopt;
    return v;
}

} // namespace hair::detail
