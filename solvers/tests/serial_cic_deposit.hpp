// Test helpers shared by the Cartesian solver tests: the cloud-in-cell deposit as the plain serial loop
// over particles (each particle's four charges added in turn), the reference that the threaded
// deposits must equal bit for bit, and the comparison of a deposit with it. Layout a[j*nx + i]; every
// particle must lie inside the grid.
#pragma once
#include <cstddef>
#include <span>
#include <vector>

#include "diskgrav/cloud_in_cell.hpp"
#include "diskgrav/gravity_solver.hpp"

namespace diskgrav::testing {

inline std::vector<double> serial_cic_deposit(const CartesianGrid& g, std::span<const double> x,
                                              std::span<const double> y, std::span<const double> m) {
  std::vector<double> sigma(g.cells(), 0.0);
  const double inv_area = 1 / g.cell_area();
  for (std::size_t n = 0; n < m.size(); ++n) {
    const CicStencil s = *cic_stencil(g, x[n], y[n]);
    const double q = m[n] * inv_area;
    double* c = sigma.data() + static_cast<std::size_t>(s.j) * g.nx + s.i;
    c[0] += q * s.w00();
    c[1] += q * s.w10();
    c[g.nx] += q * s.w01();
    c[g.nx + 1] += q * s.w11();
  }
  return sigma;
}

// The cells whose Phi after solver.deposit(p) differs from Phi after solver.load_grid(loaded) (the
// solver's share of the reference deposit): zero when the deposit equals the reference bit for bit.
inline std::size_t cells_where_deposit_differs(GravitySolver& solver, std::span<const double> loaded,
                                               const ParticleView& p) {
  solver.load_grid(loaded);
  solver.solve();
  const std::vector<double> want(solver.phi().begin(), solver.phi().end());
  solver.deposit(p);
  solver.solve();
  std::size_t differ = 0;
  for (std::size_t c = 0; c < want.size(); ++c) differ += solver.phi()[c] != want[c];
  return differ;
}

}  // namespace diskgrav::testing
