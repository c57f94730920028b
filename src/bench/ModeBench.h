#pragma once
// `mvr bench` as a library: the render modes' cost relative to the plain 1-D TF composite of the
// same volume (Renderer::renderBaseline: same camera, step and clip box), and each mode's peak RSS.
//
// Per image size, every configuration (the baseline and each mode × ESS setting) is warmed up,
// then rendered round-robin `runs` times, so slow drifts of the machine (thermal, other load) hit
// all of them alike; the ratio is median(mode) / median(baseline) of the same rounds. A basic or
// material mode's time is FrameStats::gpuMs (the ray-casting pass, glFinish-bounded wall time: on a
// software GL such as llvmpipe that is CPU time, so the CSV names the GL renderer that did it); a
// full-data mode's is a new view's whole frame (neighbour positions + composite; every run a fresh
// renderer, the index stays in memory), not the near-free re-composite of a view already computed.
//
// Empty-space skipping exists only in the modes that bind an occupancy grid (modeHasEmptySpace-
// Skipping). Every other mode renders the same pass whatever `ess` says, so it is measured once
// (ess "n/a"); with EssChoice::Both its speed-up is NaN ("n/a" in ess_speedup.csv).
//
// Peak RSS (PeakRss.h): before the timing, each configuration renders one frame from a renderer
// of its own, with the process's high-water mark reset right before and read right after; the
// renderer is then dropped, so a mode's figure holds the scene (volume, embedding, …), the GL
// context and that mode's own derived resources, not those of the modes before it. The full-data
// modes go last: their neighbour index stays in memory (pipeline::IndexProvider) once built.
#include "core/RenderMode.h"
#include "core/Scene.h"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace mvr {
class HeadlessContext;
}

namespace mvr::bench {

struct ImageSize {
    int width = 0, height = 0;
    std::string name() const; // "WxH"
    bool operator==(const ImageSize&) const = default;
};

enum class EssChoice { On, Off, Both };

struct ModeBenchOptions {
    std::vector<RenderMode> modes; // each once
    std::vector<ImageSize> sizes;  // each once
    int runs = 5;                  // timed renders per configuration, 1..1000
    int warmup = 1;                // untimed renders first, 0..100
    EssChoice ess = EssChoice::On;
    bool peakRss = true;           // the RSS pass (one extra frame per configuration)
};

// The default --modes: the single-pass modes of the basic TF and mip (the material modes are
// named explicitly; the full-data modes have bench-full).
std::vector<RenderMode> defaultBenchModes();
std::string modeListText(const std::vector<RenderMode>& modes); // "nn,preclass,…"
// "nn,embedded" → modes; "256x256,512x512" → sizes. Throw InputError naming `option` (a mode or
// size given twice, an unknown mode, a size that is not WxH with 1 ≤ W, H ≤ 16384, an empty list).
std::vector<RenderMode> parseModeList(const std::string& text, const std::string& option = "--modes");
std::vector<ImageSize> parseSizeList(const std::string& text, const std::string& option = "--sizes");
EssChoice parseEssChoice(const std::string& text, const std::string& option = "--ess");
// Throws InputError naming the option (--modes, --sizes, --runs, --warmup) for options that
// runModeBench would refuse; it calls this before rendering anything.
void checkOptions(const ModeBenchOptions& options);

struct ModeBenchRow {
    std::string size, mode, ess; // mode "baseline" with ess "-"; ess "n/a" without an occupancy grid
    std::vector<double> times;   // ms of every timed run
    double median = 0, min = 0, max = 0, ratio = 0; // ratio = median / median(baseline of this size)
    std::int64_t bricks = 0;     // 0: the pass used no occupancy grid
    std::int64_t peakRssBytes = -1; // −1: not measured (option off, or no /proc/self/clear_refs)
    // The memory budget of the row (measured with the RSS): the volume's values + the
    // neighbour indexes in memory (pipeline::IndexProvider, full-data modes) + the most the mode's
    // own GL textures and buffers held during its frame (gl::peakGpuBytes less what was live
    // before it) + cpuTableBytes. −1 when the RSS was not measured.
    std::int64_t indexBytes = -1, gpuTableBytes = -1, budgetBytes = -1;
    // What stands in for GL buffers where a mode composites on the CPU: the full-data modes'
    // per-sample positions on a software GL (FullDataRenderer::cpuTableBytes; on a GPU they are
    // the GL buffers counted in gpuTableBytes). 0 for every other mode.
    std::int64_t cpuTableBytes = 0;
};

struct EssSpeedup {
    std::string size, mode;
    double speedup = 0; // median ESS off / median ESS on; NaN for a mode without ESS
};

struct ModeBenchResult {
    std::string backend, renderer; // glBackendName, the GL context's description (HeadlessContext::description)
    std::string glRenderer;        // GL_RENDERER alone: what did the timing ("llvmpipe (LLVM 15.0.6, 256 bits)")
    std::string what;              // "name (WxHxZ, D d, step s)"
    std::int64_t volumeBytes = 0;  // the volume's voxel values: W·H·Z·D·4
    int runs = 0;
    bool essBoth = false;
    std::vector<ModeBenchRow> rows;       // per size: the baseline, then each mode × ESS
    std::vector<EssSpeedup> speedups;     // essBoth only: per size × mode
};

// What a host sees while the bench runs.
struct ModeBenchProgress {
    // One timed or warm-up render: run −1 = warm-up; `first`/`last`: the round's first/last one.
    struct Tick {
        std::string size, label; // label: "baseline", "nn/ess-on", "mip"
        int run = -1, runs = 0;
        double ms = 0;
        bool first = false, last = false;
    };
    std::function<void(const Tick&)> tick;
    // One RSS measurement (label as above, bytes −1 when not available).
    std::function<void(const std::string& size, const std::string& label, std::int64_t bytes)> rss;
    // The stage progress of a full-data frame (index builds can take minutes), per prefix such as
    // "[16x16 full]"; may be empty.
    std::function<std::function<void(double, const std::string&)>(const std::string& prefix)> stages;
};

// Renders `scene` (its settings.mode / emptySpaceSkipping are changed) in `ctx`.
ModeBenchResult runModeBench(Scene& scene, HeadlessContext& ctx, const ModeBenchOptions& options,
                             const ModeBenchProgress& progress = {});

// bench.csv: size,mode,ess,median_ms,min_ms,max_ms,ratio_to_baseline,runs,backend,renderer_string,
// peak_rss_bytes,volume_bytes,rss_to_volume (the RSS fields empty when not measured),gl_renderer,
// index_bytes,gpu_table_bytes,budget_bytes,rss_to_budget (empty when not measured).
void writeBenchCsv(const ModeBenchResult& result, const std::filesystem::path& file);
// ess_speedup.csv: size,mode,speedup ("n/a" for a mode without ESS).
void writeEssSpeedupCsv(const ModeBenchResult& result, const std::filesystem::path& file);
// The console table (and, with essBoth, the speed-ups).
std::string formatModeBenchTable(const ModeBenchResult& result);

} // namespace mvr::bench
