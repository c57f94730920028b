#pragma once
// A read-only, private memory mapping of a whole regular file (POSIX mmap), move-only; unmapped
// when destroyed. Throws InputError naming the file when it cannot be opened or mapped.
#include <cstddef>
#include <cstdint>
#include <filesystem>

namespace mvr::io {

class MappedFile {
public:
    explicit MappedFile(const std::filesystem::path& p);
    ~MappedFile();
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;

    const unsigned char* data() const { return static_cast<const unsigned char*>(base_); }
    std::uint64_t size() const { return size_; }
    // Gives the pages wholly inside [offset, offset + bytes) back (MADV_DONTNEED): they leave the
    // process's resident set and are read from the file again when touched.
    void dropResident(std::uint64_t offset, std::uint64_t bytes) const;

private:
    void* base_ = nullptr;
    std::uint64_t size_ = 0;
};

} // namespace mvr::io
