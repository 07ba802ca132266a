// Memory queries from /proc: available memory before allocating, peak resident set for reports.
#include "diskgrav/memory.hpp"

#include <sys/resource.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "diskgrav/error.hpp"

namespace diskgrav {

namespace {
// The value in kB of the line "key: value kB" of a /proc file, in bytes.
std::size_t proc_kb(const char* file, const std::string& key) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) == 0) {
      std::istringstream s(line.substr(key.size()));
      std::size_t kb = 0;
      s >> kb;
      return kb * 1024;
    }
  }
  return 0;
}
}  // namespace

std::size_t available_memory_bytes() {
  std::size_t available = proc_kb("/proc/meminfo", "MemAvailable:");
  // An address-space limit (ulimit -v) leaves less: what it allows beyond what is mapped already.
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    const std::size_t cap = static_cast<std::size_t>(limit.rlim_cur), mapped = proc_kb("/proc/self/status", "VmSize:");
    const std::size_t left = cap > mapped ? cap - mapped : 1;  // 1, not 0: 0 reads as "unknown"
    if (available == 0 || left < available) available = left;
  }
  return available;
}
std::size_t peak_rss_bytes() { return proc_kb("/proc/self/status", "VmHWM:"); }

std::string format_bytes(std::size_t bytes) {
  char buf[32];
  const double b = static_cast<double>(bytes);
  if (b >= 1024.0 * 1024 * 1024) std::snprintf(buf, sizeof buf, "%.1f GiB", b / (1024.0 * 1024 * 1024));
  else if (b >= 1024.0 * 1024) std::snprintf(buf, sizeof buf, "%.1f MiB", b / (1024.0 * 1024));
  else std::snprintf(buf, sizeof buf, "%.0f KiB", b / 1024.0);
  return buf;
}

void require_memory(std::size_t bytes, const std::string& what) {
  const std::size_t available = available_memory_bytes();
  if (available != 0 && bytes > available)
    throw InputError(what + " needs " + format_bytes(bytes) + "; " + format_bytes(available) +
                     " available");
}

}  // namespace diskgrav
