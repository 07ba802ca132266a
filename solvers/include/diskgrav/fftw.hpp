// The one thin FFTW layer both solvers share: aligned buffers that free themselves, RAII plans, the
// planner flag by name, threads, and wisdom saved and reloaded across runs (DESIGN.md "Performance").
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

// "estimate", "measure", "patient", "exhaustive", "wisdom-only"; throws InputError otherwise.
Planner parse_planner(std::string_view name);
std::string_view planner_name(Planner p);
unsigned planner_flags(Planner p);

// Memory from fftw_malloc (SIMD-aligned), zero-initialised, freed by the destructor.
class FftwBuffer {
 public:
  FftwBuffer() = default;
  explicit FftwBuffer(std::size_t count);
  double* data() const { return data_.get(); }
  std::size_t size() const { return size_; }
  std::span<double> span() const { return {data_.get(), size_}; }
  fftw_complex* complex() const { return reinterpret_cast<fftw_complex*>(data_.get()); }

 private:
  struct Free {
    void operator()(double* p) const { fftw_free(p); }
  };
  std::unique_ptr<double, Free> data_;
  std::size_t size_ = 0;
};

// An FFTW plan destroyed with its owner.
class FftwPlan {
 public:
  FftwPlan() = default;
  explicit FftwPlan(fftw_plan p) : plan_(p) {}
  void execute() const { fftw_execute(plan_.get()); }
  // The new-array execute functions, for plans made on other buffers of the same layout.
  void execute_r2c(double* in, fftw_complex* out) const { fftw_execute_dft_r2c(plan_.get(), in, out); }
  void execute_c2r(fftw_complex* in, double* out) const { fftw_execute_dft_c2r(plan_.get(), in, out); }
  void execute_dft(fftw_complex* in, fftw_complex* out) const { fftw_execute_dft(plan_.get(), in, out); }
  explicit operator bool() const { return plan_ != nullptr; }
  // The plan itself, for the execute functions of FFTW's MPI interface.
  fftw_plan get() const { return plan_.get(); }

 private:
  struct Destroy {
    void operator()(fftw_plan p) const { fftw_destroy_plan(p); }
  };
  std::unique_ptr<std::remove_pointer_t<fftw_plan>, Destroy> plan_;
};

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

  static int resolve_threads(int threads);  // 0 -> number of cores
  // $DISKGRAV_WISDOM, else $XDG_CACHE_HOME/diskgrav/fftw.wisdom, else ~/.cache/diskgrav/fftw.wisdom.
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
double time_fftw_pair(int nx, int ny, Planner planner, int threads, int repeats = 5);

}  // namespace diskgrav
