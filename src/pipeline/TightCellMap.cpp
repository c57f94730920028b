#include "pipeline/TightCellMap.h"

#include "ann/ThreadCount.h"
#include "pipeline/Footprint.h"

#include <cmath>
#include <vector>

namespace mvr::pipeline {

double TightCellMap::dataSpread(const Volume& v) {
    const int d = v.dims();
    std::vector<double> sum(std::size_t(d), 0.0), sq(std::size_t(d), 0.0);
    std::int64_t n = 0;
    for (std::int64_t i = 0; i < v.voxelCount(); ++i) {
        if (v.masked(i)) continue;
        const float* x = v.voxel(i);
        for (int j = 0; j < d; ++j) {
            sum[std::size_t(j)] += x[j];
            sq[std::size_t(j)] += double(x[j]) * x[j];
        }
        ++n;
    }
    if (n == 0) return 0.0;
    double var = 0.0;
    for (int j = 0; j < d; ++j) {
        const double m = sum[std::size_t(j)] / double(n);
        var += std::max(0.0, sq[std::size_t(j)] / double(n) - m * m);
    }
    return std::sqrt(var);
}

TightCellMap::TightCellMap(const Volume& v, const Embedding& e, double dataEps, double embeddingEps, int threads) {
    e.requireSize(v.voxelCount());
    key_ = {v.revision(), e.revision(), dataEps, embeddingEps};
    spread_ = dataSpread(v);
    const VolumeSize s = v.size();
    cells_ = cellCount(s);
    bits_.assign(std::size_t((cells_ + 63) / 64), 0);
    full_.assign(bits_.size(), 0);
    const int d = v.dims();
    const double dataR2 = (dataEps * spread_) * (dataEps * spread_);
    const double embR2 = embeddingEps * embeddingEps;
    const std::vector<float> pos = e.normalizedAll();
    std::int64_t count = 0;
    const int t = ann::resolveThreads(threads);
    // Words of 64 cells per iteration, so no two threads write the same word.
#pragma omp parallel for num_threads(t) schedule(dynamic, 256) reduction(+ : count)
    for (std::int64_t w = 0; w < std::int64_t(bits_.size()); ++w) {
        std::uint64_t word = 0, fullWord = 0;
        std::vector<double> mean(std::size_t(d), 0.0);
        for (std::int64_t cell = w * 64; cell < std::min(cells_, (w + 1) * 64); ++cell) {
            std::int64_t c[8];
            cellCorners(cell, s, c);
            // Only the unmasked corners count (the sample's data and position are o-weighted
            // means over them); a cell of masked corners only holds air samples.
            std::int64_t u[8];
            int m = 0;
            for (int k = 0; k < 8; ++k)
                if (!v.masked(c[k])) u[m++] = c[k];
            if (m == 0) continue;
            glm::dvec2 em(0.0);
            for (int k = 0; k < m; ++k) em += glm::dvec2(pos[std::size_t(2 * u[k])], pos[std::size_t(2 * u[k] + 1)]);
            em /= double(m);
            bool ok = true;
            for (int k = 0; k < m && ok; ++k) {
                const glm::dvec2 q(pos[std::size_t(2 * u[k])], pos[std::size_t(2 * u[k] + 1)]);
                const glm::dvec2 dq = q - em;
                ok = dq.x * dq.x + dq.y * dq.y <= embR2;
            }
            if (!ok) continue;
            std::fill(mean.begin(), mean.end(), 0.0);
            for (int k = 0; k < m; ++k) {
                const float* x = v.voxel(u[k]);
                for (int j = 0; j < d; ++j) mean[std::size_t(j)] += x[j];
            }
            for (double& mm : mean) mm /= double(m);
            for (int k = 0; k < m && ok; ++k) {
                const float* x = v.voxel(u[k]);
                double r2 = 0.0;
                for (int j = 0; j < d; ++j) {
                    const double t2 = x[j] - mean[std::size_t(j)];
                    r2 += t2 * t2;
                }
                ok = r2 <= dataR2;
            }
            if (!ok) continue;
            word |= std::uint64_t(1) << (cell & 63);
            if (m == 8) fullWord |= std::uint64_t(1) << (cell & 63);
            ++count;
        }
        bits_[std::size_t(w)] = word;
        full_[std::size_t(w)] = fullWord;
    }
    tightCount_ = count;
}

} // namespace mvr::pipeline
