#include "hair/base/file_transaction.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>
#include <set>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hair/base/errors.h"

namespace fs = std::filesystem;

namespace hair {

namespace {

constexpr const char* staging_prefix = ".hair-staging-";

std::string reason(int error)
{
    return std::strerror(error);
}

// The file a path names, for telling two spellings of one target apart: symbolic links and
// `..` resolved as far as the path exists.
std::string resolved(const std::string& path)
{
    std::error_code ec;
    fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
    if (ec)
        p = fs::absolute(path, ec).lexically_normal();
    return p.string();
}

void replace_all(std::string& text, const std::string& from, const std::string& to)
{
    if (from.empty())
        return;
    for (std::size_t at = text.find(from); at != std::string::npos;
         at = text.find(from, at + to.size()))
        text.replace(at, from.size(), to);
}

// Runs `f`; a libhair error it throws is thrown again, its type kept, with `from` replaced by
// `to` in its message.
template <class F>
void rewriting_errors(const std::string& from, const std::string& to, F&& f)
{
    const auto edit = [&](const char* what) {
        std::string message = what;
        replace_all(message, from, to);
        return message;
    };
    try
    {
        f();
    }
    catch (const HeadNotFoundException& e)
    {
        throw HeadNotFoundException(edit(e.what()), e.head_path());
    }
    catch (const HeadChangedException& e)
    {
        throw HeadChangedException(edit(e.what()), e.head_path());
    }
    catch (const MeshException& e)
    {
        throw MeshException(edit(e.what()));
    }
    catch (const FormatException& e)
    {
        throw FormatException(edit(e.what()));
    }
    catch (const DocumentException& e)
    {
        throw DocumentException(edit(e.what()));
    }
    catch (const IOException& e)
    {
        throw IOException(edit(e.what()));
    }
    catch (const InvalidInputException& e)
    {
        throw InvalidInputException(edit(e.what()));
    }
}

void sync_directory(const std::string& dir)
{
    const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0)
    {
        // A filesystem that cannot sync directories has still renamed the files: not an error.
        ::fsync(fd);
        ::close(fd);
    }
}

} // namespace

FileTransaction::~FileTransaction()
{
    if (!done_)
        remove_folders();
}

void FileTransaction::remove_folders() noexcept
{
    for (const Folder& f : folders_)
    {
        std::error_code ec;
        fs::remove_all(f.staging, ec);
        if (!f.backup.empty())
            fs::remove_all(f.backup, ec);
    }
}

FileTransaction::Folder& FileTransaction::folder_for(const std::string& dir,
                                                     const std::string& target)
{
    std::error_code ec;
    const std::string key = fs::absolute(dir.empty() ? "." : dir, ec).lexically_normal().string();
    if (const auto it = folder_of_dir_.find(key); it != folder_of_dir_.end())
        return folders_[it->second];

    const std::string base = dir.empty() || dir.back() == '/' ? dir : dir + "/";
    std::random_device entropy;
    for (int attempt = 0; attempt < 16; ++attempt)
    {
        const std::string staging = base + staging_prefix + std::to_string(entropy());
        if (::mkdir(staging.c_str(), 0700) == 0)
        {
            folders_.push_back(Folder{dir, staging, {}});
            folder_of_dir_.emplace(key, folders_.size() - 1);
            return folders_.back();
        }
        if (errno != EEXIST)
            throw IOException(target + ": cannot write into " + (dir.empty() ? "." : dir) + ": " +
                              reason(errno));
    }
    throw IOException(target + ": cannot create a staging folder in " + (dir.empty() ? "." : dir));
}

std::string FileTransaction::stage(const std::string& path)
{
    if (done_)
        throw InvalidInputException(path + ": cannot stage into a finished file transaction");
    const fs::path target(path);
    const std::string name = target.filename().string();
    if (name.empty() || name == "." || name == "..")
        throw InvalidInputException(path + ": names a folder, not a file");
    std::error_code ec;
    if (fs::is_directory(target, ec))
        throw IOException(path + ": is a directory");
    for (const Staged& s : staged_)
        if (s.target == path)
            return folders_[s.folder].staging + "/" + name;
    const std::string key = resolved(path);
    for (const Staged& s : staged_)
        if (resolved(s.target) == key)
            throw InvalidInputException(path + ": is the same file as " + s.target +
                                        ", written by the same command");
    const std::string dir = target.parent_path().string();
    Folder& folder = folder_for(dir, path);
    staged_.push_back(Staged{path, static_cast<std::size_t>(&folder - folders_.data()), name});
    return folder.staging + "/" + name;
}

void FileTransaction::write(const std::string& path,
                            const std::function<void(const std::string&)>& write)
{
    const std::string staged = stage(path);
    const Staged& s = *std::find_if(staged_.begin(), staged_.end(),
                                    [&path](const Staged& e) { return e.target == path; });
    // "<dir>/.hair-staging-N/<name>" in messages reads "<dir>/<name>" again.
    const std::string from = folders_[s.folder].staging + "/";
    const std::string to = path.substr(0, path.size() - s.name.size());
    rewriting_errors(from, to, [&] { write(staged); });
}

void FileTransaction::commit()
{
    if (done_)
        throw InvalidInputException("file transaction: committed already");
    done_ = true;

    struct Move
    {
        std::string staged, target;
        std::size_t folder{0};
        std::string backup;
        bool previous{false};   // the target had a file, kept as `backup`
        bool moved_away{false}; // ... renamed there (no hard link), so the target is gone now
        bool placed{false};
    };
    std::vector<Move> moves;
    const auto restore = [&moves] {
        for (Move& m : moves)
        {
            if (m.placed && !m.previous)
                ::unlink(m.target.c_str());
            else if ((m.placed || m.moved_away) && m.previous)
                ::rename(m.backup.c_str(), m.target.c_str());
        }
    };

    try
    {
        // What each folder holds beside the staged outputs (their sidecars) goes first, by name;
        // then the outputs, in the order they were staged.
        std::vector<Move> beside;
        for (std::size_t i = 0; i < folders_.size(); ++i)
        {
            std::set<std::string> outputs;
            for (const Staged& s : staged_)
                if (s.folder == i)
                    outputs.insert(s.name);
            std::vector<std::string> names;
            std::error_code ec;
            for (fs::directory_iterator it(folders_[i].staging, ec), end; !ec && it != end;
                 it.increment(ec))
                if (it->is_regular_file(ec))
                    names.push_back(it->path().filename().string());
            if (ec)
                throw IOException(folders_[i].staging +
                                  ": cannot list the staged files: " + ec.message());
            std::sort(names.begin(), names.end());
            const Folder& f = folders_[i];
            const std::string base = f.target_dir.empty() || f.target_dir.back() == '/'
                                         ? f.target_dir
                                         : f.target_dir + "/";
            for (const std::string& name : names)
                if (!outputs.count(name))
                    beside.push_back(Move{f.staging + "/" + name, base + name, i, {}});
        }
        moves = std::move(beside);
        for (const Staged& s : staged_)
        {
            const std::string staged = folders_[s.folder].staging + "/" + s.name;
            std::error_code ec;
            if (fs::exists(staged, ec)) // a writer may legitimately have written nothing
                moves.push_back(Move{staged, s.target, s.folder, {}});
        }

        // 1. Back up what the targets hold, and give the new files their permission bits.
        for (Move& m : moves)
        {
            struct stat existing
            {};
            if (::lstat(m.target.c_str(), &existing) != 0)
                continue;
            // A folder is no file to keep: its rename below fails ("Is a directory"), and
            // whatever was put in place before it is put back.
            if (S_ISDIR(existing.st_mode))
                continue;
            struct stat followed
            {};
            if (::stat(m.target.c_str(), &followed) == 0 && S_ISREG(followed.st_mode) &&
                ::chmod(m.staged.c_str(), followed.st_mode & 07777) != 0)
                throw IOException(m.target +
                                  ": cannot set the file's permissions: " + reason(errno));
            Folder& f = folders_[m.folder];
            if (f.backup.empty())
            {
                const std::string backup = f.staging + ".previous";
                if (::mkdir(backup.c_str(), 0700) != 0)
                    throw IOException(m.target +
                                      ": cannot keep the previous file: " + reason(errno));
                f.backup = backup;
            }
            m.backup = f.backup + "/" + fs::path(m.target).filename().string();
            if (::link(m.target.c_str(), m.backup.c_str()) == 0)
                m.previous = true;
            else if (::rename(m.target.c_str(), m.backup.c_str()) == 0)
                m.previous = m.moved_away = true;
            else
                throw IOException(m.target + ": cannot keep the previous file: " + reason(errno));
        }

        // 2. Put the new files in place.
        for (Move& m : moves)
        {
            if (::rename(m.staged.c_str(), m.target.c_str()) != 0)
                throw IOException(m.target + ": cannot replace the file: " + reason(errno));
            m.placed = true;
        }
    }
    catch (const IOException& e)
    {
        // 3. Every target as it was.
        restore();
        remove_folders();
        throw IOException(std::string(e.what()) + " (none of the " +
                          std::to_string(staged_.size()) +
                          " outputs was written; the files that were there are kept)");
    }
    catch (...)
    {
        restore();
        remove_folders();
        throw;
    }

    // 4. Durable renames, and no staging left.
    std::set<std::string> dirs;
    for (const Folder& f : folders_)
        dirs.insert(f.target_dir);
    for (const std::string& dir : dirs)
        sync_directory(dir);
    remove_folders();
    for (const Move& m : moves)
        committed_.push_back(m.target);
}

} // namespace hair
