#include "core/io/BinaryFile.h"

#include "core/Error.h"
#include "core/io/ByteOrder.h"

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace mvr::io {

std::uint64_t regularFileSize(const std::filesystem::path& p) {
    std::error_code ec;
    const auto st = std::filesystem::status(p, ec);
    if (ec || !std::filesystem::exists(st))
        throw InputError(p.string(), "file", "an existing file", "no such file");
    if (!std::filesystem::is_regular_file(st))
        throw InputError(p.string(), "file", "a regular file",
                         std::filesystem::is_directory(st) ? "a directory" : "not a regular file");
    const auto size = std::filesystem::file_size(p, ec);
    if (ec) throw InputError(p.string(), "file", "a readable file", ec.message());
    return size;
}

void readExact(const std::filesystem::path& p, std::uint64_t offset, void* dst, std::size_t count) {
    std::ifstream in(p, std::ios::binary);
    if (!in) throw InputError(p.string(), "file", "a readable file", "cannot open");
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
    out.write(static_cast<const char*>(data), std::streamsize(count));
    if (!out) throw std::runtime_error(target.string() + ": write failed (disk full or I/O error)");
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
