// Atomic output files (docs/design.md "Files", docs/reliability.md): write to a temporary name in the
// same folder, fsync, rename over the final name. An interrupted or failed write never leaves a file
// under the final name, and leaves no temporary file either: a failed write removes it, a signal
// handler removes it on SIGTERM, SIGINT and SIGHUP (temp_registry.hpp), and what nothing can handle
// (SIGKILL, a dead rank) the next writer of the same final name removes, since a live temporary holds
// an open-file-description lock (fcntl F_OFD_SETLK; not flock, which HDF5 takes itself) and a stale
// one holds none.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

namespace diskgrav {

class AtomicOutput {
 public:
  // Checks the final name's folder (InputError if it does not exist or is not writable), removes stale
  // temporaries of the same final name (unlocked ".NAME.tmp.*", whatever their PID), then creates
  // the temporary file, locked, and registers it for the signal handler. A folder with no room for
  // even that is an EnvironmentError carrying the system's reason.
  explicit AtomicOutput(std::filesystem::path final_path);
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  // Removes the temporary file unless commit() succeeded.
  ~AtomicOutput();

  // Where to write: ".NAME.tmp.PID" beside the final file (it exists, empty, from construction on;
  // writers open it truncating, which keeps its lock).
  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& final_path() const { return final_; }
  // Throws EnvironmentError unless the folder has BYTES free (statvfs), before a write of known size.
  void require_space(std::uintmax_t bytes) const;
  // fsync the temporary file, rename it over the final name, fsync the folder. A temporary file left
  // empty is a programming error (std::logic_error: nothing was written).
  void commit();

 private:
  void create_locked_temp();
  std::filesystem::path final_, temp_;
  int fd_ = -1;    // the temporary file, holding its lock until commit() or destruction
  int slot_ = -1;  // its entry in the signal handler's table
  bool committed_ = false;
};

// Throws EnvironmentError "WHAT needs N MiB, only M MiB free in FOLDER (No space left on device)"
// when FOLDER's file system has fewer than BYTES available to this user (statvfs f_bavail).
void require_free_space(const std::filesystem::path& folder, std::uintmax_t bytes, const std::string& what);

// The final name a temporary ".NAME.tmp.PID" stands for (messages name the file the user asked for);
// any other path unchanged.
std::filesystem::path final_name_of(const std::filesystem::path& path);

// Removes every ".NAME.tmp.*" beside FINAL that no process holds a lock on (the leftovers of a killed
// writer); keeps locked ones and KEEP. Returns how many it removed.
int remove_stale_temps(const std::filesystem::path& final_path, const std::filesystem::path& keep = {});

// Writes text to PATH atomically (its size checked against the free space first).
void write_text_atomically(const std::filesystem::path& path, const std::string& text);
// The same into an output made earlier (a command that checks its outputs before a long run keeps
// them: a second AtomicOutput of the same name in one process could not take the temporary's lock).
void write_text_atomically(AtomicOutput& out, const std::string& text);

}  // namespace diskgrav
