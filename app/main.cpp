// diskgrav: one program, every harness a subcommand. Errors are one line on stderr and an exit code:
// 2 for bad input, 3 for a solve that cannot be trusted, 1 for anything else. Under mpirun every rank
// runs the command (docs/mpi.md); an error on any rank is every rank's, printed once by rank 0.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <sstream>

#include "commands.hpp"
#include "diskgrav/error.hpp"
#include "world.hpp"

int main(int argc, char** argv) {
  diskgrav::WorldSession session(argc, argv);
  const bool print = diskgrav::world().root();
  CLI::App app{"diskgrav: speed and accuracy of self-gravity solvers for thin gas disks"};
  app.require_subcommand(1);
  diskgrav::add_potential_command(app);
  diskgrav::add_accuracy_command(app);
  diskgrav::add_stability_command(app);
  diskgrav::add_sph_command(app);
  int parse_code = -1;
  try {
    diskgrav::on_every_rank([&] {
      try {
        app.parse(argc, argv);
      } catch (const CLI::ParseError& e) {  // the same on every rank: help or usage printed once
        std::ostringstream quiet;
        parse_code = print ? app.exit(e) : app.exit(e, quiet, quiet);
      }
    });
  } catch (const diskgrav::InputError& e) {
    if (print) std::fprintf(stderr, "diskgrav: error: %s\n", e.what());
    return 2;
  } catch (const diskgrav::SolveError& e) {
    if (print) std::fprintf(stderr, "diskgrav: solve failed: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    if (print) std::fprintf(stderr, "diskgrav: error: %s\n", e.what());
    return 1;
  }
  return parse_code >= 0 ? parse_code : 0;
}
