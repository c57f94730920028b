#include "pipeline/FullDataPipeline.h"

#include "ann/ThreadCount.h"
#include "pipeline/CpuSampleCollector.h"
#include "pipeline/DirectSpan.h"
#include "pipeline/ScaledVolume.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace mvr::pipeline {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
} // namespace

FullDataPipeline::FullDataPipeline() = default;
FullDataPipeline::~FullDataPipeline() = default;

double FullDataPipeline::progress() const {
    if (!cache_.valid()) return 0.0;
    const std::int64_t total = cache_.plan().totalSamples;
    return total > 0 ? double(cache_.doneSamples()) / double(total) : 1.0;
}

void FullDataPipeline::report(const std::string& stage) const {
    if (progress_) progress_(progress(), stage);
}

bool FullDataPipeline::prepare(std::shared_ptr<const Volume> volume, std::shared_ptr<const Embedding> embedding,
                               const FullDataParams& params, const ViewSpec& view) {
    return prepareImpl(std::move(volume), std::move(embedding), params, view, nullptr, 0);
}

bool FullDataPipeline::preparePlan(std::shared_ptr<const Volume> volume, std::shared_ptr<const Embedding> embedding,
                                   const FullDataParams& params, RayPlan plan, std::uint64_t planId) {
    const ViewSpec view = plan.view;
    return prepareImpl(std::move(volume), std::move(embedding), params, view, &plan, planId);
}

bool FullDataPipeline::prepareImpl(std::shared_ptr<const Volume> volume, std::shared_ptr<const Embedding> embedding,
                                   const FullDataParams& params, const ViewSpec& viewIn, const RayPlan* given,
                                   std::uint64_t planId) {
    if (!volume || !embedding || volume->empty()) throw std::invalid_argument("FullDataPipeline: no volume/embedding");
    volume = workingVolume(volume); // extreme values: a power-of-two scaled copy (ScaledVolume.h)
    embedding->requireSize(volume->voxelCount());
    clearCancel();
    ViewSpec view = viewIn;
    view.volumeSize = volume->size();

    const auto t0 = Clock::now();
    ann::ProgressFn indexProgress;
    if (progress_) indexProgress = [this](double f, const std::string& s) { progress_(f, "index:" + s); };
    const std::uint64_t oldGeneration = resources_.generation();
    resources_.update(*volume, *embedding, params, indexProgress, provider_);
    const double indexSeconds = since(t0);

    if (!cpuCollector_ || cpuCollectorVolume_ != volume.get() || params.threads != params_.threads) {
        cpuCollector_ = std::make_shared<CpuSampleCollector>(*volume, params.threads);
        cpuCollectorVolume_ = volume.get();
    }
    cpuCollector_->setAirValues(!params.skipMasked);
    cpuCollector_->setSkipValuesIn(params.skipTightCells ? resources_.tightCells() : nullptr);
    const bool sameParams = params == params_;
    volume_ = std::move(volume);
    embedding_ = std::move(embedding);
    params_ = params;
    cursor_ = 0;

    PositionCacheKey key = PositionCacheKey::make(view, *volume_, *embedding_, params_, resources_.generation());
    key.planId = planId;
    if (cache_.valid() && cache_.key() == key) {
        // The resolver keeps per-run state (the corners' neighbourhoods): keep it with the cache.
        if (!resolver_ || !sameParams) resolver_ = std::make_unique<PositionResolver>(*volume_, resources_, params_);
        return false;
    }
    resolver_ = std::make_unique<PositionResolver>(*volume_, resources_, params_);

    const auto t1 = Clock::now();
    RayPlan plan = given ? *given : RayPlanner::plan(view);
    plan.view.volumeSize = view.volumeSize;
    BatchLimits limits;
    limits.memoryBudgetBytes = std::int64_t(params_.memoryBudgetMB) << 20;
    limits.bytesPerSample = bytesPerInFlightSample(volume_->dims(), params_.k) + std::int64_t(sizeof(glm::dvec3));
    limits.maxPositionBytes = maxPositionBytes_;
    limits.waveLength = params_.waveErt ? waveLength_ : 0;
    std::vector<RayBatch> batches = RayPlanner::batches(plan, limits);
    stats_ = {};
    stats_.indexSeconds = resources_.generation() != oldGeneration ? indexSeconds : 0.0;
    stats_.rays = std::int64_t(plan.rays.size());
    stats_.plannedSamples = plan.totalSamples;
    cache_.reset(key, std::move(plan), std::move(batches));
    states_.assign(cache_.plan().rays.size(), CompositeState{});
    stateRevision_.assign(cache_.plan().rays.size(), 0);
    stats_.planSeconds = since(t1);
    return true;
}

void FullDataPipeline::setCompositor(const RayCompositor* compositor, std::uint64_t revision) {
    compositor_ = compositor;
    if (!compositor) return;
    const bool newRevision = revision != compositorRevision_;
    compositorRevision_ = revision;
    recheckRetired(newRevision);
}

void FullDataPipeline::recheckRetired(bool force) {
    if (!compositor_) return;
    const double alpha = 1.0 - std::clamp(params_.retireFactor, 0.0, 1.0) * (1.0 - compositor_->ertThreshold());
    if (!force && alpha == retireAlpha_) return;
    retireAlpha_ = alpha;
    ++stateEpoch_; // every ray's state is rebuilt from its prefix before it is advanced again
    if (!cache_.valid()) return;
    // Retired rays were opaque under the previous TF / retirement threshold; keep those that still are.
    std::vector<std::size_t> retired;
    for (std::size_t r = 0; r < cache_.plan().rays.size(); ++r)
        if (cache_.retired(r)) retired.push_back(r);
    const int threads = ann::resolveThreads(params_.threads);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 64)
    for (std::int64_t i = 0; i < std::int64_t(retired.size()); ++i) {
        const std::size_t r = retired[std::size_t(i)];
        CompositeState s;
        const PlannedRay& ray = cache_.plan().rays[r];
        compositor_->advanceTo(s, ray, cache_.rayPositions(r), cache_.resolved(r), cache_.resolved(r) >= ray.samples,
                               retireAlpha_);
        states_[r] = s;
        stateRevision_[r] = stateEpoch_;
    }
    for (std::size_t r : retired) {
        if (states_[r].terminated) continue;
        cache_.setRetired(r, false);
        ++stats_.resumedRays;
        cursor_ = 0;
    }
}

StepReport FullDataPipeline::step() {
    touched_.clear();
    if (!cache_.valid()) throw std::logic_error("FullDataPipeline::step before prepare");
    StepReport rep;
    // A retireFactor changed by prepare() (the cache kept) takes effect before `complete` is asked.
    if (params_.waveErt) recheckRetired(false);
    if (cache_.complete()) {
        rep.done = true;
        return rep;
    }
    if (cancelRequested()) {
        rep.cancelled = true;
        return rep;
    }
    const auto& batches = cache_.batches();
    while (cursor_ < batches.size() && cache_.batchComplete(cursor_)) ++cursor_;
    if (cursor_ == batches.size()) {
        // Only reachable if bookkeeping and batches disagree; rescan from the start.
        cursor_ = 0;
        while (cursor_ < batches.size() && cache_.batchComplete(cursor_)) ++cursor_;
        if (cursor_ == batches.size()) throw std::logic_error("FullDataPipeline: incomplete rays in no batch");
    }
    const auto t0 = Clock::now();
    const std::size_t b = cursor_;
    const bool finished = processBatch(b);
    stats_.totalSeconds += since(t0);
    rep.batch = b;
    rep.cancelled = !finished;
    rep.done = cache_.complete();
    report("positions");
    return rep;
}

bool FullDataPipeline::run() {
    for (;;) {
        const StepReport r = step();
        if (r.done) return true;
        if (r.cancelled) return false;
    }
}

bool FullDataPipeline::processBatch(std::size_t b) {
    const RayBatch batch = cache_.batches()[b];
    const RayPlan& plan = cache_.plan();
    const int d = volume_->dims();
    const int threads = ann::resolveThreads(params_.threads);
    const bool ert = params_.waveErt && compositor_;
    SampleCollector& collector = collector_ ? *collector_ : *cpuCollector_;
    touched_.push_back(b);
    cache_.touchBatch(b);
    ++stats_.batches;

    std::vector<std::size_t> live;
    for (std::size_t r = batch.rayBegin; r < batch.rayEnd; ++r)
        if (!cache_.rayComplete(r)) live.push_back(r);
    if (ert) {
        // States of rays resumed after a cancel or a TF edit are rebuilt from their prefix.
        for (std::size_t r : live) {
            if (stateRevision_[r] == stateEpoch_) continue;
            CompositeState s;
            compositor_->advanceTo(s, plan.rays[r], cache_.rayPositions(r), cache_.resolved(r), false, retireAlpha_);
            states_[r] = s;
            stateRevision_[r] = stateEpoch_;
        }
    }
    const std::int32_t wave = std::max<std::int32_t>(1, batch.waveLength);
    // Air cells (with skipMasked) and tight cells without a masked corner (with skipTightCells)
    // are resolved in place, before the rest of the wave is collected.
    const DirectSpan direct(volume_->size(), params_.skipMasked ? &cpuCollector_->airCells() : nullptr,
                            &cpuCollector_->airBricks(),
                            params_.skipTightCells ? resources_.tightCells() : nullptr, resources_.ownPositions());
    while (!live.empty()) {
        if (cancelRequested()) return false;
        direct_.assign(live.size(), DirectSpan::Run{});
        if (direct.active()) {
            auto t0 = Clock::now();
            std::int64_t air = 0, tight = 0;
#pragma omp parallel for num_threads(threads) schedule(dynamic, 64) reduction(+ : air, tight)
            for (std::int64_t i = 0; i < std::int64_t(live.size()); ++i) {
                const std::size_t r = live[std::size_t(i)];
                const DirectSpan::Run run = direct.resolve(plan.rays[r], cache_.resolved(r), plan.view.step, wave,
                                                           cache_.unresolvedPositions(r));
                direct_[std::size_t(i)] = run;
                air += run.air;
                tight += run.tight;
            }
            writes_.clear();
            for (std::size_t i = 0; i < live.size(); ++i)
                if (direct_[i].count > 0) writes_.push_back({live[i], cache_.resolved(live[i]), direct_[i].count, nullptr});
            cache_.write(writes_, threads);
            stats_.counts.air += air;
            stats_.counts.tight += tight;
            stats_.directSeconds += since(t0);
        }
        segments_.clear();
        std::int64_t rows = 0;
        for (std::size_t i = 0; i < live.size(); ++i) {
            const std::size_t r = live[i];
            const std::int32_t begin = cache_.resolved(r);
            // Tight samples resolved in place count against this wave's length.
            const std::int32_t count = std::min(plan.rays[r].samples - begin, wave - direct_[i].tight);
            if (count <= 0) continue; // all resolved to its end, or the wave is full
            segments_.push_back({std::uint32_t(r), begin, count, rows});
            rows += count;
        }
        values_.resize(std::size_t(rows) * std::size_t(d));
        weights_.resize(std::size_t(rows));
        points_.resize(std::size_t(rows));
        out_.resize(std::size_t(rows));

        auto t0 = Clock::now();
        collector.collect(plan, segments_, values_.data(), weights_.data(), points_.data());
        stats_.collectSeconds += since(t0);

        resolver_->resolve(rows, points_.data(), values_.data(), weights_.data(), out_.data(), nullptr, stats_.counts,
                           stats_.timings);
        writes_.clear();
        for (const SampleSegment& seg : segments_)
            writes_.push_back({seg.ray, seg.begin, seg.count, out_.data() + seg.outOffset});
        cache_.write(writes_, threads);
        ++stats_.waves;

        if (ert) {
            t0 = Clock::now();
#pragma omp parallel for num_threads(threads) schedule(dynamic, 64)
            for (std::int64_t i = 0; i < std::int64_t(live.size()); ++i) {
                const std::size_t r = live[std::size_t(i)];
                const PlannedRay& ray = plan.rays[r];
                compositor_->advanceTo(states_[r], ray, cache_.rayPositions(r), cache_.resolved(r),
                                       cache_.resolved(r) >= ray.samples, retireAlpha_);
            }
            for (std::size_t r : live) {
                if (states_[r].terminated && !cache_.rayComplete(r)) {
                    cache_.setRetired(r, true);
                    ++stats_.retiredRays;
                }
            }
            stats_.ertSeconds += since(t0);
        }
        live.erase(std::remove_if(live.begin(), live.end(), [&](std::size_t r) { return cache_.rayComplete(r); }),
                   live.end());
        if (!live.empty()) report("positions");
    }
    return true;
}

} // namespace mvr::pipeline
