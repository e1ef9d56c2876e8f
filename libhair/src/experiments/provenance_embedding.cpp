#include "hair/experiments/provenance_embedding.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "base/json_reader.h"
#include "experiments/provenance_json.h"
#include "hair/base/atomic_file.h"
#include "hair/base/errors.h"
#include "hair/base/input_file.h"
#include "hair/base/text.h"

namespace hair {

namespace {

using detail::Json;
using detail::JsonReader;

constexpr const char* hair_reference_prefix =
    "Hair Studio; provenance in sidecar .provenance.json, sha256:";
constexpr std::size_t hair_reference_digits = 24;
constexpr const char* obj_comment_prefix = "# hair-studio-provenance ";
constexpr const char* usda_key = "string hairStudioProvenance = \"";

std::string read_file(const std::string& path)
{
    return read_file_bounded(
        path, {"provenance", json_memory_per_byte, default_memory_budget_bytes, true});
}

bool is_sidecar_name(const std::string& path)
{
    static const std::string suffix = ".provenance.json";
    return path.size() > suffix.size() &&
           path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
}

Provenance read_sidecar(const std::string& output_path)
{
    const std::string sidecar = provenance_sidecar_path(output_path);
    if (!std::filesystem::exists(sidecar))
        throw IOException(output_path + ": holds no provenance record and has no sidecar " +
                          sidecar);
    return parse_provenance(read_file(sidecar), sidecar);
}

// The record in a USDA file's customLayerData (written by write_usda_curves), unescaped.
Provenance read_usda(const std::string& path)
{
    const std::string text = read_file(path);
    // The layer metadata comes before the first prim.
    const std::size_t end = std::min(text.find("\ndef "), text.size());
    const std::size_t at = text.find(usda_key);
    if (at == std::string::npos || at > end)
        throw IOException(path + ": holds no provenance record (no hairStudioProvenance in the "
                                 "layer's customLayerData)");
    std::string json;
    for (std::size_t i = at + std::strlen(usda_key); i < text.size(); ++i)
    {
        const char c = text[i];
        if (c == '"')
            return parse_provenance(json, path + " (customLayerData)");
        if (c == '\\' && i + 1 < text.size())
            json += text[++i];
        else if (c == '\n')
            break;
        else
            json += c;
    }
    throw IOException(path + ": the hairStudioProvenance string is not terminated");
}

Provenance read_obj(const std::string& path)
{
    std::ifstream in = open_regular_file(path); // streamed: only the comments at the top are read
    std::string line;
    const std::size_t prefix = std::strlen(obj_comment_prefix);
    // The record is in the comments at the top, before the first vertex.
    while (std::getline(in, line) && !line.empty() && line[0] == '#')
        if (line.compare(0, prefix, obj_comment_prefix) == 0)
            return parse_provenance(line.substr(prefix), path + " (provenance comment)");
    throw IOException(path + ": holds no provenance record (no '" +
                      std::string(obj_comment_prefix, prefix - 1) + "' comment at the top)");
}

Provenance read_hair(const std::string& path)
{
    const std::string header = read_file_prefix(path, 128);
    if (header.size() != 128 || header.compare(0, 4, "HAIR") != 0)
        throw IOException(path + ": not a HAIR file (no 128-byte header starting with \"HAIR\")");
    const char* field = header.data() + 40; // the 88-byte info field, NUL-terminated
    const std::string info(field, std::find(field, field + 88, '\0'));
    const std::size_t prefix = std::strlen(hair_reference_prefix);
    if (info.compare(0, prefix, hair_reference_prefix) != 0 ||
        info.size() != prefix + hair_reference_digits)
        throw IOException(path + ": holds no provenance reference (its info field is \"" + info +
                          "\")");
    const std::string sidecar = provenance_sidecar_path(path);
    if (!std::filesystem::exists(sidecar))
        throw IOException(path + ": its provenance sidecar " + sidecar + " is missing");
    const std::string bytes = read_file(sidecar);
    const std::string hash = sha256_hex(bytes);
    if (hash.compare(0, hair_reference_digits, info, prefix, hair_reference_digits) != 0)
        throw IOException(sidecar + ": is not the sidecar of " + path + " (its SHA-256 starts " +
                          hash.substr(0, hair_reference_digits) +
                          ", the HAIR file's info field names " + info.substr(prefix) + ")");
    return parse_provenance(bytes, sidecar);
}

} // namespace

std::string provenance_sidecar_path(const std::string& output_path)
{
    return output_path + ".provenance.json";
}

bool provenance_in_sidecar(const std::string& output_path)
{
    const std::string ext = lower_extension(output_path);
    return ext == ".hair" || ext == ".csv";
}

void write_provenance_sidecar(const std::string& output_path, const Provenance& record)
{
    write_file_atomically(provenance_sidecar_path(output_path), serialize_provenance(record));
}

std::string hair_info_provenance_reference(const Provenance& record)
{
    return hair_reference_prefix +
           sha256_hex(serialize_provenance(record)).substr(0, hair_reference_digits);
}

Provenance read_provenance(const std::string& path)
{
    const std::string ext = lower_extension(path);
    if (is_sidecar_name(path))
        return parse_provenance(read_file(path), path);
    if (ext == ".json")
    {
        const std::string text = read_file(path);
        const JsonReader reader(path);
        const Json root = reader.parse(text);
        if (root.is_object())
        {
            const auto format = root.find("format");
            if (format != root.end() && format->is_string() &&
                format->get<std::string>() == Provenance::format_name)
                return detail::read_record(root, path);
            if (const auto it = root.find("provenance"); it != root.end())
                return detail::read_record(*it, path + " (\"provenance\")");
        }
        throw IOException(path + ": holds no provenance record (neither a record nor a JSON output "
                                 "with a \"provenance\" object)");
    }
    if (ext == ".obj")
        return read_obj(path);
    if (ext == ".usda")
        return read_usda(path);
    if (ext == ".hair")
        return read_hair(path);
    if (ext == ".csv")
        return read_sidecar(path);
    throw IOException(path + ": unknown kind of file (expected a .provenance.json record, or a "
                             ".json, .csv, .obj, .usda or .hair output)");
}

} // namespace hair
