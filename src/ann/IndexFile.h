#pragma once
// The container format of saved indexes (one file per index):
//
//   "MVRANN\0\n"  magic (8 bytes)
//   u32 0x01020304 byte-order tag (files are native little-endian; a foreign file is rejected)
//   u32 format version, u32 backend, i32 d, i64 n, u64 cache key, u64 payload bytes, u64 payload hash
//   u32 length + bytes: the build-parameter list (NeighborIndex::buildParams)
//   u64 XXH64 of all header bytes above
//   payload: n × i64 labels, then the backend's own serialisation
//
// The payload hash is checked before any third-party loader sees the bytes: hnswlib and FLANN
// trust their input and would crash or allocate wildly on a corrupt file.
#include "core/RenderSettings.h"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace mvr::ann {

struct IndexFileHeader {
    static constexpr std::uint32_t kFormatVersion = 1;

    std::uint32_t formatVersion = kFormatVersion;
    AnnBackend backend = AnnBackend::Exact;
    int d = 0;
    std::int64_t n = 0;
    std::uint64_t key = 0;
    std::uint64_t payloadBytes = 0;
    std::uint64_t payloadHash = 0;
    std::string params;

    std::uint64_t headerBytes() const;
};

class IndexFile {
public:
    // Writes `h` at the current position of `f`; throws std::runtime_error on a write error.
    static void writeHeader(std::FILE* f, const IndexFileHeader& h, const std::filesystem::path& path);
    // Reads and checks magic, byte order, version, header hash and plausibility of the fields;
    // leaves `f` at the payload. Throws std::runtime_error naming `path` and the reason.
    static IndexFileHeader readHeader(std::FILE* f, const std::filesystem::path& path);
    // Convenience: opens `path` and reads its header only (cheap; the cache checks the key first).
    static IndexFileHeader peek(const std::filesystem::path& path);
    // XXH64 of the next `bytes` bytes of `f` (throws if the file ends early).
    static std::uint64_t hashRange(std::FILE* f, std::uint64_t bytes, const std::filesystem::path& path);
    // Copies `bytes` bytes from the current position of `from` to `to`.
    static void copyRange(std::FILE* from, std::FILE* to, std::uint64_t bytes, const std::filesystem::path& path);

    static void writeAll(std::FILE* f, const void* data, std::size_t bytes, const std::filesystem::path& path);
    static void readAll(std::FILE* f, void* data, std::size_t bytes, const std::filesystem::path& path);
    // A fresh, unused name next to `path` for a temporary file ("<name>.tmp-<pid>-<n>").
    static std::filesystem::path temporarySibling(const std::filesystem::path& path);
    // Whether `name` is such a temporary (of any process) and its pid.
    static bool parseTemporary(const std::string& name, long& pid);

    // An unnamed scratch file for libraries that only read or write named files (hnswlib): an
    // O_TMPFILE in `dir`, else a memfd. It never has a name others can see or pre-create, and it is
    // gone when closed or when the process dies, so a crash leaves nothing behind. Read and write
    // it through path().
    class Scratch {
    public:
        explicit Scratch(const std::filesystem::path& dir);
        ~Scratch();
        Scratch(const Scratch&) = delete;
        Scratch& operator=(const Scratch&) = delete;
        std::string path() const; // /proc/self/fd/N
        int fd() const { return fd_; }

    private:
        int fd_ = -1;
    };
};

} // namespace mvr::ann
