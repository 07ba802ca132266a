// diskgrav.CylindricalSolver: angular FFT + per-harmonic (r, z) solves (docs/method.md §2.1) on NumPy
// arrays of shape [nphi][nr], with warm starts across calls and the last solve's iterations.
#include <optional>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "diskgrav/cylindrical_solver.hpp"
#include "solver.hpp"
#include "solver_options.hpp"

namespace diskgrav::python {

namespace {

class CylindricalPy : public Solver {
 public:
  explicit CylindricalPy(const CylindricalArgs& a)
      : Solver([a] { return build_cylindrical(a); },
               FieldShape{std::size_t(a.nphi), std::size_t(a.nr), "nphi", "nr"}),
        cyl_(dynamic_cast<CylindricalSolver&>(library_solver())) {}
  const CylindricalSolver& cyl() const { return cyl_; }
  void reset() { cyl_.reset_solution(); }
  // Iterations and residual share of each harmonic m = 0 .. nphi/2 in the last solve.
  py::tuple harmonics() const {
    const auto n = static_cast<py::ssize_t>(cyl_.harmonic_count());
    py::array_t<long long> iterations(n);
    py::array_t<double> residuals(n);
    for (py::ssize_t k = 0; k < n; ++k) {
      iterations.mutable_data()[k] = cyl_.harmonic_status(static_cast<int>(k)).iterations;
      residuals.mutable_data()[k] = cyl_.harmonic_status(static_cast<int>(k)).residual;
    }
    return py::make_tuple(iterations, residuals);
  }

 private:
  CylindricalSolver& cyl_;  // the concrete solver behind the interface: its harmonics and warm state
};

std::unique_ptr<CylindricalPy> make_cylindrical_py(int nr, int nphi, double hr, std::optional<int> nz,
                                                   std::optional<double> zmax, std::string method,
                                                   int multipole_order, double tol, std::optional<long> budget,
                                                   int threads, std::optional<double> softening,
                                                   std::optional<double> omega, long max_iter, std::string planner) {
  CylindricalArgs a;
  a.nr = nr;
  a.nphi = nphi;
  a.hr = hr;
  a.nz = nz;
  a.zmax = zmax;
  a.method = std::move(method);
  a.multipole_order = multipole_order;
  a.tol = tol;
  a.budget = budget;
  a.threads = threads;
  a.softening = softening;
  a.omega = omega;
  a.max_iter = max_iter;
  a.planner = std::move(planner);
  return std::make_unique<CylindricalPy>(a);
}

}  // namespace

void bind_cylindrical(py::module_& m) {
  py::class_<CylindricalPy, Solver>(m, "CylindricalSolver", R"doc(
The cylindrical solver: the 3D Laplace problem above the disk in a cylinder, split into angular
harmonics by a real FFT along phi, each an (r, z) problem solved directly or by block SOR
(docs/method.md §2.1).

CylindricalSolver(nr, nphi, hr, *, nz=None, zmax=None, method="direct", multipole_order=2, tol=1e-8,
                  budget=None, threads=1, softening=None, omega=None, max_iter=20000, planner="measure")

nr, nphi: cells (nphi even); hr: radial spacing, r_i = (i + 1/2) hr, phi_k = (k + 1/2) 2 pi / nphi.
  Arrays are [nphi][nr].
nz, zmax: the cylinder's height in cells and length (defaults: hz = hr, zmax = nr hr).
method: "direct" (exact per-harmonic solve) or "sor" (block SOR, warm-started from the last solve).
multipole_order: order of the boundary's multipole expansion (2: monopole + quadrupole).
tol, max_iter: SOR stops at relative residual tol; RuntimeError after max_iter sweeps.
budget: SOR fixed-budget mode, exactly this many sweeps per harmonic, never fails.
threads: the solver's own thread count (0: all cores). softening: Phi read at z = softening.
omega: SOR over-relaxation in (0, 2) (default: each harmonic's optimum).

Plans and line factorisations are made once here (with the GIL released). Option names and
defaults are the program's (``diskgrav potential --method ... --tol ...``) except method and threads,
whose defaults suit a library caller.)doc")
      .def(py::init(&make_cylindrical_py), py::arg("nr"), py::arg("nphi"), py::arg("hr"), py::kw_only(),
           py::arg("nz") = py::none(), py::arg("zmax") = py::none(), py::arg("method") = "direct",
           py::arg("multipole_order") = 2, py::arg("tol") = 1e-8, py::arg("budget") = py::none(),
           py::arg("threads") = 1, py::arg("softening") = py::none(), py::arg("omega") = py::none(),
           py::arg("max_iter") = 20000, py::arg("planner") = "measure")
      .def_property_readonly("nr", [](const CylindricalPy& s) { return s.cyl().grid().nr; }, "Rings.")
      .def_property_readonly("nphi", [](const CylindricalPy& s) { return s.cyl().grid().nphi; }, "Sectors.")
      .def_property_readonly("hr", [](const CylindricalPy& s) { return s.cyl().grid().hr; }, "Radial spacing.")
      .def_property_readonly("nz", [](const CylindricalPy& s) { return s.cyl().domain().nz; },
                             "Cells above the plane, as resolved from nz / zmax.")
      .def_property_readonly("zmax", [](const CylindricalPy& s) { return s.cyl().domain().zmax(); },
                             "Height of the cylinder.")
      .def_property_readonly("last_iterations", [](const CylindricalPy& s) { return s.cyl().report().iterations; },
                             "SOR sweeps of the last solve, summed over the harmonics (0 for the direct method).")
      .def_property_readonly("last_residual", [](const CylindricalPy& s) { return s.cyl().report().residual; },
                             "Relative residual ||b - A x|| / ||b|| of the last solve (also after it raised).")
      .def_property_readonly("last_converged", [](const CylindricalPy& s) { return s.cyl().report().converged; },
                             "Whether the last solve met tol (always True in budget mode or for direct).")
      .def("harmonics", &CylindricalPy::harmonics,
           "(iterations, residuals): per harmonic m = 0 .. nphi/2, the sweeps and residual share of the last solve.")
      .def("reset", &CylindricalPy::reset, "Forget the warm state: the next solve starts from zero.");
}

}  // namespace diskgrav::python
