// phong::Error → phong.Error / phong.FileError (bindings.h).
#include <Python.h>

#include "bindings.h"
#include "phong/error.h"

namespace phong::python {

namespace {

PyObject* errorType = nullptr;      // phong.Error(ValueError)
PyObject* fileErrorType = nullptr;  // phong.FileError(phong.Error, OSError)

// Files that are missing, unreadable or unwritable are what Python calls OSError; everything else about
// the input is a bad value.
bool isFileProblem(ErrorCode code) {
  return code == ErrorCode::FileNotFound || code == ErrorCode::FileUnreadable || code == ErrorCode::Output;
}

void raise(const Error& e) {
  PyObject* type = isFileProblem(e.code()) ? fileErrorType : errorType;
  py::object instance = py::reinterpret_steal<py::object>(PyObject_CallFunction(type, "s", e.what()));
  if (!instance) return;  // the call set its own exception
  instance.attr("code") = errorCodeName(e.code());
  instance.attr("file") = e.file();
  instance.attr("where") = e.where();
  instance.attr("message") = e.message();
  PyErr_SetObject(type, instance.ptr());
}

}  // namespace

void bindErrors(py::module_& m) {
  errorType = PyErr_NewExceptionWithDoc(
      "phong.Error",
      "Bad input: a scene, mesh, value or AOV name phong refuses. str(e) is the command line's message;\n"
      "e.code, e.file, e.where (line:column or a JSON path) and e.message are its parts.",
      PyExc_ValueError, nullptr);
  py::object bases = py::make_tuple(py::handle(errorType), py::handle(PyExc_OSError));
  fileErrorType = PyErr_NewExceptionWithDoc("phong.FileError",
                                            "A file that is missing, unreadable or cannot be written.",
                                            bases.ptr(), nullptr);
  m.attr("Error") = py::handle(errorType);
  m.attr("FileError") = py::handle(fileErrorType);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      raise(e);
    }
  });
}

}  // namespace phong::python
