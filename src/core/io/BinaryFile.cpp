#include "core/io/BinaryFile.h"

#include "core/Error.h"
#include "core/io/ByteOrder.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

namespace mvr::io {

std::string errnoText(int err) { return std::strerror(err); }
std::string errnoText() { return errnoText(errno); }

std::uint64_t regularFileSize(const std::filesystem::path& p) {
    if (p.empty()) throw InputError("<empty path>", "file", "a file name", "an empty path");
    std::error_code ec;
    const auto st = std::filesystem::status(p, ec);
    // ENOENT is "no such file"; anything else (a symlink loop, a folder on the way that cannot be
    // searched, a name too long) is said as the system says it.
    if (ec && ec != std::errc::no_such_file_or_directory)
        throw InputError(p.string(), "file", "an existing file", ec.message());
    if (ec || !std::filesystem::exists(st))
        throw InputError(p.string(), "file", "an existing file", "no such file");
    if (!std::filesystem::is_regular_file(st))
        throw InputError(p.string(), "file", "a regular file",
                         std::filesystem::is_directory(st) ? "a directory"
                         : std::filesystem::is_fifo(st)    ? "a FIFO (named pipe)"
                         : std::filesystem::is_socket(st)  ? "a socket"
                         : std::filesystem::is_character_file(st) || std::filesystem::is_block_file(st) ? "a device"
                                                                                                       : "not a regular file");
    // Readable by this process (a file with no read permission must say so, not fail later in a
    // library with "no header found").
    const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
    if (fd < 0) throw InputError(p.string(), "file", "a readable file", errnoText());
    ::close(fd);
    const auto size = std::filesystem::file_size(p, ec);
    if (ec) throw InputError(p.string(), "file", "a readable file", ec.message());
    return size;
}

void readExact(const std::filesystem::path& p, std::uint64_t offset, void* dst, std::size_t count) {
    std::ifstream in(p, std::ios::binary);
    if (!in) throw InputError(p.string(), "file", "a readable file", "cannot open: " + errnoText());
    in.seekg(std::streamoff(offset));
    in.read(static_cast<char*>(dst), std::streamsize(count));
    if (!in || std::size_t(in.gcount()) != count)
        throw InputError(p.string(), "file length", std::to_string(offset + count) + " bytes or more",
                         "a shorter file (read " + std::to_string(offset + std::uint64_t(std::max<std::streamsize>(in.gcount(), 0))) +
                             " bytes)");
}

std::string readWholeFile(const std::filesystem::path& p, std::uint64_t maxBytes) {
    const std::uint64_t size = regularFileSize(p);
    if (size > maxBytes)
        throw InputError(p.string(), "file length", "at most " + std::to_string(maxBytes) + " bytes",
                         std::to_string(size) + " bytes");
    std::string s(std::size_t(size), '\0');
    if (size) readExact(p, 0, s.data(), s.size());
    return s;
}

void writeBytes(AtomicFile& f, const void* data, std::size_t count, const std::filesystem::path& target) {
    auto& out = f.stream();
    errno = 0;
    out.write(static_cast<const char*>(data), std::streamsize(count));
    if (!out)
        throw std::runtime_error(target.string() + ": write failed (" +
                                 (errno ? errnoText() : std::string("disk full or I/O error")) + ")");
}

void writeFloat32LE(AtomicFile& f, const float* data, std::size_t count, const std::filesystem::path& target) {
    if constexpr (!kHostBigEndian) {
        writeBytes(f, data, count * sizeof(float), target);
    } else {
        constexpr std::size_t kChunk = 1 << 16;
        std::vector<float> buf;
        for (std::size_t i = 0; i < count; i += kChunk) {
            const std::size_t n = std::min(kChunk, count - i);
            buf.resize(n);
            copyToHost(buf.data(), data + i, sizeof(float), n, /*storedBigEndian=*/false);
            writeBytes(f, buf.data(), n * sizeof(float), target);
        }
    }
}

} // namespace mvr::io
