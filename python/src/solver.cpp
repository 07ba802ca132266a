// What the two Python solver classes share (solver.hpp).
#include "solver.hpp"

#include <algorithm>
#include <vector>

#include "bindings.hpp"
#include "diskgrav/cartesian_solver.hpp"

namespace diskgrav::python {

Solver::Solver(const Builder& build, FieldShape shape) : shape_(std::move(shape)) {
  py::gil_scoped_release release;
  solver_ = build();
}

py::array_t<double> Solver::solve_and_copy(const InputArray* sigma, py::array_t<double> phi) {
  solve_loaded(phi, [&] {
    if (!sigma && !loaded_)
      throw std::invalid_argument("solve(None) solves deposited particles: call deposit(x, y, m) first");
    if (sigma) solver_->load_grid(values(*sigma));
  });
  return phi;
}

bool Solver::solve_single_in_place(const py::handle& sigma, py::array_t<double>& phi) {
  using Single = py::array_t<float, py::array::c_style>;
  auto* single = dynamic_cast<BasicCartesianSolver<float>*>(solver_.get());
  if (!single || !py::isinstance<Single>(sigma)) return false;
  const auto s = py::reinterpret_borrow<Single>(sigma);
  if (s.ndim() != 2 || static_cast<std::size_t>(s.shape(0)) != shape_.rows ||
      static_cast<std::size_t>(s.shape(1)) != shape_.cols)
    return false;  // the float64 path names the shape in its error
  solve_loaded(phi, [&] { single->load_grid(std::span<const float>(s.data(), static_cast<std::size_t>(s.size()))); });
  return true;
}

void Solver::solve_loaded(py::array_t<double>& phi, const std::function<void()>& load) {
  double* dst = phi.mutable_data();
  py::gil_scoped_release release;
  const std::lock_guard<std::mutex> lock(busy_);
  load();
  loaded_ = false;  // a solve consumes the load (the in-place forward transform)
  solved_ = accelerated_ = false;
  report_ = solver_->solve();  // SolveError (RuntimeError) leaves solved_ false
  solved_ = true;
  const std::span<const double> p = solver_->phi();
  std::copy(p.begin(), p.end(), dst);
}

py::array_t<double> Solver::solve(const py::handle& sigma, const py::object& out) {
  if (sigma.is_none()) return solve_and_copy(nullptr, field_output(out, shape_, "out"));
  py::array_t<double> phi = field_output(out, shape_, "out");
  if (solve_single_in_place(sigma, phi)) return phi;
  const InputArray s = field_input(sigma, shape_, "sigma");
  return solve_and_copy(&s, phi);
}

py::tuple Solver::accelerations(const py::object& out) {
  py::object out_a = py::none(), out_b = py::none();
  if (!out.is_none()) {
    if (!py::isinstance<py::sequence>(out) || py::len(out) != 2)
      throw py::value_error("out must be a pair of arrays (" + std::string(solver_->accel_name(0)) + ", " +
                            std::string(solver_->accel_name(1)) + ")");
    out_a = out[py::int_(0)];
    out_b = out[py::int_(1)];
  }
  py::array_t<double> a = field_output(out_a, shape_, "out[0]"), b = field_output(out_b, shape_, "out[1]");
  double* da = a.mutable_data();
  double* db = b.mutable_data();
  {
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> lock(busy_);
    if (!solved_) throw std::runtime_error("accelerations() needs a solve() first");
    solver_->solve_accelerations();
    accelerated_ = true;
    const std::span<const double> ga = solver_->accel(0), gb = solver_->accel(1);
    std::copy(ga.begin(), ga.end(), da);
    std::copy(gb.begin(), gb.end(), db);
  }
  return py::make_tuple(a, b);
}

void Solver::deposit(const py::handle& x, const py::handle& y, const py::handle& m) {
  const InputArray ax = vector_input(x, -1, "x");
  const InputArray ay = vector_input(y, ax.shape(0), "y"), am = vector_input(m, ax.shape(0), "m");
  py::gil_scoped_release release;
  const std::lock_guard<std::mutex> lock(busy_);
  solver_->deposit(ParticleView{values(ax), values(ay), values(am)});
  loaded_ = true;
}

py::tuple Solver::interpolate(const py::handle& x, const py::handle& y) {
  const InputArray ax = vector_input(x, -1, "x");
  const InputArray ay = vector_input(y, ax.shape(0), "y");
  const py::ssize_t n = ax.shape(0);
  py::array_t<double> phi = vector_output(n), gx = vector_output(n), gy = vector_output(n);
  double *p = phi.mutable_data(), *px = gx.mutable_data(), *py_ = gy.mutable_data();
  {
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> lock(busy_);
    if (!solved_) throw std::runtime_error("interpolate() needs a solve() first");
    if (!accelerated_) {
      solver_->solve_accelerations();
      accelerated_ = true;
    }
    std::vector<Vec2> points(static_cast<std::size_t>(n));
    for (py::ssize_t k = 0; k < n; ++k) points[k] = {ax.data()[k], ay.data()[k]};
    std::vector<Vec2> g(points.size());
    solver_->interpolate(points, std::span<double>(p, points.size()), g);
    for (std::size_t k = 0; k < g.size(); ++k) {
      px[k] = g[k].x;
      py_[k] = g[k].y;
    }
  }
  return py::make_tuple(phi, gx, gy);
}

}  // namespace diskgrav::python

namespace diskgrav::python {

void bind_solver(py::module_& m) {
  py::class_<Solver>(m, "_Solver", "What CartesianSolver, CylindricalSolver and PolarSolver share (not made directly).")
      .def("solve", &Solver::solve, py::arg("sigma"), py::arg("out") = py::none(), R"doc(
Load ``sigma`` and solve for the in-plane potential Phi (G = 1, Phi < 0).

sigma: the surface density on the solver's cells, shape ``solver.shape`` (Cartesian [ny][nx],
  cylindrical and polar [nphi][nr]), finite and non-negative. A C-contiguous float64 array is read in place, and so is
  a C-contiguous float32 array by a single-precision Cartesian solver;
  any other dtype or layout is converted once into a temporary float64 array. ``None`` solves the
  particles of the last ``deposit()``.
out: None (a new array is returned) or a writable C-contiguous float64 array of ``solver.shape``
  that receives Phi and is returned.

Returns Phi, a copy: the next solve never overwrites an array you hold (unless you pass it as out).
Raises ValueError for a wrong shape or a NaN, infinite or negative density (the program's message),
RuntimeError when the solve cannot be trusted (a non-finite result, SOR not converging).
The GIL is released during the solve.)doc")
      .def("accelerations", &Solver::accelerations, py::arg("out") = py::none(), R"doc(
The acceleration g = -grad Phi on the cells from the last solve: (gx, gy) on a Cartesian grid,
(gr, gphi) on a cylindrical or polar one, as new arrays or into ``out = (a, b)``. RuntimeError before a solve.)doc")
      .def("deposit", &Solver::deposit, py::arg("x"), py::arg("y"), py::arg("m"), R"doc(
Cloud-in-cell deposit of particles at (x[n], y[n]) with masses m[n] (one-dimensional, equal lengths);
``solve(None)`` then solves it. RuntimeError if mass would land outside the grid.)doc")
      .def("interpolate", &Solver::interpolate, py::arg("x"), py::arg("y"), R"doc(
(phi, gx, gy) at the points (x[n], y[n]) from the last solve (its accelerations are computed
first when ``accelerations()`` was not called), interpolated consistently with the deposit, g in
Cartesian components on either grid. ValueError for a point outside the grid.)doc")
      .def_property_readonly("shape", [](const Solver& s) { return py::make_tuple(s.shape().rows, s.shape().cols); },
                             "The shape of sigma and Phi: (ny, nx) or (nphi, nr).")
      .def_property_readonly("setup_seconds", &Solver::setup_seconds,
                             "Wall seconds of the construction: plans, kernel spectra or line factorisations.")
      .def_property_readonly("last_solve_seconds", &Solver::last_solve_seconds,
                             "Wall seconds of the last solve (the load and the copy excluded).")
      .def_property_readonly("options", &Solver::options,
                             "The solver's option string, as the program writes it into its output files.")
      .def_property_readonly("loaded_mass", &Solver::loaded_mass, "Total mass of the loaded density.");
}

}  // namespace diskgrav::python
