#include "pipeline/PositionCacheKey.h"

#include "ann/IndexSubsample.h"
#include "ann/MixtureSearch.h"
#include "pipeline/SearchResources.h"

namespace mvr::pipeline {

FullDataParams PositionCacheKey::positionParams(const FullDataParams& p) {
    FullDataParams q;
    // Start from a fixed baseline so fields that do not matter compare equal.
    q = FullDataParams{};
    q.indexCache.clear();
    q.memoryBudgetMB = 0;
    q.threads = 0;
    q.skipMasked = false;
    q.waveErt = false;
    q.retireFactor = 1.0;
    q.fieldFactor = 0;
    q.backend = p.backend;
    q.k = p.k;
    q.M = q.efConstruction = q.ef = q.nlist = q.nprobe = q.flannTrees = q.flannChecks = 0;
    switch (p.backend) {
    case AnnBackend::Hnsw:
    case AnnBackend::FaissHnsw:
        q.M = p.M;
        q.efConstruction = p.efConstruction;
        q.ef = p.ef;
        if (p.refines()) { // else it does nothing
            q.refineSpread = p.refineSpread;
            q.refineEf = p.refineEf;
        }
        break;
    case AnnBackend::FaissIvf:
        q.nlist = p.nlist;
        q.nprobe = p.nprobe;
        break;
    case AnnBackend::Flann:
        q.flannTrees = p.flannTrees;
        q.flannChecks = p.flannChecks;
        break;
    case AnnBackend::FaissFlat:
    case AnnBackend::KdTree:
    case AnnBackend::Exact: break;
    }
    q.aggregation = p.aggregation;
    // The MST filter only acts on ≥ 2 neighbours; the aggregation of one neighbour is that neighbour.
    q.mstFilter = p.k > 1 && p.mstFilter;
    q.mstSlack = q.mstFilter ? p.mstSlack : 0.0;
    if (p.k == 1) q.aggregation = Aggregation::Nearest;
    q.skipTightCells = p.skipTightCells;
    q.seedFromCorner = p.seedFromCorner;
    q.tightCellDataEps = (p.skipTightCells || p.seedFromCorner) ? p.tightCellDataEps : 0.0;
    q.tightCellEmbeddingEps = (p.skipTightCells || p.seedFromCorner) ? p.tightCellEmbeddingEps : 0.0; // both test coherence
    // Only faiss Flat searches use it (near-ties may resolve differently).
    q.mixtureSearch = p.backend == AnnBackend::FaissFlat && p.mixtureSearch && p.k <= ann::MixtureSearch::kMaxK;
    return q;
}

PositionCacheKey PositionCacheKey::make(const ViewSpec& view, const Volume& v, const Embedding& e,
                                        const FullDataParams& p, std::uint64_t indexGeneration) {
    PositionCacheKey k;
    k.view = view;
    k.volume = v.revision();
    k.embedding = e.revision();
    k.indexGeneration = indexGeneration;
    // The search that really runs: the small-volume exact rule may have replaced the backend.
    k.search = positionParams(IndexProvider::indexParams(p, v));
    // The index's points (the generation changes with the index object too; this says why).
    k.search.indexSubsample = ann::effectiveSubsample(p, v.voxelCount() - v.maskedCount());
    if (k.search.indexSubsample != IndexSubsample::Off) k.search.indexSubsampleFraction = p.indexSubsampleFraction;
    return k;
}

} // namespace mvr::pipeline
