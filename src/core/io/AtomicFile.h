#pragma once
// Writes a file through a temporary sibling and renames it into place on commit(), so readers
// never see half a file and a failed write leaves nothing behind: a SIGINT/SIGTERM/SIGHUP removes
// the temporary (TemporaryFiles.h), and one a killed process left ("<name>.tmp<pid>_<n>") is
// removed by the next AtomicFile for the same target.
#include <filesystem>
#include <fstream>
#include <memory>

namespace mvr::io {

class TemporaryFileGuard;

// Throws std::runtime_error (naming the file and the reason) unless `target` can be written:
// a non-empty name, not a folder or device, in an existing folder this process may write. Callers
// that work long before writing (a render) call it first.
void checkWritableTarget(const std::filesystem::path& target);

class AtomicFile {
public:
    explicit AtomicFile(std::filesystem::path target);
    ~AtomicFile(); // removes the temporary unless committed
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    const std::filesystem::path& tempPath() const { return temp_; }
    std::ofstream& stream(); // opened in binary mode on first use
    void commit();           // closes, checks the stream, renames; throws std::runtime_error on failure

private:
    std::filesystem::path target_, temp_;
    std::ofstream out_;
    std::unique_ptr<TemporaryFileGuard> guard_; // removes the temporary on SIGINT/SIGTERM/SIGHUP
    bool committed_ = false;
};

} // namespace mvr::io
