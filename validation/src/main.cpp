// diskgrav: one program, every harness a subcommand. Errors are one line on stderr and an exit code:
// 2 for bad input, 3 for a solve that cannot be trusted, 1 for anything else.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "diskgrav/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"diskgrav: speed and accuracy of self-gravity solvers for thin gas disks"};
  app.require_subcommand(1);
  diskgrav::add_potential_command(app);
  diskgrav::add_accuracy_command(app);
  diskgrav::add_stability_command(app);
  diskgrav::add_sph_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const diskgrav::InputError& e) {
    std::fprintf(stderr, "diskgrav: error: %s\n", e.what());
    return 2;
  } catch (const diskgrav::SolveError& e) {
    std::fprintf(stderr, "diskgrav: solve failed: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "diskgrav: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
