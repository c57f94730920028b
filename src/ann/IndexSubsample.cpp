#include "ann/IndexSubsample.h"

#include <faiss/Clustering.h>
#include <faiss/IndexFlat.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

namespace mvr::ann {
namespace {

constexpr int kIterations = 10;
using Idx = faiss::Index::idx_t;

std::vector<std::int64_t> randomPicks(std::int64_t n, std::int64_t m, std::uint64_t seed) {
    std::vector<std::int64_t> all(static_cast<std::size_t>(n));
    std::iota(all.begin(), all.end(), std::int64_t(0));
    std::mt19937_64 rng(seed);
    for (std::int64_t i = 0; i < m; ++i) { // partial Fisher–Yates: all[0..m) is the sample
        const std::uint64_t span = std::uint64_t(n - i);
        const std::int64_t j = i + std::int64_t(rng() % span);
        std::swap(all[std::size_t(i)], all[std::size_t(j)]);
    }
    all.resize(static_cast<std::size_t>(m));
    std::sort(all.begin(), all.end());
    return all;
}

// Nearest centroid of every point (faiss exact search, k = 1).
std::vector<Idx> assign(const float* x, std::int64_t n, int d, const std::vector<float>& centroids) {
    faiss::IndexFlatL2 index(d);
    index.add(Idx(centroids.size() / std::size_t(d)), centroids.data());
    std::vector<Idx> label(static_cast<std::size_t>(n));
    std::vector<float> dist(static_cast<std::size_t>(n));
    index.search(n, x, 1, dist.data(), label.data());
    return label;
}

std::vector<float> kmeansCentroids(const float* x, std::int64_t n, int d, std::int64_t k, std::uint64_t seed) {
    faiss::ClusteringParameters cp;
    cp.niter = kIterations;
    cp.verbose = false;
    cp.seed = int(seed & 0x7fffffff);
    cp.min_points_per_centroid = 1; // no warning for few points per centroid: medoids want that
    cp.max_points_per_centroid = std::numeric_limits<int>::max() / 2; // train on every point
    faiss::Clustering clus(d, std::size_t(k), cp);
    faiss::IndexFlatL2 index(d);
    clus.train(n, x, index);
    return clus.centroids;
}

// k-means over the rows `rows` of `x` (k < rows.size()), each centroid replaced by its nearest
// member; appends the chosen row numbers to `out`.
void kmeansMedoids(const float* x, const std::vector<std::int64_t>& rows, int d, std::int64_t k, std::uint64_t seed,
                   std::vector<std::int64_t>& out) {
    const std::int64_t n = std::int64_t(rows.size());
    if (k >= n) {
        out.insert(out.end(), rows.begin(), rows.end());
        return;
    }
    std::vector<float> sub(std::size_t(n) * std::size_t(d));
    for (std::int64_t i = 0; i < n; ++i)
        std::copy_n(x + std::size_t(rows[std::size_t(i)]) * std::size_t(d), d, sub.data() + std::size_t(i) * std::size_t(d));
    const std::vector<float> c = kmeansCentroids(sub.data(), n, d, k, seed);
    const std::vector<Idx> label = assign(sub.data(), n, d, c);
    std::vector<std::int64_t> best(std::size_t(k), -1);
    std::vector<double> bestDist(std::size_t(k), std::numeric_limits<double>::infinity());
    for (std::int64_t i = 0; i < n; ++i) { // ascending i: a tie keeps the smaller row
        const Idx j = label[std::size_t(i)];
        if (j < 0) continue;
        const float* p = sub.data() + std::size_t(i) * std::size_t(d);
        const float* q = c.data() + std::size_t(j) * std::size_t(d);
        double s = 0;
        for (int t = 0; t < d; ++t) s += (double(p[t]) - q[t]) * (double(p[t]) - q[t]);
        if (s < bestDist[std::size_t(j)]) {
            bestDist[std::size_t(j)] = s;
            best[std::size_t(j)] = rows[std::size_t(i)];
        }
    }
    for (std::int64_t b : best)
        if (b >= 0) out.push_back(b);
}

std::vector<std::int64_t> kmeansPicks(const float* x, std::int64_t n, int d, std::int64_t m, std::uint64_t seed,
                                      ProgressReporter& report) {
    std::vector<std::int64_t> out;
    out.reserve(std::size_t(m));
    if (m <= kFlatKMeansMax) {
        std::vector<std::int64_t> rows(static_cast<std::size_t>(n));
        std::iota(rows.begin(), rows.end(), std::int64_t(0));
        kmeansMedoids(x, rows, d, m, seed, out);
    } else {
        const std::int64_t coarse = std::max<std::int64_t>(2, std::llround(std::sqrt(double(m))));
        const std::vector<Idx> label = assign(x, n, d, kmeansCentroids(x, n, d, coarse, seed));
        std::vector<std::vector<std::int64_t>> members(static_cast<std::size_t>(coarse));
        for (std::int64_t i = 0; i < n; ++i) members[std::size_t(label[std::size_t(i)])].push_back(i);
        // Largest remainders: share_c = m·n_c/n, floored, at least 1; the rest by descending remainder.
        std::vector<std::int64_t> share(std::size_t(coarse), 0);
        std::vector<std::pair<double, std::int64_t>> rest;
        std::int64_t given = 0;
        for (std::int64_t c = 0; c < coarse; ++c) {
            const std::int64_t nc = std::int64_t(members[std::size_t(c)].size());
            if (nc == 0) continue;
            const double exact = double(m) * double(nc) / double(n);
            share[std::size_t(c)] = std::clamp<std::int64_t>(std::int64_t(exact), 1, nc);
            given += share[std::size_t(c)];
            rest.emplace_back(exact - std::floor(exact), c);
        }
        std::stable_sort(rest.begin(), rest.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
        for (std::size_t i = 0; given < m && i < rest.size(); ++i) {
            const std::int64_t c = rest[i].second;
            if (share[std::size_t(c)] < std::int64_t(members[std::size_t(c)].size())) {
                ++share[std::size_t(c)];
                ++given;
            }
        }
        std::int64_t done = 0;
        for (std::int64_t c = 0; c < coarse; ++c) {
            if (share[std::size_t(c)] > 0)
                kmeansMedoids(x, members[std::size_t(c)], d, share[std::size_t(c)], seed + std::uint64_t(c) + 1, out);
            done += std::int64_t(members[std::size_t(c)].size());
            report.update(done);
        }
    }
    std::sort(out.begin(), out.end());
    return out;
}

} // namespace

std::string SubsamplePlan::describe() const {
    if (!active()) return "off";
    return std::string(indexSubsampleName(method)) + "(m=" + std::to_string(points) + ",seed=" + std::to_string(seed) +
           ",iter=" + std::to_string(kIterations) + ")";
}

IndexSubsample effectiveSubsample(const FullDataParams& params, std::int64_t keptVoxels) {
    if (params.indexSubsample == IndexSubsample::Auto && keptVoxels <= kAutoSubsampleAbove) return IndexSubsample::Off;
    return params.indexSubsample;
}

SubsamplePlan planSubsample(const FullDataParams& params, std::int64_t n) {
    SubsamplePlan plan;
    plan.points = n;
    IndexSubsample method = params.indexSubsample;
    if (method == IndexSubsample::Auto) method = n > kAutoSubsampleAbove ? kAutoMethod : IndexSubsample::Off;
    if (method == IndexSubsample::Off || n <= 1) return plan;
    const double f = params.indexSubsampleFraction;
    if (!(f > 0.0 && f <= 1.0))
        throw std::invalid_argument("index_subsample_fraction must be in (0, 1], got " + std::to_string(f));
    const std::int64_t m = std::max<std::int64_t>(1, std::llround(f * double(n)));
    if (m >= n) return plan;
    plan.method = method;
    plan.points = m;
    return plan;
}

std::vector<std::int64_t> chooseSubsample(const float* data, std::int64_t n, int d, const SubsamplePlan& plan,
                                          const ProgressFn& progress) {
    if (n < 0 || d < 1) throw std::invalid_argument("chooseSubsample: bad sizes");
    if (!plan.active() || plan.points >= n) {
        std::vector<std::int64_t> all(static_cast<std::size_t>(n));
        std::iota(all.begin(), all.end(), std::int64_t(0));
        return all;
    }
    if (plan.points < 1) throw std::invalid_argument("chooseSubsample: a subsample needs at least one point");
    ProgressReporter report(progress, "subsample", n);
    std::vector<std::int64_t> picks = plan.method == IndexSubsample::Random
                                          ? randomPicks(n, plan.points, plan.seed)
                                          : kmeansPicks(data, n, d, plan.points, plan.seed, report);
    report.finish();
    return picks;
}

} // namespace mvr::ann
