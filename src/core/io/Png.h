#pragma once
// 8-bit RGBA PNG images through libpng. Row 0 is the top row of the picture.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace mvr::io {

struct Image8 {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba; // width·height·4, row 0 = top
};

void writePng(const std::filesystem::path& p, const Image8& img); // atomic
Image8 readPng(const std::filesystem::path& p);                     // converts any PNG to RGBA8

} // namespace mvr::io
