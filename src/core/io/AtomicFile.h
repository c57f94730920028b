#pragma once
// Writes a file through a temporary sibling and renames it into place on commit(), so readers
// never see half a file and a failed write leaves nothing behind.
#include <filesystem>
#include <fstream>

namespace mvr::io {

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
    bool committed_ = false;
};

} // namespace mvr::io
