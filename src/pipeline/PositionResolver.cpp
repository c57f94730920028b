#include "pipeline/PositionResolver.h"

#include "ann/ThreadCount.h"
#include "pipeline/Footprint.h"
#include "pipeline/RayCompositor.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

namespace mvr::pipeline {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

enum RowKind : std::uint8_t { kAir = 0, kTight = 1, kCorner = 2, kSearch = 3, kAirSearch = 4 };

// searchByCell's boxes: a box (the cell, then its halves per axis, …) of at least kBoxRows rows
// is restricted (MixtureSearch::restrict), one of at least kSplitRows is split again, down to
// boxes of 2^-kBoxDepth of the cell per axis.
constexpr int kBoxRows = 16;
constexpr int kSplitRows = 48;
constexpr int kBoxDepth = 4;

} // namespace

PositionResolver::PositionResolver(const Volume& volume, const SearchResources& resources, const FullDataParams& params)
    : volume_(volume), res_(resources), params_(params), estimator_(EstimatorParams::from(params)) {}

std::int64_t PositionResolver::searchByCell(std::int64_t nq, const glm::dvec3* points, const float* values,
                                           ResolveCounts& counts) {
    const ann::MixtureSearch& mix = *res_.mixture();
    const int threads = ann::resolveThreads(params_.threads);
    const int d = volume_.dims();
    const int k = params_.k;
    const VolumeSize size = volume_.size();
    byCell_.assign(std::size_t(nq), 0);
    // Only real searches: air rows searched for the reference's cost (skipMasked off) have no point.
    cellRows_.clear();
    for (std::int64_t q = 0; q < nq; ++q) {
        const std::int64_t i = queryRow_[std::size_t(q)];
        if (cls_[std::size_t(i)] == kSearch) cellRows_.push_back({cellOf(points[i], size), q});
    }
    std::sort(cellRows_.begin(), cellRows_.end());
    groups_.clear();
    for (std::size_t a = 0; a < cellRows_.size();) {
        std::size_t b = a + 1;
        while (b < cellRows_.size() && cellRows_[b].first == cellRows_[a].first) ++b;
        groups_.push_back({a, b});
        a = b;
    }
    std::int64_t done = 0, inSubBox = 0;
#pragma omp parallel num_threads(threads) reduction(+ : done, inSubBox)
    {
        ann::MixtureSearch::Scratch scratch;
        std::vector<ann::MixtureSearch::Subset> subsets(std::size_t(kBoxDepth) + 1); // one per box level
        std::vector<float> anchors(std::size_t(ann::MixtureSearch::kMaxAnchors) * std::size_t(d));
        struct Item {
            float frac[3]; // the row's position in the cell (Footprint::frac)
            float w[8];    // its anchor weights, as the collector weighs the corners
            std::int64_t q;
        };
        std::vector<Item> items;
        std::vector<std::pair<int, Item>> sorted;
#pragma omp for schedule(dynamic, 1)
        for (std::int64_t g = 0; g < std::int64_t(groups_.size()); ++g) {
            const auto [a, b] = groups_[std::size_t(g)];
            // The cell's distinct unmasked corner voxels are the anchors (clamped faces repeat one).
            std::int64_t corners[8], anchor[8];
            cellCorners(cellRows_[a].first, size, corners);
            int m = 0, slot[8];
            bool masked = false;
            for (int c = 0; c < 8; ++c) {
                const std::int64_t v = corners[c];
                slot[c] = -1;
                if (volume_.masked(v)) {
                    masked = true;
                    continue;
                }
                const int j = int(std::find(anchor, anchor + m, v) - anchor);
                if (j == m) {
                    std::copy_n(volume_.voxel(v), d, anchors.data() + std::size_t(m) * std::size_t(d));
                    anchor[m++] = v;
                }
                slot[c] = j;
            }
            if (m == 0 || !ann::MixtureSearch::pays(m, d, std::int64_t(b - a))) continue;
            mix.setAnchors(anchors.data(), m, scratch);
            items.clear();
            for (std::size_t r = a; r < b; ++r) {
                const std::int64_t q = cellRows_[r].second;
                // The collector's weights: trilinear, masked corners 0, normalised by their sum o.
                const Footprint fp = footprint(points[queryRow_[std::size_t(q)]], size);
                double wd[8] = {}, o = 0.0;
                bool inCell = true;
                for (int c = 0; c < 8 && inCell; ++c) {
                    if (volume_.masked(fp.voxel[c])) continue;
                    const int j = int(std::find(anchor, anchor + m, fp.voxel[c]) - anchor);
                    inCell = j < m; // footprint() and cellCorners() agree; never trust it blindly
                    if (inCell) wd[j] += fp.weight[c];
                    o += fp.weight[c];
                }
                if (!inCell) continue;
                Item it{{float(fp.frac[0]), float(fp.frac[1]), float(fp.frac[2])}, {}, q};
                for (int j = 0; j < m; ++j) it.w[j] = float(wd[j] / o);
                items.push_back(it);
            }
            const auto searchRows = [&](std::size_t i0, std::size_t i1, const ann::MixtureSearch::Subset* sub,
                                        int depth) {
                if (depth > 0) inSubBox += std::int64_t(i1 - i0);
                for (std::size_t i = i0; i < i1; ++i) {
                    const std::int64_t q = items[i].q;
                    if (i + 1 < i1) { // the next row's data: a cold line of the collector's output by now
                        const char* next = reinterpret_cast<const char*>(values + queryRow_[std::size_t(items[i + 1].q)] * d);
                        for (std::size_t at = 0; at < std::size_t(d) * sizeof(float); at += 64) __builtin_prefetch(next + at);
                    }
                    mix.search(items[i].w, values + queryRow_[std::size_t(q)] * d, k, labels_.data() + q * k,
                               dist_.data() + q * k, scratch, sub);
                    byCell_[std::size_t(q)] = 1;
                    ++done;
                }
            };
            if (masked) { // the weights are not multilinear in the position: no boxes
                searchRows(0, items.size(), nullptr, 0);
                continue;
            }
            // Boxes: without a masked corner a row's weights are trilinear in its position in the
            // cell, so the rows of a box of the cell are convex combinations of the box corners'
            // weights, and only the points MixtureSearch::restrict keeps for the box can be their
            // neighbours (the same result as scanning all). Octree-like: a box of enough rows is
            // restricted from its parent's points and split while it has many; a clamped axis
            // (a face's half cell repeats its corners) is never split.
            int axes[3], na = 0;
            for (int ax = 0; ax < 3; ++ax)
                if (corners[0] != corners[1 << ax]) axes[na++] = ax;
            const auto boxes = [&](auto& self, std::size_t i0, std::size_t i1, const float* origin, float h,
                                   const ann::MixtureSearch::Subset* from, int depth) -> void {
                if (i1 - i0 < std::size_t(kBoxRows)) return searchRows(i0, i1, from, depth - 1);
                float vw[8 * 8];
                const int nv = 1 << na;
                for (int v = 0; v < nv; ++v) {
                    double f[3] = {0.0, 0.0, 0.0};
                    for (int j = 0; j < na; ++j) f[axes[j]] = double(origin[axes[j]]) + (((v >> j) & 1) ? double(h) : 0.0);
                    double wd[8] = {};
                    for (int c = 0; c < 8; ++c)
                        wd[slot[c]] += ((c & 1) ? f[0] : 1 - f[0]) * ((c & 2) ? f[1] : 1 - f[1]) * ((c & 4) ? f[2] : 1 - f[2]);
                    for (int j = 0; j < m; ++j) vw[v * m + j] = float(wd[j]);
                }
                ann::MixtureSearch::Subset& mine = subsets[std::size_t(depth)];
                mix.restrict(vw, nv, k, scratch, from, mine);
                if (depth == kBoxDepth || i1 - i0 < std::size_t(kSplitRows) || na == 0)
                    return searchRows(i0, i1, &mine, depth);
                const float half = 0.5f * h;
                sorted.clear();
                for (std::size_t i = i0; i < i1; ++i) {
                    int child = 0;
                    for (int j = 0; j < na; ++j)
                        child |= (items[i].frac[axes[j]] >= origin[axes[j]] + half ? 1 : 0) << j;
                    sorted.push_back({child, items[i]});
                }
                std::stable_sort(sorted.begin(), sorted.end(),
                                 [](const auto& x, const auto& y) { return x.first < y.first; });
                std::size_t starts[9] = {}, at = 0;
                for (int child = 0; child < nv; ++child) {
                    starts[child] = i0 + at;
                    while (at < sorted.size() && sorted[at].first == child) {
                        items[i0 + at] = sorted[at].second;
                        ++at;
                    }
                }
                starts[nv] = i1;
                for (int child = 0; child < nv; ++child) {
                    float o[3] = {origin[0], origin[1], origin[2]};
                    for (int j = 0; j < na; ++j)
                        if ((child >> j) & 1) o[axes[j]] += half;
                    self(self, starts[child], starts[child + 1], o, half, &mine, depth + 1);
                }
            };
            const float zero[3] = {0.f, 0.f, 0.f};
            boxes(boxes, 0, items.size(), zero, 1.f, nullptr, 0);
        }
    }
    counts.byCell += done;
    counts.inSubBox += inSubBox;
    return nq - done;
}

std::int64_t PositionResolver::refine(std::int64_t nq, int k, int d, const LabelPositions& positions) {
    if (!params_.refines() || res_.mixture()) return 0;
    // The backend actually searching (the exact-search rule may have replaced it).
    const AnnBackend used = res_.index().index->backend();
    if (used != AnnBackend::Hnsw && used != AnnBackend::FaissHnsw) return 0;
    const double t2 = params_.refineSpread * params_.refineSpread;
    redo_.clear();
    for (std::int64_t q = 0; q < nq; ++q) {
        if (cls_[std::size_t(queryRow_[std::size_t(q)])] != kSearch) continue;
        const std::int64_t* lab = labels_.data() + q * k;
        if (lab[0] < 0 || lab[0] >= positions.size()) continue;
        const glm::dvec2 p0 = positions.at(lab[0]);
        double spread = 0.0;
        for (int j = 1; j < k; ++j) {
            if (lab[j] < 0 || lab[j] >= positions.size()) continue;
            const glm::dvec2 dp = positions.at(lab[j]) - p0;
            spread = std::max(spread, dp.x * dp.x + dp.y * dp.y);
        }
        if (spread > t2) redo_.push_back(q);
    }
    const std::int64_t n = std::int64_t(redo_.size());
    if (n == 0) return 0;
    restQueries_.resize(std::size_t(n) * std::size_t(d));
    restLabels_.resize(std::size_t(n) * std::size_t(k));
    restDist_.resize(restLabels_.size());
    for (std::int64_t j = 0; j < n; ++j)
        std::copy_n(queries_.data() + redo_[std::size_t(j)] * d, d, restQueries_.data() + j * d);
    ann::SearchParams wide = ann::SearchParams::from(params_);
    wide.ef = params_.refineEf;
    ann::NeighborIndex& index = *res_.index().index;
    index.setSearchParams(wide);
    index.search(restQueries_.data(), n, k, restLabels_.data(), restDist_.data(), params_.threads);
    index.setSearchParams(ann::SearchParams::from(params_));
    for (std::int64_t j = 0; j < n; ++j) {
        const std::int64_t q = redo_[std::size_t(j)];
        std::copy_n(restLabels_.data() + j * k, k, labels_.data() + q * k);
        std::copy_n(restDist_.data() + j * k, k, dist_.data() + q * k);
    }
    return n;
}

bool PositionResolver::estimateFromRow(const PositionEstimator& est, const LabelPositions& positions,
                                       const std::int64_t* labels, const float* sqDist, int k, glm::dvec2& out) {
    // Candidate has default member initialisers: an array of kMaxCandidates (8 KiB) would be
    // initialised on every row, the most this costs for the few neighbours a row has.
    const auto run = [&](Candidate* c) {
        int m = 0;
        for (int j = 0; j < k && m < PositionEstimator::kMaxCandidates; ++j) {
            if (labels[j] < 0 || labels[j] >= positions.size()) continue;
            c[m++] = {labels[j], std::sqrt(double(std::max(sqDist[j], 0.f))), positions.at(labels[j])};
        }
        return est.estimate(std::span<const Candidate>(c, std::size_t(m)), out);
    };
    constexpr int kFew = 16;
    if (k <= kFew) {
        std::array<Candidate, kFew> c;
        return run(c.data());
    }
    std::vector<Candidate> c(std::size_t(std::min(k, PositionEstimator::kMaxCandidates)));
    return run(c.data());
}

void PositionResolver::resolve(std::int64_t n, const glm::dvec3* points, const float* values, const float* weights,
                               glm::vec2* out, SampleClass* classes, ResolveCounts& counts, ResolveTimings& timings) {
    if (n <= 0) return;
    const int threads = ann::resolveThreads(params_.threads);
    const int d = volume_.dims();
    const int k = params_.k;
    const VolumeSize size = volume_.size();
    const TightCellMap* tight = params_.skipTightCells ? res_.tightCells() : nullptr;
    // Where searches are exact and shared per cell (SearchResources::mixture) a search costs about
    // what the corner test costs, so samples get the exact answer instead of the corners'.
    const bool seed = params_.seedFromCorner && !res_.mixture();
    const double tau2 = std::pow(params_.tightCellDataEps * res_.dataSpread(), 2.0);
    const double embR2 = params_.tightCellEmbeddingEps * params_.tightCellEmbeddingEps;
    const Embedding& own = res_.ownPositions();
    const LabelPositions& labelPos = res_.labelPositions();
    cls_.resize(std::size_t(n));

    auto t0 = Clock::now();
#pragma omp parallel for num_threads(threads) schedule(dynamic, 256)
    for (std::int64_t i = 0; i < n; ++i) {
        if (weights[i] < 0.5f) {
            cls_[std::size_t(i)] = params_.skipMasked ? kAir : kAirSearch;
            out[i] = glm::vec2(kAirPosition);
            continue;
        }
        const Footprint fp = footprint(points[i], size);
        if (tight && tight->tight(fp.cell)) {
            // o ≥ ½: this is not an air sample. Without a masked corner no mask lookups are needed.
            out[i] = interpolateOwn(fp, own, tight->tightUnmasked(fp.cell) ? nullptr : &volume_);
            cls_[std::size_t(i)] = kTight;
            continue;
        }
        if (seed) {
            std::array<Candidate, 8> cand;
            int m = 0;
            const float* x = values + i * d;
            for (int c = 0; c < 8; ++c) {
                const std::int64_t v = fp.voxel[c];
                if (volume_.masked(v)) continue;
                bool dup = false;
                for (int j = 0; j < m && !dup; ++j) dup = cand[std::size_t(j)].label == v;
                if (dup) continue;
                const float* y = volume_.voxel(v);
                double s = 0.0;
                for (int j = 0; j < d; ++j) {
                    const double t = double(x[j]) - double(y[j]);
                    s += t * t;
                }
                cand[std::size_t(m++)] = {v, s, glm::dvec2(0.0)};
            }
            // Insertion sort by (distance, label): at most 8 entries.
            for (int a = 1; a < m; ++a)
                for (int b = a; b > 0; --b) {
                    Candidate& lo = cand[std::size_t(b - 1)];
                    Candidate& hi = cand[std::size_t(b)];
                    if (hi.distance < lo.distance || (hi.distance == lo.distance && hi.label < lo.label))
                        std::swap(lo, hi);
                    else
                        break;
                }
            if (m > 0 && cand[0].distance <= tau2) {
                // Only the corners that look like the sample (within τ of the nearest one) vote: at
                // a boundary the corners of the other side must not. And they must agree in the
                // embedding (all within embEps of their mean): then any voxel this close to them in
                // data space lands in the same place, which is what makes skipping the search safe.
                // Where nearby voxels scatter in the embedding (noisy real data) the sample is searched.
                const double limit = std::pow(std::sqrt(cand[0].distance) + std::sqrt(tau2), 2.0);
                int near = 1;
                while (near < m && cand[std::size_t(near)].distance <= limit) ++near;
                glm::dvec2 mean(0.0);
                for (int j = 0; j < near; ++j) {
                    cand[std::size_t(j)].position = labelPos.at(cand[std::size_t(j)].label);
                    mean += cand[std::size_t(j)].position;
                }
                mean /= double(near);
                bool coherent = true;
                for (int j = 0; j < near && coherent; ++j) {
                    const glm::dvec2 dq = cand[std::size_t(j)].position - mean;
                    coherent = dq.x * dq.x + dq.y * dq.y <= embR2;
                }
                const int use = coherent ? std::min(near, k) : 0;
                for (int j = 0; j < use; ++j) cand[std::size_t(j)].distance = std::sqrt(cand[std::size_t(j)].distance);
                glm::dvec2 p;
                if (use > 0 && estimator_.estimate(std::span<const Candidate>(cand.data(), std::size_t(use)), p)) {
                    out[i] = glm::vec2(p);
                    cls_[std::size_t(i)] = kCorner;
                    continue;
                }
            }
        }
        cls_[std::size_t(i)] = kSearch;
    }
    queryRow_.clear();
    for (std::int64_t i = 0; i < n; ++i)
        if (cls_[std::size_t(i)] >= kSearch) queryRow_.push_back(i);

    const std::int64_t nq = std::int64_t(queryRow_.size());
    timings.classifySeconds += since(t0);

    t0 = Clock::now();
    labels_.resize(std::size_t(nq) * std::size_t(k));
    dist_.resize(labels_.size());
    // The rows shared per cell read their data where the collector wrote it; only the rows left
    // for the index are gathered into one contiguous block (every row when there is no mixture).
    const std::int64_t rest = res_.mixture() ? searchByCell(nq, points, values, counts) : nq;
    const double cellSeconds = since(t0);
    if (rest > 0) {
        const bool all = rest == nq;
        auto g0 = Clock::now();
        restRow_.clear();
        for (std::int64_t q = 0; q < nq; ++q)
            if (all || !byCell_[std::size_t(q)]) restRow_.push_back(q);
        queries_.resize(std::size_t(rest) * std::size_t(d));
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1024)
        for (std::int64_t j = 0; j < rest; ++j)
            std::copy_n(values + queryRow_[std::size_t(restRow_[std::size_t(j)])] * d, d, queries_.data() + j * d);
        timings.classifySeconds += since(g0);
        g0 = Clock::now();
        if (!all) {
            restLabels_.resize(std::size_t(rest) * std::size_t(k));
            restDist_.resize(restLabels_.size());
        }
        // One batched call, outside any OpenMP region of ours (nested thread pools made faiss ~10× slower).
        res_.index().index->setSearchParams(ann::SearchParams::from(params_));
        res_.index().index->search(queries_.data(), rest, k, all ? labels_.data() : restLabels_.data(),
                                   all ? dist_.data() : restDist_.data(), params_.threads);
        if (!all) {
            // Scattered back to the rows searchByCell left.
            for (std::int64_t j = 0; j < rest; ++j) {
                const std::int64_t q = restRow_[std::size_t(j)];
                std::copy_n(restLabels_.data() + j * k, k, labels_.data() + q * k);
                std::copy_n(restDist_.data() + j * k, k, dist_.data() + q * k);
            }
        }
        timings.searchSeconds += since(g0);
    }
    t0 = Clock::now();
    counts.refined += refine(nq, k, d, labelPos);
    timings.searchSeconds += cellSeconds + since(t0);

    t0 = Clock::now();
#pragma omp parallel for num_threads(threads) schedule(dynamic, 256)
    for (std::int64_t q = 0; q < nq; ++q) {
        const std::int64_t i = queryRow_[std::size_t(q)];
        if (cls_[std::size_t(i)] == kAirSearch) continue; // searched for the reference's cost, then air
        glm::dvec2 p;
        if (estimateFromRow(estimator_, labelPos, labels_.data() + q * k, dist_.data() + q * k, k, p)) {
            out[i] = glm::vec2(p);
        } else {
            out[i] = glm::vec2(kAirPosition);
            cls_[std::size_t(i)] = kAir; // no neighbour at all (an index of fully masked data)
        }
    }
    timings.estimateSeconds += since(t0);

    std::int64_t air = 0, airSearched = 0, tightN = 0, corner = 0, searched = 0;
#pragma omp parallel for num_threads(threads) schedule(dynamic, 4096) reduction(+ : air, airSearched, tightN, corner, searched)
    for (std::int64_t i = 0; i < n; ++i) {
        const std::uint8_t c = cls_[std::size_t(i)];
        switch (c) {
        case kAir: ++air; break;
        case kAirSearch: ++air, ++airSearched; break;
        case kTight: ++tightN; break;
        case kCorner: ++corner; break;
        default: ++searched; break;
        }
        if (classes) {
            classes[i] = c == kTight     ? SampleClass::Tight
                         : c == kCorner  ? SampleClass::Corner
                         : c == kSearch  ? SampleClass::Searched
                                         : SampleClass::Air;
        }
    }
    counts.air += air;
    counts.airSearched += airSearched;
    counts.tight += tightN;
    counts.corner += corner;
    counts.searched += searched;
}

} // namespace mvr::pipeline
