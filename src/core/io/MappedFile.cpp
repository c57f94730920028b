#include "core/io/MappedFile.h"

#include "core/Error.h"
#include "core/io/BinaryFile.h"

#include <algorithm>
#include <cerrno>

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

namespace mvr::io {

MappedFile::MappedFile(const std::filesystem::path& p) {
    size_ = regularFileSize(p);
    if (size_ == 0) return; // nothing to map (mmap refuses length 0)
    const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw InputError(p.string(), "file", "a readable file", "cannot open: " + errnoText());
    void* m = ::mmap(nullptr, std::size_t(size_), PROT_READ, MAP_PRIVATE, fd, 0);
    const int err = errno;
    ::close(fd); // the mapping keeps its own reference
    if (m == MAP_FAILED) throw InputError(p.string(), "file", "a file that can be memory-mapped", "mmap: " + errnoText(err));
    base_ = m;
}

MappedFile::~MappedFile() {
    if (base_) ::munmap(base_, std::size_t(size_));
}

void MappedFile::dropResident(std::uint64_t offset, std::uint64_t bytes) const {
    if (!base_ || offset >= size_) return;
    const std::uint64_t page = std::uint64_t(::sysconf(_SC_PAGESIZE));
    const std::uint64_t end = std::min(size_, offset + bytes);
    const std::uint64_t first = (offset + page - 1) / page * page;
    // The last page may be partly in the range: drop it only when the range runs to the file's end.
    const std::uint64_t last = end == size_ ? (end + page - 1) / page * page : end / page * page;
    if (last > first) ::madvise(static_cast<char*>(base_) + first, std::size_t(last - first), MADV_DONTNEED);
}

} // namespace mvr::io
