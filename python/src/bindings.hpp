// The parts of the _diskgrav extension, each bound by its own file (module.cpp calls them in order).
#pragma once
#include <pybind11/pybind11.h>

namespace diskgrav::python {

namespace py = pybind11;

void bind_solver(py::module_& m);       // solver.cpp: the shared base _Solver
void bind_cartesian(py::module_& m);    // cartesian.cpp: CartesianSolver, potential()
void bind_cylindrical(py::module_& m);  // cylindrical.cpp: CylindricalSolver
void bind_polar(py::module_& m);        // polar.cpp: PolarSolver
void bind_disks(py::module_& m);        // disks.cpp: the submodule disks
void bind_make_solver(py::module_& m);  // make_solver.cpp: make_solver(kind, **options)

}  // namespace diskgrav::python
