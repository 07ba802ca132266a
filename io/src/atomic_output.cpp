// AtomicOutput: write beside the final name, fsync, rename over it, fsync the folder (docs/design.md
// "Files"): an interrupted run leaves the old file or the complete new one, never a truncated one.
#include "diskgrav/atomic_output.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "diskgrav/error.hpp"

namespace diskgrav {

namespace {

// The folder a path lives in, as something open() and access() accept ("out.h5" lives in ".").
std::filesystem::path folder_of(const std::filesystem::path& path) {
  return path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
}

// fsync of a file or folder opened read-only (Linux syncs data regardless of the open mode).
// Returns 0 or the errno of the failed step.
int fsync_path(const std::filesystem::path& path, int flags) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | flags);
  if (fd < 0) return errno;
  const int synced = ::fsync(fd) == 0 ? 0 : errno;
  const int closed = ::close(fd) == 0 ? 0 : errno;
  return synced ? synced : closed;
}

}  // namespace

AtomicOutput::AtomicOutput(std::filesystem::path final_path) : final_(std::move(final_path)) {
  const std::string cannot = "cannot write " + final_.string() + ": ";
  if (!final_.has_filename()) throw InputError(cannot + "not a file name");
  const std::filesystem::path folder = folder_of(final_);
  std::error_code ec;
  if (!std::filesystem::exists(folder, ec))
    throw InputError(cannot + "folder " + folder.string() + " does not exist");
  if (!std::filesystem::is_directory(folder, ec))
    throw InputError(cannot + folder.string() + " is not a folder");
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    throw InputError(cannot + "folder " + folder.string() + " is not writable");
  if (std::filesystem::is_directory(final_, ec)) throw InputError(cannot + "it is a folder");

  // Same folder, so rename() is atomic (one file system); the PID keeps concurrent runs apart, and
  // the leading dot keeps the half-written file out of plain `ls` and shell globs.
  std::string temp_name = ".";  // appended in steps: GCC 12 -O3 misreports "." + string (-Wrestrict)
  temp_name += final_.filename().string();
  temp_name += ".tmp." + std::to_string(::getpid());
  temp_ = final_.parent_path() / temp_name;
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) {
    std::error_code ec;  // quiet: nothing may have been written, and a destructor cannot report
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicOutput::commit() {
  const std::string cannot = "cannot write " + final_.string() + ": ";
  if (committed_) throw std::logic_error(cannot + "commit() called twice");

  // The data must be on disk before the rename makes it visible under the final name; otherwise a
  // crash could leave the final name pointing at an empty or partial file.
  if (const int err = fsync_path(temp_, 0)) {
    if (err == ENOENT) throw std::logic_error(cannot + "nothing was written to " + temp_.string());
    throw std::runtime_error(cannot + "fsync of " + temp_.string() + " failed (" +
                             std::strerror(err) + ")");
  }
  if (std::rename(temp_.c_str(), final_.c_str()) != 0)
    throw std::runtime_error(cannot + "rename from " + temp_.string() + " failed (" +
                             std::strerror(errno) + ")");
  committed_ = true;

  // The rename itself lives in the folder's entries: sync them too so it survives a power cut.
  // Some file systems cannot fsync a folder (EINVAL); the rename is then as durable as they allow.
  const int err = fsync_path(folder_of(final_), O_DIRECTORY);
  if (err && err != EINVAL)
    throw std::runtime_error(cannot + "fsync of folder " + folder_of(final_).string() + " failed (" +
                             std::strerror(err) + ")");
}

void write_text_atomically(const std::filesystem::path& path, const std::string& text) {
  AtomicOutput out(path);
  std::ofstream file(out.temp_path(), std::ios::binary | std::ios::trunc);
  file.write(text.data(), static_cast<std::streamsize>(text.size()));
  file.close();  // flushes: a full disk shows up here, not after the rename
  if (!file) throw std::runtime_error("cannot write " + path.string() + ": write failed");
  out.commit();
}

}  // namespace diskgrav
