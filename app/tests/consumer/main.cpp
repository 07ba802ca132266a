// A user's program: the potential of one cell of unit density at its own centre with the paper kernel
// is -sigma hx hy K(0,0) = -(h^2)(2/h) = -2h (docs/method.md §2.2); written to the HDF5 file argv[1]
// and read back, it is unchanged bit for bit. Then README.md's example ("Using it from your code"),
// line for line (install_consumer.sh compares them), on the uniform disk of radius 1: inside it
// Phi(r) = -4 sigma E(r) (E: the complete elliptic integral of the second kind, modulus r) and g
// points inward. Exits 0 when the installed library agrees on all three.
#include <cmath>
#include <cstdio>
#include <span>
#include <vector>

#include "diskgrav/cartesian_solver.hpp"
#include "diskgrav/h5_file.hpp"
#include "diskgrav/solver_factory.hpp"
#ifdef CONSUMER_HAS_MPI
#include "diskgrav/mpi_session.hpp"
#endif

namespace {

// The README's density: sigma = 1 on the cells whose centre lies inside r = 1.
std::vector<double> your_density(const diskgrav::GravitySolver& solver) {
  std::vector<double> sigma(solver.cell_count());
  for (std::size_t c = 0; c < sigma.size(); ++c)
    sigma[c] = std::hypot(solver.cell_centre(c).x, solver.cell_centre(c).y) < 1 ? 1.0 : 0.0;
  return sigma;
}

// README.md's example; Phi and g at (0.5, 0) against the uniform disk's.
bool readme_example() {
  // README example begin
  auto config = diskgrav::SolverConfig::square(4.0, 8.0 / 256);  // [-4, 4]^2, 256^2 cells; or ::cylinder(R, hr, nphi)
  auto solver = diskgrav::make_solver(config);     // std::unique_ptr<GravitySolver>; InputError names a bad option
  std::vector<double> sigma = your_density(*solver);  // one value per cell (solver->cell_centre(c)), row-major
  solver->load_grid(sigma);                        // or load_profile(field), deposit({x, y, m})
  solver->solve();                                 // Phi on the cells: solver->phi()
  solver->solve_accelerations();                   // g = -grad Phi: solver->accel(0), accel(1)
  std::vector<diskgrav::Vec2> points{{0.5, 0.0}}, g(points.size());
  std::vector<double> phi(points.size());
  solver->interpolate(points, phi, g);             // Phi and g at arbitrary points, cloud in cell
  // README example end
  const double want = -4 * std::comp_ellint_2(0.5);
  std::printf("README example: phi(0.5, 0) = %.6f, uniform disk %.6f; gx = %.4f\n", phi[0], want, g[0].x);
  return std::abs(phi[0] - want) < 1e-2 * std::abs(want) && g[0].x < 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const auto grid = diskgrav::CartesianGrid::square(8, 1.0);
  diskgrav::CartesianOptions o;
  o.kernel = {diskgrav::KernelKind::paper};
  o.planner = diskgrav::Planner::estimate;
  diskgrav::CartesianSolver solver(grid, o);
  std::vector<double> sigma(grid.cells(), 0.0);
  sigma[3 * 8 + 4] = 1.0;
  solver.load_grid(std::span<const double>(sigma));
  solver.solve();
  const std::span<const double> phi = solver.phi();
  const double got = phi[3 * 8 + 4], want = -2 * grid.hx;
  std::printf("phi = %.15g, expected %.15g\n", got, want);

  // diskgrav::io links HDF5 privately: this project never finds HDF5, yet the round trip works.
  diskgrav::H5File::create(argv[1]).write("phi", phi, {8, 8});
  const diskgrav::Array2D back = diskgrav::H5File::open_read(argv[1]).read_2d("phi");
  const bool same = back.rows == 8 && back.cols == 8 &&
                    std::vector<double>(phi.begin(), phi.end()) == back.data;
  std::printf("HDF5 round trip %s\n", same ? "exact" : "differs");
#ifdef CONSUMER_HAS_MPI
  // Linked, not started: a plain run must not need mpirun. Taking the address needs the library.
  int (*size_of)(MPI_Comm) = &diskgrav::mpi_size;
  std::printf("diskgrav::mpi linked: %s\n", size_of != nullptr ? "yes" : "no");
#endif
  const bool example = readme_example();
  return std::abs(got - want) < 1e-12 && same && example ? 0 : 1;
}
