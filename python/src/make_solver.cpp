// diskgrav.make_solver(kind, **options): any solver the library's factory builds (docs/design.md
// "The solver factory"), by the factory's kind name, with that kind's class's keyword options.
#include <string>

#include "bindings.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/solver_factory.hpp"

namespace diskgrav::python {

void bind_make_solver(py::module_& m) {
  py::module_ module = m;
  m.def(
      "make_solver",
      [module](const std::string& kind, const py::kwargs& options) -> py::object {
        switch (parse_solver_kind(kind)) {  // ValueError naming the known kinds
          case SolverKind::cartesian: return module.attr("CartesianSolver")(**options);
          case SolverKind::cylindrical: return module.attr("CylindricalSolver")(**options);
          case SolverKind::polar: return module.attr("PolarSolver")(**options);
        }
        throw InputError("solver '" + kind + "' is not in the Python module");  // a kind added to the library only
      },
      py::arg("kind"), R"doc(
A solver of the named kind, as the library's factory names it: "cartesian" (CartesianSolver),
"cylindrical" (CylindricalSolver) or "polar" (PolarSolver). The keyword options are that class's
constructor arguments, e.g. make_solver("cylindrical", nr=64, nphi=128, hr=1/32, method="sor") or
make_solver("polar", nr=64, nphi=128, spacing="log", r0=0.01, r1=1.0). ValueError for an
unknown kind (naming the known ones) or a bad option, with the program's message.)doc");
}

}  // namespace diskgrav::python
