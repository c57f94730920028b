#include "pipeline/PositionCache.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace mvr::pipeline {

void PositionCache::reset(const PositionCacheKey& key, RayPlan plan, std::vector<RayBatch> batches) {
    key_ = key;
    plan_ = std::move(plan);
    batches_ = std::move(batches);
    positions_.assign(std::size_t(plan_.totalSamples), glm::vec2(kUnresolvedPosition));
    resolved_.assign(plan_.rays.size(), 0);
    firstSolid_.assign(plan_.rays.size(), std::numeric_limits<std::int32_t>::max());
    lastSolid_.assign(plan_.rays.size(), -1);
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
    firstSolid_ = {};
    lastSolid_ = {};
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
    updateSolid(ray, begin, count);
    resolved_[ray] = begin + count;
    updateCounts(ray, was, wasDone);
}

void PositionCache::write(const std::vector<Write>& writes, int threads) {
    for (const Write& w : writes)
        if (w.begin != resolved_[w.ray] || w.begin + w.count > plan_.rays[w.ray].samples)
            throw std::logic_error("PositionCache::write: not the continuation of the resolved prefix");
#pragma omp parallel for num_threads(threads) schedule(dynamic, 64)
    for (std::int64_t i = 0; i < std::int64_t(writes.size()); ++i) {
        const Write& w = writes[std::size_t(i)];
        if (w.pos) std::copy_n(w.pos, w.count, positions_.data() + plan_.rays[w.ray].firstSample + w.begin);
        updateSolid(w.ray, w.begin, w.count); // rays are distinct: no two threads touch one entry
    }
    for (const Write& w : writes) {
        const bool was = rayComplete(w.ray);
        const std::int64_t wasDone = doneOf(w.ray);
        resolved_[w.ray] = w.begin + w.count;
        updateCounts(w.ray, was, wasDone);
    }
}

void PositionCache::updateSolid(std::size_t ray, std::int32_t begin, std::int32_t count) {
    const glm::vec2* p = positions_.data() + plan_.rays[ray].firstSample;
    for (std::int32_t i = begin; i < begin + count; ++i) {
        if (isAir(p[i])) continue;
        firstSolid_[ray] = std::min(firstSolid_[ray], i);
        lastSolid_[ray] = std::max(lastSolid_[ray], i);
    }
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
