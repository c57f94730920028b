#include "pipeline/CpuSampleCollector.h"

#include "ann/ThreadCount.h"
#include "pipeline/Footprint.h"
#include "pipeline/TightCellMap.h"

#include <algorithm>
#include <vector>

namespace mvr::pipeline {

SampleCollector::~SampleCollector() = default;

CpuSampleCollector::CpuSampleCollector(const Volume& volume, int threads) : volume_(volume), threads_(threads) {
    if (!volume.hasMask()) return;
    const VolumeSize s = volume.size();
    const std::int64_t cells = cellCount(s);
    airCells_.assign(std::size_t((cells + 63) / 64), 0);
    const int t = ann::resolveThreads(threads);
#pragma omp parallel for num_threads(t) schedule(static)
    for (std::int64_t w = 0; w < std::int64_t(airCells_.size()); ++w) {
        std::uint64_t word = 0;
        for (std::int64_t cell = w * 64; cell < std::min(cells, (w + 1) * 64); ++cell) {
            std::int64_t c[8];
            cellCorners(cell, s, c);
            bool air = true;
            for (int k = 0; k < 8 && air; ++k) air = volume.masked(c[k]);
            if (air) word |= std::uint64_t(1) << (cell & 63);
        }
        airCells_[std::size_t(w)] = word;
    }
    constexpr int B = AirBricks::kSize;
    AirBricks& ab = airBricks_;
    ab.nx = (s.x + B) / B; // dual cells per axis: extent + 1
    ab.ny = (s.y + B) / B;
    ab.nz = (s.z + B) / B;
    ab.allAir.assign(std::size_t(ab.nx) * std::size_t(ab.ny) * std::size_t(ab.nz), 1);
    // One layer of bricks per iteration, so each brick is written by one thread.
#pragma omp parallel for num_threads(t) schedule(dynamic, 1)
    for (int k = 0; k < ab.nz; ++k)
        for (int z = k * B; z <= std::min(s.z, k * B + B - 1); ++z)
            for (int y = 0; y <= s.y; ++y)
                for (int x = 0; x <= s.x; ++x) {
                    const std::int64_t cell = x + std::int64_t(s.x + 1) * (y + std::int64_t(s.y + 1) * z);
                    if (!airCell(cell)) ab.allAir[ab.index(x / B, y / B, k)] = 0;
                }
}

float CpuSampleCollector::sampleAt(const Volume& volume, const glm::dvec3& p, float* values, bool airValues) {
    const int d = volume.dims();
    const Footprint fp = footprint(p, volume.size());
    double w[8];
    double o = 0.0;
    for (int c = 0; c < 8; ++c) {
        w[c] = volume.masked(fp.voxel[c]) ? 0.0 : fp.weight[c];
        o += w[c];
    }
    if (o <= 0.0) {
        std::fill(values, values + d, 0.f);
        return 0.f;
    }
    if (o < 0.5 && !airValues) return float(o); // air: nobody reads its values
    // Normalised weights first, then one pass per dimension block (accumulated in double).
    const double inv = 1.0 / o;
    for (double& x : w) x *= inv;
    const float* v[8];
    for (int c = 0; c < 8; ++c) v[c] = volume.voxel(fp.voxel[c]);
    for (int j = 0; j < d; ++j) {
        const double a = w[0] * v[0][j] + w[1] * v[1][j] + w[2] * v[2][j] + w[3] * v[3][j] + w[4] * v[4][j] +
                         w[5] * v[5][j] + w[6] * v[6][j] + w[7] * v[7][j];
        values[j] = float(a);
    }
    return float(o);
}

void CpuSampleCollector::collect(const RayPlan& plan, std::span<const SampleSegment> segments, float* values,
                                 float* weights, glm::dvec3* points) {
    const int d = volume_.dims();
    const double step = plan.view.step;
    const int threads = ann::resolveThreads(threads_);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 16)
    for (std::int64_t s = 0; s < std::int64_t(segments.size()); ++s) {
        const SampleSegment& seg = segments[std::size_t(s)];
        const PlannedRay& r = plan.rays[seg.ray];
        for (std::int32_t i = 0; i < seg.count; ++i) {
            const std::int64_t row = seg.outOffset + i;
            const glm::dvec3 p = r.samplePosition(seg.begin + i, step);
            if ((!airValues_ && !airCells_.empty()) || tight_) {
                const std::int64_t cell = cellOf(p, volume_.size());
                if (!airValues_ && airCell(cell)) {
                    weights[row] = 0.f;
                    continue;
                }
                if (tight_ && tight_->tightUnmasked(cell)) {
                    weights[row] = 1.f;
                    if (points) points[row] = p;
                    continue;
                }
                if (tight_ && tight_->tight(cell)) {
                    const Footprint fp = footprint(p, volume_.size());
                    double o = 0.0;
                    for (int c = 0; c < 8; ++c)
                        if (!volume_.masked(fp.voxel[c])) o += fp.weight[c];
                    weights[row] = float(o);
                    if (points && o >= 0.5) points[row] = p;
                    continue;
                }
            }
            weights[row] = sampleAt(volume_, p, values + row * d, airValues_);
            if (points && weights[row] >= 0.5f) points[row] = p;
        }
    }
}

} // namespace mvr::pipeline
