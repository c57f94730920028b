#include "pipeline/SearchResources.h"

#include "ann/NeighborIndexFactory.h"
#include "ann/SearchParams.h"
#include "pipeline/ScaledVolume.h"

#include <algorithm>

namespace mvr::pipeline {

IndexProvider& IndexProvider::shared() {
    static IndexProvider p;
    return p;
}

std::size_t IndexProvider::memoryBytes() {
    std::lock_guard lock(mutex_);
    std::size_t n = 0;
    for (const Entry& e : entries_)
        if (e.handle.index) n += e.handle.index->memoryBytes() + (e.handle.source ? e.handle.source->memoryBytes() : 0);
    return n;
}

void IndexProvider::clear() {
    std::lock_guard lock(mutex_);
    entries_.clear();
}

FullDataParams IndexProvider::indexParams(const FullDataParams& params, const Volume& volume) {
    if (params.exactMaxPoints <= 0 || params.backend == AnnBackend::Exact || params.backend == AnnBackend::FaissFlat ||
        volume.voxelCount() - volume.maskedCount() > params.exactMaxPoints)
        return params;
    FullDataParams p = params;
    p.backend = AnnBackend::FaissFlat;
    return p;
}

std::string IndexProvider::identity(const FullDataParams& requested, const Volume& volume) {
    const FullDataParams params = indexParams(requested, volume);
    const std::string subsample = ann::IndexCache::subsampleIdentity(params, volume);
    return std::string(annBackendName(params.backend)) + " " + ann::makeNeighborIndex(params)->buildParams() +
           (subsample == "off" ? std::string() : " subsample=" + subsample);
}

IndexHandle IndexProvider::get(const Volume& given, const FullDataParams& requested, const ann::ProgressFn& progress) {
    const std::shared_ptr<const Volume> scaled = scaledCopyFor(given); // extreme values (ScaledVolume.h)
    const Volume& volume = scaled ? *scaled : given;
    const FullDataParams params = indexParams(requested, volume);
    const std::string build = ann::makeNeighborIndex(params)->buildParams(); // validates too
    const Key key{volume.revision(), params.backend, build, ann::IndexCache::subsampleIdentity(params, volume)};
    std::unique_lock lock(mutex_);
    for (;;) {
        for (auto it = entries_.begin(); it != entries_.end(); ++it) {
            if (it->key == key) {
                entries_.splice(entries_.begin(), entries_, it);
                return entries_.front().handle;
            }
        }
        // The same index being built by another thread: wait for it rather than build it twice.
        if (std::find(building_.begin(), building_.end(), key) == building_.end()) break;
        built_.wait(lock);
    }
    // Built outside the lock: an index that is already here is handed out meanwhile (the GUI
    // thread must never wait for another index's build), and a build may be cancelled
    // (ann::Cancelled from `progress`) without leaving anything behind.
    building_.push_back(key);
    lock.unlock();
    auto finished = [&] { // relocks; waiting threads look again, for the entry or to build it
        lock.lock();
        building_.erase(std::find(building_.begin(), building_.end(), key));
        built_.notify_all();
    };
    IndexHandle h;
    try {
        ann::IndexCache cache;
        h.info = cache.lookup(volume, params, progress);
    } catch (...) {
        finished();
        throw;
    }
    h.index = h.info.index;
    h.source = h.info.source;
    finished();
    h.generation = nextGeneration_++;
    entries_.push_front({key, h});
    while (entries_.size() > capacity_) entries_.pop_back();
    return h; // the lock is released after the entry is in: a woken waiter finds it
}

void SearchResources::update(const Volume& given, const Embedding& embedding, const FullDataParams& params,
                             const ann::ProgressFn& progress, IndexProvider* provider) {
    const std::shared_ptr<const Volume> scaled = scaledCopyFor(given); // extreme values (ScaledVolume.h)
    const Volume& volume = scaled ? *scaled : given;
    embedding.requireSize(volume.voxelCount());
    IndexProvider& p = provider ? *provider : IndexProvider::shared();
    IndexHandle h = p.get(volume, params, progress);
    if (h.generation != index_.generation) index_ = h;
    index_.index->setSearchParams(ann::SearchParams::from(params));
    if (labelsGeneration_ != index_.generation || labelsVolume_ != volume.revision() ||
        labelsEmbedding_ != embedding.revision()) {
        labels_ = LabelPositions(volume, embedding, *index_.source);
        labelsGeneration_ = index_.generation;
        labelsVolume_ = volume.revision();
        labelsEmbedding_ = embedding.revision();
    }
    own_ = &embedding;
    if (spreadVolume_ != volume.revision()) {
        spread_ = TightCellMap::dataSpread(volume);
        spreadVolume_ = volume.revision();
    }
    // k above the shared search's limit (settings allow 256): every sample is searched on its own.
    const bool mixture = params.mixtureSearch && index_.index->backend() == AnnBackend::FaissFlat &&
                         index_.source->uniqueCount() <= ann::MixtureSearch::kMaxPoints &&
                         params.k <= ann::MixtureSearch::kMaxK;
    if (!mixture) {
        mixture_.reset();
    } else if (!mixture_ || mixtureGeneration_ != index_.generation) {
        // A new volume revision is a new index (IndexProvider keys by it), so the generation says it all.
        mixture_ = std::make_shared<const ann::MixtureSearch>(index_.source->gatherUnique(volume, params.threads),
                                                              volume.dims(), index_.source->representatives());
        mixtureGeneration_ = index_.generation;
    }
    if (params.skipTightCells) {
        const TightCellMap::Key want{volume.revision(), embedding.revision(), params.tightCellDataEps,
                                     params.tightCellEmbeddingEps};
        if (!tight_.cells() || !(tight_.key() == want))
            tight_ = TightCellMap(volume, embedding, params.tightCellDataEps, params.tightCellEmbeddingEps,
                                  params.threads);
    }
}

} // namespace mvr::pipeline
