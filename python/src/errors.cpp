// mcswarm::Error as Python exceptions: mcswarm.Error for every error of the library, and its
// subclass mcswarm.ConfigError (also a ValueError) for usage errors: a bad config key or value, a
// bad input file, an output of a Python controller or policy that the simulation cannot carry out.
// Runtime errors (I/O, a locked store) are mcswarm.Error itself. The message is the Error's, which
// names the key, the file or the robot and tick.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "mcswarm/core/error.hpp"

namespace mcswarm::python {

namespace {
// Created once by bind_errors and never freed: the module, and so the classes, live as long as
// the interpreter (the same as pybind11's own py::exception).
PyObject* error_class = nullptr;
PyObject* config_error_class = nullptr;
}  // namespace

void add_note(py::error_already_set& error, const std::string& note) {
  if (!error.matches(PyExc_Exception)) return;
  const py::object& value = error.value();
  if (py::hasattr(value, "add_note")) value.attr("add_note")(note);  // Python 3.11 and later
}

void make_read_only(py::array& array) {
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
}

void bind_errors(py::module_& module) {
  error_class = PyErr_NewExceptionWithDoc("mcswarm.Error", "An error reported by mcswarm (the base of its exceptions).",
                                          PyExc_Exception, nullptr);
  if (error_class == nullptr) throw py::error_already_set();
  const py::tuple bases = py::make_tuple(py::handle(error_class), py::handle(PyExc_ValueError));
  config_error_class = PyErr_NewExceptionWithDoc(
      "mcswarm.ConfigError",
      "Bad input: a config key or value, an input file, or an output of Python code that a run cannot carry out.",
      bases.ptr(), nullptr);
  if (config_error_class == nullptr) throw py::error_already_set();
  module.attr("Error") = py::handle(error_class);
  module.attr("ConfigError") = py::handle(config_error_class);

  py::register_exception_translator([](std::exception_ptr exception) {
    try {
      if (exception) std::rethrow_exception(exception);
    } catch (const Error& error) {
      PyErr_SetString(error.kind() == ErrorKind::kUsage ? config_error_class : error_class, error.what());
    }
  });
}

}  // namespace mcswarm::python
