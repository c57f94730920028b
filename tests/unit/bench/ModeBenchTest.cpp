// The `mvr bench` library on a tiny phantom: the rows per mode × size × ESS, the CSV it writes,
// the ratio against the baseline of the same run, the median of the runs, the RSS columns, and
// bad options refused with an InputError naming the option before anything renders.
#include "CsvTestUtil.h"

#include "bench/ModeBench.h"
#include "core/Error.h"
#include "core/Median.h"
#include "core/Phantom.h"
#include "core/Scene.h"
#include "pipeline/RayPlanner.h"
#include "pipeline/SearchResources.h"
#include "render/FullDataRenderer.h"
#include "render/HeadlessContext.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>

using namespace mvr;

namespace {

Scene tinyPhantom(int n = 12, int dims = 4) {
    PhantomParams p;
    p.size = n;
    p.dims = dims;
    return makePhantomScene(makePhantom(p));
}

std::unique_ptr<HeadlessContext> context() {
    return HeadlessContext::create(isGlBackendAvailable(GlBackend::OsMesa) ? GlBackend::OsMesa : GlBackend::Egl);
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "<accepted>";
}

std::filesystem::path tempDir(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() / ("mvr-bench-test-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

} // namespace

TEST(Median, OfOddAndEvenCountsAndOfNone) {
    EXPECT_EQ(median({3.0, 1.0, 2.0}), 2.0);
    EXPECT_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);
    EXPECT_EQ(median({7.0}), 7.0);
    EXPECT_EQ(median({}), 0.0);
}

TEST(ModeBenchOptions, ListsParseAndBadOnesNameTheOption) {
    EXPECT_EQ(bench::parseModeList("nn,mip"), (std::vector<RenderMode>{RenderMode::NN, RenderMode::MIP}));
    EXPECT_EQ(bench::parseSizeList("16x8,4x4"), (std::vector<bench::ImageSize>{{16, 8}, {4, 4}}));
    EXPECT_EQ(bench::parseEssChoice("both"), bench::EssChoice::Both);
    const std::string bogus = errorOf([] { bench::parseModeList("nn,bogus"); });
    EXPECT_NE(bogus.find("--modes"), std::string::npos) << bogus;
    EXPECT_NE(bogus.find("'bogus'"), std::string::npos) << bogus;
    const std::string twice = errorOf([] { bench::parseModeList("nn,mip,nn"); });
    EXPECT_NE(twice.find("--modes"), std::string::npos) << twice;
    EXPECT_NE(twice.find("twice"), std::string::npos) << twice;
    for (const char* s : {"0x16", "16", "16x", "16x16x", "16abcx4", "16384x16385", "16x16,16x16", ","}) {
        const std::string e = errorOf([&] { bench::parseSizeList(s); });
        EXPECT_NE(e.find("--sizes"), std::string::npos) << s << ": " << e;
    }
    EXPECT_NE(errorOf([] { bench::parseEssChoice("maybe"); }).find("--ess"), std::string::npos);
    bench::ModeBenchOptions o;
    o.modes = {RenderMode::NN};
    o.sizes = {{8, 8}};
    EXPECT_EQ(errorOf([&] { bench::checkOptions(o); }), "<accepted>");
    o.runs = 0;
    EXPECT_NE(errorOf([&] { bench::checkOptions(o); }).find("--runs"), std::string::npos);
    o.runs = 1;
    o.warmup = 101;
    EXPECT_NE(errorOf([&] { bench::checkOptions(o); }).find("--warmup"), std::string::npos);
    o.warmup = 0;
    o.modes = {RenderMode::NN, RenderMode::NN};
    EXPECT_NE(errorOf([&] { bench::checkOptions(o); }).find("--modes"), std::string::npos);
    o.modes.clear();
    EXPECT_NE(errorOf([&] { bench::checkOptions(o); }).find("--modes"), std::string::npos);
    o.modes = {RenderMode::NN};
    o.sizes.clear();
    EXPECT_NE(errorOf([&] { bench::checkOptions(o); }).find("--sizes"), std::string::npos);
}

TEST(ModeBench, BadOptionsFailBeforeAnythingRenders) {
    auto ctx = context();
    Scene scene = tinyPhantom();
    bench::ModeBenchOptions o;
    o.modes = {RenderMode::NN};
    o.sizes = {{8, 8}};
    o.runs = 0;
    int ticks = 0;
    bench::ModeBenchProgress p;
    p.tick = [&](const bench::ModeBenchProgress::Tick&) { ++ticks; };
    p.rss = [&](const std::string&, const std::string&, std::int64_t) { ++ticks; };
    const std::string e = errorOf([&] { bench::runModeBench(scene, *ctx, o, p); });
    EXPECT_NE(e.find("--runs"), std::string::npos) << e;
    EXPECT_EQ(ticks, 0);
}

TEST(ModeBench, RowsPerSizeModeAndEssTheMedianAndTheRatioToTheSameRunsBaseline) {
    auto ctx = context();
    Scene scene = tinyPhantom();
    bench::ModeBenchOptions o;
    o.modes = {RenderMode::NN, RenderMode::MIP, RenderMode::Embedded};
    o.sizes = {{8, 8}, {12, 6}};
    o.runs = 4;
    o.warmup = 1;
    o.ess = bench::EssChoice::Both;
    std::map<std::string, int> timed, warm;
    bench::ModeBenchProgress p;
    p.tick = [&](const bench::ModeBenchProgress::Tick& t) { (t.run < 0 ? warm : timed)[t.size + " " + t.label]++; };
    const bench::ModeBenchResult res = bench::runModeBench(scene, *ctx, o, p);
    // Per size: the baseline, nn on/off, mip once (no ESS in it), embedded on/off.
    ASSERT_EQ(res.rows.size(), 2u * 6u);
    EXPECT_EQ(res.volumeBytes, 12 * 12 * 12 * 4 * 4);
    EXPECT_EQ(res.renderer, ctx->description());
    const std::vector<std::string> want{"baseline -", "nn on", "nn off", "mip n/a", "embedded on", "embedded off"};
    for (std::size_t i = 0; i < res.rows.size(); ++i) {
        const bench::ModeBenchRow& r = res.rows[i];
        EXPECT_EQ(r.size, i < 6 ? "8x8" : "12x6");
        EXPECT_EQ(r.mode + " " + r.ess, want[i % 6]);
        ASSERT_EQ(r.times.size(), 4u);
        // The median of the four runs: the mean of the middle two, from the times themselves.
        std::vector<double> t = r.times;
        std::sort(t.begin(), t.end());
        EXPECT_DOUBLE_EQ(r.median, 0.5 * (t[1] + t[2]));
        EXPECT_EQ(r.min, t.front());
        EXPECT_EQ(r.max, t.back());
        // The ratio against the baseline row of the same size of this run.
        const bench::ModeBenchRow& base = res.rows[i / 6 * 6];
        std::vector<double> b = base.times;
        std::sort(b.begin(), b.end());
        EXPECT_DOUBLE_EQ(r.ratio, r.median / (0.5 * (b[1] + b[2])));
        EXPECT_GT(r.peakRssBytes, 0) << r.mode;
    }
    for (const char* label : {"baseline", "nn/ess-on", "nn/ess-off", "mip", "embedded/ess-on", "embedded/ess-off"}) {
        EXPECT_EQ(timed["8x8 " + std::string(label)], 4) << label;
        EXPECT_EQ(warm["12x6 " + std::string(label)], 1) << label;
    }
    ASSERT_EQ(res.speedups.size(), 2u * 3u);
    EXPECT_EQ(res.speedups[1].mode, "mip");
    EXPECT_TRUE(std::isnan(res.speedups[1].speedup));
    EXPECT_TRUE(std::isfinite(res.speedups[0].speedup));
}

TEST(ModeBench, TheCsvHasItsColumnsOneRowPerMeasurementAndTheRssPerVolume) {
    pipeline::IndexProvider::shared().clear(); // no index of an earlier test in this process's budget
    auto ctx = context();
    Scene scene = tinyPhantom();
    bench::ModeBenchOptions o;
    o.modes = {RenderMode::NN, RenderMode::MIP};
    o.sizes = {{8, 8}};
    o.runs = 1;
    o.warmup = 0;
    o.ess = bench::EssChoice::Both;
    const bench::ModeBenchResult res = bench::runModeBench(scene, *ctx, o);
    const auto dir = tempDir("csv");
    bench::writeBenchCsv(res, dir / "bench.csv");
    bench::writeEssSpeedupCsv(res, dir / "ess_speedup.csv");
    const test::CsvTable t = test::readCsv(dir / "bench.csv");
    EXPECT_EQ(t.header, (std::vector<std::string>{"size", "mode", "ess", "median_ms", "min_ms", "max_ms",
                                                   "ratio_to_baseline", "runs", "backend", "renderer_string",
                                                   "peak_rss_bytes", "volume_bytes", "rss_to_volume", "gl_renderer",
                                                   "index_bytes", "gpu_table_bytes", "cpu_table_bytes", "budget_bytes",
                                                   "rss_to_budget"}));
    ASSERT_EQ(t.rows.size(), 4u); // baseline, nn on, nn off, mip n/a
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
        EXPECT_EQ(t.fieldCounts[i], t.header.size());
        const auto& r = t.rows[i];
        EXPECT_EQ(r.at("renderer_string"), ctx->description());
        EXPECT_EQ(r.at("gl_renderer"), ctx->limits().renderer);
        EXPECT_FALSE(r.at("gl_renderer").empty());
        const double rss = std::stod(r.at("peak_rss_bytes")), vol = std::stod(r.at("volume_bytes"));
        EXPECT_GT(rss, 0);
        EXPECT_EQ(vol, 12.0 * 12 * 12 * 4 * 4);
        EXPECT_NEAR(std::stod(r.at("rss_to_volume")), rss / vol, 1e-3 * rss / vol);
        // The budget: volume + index (none for these modes) + the mode's own GL tables, which
        // hold at least its per-voxel table (the channel table of mip and the baseline: RG32F).
        const double index = std::stod(r.at("index_bytes")), gpu = std::stod(r.at("gpu_table_bytes")),
                     cpu = std::stod(r.at("cpu_table_bytes")), budget = std::stod(r.at("budget_bytes"));
        EXPECT_EQ(index, 0.0);
        EXPECT_EQ(cpu, 0.0) << r.at("mode"); // only the full-data modes composite on the CPU
        EXPECT_GE(gpu, 12.0 * 12 * 12 * 8) << r.at("mode");
        EXPECT_EQ(budget, vol + index + gpu);
        EXPECT_NEAR(std::stod(r.at("rss_to_budget")), rss / budget, 1e-3 * rss / budget);
    }
    EXPECT_EQ(t.rows[3].at("mode"), "mip");
    EXPECT_EQ(t.rows[3].at("ess"), "n/a");
    const test::CsvTable e = test::readCsv(dir / "ess_speedup.csv");
    EXPECT_EQ(e.header, (std::vector<std::string>{"size", "mode", "speedup"}));
    ASSERT_EQ(e.rows.size(), 2u);
    EXPECT_EQ(e.rows[1].at("speedup"), "n/a");
    std::filesystem::remove_all(dir);
}

// A volume that dominates the process (≈ 200 MB of values against ≈ 100 MB of libraries and GL):
// the peak RSS of every mode holds at least the volume's bytes. A reading in kB instead of bytes,
// or of the current RSS of an idle moment, would fall below it.
TEST(ModeBench, ThePeakRssOfEveryModeHoldsTheVolume) {
    auto ctx = context();
    Scene scene = tinyPhantom(100, 50);
    bench::ModeBenchOptions o;
    o.modes = {RenderMode::NN, RenderMode::MIP};
    o.sizes = {{8, 8}};
    o.runs = 1;
    o.warmup = 0;
    const bench::ModeBenchResult res = bench::runModeBench(scene, *ctx, o);
    ASSERT_EQ(res.volumeBytes, 100ll * 100 * 100 * 50 * 4);
    ASSERT_EQ(res.rows.size(), 3u);
    for (const bench::ModeBenchRow& r : res.rows) {
        EXPECT_GE(r.peakRssBytes, res.volumeBytes) << r.mode;
        EXPECT_LT(r.peakRssBytes, 20 * res.volumeBytes) << r.mode; // bytes, not a unit off by 1024
    }
}

// A scene whose volume file is memory-mapped (core/io/MappedVolume.h): the modes that never read the
// D-dim values (embedded, preclass, the material modes: they classify the embedding) must not
// hold them — the peak RSS of their frame stays below the volume's bytes — and a mode that reads
// them (the baseline's channel table) gives each slab's pages back once uploaded, so the mode
// measured after it does not inherit them. Read into RAM instead (MVR_NO_MMAP=1) every mode holds
// the volume, which is what this test would see without the mapping and the page hand-back.
TEST(ModeBench, ModesThatDoNotReadTheValuesLeaveAMappedVolumeOutOfRam) {
    PhantomParams p;
    p.size = 100;
    p.dims = 50; // 200 MB of values against ≈ 100 MB of libraries and GL
    const auto dir = tempDir("mapped");
    writePhantomInPasses(p, dir);
    auto ctx = context();
    Scene scene = loadScene(dir / "scene.json");
    ASSERT_TRUE(scene.volume->mappedValues());
    bench::ModeBenchOptions o;
    o.modes = {RenderMode::Embedded, RenderMode::Preclass, RenderMode::MaterialEmbedded};
    o.sizes = {{8, 8}};
    o.runs = 1;
    o.warmup = 0;
    const bench::ModeBenchResult res = bench::runModeBench(scene, *ctx, o);
    ASSERT_EQ(res.rows.size(), 4u);
    for (const bench::ModeBenchRow& r : res.rows) {
        if (r.mode == "baseline") continue;
        EXPECT_GT(r.peakRssBytes, 0) << r.mode;
        EXPECT_LT(r.peakRssBytes, res.volumeBytes) << r.mode << ": the mapped values stayed in RAM";
        EXPECT_LT(r.peakRssBytes, r.budgetBytes) << r.mode;
    }
    // The same scene read into RAM: the values are in every mode's peak.
    ::setenv("MVR_NO_MMAP", "1", 1);
    scene = loadScene(dir / "scene.json");
    ::unsetenv("MVR_NO_MMAP");
    ASSERT_FALSE(scene.volume->mappedValues());
    o.modes = {RenderMode::Embedded};
    const bench::ModeBenchResult copied = bench::runModeBench(scene, *ctx, o);
    ASSERT_EQ(copied.rows.size(), 2u);
    EXPECT_GE(copied.rows[1].peakRssBytes, copied.volumeBytes);
    std::filesystem::remove_all(dir);
}

// The full-data mode composites its cached positions on the CPU under a software GL: those
// positions are its table (on a GPU they would be GL buffers), so the budget counts them
// (cpu_table_bytes), at least 8 bytes per planned sample of the view, counted independently
// here from the ray plan; the index it searches is in index_bytes.
TEST(ModeBench, TheFullDataRowsBudgetHoldsItsIndexAndItsCachedPositions) {
    pipeline::IndexProvider::shared().clear();
    auto ctx = context();
    Scene scene = tinyPhantom(12, 4);
    const auto dir = tempDir("full-budget");
    scene.settings.fullData.indexCache = (dir / "cache").string();
    bench::ModeBenchOptions o;
    o.modes = {RenderMode::Full};
    o.sizes = {{16, 12}};
    o.runs = 1;
    o.warmup = 0;
    const bench::ModeBenchResult res = bench::runModeBench(scene, *ctx, o);
    ASSERT_EQ(res.rows.size(), 2u);
    const bench::ModeBenchRow& base = res.rows[0];
    const bench::ModeBenchRow& full = res.rows[1];
    ASSERT_EQ(full.mode, "full");
    ASSERT_GT(full.peakRssBytes, 0);
    EXPECT_EQ(base.cpuTableBytes, 0);
    EXPECT_GT(full.indexBytes, 0);
    Scene s = scene;
    s.settings.mode = RenderMode::Full;
    const std::int64_t samples =
        pipeline::RayPlanner::plan(FullDataRenderer::viewOf(s, s.effectiveCamera(), 16, 12)).totalSamples;
    ASSERT_GT(samples, 0);
    // Which path the frame took (the positions are CPU tables or GL buffers): the renderer's own rule.
    if (FullDataRenderer(ctx->limits()).compositesOnCpu()) {
        EXPECT_GE(full.cpuTableBytes, samples * 8);
        EXPECT_LT(full.cpuTableBytes, samples * 8 + 65536); // + the per-ray arrays of 192 rays
    } else {
        EXPECT_EQ(full.cpuTableBytes, 0);
        EXPECT_GE(full.gpuTableBytes, samples * 8); // the positions' GL buffers
    }
    EXPECT_EQ(full.budgetBytes, res.volumeBytes + full.indexBytes + full.gpuTableBytes + full.cpuTableBytes);
    // The index the frame searched (still held by the provider), with its voxel groups: one member
    // entry per unmasked voxel.
    const pipeline::IndexHandle h = pipeline::IndexProvider::shared().get(*s.volume, s.settings.fullData);
    ASSERT_TRUE(h.index && h.source);
    EXPECT_EQ(std::size_t(full.indexBytes), h.index->memoryBytes() + h.source->memoryBytes());
    EXPECT_GE(h.source->memoryBytes(), std::size_t(s.volume->voxelCount() - s.volume->maskedCount()) * 8);
    std::filesystem::remove_all(dir);
}
