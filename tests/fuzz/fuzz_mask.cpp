// Masks (.npy, or a volume file): byte 0 picks the expected size n³ (n in 1..8), byte 1 the format,
// the rest is the file.
#include "FuzzCommon.h"
#include "core/io/VolumeIO.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 2) return 0;
    const int n = 1 + data[0] % 8;
    static const char* const names[] = {"m.npy", "m.nrrd", "m.nii", "m.txt"};
    const auto p = mvr::fuzz::writeFile(names[data[1] % 4], data + 2, size - 2);
    mvr::fuzz::expectInputErrorOnly([&] {
        const auto m = mvr::io::readMask(p, {n, n, n});
        if (std::int64_t(m.size()) != std::int64_t(n) * n * n) std::abort();
        for (auto b : m)
            if (b > 1) std::abort();
    });
    return 0;
}
