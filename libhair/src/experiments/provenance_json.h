#pragma once
// Internal to libhair's .cpp files: the JSON of the parts that provenance records and sweep
// definitions share (input files, head units, statistics settings), written and read with errors
// naming the JSON path; and the record reader that provenance_embedding.cpp uses for records
// found inside output files.

#include <optional>
#include <string>

#include "base/json_reader.h"
#include "hair/experiments/provenance.h"

namespace hair::detail {

Json input_file_json(const InputFile& f);
//! {"style": FILE, "head": FILE + "units", "scalp": FILE or null}
Json inputs_json(const InputFile& style, const InputFile& head, const LengthUnit& units,
                 const std::optional<InputFile>& scalp);
Json statistics_settings_json(const StatisticsSettings& s);
//! A compare record's set (inputs.a, inputs.b): every field, null where it does not apply.
Json compared_source_json(const ComparedSource& s);

InputFile read_input_file(const JsonReader& reader, const Json& j, const std::string& path,
                          bool with_units);
LengthUnit read_units(const JsonReader& reader, const Json& j, const std::string& path);
StatisticsSettings read_statistics_settings(const JsonReader& reader, const Json& j,
                                            const std::string& path);

//! A record from parsed JSON, checked as parse_provenance checks it.
Provenance read_record(const Json& root, const std::string& source);

} // namespace hair::detail
