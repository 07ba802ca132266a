// One process or the ranks of MPI_COMM_WORLD, for the commands (see the header).
#include "world.hpp"

#include <cstdlib>

#ifdef DISKGRAV_HAVE_MPI
#include <optional>

#include "diskgrav/mpi_session.hpp"
#endif

namespace diskgrav {

namespace {
World& current() {
  static World w;
  return w;
}
// Launchers leave these in every rank's environment; a plain run has none of them.
bool launched_by_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}
}  // namespace

struct WorldSession::Impl {
#ifdef DISKGRAV_HAVE_MPI
  std::optional<MpiSession> mpi;
#endif
};

WorldSession::WorldSession(int& argc, char**& argv) : impl_(std::make_unique<Impl>()) {
#ifdef DISKGRAV_HAVE_MPI
  if (launched_by_mpirun()) {
    impl_->mpi.emplace(argc, argv);
    current() = {mpi_size(MPI_COMM_WORLD), mpi_rank(MPI_COMM_WORLD)};
  }
#else
  (void)argc, (void)argv, (void)launched_by_mpirun;
#endif
}

WorldSession::~WorldSession() = default;

const World& world() { return current(); }

void on_every_rank(const std::function<void()>& body) {
#ifdef DISKGRAV_HAVE_MPI
  if (world().distributed()) return collectively(MPI_COMM_WORLD, body);
#endif
  body();
}

void on_root(const std::function<void()>& body) {
  on_every_rank([&] {
    if (world().root()) body();
  });
}

std::vector<double> gather_field(std::span<const double> local) {
#ifdef DISKGRAV_HAVE_MPI
  if (world().distributed()) return gather_to_root(MPI_COMM_WORLD, local);
#endif
  return {local.begin(), local.end()};
}

std::vector<double> all_values(double v) {
  std::vector<double> all(world().size, v);
#ifdef DISKGRAV_HAVE_MPI
  if (world().distributed()) MPI_Allgather(&v, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, MPI_COMM_WORLD);
#endif
  return all;
}

}  // namespace diskgrav
