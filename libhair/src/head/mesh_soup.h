#pragma once
// Internal to libhair's mesh readers (src/head/): the polygon soup a mesh file is read into, the
// tokens of the text formats, one reader per format of our own (read_ply.cpp, read_off.cpp;
// read_stl.cpp and read_obj.cpp check and diagnose what CGAL's readers are given), and the repair
// that turns a soup into a TriangleMesh (mesh_repair.cpp). Free of CGAL: only mesh_io.cpp and
// mesh_repair.cpp, which call it, are compiled with it (libhair_cgal).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hair/base/text.h"
#include "hair/geometry/mesh.h"
#include "hair/head/mesh_io.h"

namespace hair::detail {

//! A vertex position as the file gives it.
struct SoupPoint
{
    double x, y, z;
};

// CGAL's readers size each polygon from the vertex count the file states before they read the
// indices, so a made-up count would allocate before anything fails. Every polygon of a soup
// being read is this type, which refuses a size the file's bytes cannot hold: each index takes at
// least one byte in every format.
class SoupPolygon : public std::vector<std::size_t>
{
public:
    struct TooLarge
    {
        std::size_t size;
    };
    static thread_local std::size_t limit;

    void resize(std::size_t n)
    {
        if (n > limit)
            throw TooLarge{n};
        std::vector<std::size_t>::resize(n);
    }
};

inline bool is_space(char c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

// Text of a file for a message: at most `max` characters, anything unprintable as \xNN.
std::string printable(std::string_view token, std::size_t max = 24);

// The whitespace-separated tokens of a file from a byte offset, one at a time, without copying;
// with `comments`, `#` starts a comment that runs to the end of its line; `to` ends the bytes read
// (a line of the file, say).
class Tokens
{
public:
    Tokens(const std::vector<char>& bytes, std::size_t from, bool comments,
           std::size_t to = std::string_view::npos)
        : bytes_(bytes.data()), end_(std::min(to, bytes.size())), pos_(std::min(from, end_)),
          comments_(comments)
    {}

    //! The next token; empty at the end of the file.
    std::string_view next()
    {
        for (;;)
        {
            while (pos_ < end_ && is_space(bytes_[pos_]))
                ++pos_;
            if (!comments_ || pos_ == end_ || bytes_[pos_] != '#')
                break;
            while (pos_ < end_ && bytes_[pos_] != '\n')
                ++pos_;
        }
        const std::size_t start = pos_;
        while (pos_ < end_ && !is_space(bytes_[pos_]) && !(comments_ && bytes_[pos_] == '#'))
            ++pos_;
        return {bytes_ + start, pos_ - start};
    }
    //! Bytes after the last token read.
    std::size_t remaining() const { return end_ - pos_; }
    std::size_t position() const { return pos_; }

private:
    const char* bytes_;
    std::size_t end_;
    std::size_t pos_;
    bool comments_;
};

// A number token as iostreams read one (a leading '+' allowed); nullopt when it is not a number.
// A value beyond double range comes back infinite, one below it as 0.
std::optional<double> number_token(std::string_view token);

// PLY, read here rather than with CGAL: fuzzing found CGAL 5.5's PLY reader dereferencing null
// pointers for property types it does not expect (integer coordinates, a property before any
// element), sizing lists from unchecked counts (16 GB for one ASCII list count), pushing a point
// per declared vertex whatever the bytes, and reading headers differently from any check made
// before it. The subset read: `format ascii|binary_little_endian|binary_big_endian 1.0`; every
// element's items walked (each property's value, a list's count then its items); the positions
// of `vertex` (or `vertices`) elements from their x, y, z properties (any numeric type); the
// index lists of `face` (or `faces`) elements from their `vertex_indices` (or `vertex_index`)
// list of integers; everything else skipped. ASCII values are whitespace-separated and must read
// whole as their type. The file must end with its last element (padding with NULs or
// whitespace aside).
void read_ply(const std::string& path, const std::vector<char>& bytes,
              std::vector<SoupPoint>& points, std::vector<SoupPolygon>& polygons);

// Binary or ASCII: an ASCII STL starts with "solid" and is all text; a binary one may start with
// "solid" too (its 80-byte header is free text), so bytes that are not text make it binary.
// A binary STL has an exact size (NUL or whitespace padding after it aside); an ASCII one must
// end with "endsolid". CGAL would otherwise
// retry a broken file in the other encoding and fail without saying why.
void check_stl(const std::string& path, const std::vector<char>& bytes);

// OFF, read here rather than with CGAL: CGAL 5.5's OFF scanner converts the file's numbers to
// unsigned sizes and colour bytes without checking them (undefined behaviour for a negative vertex
// count or index, found by fuzzing; reads past a short colour), and sizes its arrays from the
// header before reading anything. The same subset CGAL reads, the same way (ASCII records are
// lines, as CGAL's scanner reads them): `[ST][C][N][4]OFF`, ASCII or BINARY; the vertex positions
// (divided by w for 4OFF) and the faces' index lists; normals, colours and texture coordinates are
// skipped. nOFF (other dimensions) and binary files with normals, colours or texture coordinates
// are refused.
void read_off(const std::string& path, const std::vector<char>& bytes,
              std::vector<SoupPoint>& points, std::vector<SoupPolygon>& polygons);

// CGAL's OBJ reader stops at the first line it cannot read and says neither where nor why, and
// reports indices 0-based: re-scan the file so the message names the line and the index as
// written. Positive indices may name any vertex of the file, negative ones count back from the
// last vertex before the face (as CGAL reads them). Throws on the first problem it finds;
// returns quietly when it finds none.
void diagnose_obj(const std::string& path, const std::vector<char>& bytes);

//! Merges duplicate vertices, triangulates (fan from the first vertex), drops degenerate
//! triangles and orients the soup consistently, then outward; fills `report`'s counts but
//! file_vertices and file_polygons. \throw MeshException when no triangle is left.
TriangleMesh repair_soup(const std::string& path, const std::vector<SoupPoint>& points,
                         const std::vector<SoupPolygon>& polygons, MeshLoadReport& report);

} // namespace hair::detail
