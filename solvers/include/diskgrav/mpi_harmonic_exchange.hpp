// The cylindrical solver's harmonics over the ranks of an MPI communicator (docs/mpi.md): each rank
// solves and keeps the harmonics assign_harmonics gives it; records are shared with one MPI_Allgatherv.
// Use: options.exchange = std::make_shared<MpiHarmonicExchange>(comm) before constructing the
// CylindricalSolver on every rank; its density, boundary values and in-plane result are then the whole
// plane on every rank (small beside the harmonics' 3D solutions), and every member that solves is
// collective.
#pragma once
#include <mpi.h>

#include <vector>

#include "diskgrav/harmonic_exchange.hpp"
#include "diskgrav/mpi_session.hpp"

namespace diskgrav {

class MpiHarmonicExchange final : public HarmonicExchange {
 public:
  explicit MpiHarmonicExchange(MPI_Comm comm);

  int parts() const override { return size_; }
  int part() const override { return rank_; }
  // Packs this rank's records (in m order), one MPI_Allgatherv, unpacks every rank's by the owners.
  void share(double* data, std::size_t width, const std::vector<int>& owner) override;

 private:
  Communicator comm_;
  int rank_ = 0, size_ = 1;
  std::vector<double> send_, receive_;  // grown once to the largest record set, then reused
  std::vector<int> counts_, displs_, cursor_;
};

}  // namespace diskgrav
