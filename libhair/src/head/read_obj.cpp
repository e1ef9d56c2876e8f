#include "head/mesh_soup.h"

#include <array>
#include <charconv>
#include <cmath>
#include <sstream>
#include <system_error>

#include "hair/base/errors.h"

namespace hair::detail {

namespace {

// The statements CGAL's OBJ reader accepts (and ignores, but for v and f).
bool known_obj_statement(std::string_view s)
{
    static const std::array<std::string_view, 51> known = {
        "v",          "vt",        "vn",       "f",      "vp",    "bevel",    "lod",
        "ctech",      "c_interp",  "usemap",   "usemtl", "stech", "d_interp", "mtllib",
        "shadow_obj", "trace_obj", "o",        "g",      "s",     "p",        "cstype",
        "deg",        "step",      "bmat",     "con",    "curv",  "curv2",    "surf",
        "parm",       "trim",      "hole",     "scrv",   "sp",    "end",      "surf_1",
        "q0_1",       "q1_1",      "curv2d_1", "surf_2", "q0_2",  "q1_2",     "curv2d_2",
        "bsp",        "bzp",       "cdc",      "cdp",    "res",   "l",        "mg",
        "maplib",     "call"};
    return s[0] == '#' || std::find(known.begin(), known.end(), s) != known.end();
}

} // namespace

// CGAL's OBJ reader stops at the first line it cannot read and says neither where nor why, and
// reports indices 0-based: re-scan the file so the message names the line and the index as
// written. Positive indices may name any vertex of the file, negative ones count back from the
// last vertex before the face (as CGAL reads them). Throws on the first problem it finds;
// returns quietly when it finds none.
void diagnose_obj(const std::string& path, const std::vector<char>& bytes)
{
    std::size_t total = 0;
    for (int pass = 0; pass < 2; ++pass)
    {
        std::size_t vertices = 0, faces = 0, pos = 0;
        for (std::size_t number = 1; pos < bytes.size(); ++number)
        {
            std::size_t eol = pos;
            while (eol < bytes.size() && bytes[eol] != '\n')
                ++eol;
            Tokens tokens(bytes, pos, false, eol);
            pos = eol + 1;
            const std::string_view key = tokens.next();
            if (key.empty())
                continue;
            const std::string where = path + ":" + std::to_string(number) + ": ";
            if (!known_obj_statement(key))
            {
                if (pass == 0)
                    throw IOException(where + "not an OBJ statement: '" + printable(key) + "'");
                continue;
            }
            if (key == "v")
            {
                for (int k = 0; k < 3 && pass == 0; ++k)
                {
                    const std::string_view token = tokens.next();
                    const std::optional<double> c = number_token(token);
                    if (token.empty())
                        throw IOException(where + "vertex " + std::to_string(vertices) +
                                          " has fewer than 3 coordinates");
                    if (!c)
                        throw IOException(where + "vertex " + std::to_string(vertices) + ": '" +
                                          printable(token) + "' is not a number");
                    if (!std::isfinite(*c))
                        throw MeshException(where + "vertex " + std::to_string(vertices) +
                                            " has a non-finite coordinate '" + printable(token) +
                                            "'");
                }
                ++vertices;
            }
            else if (key == "f" && pass == 1)
            {
                for (std::string_view token = tokens.next(); !token.empty(); token = tokens.next())
                {
                    const std::string_view index = token.substr(0, token.find('/'));
                    long long i = 0;
                    const auto r = std::from_chars(index.data(), index.data() + index.size(), i);
                    if (r.ptr == index.data())
                        break; // CGAL stops reading the face here
                    const bool out = r.ec != std::errc() || i == 0 ||
                                     (i > 0 && static_cast<std::uint64_t>(i) > total) ||
                                     (i < 0 && static_cast<std::uint64_t>(-(i + 1)) >= vertices);
                    if (out)
                        throw MeshException(where + "face " + std::to_string(faces) +
                                            " refers to vertex " + printable(index) +
                                            ", out of range (" +
                                            std::to_string(i < 0 ? vertices : total) + " vertices" +
                                            (i < 0 ? " before it" : "") +
                                            (i == 0 ? "; OBJ indices start at 1" : "") + ")");
                }
                ++faces;
            }
        }
        total = vertices;
    }
}

} // namespace hair::detail
