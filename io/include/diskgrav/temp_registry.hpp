// The temporary files being written, for a signal handler (docs/reliability.md "Signals"): a fixed
// table of paths, filled before a write begins and emptied after its rename, that a handler of SIGTERM,
// SIGINT and SIGHUP reads with async-signal-safe calls only (unlink, raise) before the default action.
#pragma once
#include <filesystem>

namespace diskgrav {

// Slots in the table: more temporary files than this open at once is a programming error.
inline constexpr int kTempSlots = 16;

// Records PATH (absolute, so a handler's unlink does not depend on the working folder) and installs the
// handler on each of SIGTERM, SIGINT, SIGHUP whose action is still the default one: a program that
// handles a signal itself (SPH's Ctrl-C finishes its step and saves) keeps its handler. Returns the
// slot; throws std::logic_error when every slot is taken or the path is too long for one.
int register_temp(const std::filesystem::path& path);
// Empties the slot (after the rename, or after the file was removed).
void unregister_temp(int slot);
// The registered paths' count (for tests).
int registered_temps();
// How many slots hold PATH (as register_temp records it): 2 or more when this process has two writers
// of one final name at once (a command that reserves its output name before a long run, then writes
// it with write_text_atomically).
int registrations(const std::filesystem::path& path);

}  // namespace diskgrav
