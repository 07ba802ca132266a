// Provenance of every result (docs/design.md "Files"): git commit, build type and flags, compiler, FFTW
// version, CPU model, threads and ranks, host and time, so a number can be traced and rerun.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace diskgrav {

class H5File;

struct Provenance {
  std::string git_commit, build_type, cxx_flags, compiler, fftw_version, hdf5_version, cpu_model,
      hostname, timestamp_utc;
  int threads = 1, ranks = 1, cores = 1;
};

Provenance collect_provenance(int threads, int ranks = 1);
nlohmann::json to_json(const Provenance& p);
// Writes every field as a root attribute ("git_commit", ..., "threads", "ranks").
void write_attributes(H5File& file, const Provenance& p);

}  // namespace diskgrav
