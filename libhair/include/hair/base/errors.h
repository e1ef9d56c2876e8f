#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace hair {

//! Base of every error libhair throws. The message names the file, field or index at fault.
class HairError : public std::runtime_error
{
public:
    using std::runtime_error::runtime_error;
};

//! A parameter or argument outside its documented range (absurd density, bad index, ...).
class InvalidInputException : public HairError
{
public:
    using HairError::HairError;
};

//! A file could not be read or written, or its bytes do not form a valid file of its format.
class IOException : public HairError
{
public:
    using HairError::HairError;
};

//! A file whose bytes do not form a valid file of its format (truncated, inconsistent counts,
//! bad indices, non-finite coordinates, ...). The message starts with the file's path and says
//! where (byte offset, line, strand or prim) and what is wrong.
class FormatException : public IOException
{
public:
    using IOException::IOException;
};

//! A mesh that cannot serve as a head (empty, non-finite coordinates, indices out of range, ...).
class MeshException : public IOException
{
public:
    using IOException::IOException;
};

//! A style document that fails validation. The message starts with the JSON path of the field
//! at fault, e.g. `wisps[3] (id 7 "fringe").params.density: must be a number in [0, 2000], got -5`.
class DocumentException : public IOException
{
public:
    using IOException::IOException;
};

//! The head file a style names is not there (moved, renamed or deleted). The message names the
//! style file and the path tried; head_path() is that path, for a front end that asks the user
//! where the head went.
class HeadNotFoundException : public IOException
{
public:
    HeadNotFoundException(const std::string& message, std::string head_path)
        : IOException(message), head_path_(std::move(head_path))
    {}
    const std::string& head_path() const { return head_path_; }

private:
    std::string head_path_;
};

//! The head file a style names is there, but its SHA-256 is not the one the style recorded: it
//! changed since the style was made. head_path() is the file.
class HeadChangedException : public DocumentException
{
public:
    HeadChangedException(const std::string& message, std::string head_path)
        : DocumentException(message), head_path_(std::move(head_path))
    {}
    const std::string& head_path() const { return head_path_; }

private:
    std::string head_path_;
};

//! Runs `f` and returns what it returns; a libhair error it throws is thrown again with `context`
//! put in front of its message (as given: end it with ": "), keeping the error's type (and the
//! head path of the head errors), so that a caller can still tell a missing head from a broken
//! one while every message names the files it is about.
template <class F>
auto with_error_context(const std::string& context, F&& f)
{
    try
    {
        return f();
    }
    catch (const HeadNotFoundException& e)
    {
        throw HeadNotFoundException(context + e.what(), e.head_path());
    }
    catch (const HeadChangedException& e)
    {
        throw HeadChangedException(context + e.what(), e.head_path());
    }
    catch (const MeshException& e)
    {
        throw MeshException(context + e.what());
    }
    catch (const FormatException& e)
    {
        throw FormatException(context + e.what());
    }
    catch (const DocumentException& e)
    {
        throw DocumentException(context + e.what());
    }
    catch (const IOException& e)
    {
        throw IOException(context + e.what());
    }
    catch (const InvalidInputException& e)
    {
        throw InvalidInputException(context + e.what());
    }
}

} // namespace hair
