#include "core/io/AtomicFile.h"

#include <atomic>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

namespace mvr::io {

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
    static std::atomic<unsigned> counter{0};
    temp_ = target_;
    temp_ += ".tmp" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
}

AtomicFile::~AtomicFile() {
    if (!committed_) {
        if (out_.is_open()) out_.close();
        std::error_code ec;
        std::filesystem::remove(temp_, ec);
    }
}

std::ofstream& AtomicFile::stream() {
    if (!out_.is_open()) {
        out_.open(temp_, std::ios::binary | std::ios::trunc);
        if (!out_) throw std::runtime_error(target_.string() + ": cannot open for writing");
    }
    return out_;
}

void AtomicFile::commit() {
    stream().flush();
    const bool ok = bool(out_);
    out_.close();
    if (!ok) throw std::runtime_error(target_.string() + ": write failed (disk full or I/O error)");
    std::error_code ec;
    std::filesystem::rename(temp_, target_, ec);
    if (ec) throw std::runtime_error(target_.string() + ": cannot rename temporary file: " + ec.message());
    committed_ = true;
}

} // namespace mvr::io
