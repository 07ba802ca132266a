// An SPH run's output folder: the earlier-run check, --replace and the folder's lock (see the header).
#include "run_folder.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "diskgrav/error.hpp"

namespace diskgrav {

namespace fs = std::filesystem;

std::vector<fs::path> run_files(const fs::path& folder) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const bool snapshot = name.starts_with("snapshot_") && name.ends_with(".h5");
    if (snapshot || name == "diagnostics.json") files.push_back(it->path());
  }
  return files;
}

void RunFolder::check(const fs::path& out, Use use) {
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    throw InputError(fmt::format("--out {} is a file, not a folder", out.string()));
  const std::size_t held = run_files(out).size();
  if (use == Use::fresh && held > 0)
    throw InputError(fmt::format("{} holds an earlier run ({} files: snapshots, diagnostics.json); give --replace "
                                 "to remove it first, or another --out", out.string(), held));
}

RunFolder::RunFolder(const fs::path& out, Use use) {
  check(out, Use::replace);  // no file where the folder goes
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw EnvironmentError(fmt::format("cannot create the output folder {}: {}", out.string(), ec.message()));
  fd_ = ::open(out.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) throw EnvironmentError(fmt::format("cannot open the output folder {}: {}", out.string(), std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw InputError(fmt::format("another diskgrav sph is writing {} (it holds the folder's lock)", out.string()));
    throw EnvironmentError(fmt::format("cannot lock the output folder {}: {}", out.string(), std::strerror(err)));
  }
  try {
    check(out, use);  // again under the lock: a run may have finished there meanwhile
    if (use == Use::replace)
      for (const fs::path& f : run_files(out)) {
        fs::remove(f, ec);
        if (ec) throw EnvironmentError(fmt::format("--replace: cannot remove {}: {}", f.string(), ec.message()));
      }
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

RunFolder::~RunFolder() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace diskgrav
