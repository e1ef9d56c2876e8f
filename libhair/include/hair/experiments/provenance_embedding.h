#pragma once
// Where a provenance record lives next to the output it describes: inside the output (an OBJ
// comment, USDA layer metadata, a "provenance" object of a JSON output), or in a sidecar file
// for the formats that cannot hold it (HAIR, whose info field then holds a reference to the
// sidecar, and CSV). Writers embed records as they write (hair_export.h, statistics_export.h,
// comparison_export.h); read_provenance finds a record wherever it was put.

#include <string>

#include "hair/experiments/provenance.h"

namespace hair {

//! `<output>.provenance.json`: where a record goes when its output cannot hold it (HAIR, CSV).
std::string provenance_sidecar_path(const std::string& output_path);

//! Whether the writers keep the record of an output at `output_path` in its sidecar (HAIR and
//! CSV, by the extension, case-insensitive) rather than inside it.
bool provenance_in_sidecar(const std::string& output_path);

//! Writes serialize_provenance(record) to provenance_sidecar_path(output_path), atomically.
//! \throw IOException naming the file.
void write_provenance_sidecar(const std::string& output_path, const Provenance& record);

//! The short reference a HAIR file's 88-byte info field holds (84 characters):
//! "Hair Studio; provenance in sidecar .provenance.json, sha256:" and the first 24 hex digits of
//! the SHA-256 of the sidecar's bytes (serialize_provenance), so a sidecar can be matched to its
//! file even after both were renamed.
std::string hair_info_provenance_reference(const Provenance& record);

//! The record of an output file, wherever it is kept: a record file itself (JSON with the
//! provenance format), a JSON output with a "provenance" object (hairgen stats, the summary), an
//! OBJ file's `# hair-studio-provenance` comment, a USDA file's customLayerData, and for HAIR and
//! CSV files their sidecar (for HAIR, checked against the reference in the info field).
//! \throw IOException when the file cannot be read or holds no record, DocumentException for a
//! malformed record, naming the file.
Provenance read_provenance(const std::string& path);

} // namespace hair
