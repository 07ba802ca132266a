// The output folder of one `diskgrav sph` run (docs/cli.md "sph"): a folder that holds another run is
// refused unless --replace removes that run's files first; a folder another process is writing is
// refused by an flock on the folder itself, held until this process ends (the kernel drops it on any
// exit, SIGKILL included, so a lock is never stale).
#pragma once
#include <filesystem>
#include <vector>

namespace diskgrav {

// The files of a run in `folder`: diagnostics.json and snapshot_*.h5 (none if it does not exist).
std::vector<std::filesystem::path> run_files(const std::filesystem::path& folder);

class RunFolder {
 public:
  // fresh: a new run, into a folder that holds none; replace: a new run, the folder's earlier run
  // removed first; continuing: a restart into its own folder, whose run it extends.
  enum class Use { fresh, replace, continuing };

  // The checks that need nothing written (before the scene's solver is built): `out` is no file and,
  // fresh, holds no run. InputError naming --replace.
  static void check(const std::filesystem::path& out, Use use);

  // Creates the folder, takes its lock (InputError when another process holds it), checks again under
  // the lock and, for replace, removes the earlier run's files (only those).
  RunFolder(const std::filesystem::path& out, Use use);
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace diskgrav
