#include "pipeline/SearchResources.h"

#include "ann/NeighborIndexFactory.h"
#include "ann/SearchParams.h"

namespace mvr::pipeline {

IndexProvider& IndexProvider::shared() {
    static IndexProvider p;
    return p;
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
    return std::string(annBackendName(params.backend)) + " " + ann::makeNeighborIndex(params)->buildParams();
}

IndexHandle IndexProvider::get(const Volume& volume, const FullDataParams& requested, const ann::ProgressFn& progress) {
    const FullDataParams params = indexParams(requested, volume);
    const std::string build = ann::makeNeighborIndex(params)->buildParams(); // validates too
    std::lock_guard lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
        if (it->volume == volume.revision() && it->backend == params.backend && it->buildParams == build) {
            entries_.splice(entries_.begin(), entries_, it);
            return entries_.front().handle;
        }
    }
    ann::IndexCache cache;
    IndexHandle h;
    h.info = cache.lookup(volume, params, progress);
    h.index = h.info.index;
    h.source = h.info.source;
    h.generation = nextGeneration_++;
    entries_.push_front({volume.revision(), params.backend, build, h});
    while (entries_.size() > capacity_) entries_.pop_back();
    return h;
}

void SearchResources::update(const Volume& volume, const Embedding& embedding, const FullDataParams& params,
                             const ann::ProgressFn& progress, IndexProvider* provider) {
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
    if (ownEmbedding_ != embedding.revision()) {
        own_ = embedding.normalizedAll();
        ownEmbedding_ = embedding.revision();
    }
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
