#include "hair/base/data_folder.h"

#include <cstdlib>
#include <optional>
#include <system_error>

#include "hair/base/errors.h"

namespace fs = std::filesystem;

namespace hair {

namespace {

//! $HAIR_STUDIO_DATA when set and not empty.
std::optional<fs::path> data_folder_from_environment()
{
    const char* env = std::getenv("HAIR_STUDIO_DATA");
    if (!env || !*env)
        return std::nullopt;
    std::error_code ec;
    if (!fs::is_directory(env, ec))
        throw IOException(std::string("HAIR_STUDIO_DATA=") + env +
                          " is not a folder (it should name the data folder, with "
                          "mannequin_head.obj and styles/; unset it to use the installed one)");
    return fs::path(env);
}

} // namespace

fs::path data_folder_for(const fs::path& binary)
{
    if (auto env = data_folder_from_environment())
        return *env;
    std::error_code ec;
    const fs::path start = fs::absolute(binary, ec).lexically_normal().parent_path();
    for (fs::path dir = start; !dir.empty(); dir = dir.parent_path())
    {
        const fs::path candidate = dir / data_folder_below_prefix;
        if (fs::is_directory(candidate, ec))
            return candidate;
        if (dir == dir.root_path())
            break;
    }
    throw IOException("no data folder for " + binary.string() + ": no " + data_folder_below_prefix +
                      " in " + start.string() +
                      " or any folder above it (set HAIR_STUDIO_DATA to the data folder)");
}

fs::path data_folder()
{
    if (auto env = data_folder_from_environment())
        return *env;
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec)
        throw IOException("no data folder: the running program's path (/proc/self/exe) cannot be "
                          "read: " +
                          ec.message() + " (set HAIR_STUDIO_DATA to the data folder)");
    return data_folder_for(exe);
}

} // namespace hair
