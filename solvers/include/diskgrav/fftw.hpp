// The one thin FFTW layer both solvers share: aligned buffers that free themselves, RAII plans, the
// planner flag by name, threads, and wisdom saved and reloaded across runs (docs/design.md "Performance conventions").
#pragma once
#include <fftw3.h>

#include <cstddef>
#include <filesystem>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <string_view>

namespace diskgrav {

enum class Planner { estimate, measure, patient, exhaustive, wisdom_only };

// Its names: "estimate", "measure", "patient", "exhaustive", "wisdom-only" (parse_planner in
// solver_factory.hpp).
std::string_view planner_name(Planner p);
unsigned planner_flags(Planner p);

// The FFTW API of one precision: fftw_* for double, fftwf_* for float (FFTW's single-precision
// library), so buffers, plans and solvers are written once as templates on the real type.
template <class Real>
struct FftwApi;

template <>
struct FftwApi<double> {
  using complex = fftw_complex;
  using plan = fftw_plan;
  static void* malloc(std::size_t bytes) { return fftw_malloc(bytes); }
  static void free(void* p) { fftw_free(p); }
  static void destroy(plan p) { fftw_destroy_plan(p); }
  static void execute(plan p) { fftw_execute(p); }
  static void execute_r2c(plan p, double* in, complex* out) { fftw_execute_dft_r2c(p, in, out); }
  static void execute_c2r(plan p, complex* in, double* out) { fftw_execute_dft_c2r(p, in, out); }
  static void execute_dft(plan p, complex* in, complex* out) { fftw_execute_dft(p, in, out); }
  static int alignment_of(double* p) { return fftw_alignment_of(p); }
  static constexpr auto plan_many_r2c = fftw_plan_many_dft_r2c;
  static constexpr auto plan_many_c2r = fftw_plan_many_dft_c2r;
  static constexpr auto plan_many_dft = fftw_plan_many_dft;
  static constexpr auto plan_r2c_2d = fftw_plan_dft_r2c_2d;
  static constexpr auto plan_c2r_2d = fftw_plan_dft_c2r_2d;
  static constexpr const char* name = "double";
};

template <>
struct FftwApi<float> {
  using complex = fftwf_complex;
  using plan = fftwf_plan;
  static void* malloc(std::size_t bytes) { return fftwf_malloc(bytes); }
  static void free(void* p) { fftwf_free(p); }
  static void destroy(plan p) { fftwf_destroy_plan(p); }
  static void execute(plan p) { fftwf_execute(p); }
  static void execute_r2c(plan p, float* in, complex* out) { fftwf_execute_dft_r2c(p, in, out); }
  static void execute_c2r(plan p, complex* in, float* out) { fftwf_execute_dft_c2r(p, in, out); }
  static void execute_dft(plan p, complex* in, complex* out) { fftwf_execute_dft(p, in, out); }
  static int alignment_of(float* p) { return fftwf_alignment_of(p); }
  static constexpr auto plan_many_r2c = fftwf_plan_many_dft_r2c;
  static constexpr auto plan_many_c2r = fftwf_plan_many_dft_c2r;
  static constexpr auto plan_many_dft = fftwf_plan_many_dft;
  static constexpr auto plan_r2c_2d = fftwf_plan_dft_r2c_2d;
  static constexpr auto plan_c2r_2d = fftwf_plan_dft_c2r_2d;
  static constexpr const char* name = "single";
};

// Memory from fftw_malloc (SIMD-aligned), zero-initialised, freed by the destructor.
template <class Real>
class BasicFftwBuffer {
 public:
  using complex_type = typename FftwApi<Real>::complex;
  BasicFftwBuffer() = default;
  explicit BasicFftwBuffer(std::size_t count);
  Real* data() const { return data_.get(); }
  std::size_t size() const { return size_; }
  std::span<Real> span() const { return {data_.get(), size_}; }
  complex_type* complex() const { return reinterpret_cast<complex_type*>(data_.get()); }

 private:
  struct Free {
    void operator()(Real* p) const { FftwApi<Real>::free(p); }
  };
  std::unique_ptr<Real, Free> data_;
  std::size_t size_ = 0;
};
using FftwBuffer = BasicFftwBuffer<double>;

// An FFTW plan destroyed with its owner.
template <class Real>
class BasicFftwPlan {
 public:
  using Api = FftwApi<Real>;
  using complex_type = typename Api::complex;
  BasicFftwPlan() = default;
  explicit BasicFftwPlan(typename Api::plan p) : plan_(p) {}
  void execute() const { Api::execute(plan_.get()); }
  // The new-array execute functions, for plans made on other buffers of the same layout.
  void execute_r2c(Real* in, complex_type* out) const { Api::execute_r2c(plan_.get(), in, out); }
  void execute_c2r(complex_type* in, Real* out) const { Api::execute_c2r(plan_.get(), in, out); }
  void execute_dft(complex_type* in, complex_type* out) const { Api::execute_dft(plan_.get(), in, out); }
  explicit operator bool() const { return plan_ != nullptr; }
  // The plan itself, for the execute functions of FFTW's MPI interface.
  fftw_plan get() const { return plan_.get(); }

 private:
  struct Destroy {
    void operator()(typename Api::plan p) const { Api::destroy(p); }
  };
  std::unique_ptr<std::remove_pointer_t<typename Api::plan>, Destroy> plan_;
};
using FftwPlan = BasicFftwPlan<double>;

// Process-wide FFTW state: threads initialised once, the planner serialised (it is not thread-safe),
// wisdom loaded from and saved to one file.
class Fftw {
 public:
  // Threads for the next plans (0 = all cores). Holds the planner lock while planning.
  class PlannerLock {
   public:
    explicit PlannerLock(int threads);
   private:
    std::unique_lock<std::mutex> lock_;
  };

  // 0 -> OpenMP's default (the cores); above the cores -> the cores, with a one-line note on stderr.
  static int resolve_threads(int threads);
  // $DISKGRAV_WISDOM, else $XDG_CACHE_HOME/diskgrav/fftw.wisdom, else ~/.cache/diskgrav/fftw.wisdom.
  // Single-precision wisdom (a separate FFTW library) goes beside it, with ".single" appended.
  static std::filesystem::path wisdom_path();
  // Loads wisdom once per process (missing file: nothing happens). Called before planning.
  static void load_wisdom();
  // Saves the accumulated wisdom atomically if planning with `planner` added to it (FFTW_ESTIMATE
  // plans measure nothing and are not worth a file).
  static void save_wisdom(Planner planner);
  // The same into another file (distributed plans keep one file per rank count).
  static void save_wisdom(Planner planner, const std::filesystem::path& path);
  static std::string version();
};

// Seconds of one bare in-place r2c + c2r pair on an ny x nx real grid, the
// reference every Cartesian solve is compared with: median of `repeats` after one warm-up.
template <class Real = double>
double time_fftw_pair(int nx, int ny, Planner planner, int threads, int repeats = 5);

}  // namespace diskgrav
