#pragma once
// What build a program is: the project version and the git commit of its sources, for provenance
// records (provenance.h). Defined in a source file generated at build time into its own small
// library, libhair_build_info (cmake/write_build_info.cmake), which libhair itself does not link:
// a new commit recompiles that one file and relinks the programs that use it (hairgen), nothing
// else.

namespace hair {

//! The project version, CMake's PROJECT_VERSION, e.g. "0.1.0".
const char* build_version();

//! `git describe --always --dirty --abbrev=12` of the source tree at build time (a commit hash,
//! with "-dirty" when tracked files had uncommitted changes), or "unknown" when the sources were
//! not a git checkout or git was not found.
const char* build_git_commit();

} // namespace hair
