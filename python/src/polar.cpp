// diskgrav.PolarSolver: the polar convolution solver (docs/polar-solver.md) on NumPy arrays of shape
// [nphi][nr], on the cylindrical solver's uniform in-plane cells or on a log-polar grid.
#include <optional>
#include <string>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "diskgrav/polar_solver.hpp"
#include "solver.hpp"
#include "solver_options.hpp"

namespace diskgrav::python {

namespace {

class PolarPy : public Solver {
 public:
  explicit PolarPy(const PolarArgs& a)
      : Solver([a] { return build_polar(a); }, FieldShape{std::size_t(a.nphi), std::size_t(a.nr), "nphi", "nr"}),
        polar_(dynamic_cast<PolarSolver&>(library_solver())) {}
  const PolarGrid& grid() const { return polar_.grid(); }
  double central_mass() const { return polar_.central_mass(); }
  // The target points' radii rc(i) (uniform: the ring centres; log: the geometric centres).
  py::array_t<double> radii() const {
    py::array_t<double> r(grid().nr);
    for (int i = 0; i < grid().nr; ++i) r.mutable_data()[i] = grid().rc(i);
    return r;
  }
  // The cells' angles phi_k = (k + 1/2) 2 pi / nphi.
  py::array_t<double> angles() const {
    py::array_t<double> a(grid().nphi);
    for (int k = 0; k < grid().nphi; ++k) a.mutable_data()[k] = grid().phic(k);
    return a;
  }

 private:
  const PolarSolver& polar_;  // the concrete solver behind the interface: its grid and central mass
};

std::unique_ptr<PolarPy> make_polar_py(int nr, int nphi, std::optional<double> hr, std::string spacing,
                                       std::optional<double> r0, std::optional<double> r1, std::string kernel,
                                       std::optional<double> softening, std::string inner, int threads,
                                       std::string planner) {
  PolarArgs a;
  a.nr = nr;
  a.nphi = nphi;
  a.hr = hr;
  a.spacing = std::move(spacing);
  a.r0 = r0;
  a.r1 = r1;
  a.kernel = std::move(kernel);
  a.softening = softening;
  a.inner = std::move(inner);
  a.threads = threads;
  a.planner = std::move(planner);
  return std::make_unique<PolarPy>(a);
}

}  // namespace

void bind_polar(py::module_& m) {
  py::class_<PolarPy, Solver>(m, "PolarSolver", R"doc(
The polar convolution solver: the in-plane potential of a razor-thin disk as the exact convolution
of sigma with the cell-integrated kernel on a polar grid, with no z grid and no boundary condition
(the open boundary is exact, the density may fill every ring) (docs/polar-solver.md).

PolarSolver(nr, nphi, hr=None, *, spacing="uniform", r0=None, r1=None, kernel="cell", softening=None,
            inner="excluded", threads=1, planner="measure")

nr, nphi: rings and sectors (nr >= 3, nphi even and >= 4). Arrays are [nphi][nr];
  phi_k = (k + 1/2) 2 pi / nphi.
spacing: "uniform", the cylindrical solver's in-plane cells (ring i spans [i hr, (i + 1) hr], target
  point (i + 1/2) hr; give hr), or "log", nr rings from r0 to the outer radius r1 with edges r0 q^i,
  q = (r1 / r0)^(1/nr), target point the geometric centre r0 q^(i + 1/2) (give r0 and r1).
kernel: "cell" (the exact cell integral, second order), "plummer-rr" (softening c: eps^2 = c^2 r r')
  or "plummer" (softening eps, uniform grid only); a softened kernel needs a positive softening,
  and the cell kernel takes none.
inner: the log grid's mass inside r0, "excluded" (dropped) or "point-mass" (kept as a central point
  mass, Phi += -M_in / r); the uniform grid has no hole and takes only "excluded".
threads: the solver's own thread count (0: all cores). planner: the FFTW planner.

The kernels (the uniform grid's per-harmonic matrices by quadrature, nr^2 (nphi/2 + 1) reals) are
made and the transforms planned once here, with the GIL released. The accelerations are (gr, gphi).
ValueError for a bad option, with the library's message.)doc")
      .def(py::init(&make_polar_py), py::arg("nr"), py::arg("nphi"), py::arg("hr") = py::none(), py::kw_only(),
           py::arg("spacing") = "uniform", py::arg("r0") = py::none(), py::arg("r1") = py::none(),
           py::arg("kernel") = "cell", py::arg("softening") = py::none(), py::arg("inner") = "excluded",
           py::arg("threads") = 1, py::arg("planner") = "measure")
      .def_property_readonly("nr", [](const PolarPy& s) { return s.grid().nr; }, "Rings.")
      .def_property_readonly("nphi", [](const PolarPy& s) { return s.grid().nphi; }, "Sectors.")
      .def_property_readonly(
          "spacing", [](const PolarPy& s) { return std::string(radial_spacing_name(s.grid().spacing)); },
          "\"uniform\" or \"log\".")
      .def_property_readonly(
          "hr", [](const PolarPy& s) { return s.grid().is_log() ? std::optional<double>() : s.grid().hr; },
          "Radial spacing of the uniform grid (None on the log grid).")
      .def_property_readonly(
          "q", [](const PolarPy& s) { return s.grid().is_log() ? std::optional<double>(s.grid().q) : std::nullopt; },
          "Ratio of the log grid's successive ring edges (None on the uniform grid).")
      .def_property_readonly("r0", [](const PolarPy& s) { return s.grid().inner_radius(); },
                             "Inner edge of the grid (0 on the uniform grid).")
      .def_property_readonly("r1", [](const PolarPy& s) { return s.grid().radius(); }, "Outer edge of the grid.")
      .def_property_readonly("r", &PolarPy::radii,
                             "Radii of the target points, where Phi and g are given (nr values).")
      .def_property_readonly("angle", &PolarPy::angles, "Angles of the cell centres (nphi values).")
      .def_property_readonly(
          "central_mass", &PolarPy::central_mass,
          "The log grid's mass inside r0 held as a central point mass (0 unless inner=\"point-mass\").");
}

}  // namespace diskgrav::python
