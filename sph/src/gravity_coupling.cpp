// Deposit -> solve -> interpolate through the GravitySolver interface, plus the analytic central body.
#include "diskgrav/sph/gravity_coupling.hpp"

#include <cmath>

#include "diskgrav/cartesian_solver.hpp"

namespace diskgrav::sph {

GravityCoupling::GravityCoupling(std::unique_ptr<GravitySolver> solver, double central_mass,
                                 double accretion_radius, double removal_radius)
    : solver_(std::move(solver)),
      central_mass_(central_mass),
      accretion_radius_(accretion_radius),
      removal_radius_(solver_ ? solver_->kept_radius() : removal_radius) {}

bool GravityCoupling::inside(double x, double y) const {
  if (auto* c = dynamic_cast<const CartesianSolver*>(solver_.get())) {
    // One cell inside the grid edge on every side: a square, wider than the kept radius's circle.
    const CartesianGrid& g = c->grid();
    return x > g.x0 + g.hx && x < g.x1() - g.hx && y > g.y0 + g.hy && y < g.y1() - g.hy;
  }
  return std::isinf(removal_radius_) || x * x + y * y < removal_radius_ * removal_radius_;
}

double GravityCoupling::cell_size(double x, double y) const { return solver_ ? solver_->cell_size({x, y}) : 0; }

void GravityCoupling::tally(const Particles& p, std::size_t i, double u, Tally& t) const {
  const double m = p.m[i];
  t.mass += m;
  t.px += m * p.vx[i];
  t.py += m * p.vy[i];
  t.lz += m * (p.x[i] * p.vy[i] - p.y[i] * p.vx[i]);
  // Kinetic + thermal + potential. Removing particle i takes all its pair energies m_i phi_self,i out
  // of W = sum m phi_self / 2, not half of them.
  t.energy += m * (0.5 * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]) + u + p.phi_self[i] + p.phi_central[i]);
  ++t.count;
}

const SolveReport* GravityCoupling::add_accelerations(Particles& p, PhaseTimers* run, PhaseTimers* solver) {
  const std::size_t n = p.size();
  const SolveReport* report = nullptr;
  auto t = PhaseClock::now();
  const auto lap = [&](std::string_view phase) {
    const double s = lap_seconds(t);
    if (run) run->add(phase, s);
  };
  if (solver_) {
    solver_->deposit({p.x, p.y, p.m});
    lap("gravity-deposit");
    report = &solver_->solve();
    if (solver) solver->add(*report);
    lap("gravity-solve");
    const SolveReport& accel = solver_->solve_accelerations();
    if (solver) solver->add(accel);
    lap("gravity-accelerations");
    points_.resize(n);
    g_.resize(n);
    phi_.resize(n);
    for (std::size_t i = 0; i < n; ++i) points_[i] = {p.x[i], p.y[i]};
    solver_->interpolate(points_, phi_, g_);
    lap("gravity-interpolate");
  }
  const double mc = central_mass_;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    double gx = 0, gy = 0;
    p.phi_self[i] = 0;
    if (solver_) {
      gx = g_[i].x;
      gy = g_[i].y;
      p.phi_self[i] = phi_[i];
    }
    // Central body -M_c / r: g = -M_c r_vec / r^3.
    const double r2 = p.x[i] * p.x[i] + p.y[i] * p.y[i], r = std::sqrt(r2);
    p.phi_central[i] = mc > 0 ? -mc / r : 0.0;
    if (mc > 0) {
      gx -= mc * p.x[i] / (r2 * r);
      gy -= mc * p.y[i] / (r2 * r);
    }
    p.ax[i] += gx;
    p.ay[i] += gy;
  }
  lap("gravity-central");
  return report;
}

}  // namespace diskgrav::sph
