// `mvr bench --scene S.json | --phantom N[,D] [--modes nn,preclass,embedded,mip] [--sizes 256x256,512x512]
//            [--runs 5] [--warmup 1] [--gl egl|osmesa] [--ess on|off|both] --out DIR`
//
// The command around bench::runModeBench (src/bench/ModeBench.h: what is measured and how — the
// ratio to the plain 1-D TF composite, median of round-robin runs, ESS, each mode's peak RSS):
// parse the options, load the scene, call it, print the table, write DIR/bench.csv and
// DIR/ess_speedup.csv (atomically: io::AtomicFile; without --ess both a stale ess_speedup.csv of
// an earlier run is removed), then draw DIR/bench.png with `mvr-plot bench` when that program is
// installed ($MVR_PLOT, else PATH: PlotScript.h); without it the CSVs stand alone and a line names
// the command that draws the figure. The options (--modes, --sizes without duplicates, --gl) are
// checked before the scene is loaded or the phantom generated. --phantom writes the phantom's files
// to DIR/phantom-N-D and benches the scene loaded from them (its volume memory-mapped, as a scene
// from disk is), then removes the folder.
#ifdef MVR_HAVE_RENDER
#include "CliCommon.h"
#include "Commands.h"
#include "PlotScript.h"

#include "bench/ModeBench.h"
#include "core/Phantom.h"
#include "core/Scene.h"
#include "render/HeadlessContext.h"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace mvr::cli {

namespace {

// The progress lines on stdout: "[WxH] warm-up nn/ess-on: 1.2 ms", "[WxH] run 1/5: baseline 1.0 … ms".
bench::ModeBenchProgress consoleProgress() {
    bench::ModeBenchProgress p;
    p.tick = [](const bench::ModeBenchProgress::Tick& t) {
        if (t.run < 0) {
            std::printf("[%s] warm-up %s: %.1f ms\n", t.size.c_str(), t.label.c_str(), t.ms);
        } else {
            if (t.first) std::printf("[%s] run %d/%d:", t.size.c_str(), t.run + 1, t.runs);
            std::printf(" %s %.1f%s", t.label.c_str(), t.ms, t.last ? " ms\n" : "");
        }
        std::fflush(stdout);
    };
    p.rss = [](const std::string& size, const std::string& label, std::int64_t bytes) {
        if (bytes >= 0)
            std::printf("[%s] peak RSS %s: %.1f MB\n", size.c_str(), label.c_str(), double(bytes) / 1e6);
        else
            std::printf("[%s] peak RSS %s: n/a (/proc/self/clear_refs cannot be written)\n", size.c_str(), label.c_str());
        std::fflush(stdout);
    };
    p.stages = [](const std::string& prefix) { return stderrProgress(prefix); };
    return p;
}

} // namespace

Action addBenchCommand(CLI::App& app) {
    auto* cmd = app.add_subcommand("bench", "Benchmark the render modes against the plain 1-D TF composite");
    struct Opts {
        std::string scene, phantom, modes = bench::modeListText(bench::defaultBenchModes()),
                                    sizes = "256x256,512x512", gl, ess = "on", out;
        std::vector<std::string> set;
        int runs = 5, warmup = 1;
    };
    auto o = std::make_shared<Opts>();
    auto* sceneOpt = cmd->add_option("--scene", o->scene, "scene JSON");
    auto* phantomOpt = cmd->add_option("--phantom", o->phantom, "benchmark the phantom N³ with D values: N[,D] (D 8), written to OUT/phantom-N-D and loaded from there");
    sceneOpt->excludes(phantomOpt);
    cmd->add_option("--modes", o->modes, "comma-separated modes: " + renderModeChoices())->capture_default_str();
    cmd->add_option("--sizes", o->sizes, "comma-separated image sizes WxH")->capture_default_str();
    cmd->add_option("--runs", o->runs, "timed renders per configuration")->check(CLI::Range(1, 1000))->capture_default_str();
    cmd->add_option("--warmup", o->warmup, "untimed renders first")->check(CLI::Range(0, 100))->capture_default_str();
    addGlOption(cmd, o->gl);
    cmd->add_option("--ess", o->ess, "empty-space skipping on|off|both")
        ->check(CLI::IsMember({"on", "off", "both"}))
        ->capture_default_str();
    cmd->add_option("--out", o->out, "output folder (bench.csv, ess_speedup.csv; bench.png with mvr-plot)")->required();
    addSetOption(cmd, o->set); // the modes and ESS of the grid override mode / empty_space_skipping
    return [o]() {
        if (o->scene.empty() == o->phantom.empty())
            throw CLI::ValidationError("--scene/--phantom", "give exactly one of --scene S.json or --phantom N[,D]");
        // Every option is checked before the scene is loaded or the phantom generated.
        bench::ModeBenchOptions opts;
        opts.modes = bench::parseModeList(o->modes, "--modes");
        opts.sizes = bench::parseSizeList(o->sizes, "--sizes");
        opts.runs = o->runs;
        opts.warmup = o->warmup;
        opts.ess = bench::parseEssChoice(o->ess, "--ess");
        bench::checkOptions(opts);
        const GlBackend glBackend = glBackendOption(o->gl);
        checkSettingAssignments(o->set);

        // --phantom: written to DIR/phantom-N-D (io as `mvr phantom`, slab by slab) and loaded from
        // there like any scene, so its volume is memory-mapped as a user's file is: the RSS columns
        // then measure what a scene from disk costs. The folder goes when the run ends.
        const std::filesystem::path dir(o->out);
        struct RemoveFolder {
            std::filesystem::path path;
            ~RemoveFolder() {
                std::error_code ec;
                if (!path.empty()) std::filesystem::remove_all(path, ec);
            }
        } phantomFolder;
        Scene scene;
        if (o->scene.empty()) {
            const PhantomParams p = phantomOption(o->phantom);
            phantomFolder.path = dir / ("phantom-" + std::to_string(p.size) + "-" + std::to_string(p.dims));
            std::printf("writing the phantom %d³ × %d to %s (removed after the run) ...\n", p.size, p.dims,
                        phantomFolder.path.string().c_str());
            std::fflush(stdout);
            writePhantomInPasses(p, phantomFolder.path);
            scene = loadScene(phantomFolder.path / "scene.json");
        } else {
            scene = loadScene(o->scene);
        }
        if (scene.name.empty()) scene.name = o->scene;
        applySettings(scene, o->set);
        auto ctx = HeadlessContext::create(glBackend);
        const VolumeSize vs = scene.volume->size();
        std::printf("bench %s (%dx%dx%d, D %d, step %g) on %s\n", scene.name.c_str(), vs.x, vs.y, vs.z,
                    scene.volume->dims(), scene.settings.stepSize, ctx->description().c_str());
        const bench::ModeBenchResult res = bench::runModeBench(scene, *ctx, opts, consoleProgress());
        std::printf("\n%s", bench::formatModeBenchTable(res).c_str());

        std::filesystem::create_directories(dir);
        bench::writeBenchCsv(res, dir / "bench.csv");
        const std::filesystem::path essCsv = dir / "ess_speedup.csv";
        if (res.essBoth) {
            bench::writeEssSpeedupCsv(res, essCsv);
        } else {
            // An earlier --ess both run's speed-ups would sit beside this run's bench.csv as if measured with it.
            std::error_code ec;
            std::filesystem::remove(essCsv, ec);
            if (ec) throw std::runtime_error(essCsv.string() + ": cannot remove the stale file: " + ec.message());
        }
        std::printf("\nwrote %s%s\n", (dir / "bench.csv").string().c_str(),
                    res.essBoth ? (", " + essCsv.string()).c_str() : "");
        // mvr-plot finds ess_speedup.csv beside bench.csv; the figure is optional (the exit code is the CSVs').
        drawPlot("bench", dir / "bench.csv", dir / "bench.png");
        return 0;
    };
}

} // namespace mvr::cli
#endif // MVR_HAVE_RENDER
