#include "core/io/Png.h"

#include "core/Error.h"
#include "core/io/AtomicFile.h"
#include "core/io/BinaryFile.h"

#include <png.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace mvr::io {

namespace {

// libpng's own limit is 10^6 per side, which still allows terabyte images; cap the pixel count
// so a hostile header cannot make us allocate more than 1 GiB.
constexpr std::uint64_t kMaxPixels = std::uint64_t(1) << 28;

struct ImageGuard {
    png_image img{};
    ImageGuard() {
        img.version = PNG_IMAGE_VERSION;
    }
    ~ImageGuard() { png_image_free(&img); }
    ImageGuard(const ImageGuard&) = delete;
    ImageGuard& operator=(const ImageGuard&) = delete;
};

} // namespace

void writePng(const std::filesystem::path& p, const Image8& img) {
    if (img.width <= 0 || img.height <= 0 || std::uint64_t(img.width) * std::uint64_t(img.height) > kMaxPixels ||
        img.rgba.size() != std::size_t(img.width) * std::size_t(img.height) * 4)
        throw std::invalid_argument(p.string() + ": cannot write a " + std::to_string(img.width) + "×" +
                                    std::to_string(img.height) + " PNG from " + std::to_string(img.rgba.size()) + " bytes");
    ImageGuard g;
    g.img.width = png_uint_32(img.width);
    g.img.height = png_uint_32(img.height);
    g.img.format = PNG_FORMAT_RGBA;
    // Encode to memory first (size query, then the real write), then commit atomically.
    png_alloc_size_t size = 0;
    if (!png_image_write_to_memory(&g.img, nullptr, &size, 0, img.rgba.data(), 0, nullptr))
        throw std::runtime_error(p.string() + ": PNG encoding failed: " + g.img.message);
    std::vector<unsigned char> buf(size);
    if (!png_image_write_to_memory(&g.img, buf.data(), &size, 0, img.rgba.data(), 0, nullptr))
        throw std::runtime_error(p.string() + ": PNG encoding failed: " + g.img.message);
    AtomicFile f(p);
    writeBytes(f, buf.data(), size, p);
    f.commit();
}

Image8 readPng(const std::filesystem::path& p) {
    const std::string file = p.string();
    regularFileSize(p);
    ImageGuard g;
    if (!png_image_begin_read_from_file(&g.img, file.c_str()))
        throw InputError(file, "header", "a PNG image", g.img.message);
    if (std::uint64_t(g.img.width) * g.img.height > kMaxPixels)
        throw InputError(file, "size", "at most " + std::to_string(kMaxPixels) + " pixels",
                         std::to_string(g.img.width) + "×" + std::to_string(g.img.height));
    // The simplified API expands palettes, grey, 16-bit and tRNS to 8-bit RGBA for us.
    g.img.format = PNG_FORMAT_RGBA;
    Image8 out;
    out.width = int(g.img.width);
    out.height = int(g.img.height);
    out.rgba.resize(PNG_IMAGE_SIZE(g.img));
    if (!png_image_finish_read(&g.img, nullptr, out.rgba.data(), 0, nullptr))
        throw InputError(file, "data", "complete PNG image data", g.img.message);
    return out;
}

} // namespace mvr::io
