#include "ann/IndexFile.h"

#include "ann/ContentHash.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace mvr::ann {
namespace {

constexpr char kMagic[8] = {'M', 'V', 'R', 'A', 'N', 'N', '\0', '\n'};
constexpr std::uint32_t kByteOrderTag = 0x01020304u;
constexpr std::uint32_t kMaxParamBytes = 4096;
constexpr int kBackendCount = 7;

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& why) {
    throw std::runtime_error("index file " + path.string() + ": " + why);
}

// Header fields as one byte string, so that exactly these bytes are hashed and written.
std::vector<unsigned char> encode(const IndexFileHeader& h) {
    // Fixed part + parameter bytes, laid out with memcpy into a presized buffer (vector::insert of
    // small ranges trips GCC 12's -Wstringop-overflow false positive).
    constexpr std::size_t kFixed = sizeof(kMagic) + 4 * sizeof(std::uint32_t) + sizeof(std::int32_t) +
                                   sizeof(std::int64_t) + 3 * sizeof(std::uint64_t);
    std::vector<unsigned char> out(kFixed + h.params.size());
    std::size_t at = 0;
    auto put = [&](const void* p, std::size_t bytes) {
        std::memcpy(out.data() + at, p, bytes);
        at += bytes;
    };
    const std::uint32_t backend = std::uint32_t(h.backend), paramLen = std::uint32_t(h.params.size());
    const std::int32_t d = h.d;
    const std::int64_t n = h.n;
    put(kMagic, sizeof(kMagic));
    put(&kByteOrderTag, sizeof(kByteOrderTag));
    put(&h.formatVersion, sizeof(h.formatVersion));
    put(&backend, sizeof(backend));
    put(&d, sizeof(d));
    put(&n, sizeof(n));
    put(&h.key, sizeof(h.key));
    put(&h.payloadBytes, sizeof(h.payloadBytes));
    put(&h.payloadHash, sizeof(h.payloadHash));
    put(&paramLen, sizeof(paramLen));
    if (!h.params.empty()) put(h.params.data(), h.params.size());
    return out;
}

} // namespace

std::uint64_t IndexFileHeader::headerBytes() const { return encode(*this).size() + sizeof(std::uint64_t); }

void IndexFile::writeAll(std::FILE* f, const void* data, std::size_t bytes, const std::filesystem::path& path) {
    if (bytes > 0 && std::fwrite(data, 1, bytes, f) != bytes) fail(path, "write failed (disk full?)");
}

void IndexFile::readAll(std::FILE* f, void* data, std::size_t bytes, const std::filesystem::path& path) {
    if (bytes > 0 && std::fread(data, 1, bytes, f) != bytes) fail(path, "truncated");
}

void IndexFile::writeHeader(std::FILE* f, const IndexFileHeader& h, const std::filesystem::path& path) {
    if (h.params.size() > kMaxParamBytes) fail(path, "parameter list too long");
    const std::vector<unsigned char> bytes = encode(h);
    const std::uint64_t hash = ContentHash::of(bytes.data(), bytes.size());
    writeAll(f, bytes.data(), bytes.size(), path);
    writeAll(f, &hash, sizeof(hash), path);
}

IndexFileHeader IndexFile::readHeader(std::FILE* f, const std::filesystem::path& path) {
    char magic[8];
    readAll(f, magic, sizeof(magic), path);
    if (std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) fail(path, "not an mvr index file (bad magic)");
    std::uint32_t tag = 0, version = 0, backend = 0, paramLen = 0;
    std::int32_t d = 0;
    IndexFileHeader h;
    readAll(f, &tag, sizeof(tag), path);
    if (tag != kByteOrderTag) fail(path, "written on a machine with another byte order");
    readAll(f, &version, sizeof(version), path);
    if (version != IndexFileHeader::kFormatVersion)
        fail(path, "format version " + std::to_string(version) + ", expected " +
                       std::to_string(IndexFileHeader::kFormatVersion));
    readAll(f, &backend, sizeof(backend), path);
    readAll(f, &d, sizeof(d), path);
    readAll(f, &h.n, sizeof(h.n), path);
    readAll(f, &h.key, sizeof(h.key), path);
    readAll(f, &h.payloadBytes, sizeof(h.payloadBytes), path);
    readAll(f, &h.payloadHash, sizeof(h.payloadHash), path);
    readAll(f, &paramLen, sizeof(paramLen), path);
    if (paramLen > kMaxParamBytes) fail(path, "corrupt header (parameter list length)");
    h.params.resize(paramLen);
    readAll(f, h.params.data(), paramLen, path);
    std::uint64_t storedHash = 0;
    readAll(f, &storedHash, sizeof(storedHash), path);
    h.formatVersion = version;
    h.backend = AnnBackend(backend);
    h.d = d;
    const std::vector<unsigned char> bytes = encode(h);
    if (ContentHash::of(bytes.data(), bytes.size()) != storedHash) fail(path, "corrupt header (hash mismatch)");
    // The hash guards against damage, these guard against a file crafted or written by a bug.
    if (backend >= std::uint32_t(kBackendCount)) fail(path, "unknown backend " + std::to_string(backend));
    if (d < 1 || d > 4096 || h.n < 0) fail(path, "implausible size n=" + std::to_string(h.n) + " d=" + std::to_string(d));
    // (Divided, not multiplied: n · 8 wraps for a crafted n ≥ 2⁶¹.)
    if (std::uint64_t(h.n) > h.payloadBytes / sizeof(std::int64_t)) fail(path, "payload shorter than its labels");
    return h;
}

IndexFileHeader IndexFile::peek(const std::filesystem::path& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) fail(path, "cannot open: " + std::string(std::strerror(errno)));
    try {
        IndexFileHeader h = readHeader(f, path);
        std::fclose(f);
        return h;
    } catch (...) {
        std::fclose(f);
        throw;
    }
}

std::uint64_t IndexFile::hashRange(std::FILE* f, std::uint64_t bytes, const std::filesystem::path& path) {
    ContentHash hash;
    std::vector<unsigned char> buf(std::size_t(1) << 20);
    while (bytes > 0) {
        const std::size_t chunk = std::size_t(std::min<std::uint64_t>(bytes, buf.size()));
        readAll(f, buf.data(), chunk, path);
        hash.update(buf.data(), chunk);
        bytes -= chunk;
    }
    return hash.digest();
}

void IndexFile::copyRange(std::FILE* from, std::FILE* to, std::uint64_t bytes, const std::filesystem::path& path) {
    std::vector<unsigned char> buf(std::size_t(1) << 20);
    while (bytes > 0) {
        const std::size_t chunk = std::size_t(std::min<std::uint64_t>(bytes, buf.size()));
        readAll(from, buf.data(), chunk, path);
        writeAll(to, buf.data(), chunk, path);
        bytes -= chunk;
    }
}

std::filesystem::path IndexFile::temporarySibling(const std::filesystem::path& path) {
    static std::atomic<unsigned> counter{0};
    std::filesystem::path tmp = path;
    tmp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    return tmp;
}

bool IndexFile::parseTemporary(const std::string& name, long& pid) {
    const std::size_t at = name.rfind(".tmp-");
    if (at == std::string::npos) return false;
    const std::string rest = name.substr(at + 5); // "<pid>-<n>"
    const std::size_t dash = rest.find('-');
    if (dash == std::string::npos || dash == 0 || dash + 1 == rest.size()) return false;
    for (std::size_t i = 0; i < rest.size(); ++i)
        if (i != dash && (rest[i] < '0' || rest[i] > '9')) return false;
    if (dash > 9) return false;
    pid = std::stol(rest.substr(0, dash));
    return true;
}

IndexFile::Scratch::Scratch(const std::filesystem::path& dir) {
    fd_ = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
    if (fd_ < 0) {
        const int tmpErr = errno;
        fd_ = ::memfd_create("mvr-index-scratch", MFD_CLOEXEC);
        if (fd_ < 0)
            throw std::runtime_error("no scratch file: O_TMPFILE in " + dir.string() + ": " + std::strerror(tmpErr) +
                                     "; memfd: " + std::strerror(errno));
    }
}

IndexFile::Scratch::~Scratch() {
    if (fd_ >= 0) ::close(fd_);
}

std::string IndexFile::Scratch::path() const { return "/proc/self/fd/" + std::to_string(fd_); }

} // namespace mvr::ann
