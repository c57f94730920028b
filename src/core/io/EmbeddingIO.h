#pragma once
// Embedding files: .npy (shape (N,2), float32/float64, either endianness, C order),
// .csv (two numeric columns, optional header row, ',' ';' or whitespace separated),
// .f32 / .raw / .bin (headerless little-endian float32 pairs).
// expectedN < 0 means "any"; otherwise a mismatch is an InputError naming the file and both counts.
#include "core/Embedding.h"

#include <cstdint>
#include <filesystem>

namespace mvr::io {

Embedding readEmbedding(const std::filesystem::path& p, std::int64_t expectedN = -1);
void writeEmbedding(const Embedding& e, const std::filesystem::path& p); // by extension: .npy, .csv, .f32

} // namespace mvr::io
