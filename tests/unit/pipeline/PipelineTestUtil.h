#pragma once
// Shared fixtures of the pipeline tests: a small phantom, views of it, and an exact CPU oracle
// (brute force over every unique unmasked voxel vector with its own plain estimator, no index, no
// skipping) that resolves every planned sample from first principles.
#include "ann/ExactIndex.h"
#include "ann/VoxelIndexSource.h"
#include "core/Phantom.h"
#include "core/TfTextures.h"
#include "pipeline/ColorRayCompositor.h"
#include "pipeline/CpuSampleCollector.h"
#include "pipeline/FullDataPipeline.h"
#include "pipeline/LabelPositions.h"
#include "pipeline/PositionResolver.h"
#include "render/oracle/PlainEstimator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <unistd.h>
#include <vector>

namespace mvr::pipeline::test {

struct SmallScene {
    std::shared_ptr<const Volume> volume;
    std::shared_ptr<const Embedding> embedding;
    TransferFunction tf;
    Phantom phantom;
};

inline SmallScene smallPhantom(int size = 16, int dims = 4, std::uint64_t seed = 3) {
    PhantomParams p;
    p.size = size;
    p.dims = dims;
    p.seed = seed;
    SmallScene s;
    s.phantom = makePhantom(p);
    s.volume = std::make_shared<const Volume>(s.phantom.volume);
    s.embedding = std::make_shared<const Embedding>(s.phantom.embedding);
    s.tf = s.phantom.tf;
    return s;
}

inline ViewSpec viewOf(const Volume& v, int w = 24, int h = 20, double step = 0.5, double az = 0.6, double dist = 1.6) {
    ViewSpec view;
    const double n = v.width();
    view.camera.target = glm::dvec3(v.width(), v.height(), v.depth()) * 0.5;
    view.camera.eye = view.camera.target + dist * n * glm::dvec3(std::sin(az), 0.45, std::cos(az));
    view.width = w;
    view.height = h;
    view.step = step;
    view.volumeSize = v.size();
    return view;
}

// Index cache in a per-process temporary folder (never the user's cache).
inline std::string tempCacheFolder() {
    static const std::string dir = [] {
        auto p = std::filesystem::temp_directory_path() / ("mvr-pipeline-test-" + std::to_string(::getpid()));
        std::filesystem::create_directories(p);
        return p.string();
    }();
    return dir;
}

inline FullDataParams exactParams(int k = 8) {
    FullDataParams p = FullDataParams::defaults();
    p.backend = AnnBackend::Exact;
    p.k = k;
    p.skipTightCells = false;
    p.seedFromCorner = false;
    p.waveErt = false;
    p.fieldFactor = 0;
    p.exactMaxPoints = 0;
    p.threads = 2;
    p.indexCache = tempCacheFolder();
    return p;
}

// Every sample of every planned ray resolved by brute force with the plain estimator (no index,
// no strategies, no batches).
inline std::vector<glm::vec2> oraclePositions(const Volume& v, const Embedding& e, const RayPlan& plan,
                                              const FullDataParams& params) {
    const oracle::PlainEstimator est(v, e, params);
    std::vector<glm::vec2> out(std::size_t(plan.totalSamples), glm::vec2(kAirPosition));
    std::vector<float> x(std::size_t(v.dims()));
    for (const PlannedRay& r : plan.rays) {
        for (std::int32_t i = 0; i < r.samples; ++i) {
            const float o = CpuSampleCollector::sampleAt(v, r.samplePosition(i, plan.view.step), x.data());
            if (o < 0.5f) continue;
            glm::dvec2 p;
            if (est.estimate(x.data(), p)) out[std::size_t(r.firstSample + i)] = glm::vec2(p);
        }
    }
    return out;
}

// Positions against the oracle's: the oracle computes distances in double, the index in float, so
// a position may differ in its last bits (≤ 1e-5), and a neighbour at a float-level distance tie
// may rank differently (at most `tieFraction` of the samples). Returns a message, empty when they agree.
inline std::string compareWithOracle(const std::vector<glm::vec2>& got, const std::vector<glm::vec2>& oracle,
                                     double tieFraction = 0.002) {
    if (got.size() != oracle.size()) return "sizes differ";
    std::size_t off = 0, worstAt = 0;
    double worst = 0;
    for (std::size_t i = 0; i < got.size(); ++i) {
        const double d = std::max(std::abs(double(got[i].x) - oracle[i].x), std::abs(double(got[i].y) - oracle[i].y));
        if (d > 1e-5) ++off;
        if (d > worst) worst = d, worstAt = i;
    }
    if (double(off) <= tieFraction * double(got.size())) return "";
    return std::to_string(off) + " of " + std::to_string(got.size()) + " positions differ by > 1e-5 (worst " +
           std::to_string(worst) + " at sample " + std::to_string(worstAt) + ")";
}

inline std::vector<glm::dvec4> compositeAll(const RayCompositor& c, const RayPlan& plan,
                                            const std::vector<glm::vec2>& pos,
                                            const std::vector<std::int32_t>* known = nullptr) {
    std::vector<glm::dvec4> out(plan.rays.size());
    for (std::size_t r = 0; r < plan.rays.size(); ++r) {
        const PlannedRay& ray = plan.rays[r];
        out[r] = c.composite(ray, pos.data() + ray.firstSample, known ? (*known)[r] : ray.samples);
    }
    return out;
}

inline std::vector<glm::dvec4> compositeCache(const RayCompositor& c, const PositionCache& cache) {
    std::vector<std::int32_t> known(cache.plan().rays.size());
    for (std::size_t r = 0; r < known.size(); ++r) known[r] = cache.resolved(r);
    return compositeAll(c, cache.plan(), cache.positions(), &known);
}

inline double maxColorDiff(const std::vector<glm::dvec4>& a, const std::vector<glm::dvec4>& b) {
    double m = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        for (int k = 0; k < 4; ++k) m = std::max(m, std::abs(a[i][k] - b[i][k]));
    return m;
}

} // namespace mvr::pipeline::test
