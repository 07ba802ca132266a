// Polar convolution backend (docs/polar-solver.md): the in-plane potential of a razor-thin disk as the
// discrete convolution of sigma with the exact cell-integrated kernel on a polar grid, with no z grid
// and no boundary condition (the open boundary is exact), so the grid need only cover the mass. The
// solve reads as its steps: the grid's operator sigma -> Phi (uniform grid: angular FFT, per-harmonic
// dense radial products, inverse FFT; log grid: one zero-padded 2D FFT convolution), the central
// point mass if chosen, then accelerations by second-order differences on request.
#pragma once
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "diskgrav/cylindrical_cic.hpp"
#include "diskgrav/fftw.hpp"
#include "diskgrav/gravity_solver.hpp"
#include "diskgrav/polar_grid.hpp"
#include "diskgrav/polar_kernel.hpp"

namespace diskgrav {

class PolarOperator;  // solvers/src/polar_operator.hpp

// What the log grid does with mass inside its inner edge r0 (the uniform grid has no hole).
enum class InnerMass {
  excluded,    // dropped: particles inside r0 deposit nothing (r0 at or inside the SPH accretion radius)
  point_mass,  // kept as a point mass at the centre, Phi += -M_in / r at every target point
};
InnerMass parse_inner_mass(std::string_view name);  // "excluded", "point-mass"
std::string_view inner_mass_name(InnerMass m);

struct PolarOptions {
  PolarKernelSpec kernel;              // default: the exact cell integral
  InnerMass inner = InnerMass::excluded;
  int threads = 0;                     // 0: all cores
  Planner planner = Planner::measure;  // FFTW planner for the solve's plans
};

class PolarSolver final : public GravitySolver {
 public:
  // Builds the kernels (the uniform grid's per-harmonic matrices by quadrature, multithreaded; the log
  // grid's kernel spectrum) and plans the transforms once. Throws InputError for an invalid grid or
  // option, or when the arrays would not fit in the available memory (checked before allocating).
  PolarSolver(const PolarGrid& grid, const PolarOptions& options);
  ~PolarSolver() override;
  PolarSolver(const PolarSolver&) = delete;
  PolarSolver& operator=(const PolarSolver&) = delete;

  // Bytes the solver allocates: nr^2 (nphi/2 + 1) reals of kernels on the uniform grid, O(nr nphi)
  // on the log grid.
  static std::size_t memory_bytes(const PolarGrid& grid, const PolarOptions& options);

  const PolarGrid& grid() const { return grid_; }
  const PolarOptions& settings() const { return options_; }
  double setup_seconds() const override { return setup_seconds_; }
  // The log grid's mass inside r0 held as a central point mass (0 when excluded or uniform).
  double central_mass() const { return central_mass_; }
  const SolveReport& report() const { return report_; }

  // ---- GravitySolver ----
  std::string_view name() const override { return "polar"; }
  std::string options() const override;
  Sampling sampling() const override { return Sampling::cell_average; }

  std::size_t cell_count() const override { return grid_.cells(); }
  Vec2 cell_centre(std::size_t cell) const override;  // the target point
  double cell_area(std::size_t cell) const override;
  double kept_radius() const override { return diskgrav::kept_radius(grid_); }
  double cell_size(Vec2 at) const override { return diskgrav::cell_size(grid_, at); }

  void load_profile(const DensityField& field) override;
  void load_grid(std::span<const double> sigma) override;
  void deposit(const ParticleView& particles) override;
  double loaded_mass() const override { return mass_; }
  std::span<const double> density() const { return sigma_.span(); }

  const SolveReport& solve() override;
  const SolveReport& solve_accelerations() override;

  std::span<const double> phi() const override { return phi_.span(); }
  std::span<const double> accel(int component) const override;
  std::string_view accel_name(int component) const override { return component == 0 ? "gr" : "gphi"; }
  // Inside the log grid's hole r < r0 and beyond the outermost target point: InputError.
  void interpolate(std::span<const Vec2> points, std::span<double> phi, std::span<Vec2> g) const override;

 private:
  void validate_options() const;
  void finish_load();
  void add_central_mass();

  PolarGrid grid_;
  PolarOptions options_;
  int threads_ = 1;
  std::unique_ptr<PolarOperator> operator_;
  std::vector<double> cos_phi_, sin_phi_;
  std::vector<CylindricalStencil> stencils_;
  FftwBuffer sigma_, phi_;
  std::vector<double> gr_, gphi_;
  double central_mass_ = 0, mass_ = 0, setup_seconds_ = 0;
  bool solved_ = false;
  SolveReport report_, accel_report_;
};

}  // namespace diskgrav
