#pragma once
// What resolving a sample position needs besides the sample itself: the neighbour index over the
// unmasked voxels, what its labels stand for (LabelPositions), the voxels' own normalised
// positions (tight-cell interpolation), the tight-cell map and the data spread. Each is a derived
// resource keyed by its inputs (docs/architecture.md, "Derived resources") and rebuilt only when
// one of them changed; the index itself comes from ann::IndexCache (memory, then disk, then build).
//
// IndexProvider::shared() keeps the last few indexes of this process in memory, so the renderer,
// the field builder and the benchmark share one build per (volume, backend, build parameters).
// Not for concurrent use with different search parameters on one index (the search parameters of
// the caller are applied right before each search).
#include "ann/IndexCache.h"
#include "ann/MixtureSearch.h"
#include "ann/NeighborIndex.h"
#include "ann/VoxelIndexSource.h"
#include "core/Embedding.h"
#include "core/Volume.h"
#include "pipeline/LabelPositions.h"
#include "pipeline/TightCellMap.h"

#include <condition_variable>
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace mvr::pipeline {

struct IndexHandle {
    std::shared_ptr<ann::NeighborIndex> index;
    std::shared_ptr<const ann::VoxelIndexSource> source;
    std::uint64_t generation = 0; // unique per index object handed out
    ann::IndexCacheResult info;   // how it was obtained (built/loaded, timings)
};

class IndexProvider {
public:
    static IndexProvider& shared();
    // The index for these data and build parameters; `progress` sees the build/load stages (and
    // may throw ann::Cancelled to abort a build). Thread-safe: indexes are built outside the lock,
    // so one that is ready is handed out while another builds; the same one is built once.
    // `params` after the exact-search rule: an approximate backend becomes FaissFlat for a volume
    // with at most params.exactMaxPoints unmasked voxels; otherwise unchanged. get() applies it.
    static FullDataParams indexParams(const FullDataParams& params, const Volume& volume);
    // What tells get()'s indexes of one volume apart: the backend after the exact-search rule, its
    // build parameters (search-only ones such as ef or nprobe are not in it) and the index
    // subsample settings (ann::IndexCache::subsampleIdentity). Throws for
    // parameters no index can be made of.
    static std::string identity(const FullDataParams& params, const Volume& volume);
    IndexHandle get(const Volume& volume, const FullDataParams& params, const ann::ProgressFn& progress = {});
    void clear();
    // The heap bytes of every index it holds with its voxel groups (ann::NeighborIndex::memoryBytes
    // + ann::VoxelIndexSource::memoryBytes: a search's labels mean nothing without the groups).
    std::size_t memoryBytes();
    void setCapacity(std::size_t n) { capacity_ = n; }

private:
    struct Key { // which index: the volume, the backend after the exact-search rule, its build
        Revision volume;
        AnnBackend backend;
        std::string buildParams;
        std::string subsample; // ann::IndexCache::subsampleIdentity
        bool operator==(const Key&) const = default;
    };
    struct Entry {
        Key key;
        IndexHandle handle;
    };
    std::mutex mutex_;
    std::condition_variable built_;
    std::vector<Key> building_;      // indexes being built (outside the lock)
    std::list<Entry> entries_;       // most recent first
    std::size_t capacity_ = 4;
    std::uint64_t nextGeneration_ = 1;
};

class SearchResources {
public:
    // Makes every resource match the inputs; cheap when nothing changed.
    void update(const Volume& volume, const Embedding& embedding, const FullDataParams& params,
                const ann::ProgressFn& progress = {}, IndexProvider* provider = nullptr);

    const IndexHandle& index() const { return index_; }
    const LabelPositions& labelPositions() const { return labels_; }
    // The embedding of the last update() (its normalised positions are the voxels' own): the
    // caller keeps it alive while it searches (FullDataPipeline holds the scene's shared_ptr).
    const Embedding& ownPositions() const { return *own_; }
    const TightCellMap* tightCells() const { return tight_.cells() ? &tight_ : nullptr; }
    double dataSpread() const { return spread_; }
    // The exact per-cell search over the index's points (ann::MixtureSearch), when the index is
    // faiss Flat over at most MixtureSearch::kMaxPoints points and params.mixtureSearch; else null.
    const ann::MixtureSearch* mixture() const { return mixture_.get(); }
    std::uint64_t generation() const { return index_.generation; }

private:
    IndexHandle index_;
    Revision labelsVolume_ = 0, labelsEmbedding_ = 0;
    std::uint64_t labelsGeneration_ = 0;
    LabelPositions labels_;
    const Embedding* own_ = nullptr;
    TightCellMap tight_;
    std::shared_ptr<const ann::MixtureSearch> mixture_;
    std::uint64_t mixtureGeneration_ = 0;
    Revision spreadVolume_ = 0;
    double spread_ = 0;
};

} // namespace mvr::pipeline
