// Memory the machine can give (checked before big allocations) and the process's peak resident set.
#pragma once
#include <cstddef>
#include <string>

namespace diskgrav {

// MemAvailable from /proc/meminfo, or less under an address-space limit (ulimit -v), in bytes (0 if
// unknown).
std::size_t available_memory_bytes();
// VmHWM, the peak resident set of this process so far, in bytes.
std::size_t peak_rss_bytes();
// "3.2 GiB"
std::string format_bytes(std::size_t bytes);
// Throws InputError "WHAT needs X; Y available" when bytes exceed what is available.
void require_memory(std::size_t bytes, const std::string& what);

}  // namespace diskgrav
