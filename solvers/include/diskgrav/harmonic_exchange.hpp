// How a cylindrical solve shares its angular harmonics among the processes of a distributed run
// (docs/method.md §2.1: "harmonics are distributed over processes"; docs/mpi.md). The serial solver has no
// exchange and owns every harmonic; the MPI one is MpiHarmonicExchange (mpi_cylindrical.hpp), so this
// library itself stays free of MPI.
#pragma once
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace diskgrav {

class HarmonicExchange {
 public:
  virtual ~HarmonicExchange() = default;
  virtual int parts() const = 0;  // processes sharing the harmonics
  virtual int part() const = 0;   // this one, 0 .. parts() - 1
  // data holds one record of `width` doubles per harmonic, record m at data + m width. On entry the
  // records of the harmonics this part owns (owner[m] == part()) are valid; on return all of them are,
  // on every part. Collective.
  virtual void share(double* data, std::size_t width, const std::vector<int>& owner) = 0;
};

// The owner of each harmonic given its relative cost: at most ceil(n / parts) harmonics per part, so
// each part holds about 1/parts of the solution buffers, and within that bound the costliest harmonic
// first to the least-loaded part (longest processing time first; ties to the lower part), so m = 0,
// which costs many times a high m, shares its part with cheap ones. Deterministic: every part computes
// the same answer from the same costs.
std::vector<int> assign_harmonics(std::span<const double> cost, int parts);

}  // namespace diskgrav
