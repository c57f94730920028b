#include "core/io/AtomicFile.h"

#include "core/io/TemporaryFiles.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

namespace mvr::io {

void checkWritableTarget(const std::filesystem::path& target) {
    if (target.empty()) throw std::runtime_error("<empty path>: an output file name is needed, got an empty path");
    std::error_code ec;
    const auto st = std::filesystem::status(target, ec);
    if (!ec && std::filesystem::is_directory(st))
        throw std::runtime_error(target.string() + ": is a directory (an output file name is needed)");
    if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
        throw std::runtime_error(target.string() + ": not a regular file (it would be replaced)");
    const std::filesystem::path dir = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
    const auto ds = std::filesystem::status(dir, ec);
    if (ec || !std::filesystem::exists(ds))
        throw std::runtime_error(target.string() + ": folder " + dir.string() + " does not exist" +
                                 (ec && ec != std::errc::no_such_file_or_directory ? " (" + ec.message() + ")" : std::string()));
    if (!std::filesystem::is_directory(ds)) throw std::runtime_error(target.string() + ": " + dir.string() + " is not a folder");
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
        throw std::runtime_error(target.string() + ": folder " + dir.string() + " is not writable: " + std::strerror(errno));
}

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
    if (target_.empty()) throw std::runtime_error("<empty path>: an output file name is needed, got an empty path");
    static std::atomic<unsigned> counter{0};
    // A temporary of this target that a killed writer left behind goes first.
    sweepDeadTemporaries(target_.parent_path(), target_.filename().string());
    temp_ = target_;
    temp_ += ".tmp" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
}

AtomicFile::~AtomicFile() {
    if (!committed_) {
        if (out_.is_open()) out_.close();
        std::error_code ec;
        std::filesystem::remove(temp_, ec);
    }
    guard_.reset();
}

std::ofstream& AtomicFile::stream() {
    if (!out_.is_open()) {
        out_.open(temp_, std::ios::binary | std::ios::trunc);
        if (!out_) {
            const int err = errno;
            checkWritableTarget(target_); // names the cause when it is the target itself
            throw std::runtime_error(target_.string() + ": cannot open " + temp_.filename().string() + " for writing: " +
                                     std::strerror(err));
        }
        guard_ = std::make_unique<TemporaryFileGuard>(temp_);
    }
    return out_;
}

void AtomicFile::commit() {
    errno = 0;
    stream().flush();
    const bool flushed = bool(out_);
    const int flushErr = errno;
    out_.close();
    const bool ok = flushed && bool(out_);
    const int err = flushErr ? flushErr : errno;
    if (!ok)
        throw std::runtime_error(target_.string() + ": write failed (" +
                                 (err ? std::string(std::strerror(err)) : std::string("disk full or I/O error")) + ")");
    std::error_code ec;
    std::filesystem::rename(temp_, target_, ec);
    if (ec && std::filesystem::is_directory(target_)) {
        std::filesystem::remove(temp_, ec);
        throw std::runtime_error(target_.string() + ": is a directory (an output file name is needed)");
    }
    if (ec) throw std::runtime_error(target_.string() + ": cannot rename temporary file: " + ec.message());
    committed_ = true;
    guard_.reset();
}

} // namespace mvr::io
