// diskgrav.CartesianSolver and diskgrav.potential(): the Cartesian convolution (docs/method.md §2.2) on
// NumPy arrays of shape [ny][nx].
#include <optional>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "solver.hpp"
#include "solver_options.hpp"

namespace diskgrav::python {

namespace {

class CartesianPy : public Solver {
 public:
  explicit CartesianPy(const CartesianArgs& a)
      : Solver([a] { return build_cartesian(a); }, FieldShape{std::size_t(a.ny), std::size_t(a.nx), "ny", "nx"}),
        args_(a) {}
  const CartesianArgs& args() const { return args_; }
  // Cell-centre coordinates x_i = x0 + (i + 1/2) hx (or y).
  py::array_t<double> centres(int n, double origin, double h) const {
    py::array_t<double> c(n);
    for (int i = 0; i < n; ++i) c.mutable_data()[i] = origin + (i + 0.5) * h;
    return c;
  }

 private:
  CartesianArgs args_;
};

CartesianArgs cartesian_args(int nx, int ny, double hx, double hy, double x0, double y0, std::string kernel,
                             std::string precision, int threads, std::optional<double> softening,
                             std::string accel, std::string planner) {
  return {nx, ny, hx, hy, x0, y0, std::move(kernel), std::move(precision), std::move(accel), std::move(planner),
          threads, softening};
}

// The Python constructor: the arguments in the issue's order.
std::unique_ptr<CartesianPy> make_cartesian_py(int nx, int ny, double hx, double hy, double x0, double y0,
                                               std::string kernel, std::string precision, int threads,
                                               std::optional<double> softening, std::string accel,
                                               std::string planner) {
  return std::make_unique<CartesianPy>(cartesian_args(nx, ny, hx, hy, x0, y0, std::move(kernel), std::move(precision),
                                                      threads, softening, std::move(accel), std::move(planner)));
}

py::array_t<double> potential(const py::handle& sigma, double hx, std::optional<double> hy, double x0, double y0,
                              std::string kernel, std::string precision, int threads,
                              std::optional<double> softening, std::string planner) {
  const py::array a = InputArray::ensure(sigma);
  if (!a || a.ndim() != 2) {
    PyErr_Clear();
    throw py::value_error("sigma must be a two-dimensional array [ny][nx]");
  }
  CartesianPy solver(cartesian_args(static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)), hx, hy.value_or(hx),
                                    x0, y0, std::move(kernel), std::move(precision), threads, softening, "fd",
                                    std::move(planner)));
  return solver.solve(a, py::none());
}

}  // namespace

void bind_cartesian(py::module_& m) {
  py::class_<CartesianPy, Solver>(m, "CartesianSolver", R"doc(
The Cartesian convolution solver: Phi = -q * K on the doubled (Hockney zero-padded) grid by FFTW,
equal to the direct sum over the cells up to round-off (docs/method.md §2.2).

CartesianSolver(nx, ny, hx, hy, x0=0.0, y0=0.0, kernel="lattice", precision="double", threads=1,
                softening=None, *, accel="fd", planner="measure")

nx, ny: cells; hx, hy: spacing; (x0, y0): the lower-left corner of cell (0, 0), so cell (j, i) has
  its centre at (x0 + (i + 1/2) hx, y0 + (j + 1/2) hy). Arrays are [ny][nx].
kernel: "lattice" (default, point values, third order), "paper", "cell-average", "integrated"
  (cell averages, second order) or "softened" (needs softening > 0).
precision: "double" or "single" (single-precision transforms; Phi is returned as float64 either way).
threads: the solver's own thread count (0: all cores).
accel: accelerations by finite differences of Phi ("fd") or force kernels ("kernel").
planner: FFTW planner ("estimate", "measure", "patient", "exhaustive", "wisdom-only"); plans are
  kept in the wisdom file ($DISKGRAV_WISDOM or ~/.cache/diskgrav/fftw.wisdom) as the program does.

The plans, buffers and kernel spectrum are made once here (with the GIL released), so a loop of
solves pays no setup. ValueError for a bad grid or option, with the program's message.)doc")
      .def(py::init(&make_cartesian_py), py::arg("nx"), py::arg("ny"), py::arg("hx"), py::arg("hy"),
           py::arg("x0") = 0.0, py::arg("y0") = 0.0, py::arg("kernel") = "lattice", py::arg("precision") = "double",
           py::arg("threads") = 1, py::arg("softening") = py::none(), py::kw_only(), py::arg("accel") = "fd",
           py::arg("planner") = "measure")
      .def_property_readonly("nx", [](const CartesianPy& s) { return s.args().nx; }, "Cells in x.")
      .def_property_readonly("ny", [](const CartesianPy& s) { return s.args().ny; }, "Cells in y.")
      .def_property_readonly("hx", [](const CartesianPy& s) { return s.args().hx; }, "Spacing in x.")
      .def_property_readonly("hy", [](const CartesianPy& s) { return s.args().hy; }, "Spacing in y.")
      .def_property_readonly("x", [](const CartesianPy& s) { return s.centres(s.args().nx, s.args().x0, s.args().hx); },
                             "Cell-centre x coordinates, [nx].")
      .def_property_readonly("y", [](const CartesianPy& s) { return s.centres(s.args().ny, s.args().y0, s.args().hy); },
                             "Cell-centre y coordinates, [ny].");

  m.def("potential", &potential, py::arg("sigma"), py::arg("hx"), py::arg("hy") = py::none(), py::kw_only(),
        py::arg("x0") = 0.0, py::arg("y0") = 0.0, py::arg("kernel") = "lattice", py::arg("precision") = "double",
        py::arg("threads") = 1, py::arg("softening") = py::none(), py::arg("planner") = "measure", R"doc(
The in-plane potential of a Cartesian density grid in one call: the same result as
``diskgrav potential`` on the same data, to round-off.

sigma: [ny][nx] surface density (finite, non-negative); hx, hy: spacing (hy defaults to hx);
x0, y0: lower-left corner of cell (0, 0); kernel, precision, threads, softening, planner: as for
CartesianSolver. Returns Phi, a new float64 array [ny][nx]. For many solves on one grid build a
CartesianSolver once instead: this call plans the transforms every time.)doc");
}

}  // namespace diskgrav::python
