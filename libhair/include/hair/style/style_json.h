#pragma once
// A style document as JSON (docs/style-format.md): reading with messages that name the JSON path
// at fault, migration of older format versions, writing that round-trips every double exactly.

#include <string>

#include "hair/style/style_document.h"

namespace hair {

//! Brings the JSON of a style document of format version `from_version` (>= oldest) up to the
//! current version, one documented step at a time (docs/style-format.md, "Versions"):
//!  - 1 -> 2: the top-level `units` object moves into `head` as `head.units`;
//!  - 2 -> 3: `max_offset`, `offset_growth`, `shape_variation` (defaults and wisps) and
//!    `defaults.new_wisp_length` go from head units to centimetres (times `head.units`'
//!    `cm_per_unit`; unchanged on a "cm" head).
//! Returns the migrated JSON text; `version` in it is the current one. Each step checks only
//! what it moves and names it by its path in the old file.
//! \throw DocumentException for a version outside [oldest, current] or a field a step cannot move.
std::string migrate_style_json(const std::string& json_text, int from_version,
                               const std::string& source = "<memory>");

//! Parses and validates a style document from JSON text (UTF-8, nesting at most 100 levels
//! deep). `source` names it in messages. Files
//! of older format versions are migrated first (a problem found after the migration says that
//! the file was migrated); newer ones are refused with the version they need.
//! \throw DocumentException naming the JSON path (and the wisp id/name) of the first problem.
StyleDocument parse_style(const std::string& json_text, const std::string& source = "<memory>");
//! Reads and parses a style file. \throw IOException, DocumentException.
StyleDocument load_style(const std::string& path);
//! Serialises to JSON text (2-space indent; doubles round-trip exactly).
std::string serialize_style(const StyleDocument& doc);
//! Writes a style file atomically (write_file_atomically: the old file or the new one, never a
//! torn one). \throw IOException naming the file and the reason (no space, no permission...).
void save_style(const StyleDocument& doc, const std::string& path);

} // namespace hair
