// Tests of atomic output: the temporary name, commit, and that nothing is left behind: not on an
// exception, not on SIGTERM/SIGINT/SIGHUP (the handler of temp_registry.hpp), and not after a writer
// died unhandled (the next writer removes an unlocked temporary and keeps a locked one).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdint>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "diskgrav/atomic_output.hpp"
#include "diskgrav/error.hpp"
#include "diskgrav/h5_file.hpp"
#include "diskgrav/temp_registry.hpp"
#include "io_test_support.hpp"

using diskgrav::AtomicOutput;
using diskgrav::H5File;
using diskgrav::InputError;

namespace {

// ---- atomic output --------------------------------------------------------------------------------

using Atomic = IoTest;

TEST_F(Atomic, TempFileIsHiddenBesideTheFinalName) {
  const AtomicOutput out(at("out.h5"));
  EXPECT_EQ(out.final_path(), at("out.h5"));
  EXPECT_EQ(out.temp_path(), at(".out.h5.tmp." + std::to_string(::getpid())));
  const AtomicOutput relative("out.h5");  // in the working folder; nothing is written
  EXPECT_EQ(relative.temp_path(), fs::path(".out.h5.tmp." + std::to_string(::getpid())));
}

TEST_F(Atomic, CommitPublishesTheFileAndRemovesTheTemp) {
  AtomicOutput out(at("out.h5"));
  {
    H5File file = H5File::create(out.temp_path());
    file.write("/phi", std::vector<double>{1, 2, 3}, {3});
    file.close();
  }
  EXPECT_FALSE(fs::exists(at("out.h5")));
  out.commit();
  EXPECT_EQ(entries(), std::set<std::string>{"out.h5"});
  EXPECT_EQ(H5File::open_read(at("out.h5")).read_1d("/phi"), (std::vector<double>{1, 2, 3}));
  EXPECT_THROW(out.commit(), std::logic_error);
}

TEST_F(Atomic, NoCommitLeavesNothing) {
  {
    AtomicOutput out(at("out.h5"));
    H5File file = H5File::create(out.temp_path());
    file.write("/phi", std::vector<double>{1, 2, 3}, {3});
  }
  EXPECT_EQ(entries(), std::set<std::string>{});
}

TEST_F(Atomic, ExceptionMidWriteLeavesNothing) {
  try {
    AtomicOutput out(at("out.h5"));
    H5File file = H5File::create(out.temp_path());
    file.write("/phi", std::vector<double>{1, 2, 3}, {3});
    throw std::runtime_error("interrupted");
    file.close();  // never reached
    out.commit();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "interrupted");
  }
  EXPECT_EQ(entries(), std::set<std::string>{});
}

TEST_F(Atomic, ExistingFileIsReplacedOnlyOnCommit) {
  write_text(at("table.md"), "old");
  {
    AtomicOutput out(at("table.md"));
    write_text(out.temp_path(), "abandoned");
  }
  EXPECT_EQ(read_text(at("table.md")), "old");
  AtomicOutput out(at("table.md"));
  write_text(out.temp_path(), "new");
  EXPECT_EQ(read_text(at("table.md")), "old");
  out.commit();
  EXPECT_EQ(read_text(at("table.md")), "new");
  EXPECT_EQ(entries(), std::set<std::string>{"table.md"});
}

TEST_F(Atomic, MissingFolderIsInputError) {
  const fs::path path = at("no_such_folder/out.h5");
  expect_error<InputError>([&] { AtomicOutput out(path); },
                           "cannot write " + path.string() + ": folder " +
                               at("no_such_folder").string() + " does not exist");
  write_text(at("file"), "");
  expect_error<InputError>([&] { AtomicOutput out(at("file/out.h5")); }, "is not a folder");
  expect_error<InputError>([&] { AtomicOutput out(dir_); }, "it is a folder");
}

TEST_F(Atomic, CommitWithoutWritingIsAnError) {
  {
    AtomicOutput out(at("out.h5"));  // the temporary exists, empty, from here on
    EXPECT_THROW(out.commit(), std::logic_error);
  }
  EXPECT_EQ(entries(), std::set<std::string>{});
}

TEST_F(Atomic, WriteTextAtomically) {
  write_text(at("summary.json"), "{\"old\": true}");
  diskgrav::write_text_atomically(at("summary.json"), "{\"seconds\": 1.5}\n");
  EXPECT_EQ(read_text(at("summary.json")), "{\"seconds\": 1.5}\n");
  EXPECT_EQ(entries(), std::set<std::string>{"summary.json"});
  EXPECT_THROW(diskgrav::write_text_atomically(at("no/summary.json"), "x"), InputError);
}

// ---- signals and stale temporaries ----------------------------------------------------------------

// Whether another open file description holds a lock on PATH (F_OFD_GETLK answers for any holder).
bool locked_by_someone(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  struct flock lock {};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;
  const bool locked = ::fcntl(fd, F_OFD_GETLK, &lock) == 0 && lock.l_type != F_UNLCK;
  ::close(fd);
  return locked;
}

TEST_F(Atomic, TempIsLockedWhileWrittenAndRegistered) {
  const int before = diskgrav::registered_temps();
  {
    AtomicOutput out(at("out.h5"));
    EXPECT_EQ(diskgrav::registered_temps(), before + 1);
    EXPECT_TRUE(locked_by_someone(out.temp_path()));
    H5File file = H5File::create(out.temp_path());  // HDF5 truncates the same file: the lock stays
    file.write("/phi", std::vector<double>{1, 2, 3}, {3});
    file.close();
    EXPECT_TRUE(locked_by_someone(out.temp_path()));
    out.commit();
    EXPECT_FALSE(locked_by_someone(out.final_path()));
    EXPECT_EQ(diskgrav::registered_temps(), before);
  }
  EXPECT_EQ(diskgrav::registered_temps(), before);
  EXPECT_EQ(entries(), std::set<std::string>{"out.h5"});
}

// A signal with the default action, mid-write in a child: the child dies of that signal and its
// temporary file is gone; the earlier result is untouched.
void expect_signal_cleans_up(const fs::path& final_path, int sig) {
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(ready[0]);
    AtomicOutput out(final_path);
    diskgrav::write_text_atomically(final_path.string() + ".side", "x");  // a finished write before
    const std::string half = "half-written";
    if (::write(::open(out.temp_path().c_str(), O_WRONLY), half.data(), half.size()) < 0) ::_exit(3);
    if (::write(ready[1], "r", 1) != 1) ::_exit(3);
    for (;;) ::pause();
  }
  ::close(ready[1]);
  char byte = 0;
  ASSERT_EQ(::read(ready[0], &byte, 1), 1);
  ::close(ready[0]);
  const fs::path temp = final_path.parent_path() / ("." + final_path.filename().string() + ".tmp." +
                                                    std::to_string(child));
  EXPECT_TRUE(fs::exists(temp));
  ASSERT_EQ(::kill(child, sig), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "status " << status;
  EXPECT_FALSE(fs::exists(temp));
}

TEST_F(Atomic, SigtermSigintSighupRemoveTheTemp) {
  write_text(at("out.h5"), "earlier");
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) expect_signal_cleans_up(at("out.h5"), sig);
  EXPECT_EQ(read_text(at("out.h5")), "earlier");
  EXPECT_EQ(entries(), (std::set<std::string>{"out.h5", "out.h5.side"}));
}

// SPH handles Ctrl-C itself (finish the step, save, exit 130): registering a temporary must keep a
// program's own handler and an ignored signal ignored.
void on_sigint(int) {}
TEST_F(Atomic, KeepsAProgramsOwnHandler) {
  struct sigaction own {}, ignore {}, old_int {}, old_hup {}, now {};
  own.sa_handler = on_sigint;
  ignore.sa_handler = SIG_IGN;
  ASSERT_EQ(::sigaction(SIGINT, &own, &old_int), 0);
  ASSERT_EQ(::sigaction(SIGHUP, &ignore, &old_hup), 0);
  { AtomicOutput out(at("out.h5")); }
  ::sigaction(SIGINT, nullptr, &now);
  EXPECT_EQ(now.sa_handler, &on_sigint);
  ::sigaction(SIGHUP, nullptr, &now);
  EXPECT_EQ(now.sa_handler, SIG_IGN);
  ::sigaction(SIGINT, &old_int, nullptr);
  ::sigaction(SIGHUP, &old_hup, nullptr);
}

TEST_F(Atomic, StaleTempIsRemovedLockedOneKept) {
  write_text(at(".out.h5.tmp.999999999"), "left by a killed writer");
  write_text(at(".out.h5.tmp.888888888"), "being written");
  write_text(at(".other.h5.tmp.999999999"), "another name's: not ours to judge");
  const int live = ::open(at(".out.h5.tmp.888888888").c_str(), O_RDWR | O_CLOEXEC);
  ASSERT_GE(live, 0);
  struct flock lock {};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;
  ASSERT_EQ(::fcntl(live, F_OFD_SETLK, &lock), 0);  // a live writer's lock (another description)
  {
    AtomicOutput out(at("out.h5"));
    EXPECT_FALSE(fs::exists(at(".out.h5.tmp.999999999")));
    EXPECT_TRUE(fs::exists(at(".out.h5.tmp.888888888")));
    EXPECT_TRUE(fs::exists(at(".other.h5.tmp.999999999")));
  }
  ::close(live);  // the writer dies: its temporary is stale now
  EXPECT_EQ(diskgrav::remove_stale_temps(at("out.h5")), 1);
  EXPECT_EQ(entries(), std::set<std::string>{".other.h5.tmp.999999999"});
}

// accuracy and stability reserve their output name before the run, then write it atomically.
TEST_F(Atomic, ReservedNameThenWrittenInOneProcess) {
  write_text(at("summary.json"), "old");
  {
    const AtomicOutput reserved(at("summary.json"));
    diskgrav::write_text_atomically(at("summary.json"), "new");
    EXPECT_EQ(read_text(at("summary.json")), "new");
  }
  EXPECT_EQ(read_text(at("summary.json")), "new");
  EXPECT_EQ(entries(), std::set<std::string>{"summary.json"});
}

TEST_F(Atomic, MessagesNameTheFinalFile) {
  EXPECT_EQ(diskgrav::final_name_of("run/.snapshot_0001.h5.tmp.4242"), fs::path("run/snapshot_0001.h5"));
  EXPECT_EQ(diskgrav::final_name_of(".out.h5.tmp.7"), fs::path("out.h5"));
  for (const char* kept : {"out.h5", ".out.h5", ".out.h5.tmp.", ".out.h5.tmp.12x", ".tmp.5", "a/.x.tmp.y"})
    EXPECT_EQ(diskgrav::final_name_of(kept), fs::path(kept)) << kept;
}

TEST_F(Atomic, NoRoomIsAnEnvironmentErrorWithTheReason) {
  AtomicOutput out(at("out.h5"));
  expect_error<diskgrav::EnvironmentError>([&] { out.require_space(std::uintmax_t{1} << 62); },
                                           "No space left on device");
  out.require_space(1);
}

}  // namespace
