// libhair's typed exceptions as Python exception classes. The hierarchy follows libhair's
// (errors.h), and each class also derives from the built-in exception a Python caller expects:
//
//   HairError(Exception)                      hair::HairError
//     InvalidInputError(HairError, ValueError)  hair::InvalidInputException
//     IOError(HairError, OSError)               hair::IOException
//       FormatError(IOError)                    hair::FormatException
//       MeshError(IOError)                      hair::MeshException
//       DocumentError(IOError, ValueError)      hair::DocumentException
//     GenerationCancelled(HairError)            hair::GenerationCancelled
//
// The message is libhair's, unchanged (it names the file, field, wisp or index at fault).

#include "bindings.h"

#include "hair/base/errors.h"
#include "hair/generation/wisp_generator.h"

namespace hairpy {

namespace {

// Created once at import and kept for the life of the interpreter (a module is never unloaded).
PyObject* hair_error = nullptr;
PyObject* invalid_input_error = nullptr;
PyObject* io_error = nullptr;
PyObject* format_error = nullptr;
PyObject* mesh_error = nullptr;
PyObject* document_error = nullptr;
PyObject* generation_cancelled = nullptr;

PyObject* new_exception(py::module_& m, const char* name, const char* doc, py::tuple bases)
{
    const std::string qualified = std::string("hairstudio.") + name;
    PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr);
    if (!type)
        throw py::error_already_set();
    m.add_object(name, py::handle(type)); // add_object takes its own reference
    return type;
}

} // namespace

void bind_errors(py::module_& m)
{
    const py::handle value_error(PyExc_ValueError);
    const py::handle os_error(PyExc_OSError);
    hair_error = new_exception(m, "HairError",
                               "Base of every error libhair raises; the message names the file, "
                               "field or index at fault.",
                               py::make_tuple(py::handle(PyExc_Exception)));
    invalid_input_error = new_exception(
        m, "InvalidInputError",
        "A parameter or argument outside its documented range (absurd density, bad index, ...).",
        py::make_tuple(py::handle(hair_error), value_error));
    io_error = new_exception(m, "IOError",
                             "A file could not be read or written, or its bytes do not form a "
                             "valid file of its format.",
                             py::make_tuple(py::handle(hair_error), os_error));
    format_error = new_exception(m, "FormatError",
                                 "A file whose bytes do not form a valid file of its format "
                                 "(truncated, inconsistent counts, bad indices, ...); the message "
                                 "names the file and where (byte, line, strand or prim).",
                                 py::make_tuple(py::handle(io_error)));
    mesh_error = new_exception(m, "MeshError",
                               "A mesh that cannot serve as a head (empty, non-finite "
                               "coordinates, indices out of range, ...).",
                               py::make_tuple(py::handle(io_error)));
    document_error = new_exception(
        m, "DocumentError",
        "A style document that fails validation; the message starts with the JSON path of the "
        "field at fault.",
        py::make_tuple(py::handle(io_error), value_error));
    generation_cancelled = new_exception(m, "GenerationCancelled", "A generation was cancelled.",
                                         py::make_tuple(py::handle(hair_error)));

    // Most derived first.
    py::register_exception_translator([](std::exception_ptr p) {
        try
        {
            if (p)
                std::rethrow_exception(p);
        }
        catch (const hair::DocumentException& e)
        {
            PyErr_SetString(document_error, e.what());
        }
        catch (const hair::MeshException& e)
        {
            PyErr_SetString(mesh_error, e.what());
        }
        catch (const hair::FormatException& e)
        {
            PyErr_SetString(format_error, e.what());
        }
        catch (const hair::IOException& e)
        {
            PyErr_SetString(io_error, e.what());
        }
        catch (const hair::InvalidInputException& e)
        {
            PyErr_SetString(invalid_input_error, e.what());
        }
        catch (const hair::GenerationCancelled& e)
        {
            PyErr_SetString(generation_cancelled, e.what());
        }
        catch (const hair::HairError& e)
        {
            PyErr_SetString(hair_error, e.what());
        }
    });
}

} // namespace hairpy
