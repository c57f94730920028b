#include "bench/FullDataBenchTruth.h"

#include "ann/ExactIndex.h"
#include "ann/VoxelIndexSource.h"
#include "bench/ExactKnn.h"
#include "core/Random.h"
#include "pipeline/CpuSampleCollector.h"
#include "pipeline/PositionCacheKey.h"
#include "pipeline/PositionEstimator.h"
#include "pipeline/PositionResolver.h"
#include "pipeline/RayCompositor.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>

namespace mvr::bench {

namespace {
using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
std::string format(const char* f, double a, double b = 0, double c = 0) {
    char buf[256];
    std::snprintf(buf, sizeof buf, f, a, b, c);
    return buf;
}
} // namespace

ExactTruth::Key ExactTruth::keyOf(const FullDataParams& p) {
    const FullDataParams q = pipeline::PositionCacheKey::positionParams(p);
    return {q.k, q.aggregation, q.mstFilter, q.mstSlack};
}

int ExactTruth::kOf(const FullDataParams& p) { return keyOf(p).k; }

ExactTruth::ExactTruth(const Scene& scene, const pipeline::RayPlan& sub, int kMax, int threads, std::uint64_t seed,
                       const Log& log, const Stage& stage)
    : samples_(sub.totalSamples), kMax_(kMax) {
    const Volume& volume = *scene.volume;
    const int d = volume.dims();
    std::vector<float> values(std::size_t(sub.totalSamples) * std::size_t(d)), weights(std::size_t(sub.totalSamples));
    pipeline::CpuSampleCollector cpu(volume, threads);
    std::vector<pipeline::SampleSegment> segs;
    for (std::size_t r = 0; r < sub.rays.size(); ++r)
        segs.push_back({std::uint32_t(r), 0, sub.rays[r].samples, sub.rays[r].firstSample});
    cpu.collect(sub, segs, values.data(), weights.data());
    row_.assign(std::size_t(sub.totalSamples), -1);
    std::vector<float> queries;
    for (std::int64_t i = 0; i < sub.totalSamples; ++i) {
        if (weights[std::size_t(i)] < 0.5f) continue;
        row_[std::size_t(i)] = queries_++;
        queries.insert(queries.end(), values.begin() + i * d, values.begin() + (i + 1) * d);
    }
    if (log) log("exact " + std::to_string(kMax) + "-NN of " + std::to_string(queries_) + " samples ...");
    const ann::VoxelIndexSource src = ann::VoxelIndexSource::fromVolume(volume, {}, threads);
    const std::vector<float> uniq = src.gatherUnique(volume, threads);
    auto t0 = Clock::now();
    const ExactKnn exact(uniq.data(), src.uniqueCount(), d, src.representatives(), threads);
    if (log)
        log("  " + exact.method() + " over " + std::to_string(src.uniqueCount()) + " points in " +
            format("%.1f s", secondsSince(t0)));
    labels_.resize(std::size_t(queries_) * std::size_t(kMax));
    dist_.resize(labels_.size());
    t0 = Clock::now();
    const std::int64_t chunk = 5000;
    for (std::int64_t q = 0; q < queries_; q += chunk) {
        const std::int64_t n = std::min(chunk, queries_ - q);
        exact.search(queries.data() + q * d, n, kMax, labels_.data() + q * kMax, dist_.data() + q * kMax);
        if (stage) stage(double(q + n) / double(std::max<std::int64_t>(queries_, 1)), "exact search");
    }
    seconds_ = secondsSince(t0);
    if (log) log(format("  exact search: %.1f s (%.0f queries/s)", seconds_, double(queries_) / std::max(seconds_, 1e-9)));
    // Cross-check the pruned search against brute force on a seeded sample of the queries.
    ann::ExactIndex brute;
    brute.build(uniq.data(), src.uniqueCount(), d, src.representatives());
    const std::int64_t m = std::min<std::int64_t>(100, queries_);
    std::vector<float> qs;
    std::vector<std::int64_t> which;
    Random rq(seed + 7);
    for (std::int64_t i = 0; i < m; ++i) {
        const std::int64_t q = std::int64_t(rq.next() % std::uint64_t(queries_));
        which.push_back(q);
        qs.insert(qs.end(), queries.begin() + q * d, queries.begin() + (q + 1) * d);
    }
    std::vector<std::int64_t> bl(std::size_t(m) * std::size_t(kMax));
    std::vector<float> bd(bl.size());
    brute.search(qs.data(), m, kMax, bl.data(), bd.data(), threads);
    std::int64_t same = 0;
    for (std::int64_t i = 0; i < m; ++i)
        same += std::equal(bl.begin() + i * kMax, bl.begin() + (i + 1) * kMax, labels_.begin() + which[std::size_t(i)] * kMax);
    if (log) log(format("  cross-check against brute force: %.0f of %.0f queries identical", double(same), double(m)));
    if (same != m) throw std::runtime_error("bench-full: the pruned exact search disagrees with brute force");
    labelPositions_ = pipeline::LabelPositions(volume, *scene.embedding, src);
}

const std::vector<glm::vec2>& ExactTruth::positionsFor(const FullDataParams& p) {
    const Key key = keyOf(p);
    auto it = positions_.find(key);
    if (it != positions_.end()) return it->second;
    std::vector<glm::vec2> pos(std::size_t(samples_), glm::vec2(pipeline::kAirPosition));
    const pipeline::PositionEstimator est(pipeline::EstimatorParams::from(p));
    for (std::int64_t i = 0; i < samples_; ++i) {
        const std::int64_t q = row_[std::size_t(i)];
        if (q < 0) continue;
        glm::dvec2 out;
        if (pipeline::PositionResolver::estimateFromRow(est, labelPositions_, labels_.data() + q * kMax_,
                                                        dist_.data() + q * kMax_, key.k, out))
            pos[std::size_t(i)] = glm::vec2(out);
    }
    return positions_.emplace(key, std::move(pos)).first->second;
}

} // namespace mvr::bench
