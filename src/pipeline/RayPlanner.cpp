#include "pipeline/RayPlanner.h"

#include "core/RayGeometry.h"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace mvr::pipeline {

namespace {

int reverse6(int v) {
    int r = 0;
    for (int i = 0; i < 6; ++i) r |= ((v >> i) & 1) << (5 - i);
    return r;
}

int morton3(int x, int y) {
    int m = 0;
    for (int i = 0; i < 3; ++i) m |= (((x >> i) & 1) << (2 * i)) | (((y >> i) & 1) << (2 * i + 1));
    return m;
}

// (x mod 8, y mod 8) of the pixel with each rank.
const std::array<std::array<int, 2>, 64>& rankToOffset() {
    static const std::array<std::array<int, 2>, 64> table = [] {
        std::array<std::array<int, 2>, 64> t{};
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) t[std::size_t(reverse6(morton3(x, y)))] = {x, y};
        return t;
    }();
    return table;
}

} // namespace

int RayPlanner::ditherRank(int x, int y) { return reverse6(morton3(x & 7, y & 7)); }

std::int64_t bytesPerInFlightSample(int dims, int k) {
    // values (D floats) + mask weight + k·(label + distance) + position + class/slot bookkeeping
    return std::int64_t(dims + 1) * 4 + std::int64_t(k) * 12 + 8 + 16;
}

RayPlan RayPlanner::plan(const ViewSpec& view) {
    if (view.width < 1 || view.height < 1) throw std::invalid_argument("RayPlanner: image size must be positive");
    if (!(view.step > 0.0)) throw std::invalid_argument("RayPlanner: step must be positive");
    if (view.volumeSize.voxels() <= 0) throw std::invalid_argument("RayPlanner: empty volume");
    RayPlan plan;
    plan.view = view;
    const glm::dvec3 size(view.volumeSize.x, view.volumeSize.y, view.volumeSize.z);
    const ClipBox box = clipBoxVoxels(size, view.clipMin, view.clipMax);
    const auto& offsets = rankToOffset();
    const int tilesX = (view.width + 7) / 8, tilesY = (view.height + 7) / 8;
    std::int64_t next = 0;
    for (int rank = 0; rank < 64; ++rank) {
        const int ox = offsets[std::size_t(rank)][0], oy = offsets[std::size_t(rank)][1];
        for (int ty = 0; ty < tilesY; ++ty) {
            const int y = ty * 8 + oy;
            if (y >= view.height) continue;
            for (int tx = 0; tx < tilesX; ++tx) {
                const int x = tx * 8 + ox;
                if (x >= view.width) continue;
                const Ray r = view.camera.pixelRay(x, y, view.width, view.height);
                const RaySpan span = intersectBox(r.origin, r.direction, box.lo, box.hi);
                const std::int64_t n = sampleCount(span, view.step);
                if (n == 0) continue;
                PlannedRay pr;
                pr.origin = r.origin;
                pr.dir = r.direction;
                pr.tEnter = span.tEnter;
                pr.tExit = span.tExit;
                pr.firstSample = next;
                pr.pixel = std::int32_t(y * view.width + x);
                pr.samples = std::int32_t(n);
                plan.rays.push_back(pr);
                next += n;
            }
        }
    }
    plan.totalSamples = next;
    return plan;
}

RayPlan RayPlanner::subset(const RayPlan& plan, const std::vector<std::size_t>& indices) {
    RayPlan out;
    out.view = plan.view;
    out.rays.reserve(indices.size());
    std::int64_t next = 0;
    for (std::size_t i : indices) {
        PlannedRay r = plan.rays.at(i);
        r.firstSample = next;
        next += r.samples;
        out.rays.push_back(r);
    }
    out.totalSamples = next;
    return out;
}

std::vector<RayBatch> RayPlanner::batches(const RayPlan& plan, const BatchLimits& limits) {
    std::vector<RayBatch> out;
    if (plan.rays.empty()) return out;
    const std::int64_t bps = std::max<std::int64_t>(1, limits.bytesPerSample);
    const std::int64_t budget = std::max<std::int64_t>(bps, limits.memoryBudgetBytes);
    const std::int64_t maxPos = std::max<std::int64_t>(8, limits.maxPositionBytes);
    auto inflight = [&](std::int32_t n, std::int64_t wave) { return std::min<std::int64_t>(n, wave) * bps; };
    std::size_t i = 0;
    while (i < plan.rays.size()) {
        RayBatch b;
        b.rayBegin = i;
        b.firstSample = plan.rays[i].firstSample;
        std::int64_t wave = limits.waveLength > 0 ? limits.waveLength : std::int64_t(1) << 30;
        // A single ray larger than the budget is processed alone in shorter waves.
        if (inflight(plan.rays[i].samples, wave) > budget) wave = std::max<std::int64_t>(1, budget / bps);
        std::int64_t bytes = 0, samples = 0;
        std::int32_t longest = 0;
        while (i < plan.rays.size()) {
            const PlannedRay& r = plan.rays[i];
            const std::int64_t add = inflight(r.samples, wave);
            if (b.rayEnd > b.rayBegin &&
                (bytes + add > budget || (samples + r.samples) * 8 > maxPos))
                break;
            bytes += add;
            samples += r.samples;
            longest = std::max(longest, r.samples);
            b.rayEnd = ++i;
        }
        b.samples = samples;
        b.waveLength = std::int32_t(std::min<std::int64_t>(wave, longest));
        out.push_back(b);
    }
    return out;
}

} // namespace mvr::pipeline
