// The FFTW layer: planner flags and names, buffers, threads, wisdom, and the bare-pair reference timing.
#include "diskgrav/fftw.hpp"

#include <fftw3.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string_view>
#include <fstream>
#include <thread>
#include <sys/mman.h>
#include <unistd.h>
#include <vector>

#include "diskgrav/error.hpp"

namespace diskgrav {

namespace {
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}
bool& wisdom_changed() {
  static bool changed = false;
  return changed;
}
std::filesystem::path single_wisdom(const std::filesystem::path& path) { return path.string() + ".single"; }
}  // namespace

std::string_view planner_name(Planner p) {
  switch (p) {
    case Planner::estimate: return "estimate";
    case Planner::measure: return "measure";
    case Planner::patient: return "patient";
    case Planner::exhaustive: return "exhaustive";
    case Planner::wisdom_only: return "wisdom-only";
  }
  return "?";
}

unsigned planner_flags(Planner p) {
  switch (p) {
    case Planner::estimate: return FFTW_ESTIMATE;
    case Planner::measure: return FFTW_MEASURE;
    case Planner::patient: return FFTW_PATIENT;
    case Planner::exhaustive: return FFTW_EXHAUSTIVE;
    case Planner::wisdom_only: return FFTW_WISDOM_ONLY;
  }
  return FFTW_ESTIMATE;
}

// Large buffers ask for transparent huge pages (Linux, THP in "madvise" mode as on Debian): the
// column pass and the strided row plans walk a padded grid at a stride of one row, 16 (nx + 1) bytes,
// so with 4 KiB pages nearly every access of a large grid misses the TLB; a 2 MiB page holds 8 rows
// even at 16384^2. The advice is given before the zero fill, which then faults in whole huge pages.
namespace {
void advise_huge_pages(void* p, std::size_t bytes) {
  constexpr std::uintptr_t huge = 2u << 20;
  const std::uintptr_t a = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t begin = (a + huge - 1) & ~(huge - 1), end = (a + bytes) & ~(huge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // advice only
}
}  // namespace

template <class Real>
BasicFftwBuffer<Real>::BasicFftwBuffer(std::size_t count)
    : data_(static_cast<Real*>(FftwApi<Real>::malloc(sizeof(Real) * std::max<std::size_t>(count, 1)))),
      size_(count) {
  if (!data_) throw InputError("out of memory allocating " + std::to_string(count * sizeof(Real)) + " bytes");
  if (count * sizeof(Real) >= (8u << 20)) advise_huge_pages(data_.get(), count * sizeof(Real));
  std::fill_n(data_.get(), count, Real(0));
}
template class BasicFftwBuffer<double>;
template class BasicFftwBuffer<float>;

Fftw::PlannerLock::PlannerLock(int threads) : lock_(planner_mutex()) {
  static const bool initialised = [] {
    fftw_init_threads();
    fftwf_init_threads();
    return true;
  }();
  (void)initialised;
  load_wisdom();
  fftw_plan_with_nthreads(resolve_threads(threads));
  fftwf_plan_with_nthreads(resolve_threads(threads));
  wisdom_changed() = true;
}

int Fftw::resolve_threads(int threads) {
  if (threads <= 0) return std::max(1, omp_get_max_threads());
  // More threads than cores cannot run faster, and tens of thousands exhaust the thread stacks (libgomp
  // crashed at 96000): cap at the cores this process may use, saying so once.
  const int cores = std::max(1, omp_get_num_procs());
  if (threads <= cores) return threads;
  static std::once_flag noted;
  std::call_once(noted, [&] {
    // Under mpirun only the first rank says it (every rank resolves the same count).
    const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
    if (!rank) rank = std::getenv("PMI_RANK");
    if (!rank || std::string_view(rank) == "0")
      std::fprintf(stderr, "diskgrav: note: %d threads requested, %d cores available: using %d\n", threads, cores,
                   cores);
  });
  return cores;
}

std::filesystem::path Fftw::wisdom_path() {
  if (const char* p = std::getenv("DISKGRAV_WISDOM"); p && *p) return p;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x)
    return std::filesystem::path(x) / "diskgrav" / "fftw.wisdom";
  if (const char* h = std::getenv("HOME"); h && *h)
    return std::filesystem::path(h) / ".cache" / "diskgrav" / "fftw.wisdom";
  return "fftw.wisdom";
}

void Fftw::load_wisdom() {
  static const bool loaded = [] {
    const auto path = wisdom_path();
    if (std::filesystem::exists(path)) fftw_import_wisdom_from_filename(path.c_str());
    if (std::filesystem::exists(single_wisdom(path))) fftwf_import_wisdom_from_filename(single_wisdom(path).c_str());
    return true;
  }();
  (void)loaded;
}

void Fftw::save_wisdom(Planner planner) { save_wisdom(planner, wisdom_path()); }

void Fftw::save_wisdom(Planner planner, const std::filesystem::path& path) {
  if (planner == Planner::estimate) return;
  std::lock_guard lock(planner_mutex());
  if (!wisdom_changed()) return;
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  // Atomic: write beside, then rename, so a concurrent reader never sees half a wisdom file.
  auto save = [&](const std::filesystem::path& to, int (*export_to)(const char*)) {
    const auto tmp = to.string() + ".tmp." + std::to_string(::getpid());
    if (export_to(tmp.c_str())) std::filesystem::rename(tmp, to, ec);
    if (ec) std::filesystem::remove(tmp, ec);
  };
  save(path, fftw_export_wisdom_to_filename);
  save(single_wisdom(path), fftwf_export_wisdom_to_filename);
  wisdom_changed() = false;
}

std::string Fftw::version() { return fftw_version; }

template <class Real>
double time_fftw_pair(int nx, int ny, Planner planner, int threads, int repeats) {
  using Api = FftwApi<Real>;
  const std::size_t nxc = static_cast<std::size_t>(nx / 2 + 1);
  BasicFftwBuffer<Real> buf(static_cast<std::size_t>(ny) * 2 * nxc);
  BasicFftwPlan<Real> r2c, c2r;
  {
    Fftw::PlannerLock lock(threads);
    r2c = BasicFftwPlan<Real>(Api::plan_r2c_2d(ny, nx, buf.data(), buf.complex(), planner_flags(planner)));
    c2r = BasicFftwPlan<Real>(Api::plan_c2r_2d(ny, nx, buf.complex(), buf.data(), planner_flags(planner)));
  }
  if (!r2c || !c2r) throw InputError("FFTW could not plan the reference pair (wisdom-only without wisdom?)");
  std::vector<double> seconds;
  for (int r = 0; r <= repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    r2c.execute();
    c2r.execute();
    const auto t1 = std::chrono::steady_clock::now();
    if (r > 0) seconds.push_back(std::chrono::duration<double>(t1 - t0).count());
  }
  std::nth_element(seconds.begin(), seconds.begin() + seconds.size() / 2, seconds.end());
  return seconds[seconds.size() / 2];
}
template double time_fftw_pair<double>(int, int, Planner, int, int);
template double time_fftw_pair<float>(int, int, Planner, int, int);

}  // namespace diskgrav
