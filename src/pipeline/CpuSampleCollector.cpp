#include "pipeline/CpuSampleCollector.h"

#include "ann/ThreadCount.h"
#include "pipeline/Footprint.h"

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
}

float CpuSampleCollector::sampleAt(const Volume& volume, const glm::dvec3& p, float* values, bool airValues) {
    const int d = volume.dims();
    const Footprint fp = footprint(p, volume.size());
    double o = 0.0;
    bool use[8];
    for (int c = 0; c < 8; ++c) {
        use[c] = fp.weight[c] != 0.0 && !volume.masked(fp.voxel[c]);
        if (use[c]) o += fp.weight[c];
    }
    if (o <= 0.0 || (o < 0.5 && !airValues)) {
        std::fill(values, values + d, 0.f);
        return float(o);
    }
    double acc[512];
    std::vector<double> big;
    double* a = acc;
    if (d > 512) {
        big.assign(std::size_t(d), 0.0);
        a = big.data();
    } else {
        std::fill(acc, acc + d, 0.0);
    }
    for (int c = 0; c < 8; ++c) {
        if (!use[c]) continue;
        const double w = fp.weight[c];
        const float* x = volume.voxel(fp.voxel[c]);
        for (int j = 0; j < d; ++j) a[j] += w * double(x[j]);
    }
    const double inv = 1.0 / o;
    for (int j = 0; j < d; ++j) values[j] = float(a[j] * inv);
    return float(o);
}

void CpuSampleCollector::collect(const RayPlan& plan, std::span<const SampleSegment> segments, float* values,
                                 float* weights) {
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
            if (!airValues_ && !airCells_.empty()) {
                const std::int64_t cell = cellOf(p, volume_.size());
                if ((airCells_[std::size_t(cell >> 6)] >> (cell & 63)) & 1u) {
                    std::fill(values + row * d, values + (row + 1) * d, 0.f);
                    weights[row] = 0.f;
                    continue;
                }
            }
            weights[row] = sampleAt(volume_, p, values + row * d, airValues_);
        }
    }
}

} // namespace mvr::pipeline
