#include "render/PreviewFill.h"

#include <algorithm>

namespace mvr {

std::vector<std::uint8_t> pendingPixels(const pipeline::PositionCache& cache, int width, int height) {
    if (!cache.valid() || cache.complete()) return {};
    std::vector<std::uint8_t> pending(std::size_t(width) * std::size_t(height), 0);
    bool any = false;
    const auto& rays = cache.plan().rays;
    for (std::size_t r = 0; r < rays.size(); ++r) {
        if (cache.resolved(r) > 0 || cache.rayComplete(r)) continue;
        const std::int32_t p = rays[r].pixel;
        if (p < 0 || std::int64_t(p) >= std::int64_t(pending.size())) continue;
        pending[std::size_t(p)] = 1;
        any = true;
    }
    if (!any) pending.clear();
    return pending;
}

void fillPendingPixels(float* rgba, int width, int height, const std::vector<std::uint8_t>& pending) {
    if (pending.empty()) return;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            if (!pending[std::size_t(y) * std::size_t(width) + std::size_t(x)]) continue;
            for (int s = 2; s <= 8; s *= 2) {
                const int ax = x & ~(s - 1), ay = y & ~(s - 1);
                if ((ax == x && ay == y) || pending[std::size_t(ay) * std::size_t(width) + std::size_t(ax)]) continue;
                const float* from = rgba + 4 * (std::size_t(height - 1 - ay) * std::size_t(width) + std::size_t(ax));
                float* to = rgba + 4 * (std::size_t(height - 1 - y) * std::size_t(width) + std::size_t(x));
                std::copy(from, from + 4, to);
                break;
            }
        }
}

} // namespace mvr
