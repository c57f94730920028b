#include "core/Embedding.h"

#include "core/Error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mvr {

namespace {
// Validation walks the positions in chunks of this many floats and gives a mapping's pages back
// after each (as core/Volume.cpp does for values).
constexpr std::size_t kChunkFloats = std::size_t(8) << 20; // 32 MiB
} // namespace

Embedding::Embedding(std::vector<float> xy, std::string source)
    : Embedding(VolumeStorage::owning(std::move(xy)), std::move(source)) {}

Embedding::Embedding(std::shared_ptr<const VolumeStorage> xy, std::string source)
    : storage_(std::move(xy)), source_(std::move(source)) {
    if (!storage_) throw std::invalid_argument(source_ + ": Embedding without storage");
    data_ = storage_->data();
    count_ = storage_->size();
    validate();
}

void Embedding::validate() {
    if (count_ == 0) throw InputError(source_, "positions", "at least one 2-D point", "none");
    if (count_ % 2 != 0)
        throw InputError(source_, "positions", "an even number of coordinates (N×2)", std::to_string(count_));
    double lo[2] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
    double hi[2] = {std::numeric_limits<double>::lowest(), std::numeric_limits<double>::lowest()};
    for (std::size_t c0 = 0; c0 < count_; c0 += kChunkFloats) {
        const std::size_t c1 = std::min(count_, c0 + kChunkFloats);
        for (std::size_t i = c0; i < c1; ++i) {
            const float v = data_[i];
            if (!std::isfinite(v))
                throw InputError(source_, i % 2 ? "y" : "x", "finite coordinates",
                                 std::string(std::isnan(v) ? "NaN" : "Inf") + " at point " + std::to_string(i / 2));
            lo[i % 2] = std::min(lo[i % 2], double(v));
            hi[i % 2] = std::max(hi[i % 2], double(v));
        }
        storage_->dropResident(c0, c1 - c0);
    }
    bounds_ = {lo[0], hi[0], lo[1], hi[1]};
    scaleX_ = hi[0] > lo[0] ? 1.0 / (hi[0] - lo[0]) : 0.0;
    scaleY_ = hi[1] > lo[1] ? 1.0 / (hi[1] - lo[1]) : 0.0;
}

Embedding::Embedding(std::vector<float> xy, const EmbeddingBounds& frame, std::string source)
    : Embedding(std::move(xy), std::move(source)) {
    if (bounds_.minX < frame.minX || bounds_.maxX > frame.maxX || bounds_.minY < frame.minY || bounds_.maxY > frame.maxY)
        throw InputError(source_, "positions", "points inside the frame embedding's bounds",
                         "bounds x [" + std::to_string(bounds_.minX) + ", " + std::to_string(bounds_.maxX) + "], y [" +
                             std::to_string(bounds_.minY) + ", " + std::to_string(bounds_.maxY) + "]");
    bounds_ = frame;
    scaleX_ = frame.maxX > frame.minX ? 1.0 / (frame.maxX - frame.minX) : 0.0;
    scaleY_ = frame.maxY > frame.minY ? 1.0 / (frame.maxY - frame.minY) : 0.0;
}

glm::dvec2 Embedding::normalized(std::int64_t i) const {
    const glm::vec2 p = at(i);
    const double u = scaleX_ > 0 ? (double(p.x) - bounds_.minX) * scaleX_ : 0.5;
    const double v = scaleY_ > 0 ? (double(p.y) - bounds_.minY) * scaleY_ : 0.5;
    return {u, v};
}

std::vector<float> Embedding::normalizedAll() const {
    std::vector<float> out(count_);
    const std::int64_t n = size();
    for (std::int64_t i = 0; i < n; ++i) {
        const glm::dvec2 q = normalized(i);
        out[std::size_t(2 * i)] = float(q.x);
        out[std::size_t(2 * i + 1)] = float(q.y);
    }
    return out;
}

void Embedding::requireSize(std::int64_t voxels, const std::string& what) const {
    if (size() != voxels)
        throw InputError(source_, "N", std::to_string(voxels) + " points (one per " + what + ")",
                         std::to_string(size()) + " points");
}

} // namespace mvr
