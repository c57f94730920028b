// mvr_render_selftest_png: PNG edits and checks for the harness self-tests (tests/render/CMakeLists.txt).
//
//   alter IN OUT PIXELS CHANNEL DELTA   change PIXELS distinct pixels (spread evenly over the image)
//                                       of CHANNEL (0 R … 3 A) by DELTA (1…127) levels (down where up
//                                       would pass 255), so exactly PIXELS pixels differ by exactly DELTA
//   truncate IN OUT BYTES               the first BYTES bytes of IN (an unreadable PNG)
//   count-nonblack DIFF EXPECTED        exit 1 unless exactly EXPECTED pixels of a diff image have a
//                                       nonzero R, G or B
#include "core/io/Png.h"

#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

using namespace mvr;

namespace {

int alter(const std::string& in, const std::string& out, long pixels, int channel, int delta) {
    io::Image8 img = io::readPng(in);
    const long n = long(img.width) * long(img.height);
    if (pixels < 0 || pixels > n || channel < 0 || channel > 3 || delta < 1 || delta > 127) {
        std::fprintf(stderr, "alter: bad arguments (image has %ld pixels)\n", n);
        return 2;
    }
    for (long k = 0; k < pixels; ++k) {
        const long p = k * n / pixels; // distinct: the step n/pixels is ≥ 1
        std::uint8_t& v = img.rgba[std::size_t(4 * p + channel)];
        v = std::uint8_t(v + delta <= 255 ? v + delta : v - delta);
    }
    std::filesystem::create_directories(std::filesystem::absolute(out).parent_path());
    io::writePng(out, img);
    std::printf("%s: %ld pixels of channel %d changed by %d levels\n", out.c_str(), pixels, channel, delta);
    return 0;
}

int truncate(const std::string& in, const std::string& out, long bytes) {
    std::ifstream f(in, std::ios::binary);
    if (!f) {
        std::fprintf(stderr, "truncate: cannot read %s\n", in.c_str());
        return 2;
    }
    const std::vector<char> data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (bytes < 0 || std::size_t(bytes) >= data.size()) {
        std::fprintf(stderr, "truncate: %s has %zu bytes\n", in.c_str(), data.size());
        return 2;
    }
    std::filesystem::create_directories(std::filesystem::absolute(out).parent_path());
    std::ofstream o(out, std::ios::binary | std::ios::trunc);
    o.write(data.data(), bytes);
    std::printf("%s: first %ld of %zu bytes of %s\n", out.c_str(), bytes, data.size(), in.c_str());
    return o ? 0 : 2;
}

int countNonBlack(const std::string& diff, long expected) {
    const io::Image8 img = io::readPng(diff);
    long count = 0;
    for (std::size_t p = 0; p < img.rgba.size(); p += 4)
        count += (img.rgba[p] | img.rgba[p + 1] | img.rgba[p + 2]) != 0 ? 1 : 0;
    std::printf("%s: %ld non-black pixels, expected %ld\n", diff.c_str(), count, expected);
    return count == expected ? 0 : 1;
}

} // namespace

int main(int argc, char** argv) {
    const std::vector<std::string> a(argv + 1, argv + argc);
    try {
        if (a.size() == 6 && a[0] == "alter")
            return alter(a[1], a[2], std::stol(a[3]), std::stoi(a[4]), std::stoi(a[5]));
        if (a.size() == 4 && a[0] == "truncate") return truncate(a[1], a[2], std::stol(a[3]));
        if (a.size() == 3 && a[0] == "count-nonblack") return countNonBlack(a[1], std::stol(a[2]));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 2;
    }
    std::fprintf(stderr, "usage: alter IN OUT PIXELS CHANNEL DELTA | truncate IN OUT BYTES | count-nonblack DIFF N\n");
    return 2;
}
