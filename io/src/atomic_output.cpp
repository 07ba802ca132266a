// AtomicOutput: write beside the final name, fsync, rename over it, fsync the folder (docs/design.md
// "Files"): an interrupted run leaves the old file or the complete new one, never a truncated one, and
// no temporary file (docs/reliability.md).
#include "diskgrav/atomic_output.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "diskgrav/error.hpp"
#include "diskgrav/temp_registry.hpp"

namespace diskgrav {

namespace {

// The folder a path lives in, as something open() and access() accept ("out.h5" lives in ".").
std::filesystem::path folder_of(const std::filesystem::path& path) {
  return path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
}

// fsync of a folder opened read-only (Linux syncs data regardless of the open mode).
// Returns 0 or the errno of the failed step.
int fsync_folder(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_DIRECTORY);
  if (fd < 0) return errno;
  const int synced = ::fsync(fd) == 0 ? 0 : errno;
  const int closed = ::close(fd) == 0 ? 0 : errno;
  return synced ? synced : closed;
}

// An exclusive lock on the whole file, owned by the open file description: it lasts while FD (or a dup)
// is open, in this process or a child, and is independent of the flock HDF5 takes. Returns 0 or errno
// (EAGAIN/EACCES: another description holds it).
int try_lock(int fd) {
  struct flock lock {};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;  // l_start = l_len = 0: the whole file, however long it grows
  return ::fcntl(fd, F_OFD_SETLK, &lock) == 0 ? 0 : errno;
}

// Whether PATH still names the file open as FD (a stale-temporary sweep may have removed it).
bool names_same_file(const std::filesystem::path& path, int fd) {
  struct stat at_path {}, open_file {};
  return ::lstat(path.c_str(), &at_path) == 0 && ::fstat(fd, &open_file) == 0 &&
         at_path.st_dev == open_file.st_dev && at_path.st_ino == open_file.st_ino;
}

// "3.2 MiB and 1.7 MiB", or the exact bytes where the two look alike at that precision.
std::pair<std::string, std::string> sizes(std::uintmax_t a, std::uintmax_t b) {
  const auto mib = [](std::uintmax_t n) { return fmt::format("{:.1f} MiB", static_cast<double>(n) / (1 << 20)); };
  if (mib(a) != mib(b)) return {mib(a), mib(b)};
  return {fmt::format("{} bytes", a), fmt::format("{} bytes", b)};
}

}  // namespace

void require_free_space(const std::filesystem::path& folder, std::uintmax_t bytes, const std::string& what) {
  struct statvfs fs {};
  if (::statvfs(folder.c_str(), &fs) != 0) return;  // unknown: the write itself will tell
  const std::uintmax_t free_bytes = static_cast<std::uintmax_t>(fs.f_bavail) * fs.f_frsize;
  if (free_bytes < bytes) {
    const auto [needed, available] = sizes(bytes, free_bytes);
    throw EnvironmentError(fmt::format("{} needs {}, only {} free in {} ({})", what, needed, available,
                                       folder.string(), std::strerror(ENOSPC)));
  }
}

std::filesystem::path final_name_of(const std::filesystem::path& path) {
  const std::string name = path.filename().string();
  const std::size_t tmp = name.rfind(".tmp.");
  if (!name.starts_with('.') || tmp == std::string::npos || tmp < 2 || tmp + 5 == name.size() ||
      name.find_first_not_of("0123456789", tmp + 5) != std::string::npos)
    return path;
  return path.parent_path() / name.substr(1, tmp - 1);
}

int remove_stale_temps(const std::filesystem::path& final_path, const std::filesystem::path& keep) {
  std::string prefix = ".";  // in steps, as in the constructor (GCC 12 -Wrestrict)
  prefix += final_path.filename().string();
  prefix += ".tmp.";
  std::error_code ec;
  int removed = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder_of(final_path), ec)) {
    const std::filesystem::path path = entry.path();
    if (!path.filename().string().starts_with(prefix) || path.filename() == keep.filename()) continue;
    const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
    if (fd < 0) continue;  // not ours to judge (a folder, a link, unreadable)
    struct stat st {};
    // Holding its lock now, we know its writer is gone; a writer that lost this race sees its name
    // removed and creates its temporary again (create_locked_temp).
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && try_lock(fd) == 0 && names_same_file(path, fd) &&
        ::unlink(path.c_str()) == 0)
      ++removed;
    ::close(fd);
  }
  return removed;
}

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
  remove_stale_temps(final_, temp_);
  slot_ = register_temp(temp_);  // before the file exists: a signal from here on removes it
  try {
    create_locked_temp();
  } catch (...) {
    unregister_temp(slot_);
    throw;
  }
}

void AtomicOutput::create_locked_temp() {
  const std::string cannot = "cannot write " + final_.string() + ": ";
  for (int attempt = 0; attempt < 3; ++attempt) {
    fd_ = ::open(temp_.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd_ < 0)
      throw EnvironmentError(cannot + "cannot create " + temp_.string() + " (" + std::strerror(errno) + ")");
    // Another writer of this process holds the same temporary (a command reserved the name before
    // its run, then writes it): its lock already marks the file live, and would refuse ours.
    if (registrations(temp_) > 1) return;
    const int err = try_lock(fd_);
    // A file system without OFD locks still writes atomically; only the stale sweep cannot judge it.
    if (err == EINVAL || err == ENOLCK || err == ENOSYS) return;
    if (err == 0 && names_same_file(temp_, fd_)) return;
    ::close(fd_);  // locked by a sweep that is removing it, or already removed: create it again
    fd_ = -1;
  }
  throw EnvironmentError(cannot + "cannot lock " + temp_.string());
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) ::unlink(temp_.c_str());  // quiet: a destructor cannot report
  unregister_temp(slot_);
  if (fd_ >= 0) ::close(fd_);
}

void AtomicOutput::require_space(std::uintmax_t bytes) const {
  require_free_space(folder_of(final_), bytes, "cannot write " + final_.string() + ": it");
}

void AtomicOutput::commit() {
  const std::string cannot = "cannot write " + final_.string() + ": ";
  if (committed_) throw std::logic_error(cannot + "commit() called twice");
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || st.st_size == 0 || !names_same_file(temp_, fd_))
    throw std::logic_error(cannot + "nothing was written to " + temp_.string());

  // The data must be on disk before the rename makes it visible under the final name; otherwise a
  // crash could leave the final name pointing at an empty or partial file. Our descriptor is the
  // writer's file (same inode), so its fsync flushes what the writer wrote.
  if (::fsync(fd_) != 0)
    throw EnvironmentError(cannot + "fsync of " + temp_.string() + " failed (" + std::strerror(errno) + ")");
  if (std::rename(temp_.c_str(), final_.c_str()) != 0)
    throw EnvironmentError(cannot + "rename from " + temp_.string() + " failed (" + std::strerror(errno) + ")");
  committed_ = true;
  unregister_temp(slot_);
  slot_ = -1;
  ::close(std::exchange(fd_, -1));  // releases the lock: the file now has its final name

  // The rename itself lives in the folder's entries: sync them too so it survives a power cut.
  // Some file systems cannot fsync a folder (EINVAL); the rename is then as durable as they allow.
  const int err = fsync_folder(folder_of(final_));
  if (err && err != EINVAL)
    throw EnvironmentError(cannot + "fsync of folder " + folder_of(final_).string() + " failed (" +
                           std::strerror(err) + ")");
}

void write_text_atomically(AtomicOutput& out, const std::string& text) {
  out.require_space(text.size());
  std::ofstream file(out.temp_path(), std::ios::binary | std::ios::trunc);
  errno = 0;
  file.write(text.data(), static_cast<std::streamsize>(text.size()));
  file.close();  // flushes: a full disk shows up here, not after the rename
  if (!file)
    throw EnvironmentError("cannot write " + out.final_path().string() + ": write failed (" +
                           std::strerror(errno ? errno : EIO) + ")");
  out.commit();
}

void write_text_atomically(const std::filesystem::path& path, const std::string& text) {
  AtomicOutput out(path);
  write_text_atomically(out, text);
}

}  // namespace diskgrav
