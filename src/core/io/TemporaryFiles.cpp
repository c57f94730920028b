#include "core/io/TemporaryFiles.h"

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <mutex>
#include <system_error>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

namespace mvr::io {

namespace {

constexpr int kSlots = 64;
constexpr std::size_t kPathMax = 4096;

// Written under the mutex, read by the handler: a slot's path is complete before `used` is set
// (release) and `used` is cleared before the path is reused.
struct Slot {
    std::atomic<bool> used{false};
    char path[kPathMax];
};
std::array<Slot, kSlots> slots;
std::mutex slotsMutex;

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void removeTemporariesAndDie(int sig) {
    for (Slot& s : slots)
        if (s.used.load(std::memory_order_acquire)) ::unlink(s.path);
    std::signal(sig, SIG_DFL);
    ::raise(sig);
}

void installHandlersOnce() {
    static std::once_flag once;
    std::call_once(once, [] {
        for (int sig : kSignals) {
            struct sigaction old {};
            if (::sigaction(sig, nullptr, &old) != 0) continue;
            if (!(old.sa_flags & SA_SIGINFO) && old.sa_handler != SIG_DFL) continue; // the host's own
            if (old.sa_flags & SA_SIGINFO) continue;
            struct sigaction sa {};
            sa.sa_handler = removeTemporariesAndDie;
            sigemptyset(&sa.sa_mask);
            sa.sa_flags = SA_RESTART;
            ::sigaction(sig, &sa, nullptr);
        }
    });
}

bool allDigits(const std::string& s) {
    if (s.empty() || s.size() > 9) return false;
    for (char c : s)
        if (c < '0' || c > '9') return false;
    return true;
}

} // namespace

TemporaryFileGuard::TemporaryFileGuard(const std::filesystem::path& p) {
    fd_ = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ >= 0) ::flock(fd_, LOCK_EX | LOCK_NB);
    const std::string abs = std::filesystem::absolute(p).string();
    if (abs.size() + 1 > kPathMax) return;
    installHandlersOnce();
    std::lock_guard<std::mutex> lock(slotsMutex);
    for (int i = 0; i < kSlots; ++i) {
        if (slots[std::size_t(i)].used.load(std::memory_order_relaxed)) continue;
        std::memcpy(slots[std::size_t(i)].path, abs.c_str(), abs.size() + 1);
        slots[std::size_t(i)].used.store(true, std::memory_order_release);
        slot_ = i;
        return;
    }
}

TemporaryFileGuard::~TemporaryFileGuard() {
    if (fd_ >= 0) ::close(fd_);
    if (slot_ < 0) return;
    std::lock_guard<std::mutex> lock(slotsMutex);
    slots[std::size_t(slot_)].used.store(false, std::memory_order_release);
}

long temporaryOwner(const std::string& name, const std::string& prefix) {
    if (name.compare(0, prefix.size(), prefix) != 0) return 0;
    const std::size_t at = name.rfind(".tmp");
    if (at == std::string::npos || at < prefix.size()) return 0;
    std::string rest = name.substr(at + 4);
    char sep = '_';
    if (!rest.empty() && rest[0] == '-') { // ".tmp-<pid>-<n>"
        rest.erase(0, 1);
        sep = '-';
    }
    const std::size_t s = rest.find(sep);
    if (s == std::string::npos || !allDigits(rest.substr(0, s)) || !allDigits(rest.substr(s + 1))) return 0;
    return std::stol(rest.substr(0, s));
}

int sweepDeadTemporaries(const std::filesystem::path& folder, const std::string& prefix) {
    int removed = 0;
    std::error_code ec;
    const std::filesystem::path dir = folder.empty() ? std::filesystem::path(".") : folder;
    for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        std::error_code fec;
        if (!it->is_regular_file(fec)) continue;
        const long pid = temporaryOwner(it->path().filename().string(), prefix);
        if (pid <= 0 || pid == long(::getpid())) continue;
        if (::kill(pid_t(pid), 0) == 0 || errno != ESRCH) continue; // alive (or not ours to ask)
        // A pid of another machine means nothing here: its writer holds the flock while it writes.
        const int fd = ::open(it->path().c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
        if (fd < 0) continue;
        const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
        ::close(fd);
        if (!free) continue;
        removed += std::filesystem::remove(it->path(), fec) ? 1 : 0;
    }
    return removed;
}

} // namespace mvr::io
