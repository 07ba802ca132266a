// The accuracy harness: a solver against an analytic disk's exact potential and acceleration on the
// same cells (reference.hpp), error statistics, observed orders between resolutions, and the result table.
#pragma once
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "diskgrav/analytic_disk.hpp"
#include "diskgrav/cartesian_solver.hpp"
#include "diskgrav/cylindrical_solver.hpp"
#include "diskgrav/reference.hpp"

namespace diskgrav {

// "Matched" resolution (issue 3): the cylinder for a disk that the n x n Cartesian grid resolves has
// hr = h = 2 extent / n, radius 2 r_disk (the paper's cylinder: twice the disk radius; r_disk the
// support radius, or the extent for infinite disks), nphi the power of two nearest to
// 2 pi r_disk / h, so the azimuthal spacing at the disk's rim lies within a factor sqrt(2) of h.
CylindricalGrid matched_cylinder(const AnalyticDisk& disk, int n);

// How the harness runs distributed (diskgrav accuracy under mpirun; docs/mpi.md), as hooks so that this
// library stays free of MPI. Empty: serial. The reference and the density are computed whole on every
// rank; `own` picks a solver's own cells from a whole field, `whole` collects a solver's field from all
// ranks onto every rank, so the error statistics and rows come out the same everywhere.
struct Distribution {
  std::function<std::unique_ptr<GravitySolver>(const CartesianGrid&, const CartesianOptions&, double& setup_seconds)>
      cartesian;
  std::shared_ptr<HarmonicExchange> exchange;  // the cylindrical solver's harmonics over the ranks
  std::function<std::span<const double>(const GravitySolver&, std::span<const double>)> own;
  std::function<std::vector<double>(const GravitySolver&, std::span<const double>)> whole;
};

struct AccuracyConfig {
  bool cartesian = true, cylindrical = false;  // which solvers
  int cylindrical_max_n = 256;                  // cylindrical rows only up to this matched n
  std::vector<std::string> methods{"sor", "direct"};  // cylindrical methods (SOR: cold, to tol)
  std::vector<int> multipole_orders{2};               // cylindrical boundary orders (2: MacCullagh)
  double tol = 1e-8;
  // Warm rows (cylindrical SOR, per multipole order): the density turned rigidly by warm_rotation
  // radians and solved from the converged solution of the unturned one with exactly each of these
  // sweep budgets per harmonic, against the turned disk's exact potential. Empty: no warm rows.
  std::vector<long> warm_iterations;
  double warm_rotation = 0.01;
  std::vector<std::string> disks;
  std::vector<std::string> kernels;
  std::vector<int> ns;
  AccelMethod accel = AccelMethod::finite_difference;
  double softening = 0.02;  // for the `softened` kernel
  int threads = 0;
  Planner planner = Planner::measure;
  std::vector<Precision> precisions{Precision::double_precision};  // Cartesian transforms
  Distribution distribution;
};

struct AccuracyRow {
  std::string solver;                     // "cartesian" or "cylindrical"
  std::string disk, kernel, sampling, accel;  // kernel: Cartesian kernel, or cylindrical "method oORDER"
  std::string precision = "double";           // of the transforms (Cartesian: double or single)
  int n = 0;                              // Cartesian n; cylindrical rows: the matched n
  std::string grid;                       // "256x256" or "nr x nphi x nz"
  long iterations = 0;                    // cylindrical SOR sweeps over all harmonics
  std::string start;                      // cylindrical SOR: "cold" (from zero) or "warm"; else empty
  long budget = 0;                        // warm rows: SOR sweeps per harmonic (0: to the tolerance)
  double h = 0;
  ErrorStats err;
  double order_phi = 0, order_g = 0;  // log2 of the error ratio to the previous n (NaN for the first)
  double solve_seconds = 0, accel_seconds = 0, setup_seconds = 0;  // Cartesian solve: median of 7 (3 beyond 0.1 s)
  double fftw_pair_seconds = 0;  // bare r2c + c2r pair on the padded grid, same process and precision
  double mass_outside = 0;       // fraction of the disk's mass the grid misses
};

// Runs every disk x kernel x n (skipping pairs without a reference, e.g. `softened` on a disk with no
// off-plane potential). `progress` gets one line per finished row.
std::vector<AccuracyRow> run_accuracy(const AccuracyConfig& config,
                                      const std::function<void(const AccuracyRow&)>& progress = {});
// The kernel / method column: the kernel, plus "warm N" for a warm row of budget N.
std::string method_label(const AccuracyRow& row);
std::string markdown_table(const std::vector<AccuracyRow>& rows);
nlohmann::json to_json(const std::vector<AccuracyRow>& rows);

}  // namespace diskgrav
