#pragma once

#include <stdexcept>
#include <string>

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

} // namespace hair
