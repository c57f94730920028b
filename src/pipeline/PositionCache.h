#pragma once
// Full-data positions of one view (docs/decisions.md D9): the ray plan and its batches, and per planned
// sample its normalised embedding position (or kAirPosition, or kUnresolvedPosition while not
// computed). A TF edit re-composites from here; a change of anything in the PositionCacheKey
// starts a new cache.
//
// Always consistent: every ray has a resolved prefix [0, resolved) and nothing after it is used.
// A ray is complete when its prefix is the whole ray, or when early ray termination retired it
// (the prefix already makes it opaque for the TF the run composited with). A cancelled run leaves
// a partial cache that the next run with the same key resumes; a run with another key discards it.
// Retirement is the only TF-dependent state: after a TF edit the pipeline re-checks retired rays
// and resumes those that are no longer opaque (FullDataPipeline::setCompositor).
#include "pipeline/PositionCacheKey.h"
#include "pipeline/RayBatch.h"
#include "pipeline/RayCompositor.h"
#include "pipeline/RayPlan.h"

#include <glm/vec2.hpp>

#include <cstdint>
#include <vector>

namespace mvr::pipeline {

class PositionCache {
public:
    void reset(const PositionCacheKey& key, RayPlan plan, std::vector<RayBatch> batches);
    void clear();

    bool valid() const { return valid_; }
    const PositionCacheKey& key() const { return key_; }
    const RayPlan& plan() const { return plan_; }
    const std::vector<RayBatch>& batches() const { return batches_; }

    const std::vector<glm::vec2>& positions() const { return positions_; }
    const glm::vec2* rayPositions(std::size_t ray) const { return positions_.data() + plan_.rays[ray].firstSample; }
    std::int32_t resolved(std::size_t ray) const { return resolved_[ray]; }
    // [first, last] non-air sample among the resolved ones (first > last when there is none): the
    // colour compositing can skip the air around them.
    std::int32_t firstSolid(std::size_t ray) const { return firstSolid_[ray]; }
    std::int32_t lastSolid(std::size_t ray) const { return lastSolid_[ray]; }
    bool retired(std::size_t ray) const { return retired_[ray] != 0; }
    bool rayComplete(std::size_t ray) const {
        return retired_[ray] != 0 || resolved_[ray] >= plan_.rays[ray].samples;
    }
    bool batchComplete(std::size_t batch) const;
    bool complete() const { return valid_ && incompleteRays_ == 0; }
    std::int64_t incompleteRays() const { return incompleteRays_; }
    // Samples that are resolved or made irrelevant by retirement, of plan().totalSamples.
    std::int64_t doneSamples() const { return doneSamples_; }
    // Bumped whenever a batch's positions or states change (GPU copies re-upload on a new value).
    std::uint64_t batchVersion(std::size_t batch) const { return batchVersion_[batch]; }
    std::size_t batchOfRay(std::size_t ray) const;

    // Mutation (FullDataPipeline only).
    void write(std::size_t ray, std::int32_t begin, std::int32_t count, const glm::vec2* pos);
    // Many continuations at once (rays distinct): the copies run on `threads` threads. pos null:
    // the positions were already written in place, through unresolvedPositions().
    struct Write {
        std::size_t ray;
        std::int32_t begin, count;
        const glm::vec2* pos;
    };
    // The storage after a ray's resolved prefix, for writers that fill it in place (then
    // committed by write() with pos null). Nothing reads it before that.
    glm::vec2* unresolvedPositions(std::size_t ray) {
        return positions_.data() + plan_.rays[ray].firstSample + resolved_[ray];
    }
    void write(const std::vector<Write>& writes, int threads);
    void setRetired(std::size_t ray, bool retired);
    void touchBatch(std::size_t batch) { ++batchVersion_[batch]; }

    std::size_t memoryBytes() const;

private:
    void updateCounts(std::size_t ray, bool wasComplete, std::int64_t wasDone);
    void updateSolid(std::size_t ray, std::int32_t begin, std::int32_t count);
    std::int64_t doneOf(std::size_t ray) const {
        return rayComplete(ray) ? plan_.rays[ray].samples : resolved_[ray];
    }

    bool valid_ = false;
    PositionCacheKey key_;
    RayPlan plan_;
    std::vector<RayBatch> batches_;
    std::vector<glm::vec2> positions_;
    std::vector<std::int32_t> resolved_, firstSolid_, lastSolid_;
    std::vector<std::uint8_t> retired_;
    std::vector<std::uint64_t> batchVersion_;
    std::int64_t incompleteRays_ = 0, doneSamples_ = 0;
};

} // namespace mvr::pipeline
