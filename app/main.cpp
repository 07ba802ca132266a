// diskgrav: one program, every harness a subcommand. Errors are one line on stderr and an exit code:
// 2 for bad input, 3 for a solve that cannot be trusted, 1 for an environment failure (a full disk,
// with the system's reason) and anything else (docs/reliability.md). Under mpirun every rank
// runs the command (docs/mpi.md); an error on any rank is every rank's, printed once by rank 0.
// `diskgrav --version` prints the provenance every result file carries (docs/design.md "Files").
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "diskgrav/build_info.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/provenance.hpp"
#include "world.hpp"
#ifdef DISKGRAV_HAVE_MPI
#include <mpi.h>
#endif

namespace {

// The MPI library's name and version (its first clause, e.g. "Open MPI v4.1.4") and the standard it
// implements; both may be asked before MPI_Init.
std::string mpi_version() {
#ifdef DISKGRAV_HAVE_MPI
  char library[MPI_MAX_LIBRARY_VERSION_STRING] = {};
  int length = 0, major = 0, minor = 0;
  MPI_Get_library_version(library, &length);
  MPI_Get_version(&major, &minor);
  const std::string name(library, static_cast<std::size_t>(length));
  return fmt::format("{} (MPI {}.{})", name.substr(0, name.find_first_of(",\n")), major, minor);
#else
  return "not built (DISKGRAV_MPI=OFF)";
#endif
}

// Version, commit (with -dirty for uncommitted changes), build type, compiler and flags, and the
// versions of the FFTW and HDF5 libraries loaded and of MPI: the fields of collect_provenance.
std::string version_text() {
  const diskgrav::Provenance p = diskgrav::collect_provenance(1);
  return fmt::format(
      "diskgrav {}\ncommit:   {}\nbuild:    {}, {}, flags: {}\nFFTW:     {}\nHDF5:     {}\nMPI:      {}",
      diskgrav::build_info::version(), p.git_commit, p.build_type, p.compiler, p.cxx_flags,
      p.fftw_version, p.hdf5_version, mpi_version());
}

}  // namespace

int main(int argc, char** argv) {
  diskgrav::WorldSession session(argc, argv);
  const bool print = diskgrav::world().root();
  CLI::App app{"diskgrav: speed and accuracy of self-gravity solvers for thin gas disks"};
  app.require_subcommand(1);
  app.set_version_flag("--version", version_text);
  // A usage error is one line, like every other error (CLI11's own adds a second, and exits 104-114).
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    std::string what = e.what();
    std::replace(what.begin(), what.end(), '\n', ' ');
    return fmt::format("diskgrav: error: {} (--help lists the options)\n", what);
  });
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
        // A usage error (not help, --version or a subcommand's own exit code) is bad input.
        if (parse_code != 0 && e.get_name() != "RuntimeError") parse_code = 2;
      }
    });
  } catch (const diskgrav::InputError& e) {
    if (print) std::fprintf(stderr, "diskgrav: error: %s\n", e.what());
    return 2;
  } catch (const diskgrav::SolveError& e) {
    if (print) std::fprintf(stderr, "diskgrav: solve failed: %s\n", e.what());
    return 3;
  } catch (const diskgrav::EnvironmentError& e) {
    if (print) std::fprintf(stderr, "diskgrav: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    if (print) std::fprintf(stderr, "diskgrav: error: %s\n", e.what());
    return 1;
  }
  return parse_code >= 0 ? parse_code : 0;
}
