#include "pipeline/PositionField.h"

#include "ann/ThreadCount.h"
#include "core/Error.h"
#include "pipeline/CpuSampleCollector.h"
#include "pipeline/Footprint.h"
#include "pipeline/RayBatch.h"
#include "pipeline/RayCompositor.h"

#include "pipeline/ScaledVolume.h"

#include <algorithm>
#include <chrono>

namespace mvr::pipeline {

PositionField::Key PositionField::keyFor(const Volume& v, const Embedding& e, const FullDataParams& p, int factor,
                                         std::uint64_t indexGeneration) {
    return {v.revision(), e.revision(), indexGeneration,
            PositionCacheKey::positionParams(IndexProvider::indexParams(p, v)), factor};
}

bool PositionField::build(const Volume& given, const Embedding& embedding, const FullDataParams& params, int factor,
                          const SearchResources& resources, const ann::ProgressFn& progress,
                          const std::atomic<bool>* cancel) {
    const std::shared_ptr<const Volume> scaled = scaledCopyFor(given); // extreme values (ScaledVolume.h)
    const Volume& volume = scaled ? *scaled : given;
    if (factor < 1 || factor > 8)
        throw InputError("<settings>", "settings.full_data.field_factor", "a factor in [2, 4]", std::to_string(factor));
    const auto t0 = std::chrono::steady_clock::now();
    data_.clear();
    counts_ = {};
    const VolumeSize vs = volume.size();
    const glm::ivec3 size(vs.x * factor, vs.y * factor, vs.z * factor);
    const std::int64_t points = std::int64_t(size.x) * size.y * size.z;
    if (points * 16 > kMaxBytes)
        throw InputError(volume.source(), "settings.full_data.field_factor",
                         "a field of at most " + std::to_string(kMaxBytes >> 20) + " MiB",
                         std::to_string((points * 16) >> 20) + " MiB for factor " + std::to_string(factor));
    std::vector<float> data(std::size_t(points) * 4, 0.f);
    const int d = volume.dims();
    const std::int64_t plane = std::int64_t(size.x) * size.y;
    const std::int64_t bps = bytesPerInFlightSample(d, params.k) + std::int64_t(sizeof(glm::dvec3));
    const std::int64_t budget = std::max<std::int64_t>(plane, (std::int64_t(params.memoryBudgetMB) << 20) / bps);
    const std::int64_t planesPerSlab = std::max<std::int64_t>(1, budget / plane);
    PositionResolver resolver(volume, resources, params);
    std::vector<glm::dvec3> pts;
    std::vector<float> values, weights;
    std::vector<glm::vec2> out;
    ann::ProgressReporter rep(progress, "field", size.z);
    const int threads = ann::resolveThreads(params.threads);
    ResolveTimings timings;
    for (std::int64_t z0 = 0; z0 < size.z; z0 += planesPerSlab) {
        if (cancel && cancel->load()) return false;
        const std::int64_t z1 = std::min<std::int64_t>(size.z, z0 + planesPerSlab);
        const std::int64_t n = (z1 - z0) * plane;
        pts.resize(std::size_t(n));
        values.resize(std::size_t(n) * std::size_t(d));
        weights.resize(std::size_t(n));
        out.resize(std::size_t(n));
#pragma omp parallel for num_threads(threads) schedule(dynamic, 4)
        for (std::int64_t zz = z0; zz < z1; ++zz)
            for (int y = 0; y < size.y; ++y)
                for (int x = 0; x < size.x; ++x) {
                    const std::int64_t i = (zz - z0) * plane + std::int64_t(y) * size.x + x;
                    const glm::dvec3 p = (glm::dvec3(x, y, double(zz)) + 0.5) / double(factor);
                    pts[std::size_t(i)] = p;
                    weights[std::size_t(i)] = CpuSampleCollector::sampleAt(volume, p, values.data() + i * d);
                }
        resolver.resolve(n, pts.data(), values.data(), weights.data(), out.data(), nullptr, counts_, timings);
        for (std::int64_t i = 0; i < n; ++i) {
            float* o = data.data() + 4 * (z0 * plane + i);
            if (isAir(out[std::size_t(i)])) continue;
            o[0] = out[std::size_t(i)].x;
            o[1] = out[std::size_t(i)].y;
            o[2] = 1.f;
        }
        rep.update(z1);
    }
    rep.finish();
    data_ = std::move(data);
    size_ = size;
    key_ = keyFor(volume, embedding, params, factor, resources.generation());
    seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return true;
}

glm::vec2 PositionField::positionAt(const glm::dvec3& p) const {
    const VolumeSize fs{size_.x, size_.y, size_.z};
    const Footprint fp = footprint(p * double(key_.factor), fs);
    glm::dvec3 e(0.0);
    for (int c = 0; c < 8; ++c) {
        const float* t = data_.data() + 4 * fp.voxel[c];
        e += fp.weight[c] * glm::dvec3(t[0], t[1], t[2]);
    }
    if (e.z < 0.5) return glm::vec2(kAirPosition);
    return glm::vec2(float(e.x / e.z), float(e.y / e.z));
}

} // namespace mvr::pipeline
