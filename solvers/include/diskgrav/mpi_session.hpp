// Distributed runs (docs/mpi.md): the process-wide MPI + FFTW-MPI session in the one order FFTW's
// threaded MPI transforms require, the collective rule that turns one rank's error into the same error
// on every rank (so no rank waits forever in a collective), FFTW wisdom per rank count, and gathering
// a row-distributed field to one rank for output.
#pragma once
#include <mpi.h>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <span>
#include <vector>

#include "diskgrav/fftw.hpp"

namespace diskgrav {

// MPI_Init_thread (MPI_THREAD_FUNNELED: only the main thread calls MPI, OpenMP/FFTW threads compute),
// then fftw_init_threads, then fftw_mpi_init; the destructor undoes them in reverse (fftw_mpi_cleanup,
// MPI_Finalize). One per process, created first in main and destroyed last: every FFTW-MPI plan and
// solver must be gone before it. Throws std::runtime_error if MPI cannot give FUNNELED.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

int mpi_rank(MPI_Comm comm);
int mpi_size(MPI_Comm comm);
// Ranks of comm that share this rank's node (and so its memory). Collective.
int ranks_on_node(MPI_Comm comm);

// A duplicate of a communicator, owned (freed by the destructor, also when its owner's constructor
// throws), so a solver's messages never mix with its caller's. Collective to create.
class Communicator {
 public:
  explicit Communicator(MPI_Comm comm) { MPI_Comm_dup(comm, &comm_); }
  ~Communicator() { MPI_Comm_free(&comm_); }
  Communicator(const Communicator&) = delete;
  Communicator& operator=(const Communicator&) = delete;
  MPI_Comm get() const { return comm_; }
  int rank() const { return mpi_rank(comm_); }
  int size() const { return mpi_size(comm_); }

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
};

// Runs body on every rank of comm. If it threw on any rank, every rank throws the error of the lowest
// failing rank, with its type (InputError, SolveError, else std::runtime_error) and message; so a
// check that fails on one rank's data (a negative density in its rows) fails the whole run cleanly.
void collectively(MPI_Comm comm, const std::function<void()>& body);

// FFTW wisdom of distributed plans depends on the rank count: it lives beside Fftw::wisdom_path()
// as "<path>.mpi<K>". Rank 0 imports it and fftw_mpi_broadcast_wisdom hands it to every rank (once per
// process and rank count); after planning, fftw_mpi_gather_wisdom collects every rank's and rank 0
// saves it (Fftw::save_wisdom's rules: atomically, nothing for FFTW_ESTIMATE). Both are collective.
std::filesystem::path mpi_wisdom_path(MPI_Comm comm);
void load_mpi_wisdom(MPI_Comm comm);
void save_mpi_wisdom(MPI_Comm comm, Planner planner);

// Every rank's piece of a field, concatenated in rank order on `root` (empty elsewhere): with rows
// distributed in rank order (a slab decomposition) that is the whole field in its own layout. Counts
// travel as MPI ints, so the whole field is limited to 2^31 - 1 values (46340^2 cells); all of it is
// held by the root.
std::vector<double> gather_to_root(MPI_Comm comm, std::span<const double> local, int root = 0);
// The same on every rank (a gather to rank 0, then a broadcast of the whole).
std::vector<double> gather_to_all(MPI_Comm comm, std::span<const double> local);

}  // namespace diskgrav
