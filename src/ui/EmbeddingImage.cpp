#include "ui/EmbeddingImage.h"

#include <QPainter>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

namespace mvr::ui {

namespace {

using Stops = std::array<QRgb, 9>;
// matplotlib's viridis and magma at t = 0, 1/8, …, 1.
constexpr Stops kViridis = {0x440154, 0x472d7b, 0x3b528b, 0x2c728e, 0x21918c, 0x28ae80, 0x5ec962, 0xaddc30, 0xfde725};
constexpr Stops kMagma = {0x000004, 0x1c1044, 0x4f127b, 0x812581, 0xb5367a, 0xe55064, 0xfb8761, 0xfec287, 0xfcfdbf};

std::string geometryKey(const TfRegion& r) {
    std::string key(1, r.shape == RegionShape::Rectangle ? 'r' : 'p');
    auto put = [&key](const glm::dvec2& v) {
        char buf[sizeof v];
        std::memcpy(buf, &v, sizeof v);
        key.append(buf, sizeof v);
    };
    if (r.shape == RegionShape::Rectangle) {
        put(r.rectMin);
        put(r.rectMax);
    } else {
        for (const glm::dvec2& v : r.polygon) put(v);
    }
    return key;
}

} // namespace

QColor colorMapAt(ColorMap m, double t) {
    const Stops& s = m == ColorMap::Viridis ? kViridis : kMagma;
    t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
    const double x = t * 8.0;
    const int i = std::min(7, int(x));
    const double f = x - i;
    auto mix = [f](int a, int b) { return int(std::lround(a + (b - a) * f)); };
    const QRgb a = s[std::size_t(i)], b = s[std::size_t(i + 1)];
    return QColor(mix(qRed(a), qRed(b)), mix(qGreen(a), qGreen(b)), mix(qBlue(a), qBlue(b)));
}

double densityLevel(std::uint32_t n, std::uint32_t maxCount) {
    if (maxCount == 0) return 0.0;
    return std::log1p(double(n)) / std::log1p(double(maxCount));
}

QImage densityImage(const Embedding& e, int side, ColorMap m, const std::vector<std::uint8_t>& mask,
                    MaskedDisplay masked, std::uint32_t* maxCountOut) {
    side = std::max(side, 1);
    const int grid = std::max(16, side / 2);
    std::vector<std::uint32_t> bins(std::size_t(grid) * std::size_t(grid), 0), air(bins.size(), 0);
    const std::vector<float> uv = e.normalizedAll();
    const bool useMask = mask.size() * 2 == uv.size();
    for (std::size_t i = 0; i + 1 < uv.size(); i += 2) {
        const int gx = std::clamp(int(uv[i] * grid), 0, grid - 1);
        const int gy = std::clamp(int((1.0f - uv[i + 1]) * grid), 0, grid - 1);
        const std::size_t cell = std::size_t(gy) * std::size_t(grid) + std::size_t(gx);
        if (useMask && mask[i / 2] != 0)
            ++air[cell];
        else
            ++bins[cell];
    }
    const std::uint32_t maxCount = *std::max_element(bins.begin(), bins.end());
    if (maxCountOut) *maxCountOut = maxCount;
    const double norm = maxCount > 0 ? 1.0 / std::log1p(double(maxCount)) : 0.0;
    const std::uint32_t maxAir = masked == MaskedDisplay::Grey ? *std::max_element(air.begin(), air.end()) : 0;
    const double airNorm = maxAir > 0 ? 1.0 / std::log1p(double(maxAir)) : 0.0;
    std::array<QRgb, 256> lut;
    for (int i = 0; i < 256; ++i) lut[std::size_t(i)] = colorMapAt(m, i / 255.0).rgb();
    QImage small(grid, grid, QImage::Format_ARGB32);
    for (int y = 0; y < grid; ++y) {
        auto* row = reinterpret_cast<QRgb*>(small.scanLine(y));
        for (int x = 0; x < grid; ++x) {
            const std::size_t cell = std::size_t(y) * std::size_t(grid) + std::size_t(x);
            const std::uint32_t n = bins[cell], a = maxAir > 0 ? air[cell] : 0;
            if (n > 0) {
                row[x] = lut[std::size_t(std::lround(255.0 * std::log1p(double(n)) * norm))];
            } else if (a > 0) {
                const int g = int(std::lround(150.0 + 70.0 * std::log1p(double(a)) * airNorm)); // 150 … 220
                row[x] = qRgba(g, g, g, 255);
            } else {
                row[x] = qRgba(0, 0, 0, 0);
            }
        }
    }
    return small.scaled(side, side, Qt::IgnoreAspectRatio, Qt::FastTransformation);
}

QImage pointsImage(const Embedding& e, int side, const std::vector<std::uint8_t>& mask, MaskedDisplay masked) {
    side = std::max(side, 1);
    QImage img(side, side, QImage::Format_ARGB32_Premultiplied);
    img.fill(Qt::transparent);
    QPainter p(&img);
    p.setRenderHint(QPainter::Antialiasing);
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(40, 40, 60, 128));
    const std::vector<float> uv = e.normalizedAll();
    const bool useMask = mask.size() * 2 == uv.size();
    const double r = 1.5;
    for (bool air : {true, false}) { // masked points (grey) below the others
        if (air && (!useMask || masked == MaskedDisplay::Hidden)) continue;
        p.setBrush(air ? QColor(170, 170, 170, 128) : QColor(40, 40, 60, 128));
        for (std::size_t i = 0; i + 1 < uv.size(); i += 2) {
            if (useMask && (mask[i / 2] != 0) != air) continue;
            p.drawEllipse(QPointF(uv[i] * (side - 1), (1.0 - uv[i + 1]) * (side - 1)), r, r);
        }
    }
    return img;
}

void RegionVoxelCounter::setData(std::shared_ptr<const Embedding> e, std::vector<std::uint8_t> mask) {
    embedding_ = std::move(e);
    uv_ = embedding_ ? embedding_->normalizedAll() : std::vector<float>{};
    const std::size_t n = uv_.size() / 2;
    mask_ = mask.size() == n ? std::move(mask) : std::vector<std::uint8_t>{};
    total_ = std::int64_t(n) - std::int64_t(std::count_if(mask_.begin(), mask_.end(), [](std::uint8_t m) { return m != 0; }));
    cache_.clear();
    classifiedValid_ = false;
}

const std::vector<std::int64_t>& RegionVoxelCounter::classifiedCounts(const TransferFunction& tf) {
    if (classifiedValid_ && classifiedRevision_ == tf.materialRevision() &&
        classified_.size() == std::size_t(tf.regionCount()))
        return classified_;
    std::vector<std::int64_t> counts(std::size_t(tf.regionCount() + 1), 0);
    if (embedding_) {
        const std::int64_t points = embedding_->size();
        for (std::int64_t i = 0; i < points; ++i) {
            if (!mask_.empty() && mask_[std::size_t(i)]) continue;
            ++counts[std::size_t(tf.materialAt(embedding_->normalized(i)))];
        }
    }
    counts.erase(counts.begin()); // air
    classified_ = std::move(counts);
    classifiedRevision_ = tf.materialRevision();
    classifiedValid_ = true;
    ++classifications_;
    return classified_;
}

std::int64_t RegionVoxelCounter::count(const TfRegion& r) {
    if (!embedding_) return 0;
    const std::string key = geometryKey(r);
    if (auto it = cache_.find(key); it != cache_.end()) return it->second;
    const glm::dvec2 lo = r.boundsMin(), hi = r.boundsMax();
    // Same positions the renderer classifies: the embedding's double-precision normalisation.
    std::int64_t n = 0;
    const std::int64_t points = embedding_->size();
    for (std::int64_t i = 0; i < points; ++i) {
        const double u = uv_[std::size_t(2 * i)], v = uv_[std::size_t(2 * i + 1)];
        if (u < lo.x - 1e-6 || u > hi.x + 1e-6 || v < lo.y - 1e-6 || v > hi.y + 1e-6) continue;
        if (!mask_.empty() && mask_[std::size_t(i)]) continue;
        if (r.contains(embedding_->normalized(i))) ++n;
    }
    if (cache_.size() > 512) cache_.clear();
    cache_.emplace(key, n);
    return n;
}

} // namespace mvr::ui
