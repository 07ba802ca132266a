// main() of the MPI test executables: the MPI session around GoogleTest. Rank 0 prints GoogleTest's
// usual report; the other ranks print only their failures, prefixed with the rank. The exit code is
// non-zero on every rank if any rank failed, so mpirun reports the failure whichever rank saw it.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cstdio>

#include "diskgrav/mpi_session.hpp"

namespace {
class RankFailures : public ::testing::EmptyTestEventListener {
 public:
  explicit RankFailures(int rank) : rank_(rank) {}
  void OnTestPartResult(const ::testing::TestPartResult& r) override {
    if (r.failed())
      std::fprintf(stderr, "[rank %d] %s:%d: %s\n", rank_, r.file_name() ? r.file_name() : "?", r.line_number(),
                   r.summary());
  }

 private:
  int rank_;
};
}  // namespace

int main(int argc, char** argv) {
  diskgrav::MpiSession session(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  const int rank = diskgrav::mpi_rank(MPI_COMM_WORLD);
  if (rank != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
    listeners.Append(new RankFailures(rank));
  }
  int failed = RUN_ALL_TESTS() != 0, any = 0;
  MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return any;
}
