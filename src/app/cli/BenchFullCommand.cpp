// `mvr bench-full --scene S.json | --phantom N[,D] [--size 512x512] [--rays 2000] [--seed 1]
//                 [--configs all|name,…] [--frame-configs name,… [--frame-repeat R]] [--serial-builds]
//                 [--gl egl|osmesa] [--tf-edit] [--out DIR]`
//
// Run time against error for the full-data pipeline (docs/decisions.md D7). On a seeded random
// subset of the view's rays (every ray with --rays 0) each configuration of the grid — the
// reference plugin's preset, backends, M / efConstruction / ef, k, MST on/off, aggregation, each
// "skip what a scene does not need" strategy and the position field factor s — resolves every
// sample it needs; its time is measured on those rays and extrapolated to the frame by the ray
// count (time per frame ≈ time × rays in the view / rays measured; time per sample = time / planned
// samples). The error is measured on the same rays against exact search:
//
//   ground truth = exact k-NN (BenchFullExact: ann::KdTreeIndex up to D 16, a pivot search above;
//   both bit-identical to ann::ExactIndex, cross-checked against it on a seeded sample) over every
//   unmasked voxel, for every non-air sample, with the configuration's own estimator (k, MST, slack,
//   aggregation) — "what this estimator gives without approximate search and without skipping";
//   a second column compares with one common truth for all rows: exact search with the
//   default preset's estimator.
//
//   region error = fraction of the relevant samples whose TF region (the top-most region at the
//   position, i.e. its material id) differs from the truth; relevant = the non-air truth samples
//   up to where the truth's composite terminates (ERT), a sample the configuration did not resolve
//   there counts as differing.
//   region_error_in_tight = the part of the region error from resolved samples in tight cells
//   (interpolated, never searched; the rest comes from corner seeds, searches and samples past
//   an early termination), with relevant_tight the relevant samples there; empty for rows
//   without tight cells.
//   image error = per measured pixel, mean |Δ| over RGB and the fraction of pixels with a channel
//   off by more than 2/255 (CPU compositing of both position sets, same TF and background).
//
// Field rows (s = 2, 3, 4): the field is built once (its build time is a column of its own); the
// frame time is a GPU render of the whole view from the field, the error uses the field's
// position at every sample of the measured rays.
//
// --frame-configs runs the named configurations on every ray of the view (time measured, not
// extrapolated), in R interleaved rounds (--frame-repeat); DIR/bench_full_frames.csv has each
// round and the median, and the speed-ups are ratios of medians against the first one named.
//
// The `reference` row searches with hnswlib's searchKnn, as the reference plugin does
// (FullDataParams::librarySearch); `reference mvr-search` has its parameters on mvr's own search
// (the same neighbours), so the two split what the search code gains from what skipping gains.
//
// --serial-builds builds every graph index on one thread: threaded hnswlib builds differ from one
// build to the next (and so do the errors measured on them), a serial build does not.
//
// --tf-edit additionally renders the whole view with the default preset through the renderer,
// then edits the TF (colours only, then opacities) and reports the re-composite time against the
// full run. Writes DIR/bench_full.csv, then draws DIR/bench_full.png (time per frame against region
// error, the Pareto front, default and reference labelled) with `mvr-plot full` when that program is
// installed ($MVR_PLOT, else PATH: PlotScript.h); without it the CSV stands alone and a line names
// the command that draws the figure.
#ifdef MVR_HAVE_RENDER
#include "BenchFullExact.h"
#include "CliCommon.h"
#include "Commands.h"
#include "PlotScript.h"

#include "ann/ExactIndex.h"
#include "ann/HnswIndex.h"
#include "ann/NeighborIndex.h"
#include "ann/VoxelIndexSource.h"
#include "core/Color.h"
#include "bench/FullDataGrid.h"
#include "core/Random.h"
#include "core/io/AtomicFile.h"
#include "core/Scene.h"
#include "core/TfTextures.h"
#include "pipeline/ColorRayCompositor.h"
#include "pipeline/CpuSampleCollector.h"
#include "pipeline/FullDataPipeline.h"
#include "pipeline/PositionField.h"
#include "pipeline/PositionResolver.h"
#include "pipeline/RayPlanner.h"
#include "pipeline/SearchResources.h"
#include "render/FullDataRenderer.h"
#include "render/HeadlessContext.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numeric>
#include <set>
#include <string>
#include <unistd.h>
#include <vector>

namespace mvr::cli {

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string fmt(double v, const char* f = "%.4g");

// The grid is data: src/bench/full_data_grid.json (or --grid FILE), see bench/FullDataGrid.h.
using Config = bench::GridConfig;

struct EstimatorKey {
    int k;
    Aggregation a;
    bool mst;
    double slack;
    bool operator<(const EstimatorKey& o) const {
        return std::tie(k, a, mst, slack) < std::tie(o.k, o.a, o.mst, o.slack);
    }
    static EstimatorKey of(const FullDataParams& p) {
        const FullDataParams q = pipeline::PositionCacheKey::positionParams(p);
        return {q.k, q.aggregation, q.mstFilter, q.mstSlack};
    }
};

// Exact neighbours of every non-air sample of the measured rays (kMax per sample).
struct Truth {
    int kMax = 0;
    std::vector<std::int64_t> row; // per sample: row into labels/dist, −1 = air
    std::vector<std::int64_t> labels;
    std::vector<float> dist;
    double seconds = 0;
    std::int64_t queries = 0;
};

struct Row {
    Config c;
    double seconds = 0, frameSeconds = 0, usPerSample = 0, buildSeconds = 0, indexSeconds = 0;
    std::vector<double> times; // of every timing round
    pipeline::ResolveCounts counts;
    std::int64_t retired = 0;
    double regionOwn = 0, regionCommon = 0, imageMeanAbs = 0, imageOver = 0;
    std::int64_t relevant = 0;
    std::int64_t relevantTight = -1, differTight = 0; // own truth, samples in tight cells (−1: no map)
};

int regionOf(const MaterialIdImage& ids, const glm::vec2& p) {
    if (pipeline::isAir(p)) return -1;
    return ids.at(texelIndex(p.x, ids.size), texelIndex(p.y, ids.size));
}

struct ErrorStats {
    double region = 0, meanAbs = 0, over = 0;
    std::int64_t relevant = 0, differ = 0;
    // The part of `region` in tight cells (interpolated, never searched), when a map is given.
    std::int64_t relevantTight = 0, differTight = 0; // resolved and wrong
    std::int64_t unresolved = 0; // relevant samples after the configuration's ray terminated
};

// Positions `pos` with resolved prefixes `known` against truth positions `truth` (all resolved).
// With `tight`, the region errors of samples in its tight cells are counted apart as well.
ErrorStats compare(const pipeline::RayPlan& plan, const std::vector<glm::vec2>& pos, const std::vector<std::int32_t>& known,
                   const std::vector<glm::vec2>& truth, const pipeline::ColorRayCompositor& comp,
                   const MaterialIdImage& ids, const glm::dvec4& bg, const pipeline::TightCellMap* tight = nullptr,
                   VolumeSize size = {}) {
    ErrorStats e;
    std::int64_t differ = 0, relevant = 0, over = 0;
    double absSum = 0;
    for (std::size_t r = 0; r < plan.rays.size(); ++r) {
        const pipeline::PlannedRay& ray = plan.rays[r];
        const glm::vec2* t = truth.data() + ray.firstSample;
        const glm::vec2* p = pos.data() + ray.firstSample;
        pipeline::CompositeState st;
        comp.advance(st, ray, t, ray.samples, true);
        const std::int32_t last = st.terminated ? st.next : ray.samples; // samples [0, last) matter
        for (std::int32_t i = 0; i < last; ++i) {
            if (pipeline::isAir(t[i])) continue;
            ++relevant;
            const bool unresolved = i >= known[r];
            const bool wrong = unresolved || regionOf(ids, p[i]) != regionOf(ids, t[i]);
            differ += wrong;
            e.unresolved += unresolved;
            if (tight && tight->tight(pipeline::cellOf(ray.samplePosition(i, plan.view.step), size))) {
                ++e.relevantTight;
                e.differTight += wrong && !unresolved;
            }
        }
        const glm::dvec4 a = overBackground(st.acc, bg), b = overBackground(comp.composite(ray, p, known[r]), bg);
        double m = 0;
        for (int k = 0; k < 3; ++k) {
            absSum += std::abs(a[k] - b[k]);
            m = std::max(m, std::abs(a[k] - b[k]));
        }
        over += m > 2.0 / 255.0;
    }
    e.relevant = relevant;
    e.differ = differ;
    e.region = relevant ? double(differ) / double(relevant) : 0.0;
    e.meanAbs = plan.rays.empty() ? 0.0 : absSum / (3.0 * double(plan.rays.size()));
    e.over = plan.rays.empty() ? 0.0 : double(over) / double(plan.rays.size());
    return e;
}

std::string fmt(double v, const char* f) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

// OpenMP's wait policy and OpenBLAS's kernel are read when the libraries load, so they can only
// be chosen by starting the process again with them in the environment:
//  * OMP_WAIT_POLICY=passive: the pipeline alternates many short parallel regions (ours and the
//    backends'); with the default spin-waiting, idle team threads burn the other core, which on a
//    shared 2-core machine slowed runs down by up to 10× (measured). The user's choice wins.
//  * OPENBLAS_CORETYPE: OpenBLAS 0.3.21 does not recognise this CPU family and falls back to a
//    slow generic kernel (≈ 17 GFLOP/s against ≈ 90 with SkylakeX, measured on a 2-core
//    AVX-512 machine); pick the kernel the CPU has (faiss backends use BLAS).
void reexecWithRuntimeSettings() {
    if (std::getenv("MVR_BENCH_FULL_REEXEC")) return;
    bool change = false;
    if (!std::getenv("OMP_WAIT_POLICY")) {
        setenv("OMP_WAIT_POLICY", "passive", 0);
        change = true;
    }
    if (!std::getenv("OPENBLAS_CORETYPE")) {
        std::ifstream cpuinfo("/proc/cpuinfo");
        const std::string all((std::istreambuf_iterator<char>(cpuinfo)), std::istreambuf_iterator<char>());
        const char* core = all.find(" avx512f") != std::string::npos ? "SkylakeX"
                           : all.find(" avx2") != std::string::npos  ? "Haswell"
                                                                     : nullptr;
        if (core) {
            setenv("OPENBLAS_CORETYPE", core, 0);
            change = true;
        }
    }
    if (!change) return;
    setenv("MVR_BENCH_FULL_REEXEC", "1", 1);
    std::ifstream in("/proc/self/cmdline", std::ios::binary);
    const std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<std::string> args;
    for (std::size_t i = 0; i < raw.size();) {
        const std::size_t e = raw.find('\0', i);
        args.push_back(raw.substr(i, e == std::string::npos ? std::string::npos : e - i));
        if (e == std::string::npos) break;
        i = e + 1;
    }
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::fflush(stdout);
    ::execv("/proc/self/exe", argv.data());
    // exec failed: carry on with the settings we have.
}

} // namespace

Action addBenchFullCommand(CLI::App& app) {
    auto* cmd = app.add_subcommand("bench-full", "Run time against error of the full-data pipeline configurations");
    struct Opts {
        std::string scene, phantom, size = "512x512", configs = "all", frameConfigs, gl, out = "bench-full", grid;
        std::vector<std::string> set;
        bool listConfigs = false;
        int rays = 2000, threads = 0, repeat = 3, frameRepeat = 1;
        std::uint64_t seed = 1;
        bool tfEdit = false, fullFrameDefault = false, serialBuilds = false;
    };
    auto o = std::make_shared<Opts>();
    auto* sceneOpt = cmd->add_option("--scene", o->scene, "scene JSON");
    auto* phantomOpt = cmd->add_option("--phantom", o->phantom, "the phantom N³ with D values: N[,D] (D 8)");
    sceneOpt->excludes(phantomOpt);
    cmd->add_option("--size", o->size, "image size WxH")->capture_default_str();
    cmd->add_option("--rays", o->rays, "rays measured per configuration (seeded random subset; 0 = all)")
        ->check(CLI::Range(0, 1 << 30))
        ->capture_default_str();
    cmd->add_option("--seed", o->seed, "seed of the ray subset")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    cmd->add_option("--repeat", o->repeat, "timing rounds per configuration (median)")
        ->check(CLI::Range(1, 100))
        ->capture_default_str();
    cmd->add_option("--configs", o->configs, "'all' or comma-separated configuration names")->capture_default_str();
    cmd->add_option("--frame-configs", o->frameConfigs,
                    "comma-separated configurations also run on every ray of the view (measured, not extrapolated)");
    cmd->add_option("--frame-repeat", o->frameRepeat,
                    "whole-view rounds over the --frame-configs, interleaved (median per configuration)")
        ->check(CLI::Range(1, 20))
        ->capture_default_str();
    cmd->add_option("--threads", o->threads, "threads (0 = all cores)")
        ->check(CLI::Range(0, 1024))
        ->capture_default_str();
    addGlOption(cmd, o->gl);
    cmd->add_flag("--serial-builds", o->serialBuilds,
                  "build every graph index on one thread (deterministic: errors reproduce from run to run; "
                  "cached apart in DIR/index-cache-serial); searches still use --threads");
    cmd->add_flag("--tf-edit", o->tfEdit, "also time a full-view run of the default preset and TF-edit re-composites");
    cmd->add_flag("--full-frame-default", o->fullFrameDefault,
                  "with --tf-edit: report the full-view run's time next to the extrapolated one");
    cmd->add_option("--out", o->out, "output folder (bench_full.csv; bench_full.png with mvr-plot)")->capture_default_str();
    addSetOption(cmd, o->set); // each configuration then sets its own full_data keys
    cmd->add_option("--grid", o->grid,
                    "JSON file of configurations to measure instead of the built-in grid (src/bench/full_data_grid.json)");
    cmd->add_flag("--list-configs", o->listConfigs, "print the configurations (name, group, base, settings) and exit");
    return [o]() {
        if (o->listConfigs) {
            FullDataParams run = FullDataParams::defaults();
            run.threads = o->threads;
            std::fputs(bench::listGrid(bench::loadGrid(o->grid, run)).c_str(), stdout);
            return 0;
        }
        if (o->scene.empty() == o->phantom.empty())
            throw CLI::ValidationError("--scene/--phantom", "give exactly one of --scene S.json or --phantom N[,D]");
        reexecWithRuntimeSettings();
        const auto [w, h] = parseSize(o->size);
        checkSettingAssignments(o->set);
        Scene scene = o->scene.empty() ? phantomSceneOption(o->phantom) : loadScene(o->scene);
        applySettings(scene, o->set);
        const Camera cam = scene.effectiveCamera();
        std::filesystem::create_directories(o->out);
        // Threaded hnswlib builds differ from one build to the next, and so do the errors measured
        // on them; a serial build is deterministic. The cache key does not hold the thread count,
        // so serial builds get a folder of their own.
        const std::string cacheFolder =
            (std::filesystem::path(o->out) / (o->serialBuilds ? "index-cache-serial" : "index-cache")).string();
        FullDataParams def = FullDataParams::defaults();
        def.threads = o->threads;
        // The whole grid once: --configs picks from it, --frame-configs points into it.
        FullDataParams gridRun = def; // where and how the rows run
        gridRun.indexCache = cacheFolder;
        const std::vector<Config> all = bench::loadGrid(o->grid, gridRun);
        std::vector<Config> grid = all;
        if (o->configs != "all") {
            std::vector<Config> pick;
            for (const std::string& n : splitCommas(o->configs)) {
                auto it = std::find_if(all.begin(), all.end(), [&](const Config& c) { return c.name == n; });
                if (it == all.end()) {
                    std::string names;
                    for (const Config& c : all) names += (names.empty() ? "" : ", ") + c.name;
                    throw CLI::ValidationError("--configs", "unknown configuration '" + n + "'; known: " + names);
                }
                pick.push_back(*it);
            }
            grid = pick;
        }
        // The whole-view configurations are checked before anything runs, not after the subset.
        std::vector<const Config*> chosen;
        if (!o->frameConfigs.empty()) {
            for (const std::string& n : splitCommas(o->frameConfigs)) {
                auto it = std::find_if(all.begin(), all.end(), [&](const Config& c) { return c.name == n; });
                if (it == all.end() || it->params.fieldFactor > 0)
                    throw CLI::ValidationError("--frame-configs", "unknown or field configuration '" + n + "'");
                chosen.push_back(&*it);
            }
            if (chosen.empty())
                throw CLI::ValidationError("--frame-configs", "no configuration named in '" + o->frameConfigs + "'");
        }
        const RenderSettings& rs = scene.settings;
        const pipeline::ViewSpec view = FullDataRenderer::viewOf(scene, cam, w, h);
        const pipeline::RayPlan full = pipeline::RayPlanner::plan(view);
        std::vector<std::size_t> pick(full.rays.size());
        std::iota(pick.begin(), pick.end(), std::size_t(0));
        if (o->rays > 0 && std::size_t(o->rays) < pick.size()) {
            Random rng(o->seed);
            for (std::size_t i = 0; i < std::size_t(o->rays); ++i)
                std::swap(pick[i], pick[i + std::size_t(rng.next() % std::uint64_t(pick.size() - i))]);
            pick.resize(std::size_t(o->rays));
            std::sort(pick.begin(), pick.end());
        }
        if (full.rays.empty())
            throw CLI::ValidationError("--scene/--size", "no ray of the " + o->size +
                                                             " view hits the volume (camera, clip box): nothing to measure");
        const pipeline::RayPlan sub = pipeline::RayPlanner::subset(full, pick);
        const double scale = sub.rays.empty() ? 0.0 : double(full.rays.size()) / double(sub.rays.size());
        const VolumeSize vs = scene.volume->size();
        std::printf("bench-full %s (%dx%dx%d, D %d) at %dx%d, step %g: %zu rays hit (%lld samples); measuring %zu rays "
                    "(%lld samples, seed %llu), ×%.1f to the frame\n",
                    scene.name.c_str(), vs.x, vs.y, vs.z, scene.volume->dims(), w, h, rs.stepSize, full.rays.size(),
                    (long long)full.totalSamples, sub.rays.size(), (long long)sub.totalSamples,
                    (unsigned long long)o->seed, scale);
        std::fflush(stdout);

        std::printf("data spread √(Σ var) = %.4g (the unit of tight_cell_data_eps)\n",
                    pipeline::TightCellMap::dataSpread(*scene.volume));
        const ColorTfImage tf = rasterizeColorTf(scene.tf);
        const MaterialIdImage ids = rasterizeMaterialIds(scene.tf);
        const pipeline::ColorRayCompositor comp(tf, rs.stepSize, rs.ertThreshold);
        // A bar on a terminal, a few plain lines in a log (CliCommon's stderrProgress).
        const auto progress = stderrProgress(" ");
        auto ensureIndex = [&](const FullDataParams& p) {
            if (!o->serialBuilds) return;
            FullDataParams q = p;
            q.threads = 1; // the build thread count (NeighborIndexFactory)
            q.indexCache = cacheFolder;
            pipeline::IndexProvider::shared().get(*scene.volume, q, progress);
        };

        // --- exact neighbours of every non-air sample of the measured rays ---
        Truth truth;
        pipeline::LabelPositions truthLabels;
        {
            int kMax = EstimatorKey::of(def).k;
            for (const Config& c : grid) kMax = std::max(kMax, EstimatorKey::of(c.params).k);
            truth.kMax = kMax;
            const int d = scene.volume->dims();
            std::vector<float> values(std::size_t(sub.totalSamples) * std::size_t(d)), weights(std::size_t(sub.totalSamples));
            pipeline::CpuSampleCollector cpu(*scene.volume, o->threads);
            std::vector<pipeline::SampleSegment> segs;
            for (std::size_t r = 0; r < sub.rays.size(); ++r)
                segs.push_back({std::uint32_t(r), 0, sub.rays[r].samples, sub.rays[r].firstSample});
            cpu.collect(sub, segs, values.data(), weights.data());
            truth.row.assign(std::size_t(sub.totalSamples), -1);
            std::vector<float> queries;
            for (std::int64_t i = 0; i < sub.totalSamples; ++i) {
                if (weights[std::size_t(i)] < 0.5f) continue;
                truth.row[std::size_t(i)] = truth.queries++;
                queries.insert(queries.end(), values.begin() + i * d, values.begin() + (i + 1) * d);
            }
            std::printf("exact %d-NN of %lld samples ...\n", kMax, (long long)truth.queries);
            std::fflush(stdout);
            const ann::VoxelIndexSource src = ann::VoxelIndexSource::fromVolume(*scene.volume, {}, o->threads);
            const std::vector<float> uniq = src.gatherUnique(*scene.volume, o->threads);
            auto t0 = Clock::now();
            const BenchFullExact exact(uniq.data(), src.uniqueCount(), d, src.representatives(), o->threads);
            std::printf("  %s over %lld points in %.1f s\n", exact.method().c_str(), (long long)src.uniqueCount(),
                        secondsSince(t0));
            truth.labels.resize(std::size_t(truth.queries) * std::size_t(kMax));
            truth.dist.resize(truth.labels.size());
            t0 = Clock::now();
            const std::int64_t chunk = 5000;
            for (std::int64_t q = 0; q < truth.queries; q += chunk) {
                const std::int64_t n = std::min(chunk, truth.queries - q);
                exact.search(queries.data() + q * d, n, kMax, truth.labels.data() + q * kMax, truth.dist.data() + q * kMax);
                progress(double(q + n) / double(std::max<std::int64_t>(truth.queries, 1)), "exact search");
            }
            truth.seconds = secondsSince(t0);
            std::printf("  exact search: %.1f s (%.0f queries/s)\n", truth.seconds,
                        double(truth.queries) / std::max(truth.seconds, 1e-9));
            // Cross-check the pruned search against brute force on a seeded sample of the queries.
            {
                ann::ExactIndex brute;
                brute.build(uniq.data(), src.uniqueCount(), d, src.representatives());
                const std::int64_t m = std::min<std::int64_t>(100, truth.queries);
                std::vector<float> qs;
                std::vector<std::int64_t> which;
                Random rq(o->seed + 7);
                for (std::int64_t i = 0; i < m; ++i) {
                    const std::int64_t q = std::int64_t(rq.next() % std::uint64_t(truth.queries));
                    which.push_back(q);
                    qs.insert(qs.end(), queries.begin() + q * d, queries.begin() + (q + 1) * d);
                }
                std::vector<std::int64_t> bl(std::size_t(m) * std::size_t(kMax));
                std::vector<float> bd(bl.size());
                brute.search(qs.data(), m, kMax, bl.data(), bd.data(), o->threads);
                std::int64_t same = 0;
                for (std::int64_t i = 0; i < m; ++i)
                    same += std::equal(bl.begin() + i * kMax, bl.begin() + (i + 1) * kMax,
                                       truth.labels.begin() + which[std::size_t(i)] * kMax);
                std::printf("  cross-check against brute force: %lld of %lld queries identical\n", (long long)same,
                            (long long)m);
                if (same != m) throw std::runtime_error("bench-full: the pruned exact search disagrees with brute force");
            }
            truthLabels = pipeline::LabelPositions(*scene.volume, *scene.embedding, src);
        }
        std::map<EstimatorKey, std::vector<glm::vec2>> truthPositions;
        auto truthFor = [&](const FullDataParams& p) -> const std::vector<glm::vec2>& {
            const EstimatorKey key = EstimatorKey::of(p);
            auto it = truthPositions.find(key);
            if (it != truthPositions.end()) return it->second;
            std::vector<glm::vec2> pos(std::size_t(sub.totalSamples), glm::vec2(pipeline::kAirPosition));
            const pipeline::PositionEstimator est(pipeline::EstimatorParams::from(p));
            for (std::int64_t i = 0; i < sub.totalSamples; ++i) {
                const std::int64_t q = truth.row[std::size_t(i)];
                if (q < 0) continue;
                glm::dvec2 out;
                if (pipeline::PositionResolver::estimateFromRow(est, truthLabels,
                                                                truth.labels.data() + q * truth.kMax,
                                                                truth.dist.data() + q * truth.kMax, key.k, out))
                    pos[std::size_t(i)] = glm::vec2(out);
            }
            return truthPositions.emplace(key, std::move(pos)).first->second;
        };
        const std::vector<glm::vec2>& common = truthFor(def);

        std::unique_ptr<HeadlessContext> ctx;
        std::unique_ptr<FullDataRenderer> fieldRenderer;
        std::unique_ptr<gl::Texture> target;
        auto gl = [&]() {
            if (!ctx) {
                ctx = HeadlessContext::create(glBackendOption(o->gl));
                target = std::make_unique<gl::Texture>(gl::Texture::create2D(GL_RGBA32F, w, h));
            }
        };

        std::vector<Row> rows;
        std::map<std::uint64_t, std::int64_t> unreachable; // hnsw layer-0 diagnostic per index generation
        for (const Config& c : grid) {
            std::printf("[%zu/%zu] %s ...\n", rows.size() + 1, grid.size(), c.name.c_str());
            std::fflush(stdout);
            ensureIndex(c.params);
            Row row;
            row.c = c;
            std::vector<glm::vec2> pos;
            std::vector<std::int32_t> known(sub.rays.size());
            pipeline::FullDataPipeline pipe; // outlives the error split below (its tight-cell map)
            if (c.params.fieldFactor > 0) {
                const std::int64_t bytes = std::int64_t(vs.x) * vs.y * vs.z * c.params.fieldFactor * c.params.fieldFactor *
                                           c.params.fieldFactor * 16;
                if (bytes > pipeline::PositionField::kMaxBytes) {
                    std::printf("    skipped: the field would take %lld MiB (limit %lld MiB)\n", (long long)(bytes >> 20),
                                (long long)(pipeline::PositionField::kMaxBytes >> 20));
                    continue;
                }
                gl();
                Scene fs = scene;
                fs.settings.mode = RenderMode::Full;
                fs.settings.fullData = c.params;
                fieldRenderer = std::make_unique<FullDataRenderer>(ctx->limits());
                fieldRenderer->setProgress(progress);
                const FullDataFrameInfo first = fieldRenderer->render(fs, cam, w, h, *target);
                row.buildSeconds = first.fieldBuildMs / 1000.0;
                std::vector<double> frames;
                for (int i = 0; i < 3; ++i) frames.push_back(fieldRenderer->render(fs, cam, w, h, *target).compositeMs / 1000.0);
                row.frameSeconds = median(frames);
                row.seconds = row.frameSeconds / std::max(scale, 1e-12);
                row.counts = fieldRenderer->field().counts();
                pos.assign(std::size_t(sub.totalSamples), glm::vec2(pipeline::kAirPosition));
                for (std::size_t r = 0; r < sub.rays.size(); ++r) {
                    const pipeline::PlannedRay& ray = sub.rays[r];
                    for (std::int32_t i = 0; i < ray.samples; ++i)
                        pos[std::size_t(ray.firstSample + i)] = fieldRenderer->field().positionAt(ray.samplePosition(i, rs.stepSize));
                    known[r] = ray.samples;
                }
                row.usPerSample = row.frameSeconds * 1e6 / double(std::max<std::int64_t>(full.totalSamples, 1));
                fieldRenderer.reset();
            } else {
                pipe.setProgress(progress);
                pipe.preparePlan(scene.volume, scene.embedding, c.params, sub, 1);
                row.indexSeconds = pipe.stats().indexSeconds;
                // Counted once per index (many rows share one).
                const pipeline::IndexHandle& ih = pipe.resources().index();
                if (auto* hi = dynamic_cast<const ann::HnswIndex*>(ih.index.get())) {
                    auto [it, fresh] = unreachable.try_emplace(ih.generation, 0);
                    if (fresh) it->second = hi->unreachableFromEntry();
                    std::printf("    hnsw layer 0: %lld of %lld points unreachable from the entry point\n",
                                (long long)it->second, (long long)hi->size());
                }
                // The index is ready now; time the run itself (planning excluded: it is the same
                // for every configuration and costs milliseconds).
                pipe.setCompositor(&comp, 1);
                const auto t0 = Clock::now();
                pipe.run();
                row.seconds = secondsSince(t0);
                row.counts = pipe.stats().counts;
                row.retired = pipe.stats().retiredRays;
                const pipeline::PipelineStats& ps = pipe.stats();
                std::printf("    direct %.3f s, collect %.3f s, classify %.3f s, search %.3f s (%.0f queries/s), estimate %.3f s, ert %.3f s, "
                            "%lld batches, %lld waves\n",
                            ps.directSeconds, ps.collectSeconds, ps.timings.classifySeconds, ps.timings.searchSeconds,
                            double(ps.counts.queries()) / std::max(ps.timings.searchSeconds, 1e-9),
                            ps.timings.estimateSeconds, ps.ertSeconds, (long long)ps.batches, (long long)ps.waves);
                pos = pipe.cache().positions();
                for (std::size_t r = 0; r < sub.rays.size(); ++r) known[r] = pipe.cache().resolved(r);
                row.frameSeconds = row.seconds * scale;
                row.usPerSample = row.seconds * 1e6 / double(std::max<std::int64_t>(sub.totalSamples, 1));
            }
            // The tight cells the run used (null for field rows and rows without them).
            const pipeline::TightCellMap* tightMap = c.params.fieldFactor == 0 ? pipe.resources().tightCells() : nullptr;
            const ErrorStats own =
                compare(sub, pos, known, truthFor(c.params), comp, ids, rs.background, tightMap, scene.volume->size());
            if (tightMap) {
                row.relevantTight = own.relevantTight;
                row.differTight = own.differTight;
            }
            const ErrorStats com = compare(sub, pos, known, common, comp, ids, rs.background);
            row.regionOwn = own.region;
            row.regionCommon = com.region;
            row.imageMeanAbs = own.meanAbs;
            row.imageOver = own.over;
            row.relevant = own.relevant;
            std::printf("    %.3f s on the subset → %.2f s per frame, %.3f µs/sample; searched %lld (%lld twice), tight %lld, corner %lld, "
                        "air %lld (searched %lld); region error %.5f (common %.5f), image mean |Δ| %.5f, over 2/255 %.4f\n",
                        row.seconds, row.frameSeconds, row.usPerSample, (long long)row.counts.searched, (long long)row.counts.refined,
                        (long long)row.counts.tight, (long long)row.counts.corner, (long long)row.counts.air,
                        (long long)row.counts.airSearched, row.regionOwn, row.regionCommon, row.imageMeanAbs,
                        row.imageOver);
            if (row.relevantTight >= 0)
                std::printf("    of the region error: %lld relevant samples unresolved (the ray terminated before the "
                            "truth's), %lld of %lld wrong in tight cells, %lld of %lld elsewhere\n",
                            (long long)own.unresolved, (long long)row.differTight, (long long)row.relevantTight,
                            (long long)(own.differ - own.unresolved - row.differTight),
                            (long long)(row.relevant - row.relevantTight));
            std::fflush(stdout);
            row.times.push_back(row.seconds);
            rows.push_back(row);
        }
        // More timing rounds, round-robin over the configurations, so a slow phase of a shared
        // machine hits all of them alike; the time is the median of the rounds.
        for (int rep = 1; rep < o->repeat; ++rep) {
            std::printf("timing round %d of %d ...\n", rep + 1, o->repeat);
            std::fflush(stdout);
            for (Row& row : rows) {
                if (row.c.params.fieldFactor > 0) continue;
                pipeline::FullDataPipeline pipe;
                pipe.preparePlan(scene.volume, scene.embedding, row.c.params, sub, 1);
                pipe.setCompositor(&comp, 1);
                const auto t0 = Clock::now();
                pipe.run();
                row.times.push_back(secondsSince(t0));
            }
        }
        for (Row& row : rows) {
            if (row.c.params.fieldFactor > 0) continue;
            row.seconds = median(row.times);
            row.frameSeconds = row.seconds * scale;
            row.usPerSample = row.seconds * 1e6 / double(std::max<std::int64_t>(sub.totalSamples, 1));
        }

        // --- CSV ---
        const Row* reference = nullptr;
        for (const Row& r : rows)
            if (r.c.name == "reference") reference = &r;
        const std::filesystem::path csv = std::filesystem::path(o->out) / "bench_full.csv";
        {
            io::AtomicFile file(csv);
            std::ofstream& f = file.stream();
            f << "config,group,backend,M,efC,ef,nlist,nprobe,k,mst,mst_slack,aggregation,skip_masked,wave_ert,retire_factor,refine_spread,refine_ef,tight_cells,"
                 "corner_seed,field,exact_max_points,mixture_search,library_search,rays_measured,rays_frame,samples_measured,samples_frame,searched,searched_by_cell,tight,corner,air,"
                 "air_searched,retired_rays,seconds_measured,seconds_per_frame,us_per_sample,speedup_vs_reference,"
                 "field_build_s,region_error,region_error_common,image_mean_abs,image_over_2_255,relevant_samples,relevant_tight,region_error_in_tight,"
                 "exact_queries,exact_seconds\n";
            for (const Row& r : rows) {
                const FullDataParams& p = r.c.params;
                f << '"' << r.c.name << "\"," << r.c.group << ',' << annBackendName(p.backend) << ',' << p.M << ','
                  << p.efConstruction << ',' << p.ef << ',' << p.nlist << ',' << p.nprobe << ',' << p.k << ','
                  << p.mstFilter << ',' << p.mstSlack << ',' << aggregationName(p.aggregation) << ',' << p.skipMasked
                  << ',' << p.waveErt << ',' << p.retireFactor << ',' << p.refineSpread << ',' << p.refineEf << ',' << p.skipTightCells << ',' << p.seedFromCorner << ',' << p.fieldFactor
                  << ',' << p.exactMaxPoints << ',' << p.mixtureSearch << ',' << p.librarySearch << ',' << sub.rays.size() << ',' << full.rays.size() << ',' << sub.totalSamples << ','
                  << full.totalSamples << ',' << r.counts.searched << ',' << r.counts.byCell << ',' << r.counts.tight << ',' << r.counts.corner
                  << ',' << r.counts.air << ',' << r.counts.airSearched << ',' << r.retired << ',' << fmt(r.seconds, "%.6g")
                  << ',' << fmt(r.frameSeconds, "%.6g") << ',' << fmt(r.usPerSample, "%.6g") << ','
                  << (reference ? fmt(reference->frameSeconds / std::max(r.frameSeconds, 1e-12), "%.4g") : "")
                  << ',' << fmt(r.buildSeconds, "%.4g") << ',' << fmt(r.regionOwn, "%.6g") << ','
                  << fmt(r.regionCommon, "%.6g") << ',' << fmt(r.imageMeanAbs, "%.6g") << ',' << fmt(r.imageOver, "%.6g")
                  << ',' << r.relevant << ',' << (r.relevantTight >= 0 ? std::to_string(r.relevantTight) : std::string())
                  << ',' << (r.relevantTight >= 0 ? fmt(double(r.differTight) / double(std::max<std::int64_t>(r.relevant, 1)), "%.6g") : std::string())
                  << ',' << truth.queries << ',' << fmt(truth.seconds, "%.4g") << '\n';
            }
            file.commit();
        }
        // --- table ---
        std::printf("\n%-28s %10s %9s %9s %8s %10s %10s %9s %9s\n", "config", "s/frame", "µs/samp", "speedup",
                    "build s", "region", "common", "img|Δ|", ">2/255");
        for (const Row& r : rows)
            std::printf("%-28s %10.3f %9.3f %9.1f %8.1f %10.5f %10.5f %9.5f %9.4f\n", r.c.name.c_str(), r.frameSeconds,
                        r.usPerSample, reference ? reference->frameSeconds / std::max(r.frameSeconds, 1e-12) : 0.0,
                        r.buildSeconds, r.regionOwn, r.regionCommon, r.imageMeanAbs, r.imageOver);
        std::printf("\nwrote %s\n", csv.c_str());
        // The figure is optional: without mvr-plot the CSV is the result (the exit code is its).
        drawPlot("full", csv, std::filesystem::path(o->out) / "bench_full.png");

        // --- whole-view runs of chosen configurations (time measured, not extrapolated) ---
        if (!chosen.empty()) {
            // Rounds interleave the configurations, so a slow spell of this shared machine hits all of
            // them alike; each configuration's figure is its median.
            std::vector<std::vector<double>> times(chosen.size());
            for (int round = 0; round < o->frameRepeat; ++round) {
                for (std::size_t ci = 0; ci < chosen.size(); ++ci) {
                    const Config& c = *chosen[ci];
                    std::printf("whole view, %s (round %d of %d) ...\n", c.name.c_str(), round + 1, o->frameRepeat);
                    std::fflush(stdout);
                    ensureIndex(c.params);
                    pipeline::FullDataPipeline pipe;
                    pipe.setProgress(progress);
                    pipe.prepare(scene.volume, scene.embedding, c.params, view);
                    pipe.setCompositor(&comp, 1);
                    const auto t0 = Clock::now();
                    pipe.run();
                    const double sec = secondsSince(t0);
                    const pipeline::PipelineStats& ps = pipe.stats();
                    std::printf("    %.2f s for %lld rays, %lld samples (%lld batches, %lld waves): searched %lld (%lld by cell, %lld of "
                                "them in sub-boxes), tight %lld, corner %lld, air %lld; direct %.2f s, collect %.2f s, classify %.2f s, search %.2f s, "
                                "estimate %.2f s, ert %.2f s\n",
                                sec, (long long)ps.rays, (long long)ps.plannedSamples, (long long)ps.batches,
                                (long long)ps.waves, (long long)ps.counts.searched, (long long)ps.counts.byCell,
                                (long long)ps.counts.inSubBox, (long long)ps.counts.tight,
                                (long long)ps.counts.corner, (long long)ps.counts.air, ps.directSeconds,
                                ps.collectSeconds, ps.timings.classifySeconds, ps.timings.searchSeconds,
                                ps.timings.estimateSeconds, ps.ertSeconds);
                    std::fflush(stdout);
                    times[ci].push_back(sec);
                }
            }
            const std::filesystem::path framesCsv = std::filesystem::path(o->out) / "bench_full_frames.csv";
            io::AtomicFile file(framesCsv);
            std::ofstream& f = file.stream();
            f << "config,seconds_whole_view,speedup_vs_first,rounds,seconds_each\n";
            const double first = median(times.front());
            for (std::size_t ci = 0; ci < chosen.size(); ++ci) {
                const double m = median(times[ci]);
                std::string each;
                for (double t : times[ci]) each += (each.empty() ? "" : " ") + fmt(t, "%.4g");
                f << '"' << chosen[ci]->name << "\"," << fmt(m, "%.6g") << ',' << fmt(first / m, "%.4g") << ','
                  << times[ci].size() << ",\"" << each << "\"\n";
                std::printf("  %-28s %9.2f s median of %zu (%s)  (%.1f× faster than %s)\n", chosen[ci]->name.c_str(), m,
                            times[ci].size(), each.c_str(), first / m, chosen.front()->name.c_str());
            }
            file.commit();
            std::printf("wrote %s\n", framesCsv.c_str());
        }

        // --- TF edit against a full run, on the whole view ---
        if (o->tfEdit) {
            gl();
            Scene s = scene;
            s.settings.mode = RenderMode::Full;
            s.settings.fullData = def;
            s.settings.fullData.indexCache = cacheFolder;
            FullDataRenderer r(ctx->limits());
            r.setProgress(progress);
            // Obtain the index first so the run's time is the frame's, not the build's.
            ensureIndex(s.settings.fullData);
            pipeline::IndexProvider::shared().get(*s.volume, s.settings.fullData, progress);
            const auto t0 = Clock::now();
            const FullDataFrameInfo run = r.render(s, cam, w, h, *target);
            const double runSeconds = secondsSince(t0);
            for (int i = 0; i < s.tf.regionCount(); ++i) {
                Rgba col = s.tf.region(i).color;
                s.tf.setRegionColor(i, {col.g, col.b, col.r, col.a});
            }
            const auto t1 = Clock::now();
            const FullDataFrameInfo edit = r.render(s, cam, w, h, *target);
            const double editSeconds = secondsSince(t1);
            for (int i = 0; i < s.tf.regionCount(); ++i) {
                Rgba col = s.tf.region(i).color;
                col.a *= 0.5f;
                s.tf.setRegionColor(i, col);
            }
            const auto t2 = Clock::now();
            const FullDataFrameInfo alpha = r.render(s, cam, w, h, *target);
            const double alphaSeconds = secondsSince(t2);
            std::printf("\nTF edit (default preset, whole %dx%d view, %zu rays, %lld samples):\n", w, h,
                        full.rays.size(), (long long)full.totalSamples);
            std::printf("  full run                         %9.3f s (pipeline %.3f s, composite %.3f s; searched %lld)\n",
                        runSeconds, run.pipelineMs / 1000, run.compositeMs / 1000, (long long)run.stats.counts.searched);
            std::printf("  colour edit (re-composite only)  %9.4f s → %.0f× faster (new run: %s; CPU %.1f ms, GPU composite "
                        "%.1f ms)\n",
                        editSeconds, runSeconds / std::max(editSeconds, 1e-9), edit.newRun ? "yes" : "no",
                        edit.pipelineMs, edit.compositeMs);
            std::printf("  opacity ×½ (ERT rays resume)     %9.4f s → %.0f× faster; rays resumed %lld\n", alphaSeconds,
                        runSeconds / std::max(alphaSeconds, 1e-9), (long long)alpha.stats.resumedRays);
            for (const Row& row : rows)
                if (o->fullFrameDefault && row.c.name == "default")
                    std::printf("  extrapolated default frame from the subset: %.3f s (measured full view %.3f s)\n",
                                row.frameSeconds, runSeconds);
        }
        return 0;
    };
}

} // namespace mvr::cli
#endif
