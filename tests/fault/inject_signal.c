// LD_PRELOAD shim of the fault suite (fault.sh): the first write(2) to a file whose name contains
// $MVR_FAULT_MATCH (e.g. ".png.tmp") writes half its bytes, then the process sends itself
// $MVR_FAULT_SIGNAL (a number): a signal exactly in the middle of a write, which polling from outside
// cannot hit (the PNG is encoded in memory and written in one call).
#define _GNU_SOURCE
#include <dlfcn.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/uio.h>
#include <unistd.h>

typedef ssize_t (*write_fn)(int, const void*, size_t);
typedef ssize_t (*writev_fn)(int, const struct iovec*, int);

static int fired = 0;

// Whether this write to fd is the one to interrupt.
static int hits(int fd, size_t n) {
    const char* match = getenv("MVR_FAULT_MATCH");
    if (fired || !match || !getenv("MVR_FAULT_SIGNAL") || n < 2) return 0;
    char link[64], path[PATH_MAX];
    snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
    const ssize_t len = readlink(link, path, sizeof path - 1);
    if (len <= 0) return 0;
    path[len] = '\0';
    if (!strstr(path, match)) return 0;
    fired = 1;
    return 1;
}

ssize_t write(int fd, const void* buf, size_t n) {
    static write_fn real = NULL;
    if (!real) real = (write_fn)dlsym(RTLD_NEXT, "write");
    if (hits(fd, n)) {
        const ssize_t w = real(fd, buf, n / 2);
        kill(getpid(), atoi(getenv("MVR_FAULT_SIGNAL")));
        return w; // reached only if the signal is handled and returns
    }
    return real(fd, buf, n);
}

// libstdc++'s filebuf writes large blocks with writev.
ssize_t writev(int fd, const struct iovec* iov, int count) {
    static writev_fn real = NULL;
    if (!real) real = (writev_fn)dlsym(RTLD_NEXT, "writev");
    size_t n = 0;
    for (int i = 0; i < count; ++i) n += iov[i].iov_len;
    if (count > 0 && hits(fd, n)) {
        static write_fn realWrite = NULL;
        if (!realWrite) realWrite = (write_fn)dlsym(RTLD_NEXT, "write");
        const ssize_t w = realWrite(fd, iov[0].iov_base, iov[0].iov_len / 2 + 1);
        kill(getpid(), atoi(getenv("MVR_FAULT_SIGNAL")));
        return w;
    }
    return real(fd, iov, count);
}
