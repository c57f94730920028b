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

// The oracle's own estimator, in the plainest form (no shared code with PositionEstimator or
// PositionResolver): the unique D-vectors of the unmasked voxels (identical vectors are one point,
// labelled by their smallest voxel index, at the mean of their members' normalised positions),
// the k nearest by true Euclidean distance in double (ties by label), the MST filter as what
// cutting the tree at (shortest edge + slack) leaves — the connected components of the graph of
// all pairs within that distance, the shortest MST edge being the shortest pair — and the largest
// component (ties: the one holding the smallest label), then the aggregation.
class PlainEstimator {
public:
    PlainEstimator(const Volume& v, const Embedding& e, const FullDataParams& p) : dims_(v.dims()), p_(p) {
        const std::vector<float>& xy = e.raw();
        double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
        for (std::size_t i = 0; i < xy.size(); ++i) {
            lo[i % 2] = std::min(lo[i % 2], double(xy[i]));
            hi[i % 2] = std::max(hi[i % 2], double(xy[i]));
        }
        std::map<std::vector<float>, std::size_t> group;
        for (std::int64_t i = 0; i < v.voxelCount(); ++i) {
            if (!v.mask().empty() && v.mask()[std::size_t(i)]) continue;
            std::vector<float> x(v.values().begin() + i * dims_, v.values().begin() + (i + 1) * dims_);
            for (float& c : x) c = c == 0.f ? 0.f : c; // −0 equals +0
            const double u = hi[0] > lo[0] ? (double(xy[std::size_t(2 * i)]) - lo[0]) * (1.0 / (hi[0] - lo[0])) : 0.5;
            const double w = hi[1] > lo[1] ? (double(xy[std::size_t(2 * i + 1)]) - lo[1]) * (1.0 / (hi[1] - lo[1])) : 0.5;
            auto [it, fresh] = group.emplace(std::move(x), points_.size());
            if (fresh) points_.push_back({it->first, i, glm::dvec2(0.0), 0});
            Point& pt = points_[it->second];
            pt.label = std::min(pt.label, i);
            pt.sum += glm::dvec2(u, w);
            ++pt.members;
        }
    }

    // False when no neighbour exists.
    bool estimate(const float* x, glm::dvec2& out) const {
        struct Near {
            double d;
            std::int64_t label;
            glm::dvec2 pos;
        };
        std::vector<Near> all;
        for (const Point& pt : points_) {
            double s = 0;
            for (int c = 0; c < dims_; ++c) s += (double(x[c]) - pt.x[std::size_t(c)]) * (double(x[c]) - pt.x[std::size_t(c)]);
            // LabelPositions keeps the mean position as float: the position a label stands for.
            all.push_back({std::sqrt(s), pt.label, glm::dvec2(glm::vec2(pt.sum / double(pt.members)))});
        }
        std::sort(all.begin(), all.end(), [](const Near& a, const Near& b) {
            return a.d != b.d ? a.d < b.d : a.label < b.label;
        });
        all.resize(std::min<std::size_t>(all.size(), std::size_t(std::min(p_.k, 256))));
        if (all.empty()) return false;
        const std::size_t n = all.size();
        std::vector<bool> kept(n, true);
        if (p_.mstFilter) {
            double shortest = 1e300;
            for (std::size_t i = 0; i < n; ++i)
                for (std::size_t j = i + 1; j < n; ++j) shortest = std::min(shortest, glm::length(all[i].pos - all[j].pos));
            const double threshold = shortest + p_.mstSlack;
            std::vector<int> comp(n, -1);
            int comps = 0;
            for (std::size_t s = 0; s < n; ++s) {
                if (comp[s] >= 0) continue;
                std::vector<std::size_t> stack = {s};
                comp[s] = comps;
                while (!stack.empty()) {
                    const std::size_t a = stack.back();
                    stack.pop_back();
                    for (std::size_t b = 0; b < n; ++b)
                        if (comp[b] < 0 && glm::length(all[a].pos - all[b].pos) <= threshold) {
                            comp[b] = comps;
                            stack.push_back(b);
                        }
                }
                ++comps;
            }
            int best = -1;
            std::size_t bestSize = 0;
            std::int64_t bestLabel = 0;
            for (int c = 0; c < comps; ++c) {
                std::size_t size = 0;
                std::int64_t label = std::numeric_limits<std::int64_t>::max();
                for (std::size_t i = 0; i < n; ++i)
                    if (comp[i] == c) ++size, label = std::min(label, all[i].label);
                if (size > bestSize || (size == bestSize && label < bestLabel)) best = c, bestSize = size, bestLabel = label;
            }
            for (std::size_t i = 0; i < n; ++i) kept[i] = comp[i] == best;
        }
        std::vector<Near> k;
        for (std::size_t i = 0; i < n; ++i)
            if (kept[i]) k.push_back(all[i]);
        if (p_.aggregation == Aggregation::Nearest) {
            out = k.front().pos;
        } else if (p_.aggregation == Aggregation::Median) {
            std::vector<double> xs, ys;
            for (const Near& c : k) xs.push_back(c.pos.x), ys.push_back(c.pos.y);
            std::sort(xs.begin(), xs.end());
            std::sort(ys.begin(), ys.end());
            const std::size_t m = xs.size();
            out = m % 2 ? glm::dvec2(xs[m / 2], ys[m / 2])
                        : glm::dvec2(0.5 * (xs[m / 2 - 1] + xs[m / 2]), 0.5 * (ys[m / 2 - 1] + ys[m / 2]));
        } else {
            double dmax = 0;
            for (const Near& c : k) dmax = std::max(dmax, c.d);
            glm::dvec2 sum(0.0);
            double wsum = 0;
            for (const Near& c : k) {
                const double w = dmax > 0 ? 1.0 / (c.d + 1e-3 * dmax) : 1.0;
                sum += w * c.pos;
                wsum += w;
            }
            out = sum / wsum;
        }
        return true;
    }

private:
    struct Point {
        std::vector<float> x;
        std::int64_t label;
        glm::dvec2 sum;
        int members;
    };
    int dims_;
    FullDataParams p_;
    std::vector<Point> points_;
};

// Every sample of every planned ray resolved by brute force with the plain estimator (no index,
// no strategies, no batches).
inline std::vector<glm::vec2> oraclePositions(const Volume& v, const Embedding& e, const RayPlan& plan,
                                              const FullDataParams& params) {
    const PlainEstimator est(v, e, params);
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
