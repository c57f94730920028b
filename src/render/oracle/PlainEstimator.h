#pragma once
// The full-data oracle's estimator, in the plainest form, sharing no code with
// pipeline/PositionEstimator or PositionResolver (header-only, so the pipeline tests use it without
// linking the renderer): the unique D-vectors of the unmasked voxels (identical vectors are one
// point, labelled by their smallest voxel index, at the mean of their members' normalised
// positions), the k nearest by true Euclidean distance in double (ties by label), the MST filter
// as what cutting the tree at (shortest edge + slack) leaves — the connected components of the
// graph of all pairs within that distance, the shortest MST edge being the shortest pair — and the
// largest component (ties: the one holding the smallest label), then the aggregation
// (pipeline/PositionEstimator.h describes the rules).
#include "core/Embedding.h"
#include "core/RenderSettings.h"
#include "core/Volume.h"

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <vector>

namespace mvr::oracle {

class PlainEstimator {
public:
    PlainEstimator(const Volume& v, const Embedding& e, const FullDataParams& p) : dims_(v.dims()), p_(p) {
        const ValueSpan xy = e.raw();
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
        const std::size_t count = std::min<std::size_t>(all.size(), std::size_t(std::min(p_.k, 256)));
        std::partial_sort(all.begin(), all.begin() + std::ptrdiff_t(count), all.end(),
                          [](const Near& a, const Near& b) { return a.d != b.d ? a.d < b.d : a.label < b.label; });
        all.resize(count);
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
        std::vector<Near> kk;
        for (std::size_t i = 0; i < n; ++i)
            if (kept[i]) kk.push_back(all[i]);
        const std::vector<Near>& k = kk;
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

} // namespace mvr::oracle
