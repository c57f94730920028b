#pragma once
// `mvr bench-index` as a library: how the full-data index's build time and memory grow with the
// number of points. For each phantom N³ × D (core/Phantom: its background is masked, every other
// voxel is unique) and each round: the dedup (ann::VoxelIndexSource), the optional subsample
// (ann::IndexSubsample, from params), the build of the index params name (no cache: every round
// builds), timed apart; the index's own bytes (NeighborIndex::memoryBytes) and the process's
// peak RSS during dedup + gather + build above the RSS right before (PeakRss.h; −1 where the mark
// cannot be reset). The phantom is made before the round and is not in the delta; before each
// round the freed heap is handed back (malloc_trim), else a later round reuses the first one's
// freed pages and its delta reads near 0.
#include "core/RenderSettings.h"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace mvr::bench {

struct IndexScalingOptions {
    std::vector<int> sides;      // phantom edge lengths N (N³ voxels), 2…1024
    std::vector<int> dims{32};   // D per phantom, 1…4096
    int repeat = 3;              // rounds per (N, D), 1…100
    FullDataParams params = FullDataParams::defaults(); // backend, build parameters, threads, subsample
};

struct IndexScalingRow {
    int side = 0, dims = 0, round = 0;
    std::int64_t voxels = 0, unique = 0, points = 0; // points: in the index (after any subsample)
    double dedupSeconds = 0, subsampleSeconds = 0, buildSeconds = 0; // wall clock
    // Process CPU time (user + system, every thread) of the subsample and the build: on a shared
    // machine the serial build's wall time grows with the load, its CPU time much less.
    double subsampleCpuSeconds = 0, buildCpuSeconds = 0;
    std::int64_t indexBytes = 0, rssBefore = -1, peakRssDelta = -1;
    std::string index; // NeighborIndex::name()
};

// Throws InputError naming the option for bad options (before anything runs).
void checkIndexScalingOptions(const IndexScalingOptions& o);
std::vector<IndexScalingRow> runIndexScaling(const IndexScalingOptions& o,
                                             const std::function<void(const std::string&)>& log = {});
// side,dims,round,voxels,unique,points,dedup_s,subsample_s,build_s,subsample_cpu_s,build_cpu_s,
// index_bytes,rss_before_bytes,peak_rss_delta_bytes,index
void writeIndexScalingCsv(const std::vector<IndexScalingRow>& rows, const std::filesystem::path& path);
// One line per (N, D): medians of the rounds, and build CPU time / point relative to the first row.
std::string formatIndexScalingTable(const std::vector<IndexScalingRow>& rows);

} // namespace mvr::bench
