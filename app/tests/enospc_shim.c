/* An LD_PRELOAD shim for the full-disk tests (app/tests/cli_full_disk.py): write, pwrite, writev and
 * their 64-bit forms succeed for the first $DISKGRAV_ENOSPC_AFTER bytes written to regular files, then
 * fail with ENOSPC, as a full disk does (the write that crosses the limit is cut short at it).
 * Pipes and terminals (stderr) are never counted, so the program can still say why it failed. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

static _Atomic long long written;

/* How many of COUNT bytes a write to FD may put down: COUNT when not a regular file; -1 (errno
 * ENOSPC) when the limit is reached. */
static long long allowance(int fd, size_t count) {
  struct stat st;
  const char* limit_text = getenv("DISKGRAV_ENOSPC_AFTER");
  if (!limit_text || fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || count == 0) return (long long)count;
  const long long limit = atoll(limit_text);
  const long long before = atomic_fetch_add(&written, (long long)count);
  if (before >= limit) {
    atomic_fetch_sub(&written, (long long)count);
    errno = ENOSPC;
    return -1;
  }
  if (before + (long long)count > limit) {
    atomic_fetch_sub(&written, before + (long long)count - limit);
    return limit - before;
  }
  return (long long)count;
}

typedef ssize_t (*write_fn)(int, const void*, size_t);
typedef ssize_t (*pwrite_fn)(int, const void*, size_t, off_t);
typedef ssize_t (*writev_fn)(int, const struct iovec*, int);

/* The libc function NAME, looked up once. */
#define REAL(name, type) \
  static type real = NULL; \
  if (!real) real = (type)dlsym(RTLD_NEXT, name)

ssize_t write(int fd, const void* buf, size_t count) {
  REAL("write", write_fn);
  const long long n = allowance(fd, count);
  return n < 0 ? -1 : real(fd, buf, (size_t)n);
}

ssize_t pwrite(int fd, const void* buf, size_t count, off_t offset) {
  REAL("pwrite", pwrite_fn);
  const long long n = allowance(fd, count);
  return n < 0 ? -1 : real(fd, buf, (size_t)n, offset);
}

ssize_t pwrite64(int fd, const void* buf, size_t count, off_t offset) {
  REAL("pwrite64", pwrite_fn);
  const long long n = allowance(fd, count);
  return n < 0 ? -1 : real(fd, buf, (size_t)n, offset);
}

/* writev: allowed as a whole or refused, or cut to the first buffers that fit. */
ssize_t writev(int fd, const struct iovec* iov, int iovcnt) {
  REAL("writev", writev_fn);
  size_t total = 0;
  for (int i = 0; i < iovcnt; ++i) total += iov[i].iov_len;
  const long long n = allowance(fd, total);
  if (n < 0) return -1;
  if ((size_t)n == total) return real(fd, iov, iovcnt);
  const write_fn plain = (write_fn)dlsym(RTLD_NEXT, "write");
  size_t left = (size_t)n;
  ssize_t done = 0;
  for (int i = 0; i < iovcnt && left > 0; ++i) {
    const size_t part = iov[i].iov_len < left ? iov[i].iov_len : left;
    const ssize_t w = plain(fd, iov[i].iov_base, part);
    if (w < 0) return done ? done : -1;
    done += w;
    left -= (size_t)w;
  }
  return done;
}
