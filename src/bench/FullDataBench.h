#pragma once
// `mvr bench-full` as a library: run time against error for the full-data pipeline
// (docs/decisions.md D7). On a seeded random subset of the view's rays (every ray with rays = 0)
// each configuration of the grid (FullDataGrid.h) resolves every sample it needs; its time is
// measured on those rays and extrapolated to the frame by the ray count (time per frame ≈ time ×
// rays in the view / rays measured; time per sample = time / planned samples). The error is
// measured on the same rays against exact search:
//
//   ground truth = exact k-NN (ExactKnn: ann::KdTreeIndex up to D 16, a pivot search above; both
//   bit-identical to ann::ExactIndex, cross-checked against it on a seeded sample) over every
//   unmasked voxel, for every non-air sample, with the configuration's own estimator (k, MST,
//   slack, aggregation) — "what this estimator gives without approximate search and without
//   skipping"; a second column compares with one common truth for all rows: exact search with the
//   default preset's estimator (FullDataBenchTruth.h).
//
//   region error, its part in tight cells, image error: FullDataBenchErrors.h.
//
// Field rows (s = 2, 3, 4): the field is built once (its build time is a column of its own); the
// frame time is a GPU render of the whole view from the field, the error uses the field's
// position at every sample of the measured rays.
//
// The neighbour index of a row: its build time (index_build_s) and where it came from (index):
// "built" by this row, "shared" with an earlier row of this run (same volume, backend and build
// parameters; the build time is that build's), or "disk" (read from the run's index cache folder:
// a file of an earlier run with the same --out, or of this run after the index left the memory
// cache; no build time then, index_load_s instead).
//
// measureFrames() runs chosen configurations on every ray of the view (time measured, not
// extrapolated), in interleaved rounds; measureTfEdit() renders the whole view with the default
// preset, then edits the TF (colours, then opacities) and times the re-composites.
//
// serialBuilds builds every graph index on one thread: threaded hnswlib builds differ from one
// build to the next (and so do the errors measured on them), a serial build does not.
#include "bench/FullDataGrid.h"
#include "bench/ModeBench.h"
#include "core/Scene.h"
#include "pipeline/PipelineStats.h"
#include "render/HeadlessContext.h"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace mvr::bench {

struct FullDataBenchOptions {
    ImageSize size{512, 512};
    int rays = 2000;                       // measured per configuration (seeded subset); 0 = all
    std::uint64_t seed = 1;                // of the ray subset
    int repeat = 3;                        // timing rounds per configuration (median), 1..100
    int threads = 0;                       // 0 = all cores
    std::vector<std::string> configs;      // names from the grid; empty = all of it
    std::vector<std::string> frameConfigs; // also run on every ray of the view (no field rows)
    int frameRepeat = 1;                   // whole-view rounds, 1..20
    bool serialBuilds = false;
    std::filesystem::path out;             // the run's folder: the index cache lives in it
    std::string grid;                      // a grid file; empty = the built-in grid
    GlBackend gl = defaultGlBackend();     // field rows and the TF edit render
};

struct FullDataBenchRow {
    GridConfig c;
    double seconds = 0, frameSeconds = 0, usPerSample = 0, fieldBuildSeconds = 0;
    std::vector<double> times; // of every timing round
    pipeline::ResolveCounts counts;
    std::int64_t retired = 0;
    double regionOwn = 0, regionCommon = 0, imageMeanAbs = 0, imageOver = 0;
    std::int64_t relevant = 0;
    std::int64_t relevantTight = -1, differTight = 0; // own truth, samples in tight cells (−1: no map)
    std::string index;                                // built | shared | disk
    double indexBuildSeconds = 0, indexLoadSeconds = 0; // build: dedup + any subsample + build
    std::int64_t indexPoints = 0;                     // points in the index (fewer with index_subsample)
};

struct FullDataFrameRow {
    std::string name;
    std::vector<double> seconds; // per round
};

struct TfEditTimes {
    double runSeconds = 0, colourSeconds = 0, opacitySeconds = 0;
};

// What the rows are measured on.
struct FullDataBenchRun {
    std::string what;                 // the scene's name
    std::size_t raysMeasured = 0, raysFrame = 0;
    std::int64_t samplesMeasured = 0, samplesFrame = 0;
    std::int64_t exactQueries = 0;
    double exactSeconds = 0;
};

// Options and grid are checked by the constructor (InputError naming --configs, --frame-configs,
// --rays, --repeat, --frame-repeat, --threads, --size, --grid), before anything is measured.
class FullDataBench {
public:
    // `log` receives the progress lines (one per call, without newline); `stage` the stages of index
    // builds, exact search and position runs.
    struct Progress {
        std::function<void(const std::string& line)> log;
        std::function<void(double fraction, const std::string& stage)> stage;
    };
    FullDataBench(const Scene& scene, FullDataBenchOptions options, Progress progress = {});
    ~FullDataBench();
    FullDataBench(const FullDataBench&) = delete;
    FullDataBench& operator=(const FullDataBench&) = delete;

    const std::vector<GridConfig>& configs() const; // the rows measureConfigs() will measure
    // Plans the rays and computes the exact neighbours (once; the measure* calls do it when needed).
    void prepare();
    const FullDataBenchRun& run();
    std::vector<FullDataBenchRow> measureConfigs();
    std::vector<FullDataFrameRow> measureFrames(); // empty without frameConfigs
    TfEditTimes measureTfEdit();

private:
    struct Impl;
    std::unique_ptr<Impl> d_;
};

// bench_full.csv (one row per configuration; the `reference` row's frame time gives
// speedup_vs_reference) and the console table.
void writeFullDataCsv(const std::vector<FullDataBenchRow>& rows, const FullDataBenchRun& run,
                      const std::filesystem::path& file);
std::string formatFullDataTable(const std::vector<FullDataBenchRow>& rows);
// bench_full_frames.csv: config,seconds_whole_view,speedup_vs_first,rounds,seconds_each.
void writeFramesCsv(const std::vector<FullDataFrameRow>& frames, const std::filesystem::path& file);
std::string formatFrames(const std::vector<FullDataFrameRow>& frames);

} // namespace mvr::bench
