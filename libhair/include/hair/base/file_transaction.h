#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace hair {

//! Several output files written as one: commit() puts all of them in place, or none of them,
//! and a target that had a file keeps it until then (and after a failed commit). Each output is
//! written under its own file name into a staging folder beside its target (a new, hidden
//! `.hair-staging-<random>` folder in the target's folder, so that the final renames stay on one
//! filesystem), with whatever its writer puts beside it there (a provenance sidecar
//! `<name>.provenance.json`). commit() then renames every staged file over its target:
//!  1. a target that exists is first hard-linked into a backup folder beside the staging folder
//!     (renamed there where the filesystem has no hard links), and the staged file gets its
//!     permission bits, as write_file_atomically keeps them;
//!  2. the staged files are renamed over their targets, the files written beside an output
//!     before the outputs themselves, the outputs in the order they were staged (so a file whose
//!     presence marks a finished job, staged last, appears last);
//!  3. should a rename fail, the targets already replaced get their backups back (or are removed
//!     where there was none) before the error is thrown;
//!  4. the folders are flushed to the disk and the staging and backup folders removed.
//! A transaction destroyed without a successful commit (an exception on the way) removes its
//! staging folders and everything written into them. A process killed mid-way can leave a
//! `.hair-staging-*` folder behind, never a torn or half-replaced target.
class FileTransaction
{
public:
    FileTransaction() = default;
    FileTransaction(const FileTransaction&) = delete;
    FileTransaction& operator=(const FileTransaction&) = delete;
    ~FileTransaction();

    //! Where to write the file that commit() makes `path`: `<folder of path>/.hair-staging-<n>/
    //! <file name of path>`. Creating the staging folder checks early that the output's folder
    //! exists and takes files.
    //! Staging the same `path` again returns the same place.
    //! \throw IOException naming `path` when the folder is missing or refuses a new folder, or
    //! `path` is a directory; InvalidInputException when another spelling of the same file was
    //! staged already (two outputs of one transaction must be different files) or `path` has no
    //! file name.
    std::string stage(const std::string& path);

    //! stage(path), then `write(staged path)`; an error it throws keeps its type, with the staged
    //! path in its message replaced by `path`, so that messages name the file the user asked for.
    void write(const std::string& path, const std::function<void(const std::string&)>& write);

    //! Puts every staged file in place (steps 1-4 above). Commits once; staging after it is an
    //! error. \throw IOException naming the target that could not be replaced and the system's
    //! reason, after every target has been put back as it was.
    void commit();

    //! The files commit() put in place (outputs and the files written beside them), in order.
    const std::vector<std::string>& committed() const { return committed_; }

private:
    struct Folder
    {
        std::string target_dir; // the outputs' folder, as given ("" for the working directory)
        std::string staging;    // the staging folder
        std::string backup;     // created by commit() when a target has a previous file
    };
    struct Staged
    {
        std::string target;
        std::size_t folder;
        std::string name;
    };

    Folder& folder_for(const std::string& dir, const std::string& target);
    void remove_folders() noexcept;

    std::vector<Folder> folders_;
    std::map<std::string, std::size_t> folder_of_dir_;
    std::vector<Staged> staged_;
    std::vector<std::string> committed_;
    bool done_{false};
};

} // namespace hair
