#include "IoTestUtil.h"

#include "core/io/Png.h"

namespace mvr::io::test {
namespace {

// Hand-made PNGs (generated with zlib + struct): 2×2 8-bit grey 0,85 / 170,255, and a 2×1
// palette image (blue opaque, red with tRNS alpha 128).
const std::string kGray2x2(
    "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00\x02\x00\x00\x00\x02\x08\x00\x00\x00\x00"
    "\x57\xdd\x52\xf8\x00\x00\x00\x0e\x49\x44\x41\x54\x78\x9c\x63\x60\x08\x65\x58\xf5\x1f\x00\x03\xad\x01\xff\x67\xfb\xca"
    "\x09\x00\x00\x00\x00\x49\x45\x4e\x44\xae\x42\x60\x82",
    71);
const std::string kPalette2x1(
    "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00\x02\x00\x00\x00\x01\x08\x03\x00\x00\x00"
    "\xc3\xfc\x8f\xb8\x00\x00\x00\x06\x50\x4c\x54\x45\xff\x00\x00\x00\x00\xff\x6c\xa1\xfd\x8e\x00\x00\x00\x01\x74\x52\x4e"
    "\x53\x80\xad\x5e\x5b\x46\x00\x00\x00\x0b\x49\x44\x41\x54\x78\x9c\x63\x60\x64\x00\x00\x00\x05\x00\x02\xd1\x66\x33\x78"
    "\x00\x00\x00\x00\x49\x45\x4e\x44\xae\x42\x60\x82",
    99);

std::uint32_t crc32(const std::string& s) {
    std::uint32_t c = 0xffffffffu;
    for (const char ch : s) {
        c ^= std::uint8_t(ch);
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return ~c;
}

class PngIo : public IoTest {};

TEST_F(PngIo, RgbaRoundTripIsExactWithRowZeroOnTop) {
    Image8 img;
    img.width = 3, img.height = 2;
    for (int i = 0; i < img.width * img.height * 4; ++i) img.rgba.push_back(std::uint8_t(i * 11 + 3));
    const fs::path p = path("i.png");
    writePng(p, img);
    EXPECT_EQ(readFile(p).substr(1, 3), "PNG");
    const Image8 r = readPng(p);
    EXPECT_EQ(r.width, 3);
    EXPECT_EQ(r.height, 2);
    EXPECT_EQ(r.rgba, img.rgba); // row 0 first in both: no vertical flip anywhere
}

TEST_F(PngIo, GreyAndPaletteImagesExpandToRgba) {
    writeFile(path("g.png"), kGray2x2);
    const Image8 g = readPng(path("g.png"));
    ASSERT_EQ(g.width, 2);
    ASSERT_EQ(g.height, 2);
    EXPECT_EQ(g.rgba, (std::vector<std::uint8_t>{0, 0, 0, 255, 85, 85, 85, 255, 170, 170, 170, 255, 255, 255, 255, 255}));
    writeFile(path("p.png"), kPalette2x1);
    const Image8 p = readPng(path("p.png"));
    ASSERT_EQ(p.width, 2);
    ASSERT_EQ(p.height, 1);
    EXPECT_EQ(p.rgba, (std::vector<std::uint8_t>{0, 0, 255, 255, 255, 0, 0, 128}));
}

TEST_F(PngIo, CorruptFilesNameTheFile) {
    writeFile(path("junk.png"), "not a png at all");
    expectInputError([&] { readPng(path("junk.png")); }, path("junk.png"), "header");
    writeFile(path("cut.png"), kGray2x2.substr(0, 50));
    EXPECT_THROW(readPng(path("cut.png")), InputError);
    std::string badCrc = kGray2x2;
    badCrc[45] ^= 0x55; // inside the IDAT data
    writeFile(path("crc.png"), badCrc);
    EXPECT_THROW(readPng(path("crc.png")), InputError);
    expectInputError([&] { readPng(path("missing.png")); }, path("missing.png"), "file");
}

TEST_F(PngIo, HugeDeclaredSizeIsRejected) {
    // IHDR claiming 1000000×1000000 (within libpng's own limits): refused before allocating.
    std::string b = kGray2x2;
    put<std::uint32_t>(b, 16, 1000000u, true);
    put<std::uint32_t>(b, 20, 1000000u, true);
    put<std::uint32_t>(b, 29, crc32(b.substr(12, 17)), true); // keep the IHDR CRC valid
    writeFile(path("huge.png"), b);
    expectInputError([&] { readPng(path("huge.png")); }, path("huge.png"), "size");
}

TEST_F(PngIo, InvalidImageIsNotWritten) {
    Image8 img;
    img.width = 2, img.height = 2;
    img.rgba.resize(15);
    EXPECT_THROW(writePng(path("bad.png"), img), std::invalid_argument);
    EXPECT_TRUE(entries().empty());
}

} // namespace
} // namespace mvr::io::test
