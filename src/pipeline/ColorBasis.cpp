#include "pipeline/ColorBasis.h"

#include "pipeline/ColorRayCompositor.h"

#include <algorithm>

namespace mvr::pipeline {

std::vector<ColorTfImage> ColorBasis::rasterize(const TransferFunction& tf, int size) {
    const int m = tf.regionCount();
    std::vector<ColorTfImage> out;
    for (int q = 0; 3 * q < m; ++q) {
        TransferFunction t = tf;
        for (int i = 0; i < m; ++i) {
            Rgba c = tf.region(i).color; // alpha kept: the basis has the TF's opacities
            c.r = i == 3 * q ? 1.f : 0.f;
            c.g = i == 3 * q + 1 ? 1.f : 0.f;
            c.b = i == 3 * q + 2 ? 1.f : 0.f;
            t.setRegionColor(i, c);
        }
        out.push_back(rasterizeColorTf(t, size));
    }
    return out;
}

bool ColorBasis::update(const TransferFunction& tf, int size, std::size_t rays) {
    const int m = tf.regionCount();
    if (m < 1 || m > kMaxRegions) {
        const bool same = regions_ == m && basis_.empty();
        regions_ = m;
        rays_ = rays;
        passes_ = 0;
        basis_.clear();
        weights_.clear();
        alpha_.clear();
        return same;
    }
    std::vector<ColorTfImage> b = rasterize(tf, size);
    bool same = m == regions_ && rays_ == rays && b.size() == basis_.size();
    for (std::size_t q = 0; same && q < b.size(); ++q) same = b[q].size == basis_[q].size && b[q].texels == basis_[q].texels;
    if (same) return true;
    regions_ = m;
    rays_ = rays;
    passes_ = int(b.size());
    basis_ = std::move(b);
    weights_.assign(rays * std::size_t(3 * passes_), 0.f);
    alpha_.assign(rays, 0.f);
    return false;
}

void ColorBasis::composite(const PositionCache& cache, std::size_t begin, std::size_t end, double step, double ert) {
    if (!usable()) return;
    const int stride = 3 * passes_;
    for (int q = 0; q < passes_; ++q) {
        const ColorRayCompositor comp(basis_[std::size_t(q)], step, ert);
#pragma omp parallel for schedule(dynamic, 64)
        for (std::int64_t i = std::int64_t(begin); i < std::int64_t(end); ++i) {
            const std::size_t r = std::size_t(i);
            const glm::dvec4 acc = compositeSolidSpan(comp, cache, r);
            float* w = weights_.data() + r * std::size_t(stride) + std::size_t(3 * q);
            w[0] = float(acc.r);
            w[1] = float(acc.g);
            w[2] = float(acc.b);
            if (q == 0) alpha_[r] = float(acc.a); // the same in every pass (same alphas)
        }
    }
}

glm::dvec4 ColorBasis::pixel(std::size_t ray, const TransferFunction& tf) const {
    const float* w = weights_.data() + ray * std::size_t(3 * passes_);
    glm::dvec4 acc(0.0, 0.0, 0.0, alpha_[ray]);
    for (int i = 0; i < regions_; ++i) {
        const Rgba& c = tf.region(i).color;
        acc.r += double(w[i]) * c.r;
        acc.g += double(w[i]) * c.g;
        acc.b += double(w[i]) * c.b;
    }
    return acc;
}

} // namespace mvr::pipeline
