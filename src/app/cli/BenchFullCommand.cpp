// `mvr bench-full --scene S.json | --phantom N[,D] [--size 512x512] [--rays 2000] [--seed 1]
//                 [--configs all|name,…] [--frame-configs name,… [--frame-repeat R]] [--serial-builds]
//                 [--gl egl|osmesa] [--tf-edit] [--out DIR]`
//
// The command around bench::FullDataBench (src/bench/FullDataBench.h: what is measured — time
// against region and image error of every configuration of the grid on a seeded subset of the
// view's rays, against exact search — and how): parse the options, load the scene, run it, print
// the table, write DIR/bench_full.csv, draw DIR/bench_full.png (time per frame against region
// error, the Pareto front, default and reference labelled) with `mvr-plot full` when that program
// is installed ($MVR_PLOT, else PATH: PlotScript.h; without it the CSV stands alone and a line
// names the command that draws the figure), then the whole-view runs of --frame-configs
// (DIR/bench_full_frames.csv: each round and the median; speed-ups against the first one named)
// and, with --tf-edit, the TF-edit re-composites.
#ifdef MVR_HAVE_RENDER
#include "CliCommon.h"
#include "Commands.h"
#include "PlotScript.h"

#include "bench/FullDataBench.h"
#include "core/Error.h"
#include "core/Scene.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <unistd.h>
#include <vector>

namespace mvr::cli {

namespace {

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

struct Opts {
    std::string scene, phantom, size = "512x512", configs = "all", frameConfigs, gl, out = "bench-full", grid;
    std::vector<std::string> set;
    bool listConfigs = false;
    int rays = 2000, threads = 0, repeat = 3, frameRepeat = 1;
    std::uint64_t seed = 1;
    bool tfEdit = false, fullFrameDefault = false, serialBuilds = false;
};

// The command line as the library's options (the lists split; an empty list is refused here).
bench::FullDataBenchOptions benchOptions(const Opts& o) {
    bench::FullDataBenchOptions opts;
    const auto [w, h] = parseSize(o.size);
    opts.size = {w, h};
    opts.rays = o.rays;
    opts.seed = o.seed;
    opts.repeat = o.repeat;
    opts.threads = o.threads;
    if (o.configs != "all") {
        opts.configs = splitCommas(o.configs);
        if (opts.configs.empty())
            throw InputError("--configs", "", "'all' or configuration names", "'" + o.configs + "'");
    }
    if (!o.frameConfigs.empty()) {
        opts.frameConfigs = splitCommas(o.frameConfigs);
        if (opts.frameConfigs.empty())
            throw InputError("--frame-configs", "", "configuration names", "'" + o.frameConfigs + "'");
    }
    opts.frameRepeat = o.frameRepeat;
    opts.serialBuilds = o.serialBuilds;
    opts.out = o.out;
    opts.grid = o.grid;
    opts.gl = glBackendOption(o.gl);
    return opts;
}

} // namespace

Action addBenchFullCommand(CLI::App& app) {
    auto* cmd = app.add_subcommand("bench-full", "Run time against error of the full-data pipeline configurations");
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
        const bench::FullDataBenchOptions opts = benchOptions(*o);
        checkSettingAssignments(o->set);
        Scene scene = o->scene.empty() ? phantomSceneOption(o->phantom) : loadScene(o->scene);
        applySettings(scene, o->set);
        std::filesystem::create_directories(o->out);
        bench::FullDataBench::Progress progress;
        progress.log = [](const std::string& line) {
            std::printf("%s\n", line.c_str());
            std::fflush(stdout);
        };
        progress.stage = stderrProgress(" ");
        bench::FullDataBench lab(scene, opts, progress); // checks the options and the grid

        const std::vector<bench::FullDataBenchRow> rows = lab.measureConfigs();
        const std::filesystem::path csv = std::filesystem::path(o->out) / "bench_full.csv";
        bench::writeFullDataCsv(rows, lab.run(), csv);
        std::printf("\n%s", bench::formatFullDataTable(rows).c_str());
        std::printf("\nwrote %s\n", csv.c_str());
        // The figure is optional: without mvr-plot the CSV is the result (the exit code is its).
        drawPlot("full", csv, std::filesystem::path(o->out) / "bench_full.png");

        const std::vector<bench::FullDataFrameRow> frames = lab.measureFrames();
        if (!frames.empty()) {
            const std::filesystem::path framesCsv = std::filesystem::path(o->out) / "bench_full_frames.csv";
            std::fputs(bench::formatFrames(frames).c_str(), stdout);
            bench::writeFramesCsv(frames, framesCsv);
            std::printf("wrote %s\n", framesCsv.c_str());
        }
        if (o->tfEdit) {
            const bench::TfEditTimes t = lab.measureTfEdit();
            if (o->fullFrameDefault)
                for (const bench::FullDataBenchRow& row : rows)
                    if (row.c.name == "default")
                        std::printf("  extrapolated default frame from the subset: %.3f s (measured full view %.3f s)\n",
                                    row.frameSeconds, t.runSeconds);
        }
        return 0;
    };
}

} // namespace mvr::cli
#endif
