#pragma once
// Embedding files: .npy (shape (N,2), float32/float64, either endianness, C order),
// .csv (two numeric columns, optional header row, ',' ';' or whitespace separated),
// .f32 / .raw / .bin (headerless little-endian float32 pairs). Native float32 (.npy '<f4' on this
// little-endian host, and .f32/.raw/.bin) is memory-mapped, not copied (Embedding::mappedPositions;
// MVR_NO_MMAP=1 reads it into RAM); other dtypes are converted into RAM.
// expectedN < 0 means "any"; otherwise a mismatch is an InputError naming the file and both counts.
#include "core/Embedding.h"

#include <cstdint>
#include <filesystem>

namespace mvr::io {

Embedding readEmbedding(const std::filesystem::path& p, std::int64_t expectedN = -1);
void writeEmbedding(const Embedding& e, const std::filesystem::path& p); // by extension: .npy, .csv, .f32

} // namespace mvr::io
