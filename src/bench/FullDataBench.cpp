#include "bench/FullDataBench.h"

#include "ann/HnswIndex.h"
#include "bench/FullDataBenchErrors.h"
#include "bench/FullDataBenchTruth.h"
#include "core/Error.h"
#include "core/Median.h"
#include "core/Random.h"
#include "core/TfTextures.h"
#include "pipeline/ColorRayCompositor.h"
#include "pipeline/FullDataPipeline.h"
#include "pipeline/PositionField.h"
#include "pipeline/RayPlanner.h"
#include "pipeline/SearchResources.h"
#include "render/FullDataRenderer.h"

#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <map>
#include <numeric>
#include <optional>

namespace mvr::bench {

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string names(const std::vector<GridConfig>& grid) {
    std::string out;
    for (const GridConfig& c : grid) out += (out.empty() ? "" : ", ") + c.name;
    return out;
}

void checkRange(int v, int lo, int hi, const char* option, const char* what) {
    if (v < lo || v > hi)
        throw InputError(option, "", std::string(what) + " from " + std::to_string(lo) + " to " + std::to_string(hi),
                         std::to_string(v));
}

} // namespace

struct FullDataBench::Impl {
    const Scene& scene;
    FullDataBenchOptions o;
    Progress progress;
    Camera cam;
    std::string cacheFolder;
    FullDataParams def;
    std::vector<GridConfig> all, grid;
    std::vector<const GridConfig*> chosen; // the frame configurations
    // prepare():
    bool prepared = false;
    pipeline::ViewSpec view;
    pipeline::RayPlan full, sub;
    double scale = 0;
    FullDataBenchRun run;
    std::optional<ColorTfImage> tf;
    std::optional<MaterialIdImage> ids;
    std::optional<pipeline::ColorRayCompositor> comp;
    std::unique_ptr<ExactTruth> truth;
    std::unique_ptr<HeadlessContext> ctx;
    std::unique_ptr<gl::Texture> target;
    std::map<std::uint64_t, std::int64_t> unreachable; // hnsw layer-0 diagnostic per index generation
    std::map<std::uint64_t, std::string> builtBy;       // index generation → the row that built it

    Impl(const Scene& s, FullDataBenchOptions options, Progress p) : scene(s), o(std::move(options)), progress(std::move(p)) {}

    void say(const char* f, ...) __attribute__((format(printf, 2, 3))) {
        if (!progress.log) return;
        char buf[1024];
        va_list ap;
        va_start(ap, f);
        std::vsnprintf(buf, sizeof buf, f, ap);
        va_end(ap);
        progress.log(buf);
    }

    void gl() {
        if (ctx) return;
        ctx = HeadlessContext::create(o.gl);
        target = std::make_unique<gl::Texture>(gl::Texture::create2D(GL_RGBA32F, o.size.width, o.size.height));
    }

    // With serial builds, every graph index is built on one thread before a row uses it.
    void ensureIndex(const FullDataParams& p) {
        if (!o.serialBuilds) return;
        FullDataParams q = p;
        q.threads = 1; // the build thread count (NeighborIndexFactory)
        q.indexCache = cacheFolder;
        pipeline::IndexProvider::shared().get(*scene.volume, q, progress.stage);
    }

    // Where the row's index came from (FullDataBench.h).
    void noteIndex(FullDataBenchRow& row, const pipeline::IndexHandle& ih) {
        const ann::IndexCacheResult& info = ih.info;
        auto [it, fresh] = builtBy.try_emplace(ih.generation, row.c.name);
        row.index = info.loaded ? "disk" : fresh ? "built" : "shared";
        row.indexBuildSeconds = info.loaded ? 0.0 : info.dedupSeconds + info.buildSeconds;
        row.indexLoadSeconds = info.loaded ? info.dedupSeconds + info.hashSeconds + info.loadSeconds : 0.0;
        row.indexPoints = info.source ? info.source->uniqueCount() : 0;
        if (row.index == "disk")
            say("    index from disk: %s in %.3g s", fresh ? "loaded" : ("loaded by '" + it->second + "'").c_str(),
                row.indexLoadSeconds);
        else if (row.index == "built")
            say("    index built in %.3g s", row.indexBuildSeconds);
        else
            say("    index shared: built by '%s' in %.3g s", it->second.c_str(), row.indexBuildSeconds);
    }

    void prepare();
    FullDataBenchRow measureField(const GridConfig& c, std::vector<glm::vec2>& pos, std::vector<std::int32_t>& known);
    FullDataBenchRow measurePipeline(const GridConfig& c, pipeline::FullDataPipeline& pipe, std::vector<glm::vec2>& pos,
                                     std::vector<std::int32_t>& known);
    void measureErrors(FullDataBenchRow& row, const std::vector<glm::vec2>& pos, const std::vector<std::int32_t>& known,
                       const pipeline::TightCellMap* tightMap);
};

FullDataBench::FullDataBench(const Scene& scene, FullDataBenchOptions options, Progress progress)
    : d_(std::make_unique<Impl>(scene, std::move(options), std::move(progress))) {
    Impl& m = *d_;
    const FullDataBenchOptions& o = m.o;
    if (!scene.volume || !scene.embedding) throw InputError("<scene>", "volume", "a volume with an embedding", "none");
    checkOptions({{RenderMode::Full}, {o.size}, 1, 0, EssChoice::On, false}); // the size
    checkRange(o.rays, 0, 1 << 30, "--rays", "a ray count (0 = all)");
    checkRange(o.repeat, 1, 100, "--repeat", "timing rounds");
    checkRange(o.frameRepeat, 1, 20, "--frame-repeat", "whole-view rounds");
    checkRange(o.threads, 0, 1024, "--threads", "a thread count (0 = all cores)");
    m.cam = scene.effectiveCamera();
    // Threaded hnswlib builds (threads ≥ 2) differ from one build to the next, and so do the errors
    // measured on them; a serial build is deterministic. The cache key tells the two apart
    // (build=threaded); serial builds also keep a folder of their own, so a --serial-builds run
    // never even looks at threaded files.
    m.cacheFolder = (o.out / (o.serialBuilds ? "index-cache-serial" : "index-cache")).string();
    m.def = FullDataParams::defaults();
    m.def.threads = o.threads;
    // The whole grid once: configs picks from it, frameConfigs point into it.
    FullDataParams gridRun = m.def; // where and how the rows run
    gridRun.indexCache = m.cacheFolder;
    m.all = loadGrid(o.grid, gridRun);
    auto find = [&](const std::string& n) {
        return std::find_if(m.all.begin(), m.all.end(), [&](const GridConfig& c) { return c.name == n; });
    };
    if (o.configs.empty()) m.grid = m.all;
    for (const std::string& n : o.configs) {
        auto it = find(n);
        if (it == m.all.end())
            throw InputError("--configs", "", "configuration names of the grid (" + names(m.all) + ")", "'" + n + "'");
        m.grid.push_back(*it);
    }
    // The whole-view configurations are checked before anything runs, not after the subset.
    for (const std::string& n : o.frameConfigs) {
        auto it = find(n);
        if (it == m.all.end() || it->params.fieldFactor > 0)
            throw InputError("--frame-configs", "", "configurations of the grid that are not field rows", "'" + n + "'");
        m.chosen.push_back(&*it);
    }
}

FullDataBench::~FullDataBench() = default;

const std::vector<GridConfig>& FullDataBench::configs() const { return d_->grid; }

void FullDataBench::prepare() { d_->prepare(); }

const FullDataBenchRun& FullDataBench::run() {
    d_->prepare();
    return d_->run;
}

void FullDataBench::Impl::prepare() {
    if (prepared) return;
    const RenderSettings& rs = scene.settings;
    const int w = o.size.width, h = o.size.height;
    view = FullDataRenderer::viewOf(scene, cam, w, h);
    full = pipeline::RayPlanner::plan(view);
    if (full.rays.empty())
        throw InputError("--scene/--size", "", "a view in which rays hit the volume (camera, clip box)",
                         "no ray of the " + o.size.name() + " view: nothing to measure");
    std::vector<std::size_t> pick(full.rays.size());
    std::iota(pick.begin(), pick.end(), std::size_t(0));
    if (o.rays > 0 && std::size_t(o.rays) < pick.size()) {
        Random rng(o.seed);
        for (std::size_t i = 0; i < std::size_t(o.rays); ++i)
            std::swap(pick[i], pick[i + std::size_t(rng.next() % std::uint64_t(pick.size() - i))]);
        pick.resize(std::size_t(o.rays));
        std::sort(pick.begin(), pick.end());
    }
    sub = pipeline::RayPlanner::subset(full, pick);
    scale = sub.rays.empty() ? 0.0 : double(full.rays.size()) / double(sub.rays.size());
    run.what = scene.name;
    run.raysMeasured = sub.rays.size();
    run.raysFrame = full.rays.size();
    run.samplesMeasured = sub.totalSamples;
    run.samplesFrame = full.totalSamples;
    const VolumeSize vs = scene.volume->size();
    say("bench-full %s (%dx%dx%d, D %d) at %dx%d, step %g: %zu rays hit (%lld samples); measuring %zu rays "
        "(%lld samples, seed %llu), ×%.1f to the frame",
        scene.name.c_str(), vs.x, vs.y, vs.z, scene.volume->dims(), w, h, rs.stepSize, full.rays.size(),
        (long long)full.totalSamples, sub.rays.size(), (long long)sub.totalSamples, (unsigned long long)o.seed, scale);
    say("data spread √(Σ var) = %.4g (the unit of tight_cell_data_eps)", pipeline::TightCellMap::dataSpread(*scene.volume));
    tf.emplace(rasterizeColorTf(scene.tf));
    ids.emplace(rasterizeMaterialIds(scene.tf));
    comp.emplace(*tf, rs.stepSize, rs.ertThreshold);
    // --- exact neighbours of every non-air sample of the measured rays ---
    int kMax = ExactTruth::kOf(def);
    for (const GridConfig& c : grid) kMax = std::max(kMax, ExactTruth::kOf(c.params));
    truth = std::make_unique<ExactTruth>(scene, sub, kMax, o.threads, o.seed, progress.log, progress.stage);
    run.exactQueries = truth->queries();
    run.exactSeconds = truth->seconds();
    (void)truth->positionsFor(def); // the common truth
    prepared = true;
}

FullDataBenchRow FullDataBench::Impl::measureField(const GridConfig& c, std::vector<glm::vec2>& pos,
                                                   std::vector<std::int32_t>& known) {
    FullDataBenchRow row;
    row.c = c;
    gl();
    Scene fs = scene;
    fs.settings.mode = RenderMode::Full;
    fs.settings.fullData = c.params;
    auto fieldRenderer = std::make_unique<FullDataRenderer>(ctx->limits());
    fieldRenderer->setProgress(progress.stage);
    const int w = o.size.width, h = o.size.height;
    const FullDataFrameInfo first = fieldRenderer->render(fs, cam, w, h, *target);
    row.fieldBuildSeconds = first.fieldBuildMs / 1000.0;
    noteIndex(row, pipeline::IndexProvider::shared().get(*scene.volume, c.params)); // the field's (in memory)
    std::vector<double> frames;
    for (int i = 0; i < 3; ++i) frames.push_back(fieldRenderer->render(fs, cam, w, h, *target).compositeMs / 1000.0);
    row.frameSeconds = median(frames);
    row.seconds = row.frameSeconds / std::max(scale, 1e-12);
    row.counts = fieldRenderer->field().counts();
    pos.assign(std::size_t(sub.totalSamples), glm::vec2(pipeline::kAirPosition));
    for (std::size_t r = 0; r < sub.rays.size(); ++r) {
        const pipeline::PlannedRay& ray = sub.rays[r];
        for (std::int32_t i = 0; i < ray.samples; ++i)
            pos[std::size_t(ray.firstSample + i)] = fieldRenderer->field().positionAt(ray.samplePosition(i, scene.settings.stepSize));
        known[r] = ray.samples;
    }
    row.usPerSample = row.frameSeconds * 1e6 / double(std::max<std::int64_t>(full.totalSamples, 1));
    return row;
}

FullDataBenchRow FullDataBench::Impl::measurePipeline(const GridConfig& c, pipeline::FullDataPipeline& pipe,
                                                      std::vector<glm::vec2>& pos, std::vector<std::int32_t>& known) {
    FullDataBenchRow row;
    row.c = c;
    pipe.setProgress(progress.stage);
    pipe.preparePlan(scene.volume, scene.embedding, c.params, sub, 1);
    const pipeline::IndexHandle& ih = pipe.resources().index();
    noteIndex(row, ih);
    // Counted once per index (many rows share one).
    if (auto* hi = dynamic_cast<const ann::HnswIndex*>(ih.index.get())) {
        auto [it, fresh] = unreachable.try_emplace(ih.generation, 0);
        if (fresh) it->second = hi->unreachableFromEntry();
        say("    hnsw layer 0: %lld of %lld points unreachable from the entry point", (long long)it->second,
            (long long)hi->size());
    }
    // The index is ready now; time the run itself (planning excluded: it is the same for every
    // configuration and costs milliseconds).
    pipe.setCompositor(&*comp, 1);
    const auto t0 = Clock::now();
    pipe.run();
    row.seconds = secondsSince(t0);
    const pipeline::PipelineStats& ps = pipe.stats();
    row.counts = ps.counts;
    row.retired = ps.retiredRays;
    say("    direct %.3f s, collect %.3f s, classify %.3f s, search %.3f s (%.0f queries/s), estimate %.3f s, ert %.3f s, "
        "%lld batches, %lld waves",
        ps.directSeconds, ps.collectSeconds, ps.timings.classifySeconds, ps.timings.searchSeconds,
        double(ps.counts.queries()) / std::max(ps.timings.searchSeconds, 1e-9), ps.timings.estimateSeconds, ps.ertSeconds,
        (long long)ps.batches, (long long)ps.waves);
    pos = pipe.cache().positions();
    for (std::size_t r = 0; r < sub.rays.size(); ++r) known[r] = pipe.cache().resolved(r);
    row.frameSeconds = row.seconds * scale;
    row.usPerSample = row.seconds * 1e6 / double(std::max<std::int64_t>(sub.totalSamples, 1));
    return row;
}

void FullDataBench::Impl::measureErrors(FullDataBenchRow& row, const std::vector<glm::vec2>& pos,
                                        const std::vector<std::int32_t>& known, const pipeline::TightCellMap* tightMap) {
    const glm::dvec4 bg = scene.settings.background;
    const ErrorStats own = compareWithTruth(sub, pos, known, truth->positionsFor(row.c.params), *comp, *ids, bg, tightMap,
                                            scene.volume->size());
    if (tightMap) {
        row.relevantTight = own.relevantTight;
        row.differTight = own.differTight;
    }
    const ErrorStats com = compareWithTruth(sub, pos, known, truth->positionsFor(def), *comp, *ids, bg);
    row.regionOwn = own.region;
    row.regionCommon = com.region;
    row.imageMeanAbs = own.meanAbs;
    row.imageOver = own.over;
    row.relevant = own.relevant;
    say("    %.3f s on the subset → %.2f s per frame, %.3f µs/sample; searched %lld (%lld twice), tight %lld, corner %lld, "
        "air %lld (searched %lld); region error %.5f (common %.5f), image mean |Δ| %.5f, over 2/255 %.4f",
        row.seconds, row.frameSeconds, row.usPerSample, (long long)row.counts.searched, (long long)row.counts.refined,
        (long long)row.counts.tight, (long long)row.counts.corner, (long long)row.counts.air,
        (long long)row.counts.airSearched, row.regionOwn, row.regionCommon, row.imageMeanAbs, row.imageOver);
    if (row.relevantTight >= 0)
        say("    of the region error: %lld relevant samples unresolved (the ray terminated before the truth's), %lld of %lld "
            "wrong in tight cells, %lld of %lld elsewhere",
            (long long)own.unresolved, (long long)row.differTight, (long long)row.relevantTight,
            (long long)(own.differ - own.unresolved - row.differTight), (long long)(row.relevant - row.relevantTight));
}

std::vector<FullDataBenchRow> FullDataBench::measureConfigs() {
    Impl& m = *d_;
    m.prepare();
    const VolumeSize vs = m.scene.volume->size();
    std::vector<FullDataBenchRow> rows;
    for (const GridConfig& c : m.grid) {
        m.say("[%zu/%zu] %s ...", rows.size() + 1, m.grid.size(), c.name.c_str());
        m.ensureIndex(c.params);
        std::vector<glm::vec2> pos;
        std::vector<std::int32_t> known(m.sub.rays.size());
        pipeline::FullDataPipeline pipe; // outlives the error split below (its tight-cell map)
        FullDataBenchRow row;
        if (c.params.fieldFactor > 0) {
            const std::int64_t f = c.params.fieldFactor;
            const std::int64_t bytes = std::int64_t(vs.x) * vs.y * vs.z * f * f * f * 16;
            if (bytes > pipeline::PositionField::kMaxBytes) {
                m.say("    skipped: the field would take %lld MiB (limit %lld MiB)", (long long)(bytes >> 20),
                      (long long)(pipeline::PositionField::kMaxBytes >> 20));
                continue;
            }
            row = m.measureField(c, pos, known);
        } else {
            row = m.measurePipeline(c, pipe, pos, known);
        }
        // The tight cells the run used (null for field rows and rows without them).
        m.measureErrors(row, pos, known, c.params.fieldFactor == 0 ? pipe.resources().tightCells() : nullptr);
        row.times.push_back(row.seconds);
        rows.push_back(std::move(row));
    }
    // More timing rounds, round-robin over the configurations, so a slow phase of a shared machine
    // hits all of them alike; the time is the median of the rounds.
    for (int rep = 1; rep < m.o.repeat; ++rep) {
        m.say("timing round %d of %d ...", rep + 1, m.o.repeat);
        for (FullDataBenchRow& row : rows) {
            if (row.c.params.fieldFactor > 0) continue;
            pipeline::FullDataPipeline pipe;
            pipe.preparePlan(m.scene.volume, m.scene.embedding, row.c.params, m.sub, 1);
            pipe.setCompositor(&*m.comp, 1);
            const auto t0 = Clock::now();
            pipe.run();
            row.times.push_back(secondsSince(t0));
        }
    }
    for (FullDataBenchRow& row : rows) {
        if (row.c.params.fieldFactor > 0) continue;
        row.seconds = median(row.times);
        row.frameSeconds = row.seconds * m.scale;
        row.usPerSample = row.seconds * 1e6 / double(std::max<std::int64_t>(m.sub.totalSamples, 1));
    }
    return rows;
}

std::vector<FullDataFrameRow> FullDataBench::measureFrames() {
    Impl& m = *d_;
    std::vector<FullDataFrameRow> out;
    if (m.chosen.empty()) return out;
    m.prepare();
    for (const GridConfig* c : m.chosen) out.push_back({c->name, {}});
    // Rounds interleave the configurations, so a slow spell of this shared machine hits all of
    // them alike; each configuration's figure is its median.
    for (int round = 0; round < m.o.frameRepeat; ++round) {
        for (std::size_t ci = 0; ci < m.chosen.size(); ++ci) {
            const GridConfig& c = *m.chosen[ci];
            m.say("whole view, %s (round %d of %d) ...", c.name.c_str(), round + 1, m.o.frameRepeat);
            m.ensureIndex(c.params);
            pipeline::FullDataPipeline pipe;
            pipe.setProgress(m.progress.stage);
            pipe.prepare(m.scene.volume, m.scene.embedding, c.params, m.view);
            pipe.setCompositor(&*m.comp, 1);
            const auto t0 = Clock::now();
            pipe.run();
            const double sec = secondsSince(t0);
            const pipeline::PipelineStats& ps = pipe.stats();
            m.say("    %.2f s for %lld rays, %lld samples (%lld batches, %lld waves): searched %lld (%lld by cell, %lld of "
                  "them in sub-boxes), tight %lld, corner %lld, air %lld; direct %.2f s, collect %.2f s, classify %.2f s, "
                  "search %.2f s, estimate %.2f s, ert %.2f s",
                  sec, (long long)ps.rays, (long long)ps.plannedSamples, (long long)ps.batches, (long long)ps.waves,
                  (long long)ps.counts.searched, (long long)ps.counts.byCell, (long long)ps.counts.inSubBox,
                  (long long)ps.counts.tight, (long long)ps.counts.corner, (long long)ps.counts.air, ps.directSeconds,
                  ps.collectSeconds, ps.timings.classifySeconds, ps.timings.searchSeconds, ps.timings.estimateSeconds,
                  ps.ertSeconds);
            out[ci].seconds.push_back(sec);
        }
    }
    return out;
}

TfEditTimes FullDataBench::measureTfEdit() {
    Impl& m = *d_;
    m.prepare();
    m.gl();
    Scene s = m.scene;
    s.settings.mode = RenderMode::Full;
    s.settings.fullData = m.def;
    s.settings.fullData.indexCache = m.cacheFolder;
    FullDataRenderer r(m.ctx->limits());
    r.setProgress(m.progress.stage);
    // Obtain the index first so the run's time is the frame's, not the build's.
    m.ensureIndex(s.settings.fullData);
    pipeline::IndexProvider::shared().get(*s.volume, s.settings.fullData, m.progress.stage);
    const int w = m.o.size.width, h = m.o.size.height;
    TfEditTimes t;
    auto t0 = Clock::now();
    const FullDataFrameInfo run = r.render(s, m.cam, w, h, *m.target);
    t.runSeconds = secondsSince(t0);
    for (int i = 0; i < s.tf.regionCount(); ++i) {
        Rgba col = s.tf.region(i).color;
        s.tf.setRegionColor(i, {col.g, col.b, col.r, col.a});
    }
    t0 = Clock::now();
    const FullDataFrameInfo edit = r.render(s, m.cam, w, h, *m.target);
    t.colourSeconds = secondsSince(t0);
    for (int i = 0; i < s.tf.regionCount(); ++i) {
        Rgba col = s.tf.region(i).color;
        col.a *= 0.5f;
        s.tf.setRegionColor(i, col);
    }
    t0 = Clock::now();
    const FullDataFrameInfo alpha = r.render(s, m.cam, w, h, *m.target);
    t.opacitySeconds = secondsSince(t0);
    m.say("\nTF edit (default preset, whole %dx%d view, %zu rays, %lld samples):", w, h, m.full.rays.size(),
          (long long)m.full.totalSamples);
    m.say("  full run                         %9.3f s (pipeline %.3f s, composite %.3f s; searched %lld)", t.runSeconds,
          run.pipelineMs / 1000, run.compositeMs / 1000, (long long)run.stats.counts.searched);
    m.say("  colour edit (re-composite only)  %9.4f s → %.0f× faster (new run: %s; CPU %.1f ms, GPU composite %.1f ms)",
          t.colourSeconds, t.runSeconds / std::max(t.colourSeconds, 1e-9), edit.newRun ? "yes" : "no", edit.pipelineMs,
          edit.compositeMs);
    m.say("  opacity ×½ (ERT rays resume)     %9.4f s → %.0f× faster; rays resumed %lld", t.opacitySeconds,
          t.runSeconds / std::max(t.opacitySeconds, 1e-9), (long long)alpha.stats.resumedRays);
    return t;
}

} // namespace mvr::bench
