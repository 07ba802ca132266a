// The temporary-path table and the signal handler that unlinks its entries, then re-raises the
// signal with its default action, so the exit status still says which signal ended the run.
#include "diskgrav/temp_registry.hpp"

#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace diskgrav {

namespace {

// A slot is free (0), being filled or emptied (1), or holds a path the handler may unlink (2). The
// path is written only while the state is 1, so the handler never reads a half-written path.
struct Slot {
  std::atomic<int> state{0};
  char path[PATH_MAX];
};
Slot slots[kTempSlots];
static_assert(std::atomic<int>::is_always_lock_free, "the handler reads the slot states lock-free");

constexpr int kSignals[] = {SIGTERM, SIGINT, SIGHUP};

// Async-signal-safe: atomic loads, unlink(2), raise(3). SA_RESETHAND has already restored the default
// action and SA_NODEFER leaves the signal unblocked, so raise() ends the process as the signal would.
extern "C" void unlink_temps_and_reraise(int sig) {
  const int saved = errno;
  for (Slot& s : slots)
    if (s.state.load(std::memory_order_acquire) == 2) ::unlink(s.path);
  errno = saved;
  ::raise(sig);
}

// Installs the handler where the action is the default one (not where the program ignores the signal
// or handles it itself). Called on every registration: a program may have restored the default since.
void install_handlers() {
  for (int sig : kSignals) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0) continue;
    if ((old.sa_flags & SA_SIGINFO) || old.sa_handler != SIG_DFL) continue;
    struct sigaction act {};
    act.sa_handler = unlink_temps_and_reraise;
    sigemptyset(&act.sa_mask);
    act.sa_flags = SA_RESETHAND | SA_NODEFER;
    ::sigaction(sig, &act, nullptr);
  }
}

}  // namespace

int register_temp(const std::filesystem::path& path) {
  const std::string text = std::filesystem::absolute(path).string();
  if (text.size() >= PATH_MAX) throw std::logic_error("temporary path too long: " + text);
  for (int n = 0; n < kTempSlots; ++n) {
    int expected = 0;
    if (!slots[n].state.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) continue;
    std::memcpy(slots[n].path, text.c_str(), text.size() + 1);
    slots[n].state.store(2, std::memory_order_release);
    install_handlers();
    return n;
  }
  throw std::logic_error("more than " + std::to_string(kTempSlots) + " temporary files open at once");
}

void unregister_temp(int slot) {
  if (slot >= 0 && slot < kTempSlots) slots[slot].state.store(0, std::memory_order_release);
}

int registered_temps() {
  int count = 0;
  for (const Slot& s : slots) count += s.state.load(std::memory_order_acquire) == 2;
  return count;
}

int registrations(const std::filesystem::path& path) {
  const std::string text = std::filesystem::absolute(path).string();
  int count = 0;
  for (const Slot& s : slots) count += s.state.load(std::memory_order_acquire) == 2 && text == s.path;
  return count;
}

}  // namespace diskgrav
