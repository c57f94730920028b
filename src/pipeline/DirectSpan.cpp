#include "pipeline/DirectSpan.h"

#include "pipeline/RayCompositor.h"
#include "pipeline/TightCellMap.h"

#include <algorithm>
#include <cmath>

namespace mvr::pipeline {

DirectSpan::DirectSpan(VolumeSize size, const std::vector<std::uint64_t>* airCells,
                       const CpuSampleCollector::AirBricks* airBricks, const TightCellMap* tight,
                       const Embedding& own)
    : size_(size), air_(airCells && !airCells->empty() ? airCells : nullptr),
      bricks_(air_ && airBricks && !airBricks->empty() ? airBricks : nullptr), tight_(tight), own_(own) {}

std::int32_t DirectSpan::pastAirBrick(const PlannedRay& ray, std::int32_t i, double step, std::int64_t cell) const {
    if (!bricks_) return i + 1;
    int c[3];
    cellCoords(cell, size_, c);
    constexpr int B = CpuSampleCollector::AirBricks::kSize;
    const std::int64_t b[3] = {c[0] / B, c[1] / B, c[2] / B};
    if (!bricks_->allAir[bricks_->index(int(b[0]), int(b[1]), int(b[2]))]) return i + 1;
    // The brick's dual cells [b·B, b·B + B) cover positions [b·B − ½, b·B + B − ½) (cellOf), the
    // first brick of an axis everything below and the last everything above (clamped cells).
    const int extent[3] = {size_.x, size_.y, size_.z};
    double tExit = ray.tExit;
    for (int a = 0; a < 3; ++a) {
        const double d = ray.dir[a];
        if (d > 0.0) {
            const std::int64_t hiCell = b[a] * B + B; // first cell past the brick
            if (hiCell > extent[a]) continue;                   // the last brick: unbounded
            tExit = std::min(tExit, (double(hiCell) - 0.5 - ray.origin[a]) / d);
        } else if (d < 0.0) {
            if (b[a] == 0) continue; // the first brick: unbounded
            tExit = std::min(tExit, (double(b[a] * B) - 0.5 - ray.origin[a]) / d);
        }
    }
    // Samples strictly before tExit (with a margin far above the rounding of their positions) lie in
    // the brick; the sample at the face is looked at one by one again.
    const double last = std::floor((tExit - 1e-6 - ray.tEnter) / step);
    if (!(last > double(i))) return i + 1;
    return std::int32_t(std::min<double>(last, double(ray.samples - 1))) + 1;
}

DirectSpan::Run DirectSpan::resolve(const PlannedRay& ray, std::int32_t begin, double step, std::int32_t maxTight,
                                    glm::vec2* out) const {
    Run run;
    std::int32_t i = begin;
    while (i < ray.samples) {
        const glm::dvec3 p = ray.samplePosition(i, step);
        const std::int64_t cell = cellOf(p, size_);
        if (airCell(cell)) {
            const std::int32_t next = pastAirBrick(ray, i, step, cell);
            std::fill(out + run.count, out + run.count + (next - i), glm::vec2(kAirPosition));
            run.count += next - i;
            run.air += next - i;
            i = next;
            continue;
        }
        if (!tight_ || run.tight >= maxTight || !tight_->tightUnmasked(cell)) break;
        out[run.count++] = interpolateOwn(footprint(p, size_), own_, nullptr);
        ++run.tight;
        ++i;
    }
    return run;
}

} // namespace mvr::pipeline
