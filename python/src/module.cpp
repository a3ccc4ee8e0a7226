// PYBIND11_MODULE for mcswarm._mcswarm: the four parts of bindings.hpp, errors first (the others'
// docstrings and translations refer to them).
#include "bindings.hpp"

PYBIND11_MODULE(_mcswarm, module) {
  module.doc() = "mcswarm's simulation library, bound for Python (use the package mcswarm, not this module)";
  mcswarm::python::bind_errors(module);
  mcswarm::python::bind_config(module);
  mcswarm::python::bind_seams(module);
  mcswarm::python::bind_simulation(module);
}
