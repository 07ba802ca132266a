// The processes a `diskgrav` command runs on (docs/mpi.md): this one alone, or, when started by mpirun,
// the ranks of MPI_COMM_WORLD. Commands ask world() which, and use the helpers below so that the same
// code runs serially and distributed, and an error on one rank fails every rank with one message.
#pragma once
#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <vector>

namespace diskgrav {

struct World {
  int size = 1, rank = 0;
  bool root() const { return rank == 0; }
  bool distributed() const { return size > 1; }
};

// Started once by main before parsing: MPI (with FFTW-MPI) only when the process was launched by
// mpirun/mpiexec (Open MPI's or a PMI launcher's environment), so a plain run never touches MPI.
// Destroyed last; destroying it finalises MPI.
class WorldSession {
 public:
  WorldSession(int& argc, char**& argv);
  ~WorldSession();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

const World& world();
// Runs body on every rank; distributed, any rank's error becomes every rank's (mpi_session.hpp).
void on_every_rank(const std::function<void()>& body);
// Runs body on rank 0 only, and shares its outcome the same way (an output folder, a file write).
void on_root(const std::function<void()>& body);
// Every rank's piece of a field, concatenated in rank order on rank 0 (serial: a copy).
std::vector<double> gather_field(std::span<const double> local);
// One number from every rank, on every rank (serial: just it).
std::vector<double> all_values(double v);

}  // namespace diskgrav
