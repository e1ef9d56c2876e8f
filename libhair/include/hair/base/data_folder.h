#pragma once

#include <filesystem>

namespace hair {

//! The data folder's path below a prefix: `<prefix>/share/hairstudio/data`, the layout of an
//! installation (`cmake --install`) and of the build tree alike (the build links
//! `build/<preset>/share/hairstudio/data` to the sources' data/).
inline constexpr const char* data_folder_below_prefix = "share/hairstudio/data";

//! The data folder (the default head mannequin_head.obj, the demo styles in styles/) for code in
//! the binary at `binary` (an executable or a shared object): `$HAIR_STUDIO_DATA` when that is
//! set and not empty, else the first `<ancestor>/share/hairstudio/data` that is a folder, for the
//! ancestors of the binary's folder from the nearest up (`<prefix>/bin/hairgen` finds
//! `<prefix>/share/hairstudio/data`; `build/dev/tests/app/test_x` finds the build tree's). No
//! path of the sources is compiled in: an installed program finds its installed data.
//! \throw IOException naming HAIR_STUDIO_DATA and its value when it is set but not a folder.
//! \throw IOException naming the binary and the folders looked for when none is found.
std::filesystem::path data_folder_for(const std::filesystem::path& binary);

//! data_folder_for() of the running executable (/proc/self/exe).
//! \throw IOException as data_folder_for(), or when the executable's path cannot be read.
std::filesystem::path data_folder();

} // namespace hair
