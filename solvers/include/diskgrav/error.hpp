// Error types of diskgrav: what the caller did wrong (InputError), a solve that cannot be trusted
// (SolveError), and an environment that failed under a correct run (EnvironmentError: a full disk).
// The command line maps them to one-line messages and distinct exit codes (docs/reliability.md).
#pragma once
#include <stdexcept>
#include <string>

namespace diskgrav {

// Bad input: a missing file, dataset or attribute, a wrong shape, a non-finite or negative density,
// a non-positive spacing, an unknown name, a grid too large for the memory available. Exit code 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A solve whose result cannot be trusted (non-finite output, divergence, mass outside the grid).
// Exit code 3.
struct SolveError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The machine failed a correct run: a full disk or quota, an I/O error, a failed fsync, rename or
// close. The message carries the system's reason (strerror of errno). Exit code 1.
struct EnvironmentError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace diskgrav
