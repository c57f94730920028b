#pragma once
// The full-data pipeline of one view, progressively: plan → per batch (front-to-back waves):
// collect → classify → one batched neighbour search → estimate → cache (→ retire opaque rays).
//
//   FullDataPipeline p;
//   p.prepare(volume, embedding, params, view);   // same key: keeps / resumes the cache
//   p.setCompositor(&compositor, tfRevision);      // wave ERT (optional); TF edit: re-check
//   while (!p.step().done) { show p.cache(); }     // or p.run()
//
// Wave ERT (FullDataParams::waveErt): every live ray of a batch is advanced by one wave (a slice of
// at most RayBatch::waveLength samples) per round; after each round the rays are composited
// incrementally with the current TF (RayCompositor) and rays whose α reached the retirement
// threshold (FullDataParams::retireFactor: at or a little past the ERT threshold) are retired —
// their remaining samples are never collected or searched. Positions do not depend on
// the TF, so the cache stores what was searched and stays keyed without the TF; after a TF edit,
// retired rays that are no longer opaque resume where they stopped (the first re-composite shows
// them with what is cached, the run then fills them in).
//
// Cancellation: requestCancel() (any thread) is honoured between waves; the cache stays
// consistent (PositionCache) and the next step()/run() resumes. Progress: the callback gets
// (fraction of planned samples done, stage) — stages "index:<ann stage>" while the index is
// obtained, then "positions".
//
// Not thread-safe apart from requestCancel().
#include "ann/ProgressReporter.h"
#include "core/Embedding.h"
#include "core/RenderSettings.h"
#include "core/Volume.h"
#include "pipeline/PipelineStats.h"
#include "pipeline/PositionCache.h"
#include "pipeline/PositionResolver.h"
#include "pipeline/RayCompositor.h"
#include "pipeline/RayPlanner.h"
#include "pipeline/CpuSampleCollector.h"
#include "pipeline/DirectSpan.h"
#include "pipeline/SampleCollector.h"
#include "pipeline/SearchResources.h"

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace mvr::pipeline {

struct StepReport {
    std::optional<std::size_t> batch; // the batch this step worked on
    bool done = false;                // every ray complete
    bool cancelled = false;
};

class FullDataPipeline {
public:
    // Samples per ray per wave with waveErt on (shorter waves retire rays sooner but make more,
    // smaller search calls).
    static constexpr std::int32_t kDefaultWaveLength = 32;

    FullDataPipeline();
    ~FullDataPipeline();

    // null = the CPU collector over the prepared volume.
    void setCollector(std::shared_ptr<SampleCollector> collector) { collector_ = std::move(collector); }
    void setProgress(ann::ProgressFn progress) { progress_ = std::move(progress); }
    void setIndexProvider(IndexProvider* provider) { provider_ = provider; }
    void setWaveLength(std::int32_t samples) { waveLength_ = samples; }
    // Cap on all planned samples of one batch ×8 bytes (GPU SSBO limit), see BatchLimits.
    void setMaxPositionBytes(std::int64_t bytes) { maxPositionBytes_ = bytes; }

    // Makes the run match the inputs. Returns true when a new run (new cache) started, false when
    // the cache is kept (complete or resumable). Obtains/builds the index on first use.
    bool prepare(std::shared_ptr<const Volume> volume, std::shared_ptr<const Embedding> embedding,
                 const FullDataParams& params, const ViewSpec& view);
    // The same on a given plan (e.g. a seeded subset of a view's rays, RayPlanner::subset);
    // `planId` tells plans of one view apart in the cache key (0 = the whole view).
    bool preparePlan(std::shared_ptr<const Volume> volume, std::shared_ptr<const Embedding> embedding,
                     const FullDataParams& params, RayPlan plan, std::uint64_t planId);
    // The compositor that decides early ray termination (null: none). A new `revision` re-checks
    // the retired rays against it. The compositor must stay alive while the pipeline uses it.
    // Rays retire at α ≥ 1 − retireFactor·(1 − its ertThreshold()) (FullDataParams::retireFactor);
    // a changed threshold re-checks the retired rays too.
    void setCompositor(const RayCompositor* compositor, std::uint64_t revision);

    StepReport step();
    // Steps until done or cancelled; returns true when done.
    bool run();
    void requestCancel() { cancel_.store(true); }
    void clearCancel() { cancel_.store(false); }
    bool cancelRequested() const { return cancel_.load(); }

    bool prepared() const { return cache_.valid(); }
    bool done() const { return cache_.complete(); }
    double progress() const;
    const PositionCache& cache() const { return cache_; }
    const PipelineStats& stats() const { return stats_; }
    const SearchResources& resources() const { return resources_; }
    const FullDataParams& params() const { return params_; }
    // Batches touched by the last step() (their positions or retirement changed).
    const std::vector<std::size_t>& touchedBatches() const { return touched_; }

private:
    bool prepareImpl(std::shared_ptr<const Volume> volume, std::shared_ptr<const Embedding> embedding,
                     const FullDataParams& params, const ViewSpec& view, const RayPlan* plan, std::uint64_t planId);
    // Returns false when cancelled part-way (the cache is consistent either way).
    bool processBatch(std::size_t b);
    // Retired rays no longer opaque under the compositor at the current retirement threshold resume;
    // with `force` (a new compositor revision) even when the threshold did not change.
    void recheckRetired(bool force);
    void report(const std::string& stage) const;

    std::shared_ptr<const Volume> volume_;
    std::shared_ptr<const Embedding> embedding_;
    FullDataParams params_;
    std::shared_ptr<SampleCollector> collector_;
    std::shared_ptr<CpuSampleCollector> cpuCollector_;
    const Volume* cpuCollectorVolume_ = nullptr;
    IndexProvider* provider_ = nullptr;
    ann::ProgressFn progress_;
    SearchResources resources_;
    PositionCache cache_;
    PipelineStats stats_;
    std::int32_t waveLength_ = kDefaultWaveLength;
    std::int64_t maxPositionBytes_ = 64ll << 20;
    std::atomic<bool> cancel_{false};
    std::size_t cursor_ = 0;
    std::vector<std::size_t> touched_;

    const RayCompositor* compositor_ = nullptr;
    std::uint64_t compositorRevision_ = 0;
    double retireAlpha_ = -1.0;     // accumulated α at which rays retire (set with the compositor)
    std::uint64_t stateEpoch_ = 0;  // bumped with every compositor revision or threshold change
    std::vector<CompositeState> states_;
    std::vector<std::uint64_t> stateRevision_; // the epoch each ray's state was composited in

    // Scratch of one wave.
    std::vector<SampleSegment> segments_;
    std::vector<float> values_, weights_;
    std::vector<glm::dvec3> points_;
    std::vector<glm::vec2> out_;
    std::vector<PositionCache::Write> writes_;
    std::vector<DirectSpan::Run> direct_;
    std::unique_ptr<PositionResolver> resolver_;
};

} // namespace mvr::pipeline
