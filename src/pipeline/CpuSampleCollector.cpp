#include "pipeline/CpuSampleCollector.h"

#include "ann/ThreadCount.h"
#include "pipeline/Footprint.h"

#include <vector>

namespace mvr::pipeline {

SampleCollector::~SampleCollector() = default;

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
            weights[row] = sampleAt(volume_, p, values + row * d, airValues_);
        }
    }
}

} // namespace mvr::pipeline
