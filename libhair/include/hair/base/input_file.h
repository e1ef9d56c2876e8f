#pragma once
// How every libhair reader (meshes, styles, hair files, provenance records, sweep definitions)
// and hairgen open an input file: one check of what the path names before anything is opened,
// one bound on the memory a reader that holds the whole file may take, decided from the file's
// size before it reads, and one refusal of a NUL byte in a text file, made chunk by chunk as the
// file is read. A FIFO would block the open forever, a character device (/dev/zero) never ends,
// and a 2 GiB sparse file of NULs would otherwise be read whole before its first line is refused.

#include <cstdint>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "hair/generation/memory_budget.h"

namespace hair {

//! The size in bytes of the regular file `path` (symlinks followed), checked before it is opened.
//! \throw IOException naming the path and what it is instead: "file not found", "a symlink loop
//! (too many levels of symbolic links)", "a dangling symlink to ...", "not a regular file (a
//! directory)" (or a FIFO, a character device, a block device, a socket), or the system's message
//! when its status cannot be read (a permission, say).
std::uint64_t regular_file_size(const std::string& path);

//! The regular file `path` opened for reading in binary, after regular_file_size's check (so that
//! a FIFO never blocks the open); its size in `*size` when given. What every reader that streams a
//! file (rather than reading it whole) opens it with.
//! \throw IOException as regular_file_size, or "<path>: cannot open for reading".
std::ifstream open_regular_file(const std::string& path, std::uint64_t* size = nullptr);

//! What reading a whole file into memory may take.
struct FileReadLimits
{
    //! The kind of file for messages: "OBJ mesh", "style", "USDA hair file".
    std::string what;
    //! An upper bound of the memory the reader takes per byte of the file while it reads, the
    //! file's bytes included (its densest files: e.g. the parsed points and faces of an OBJ of
    //! "f 1 2 3" lines); the estimate a refusal gives is the file's size times this.
    std::uint64_t memory_per_byte{1};
    //! The budget the estimate must fit in.
    std::uint64_t budget_bytes{default_memory_budget_bytes};
    //! Text: a NUL byte anywhere is refused, naming its line and byte offset.
    bool text{true};
};

//! What a JSON file (a style, a provenance record, a sweep definition) is taken to need per byte
//! of its text before it is read: the text and a tree twice as large. A style's tree takes 2.5
//! bytes per byte of its pretty-printed text, the densest JSON's ("[{},{},...]") 16; the parse
//! counts the tree as it builds it and stops at the budget whatever the shape, so this refuses
//! from the size alone only what could not fit as a style.
constexpr std::uint64_t json_memory_per_byte = 3;

//! Refuses a file of `size` bytes whose estimated reading memory (size x memory_per_byte) is
//! over the budget. \throw IOException giving the size, the estimate and the budget.
void check_read_budget(const std::string& path, std::uint64_t size, const FileReadLimits& limits);

//! Refuses a NUL byte in `bytes`, the text of `path` from byte `offset` on, `line` being the line
//! `bytes` starts on (1-based). \throw FormatException "<path>: NUL byte at line N (byte M): not a
//! text file".
void check_no_nul(const std::string& path, std::string_view bytes, std::uint64_t offset = 0,
                  std::uint64_t line = 1);

//! At most the first `max_bytes` bytes of the regular file `path` (fewer when it is shorter):
//! what a reader decides from before it reads the rest. \throw IOException as
//! regular_file_size, or when the file cannot be read.
std::string read_file_prefix(const std::string& path, std::size_t max_bytes);

//! The whole regular file `path`: its size checked by regular_file_size and check_read_budget
//! before anything is read, then read in chunks, each checked for a NUL byte (when
//! limits.text) as soon as it is read. \throw IOException as those, or when a read fails.
std::string read_file_bounded(const std::string& path, const FileReadLimits& limits);

//! read_file_bounded into a byte vector (the binary mesh readers' input).
std::vector<char> read_file_bytes_bounded(const std::string& path, const FileReadLimits& limits);

} // namespace hair
