// Provenance: what built and ran a result (commit, flags, libraries, machine, time), as JSON fields
// and as HDF5 root attributes.
#include "diskgrav/provenance.hpp"

#include <fftw3.h>
#include <hdf5.h>
#include <unistd.h>

#include <array>
#include <ctime>
#include <fstream>
#include <thread>

#include "diskgrav/build_info.hpp"
#include "diskgrav/h5_file.hpp"

namespace diskgrav {

namespace {

// The "model name" line of /proc/cpuinfo (x86 and most ARM servers); "unknown" where there is none.
std::string cpu_model() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (!line.starts_with("model name")) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const auto start = line.find_first_not_of(" \t", colon + 1);
    if (start != std::string::npos) return line.substr(start);
  }
  return "unknown";
}

std::string hostname() {
  std::array<char, 256> name{};
  if (::gethostname(name.data(), name.size() - 1) != 0) return "unknown";
  return name.data();
}

// ISO 8601 in UTC with a trailing Z, e.g. 2024-05-01T12:34:56Z, so times from different hosts compare.
std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::array<char, 32> text{};
  std::strftime(text.data(), text.size(), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text.data();
}

// The version of the HDF5 library actually loaded, which may differ from the headers built against.
std::string hdf5_version() {
  unsigned major = 0, minor = 0, release = 0;
  prepare_hdf5();  // first HDF5 call of a run that writes no HDF5 file
  H5get_libversion(&major, &minor, &release);
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(release);
}

}  // namespace

Provenance collect_provenance(int threads, int ranks) {
  Provenance p;
  p.git_commit = build_info::git_commit();
  p.build_type = build_info::build_type();
  p.cxx_flags = build_info::cxx_flags();
  p.compiler = build_info::compiler();
  p.fftw_version = fftw_version;  // e.g. "fftw-3.3.10-sse2-avx2", from the loaded library
  p.hdf5_version = hdf5_version();
  p.cpu_model = cpu_model();
  p.hostname = hostname();
  p.timestamp_utc = utc_now();
  p.threads = threads;
  p.ranks = ranks;
  // hardware_concurrency() may answer 0 (unknown); 0 is recorded as such rather than guessed.
  p.cores = static_cast<int>(std::thread::hardware_concurrency());
  return p;
}

nlohmann::json to_json(const Provenance& p) {
  return {{"git_commit", p.git_commit},     {"build_type", p.build_type},
          {"cxx_flags", p.cxx_flags},       {"compiler", p.compiler},
          {"fftw_version", p.fftw_version}, {"hdf5_version", p.hdf5_version},
          {"cpu_model", p.cpu_model},       {"hostname", p.hostname},
          {"timestamp_utc", p.timestamp_utc}, {"threads", p.threads},
          {"ranks", p.ranks},               {"cores", p.cores}};
}

// The JSON object is the one list of fields; the attributes follow it, so both stay in step.
void write_attributes(H5File& file, const Provenance& p) {
  const nlohmann::json fields = to_json(p);  // named: items() of a temporary would dangle
  for (const auto& [key, value] : fields.items()) {
    if (value.is_string())
      file.attribute(key, value.get<std::string>());
    else
      file.attribute(key, value.get<std::int64_t>());
  }
}

}  // namespace diskgrav
