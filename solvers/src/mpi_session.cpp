// The MPI session, collective errors, per-rank-count wisdom and the gather for output.
#include "diskgrav/mpi_session.hpp"

#include <fftw3-mpi.h>

#include <climits>
#include <set>
#include <stdexcept>
#include <string>

#include "diskgrav/error.hpp"

namespace diskgrav {

MpiSession::MpiSession(int& argc, char**& argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw std::runtime_error("MPI does not provide MPI_THREAD_FUNNELED, which FFTW's threaded MPI transforms need");
  }
  // FFTW's order: threads first, so that fftw_mpi_init installs its solvers into a threaded planner.
  fftw_init_threads();
  fftw_mpi_init();
}

MpiSession::~MpiSession() {
  fftw_mpi_cleanup();
  MPI_Finalize();
}

int mpi_rank(MPI_Comm comm) {
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}

int mpi_size(MPI_Comm comm) {
  int s = 1;
  MPI_Comm_size(comm, &s);
  return s;
}

int ranks_on_node(MPI_Comm comm) {
  MPI_Comm node;
  MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  const int n = mpi_size(node);
  MPI_Comm_free(&node);
  return n;
}

void collectively(MPI_Comm comm, const std::function<void()>& body) {
  int kind = 0;  // 0 none, 1 InputError, 2 SolveError, 3 other, 4 EnvironmentError
  std::string message;
  try {
    body();
  } catch (const InputError& e) {
    kind = 1, message = e.what();
  } catch (const SolveError& e) {
    kind = 2, message = e.what();
  } catch (const EnvironmentError& e) {
    kind = 4, message = e.what();
  } catch (const std::exception& e) {
    kind = 3, message = e.what();
  }
  const int size = mpi_size(comm);
  int mine = kind ? mpi_rank(comm) : size, first = size;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
  if (first == size) return;
  int header[2] = {kind, static_cast<int>(message.size())};
  MPI_Bcast(header, 2, MPI_INT, first, comm);
  message.resize(static_cast<std::size_t>(header[1]));
  MPI_Bcast(message.data(), header[1], MPI_CHAR, first, comm);
  if (header[0] == 1) throw InputError(message);
  if (header[0] == 2) throw SolveError(message);
  if (header[0] == 4) throw EnvironmentError(message);
  throw std::runtime_error(message);
}

std::filesystem::path mpi_wisdom_path(MPI_Comm comm) {
  return Fftw::wisdom_path().string() + ".mpi" + std::to_string(mpi_size(comm));
}

void load_mpi_wisdom(MPI_Comm comm) {
  static std::set<int> loaded;  // rank counts whose wisdom this process already has
  const int size = mpi_size(comm);
  if (loaded.count(size)) return;
  loaded.insert(size);
  if (mpi_rank(comm) == 0) {
    const auto path = mpi_wisdom_path(comm);
    if (std::filesystem::exists(path)) fftw_import_wisdom_from_filename(path.c_str());
  }
  fftw_mpi_broadcast_wisdom(comm);
}

void save_mpi_wisdom(MPI_Comm comm, Planner planner) {
  if (planner == Planner::estimate) return;  // the same rule on every rank, so the gather is collective
  fftw_mpi_gather_wisdom(comm);
  if (mpi_rank(comm) == 0) Fftw::save_wisdom(planner, mpi_wisdom_path(comm));
}

std::vector<double> gather_to_root(MPI_Comm comm, std::span<const double> local, int root) {
  const int size = mpi_size(comm);
  if (local.size() > static_cast<std::size_t>(INT_MAX))
    throw InputError("a rank's piece of " + std::to_string(local.size()) + " values exceeds what MPI counts (2^31 - 1)");
  const int count = static_cast<int>(local.size());
  std::vector<int> counts(size), displs(size);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, root, comm);
  long long total = 0;
  for (int r = 0; r < size; ++r) {
    displs[r] = static_cast<int>(total);
    total += counts[r];
  }
  int too_big = total > INT_MAX;
  MPI_Bcast(&too_big, 1, MPI_INT, root, comm);
  if (too_big) throw InputError("the gathered field exceeds 2^31 - 1 values, the most MPI_Gatherv counts");
  std::vector<double> all(mpi_rank(comm) == root ? static_cast<std::size_t>(total) : 0);
  MPI_Gatherv(local.data(), count, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, root, comm);
  return all;
}

std::vector<double> gather_to_all(MPI_Comm comm, std::span<const double> local) {
  std::vector<double> all = gather_to_root(comm, local, 0);
  unsigned long long n = all.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, comm);
  all.resize(n);
  MPI_Bcast(all.data(), static_cast<int>(n), MPI_DOUBLE, 0, comm);
  return all;
}

}  // namespace diskgrav
