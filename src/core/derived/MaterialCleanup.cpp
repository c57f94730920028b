#include "core/derived/MaterialCleanup.h"

#include <stdexcept>

namespace mvr {

std::vector<std::uint8_t> removeIsolatedVoxels(const std::vector<std::uint8_t>& ids, VolumeSize size) {
    const std::int64_t nx = size.x, ny = size.y, nz = size.z;
    if (nx < 1 || ny < 1 || nz < 1 || std::int64_t(ids.size()) != nx * ny * nz)
        throw std::invalid_argument("removeIsolatedVoxels: " + std::to_string(ids.size()) +
                                    " materials for a volume of " + std::to_string(nx) + "x" + std::to_string(ny) +
                                    "x" + std::to_string(nz));
    std::vector<std::uint8_t> out = ids;
    for (std::int64_t z = 0; z < nz; ++z)
        for (std::int64_t y = 0; y < ny; ++y)
            for (std::int64_t x = 0; x < nx; ++x) {
                const std::int64_t i = x + nx * (y + ny * z);
                const std::uint8_t own = ids[std::size_t(i)];
                std::uint8_t nb[6];
                int count = 0;
                if (x > 0) nb[count++] = ids[std::size_t(i - 1)];
                if (x + 1 < nx) nb[count++] = ids[std::size_t(i + 1)];
                if (y > 0) nb[count++] = ids[std::size_t(i - nx)];
                if (y + 1 < ny) nb[count++] = ids[std::size_t(i + nx)];
                if (z > 0) nb[count++] = ids[std::size_t(i - nx * ny)];
                if (z + 1 < nz) nb[count++] = ids[std::size_t(i + nx * ny)];
                if (count == 0) continue;
                bool isolated = true;
                for (int k = 0; k < count && isolated; ++k) isolated = nb[k] != own;
                if (!isolated) continue;
                int bestCount = 0;
                std::uint8_t best = 0;
                for (int k = 0; k < count; ++k) {
                    int c = 0;
                    for (int j = 0; j < count; ++j) c += nb[j] == nb[k] ? 1 : 0;
                    if (c > bestCount || (c == bestCount && nb[k] < best)) {
                        bestCount = c;
                        best = nb[k];
                    }
                }
                out[std::size_t(i)] = best;
            }
    return out;
}

} // namespace mvr
