// A user's program: the potential of one cell of unit density at its own centre with the paper kernel
// is -sigma hx hy K(0,0) = -(h^2)(2/h) = -2h (docs/method.md §2.2); written to the HDF5 file argv[1]
// and read back, it is unchanged bit for bit. Exits 0 when the installed library agrees on both.
#include <cmath>
#include <cstdio>
#include <span>
#include <vector>

#include "diskgrav/cartesian_solver.hpp"
#include "diskgrav/h5_file.hpp"
#ifdef CONSUMER_HAS_MPI
#include "diskgrav/mpi_session.hpp"
#endif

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
  return std::abs(got - want) < 1e-12 && same ? 0 : 1;
}
