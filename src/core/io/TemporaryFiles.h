#pragma once
// The temporary files a writer has open (AtomicFile, the index cache's staging file), so that a
// SIGINT, SIGTERM or SIGHUP removes them before the process dies, and the names a killed process
// (SIGKILL, a crash) left behind can be recognised and removed by the next one.
//
// The signal handlers are installed on the first registration, only for signals whose handler is
// still the default one (a host that handles them itself, such as a GUI, keeps its own); after
// unlinking they restore the default action and re-raise, so the process ends as it would have.
#include <filesystem>
#include <string>

namespace mvr::io {

// Made right after the temporary file is created, kept until it is renamed or removed: registers
// the path for the signal handlers and holds an flock on the file, which tells a sweeper (of this
// or another machine sharing the folder) that its writer is alive.
class TemporaryFileGuard {
public:
    explicit TemporaryFileGuard(const std::filesystem::path& p);
    ~TemporaryFileGuard(); // unregisters and unlocks (does not remove)
    TemporaryFileGuard(const TemporaryFileGuard&) = delete;
    TemporaryFileGuard& operator=(const TemporaryFileGuard&) = delete;

private:
    int slot_ = -1; // -1: the table was full (the file is then only swept at the next start)
    int fd_ = -1;   // holds the flock
};

// Removes, in `folder`, the files whose name is `<prefix>` followed by a temporary suffix that
// names a process id — ".tmp<pid>_<n>" (AtomicFile) or ".tmp-<pid>-<n>" (the index cache) — when
// that process no longer exists on this machine and no one holds the file's flock. An empty prefix matches any name. Returns how
// many were removed; never throws.
int sweepDeadTemporaries(const std::filesystem::path& folder, const std::string& prefix);

// The pid a temporary suffix of `name` names (after `prefix`), or 0 if it is not such a name.
long temporaryOwner(const std::string& name, const std::string& prefix);

} // namespace mvr::io
