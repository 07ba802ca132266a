// Cylindrical backend (docs/method.md §2.1, docs/design.md "Grids"): the 3D Laplace problem above the disk plane in
// a cylinder, decoupled into angular harmonics by a real FFT along phi; each harmonic m is a 2D (r, z)
// problem solved by block (line) SOR with a per-harmonic optimal omega, or directly. The solve reads as
// its steps: angular FFT of sigma per ring -> boundary values (multipole expansion) -> per-harmonic
// (r, z) solves in parallel -> in-plane value -> inverse FFT; accelerations on request.
// docs/cylindrical-solver.md derives the discretisation and reports measured accuracy and cost.
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "diskgrav/cylindrical_cic.hpp"
#include "diskgrav/fftw.hpp"
#include "diskgrav/gravity_solver.hpp"
#include "diskgrav/harmonic_exchange.hpp"
#include "diskgrav/line_buckets.hpp"
#include "diskgrav/multipole_boundary.hpp"

namespace diskgrav {

// The per-harmonic algebra, internal to the solver (solvers/src: harmonic_lines.hpp,
// direct_harmonic_solve.hpp).
struct LineCoefficients;
class HarmonicSystem;
class DirectHarmonicSolve;

enum class SolveMethod {
  sor,     // block SOR, radial lines solved exactly, over-relaxed (the paper's method)
  direct,  // the same discrete equations solved exactly: DCT-IV in z, one tridiagonal solve in r per mode
};
std::string_view solve_method_name(SolveMethod m);

enum class StartMode {
  warm,      // from the last solution of each harmonic (the paper's time-step warm start)
  cold,      // from zero
  boundary,  // from the side boundary value of each line, times the regular profile (r / R)^m
};
std::string_view start_mode_name(StartMode s);

// How solves iterate. May change between solves (set_control) without losing the warm state.
struct SolveControl {
  SolveMethod method = SolveMethod::sor;
  StartMode start = StartMode::warm;
  double tol = 1e-8;      // tolerance mode: stop at ||b - A x|| / ||b|| <= tol over all harmonics
  long max_iter = 20000;  // tolerance mode: sweeps per harmonic before the solve fails (SolveError)
  long budget = 0;        // > 0: fixed-budget mode, exactly this many sweeps per harmonic, never fails
  // The most sweeps per harmonic a user may ask for (max_iter, budget; SolverConfig::validate): far
  // beyond what any grid that fits in memory needs, so a larger number is a typo that runs for ever.
  static constexpr long max_sweeps = 1'000'000;

  // Throws InputError for a non-positive or non-finite tolerance, max_iter < 1 or budget < 0. (The
  // studies set tolerances relative to a harmonic's own residual, above 1; a user's must lie in
  // (0, 1): SolverConfig::validate.)
  void validate() const;
};

struct CylindricalOptions {
  // Vertical grid: nz cells of height hz, zmax = nz hz. Defaults hz = hr, zmax = radius (docs/method.md §2.1,
  // ours). Given two of them the third follows; zmax / hz is rounded to an even number of cells (nz
  // must be even, at least 4).
  int nz = 0;
  double zmax = 0;
  double hz = 0;
  int multipole_order = 2;  // 2: MacCullagh (monopole + quadrupole)
  // SOR over-relaxation for every harmonic, in (0, 2); none given: each harmonic its optimal estimate.
  std::optional<double> omega;
  SolveControl control;
  // Phi is read at z = softening: exactly the thin-disk potential softened as 1/sqrt(r^2 + eps^2).
  double softening = 0;
  int threads = 0;                     // 0: all cores
  Planner planner = Planner::measure;  // FFTW planner for the solve's plans
  // Tests only: Dirichlet values from this exact potential Phi(r, phi, z) instead of the multipole
  // expansion, to separate boundary error from interior error. No validity check is made.
  std::function<double(double r, double phi, double z)> exact_boundary;
  // Distributed runs (docs/mpi.md): the harmonics are shared among exchange->parts() processes, each
  // solving (and holding the solution of) only its own; statuses and the in-plane spectrum are then
  // shared, so every process ends with the whole in-plane result. Null: this process owns all.
  std::shared_ptr<HarmonicExchange> exchange;
};

// Outcome of one harmonic's last solve.
struct HarmonicStatus {
  long iterations = 0;    // SOR sweeps (0 for the direct method)
  double residual = 0;    // this harmonic's share of the global relative residual, ||b_m - A x_m|| / ||b||
  bool converged = true;  // share <= tol / sqrt(harmonics), so that the global residual meets tol
};

class CylindricalSolver final : public GravitySolver {
 public:
  // Plans the transforms and factorises every harmonic's line matrices once. Throws InputError for an
  // invalid grid or option, or when the buffers would not fit in the available memory.
  CylindricalSolver(const CylindricalGrid& grid, const CylindricalOptions& options);
  ~CylindricalSolver() override;
  CylindricalSolver(const CylindricalSolver&) = delete;
  CylindricalSolver& operator=(const CylindricalSolver&) = delete;

  static std::size_t memory_bytes(const CylindricalGrid& grid, const CylindricalOptions& options);
  // The 3D domain these options give (nz, hz resolved); throws InputError when inconsistent.
  static CylinderDomain resolve_domain(const CylindricalGrid& grid, const CylindricalOptions& options);

  const CylindricalGrid& grid() const { return domain_.plane; }
  const CylinderDomain& domain() const { return domain_; }
  // The options given at construction; control() holds the current solve control.
  const CylindricalOptions& settings() const { return options_; }
  double setup_seconds() const override { return setup_seconds_; }

  // ---- Harmonics m = 0 .. nphi/2, for the studies of omega and warm starts. ----
  int harmonic_count() const;
  double omega(int m) const;
  // Line-Jacobi spectral radius of harmonic m and the optimal omega 2 / (1 + sqrt(1 - rho^2)) from it.
  double jacobi_radius(int m) const;
  double optimal_omega(int m) const;
  // Throws InputError for omega outside (0, 2) or m outside the harmonics.
  void set_omega(int m, double omega);
  const HarmonicStatus& harmonic_status(int m) const;
  // The process that solves harmonic m (0 without an exchange), and whether it is this one.
  int harmonic_owner(int m) const;
  const SolveControl& control() const { return control_; }
  void set_control(const SolveControl& control);
  // Forgets the warm state: the next solve starts from zero.
  void reset_solution();
  // The warm state (every harmonic's last (r, z) solution, harmonic after harmonic), so that a run
  // restarted from a snapshot continues bit for bit; warm_state_size() values. set_warm_state throws
  // InputError on a wrong length.
  std::size_t warm_state_size() const;
  void copy_warm_state(std::span<double> out) const;
  void set_warm_state(std::span<const double> state);
  // Solves harmonic m alone on the loaded density (sources prepared once per load); the plane
  // potential is not updated. Tolerance mode throws SolveError as solve() does. With an exchange, only
  // for a harmonic this process owns (InputError otherwise).
  const HarmonicStatus& solve_harmonic(int m);
  // Phi(r_i, phi_k, z) on the plane cells' layout for 0 <= z <= z_{nz-1}, from the last solution
  // (z = 0 gives the in-plane value). Throws InputError for z outside or a wrong output length.
  void potential_at_height(double z, std::span<double> out);
  // The report of the last solve, also after solve() threw.
  const SolveReport& report() const { return report_; }

  // ---- GravitySolver ----
  std::string_view name() const override { return "cylindrical"; }
  std::string options() const override;
  Sampling sampling() const override { return Sampling::cell_average; }

  std::size_t cell_count() const override { return grid().cells(); }
  double kept_radius() const override { return diskgrav::kept_radius(grid()); }
  double cell_size(Vec2 at) const override { return diskgrav::cell_size(grid(), at); }
  Vec2 cell_centre(std::size_t cell) const override;
  double cell_area(std::size_t cell) const override;

  void load_profile(const DensityField& field) override;
  void load_grid(std::span<const double> sigma) override;
  void deposit(const ParticleView& particles) override;
  double loaded_mass() const override { return mass_; }
  // The loaded surface density on the cells, a[k*nr + i] (what a deposit produced).
  std::span<const double> density() const { return sigma_.span(); }

  const SolveReport& solve() override;
  const SolveReport& solve_accelerations() override;

  std::span<const double> phi() const override { return phi_.span(); }
  std::span<const double> accel(int component) const override;
  std::string_view accel_name(int component) const override { return component == 0 ? "gr" : "gphi"; }
  void interpolate(std::span<const Vec2> points, std::span<double> phi, std::span<Vec2> g) const override;

 private:
  struct Harmonic;  // one harmonic's line matrices and solution (solvers/src/cylindrical_harmonic.hpp)
  struct Scratch;   // per-thread work space (there too)

  // Steps of the construction.
  void validate_options() const;
  void allocate_fields();
  void build_harmonics();
  void assign_owners();
  void allocate_scratch();
  void plan_transforms();
  void finish_load();
  // Steps of a solve.
  void transform_density();
  void set_boundary_values();
  void measure_sources();  // every harmonic's ||b_m||^2, part of set_boundary_values()
  void prepare_sources();  // the two above, once per load
  void solve_harmonics();
  void plane_spectrum(double z);
  void inverse_transform(double* out);
  void summarise_harmonics();
  void share_statuses();  // with an exchange: every harmonic's status on every process
  double harmonic_cost(const Harmonic& h) const;
  // One harmonic.
  HarmonicSystem system(const Harmonic& h) const;
  void solve_one(Harmonic& h, Scratch& s);
  void start(Harmonic& h);
  void sor(Harmonic& h, Scratch& s);
  void direct(Harmonic& h, Scratch& s);
  void record(Harmonic& h, long iterations, double residual2) const;
  double harmonic_tolerance() const;
  void require_harmonic(int m) const;  // InputError outside 0 .. nphi/2

  CylinderDomain domain_;
  CylindricalOptions options_;
  SolveControl control_;
  int threads_ = 1;
  int nharm_ = 0;
  std::unique_ptr<const LineCoefficients> coefficients_;  // of the flux-balance equations, every harmonic's
  std::unique_ptr<const DirectHarmonicSolve> direct_;      // the direct method's DCT-IV twiddles
  std::vector<double> cos_phi_, sin_phi_;                  // of the cell centres
  std::vector<Harmonic> harmonics_;
  std::vector<int> owner_;             // process solving each harmonic (all 0 without an exchange)
  int part_ = 0;                       // this process
  std::vector<double> status_records_;  // share_statuses()' buffer
  std::vector<Scratch> scratch_;
  std::vector<CylindricalStencil> stencils_;  // the deposit's, by particle
  LineBuckets rings_;                         // and the particles by ring
  FftwBuffer sigma_, sigma_hat_;  // sigma a[k*nr + i]; its spectrum [m][i] complex
  FftwBuffer side_, side_hat_;    // side values a[k*nz + j]; spectrum [m][j]
  FftwBuffer top_, top_hat_;      // top values a[k*nr + i]; spectrum [m][i]
  FftwBuffer plane_hat_;          // spectrum of Phi at the evaluation height
  FftwBuffer phi_, level_;        // in-plane Phi; Phi at another height (potential_at_height)
  std::vector<double> gr_, gphi_;
  FftwPlan ring_forward_, side_forward_, ring_backward_;
  std::unique_ptr<MultipoleExpansion> multipole_;
  double source_norm2_ = 0;  // ||b||^2 over all harmonics
  double mass_ = 0;
  double setup_seconds_ = 0;
  bool sources_ready_ = false;
  bool solved_ = false;
  SolveReport report_, accel_report_;
};

}  // namespace diskgrav
