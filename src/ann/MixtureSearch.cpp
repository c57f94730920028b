#include "ann/MixtureSearch.h"

#include "ann/WideClones.h"

#include <algorithm>
#if defined(__SSE2__)
#include <immintrin.h>
#endif
#include <array>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

// The axpys run twice as wide with AVX2 (checked at load time; the default clone is SSE2).

namespace mvr::ann {

MixtureSearch::MixtureSearch(std::vector<float> data, int d, std::vector<std::int64_t> labels)
    : n_(d >= 1 ? std::int64_t(data.size()) / d : 0), d_(d), data_(std::move(data)), labels_(std::move(labels)),
      columns_(data_.size()) {
    const std::int64_t n = n_;
    if (d < 1 || data_.size() != std::size_t(n) * std::size_t(d) || std::int64_t(labels_.size()) != n)
        throw std::invalid_argument("MixtureSearch: need whole points of d ≥ 1 values and one label each");
    for (std::int64_t p = 0; p < n; ++p)
        for (int j = 0; j < d; ++j)
            columns_[std::size_t(j) * std::size_t(n) + std::size_t(p)] = data_[std::size_t(p) * std::size_t(d) + std::size_t(j)];
}

MVR_WIDE_CLONES void MixtureSearch::setAnchors(const float* anchors, int m, Scratch& s) const {
    if (m < 1 || m > kMaxAnchors) throw std::invalid_argument("MixtureSearch: 1 to 8 anchors");
    s.m = m;
    const std::size_t n = std::size_t(n_);
    // Anchor 0 is the origin: near the cell the candidates' norms are small, so the expansion
    // keeps its relative accuracy where the neighbours are decided (no ‖p‖² of a data offset).
    s.dots.assign(std::size_t(std::max(m - 1, 1)) * n, 0.f);
    s.norms.assign(n, 0.f);
    s.acc.resize(std::min<std::size_t>(n, kBlock));
    const float* a0 = anchors;
    float f[kMaxAnchors];
    double spread[kMaxAnchors] = {};
    for (int j = 0; j < d_; ++j) {
        for (int c = 1; c < m; ++c) {
            f[c] = anchors[std::size_t(c) * std::size_t(d_) + std::size_t(j)] - a0[j];
            spread[c] += double(f[c]) * double(f[c]);
        }
        const float o = a0[j];
        const float* __restrict col = columns_.data() + std::size_t(j) * n;
        float* __restrict nrm = s.norms.data();
        for (std::size_t p = 0; p < n; ++p) {
            const float t = col[p] - o;
            nrm[p] += t * t;
        }
        for (int c = 1; c < m; ++c) {
            const float fc = f[c];
            float* __restrict dc = s.dots.data() + std::size_t(c - 1) * n;
            for (std::size_t p = 0; p < n; ++p) dc[p] += fc * (col[p] - o);
        }
    }
    for (int c = 0; c < m; ++c) s.anchorSq[c] = float(spread[c]);
}

namespace {

using Best = std::array<std::pair<float, std::int64_t>, MixtureSearch::kMaxK + MixtureSearch::kSlack>;

// Inserts (v, p) into the ascending list best[0, have) of at most `want` entries.
inline void insert(Best& best, int& have, int want, float v, std::int64_t p) {
    int a = have < want ? have++ : want - 1;
    while (a > 0 && best[std::size_t(a - 1)].first > v) {
        best[std::size_t(a)] = best[std::size_t(a - 1)];
        --a;
    }
    best[std::size_t(a)] = {v, p};
}

constexpr int kLanes = 8;

// ExactIndex::squaredDistance(x, rows[l], d) for eight rows at once: each lane sums its terms in
// dimension order exactly like the oracle (no FMA: -ffp-contract=off), so the values are the
// same bit for bit; the eight independent sums hide the latency of the oracle's one serial chain
// (d dependent additions).
inline void squaredDistances(const float* x, const float* const* rows, int d, float* out) {
    float s[kLanes] = {};
    for (int j = 0; j < d; ++j) {
        const float xj = x[j];
        for (int l = 0; l < kLanes; ++l) {
            const float t = xj - rows[l][j];
            s[l] += t * t;
        }
    }
    for (int l = 0; l < kLanes; ++l) out[l] = s[l];
}

// acc[p] = norms[p] + Σ_{c≥1} f[c] · dots[(c − 1) · stride + p] for p < len: with y = · − a_0 and
// f = −2 w that is ‖p_y‖² − 2 x_y·p_y, x_y = Σ_{c≥1} w_c (a_c − a_0) (Σ w = 1); ‖x_y‖² is the
// same for every p. Eight points at a time in registers, every anchor's term added in order (the
// same operations per point as one pass per anchor, so the same values; one store per point).
inline void expanded(const float* __restrict norms, const float* __restrict dots, std::size_t stride, std::size_t len,
                     const float* f, int m, float* __restrict acc) {
    std::size_t p8 = 0;
    for (; p8 + 8 <= len; p8 += 8) {
        float v[8];
        for (int l = 0; l < 8; ++l) v[l] = norms[p8 + std::size_t(l)];
        for (int c = 1; c < m; ++c) {
            const float fc = f[c];
            const float* __restrict dc = dots + std::size_t(c - 1) * stride + p8;
            for (int l = 0; l < 8; ++l) v[l] += fc * dc[l];
        }
        for (int l = 0; l < 8; ++l) acc[p8 + std::size_t(l)] = v[l];
    }
    for (; p8 < len; ++p8) {
        float v = norms[p8];
        for (int c = 1; c < m; ++c) v += f[c] * dots[std::size_t(c - 1) * stride + p8];
        acc[p8] = v;
    }
}

// Offers acc[0, len) (point b0 + p) to the ascending list of the best `want`; four at a time past
// the first `want`.
inline void offer(const float* acc, std::size_t len, std::size_t b0, int want, Best& best, int& have, float& worst) {
    std::size_t p = 0;
    for (; p < len && have < want; ++p) insert(best, have, want, acc[p], std::int64_t(b0 + p));
    if (have == want) worst = best[std::size_t(want - 1)].first;
#if defined(__SSE2__)
    for (; p + 4 <= len; p += 4) {
        const int mask = _mm_movemask_ps(_mm_cmplt_ps(_mm_loadu_ps(acc + p), _mm_set1_ps(worst)));
        if (!mask) continue;
        for (int j = 0; j < 4; ++j) {
            const float v = acc[p + std::size_t(j)];
            if (!(mask & (1 << j)) || !(v < worst)) continue;
            insert(best, have, want, v, std::int64_t(b0 + p + std::size_t(j)));
            worst = best[std::size_t(want - 1)].first;
        }
    }
#endif
    for (; p < len; ++p) {
        if (!(acc[p] < worst)) continue;
        insert(best, have, want, acc[p], std::int64_t(b0 + p));
        worst = best[std::size_t(want - 1)].first;
    }
}

} // namespace

MVR_WIDE_CLONES void MixtureSearch::restrict(const float* vertices, int nv, int k, Scratch& s, const Subset* from,
                                             Subset& out) const {
    if (k < 1 || k > kMaxK) throw std::invalid_argument("MixtureSearch: k must be in 1…" + std::to_string(kMaxK));
    if (nv < 1 || nv > kMaxVertices) throw std::invalid_argument("MixtureSearch: 1 to 8 vertices");
    if (from && (from->m != s.m || from == &out)) throw std::invalid_argument("MixtureSearch: restrict from another subset");
    const std::size_t n = from ? from->ids.size() : std::size_t(n_);
    const float* norms = from ? from->norms.data() : s.norms.data();
    const float* dots = from ? from->dots.data() : s.dots.data();
    const int m = s.m;
    s.lo.resize(n);
    s.hi.resize(n);
    float* __restrict acc = s.acc.data();
    // The k smallest of the largest vertex values bound the k-th distance of every query in the hull.
    std::array<float, kMaxK> top{};
    int have = 0;
    float scale = 0.f;
    for (std::size_t b0 = 0; b0 < n; b0 += kBlock) {
        const std::size_t len = std::min(kBlock, n - b0);
        float* __restrict lo = s.lo.data() + b0;
        float* __restrict hi = s.hi.data() + b0;
        for (int v = 0; v < nv; ++v) {
            const float* wv = vertices + std::size_t(v) * std::size_t(m);
            float f[kMaxAnchors];
            // The same ranking plus a term common to all points: Σ_c w_c ‖a_c − p‖² (= ‖x − p‖² + the
            // mixture's own spread Σ_c w_c ‖a_c − x‖²). Its vertex bounds are far tighter than the
            // expanded distance's, whose common part −‖x_y‖² bends across the box.
            float common = 0.f;
            for (int c = 0; c < m; ++c) {
                f[c] = -2.f * wv[c];
                common += wv[c] * s.anchorSq[c];
            }
            expanded(norms + b0, dots + b0, n, len, f, m, acc);
            for (std::size_t p = 0; p < len; ++p) {
                const float g = acc[p] + common;
                lo[p] = v == 0 ? g : std::min(lo[p], g);
                hi[p] = v == 0 ? g : std::max(hi[p], g);
            }
        }
        for (std::size_t p = 0; p < len; ++p) {
            scale = std::max(scale, std::max(std::abs(lo[p]), std::abs(hi[p])));
            if (have == k && !(hi[p] < top[std::size_t(k - 1)])) continue;
            int a = have < k ? have++ : k - 1;
            while (a > 0 && top[std::size_t(a - 1)] > hi[p]) {
                top[std::size_t(a)] = top[std::size_t(a - 1)];
                --a;
            }
            top[std::size_t(a)] = hi[p];
        }
    }
    // The expansion rounds at about 1e-7 of the values it sums (a handful of terms): a margin far
    // above that keeps every point whose exact bound reaches the threshold.
    const float bound = have < k ? std::numeric_limits<float>::infinity() : top[std::size_t(k - 1)] + 1e-5f * scale;
    out.ids.clear();
    s.keep.clear();
    for (std::size_t p = 0; p < n; ++p)
        if (s.lo[p] <= bound) s.keep.push_back(std::uint32_t(p));
    const std::size_t c = s.keep.size();
    out.m = m;
    out.ids.resize(c);
    out.norms.resize(c);
    out.dots.resize(std::size_t(std::max(m - 1, 1)) * c);
    for (std::size_t j = 0; j < c; ++j) {
        const std::size_t p = s.keep[j];
        out.ids[j] = from ? from->ids[p] : std::int64_t(p);
        out.norms[j] = norms[p];
    }
    for (int a = 1; a < m; ++a) {
        const float* src = dots + std::size_t(a - 1) * n;
        float* dst = out.dots.data() + std::size_t(a - 1) * c;
        for (std::size_t j = 0; j < c; ++j) dst[j] = src[s.keep[j]];
    }
}

MVR_WIDE_CLONES void MixtureSearch::search(const float* w, const float* x, int k, std::int64_t* outLabels, float* outSqDist,
                           Scratch& s, const Subset* subset) const {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    if (k < 1 || k > kMaxK) throw std::invalid_argument("MixtureSearch: k must be in 1…" + std::to_string(kMaxK));
    if (subset && subset->m != s.m) throw std::invalid_argument("MixtureSearch: the subset is of other anchors");
    // A subset's values are the same as the full arrays' for its points (copied, not recomputed).
    const std::size_t n = subset ? subset->ids.size() : std::size_t(n_);
    const float* norms = subset ? subset->norms.data() : s.norms.data();
    const float* dots = subset ? subset->dots.data() : s.dots.data();
    const int want = std::min<int>(k + kSlack, int(n));
    Best best;
    int have = 0;
    float worst = kInf;
    float f[kMaxAnchors];
    for (int c = 0; c < s.m; ++c) f[c] = -2.f * w[c];
    float* __restrict acc = s.acc.data();
    for (std::size_t b0 = 0; b0 < n; b0 += kBlock) {
        const std::size_t len = std::min(kBlock, n - b0);
        expanded(norms + b0, dots + b0, n, len, f, s.m, acc);
        offer(acc, len, b0, want, best, have, worst);
    }
    // Re-measured with the oracle's formula, then (distance, label) order.
    for (int j0 = 0; j0 < have; j0 += kLanes) {
        const float* rows[kLanes];
        float sq[kLanes];
        const int len = std::min(kLanes, have - j0);
        for (int l = 0; l < kLanes; ++l) {
            if (l >= len) {
                rows[l] = x;
                continue;
            }
            std::int64_t& q = best[std::size_t(j0 + l)].second;
            if (subset) q = subset->ids[std::size_t(q)];
            rows[l] = data_.data() + std::size_t(q) * std::size_t(d_);
        }
        squaredDistances(x, rows, d_, sq);
        for (int l = 0; l < len; ++l) {
            auto& b = best[std::size_t(j0 + l)];
            b = {sq[l], labels_[std::size_t(b.second)]};
        }
    }
    std::sort(best.begin(), best.begin() + have);
    for (int j = 0; j < k; ++j) {
        outLabels[j] = j < have ? best[std::size_t(j)].second : -1;
        outSqDist[j] = j < have ? best[std::size_t(j)].first : kInf;
    }
}

} // namespace mvr::ann
