#include "pipeline/PositionCache.h"

#include <algorithm>
#include <stdexcept>

namespace mvr::pipeline {

void PositionCache::reset(const PositionCacheKey& key, RayPlan plan, std::vector<RayBatch> batches) {
    key_ = key;
    plan_ = std::move(plan);
    batches_ = std::move(batches);
    positions_.assign(std::size_t(plan_.totalSamples), glm::vec2(kUnresolvedPosition));
    resolved_.assign(plan_.rays.size(), 0);
    retired_.assign(plan_.rays.size(), 0);
    batchVersion_.assign(batches_.size(), 1);
    incompleteRays_ = std::int64_t(plan_.rays.size());
    doneSamples_ = 0;
    valid_ = true;
}

void PositionCache::clear() {
    valid_ = false;
    key_ = {};
    plan_ = {};
    batches_.clear();
    positions_ = {};
    resolved_ = {};
    retired_ = {};
    batchVersion_.clear();
    incompleteRays_ = doneSamples_ = 0;
}

bool PositionCache::batchComplete(std::size_t batch) const {
    const RayBatch& b = batches_[batch];
    for (std::size_t r = b.rayBegin; r < b.rayEnd; ++r)
        if (!rayComplete(r)) return false;
    return true;
}

std::size_t PositionCache::batchOfRay(std::size_t ray) const {
    auto it = std::upper_bound(batches_.begin(), batches_.end(), ray,
                               [](std::size_t r, const RayBatch& b) { return r < b.rayBegin; });
    return std::size_t(it - batches_.begin()) - 1;
}

void PositionCache::updateCounts(std::size_t ray, bool wasComplete, std::int64_t wasDone) {
    const bool now = rayComplete(ray);
    if (wasComplete && !now) ++incompleteRays_;
    if (!wasComplete && now) --incompleteRays_;
    doneSamples_ += doneOf(ray) - wasDone;
}

void PositionCache::write(std::size_t ray, std::int32_t begin, std::int32_t count, const glm::vec2* pos) {
    const PlannedRay& r = plan_.rays[ray];
    if (begin != resolved_[ray] || begin + count > r.samples)
        throw std::logic_error("PositionCache::write: not the continuation of the resolved prefix");
    const bool was = rayComplete(ray);
    const std::int64_t wasDone = doneOf(ray);
    std::copy_n(pos, count, positions_.data() + r.firstSample + begin);
    resolved_[ray] = begin + count;
    updateCounts(ray, was, wasDone);
}

void PositionCache::setRetired(std::size_t ray, bool retired) {
    const bool was = rayComplete(ray);
    const std::int64_t wasDone = doneOf(ray);
    retired_[ray] = retired ? 1 : 0;
    updateCounts(ray, was, wasDone);
}

std::size_t PositionCache::memoryBytes() const {
    return positions_.capacity() * sizeof(glm::vec2) + plan_.rays.capacity() * sizeof(PlannedRay) +
           resolved_.capacity() * sizeof(std::int32_t) + retired_.capacity() + batches_.capacity() * sizeof(RayBatch);
}

} // namespace mvr::pipeline
