#pragma once
// Builds a voxel index once and keeps it on disk, so a second run (or a second process) over the
// same data loads it in a fraction of the build time.
//
// The key is an XXH64 over: the cache format versions, the backend, the backend's build parameters
// (NeighborIndex::buildParams), W×H×Z×D, every value, the mask and the merge result of
// VoxelIndexSource. The reference plugin keyed only by M, efC, D and N and silently loaded another
// dataset's index (docs/decisions.md D8); here a different dataset is a different key and a different file.
// Search parameters (ef, nprobe, checks) and the search thread count are not in the key: they do
// not change the built structure and are re-applied after every load. (A threaded HNSW build,
// threads ≥ 2, is marked in buildParams: it is not reproducible, HnswIndex.h.)
//
// A file is used only if its header (magic, version, backend, key, n, d, parameters), its payload
// hash and its labels all match; anything else — stale, truncated, corrupt, unreadable — is rebuilt
// and atomically overwritten. Failing to write the cache never fails the lookup: the built index is
// returned and the reason is in IndexCacheResult::note (and the log).
//
// Folder: FullDataParams::indexCache, else $XDG_CACHE_HOME/mvr/index, else ~/.cache/mvr/index
// (created on demand). Exact and FaissFlat are never written: their "build" is a copy of the data.
//
// Not thread-safe: one IndexCache per thread, or external locking. The returned index may be shared
// with earlier callers (same volume revision + parameters): do not call getOrBuild while another
// thread searches that index, because the search parameters of the request are applied to it.
#include "ann/IndexSubsample.h"
#include "ann/NeighborIndex.h"
#include "ann/VoxelIndexSource.h"
#include "core/RenderSettings.h"
#include "core/Volume.h"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

namespace mvr::ann {

struct IndexCacheResult {
    std::shared_ptr<NeighborIndex> index;
    // What the index points stand for: the unique voxels, or with a subsample (`subsample`) the
    // chosen ones (VoxelIndexSource::subset; fullUniqueCount() is the unique count before).
    std::shared_ptr<const VoxelIndexSource> source;
    SubsamplePlan subsample;
    bool loaded = false;     // true: read from the cache file (or reused from memory); false: built
    bool fromMemory = false; // reused this process's previous result without touching the disk
    bool saved = false;      // built and written to `file`
    std::uint64_t key = 0;
    std::filesystem::path file; // empty when the backend is not cached or the folder is unusable
    // buildSeconds includes choosing the subsample (subsampleSeconds of it).
    double dedupSeconds = 0, hashSeconds = 0, loadSeconds = 0, buildSeconds = 0, saveSeconds = 0, subsampleSeconds = 0;
    std::string note; // why a cache file was rejected, or why saving failed/was skipped

    std::string describe() const; // one line for logs
};

class IndexCache {
public:
    // 2: HNSW's default build became serial (issue 21); files of 1 may hold threaded graphs.
    static constexpr std::uint32_t kKeyVersion = 2;
    // The key of an index with a subsample also holds SubsamplePlan::describe() (method, M, seed):
    // the full source's merge result and the plan determine the picks, so a cached file is found
    // without choosing them again; its labels then say which groups it holds.
    using LogFn = std::function<void(const std::string&)>;

    IndexCache() = default;
    // Receives one line per lookup (describe()) and per rejected file or failed save.
    void setLog(LogFn log) { log_ = std::move(log); }

    std::shared_ptr<NeighborIndex> getOrBuild(const Volume& volume, const FullDataParams& params,
                                              const ProgressFn& progress = {});
    // Same, with the details: loaded/built, timings, the dedup map, the file.
    IndexCacheResult lookup(const Volume& volume, const FullDataParams& params, const ProgressFn& progress = {});
    // Drops the in-memory reuse of the last result (the next lookup checks the disk again).
    void forgetLast() { last_ = {}; }

    static std::filesystem::path defaultFolder();
    static std::filesystem::path folderFor(const FullDataParams& params);
    static std::uint64_t key(const Volume& volume, const VoxelIndexSource& source, const NeighborIndex& index,
                             const SubsamplePlan& subsample = {});
    // The identity of the subsample settings (what tells in-memory indexes apart before the unique
    // count is known): "off" (also auto on a volume with at most kAutoSubsampleAbove non-masked
    // voxels: effectiveSubsample), or method and fraction.
    static std::string subsampleIdentity(const FullDataParams& params, const Volume& volume);
    static std::string fileName(AnnBackend backend, std::uint64_t key);
    static bool isCached(AnnBackend backend);

private:
    void log(const std::string& line) const {
        if (log_) log_(line);
    }

    LogFn log_;
    struct Last {
        Revision revision = 0;
        AnnBackend backend = AnnBackend::Exact;
        std::string buildParams;
        std::string subsample;
        IndexCacheResult result;
    } last_;
};

} // namespace mvr::ann
