// What the two Python solver classes share: one library solver behind the GravitySolver interface,
// built once (plans, kernel spectra, line factorisations) with the GIL released, then loaded, solved
// and read back on NumPy arrays (docs/python.md "API"). Only the construction differs per backend.
#pragma once
#include <functional>
#include <memory>
#include <mutex>

#include "arrays.hpp"
#include "diskgrav/gravity_solver.hpp"

namespace diskgrav::python {

class Solver {
 public:
  using Builder = std::function<std::unique_ptr<GravitySolver>()>;
  // Runs `build` without the GIL, so that another Python thread can plan or solve meanwhile.
  Solver(const Builder& build, FieldShape shape);

  // Loads sigma (read in place when C-contiguous float64, or float32 for a single-precision Cartesian
  // solver), solves, copies Phi into a new array or
  // into `out`. ValueError for a bad array, RuntimeError for a solve that cannot be trusted.
  py::array_t<double> solve(const py::handle& sigma, const py::object& out);
  // The two acceleration components of the last solve, into new arrays or into out = (a, b).
  py::tuple accelerations(const py::object& out);
  // Cloud-in-cell deposit of particle masses; the next solve(None) solves it.
  void deposit(const py::handle& x, const py::handle& y, const py::handle& m);
  // Phi, gx, gy at the points (x[n], y[n]) from the last solve (its accelerations computed if not yet).
  py::tuple interpolate(const py::handle& x, const py::handle& y);

  double setup_seconds() const { return solver_->setup_seconds(); }
  double last_solve_seconds() const { return report_.seconds; }
  const SolveReport& last_report() const { return report_; }
  const FieldShape& shape() const { return shape_; }
  std::string options() const { return solver_->options(); }
  double loaded_mass() const { return solver_->loaded_mass(); }
  GravitySolver& library_solver() const { return *solver_; }

 private:
  // The load (sigma null: the deposit's), the solve and the copy of Phi, without the GIL and under
  // this solver's lock.
  py::array_t<double> solve_and_copy(const InputArray* sigma, py::array_t<double> phi);
  // The load, solve and copy above for a C-contiguous float32 sigma read in place by a single-precision
  // Cartesian solver (no widening copy); false (nothing done) for any other array or solver.
  bool solve_single_in_place(const py::handle& sigma, py::array_t<double>& phi);
  // Runs `load`, solves and copies Phi into `phi`, without the GIL and under this solver's lock.
  void solve_loaded(py::array_t<double>& phi, const std::function<void()>& load);

  std::unique_ptr<GravitySolver> solver_;
  FieldShape shape_;
  SolveReport report_;
  bool solved_ = false, loaded_ = false, accelerated_ = false;  // accelerated_: of the last solve
  // One call at a time on this solver: Python threads sharing one object take turns (solvers in
  // different objects run in parallel).
  mutable std::mutex busy_;
};

}  // namespace diskgrav::python
