#pragma once
// One interface over every nearest-neighbour backend (squared Euclidean distance).
//
// The index holds n points of dimension d, each with a caller-chosen 64-bit label (for voxel
// indexes: the representative voxel's index, see VoxelIndexSource). Results are labels, never
// internal positions, and a missing result (fewer than k found, or k > n) is label -1 with distance
// +inf — callers must test for it and never use it as an index (docs/decisions.md D22).
//
// Thread safety: `search` is const and may run concurrently with other `search` calls on the same
// object; `build`, `load` and the search-parameter setters must not overlap with anything.
#include "ann/ProgressReporter.h"
#include "ann/SearchParams.h"
#include "core/RenderSettings.h"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace mvr::ann {

class NeighborIndex {
public:
    virtual ~NeighborIndex();
    NeighborIndex(const NeighborIndex&) = delete;
    NeighborIndex& operator=(const NeighborIndex&) = delete;

    virtual AnnBackend backend() const = 0;
    // Backend and its build parameters, e.g. "hnsw(M=16,efC=200)"; for logs and benchmarks.
    std::string name() const;
    // Canonical "key=value;…" list of exactly the parameters that shape the built index. Stored in
    // saved files and hashed into the cache key; `load` refuses a file whose list differs.
    virtual std::string buildParams() const = 0;

    // Replaces the contents with n row-major points (n·d floats). `labels` has n entries, or is
    // empty for labels 0…n−1. The data is copied (or consumed) during the call; it need not
    // outlive it. Throws std::invalid_argument for bad sizes.
    void build(const float* data, std::int64_t n, int d, const std::vector<std::int64_t>& labels,
               const ProgressFn& progress = {});
    // The same over rows of a larger row-major table: point i is the d floats at
    // base + rows[i]·d (e.g. the representatives' values in a memory-mapped volume), so no
    // gathered copy of the points is needed where the backend stores its own (hnsw); the others
    // gather them first. `rows` must be valid indexes into the table (not checked).
    void buildRows(const float* base, const std::vector<std::int64_t>& rows, int d,
                   const std::vector<std::int64_t>& labels, const ProgressFn& progress = {});

    // k nearest neighbours of nq row-major queries: outLabels/outSqDist hold nq·k entries each,
    // row q sorted by ascending squared distance (ties by smaller label), missing results last as
    // (−1, +inf). One batched call; `threads` 0 = all cores.
    void search(const float* queries, std::int64_t nq, int k, std::int64_t* outLabels, float* outSqDist,
                int threads = 0) const;

    // Saves atomically (temporary file in the same folder + rename); throws std::runtime_error on
    // any failure, nothing half-written is left under `path`. `key` is recorded in the header for
    // IndexCache (0 when saved by hand).
    void save(const std::filesystem::path& path, std::uint64_t key = 0) const;
    // Loads a file written by `save` of the same backend and build parameters. The file is verified
    // (header, sizes, payload hash) before its contents are parsed; on any failure this throws
    // std::runtime_error and the index keeps its previous contents. Search parameters are not
    // taken from the file: the current ones stay in force.
    void load(const std::filesystem::path& path);

    virtual void setSearchParams(const SearchParams& p) = 0;
    virtual SearchParams searchParams() const = 0;

    // Approximate heap bytes held by the index (structure + stored vectors + labels).
    std::size_t memoryBytes() const;

    bool built() const { return built_; }
    std::int64_t size() const { return n_; }
    int dims() const { return d_; }
    const std::vector<std::int64_t>& labels() const { return labels_; }

protected:
    NeighborIndex() = default;

    // Builds over points 0…n−1 (internal ids). n ≥ 1.
    virtual void buildImpl(const float* data, std::int64_t n, int d, const ProgressFn& progress) = 0;
    // Point i at base + rows[i]·d. Default: gathers the rows, then buildImpl.
    virtual void buildRowsImpl(const float* base, const std::int64_t* rows, std::int64_t n, int d,
                               const ProgressFn& progress);
    // Internal ids (−1 = none) and squared distances, k per query, 1 ≤ k ≤ size().
    virtual void searchImpl(const float* queries, std::int64_t nq, int k, std::int64_t* ids, float* sqDist,
                            int threads) const = 0;
    // Serialises the built structure at the current position of `f` (n ≥ 1). `scratchDir` is a
    // writable folder for libraries that only write to named files.
    virtual void writePayload(std::FILE* f, const std::filesystem::path& scratchDir) const = 0;
    // Reads what writePayload wrote (`bytes` long, already verified against its hash) for n points of
    // dimension d. Must leave the previous state untouched if it throws.
    virtual void readPayload(std::FILE* f, std::uint64_t bytes, std::int64_t n, int d) = 0;
    virtual std::size_t implMemoryBytes() const = 0;
    // Called when the index becomes empty (n = 0), so backends can drop their structures.
    virtual void clearImpl() = 0;

    // For backends that break ties by label (ExactIndex).
    std::int64_t labelOf(std::int64_t id) const { return labels_[std::size_t(id)]; }

private:
    // build/buildRows: checks sizes, labels and that every point is finite, then runs `buildIt`.
    void buildChecked(std::int64_t n, int d, bool haveData, const std::vector<std::int64_t>& labels,
                      const std::function<const float*(std::int64_t)>& point, const std::function<void()>& buildIt);

    std::int64_t n_ = 0;
    int d_ = 0;
    bool built_ = false;
    std::vector<std::int64_t> labels_;
};

} // namespace mvr::ann
