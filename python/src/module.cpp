// The _diskgrav extension of the diskgrav package (python/diskgrav/__init__.py re-exports it): the
// library's errors as Python exceptions, then each part's bindings.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "diskgrav/error.hpp"

PYBIND11_MODULE(_diskgrav, m) {
  namespace py = pybind11;
  m.doc() = "The compiled part of diskgrav; use the diskgrav package.";
  // The program's exit code 2 (bad input) is ValueError, exit code 3 (untrusted solve) RuntimeError.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const diskgrav::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const diskgrav::SolveError& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  diskgrav::python::bind_solver(m);
  diskgrav::python::bind_cartesian(m);
  diskgrav::python::bind_cylindrical(m);
  diskgrav::python::bind_polar(m);
  diskgrav::python::bind_disks(m);
  diskgrav::python::bind_make_solver(m);
}
