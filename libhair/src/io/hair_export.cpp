#include "hair/io/hair_export.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <string_view>
#include <system_error>

#include <nlohmann/json.hpp>

#include "analysis/figure_json.h"
#include "base/json_reader.h"
#include "hair/base/atomic_file.h"
#include "hair/base/errors.h"
#include "hair/base/text.h"
#include "hair/experiments/provenance.h"
#include "hair/experiments/provenance_embedding.h"
#include "hair/generation/hair_strands.h"

namespace hair {

namespace {

// The binary writer stores floats by their bit pattern, which is only the HAIR format's float32
// when the host uses IEEE-754 binary32. Byte order is handled explicitly (put_u32_le shifts bytes,
// put_f32_array_le copies only on little-endian hosts), so the output is little-endian anywhere.
static_assert(std::numeric_limits<float>::is_iec559, "HAIR and the text writers need IEEE floats");

// HAIR has no per-strand thickness array here and no unit; 0.005 head units is 50 um for a
// centimetre head, a typical human hair diameter.
constexpr float hair_default_thickness = 0.005f;
// USD widths carry a unit (the stage's metersPerUnit), so the same 50 um is converted per head.
constexpr double usd_strand_width_cm = 0.005;

constexpr std::uint32_t hair_flag_segments = 1u << 0;
constexpr std::uint32_t hair_flag_points = 1u << 1;
constexpr std::uint32_t hair_flag_colours = 1u << 4;
constexpr std::size_t hair_info_size = 88;

// A write-only file behind a large buffer: the text formats produce millions of tiny pieces, and
// one write per piece would dominate. Written atomically (AtomicFile): until close() succeeds
// the target keeps what it held, and an export that fails (an exception on the way, a full
// disk) leaves the previous file and no partial one.
class OutputFile
{
public:
    explicit OutputFile(const std::string& path) : file_(path), buffer_(capacity_) {}

    void put(std::string_view text)
    {
        if (text.size() > capacity_)
        {
            flush();
            write_raw(text.data(), text.size());
            return;
        }
        char* p = claim(text.size());
        std::memcpy(p, text.data(), text.size());
        commit(p + text.size());
    }
    void put(char c)
    {
        char* p = claim(1);
        *p = c;
        commit(p + 1);
    }
    // Shortest text that reads back to the same float (or double).
    template <typename T>
    void put_number(T value)
    {
        char* p = claim(max_number_chars_);
        const auto result = std::to_chars(p, p + max_number_chars_, value);
        commit(result.ptr);
    }
    // The three coordinates at `v`, `separator` (a char or text) between them.
    template <typename Separator>
    void put_xyz(const float* v, Separator separator)
    {
        put_number(v[0]);
        put(separator);
        put_number(v[1]);
        put(separator);
        put_number(v[2]);
    }
    void put_u16_le(std::uint16_t v)
    {
        char* p = claim(2);
        p[0] = static_cast<char>(v & 0xffu);
        p[1] = static_cast<char>((v >> 8) & 0xffu);
        commit(p + 2);
    }
    void put_u32_le(std::uint32_t v)
    {
        char* p = claim(4);
        for (int i = 0; i < 4; ++i)
            p[i] = static_cast<char>((v >> (8 * i)) & 0xffu);
        commit(p + 4);
    }
    void put_f32_le(float v) { put_u32_le(std::bit_cast<std::uint32_t>(v)); }
    void put_f32_array_le(const float* v, std::size_t n)
    {
        // Points are most of a HAIR file; on little-endian hosts their memory already is the
        // file's layout, elsewhere each value is swapped by put_f32_le.
        if constexpr (std::endian::native == std::endian::little)
            put(std::string_view(reinterpret_cast<const char*>(v), n * sizeof(float)));
        else
            for (std::size_t i = 0; i < n; ++i)
                put_f32_le(v[i]);
    }

    void close()
    {
        flush();
        file_.commit();
    }

private:
    static constexpr std::size_t capacity_ = std::size_t{1} << 20;
    static constexpr std::size_t max_number_chars_ = 32;

    char* claim(std::size_t n)
    {
        if (capacity_ - used_ < n)
            flush();
        return buffer_.data() + used_;
    }
    void commit(const char* end) { used_ = static_cast<std::size_t>(end - buffer_.data()); }
    void flush()
    {
        write_raw(buffer_.data(), used_);
        used_ = 0;
    }
    void write_raw(const char* data, std::size_t n)
    {
        if (n != 0)
            file_.write(std::string_view(data, n));
    }

    AtomicFile file_;
    std::vector<char> buffer_;
    std::size_t used_{0};
};

// Every strand needs `min_points` (a polyline needs 2; HAIR stores points-1 segments, so 1) and
// finite coordinates: a NaN in an export is always a generator bug, better caught here.
void check_strands(const HairStrands& strands, std::uint32_t min_points, const char* format)
{
    for (std::size_t w = 0; w < strands.wisps.size(); ++w)
    {
        const HairStrands::WispRange& range = strands.wisps[w];
        for (std::size_t s = range.first_strand; s < range.first_strand + range.strand_count; ++s)
        {
            const std::uint32_t n = strands.strand_size(s);
            if (n < min_points)
                throw InvalidInputException(
                    std::string(format) + " export: strand " + std::to_string(s) + " of " +
                    wisp_label(strands, w) + " has " + std::to_string(n) +
                    " points, the format needs at least " + std::to_string(min_points));
            const float* p = strands.strand_points(s);
            for (std::size_t i = 0; i < 3 * std::size_t{n}; ++i)
                if (!std::isfinite(p[i]))
                    throw InvalidInputException(std::string(format) + " export: point " +
                                                std::to_string(i / 3) + " of strand " +
                                                std::to_string(s) + " is not finite");
        }
    }
}

void put_vec3(OutputFile& out, const float* v)
{
    out.put('(');
    out.put_xyz(v, ", ");
    out.put(')');
}

double meters_per_unit(const LengthUnit& units)
{
    if (!std::isfinite(units.cm_per_unit) || units.cm_per_unit <= 0.0)
        throw InvalidInputException("length unit '" + units.name +
                                    "': cm_per_unit must be finite and > 0, got " +
                                    std::to_string(units.cm_per_unit));
    return units.cm_per_unit / 100.0;
}

// metersPerUnit is written with 15 significant digits: 0.1 cm / 100 is 0.0010000000000000002 in
// binary, and readers compare it against 0.001.
void put_meters_per_unit(OutputFile& out, double value)
{
    char text[32];
    const auto result =
        std::to_chars(text, text + sizeof text, value, std::chars_format::general, 15);
    out.put(std::string_view(text, static_cast<std::size_t>(result.ptr - text)));
}

} // namespace

HairFormat hair_format_from_path(const std::string& path)
{
    const std::string ext = lower_extension(path);
    if (ext == ".hair")
        return HairFormat::Hair;
    if (ext == ".obj")
        return HairFormat::Obj;
    if (ext == ".usda")
        return HairFormat::Usda;
    throw InvalidInputException("hair output '" + path +
                                "': unknown extension (expected .hair, .obj or .usda)");
}

const char* to_string(ObjLines lines)
{
    return lines == ObjLines::Segments ? "segments" : "polylines";
}

const char* to_string(UsdWispGroups groups)
{
    return groups == UsdWispGroups::Prims ? "prims" : "primvar";
}

ObjLines parse_obj_lines(std::string_view text, const std::string& what)
{
    for (const ObjLines lines : {ObjLines::Segments, ObjLines::Polylines})
        if (text == to_string(lines))
            return lines;
    throw InvalidInputException(what + ": '" + std::string(text) +
                                "' is not an OBJ line layout (segments or polylines)");
}

UsdWispGroups parse_usd_wisp_groups(std::string_view text, const std::string& what)
{
    for (const UsdWispGroups groups : {UsdWispGroups::Prims, UsdWispGroups::Primvar})
        if (text == to_string(groups))
            return groups;
    throw InvalidInputException(what + ": '" + std::string(text) +
                                "' is not a USD wisp grouping (prims or primvar)");
}

void write_hair_file(const HairStrands& strands, const std::string& path, const std::string& info)
{
    check_strand_layout(strands);
    check_strands(strands, 1, "HAIR");
    const std::size_t strand_count = strands.strand_count();
    if (strand_count > std::numeric_limits<std::uint32_t>::max())
        throw InvalidInputException("HAIR export: " + std::to_string(strand_count) +
                                    " strands exceed the format's 32-bit count");

    // The header's default segment count is informative (the segments array is always written);
    // the most common count makes it useful to readers that look at it, ties go to the smallest.
    std::map<std::uint32_t, std::size_t> segment_histogram;
    for (std::size_t s = 0; s < strand_count; ++s)
    {
        const std::uint32_t segments = strands.strand_size(s) - 1;
        if (segments > std::numeric_limits<std::uint16_t>::max())
            throw InvalidInputException("HAIR export: strand " + std::to_string(s) + " has " +
                                        std::to_string(segments) +
                                        " segments, the format allows at most 65535");
        ++segment_histogram[segments];
    }
    std::uint32_t default_segments = 0;
    std::size_t best = 0;
    for (const auto& [segments, count] : segment_histogram)
        if (count > best)
        {
            best = count;
            default_segments = segments;
        }
    const std::array<float, 3> default_colour = strands.wisps.empty()
                                                    ? std::array<float, 3>{0.0f, 0.0f, 0.0f}
                                                    : strands.wisps.front().colour;

    OutputFile out(path);
    out.put("HAIR");
    out.put_u32_le(static_cast<std::uint32_t>(strand_count));
    out.put_u32_le(static_cast<std::uint32_t>(strands.point_count()));
    out.put_u32_le(hair_flag_segments | hair_flag_points | hair_flag_colours);
    out.put_u32_le(default_segments);
    out.put_f32_le(hair_default_thickness);
    out.put_f32_le(0.0f); // default transparency: opaque
    for (float c : default_colour)
        out.put_f32_le(c);
    // The info field keeps a terminating NUL, so at most 87 characters of `info` fit.
    std::string info_field = info.substr(0, hair_info_size - 1);
    info_field.resize(hair_info_size, '\0');
    out.put(info_field);

    for (std::size_t s = 0; s < strand_count; ++s)
        out.put_u16_le(static_cast<std::uint16_t>(strands.strand_size(s) - 1));
    out.put_f32_array_le(strands.points.data(), strands.points.size());
    for (const HairStrands::WispRange& range : strands.wisps)
    {
        const std::uint32_t first_point = strands.strand_offsets[range.first_strand];
        const std::uint32_t end_point =
            strands.strand_offsets[range.first_strand + range.strand_count];
        for (std::uint32_t p = first_point; p < end_point; ++p)
            out.put_f32_array_le(range.colour.data(), 3);
    }
    out.close();
}

void write_obj_polylines(const HairStrands& strands, const std::string& path,
                         const Provenance* provenance, ObjLines lines)
{
    const std::string record = provenance ? provenance_json_line(*provenance) : std::string();
    check_strand_layout(strands);
    check_strands(strands, 2, "OBJ");

    OutputFile out(path);
    out.put("# Hair Studio strands as OBJ polylines: ");
    out.put_number(strands.strand_count());
    out.put(" strands, ");
    out.put_number(strands.point_count());
    out.put(" points, ");
    out.put_number(strands.wisps.size());
    if (lines == ObjLines::Segments)
        out.put(" wisps\n# one object per wisp, one 'l' per segment, a strand's segments in a row "
                "(global 1-based vertex indices)\n");
    else
        out.put(" wisps\n# one object per wisp, one 'l' per strand (global 1-based vertex "
                "indices)\n");
    if (provenance)
    {
        out.put("# hair-studio-provenance ");
        out.put(record);
        out.put('\n');
    }
    for (const HairStrands::WispRange& range : strands.wisps)
    {
        out.put("o wisp_");
        out.put_number(range.wisp_id);
        out.put('\n');
        const std::size_t end_strand = std::size_t{range.first_strand} + range.strand_count;
        const std::uint32_t first_point = strands.strand_offsets[range.first_strand];
        const std::uint32_t end_point = strands.strand_offsets[end_strand];
        for (std::uint32_t p = first_point; p < end_point; ++p)
        {
            const float* v = strands.points.data() + 3 * std::size_t{p};
            out.put("v ");
            out.put_xyz(v, ' ');
            out.put('\n');
        }
        for (std::size_t s = range.first_strand; s < end_strand; ++s)
        {
            // 1-based indices; 64-bit so that the last point's index + 1 cannot wrap.
            const std::uint64_t first = std::uint64_t{strands.strand_offsets[s]} + 1;
            const std::uint64_t end = std::uint64_t{strands.strand_offsets[s + 1]} + 1;
            if (lines == ObjLines::Segments)
                for (std::uint64_t i = first; i + 1 < end; ++i)
                {
                    out.put("l ");
                    out.put_number(i);
                    out.put(' ');
                    out.put_number(i + 1);
                    out.put('\n');
                }
            else
            {
                out.put('l');
                for (std::uint64_t i = first; i < end; ++i)
                {
                    out.put(' ');
                    out.put_number(i);
                }
                out.put('\n');
            }
        }
    }
    out.close();
}

namespace {

// One BasisCurves prim holding the strands of wisps [first_wisp, end_wisp) (all of them
// non-empty for a prim per wisp; the whole style for the primvar layout).
void put_basis_curves(OutputFile& out, const HairStrands& strands, std::size_t first_wisp,
                      std::size_t end_wisp, std::string_view name, UsdWispGroups groups,
                      float width)
{
    const std::size_t first_strand = strands.wisps[first_wisp].first_strand;
    const HairStrands::WispRange& last = strands.wisps[end_wisp - 1];
    const std::size_t end_strand = std::size_t{last.first_strand} + last.strand_count;
    const std::uint32_t first_point = strands.strand_offsets[first_strand];
    const std::uint32_t end_point = strands.strand_offsets[end_strand];

    out.put("    def BasisCurves \"");
    out.put(name);
    out.put("\"\n    {\n        uniform token type = \"linear\"\n");
    out.put("        int[] curveVertexCounts = [");
    for (std::size_t s = first_strand; s < end_strand; ++s)
    {
        if (s != first_strand)
            out.put(", ");
        out.put_number(strands.strand_size(s));
    }
    out.put("]\n        point3f[] points = [");
    std::array<float, 3> lo{std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                            std::numeric_limits<float>::max()};
    std::array<float, 3> hi{-lo[0], -lo[1], -lo[2]};
    for (std::uint32_t p = first_point; p < end_point; ++p)
    {
        const float* v = strands.points.data() + 3 * std::size_t{p};
        if (p != first_point)
            out.put(", ");
        put_vec3(out, v);
        for (int k = 0; k < 3; ++k)
        {
            lo[k] = std::min(lo[k], v[k]);
            hi[k] = std::max(hi[k], v[k]);
        }
    }
    out.put("]\n        float[] widths = [");
    out.put_number(width);
    out.put("] (\n            interpolation = \"constant\"\n        )\n");
    if (groups == UsdWispGroups::Primvar)
    {
        // One value a curve ("uniform"), in curve order: every strand's wisp id, then its colour.
        bool first = true;
        out.put("        int[] primvars:groom_group_id = [");
        for (std::size_t w = first_wisp; w < end_wisp; ++w)
            for (std::uint32_t i = 0; i < strands.wisps[w].strand_count; ++i)
            {
                if (!first)
                    out.put(", ");
                first = false;
                out.put_number(strands.wisps[w].wisp_id);
            }
        out.put("] (\n            interpolation = \"uniform\"\n        )\n");
        first = true;
        out.put("        color3f[] primvars:displayColor = [");
        for (std::size_t w = first_wisp; w < end_wisp; ++w)
            for (std::uint32_t i = 0; i < strands.wisps[w].strand_count; ++i)
            {
                if (!first)
                    out.put(", ");
                first = false;
                put_vec3(out, strands.wisps[w].colour.data());
            }
        out.put("] (\n            interpolation = \"uniform\"\n        )\n");
    }
    else
    {
        out.put("        color3f[] primvars:displayColor = [");
        put_vec3(out, strands.wisps[first_wisp].colour.data());
        out.put("] (\n            interpolation = \"constant\"\n        )\n");
    }
    // Like UsdGeomCurves::ComputeExtent, the extent bounds the swept width, not just points: a
    // width is a diameter, so half of it on each side.
    for (int k = 0; k < 3; ++k)
    {
        lo[k] -= 0.5f * width;
        hi[k] += 0.5f * width;
    }
    out.put("        float3[] extent = [");
    put_vec3(out, lo.data());
    out.put(", ");
    put_vec3(out, hi.data());
    out.put("]\n    }\n");
}

} // namespace

void write_usda_curves(const HairStrands& strands, const LengthUnit& units, const std::string& path,
                       const Provenance* provenance, UsdWispGroups groups)
{
    const double mpu = meters_per_unit(units);
    std::string record;
    if (provenance)
        for (const char c : provenance_json_line(*provenance))
        {
            // A USD string: backslash escapes; the JSON line has no newline or control character.
            if (c == '\\' || c == '"')
                record += '\\';
            record += c;
        }
    check_strand_layout(strands);
    check_strands(strands, 2, "USDA");
    std::set<std::uint32_t> ids;
    for (std::size_t w = 0; w < strands.wisps.size(); ++w)
        if (!ids.insert(strands.wisps[w].wisp_id).second)
            throw InvalidInputException(
                "USDA export: " + wisp_label(strands, w) + " repeats a wisp id" +
                (groups == UsdWispGroups::Prims ? ", prim names must be unique"
                                                : ", groom_group_id must tell wisps apart"));
    const float width = static_cast<float>(usd_strand_width_cm / units.cm_per_unit);

    OutputFile out(path);
    out.put("#usda 1.0\n(\n    defaultPrim = \"Hair\"\n    metersPerUnit = ");
    put_meters_per_unit(out, mpu);
    out.put("\n    upAxis = \"Y\"\n");
    if (provenance)
    {
        out.put("    customLayerData = {\n        string hairStudioProvenance = \"");
        out.put(record);
        out.put("\"\n    }\n");
    }
    out.put(")\n\ndef Xform \"Hair\"\n{\n");
    if (groups == UsdWispGroups::Primvar)
    {
        // Empty wisps have no curve and so no value; a style without strands, no prim.
        if (strands.strand_count() > 0)
            put_basis_curves(out, strands, 0, strands.wisps.size(), "strands", groups, width);
    }
    else
    {
        bool first_prim = true;
        for (std::size_t w = 0; w < strands.wisps.size(); ++w)
        {
            // A BasisCurves prim without curves would need empty but consistent arrays and an
            // undefined extent; skipping the prim says the same thing more simply.
            if (strands.wisps[w].strand_count == 0)
                continue;
            if (!first_prim)
                out.put('\n');
            first_prim = false;
            put_basis_curves(out, strands, w, w + 1,
                             "wisp_" + std::to_string(strands.wisps[w].wisp_id), groups, width);
        }
    }
    out.put("}\n");
    out.close();
}

void write_hair(const HairStrands& strands, const LengthUnit& units, const std::string& path,
                const Provenance* provenance, const HairExportOptions& options)
{
    const HairFormat format = hair_format_from_path(path);
    // A record that names a layout must name the one written: reproduce writes what it names.
    if (provenance && ((format == HairFormat::Obj && provenance->obj_lines &&
                        *provenance->obj_lines != options.obj_lines) ||
                       (format == HairFormat::Usda && provenance->usd_wisp_groups &&
                        *provenance->usd_wisp_groups != options.usd_wisp_groups)))
        throw InvalidInputException("hair output '" + path +
                                    "': the provenance record names another layout than the one "
                                    "written (" +
                                    (format == HairFormat::Obj
                                         ? std::string(to_string(options.obj_lines))
                                         : std::string(to_string(options.usd_wisp_groups))) +
                                    ")");
    switch (format)
    {
    case HairFormat::Hair:
        if (!provenance)
        {
            write_hair_file(strands, path);
            return;
        }
        write_hair_file(strands, path, hair_info_provenance_reference(*provenance));
        write_provenance_sidecar(path, *provenance);
        return;
    case HairFormat::Obj:
        write_obj_polylines(strands, path, provenance, options.obj_lines);
        return;
    case HairFormat::Usda:
        write_usda_curves(strands, units, path, provenance, options.usd_wisp_groups);
        return;
    }
}

std::vector<WispSummary> summarize(const HairStrands& strands)
{
    check_strand_layout(strands);
    if (strands.lengths.size() != strands.strand_count())
        throw InvalidInputException("hair strands: lengths holds " +
                                    std::to_string(strands.lengths.size()) + " entries for " +
                                    std::to_string(strands.strand_count()) + " strands");
    std::vector<WispSummary> result;
    result.reserve(strands.wisps.size());
    for (const HairStrands::WispRange& range : strands.wisps)
    {
        WispSummary summary;
        summary.wisp_id = range.wisp_id;
        summary.first_strand = range.first_strand;
        summary.strand_count = range.strand_count;
        summary.area_cm2 = range.area_cm2;
        summary.achieved_density = range.area_cm2 > 0.0 ? range.strand_count / range.area_cm2 : 0.0;
        summary.key_length = range.key_length;
        if (range.strand_count > 0)
        {
            const auto first = strands.lengths.begin() + range.first_strand;
            const auto last = first + range.strand_count;
            const auto [min_it, max_it] = std::minmax_element(first, last);
            summary.length_min = *min_it;
            summary.length_max = *max_it;
            // Two passes: the variance of nearly equal lengths cancels badly in one pass.
            double sum = 0.0;
            for (auto it = first; it != last; ++it)
                sum += *it;
            const double n = static_cast<double>(range.strand_count);
            summary.length_mean = sum / n;
            double squares = 0.0;
            for (auto it = first; it != last; ++it)
                squares += (*it - summary.length_mean) * (*it - summary.length_mean);
            summary.length_sd = std::sqrt(squares / n);
        }
        result.push_back(summary);
    }
    return result;
}

void write_summary(const HairStrands& strands, const LengthUnit& units, const std::string& path,
                   const Provenance* provenance)
{
    const std::string ext = detail::json_or_csv_extension(path, "summary");
    if (!std::isfinite(units.cm_per_unit) || units.cm_per_unit <= 0.0)
        throw InvalidInputException("summary output '" + path +
                                    "': cm_per_unit must be finite and > 0, got " +
                                    std::to_string(units.cm_per_unit));
    // Every length in cm, whatever the head's unit.
    std::vector<WispSummary> summaries = summarize(strands);
    for (WispSummary& s : summaries)
        for (double* v :
             {&s.key_length, &s.length_mean, &s.length_sd, &s.length_min, &s.length_max})
            *v = to_cm(*v, units);

    if (ext == ".json")
    {
        // ordered_json keeps the documented key order instead of sorting keys.
        nlohmann::ordered_json wisps = nlohmann::ordered_json::array();
        for (const WispSummary& s : summaries)
            wisps.push_back({{"id", s.wisp_id},
                             {"first_strand", s.first_strand},
                             {"strand_count", s.strand_count},
                             {"area_cm2", s.area_cm2},
                             {"achieved_density", s.achieved_density},
                             {"key_length_cm", s.key_length},
                             {"length_mean_cm", s.length_mean},
                             {"length_sd_cm", s.length_sd},
                             {"length_min_cm", s.length_min},
                             {"length_max_cm", s.length_max}});
        nlohmann::ordered_json doc;
        doc["format"] = "hair-studio-summary";
        // Version 2: lengths in cm (version 1 wrote them in head units).
        doc["version"] = 2;
        if (provenance)
            doc["provenance"] = nlohmann::ordered_json::parse(provenance_json_line(*provenance));
        doc["strands"] = strands.strand_count();
        doc["points"] = strands.point_count();
        doc["units"] = detail::figure_units_json(units);
        doc["wisps"] = std::move(wisps);
        OutputFile out(path);
        out.put(detail::pretty_json(doc));
        out.put('\n');
        out.close();
        return;
    }

    OutputFile out(path);
    out.put("id,first_strand,strand_count,area_cm2,achieved_density,key_length_cm,length_mean_cm,"
            "length_sd_cm,length_min_cm,length_max_cm\n");
    for (const WispSummary& s : summaries)
    {
        out.put_number(s.wisp_id);
        out.put(',');
        out.put_number(s.first_strand);
        out.put(',');
        out.put_number(s.strand_count);
        for (double v : {s.area_cm2, s.achieved_density, s.key_length, s.length_mean, s.length_sd,
                         s.length_min, s.length_max})
        {
            out.put(',');
            out.put_number(v);
        }
        out.put('\n');
    }
    out.close();
    if (provenance)
        write_provenance_sidecar(path, *provenance);
}

} // namespace hair
