#include "hair/io/hair_import.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <string_view>

#include "hair/base/errors.h"
#include "hair/base/input_file.h"
#include "hair/base/text.h"
#include "io/hair_import_builder.h"

namespace hair {

namespace {

static_assert(std::numeric_limits<float>::is_iec559, "the binary hair formats store IEEE floats");

// Opens a regular file and reports its size; reads ranges the caller has checked against that
// size, so a short read means the file changed or the device failed (IOException).
class BinaryFile
{
public:
    explicit BinaryFile(const std::string& path) : path_(path)
    {
        in_ = open_regular_file(path, &size_);
        if (size_ == 0)
            throw FormatException(path + ": empty file");
    }

    std::uint64_t size() const { return size_; }

    void read(std::uint64_t offset, void* destination, std::size_t n)
    {
        if (n == 0)
            return;
        if (offset != position_)
            in_.seekg(static_cast<std::streamoff>(offset));
        in_.read(static_cast<char*>(destination), static_cast<std::streamsize>(n));
        if (!in_ || in_.gcount() != static_cast<std::streamsize>(n))
            throw IOException(path_ + ": read failed at byte " + std::to_string(offset));
        position_ = offset + n;
    }

    // n little-endian float32 values starting at `offset`, appended to `out`.
    void read_floats(std::uint64_t offset, std::size_t n, std::vector<float>& out)
    {
        const std::size_t first = out.size();
        out.resize(first + n);
        read(offset, out.data() + first, n * sizeof(float));
        if constexpr (std::endian::native == std::endian::big)
            for (std::size_t i = first; i < out.size(); ++i)
                out[i] = std::bit_cast<float>(byteswap32(std::bit_cast<std::uint32_t>(out[i])));
    }

private:
    static std::uint32_t byteswap32(std::uint32_t v)
    {
        return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
    }

    std::string path_;
    std::ifstream in_;
    std::uint64_t size_{0};
    std::uint64_t position_{0};
};

std::uint32_t u32_le(const unsigned char* p)
{
    return std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 |
           std::uint32_t{p[3]} << 24;
}
std::int32_t i32_le(const unsigned char* p)
{
    return std::bit_cast<std::int32_t>(u32_le(p));
}
float f32_le(const unsigned char* p)
{
    return std::bit_cast<float>(u32_le(p));
}

std::string over_limit(std::uint64_t points, const HairImportOptions& options)
{
    return std::to_string(points) + " points, over the limit of " +
           std::to_string(options.max_points) + " (HairImportOptions::max_points)";
}

std::string too_many_points(const std::string& path, std::uint64_t points,
                            const HairImportOptions& options)
{
    return path + ": " + over_limit(points, options);
}

// The first non-finite coordinate of points [first_point, end) read from a binary array that
// starts at `byte_offset` with `stride` bytes a point, as a FormatException naming the strand.
void check_finite_points(const detail::StrandBuilder& b, std::size_t first_point,
                         std::uint64_t byte_offset, std::uint64_t stride, const std::string& path)
{
    for (std::size_t i = 3 * first_point; i < b.points.size(); ++i)
    {
        if (std::isfinite(b.points[i]))
            continue;
        const std::size_t point = i / 3;
        const auto it =
            std::upper_bound(b.offsets.begin(), b.offsets.end(), static_cast<std::uint32_t>(point));
        const std::size_t strand = static_cast<std::size_t>(it - b.offsets.begin()) - 1;
        throw FormatException(
            path + ": byte " +
            std::to_string(byte_offset + stride * (point - first_point) + 4 * (i % 3)) +
            ": strand " + std::to_string(strand) + " point " +
            std::to_string(point - b.offsets[strand]) + " has a non-finite coordinate");
    }
}

bool parse_wisp_id(const std::string& group_path, std::uint32_t& id)
{
    // The last path component (USD prims are paths), "wisp_" and a decimal number.
    const std::string_view name =
        std::string_view(group_path).substr(group_path.find_last_of('/') + 1);
    constexpr std::string_view prefix = "wisp_";
    if (name.size() <= prefix.size() || name.substr(0, prefix.size()) != prefix)
        return false;
    const std::string_view digits = name.substr(prefix.size());
    if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
        return false;
    const auto result = std::from_chars(digits.data(), digits.data() + digits.size(), id);
    return result.ec == std::errc() && result.ptr == digits.data() + digits.size();
}

} // namespace

namespace detail {

void check_import_options(const HairImportOptions& options)
{
    if (options.max_points > std::numeric_limits<std::uint32_t>::max())
        throw InvalidInputException("hair import: max_points " +
                                    std::to_string(options.max_points) +
                                    " exceeds 2^32 - 1 (strand offsets are 32-bit)");
    for (const std::optional<LengthUnit>* unit : {&options.file_units, &options.target_units})
        if (*unit && (!std::isfinite((*unit)->cm_per_unit) || (*unit)->cm_per_unit <= 0.0))
            throw InvalidInputException("hair import: length unit '" + (*unit)->name +
                                        "' needs a finite cm_per_unit > 0, got " +
                                        std::to_string((*unit)->cm_per_unit));
    check_similarity(options.transform);
}

std::string read_whole_file(const std::string& path, const std::string& what)
{
    if (regular_file_size(path) == 0)
        throw FormatException(path + ": empty file");
    return read_file_bounded(path,
                             {what, hair_text_memory_per_byte, default_memory_budget_bytes, true});
}

ImportedHair finish_import(StrandBuilder&& b, HairFileFormat format, const std::string& path,
                           const HairImportOptions& options)
{
    ImportedHair out;
    out.format = format;
    out.file_strands = b.strand_count();
    out.notes = std::move(b.notes);
    out.up_axis = std::move(b.up_axis);
    out.info = std::move(b.info);
    if (b.groups.empty())
        b.groups.push_back({});

    // Drop short strands in place (kept strands only move towards the front), remembering
    // where each group starts among the kept ones.
    const bool colours = !b.colours.empty();
    const std::uint32_t min_points = options.keep_single_point_strands ? 1 : 2;
    std::vector<std::size_t> group_first(b.groups.size(), 0);
    std::size_t next_group = 0;
    std::size_t kept = 0;
    std::uint32_t begin = 0;
    for (std::size_t s = 0; s < out.file_strands; ++s)
    {
        while (next_group < b.groups.size() && b.groups[next_group].first_strand <= s)
            group_first[next_group++] = kept;
        const std::uint32_t end = b.offsets[s + 1];
        const std::uint32_t n = end - begin;
        if (n >= min_points)
        {
            const std::uint32_t to = b.offsets[kept];
            if (to != begin)
            {
                std::copy(b.points.begin() + 3 * std::ptrdiff_t{begin},
                          b.points.begin() + 3 * std::ptrdiff_t{end},
                          b.points.begin() + 3 * std::ptrdiff_t{to});
                if (colours)
                    std::copy(b.colours.begin() + 3 * std::ptrdiff_t{begin},
                              b.colours.begin() + 3 * std::ptrdiff_t{end},
                              b.colours.begin() + 3 * std::ptrdiff_t{to});
            }
            b.offsets[kept + 1] = to + n;
            ++kept;
        }
        begin = end;
    }
    while (next_group < b.groups.size())
        group_first[next_group++] = kept;
    out.dropped_strands = out.file_strands - kept;
    if (kept == 0)
    {
        std::string why = path + ": no strand to import";
        if (out.file_strands > 0)
            why += " (all " + std::to_string(out.file_strands) + " strands have fewer than " +
                   std::to_string(min_points) + " points)";
        throw FormatException(why);
    }
    b.offsets.resize(kept + 1);
    b.points.resize(3 * std::size_t{b.offsets.back()});
    if (colours)
        b.colours.resize(b.points.size());
    if (out.dropped_strands > 0)
        out.notes.push_back("dropped " + std::to_string(out.dropped_strands) + " of " +
                            std::to_string(out.file_strands) + " strands with fewer than " +
                            std::to_string(min_points) + " points");

    HairStrands& strands = out.strands;
    strands.points.assign(b.points.begin(), b.points.end());
    b.points = {};
    strands.strand_offsets = std::move(b.offsets);
    out.point_colours = std::move(b.colours);
    std::vector<std::optional<std::uint32_t>> group_ids; // of the groups with strands
    for (std::size_t g = 0; g < b.groups.size(); ++g)
    {
        const std::size_t last = g + 1 < b.groups.size() ? group_first[g + 1] : kept;
        if (last == group_first[g])
            continue;
        HairStrands::WispRange range;
        range.wisp_id = static_cast<std::uint32_t>(strands.wisps.size());
        range.first_strand = static_cast<std::uint32_t>(group_first[g]);
        range.strand_count = static_cast<std::uint32_t>(last - group_first[g]);
        range.colour = b.groups[g].colour;
        strands.wisps.push_back(range);
        out.group_names.push_back(std::move(b.groups[g].name));
        group_ids.push_back(b.groups[g].wisp_id);
    }
    // Our own files name groups wisp_<id> or give their ids (groom_group_id): keep those ids when
    // they are all there and distinct.
    std::vector<std::uint32_t> ids(out.group_names.size());
    std::set<std::uint32_t> distinct;
    bool named = true;
    for (std::size_t w = 0; w < ids.size() && named; ++w)
    {
        const std::optional<std::uint32_t>& given = group_ids[w];
        if (given)
            ids[w] = *given;
        named =
            (given || parse_wisp_id(out.group_names[w], ids[w])) && distinct.insert(ids[w]).second;
    }
    if (named)
        for (std::size_t w = 0; w < ids.size(); ++w)
            strands.wisps[w].wisp_id = ids[w];

    compute_strand_lengths(strands);
    const std::optional<LengthUnit> source = options.file_units ? options.file_units : b.file_units;
    out.units = source;
    if (options.target_units)
    {
        if (source)
        {
            const SimilarityTransform conversion = unit_conversion(*source, *options.target_units);
            if (!conversion.is_identity())
                transform_strands(strands, conversion);
        }
        out.units = options.target_units;
    }
    if (!options.transform.is_identity())
        transform_strands(strands, options.transform);
    return out;
}

} // namespace detail

const char* hair_file_format_name(HairFileFormat format)
{
    switch (format)
    {
    case HairFileFormat::Hair:
        return "HAIR";
    case HairFileFormat::UscData:
        return "USC-HairSalon data";
    case HairFileFormat::TressFx:
        return "TressFX";
    case HairFileFormat::Obj:
        return "OBJ";
    case HairFileFormat::Usda:
        return "USDA";
    }
    return "unknown";
}

HairFileFormat hair_file_format_from_path(const std::string& path)
{
    const std::string ext = lower_extension(path);
    if (ext == ".hair")
        return HairFileFormat::Hair;
    if (ext == ".data")
        return HairFileFormat::UscData;
    if (ext == ".tfx")
        return HairFileFormat::TressFx;
    if (ext == ".obj")
        return HairFileFormat::Obj;
    if (ext == ".usda" || ext == ".usd")
        return HairFileFormat::Usda;
    throw InvalidInputException("hair input '" + path +
                                "': unknown extension (expected .hair, .data, .tfx, .obj, .usda "
                                "or .usd)");
}

// --- HAIR --------------------------------------------------------------------------------------

ImportedHair read_hair_file(const std::string& path, const HairImportOptions& options)
{
    constexpr std::uint64_t header_size = 128;
    constexpr std::uint32_t flag_segments = 1u << 0, flag_points = 1u << 1,
                            flag_thickness = 1u << 2, flag_transparency = 1u << 3,
                            flag_colours = 1u << 4;
    detail::check_import_options(options);
    BinaryFile file(path);
    const std::uint64_t size = file.size();
    if (size < header_size)
        throw FormatException(path + ": " + std::to_string(size) +
                              " bytes, shorter than the 128-byte HAIR header (truncated)");
    std::array<unsigned char, header_size> h{};
    file.read(0, h.data(), h.size());
    if (std::memcmp(h.data(), "HAIR", 4) != 0)
        throw FormatException(path + ": byte 0: signature is not 'HAIR' (not a HAIR file)");
    const std::uint32_t strand_count = u32_le(&h[4]);
    const std::uint32_t point_count = u32_le(&h[8]);
    const std::uint32_t flags = u32_le(&h[12]);
    const std::uint32_t default_segments = u32_le(&h[16]);
    if (flags & ~std::uint32_t{0x1f})
        throw FormatException(path + ": byte 12: unknown array flags 0x" + [&] {
            char text[16];
            const auto r = std::to_chars(text, text + sizeof text, flags, 16);
            return std::string(text, r.ptr);
        }());
    if (!(flags & flag_points))
        throw FormatException(path + ": byte 12: the array flags announce no points array");
    if (point_count > options.max_points)
        throw FormatException(too_many_points(path, point_count, options) + " announced at byte 8");

    const bool has_segments = flags & flag_segments;
    const std::uint64_t segments_bytes = has_segments ? 2 * std::uint64_t{strand_count} : 0;
    const std::uint64_t n = point_count;
    const std::uint64_t points_offset = header_size + segments_bytes;
    const std::uint64_t thickness_offset = points_offset + 12 * n;
    const std::uint64_t transparency_offset =
        thickness_offset + (flags & flag_thickness ? 4 * n : 0);
    const std::uint64_t colours_offset =
        transparency_offset + (flags & flag_transparency ? 4 * n : 0);
    const std::uint64_t expected = colours_offset + (flags & flag_colours ? 12 * n : 0);
    if (size != expected)
        throw FormatException(path + ": the file is " + std::to_string(size) +
                              " bytes, its header (" + std::to_string(strand_count) + " strands, " +
                              std::to_string(point_count) + " points, its array flags) announces " +
                              std::to_string(expected) +
                              (size < expected ? " (truncated)" : " (trailing bytes)"));

    // Reserved only once the counts are known to fit the file (a strand count without a segments
    // array is bounded by the points, not by the size; found by fuzzing).
    detail::StrandBuilder b;
    if (has_segments)
    {
        b.offsets.reserve(std::size_t{strand_count} + 1);
        std::vector<unsigned char> segments(static_cast<std::size_t>(segments_bytes));
        file.read(header_size, segments.data(), segments.size());
        std::uint64_t total = 0;
        for (std::uint32_t s = 0; s < strand_count; ++s)
        {
            total += std::uint64_t{segments[2 * s]} + (std::uint64_t{segments[2 * s + 1]} << 8) + 1;
            if (total > n)
                throw FormatException(path + ": byte " + std::to_string(header_size + 2 * s) +
                                      ": strand " + std::to_string(s) + " runs past the header's " +
                                      std::to_string(n) + " points (segments array)");
            b.offsets.push_back(static_cast<std::uint32_t>(total));
        }
        if (total != n)
            throw FormatException(path + ": the segments array holds " + std::to_string(total) +
                                  " points, the header says " + std::to_string(n));
    }
    else
    {
        const std::uint64_t per_strand = std::uint64_t{default_segments} + 1;
        if (std::uint64_t{strand_count} * per_strand != n)
            throw FormatException(path + ": byte 16: " + std::to_string(strand_count) +
                                  " strands of " + std::to_string(default_segments) +
                                  " default segments hold " +
                                  std::to_string(std::uint64_t{strand_count} * per_strand) +
                                  " points, the header says " + std::to_string(n));
        b.offsets.reserve(std::size_t{strand_count} + 1);
        for (std::uint32_t s = 0; s < strand_count; ++s)
            b.offsets.push_back(static_cast<std::uint32_t>((s + 1) * per_strand));
    }

    file.read_floats(points_offset, static_cast<std::size_t>(3 * n), b.points);
    check_finite_points(b, 0, points_offset, 12, path);
    if (flags & flag_colours)
        file.read_floats(colours_offset, static_cast<std::size_t>(3 * n), b.colours);
    if (flags & flag_thickness)
        b.notes.push_back("the per-point thickness array is not read");
    if (flags & flag_transparency)
        b.notes.push_back("the per-point transparency array is not read");

    detail::ImportGroup group;
    for (int k = 0; k < 3; ++k)
        group.colour[k] = f32_le(&h[28 + 4 * k]);
    b.groups.push_back(group);
    const auto info_end = std::find(h.begin() + 40, h.end(), '\0');
    b.info.assign(h.begin() + 40, info_end);
    return detail::finish_import(std::move(b), HairFileFormat::Hair, path, options);
}

// --- USC-HairSalon -----------------------------------------------------------------------------

ImportedHair read_usc_data(const std::string& path, const HairImportOptions& options)
{
    detail::check_import_options(options);
    BinaryFile file(path);
    const std::uint64_t size = file.size();
    if (size < 4)
        throw FormatException(path + ": " + std::to_string(size) +
                              " bytes, shorter than the 4-byte strand count (truncated)");
    unsigned char word[4];
    file.read(0, word, 4);
    const std::int32_t strand_count = i32_le(word);
    if (strand_count < 0)
        throw FormatException(path + ": byte 0: negative strand count " +
                              std::to_string(strand_count));
    // Every strand takes at least its 4-byte point count.
    if (4 * std::uint64_t(strand_count) > size - 4)
        throw FormatException(path + ": byte 0: " + std::to_string(strand_count) +
                              " strands need at least " +
                              std::to_string(4 * std::uint64_t(strand_count) + 4) +
                              " bytes, the file has " + std::to_string(size) + " (truncated)");

    detail::StrandBuilder b;
    b.offsets.reserve(static_cast<std::size_t>(strand_count) + 1);
    std::uint64_t position = 4;
    for (std::int32_t s = 0; s < strand_count; ++s)
    {
        if (size - position < 4)
            throw FormatException(path + ": byte " + std::to_string(position) + ": strand " +
                                  std::to_string(s) + " has no point count (truncated)");
        file.read(position, word, 4);
        const std::int32_t n = i32_le(word);
        if (n < 0)
            throw FormatException(path + ": byte " + std::to_string(position) + ": strand " +
                                  std::to_string(s) + " has a negative point count " +
                                  std::to_string(n));
        position += 4;
        const std::uint64_t bytes = 12 * std::uint64_t(n);
        if (bytes > size - position)
            throw FormatException(path + ": byte " + std::to_string(position - 4) + ": strand " +
                                  std::to_string(s) + " has " + std::to_string(n) + " points (" +
                                  std::to_string(bytes) + " bytes), only " +
                                  std::to_string(size - position) + " bytes remain (truncated)");
        if (b.point_count() + std::uint64_t(n) > options.max_points)
            throw FormatException(
                too_many_points(path, b.point_count() + std::uint64_t(n), options) + " by strand " +
                std::to_string(s));
        const std::size_t first = b.point_count();
        file.read_floats(position, 3 * static_cast<std::size_t>(n), b.points);
        b.end_strand();
        check_finite_points(b, first, position, 12, path);
        position += bytes;
    }
    if (position != size)
        throw FormatException(path + ": byte " + std::to_string(position) + ": " +
                              std::to_string(size - position) +
                              " trailing bytes after the last of " + std::to_string(strand_count) +
                              " strands (the strand count does not match the file)");
    return detail::finish_import(std::move(b), HairFileFormat::UscData, path, options);
}

// --- TressFX -----------------------------------------------------------------------------------

namespace {

// Both versions store every strand with the header's vertex count, the positions in one array.
struct TressFxLayout
{
    std::uint32_t strand_count{0};
    std::uint32_t per_strand{0};
    std::uint64_t positions_offset{0};
    std::uint64_t stride{0}; // bytes a vertex: float4 (TressFX 4) or float3 (TressFX 3)
};

// The strands of `layout`, its counts checked against the limit and the file before anything is
// allocated; `offset_field` names the position offset's field (and its byte) in messages.
detail::StrandBuilder read_tressfx_positions(BinaryFile& file, const std::string& path,
                                             const TressFxLayout& layout, std::uint64_t header_size,
                                             const std::string& offset_field,
                                             const HairImportOptions& options)
{
    const std::uint64_t size = file.size();
    if (layout.per_strand < 2)
        throw FormatException(path + ": byte 8: " + std::to_string(layout.per_strand) +
                              " vertices per strand, a strand needs at least 2");
    const std::uint64_t total = std::uint64_t{layout.strand_count} * layout.per_strand;
    if (total > options.max_points)
        throw FormatException(too_many_points(path, total, options) + " (" +
                              std::to_string(layout.strand_count) + " strands of " +
                              std::to_string(layout.per_strand) + " vertices announced at byte 4)");
    if (layout.positions_offset < header_size)
        throw FormatException(path + ": " + offset_field + " " +
                              std::to_string(layout.positions_offset) + " points into the " +
                              std::to_string(header_size) + "-byte header");
    const std::uint64_t end = layout.positions_offset + layout.stride * total;
    if (end > size)
        throw FormatException(path + ": the position array (" + std::to_string(total) +
                              (layout.stride == 16 ? " float4" : " float3") + " from byte " +
                              std::to_string(layout.positions_offset) + ") ends at byte " +
                              std::to_string(end) + ", past the file's " + std::to_string(size) +
                              " bytes (truncated)");

    detail::StrandBuilder b;
    b.offsets.reserve(std::size_t{layout.strand_count} + 1);
    b.points.reserve(static_cast<std::size_t>(3 * total));
    if (layout.stride == 12)
        file.read_floats(layout.positions_offset, static_cast<std::size_t>(3 * total), b.points);
    else
    {
        // float4 positions, read a block at a time; w (inverse mass) is dropped.
        constexpr std::size_t block = 1 << 14;
        std::vector<float> xyzw;
        for (std::uint64_t first = 0; first < total; first += block)
        {
            const std::size_t count =
                static_cast<std::size_t>(std::min<std::uint64_t>(block, total - first));
            xyzw.clear();
            file.read_floats(layout.positions_offset + 16 * first, 4 * count, xyzw);
            for (std::size_t i = 0; i < count; ++i)
                b.points.insert(b.points.end(), xyzw.begin() + 4 * std::ptrdiff_t(i),
                                xyzw.begin() + 4 * std::ptrdiff_t(i) + 3);
        }
    }
    for (std::uint32_t s = 0; s < layout.strand_count; ++s)
        b.offsets.push_back(static_cast<std::uint32_t>((std::uint64_t{s} + 1) * layout.per_strand));
    check_finite_points(b, 0, layout.positions_offset, layout.stride, path);
    return b;
}

// TressFX 4: TressFXTFXFileHeader (TressFXFileFormat.h of AMD's TressFX 4), 160 bytes.
ImportedHair read_tressfx4(BinaryFile& file, const std::string& path,
                           const HairImportOptions& options)
{
    constexpr std::uint64_t header_size = 160; // 8 fields and 32 reserved, 4 bytes each
    if (file.size() < header_size)
        throw FormatException(path + ": " + std::to_string(file.size()) +
                              " bytes, shorter than the 160-byte TressFX 4 header (truncated)");
    std::array<unsigned char, header_size> h{};
    file.read(0, h.data(), h.size());
    const TressFxLayout layout{u32_le(&h[4]), u32_le(&h[8]), u32_le(&h[12]), 16};
    detail::StrandBuilder b = read_tressfx_positions(file, path, layout, header_size,
                                                     "byte 12: offsetVertexPosition", options);
    b.notes.push_back("TressFX: the fourth position component (inverse mass) and the UV, "
                      "thickness and colour arrays are not read");
    return detail::finish_import(std::move(b), HairFileFormat::TressFx, path, options);
}

// TressFX 3. The layout is that of `struct TressFXFileObject` in amd_tressfx/src/
// TressFXFileFormat.h of AMD's TressFX 3.x (GPUOpen-Effects/TressFX: the same struct in 3.0,
// commit 5fac014, and in 3.1.1), as TressFXAssetLoader::LoadAppend in amd_tressfx/src/
// TressFXAsset.cpp reads it and the 3.x Maya exporter (amd_tressfx_tools/MayaPlugin/src/
// TressFX_Exporter.py, SaveTFXBinaryFile) writes it; little-endian, 296 bytes:
//   0 float version (the exporter writes 3.0)        4 uint32 numGuideHairStrands
//   8 uint32 numVerticesPerStrand                   12 uint32 numFollowHairsPerGuideHair
//  16 BOOL bothEndsImmovable (the exporter: a ctypes c_bool, padded to 4 bytes)
//  20 uint32 reserved1[31]
// 144 uint32 verticesOffset (the exporter: 296, right after the header)
// 148 perStrandThicknessOffset, 152 perStrandTexCoordOffset, 156 perVertexColorOffset,
// 160 guideHairStrandOffset, 164 perVertexTexCoordOffset (uint32 each, 0 = no array)
// 168 uint32 reserved2[32]
// then numGuideHairStrands * numVerticesPerStrand float3 positions at verticesOffset (the
// header's comment says FLOAT3[numGuideHairStrands]; LoadAppend reads numVerticesPerStrand
// float3 a strand). Every stored strand is a guide strand: LoadAppend marks each one so and
// ignores the guide array, and the follow strands are made at load time around each guide
// (TressFXAssetLoader::GenerateFollowHairs, with the application's TressFX_GuideFollowParams;
// LoadAppend does not use the file's numFollowHairsPerGuideHair). As for TressFX 4, whose files
// hold guide strands only, every stored strand is read and no follow strand is made. (3.1's
// LoadAppend also drops the strands past the last multiple of 64, its compute shaders' thread
// group; that is the simulation's business, not the file's.)
ImportedHair read_tressfx3(BinaryFile& file, const std::string& path,
                           const HairImportOptions& options)
{
    constexpr std::uint64_t header_size = 296; // 5 fields, 31 reserved, 6 offsets, 32 reserved
    if (file.size() < header_size)
        throw FormatException(path + ": " + std::to_string(file.size()) +
                              " bytes, shorter than the 296-byte TressFX 3 header (truncated)");
    std::array<unsigned char, header_size> h{};
    file.read(0, h.data(), h.size());
    const TressFxLayout layout{u32_le(&h[4]), u32_le(&h[8]), u32_le(&h[144]), 12};
    const std::uint32_t follow_per_guide = u32_le(&h[12]);
    detail::StrandBuilder b = read_tressfx_positions(file, path, layout, header_size,
                                                     "byte 144: verticesOffset", options);
    b.notes.push_back("TressFX 3: the per-strand thickness and texture coordinates, the per-vertex "
                      "colours and texture coordinates and the guide-hair array are not read");
    if (follow_per_guide > 0)
        b.notes.push_back("TressFX 3: the file asks for " + std::to_string(follow_per_guide) +
                          " follow strands per guide strand, which TressFX makes at load time; "
                          "only the " +
                          std::to_string(layout.strand_count) + " guide strands stored are read");
    return detail::finish_import(std::move(b), HairFileFormat::TressFx, path, options);
}

} // namespace

ImportedHair read_tressfx(const std::string& path, const HairImportOptions& options)
{
    detail::check_import_options(options);
    BinaryFile file(path);
    if (file.size() < 4)
        throw FormatException(path + ": " + std::to_string(file.size()) +
                              " bytes, shorter than the 4-byte TressFX version (truncated)");
    unsigned char word[4];
    file.read(0, word, 4);
    const float version = f32_le(word);
    if (version >= 4.0f && version < 5.0f)
        return read_tressfx4(file, path, options);
    if (version >= 3.0f && version < 4.0f)
        return read_tressfx3(file, path, options);
    throw FormatException(path + ": byte 0: version " + std::to_string(version) +
                          " is not a TressFX 3 or 4 file");
}

// --- OBJ ---------------------------------------------------------------------------------------

ImportedHair read_obj_polylines(const std::string& path, const HairImportOptions& options)
{
    detail::check_import_options(options);
    const std::string text = detail::read_whole_file(path, "OBJ hair");

    detail::StrandBuilder b;
    b.groups.push_back({});
    std::vector<float> vertices;
    std::vector<long long> element;  // an `l` element's zero-based vertex indices
    long long chain_end = -1;        // the last vertex of the two-vertex `l` just before
    long long chain_before_end = -1; // and its first
    std::map<std::string, std::size_t> ignored;
    std::string logical;         // one statement, continuation lines joined
    std::size_t line_number = 0; // of the statement's first line
    std::size_t pos = 0;
    std::size_t physical_line = 0;

    auto fail = [&](const std::string& what) -> FormatException {
        return FormatException(path + ":" + std::to_string(line_number) + ": " + what);
    };
    std::vector<std::string_view> words;
    auto split = [&words](std::string_view s) {
        auto space = [](char c) {
            return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
        };
        words.clear();
        std::size_t i = 0;
        while (i < s.size())
        {
            while (i < s.size() && space(s[i]))
                ++i;
            const std::size_t start = i;
            while (i < s.size() && !space(s[i]))
                ++i;
            if (i > start)
                words.push_back(s.substr(start, i - start));
        }
    };

    while (pos < text.size())
    {
        // A statement: one line, or physical lines joined while they end in a backslash.
        line_number = physical_line + 1;
        std::string_view statement;
        bool joined = false;
        logical.clear();
        for (;;)
        {
            std::size_t eol = text.find('\n', pos);
            if (eol == std::string::npos)
                eol = text.size();
            std::string_view line(text.data() + pos, eol - pos);
            pos = eol < text.size() ? eol + 1 : eol;
            ++physical_line;
            if (!line.empty() && line.back() == '\r')
                line.remove_suffix(1);
            if (!line.empty() && line.back() == '\\' && pos < text.size())
            {
                logical.append(line.substr(0, line.size() - 1));
                logical.push_back(' ');
                joined = true;
                continue;
            }
            if (joined)
            {
                logical.append(line);
                statement = logical;
            }
            else
                statement = line;
            break;
        }
        statement = statement.substr(0, statement.find('#'));
        split(statement);
        if (words.empty())
            continue;
        const std::string_view key = words[0];
        if (key == "v")
        {
            if (words.size() < 4)
                throw fail("'v' needs 3 coordinates, got " + std::to_string(words.size() - 1));
            if (vertices.size() / 3 >= options.max_points)
                throw fail(over_limit(vertices.size() / 3 + 1, options) + " (vertices)");
            for (std::size_t k = 1; k <= 3; ++k)
            {
                float value = 0.0f;
                const std::string_view w = words[k];
                const auto r = std::from_chars(w.data(), w.data() + w.size(), value);
                if (r.ec != std::errc() || r.ptr != words[k].data() + words[k].size())
                    throw fail("'v' coordinate '" + std::string(words[k]) + "' is not a number");
                if (!std::isfinite(value))
                    throw fail("'v' coordinate '" + std::string(words[k]) + "' is not finite");
                vertices.push_back(value);
            }
        }
        else if (key == "l")
        {
            if (words.size() < 3)
                throw fail("'l' needs at least 2 vertex indices, got " +
                           std::to_string(words.size() - 1));
            const long long defined = static_cast<long long>(vertices.size() / 3);
            if (b.point_count() + (words.size() - 1) > options.max_points)
                throw fail(over_limit(b.point_count() + (words.size() - 1), options));
            element.clear();
            for (std::size_t k = 1; k < words.size(); ++k)
            {
                const std::string_view ref = words[k].substr(0, words[k].find('/'));
                long long index = 0;
                const auto r = std::from_chars(ref.data(), ref.data() + ref.size(), index);
                if (r.ec != std::errc() || r.ptr != ref.data() + ref.size())
                    throw fail("'l' vertex index '" + std::string(words[k]) +
                               "' is not an integer");
                const long long zero_based = index > 0 ? index - 1 : defined + index;
                if (index == 0 || zero_based < 0 || zero_based >= defined)
                    throw fail("'l' vertex index " + std::string(ref) + " is out of range (" +
                               std::to_string(defined) + " vertices defined so far)");
                element.push_back(zero_based);
            }
            // A strand written a segment at a time (ObjLines::Segments; Blender's export of
            // edges) is one polyline: a two-vertex element that starts at the vertex where the
            // two-vertex element just before it ended, and does not turn straight back,
            // continues that strand.
            std::size_t from = 0;
            const bool segment = element.size() == 2;
            if (segment && element[0] == chain_end && element[1] != chain_before_end)
            {
                b.offsets.pop_back();
                from = 1;
            }
            for (std::size_t k = from; k < element.size(); ++k)
            {
                const float* v = vertices.data() + 3 * static_cast<std::size_t>(element[k]);
                b.points.insert(b.points.end(), v, v + 3);
            }
            b.end_strand();
            chain_end = segment ? element[1] : -1;
            chain_before_end = segment ? element[0] : -1;
        }
        else if (key == "o" || key == "g")
        {
            // `g a b` puts what follows in several groups; the first name stands for them. A
            // strand does not continue into another group.
            chain_end = chain_before_end = -1;
            b.groups.push_back({words.size() > 1 ? std::string(words[1]) : std::string(),
                                b.strand_count(),
                                {0.0f, 0.0f, 0.0f},
                                {}});
        }
        else
            ++ignored[std::string(key)];
    }
    if (b.strand_count() == 0)
    {
        const auto faces = ignored.find("f");
        throw FormatException(path + ": no polylines ('l' lines)" +
                              (faces != ignored.end() ? " but " + std::to_string(faces->second) +
                                                            " faces: a mesh, not hair"
                                                      : std::string()));
    }
    if (!ignored.empty())
    {
        std::string note = "ignored OBJ statements:";
        for (const auto& [keyword, count] : ignored)
            note += " " + std::to_string(count) + " '" + keyword + "'";
        if (ignored.count("f"))
            note += " (faces are not hair)";
        b.notes.push_back(note);
    }
    return detail::finish_import(std::move(b), HairFileFormat::Obj, path, options);
}

// --- by extension ------------------------------------------------------------------------------

ImportedHair read_hair(const std::string& path, const HairImportOptions& options)
{
    switch (hair_file_format_from_path(path))
    {
    case HairFileFormat::Hair:
        return read_hair_file(path, options);
    case HairFileFormat::UscData:
        return read_usc_data(path, options);
    case HairFileFormat::TressFx:
        return read_tressfx(path, options);
    case HairFileFormat::Obj:
        return read_obj_polylines(path, options);
    case HairFileFormat::Usda:
        return read_usda_curves(path, options);
    }
    throw InvalidInputException("hair input '" + path + "': unknown format");
}

} // namespace hair
