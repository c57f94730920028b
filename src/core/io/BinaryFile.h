#pragma once
// Checked whole-file and ranged reads, and writes through an AtomicFile. Every failure is an
// InputError (reads) or std::runtime_error (writes) that names the file.
#include "core/io/AtomicFile.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace mvr::io {

// strerror of errno (or of `err`), for the "found" part of a message.
std::string errnoText();
std::string errnoText(int err);

// Size of a regular file; InputError(field "file") if it is missing, a folder, a FIFO/device,
// a symlink loop or unreadable (the system's reason: "Permission denied", …).
std::uint64_t regularFileSize(const std::filesystem::path& p);

// Reads exactly `count` bytes at `offset` into dst; InputError(field "file length") if the file is shorter.
void readExact(const std::filesystem::path& p, std::uint64_t offset, void* dst, std::size_t count);

// The whole file, refusing files larger than maxBytes (so a wrong path cannot exhaust memory).
std::string readWholeFile(const std::filesystem::path& p, std::uint64_t maxBytes);

// Writes bytes to the AtomicFile's stream, throwing std::runtime_error naming `target` on failure.
void writeBytes(AtomicFile& f, const void* data, std::size_t count, const std::filesystem::path& target);

// Writes floats little-endian (swapping on a big-endian host), in bounded chunks.
void writeFloat32LE(AtomicFile& f, const float* data, std::size_t count, const std::filesystem::path& target);

} // namespace mvr::io
