// `mvr bench --scene S.json | --phantom N[,D] [--modes nn,preclass,embedded,mip] [--sizes 256x256,512x512]
//            [--runs 5] [--warmup 1] [--gl egl|osmesa] [--ess on|off|both] --out DIR`
//
// The renderer's cost relative to the plain 1-D TF composite of the same volume (Renderer::
// renderBaseline: same camera, step and clip box). Per image size, every configuration (the
// baseline and each mode × ESS setting) is warmed up, then rendered round-robin `runs` times, so
// slow drifts of the machine (thermal, other load) hit all of them alike; the ratio is
// median(mode) / median(baseline) of the same rounds. Writes DIR/bench.csv and DIR/ess_speedup.csv
// (the result), then draws DIR/bench.png (ratios and ESS speed-ups) with `mvr-plot bench` when that
// program is installed ($MVR_PLOT, else PATH: PlotScript.h); without it the CSVs stand alone and a
// line names the command that draws the figure. A full-data mode's figure is a
// new view's whole frame (neighbour positions + composite; `mvr bench-full` measures those in
// depth), not the near-free re-composite of a view already computed; their progress (index builds
// can take minutes) goes to stderr.
//
// Empty-space skipping exists only in the modes that bind an occupancy grid (nn, preclass,
// embedded: Renderer::render). Every other mode (mip, the full-data and material modes) renders
// the same pass whatever --ess says, so it is measured once and its bench.csv rows have ess `n/a`
// (the header stays size,mode,ess,…); with --ess both its ess_speedup.csv speed-up is `n/a` too.
// The options (--modes, --sizes without duplicates, --gl) are checked before the scene is loaded or
// the phantom generated. The CSVs are written atomically (io::AtomicFile: a failed write is an
// error and leaves no half file); without --ess both, a stale DIR/ess_speedup.csv of an earlier run
// is removed.
#ifdef MVR_HAVE_RENDER
#include "CliCommon.h"
#include "Commands.h"
#include "PlotScript.h"

#include "core/Scene.h"
#include "core/io/AtomicFile.h"
#include "render/FullDataRenderer.h"
#include "render/HeadlessContext.h"
#include "render/Renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace mvr::cli {

namespace {

// The default --modes: the single-pass modes of the basic TF and mip (the material modes are
// named explicitly; the full-data modes have bench-full).
std::string defaultModes() {
    std::string out;
    for (const ModeInfo& m : modeTable()) {
        if (m.family != ModeFamily::Basic && m.family != ModeFamily::Mip) continue;
        if (!out.empty()) out += ',';
        out += m.name;
    }
    return out;
}

struct Config {
    std::optional<RenderMode> mode; // empty = the baseline
    bool ess = true;
    std::vector<double> times;
    std::int64_t bricks = 0; // 0 = the pass uses no occupancy grid, so ESS cannot change it
    std::string essName() const { return !mode ? "-" : !modeHasEmptySpaceSkipping(*mode) ? "n/a" : ess ? "on" : "off"; }
    std::string label() const {
        if (!mode) return "baseline";
        return std::string(renderModeName(*mode)) + (modeHasEmptySpaceSkipping(*mode) ? "/ess-" + essName() : "");
    }
};

struct Row {
    std::string size, mode, ess;
    double median = 0, min = 0, max = 0, ratio = 0;
    int runs = 0;
};

std::string csvField(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

} // namespace

Action addBenchCommand(CLI::App& app) {
    auto* cmd = app.add_subcommand("bench", "Benchmark the render modes against the plain 1-D TF composite");
    struct Opts {
        std::string scene, phantom, modes = defaultModes(), sizes = "256x256,512x512", gl,
                                    ess = "on", out;
        std::vector<std::string> set;
        int runs = 5, warmup = 1;
    };
    auto o = std::make_shared<Opts>();
    auto* sceneOpt = cmd->add_option("--scene", o->scene, "scene JSON");
    auto* phantomOpt = cmd->add_option("--phantom", o->phantom, "benchmark the phantom N³ with D values: N[,D] (D 8)");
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
        std::vector<RenderMode> modes;
        for (const std::string& m : splitCommas(o->modes)) {
            const RenderMode mode = parseModeOption(m);
            if (std::find(modes.begin(), modes.end(), mode) != modes.end())
                throw CLI::ValidationError("--modes", "the mode '" + std::string(renderModeName(mode)) +
                                                          "' is given twice in '" + o->modes + "'");
            modes.push_back(mode);
        }
        std::vector<std::pair<int, int>> sizes;
        std::vector<std::string> sizeNames;
        for (const std::string& s : splitCommas(o->sizes)) {
            const std::pair<int, int> size = parseSize(s, "--sizes");
            const std::string name = std::to_string(size.first) + "x" + std::to_string(size.second);
            if (std::find(sizes.begin(), sizes.end(), size) != sizes.end())
                throw CLI::ValidationError("--sizes", "the size " + name + " is given twice in '" + o->sizes + "'");
            sizes.push_back(size);
            sizeNames.push_back(name);
        }
        if (modes.empty() || sizes.empty()) throw CLI::ValidationError("--modes/--sizes", "at least one entry each");
        const std::vector<bool> essList =
            o->ess == "both" ? std::vector<bool>{true, false} : std::vector<bool>{o->ess == "on"};
        const GlBackend glBackend = glBackendOption(o->gl);
        checkSettingAssignments(o->set);

        Scene scene = o->scene.empty() ? phantomSceneOption(o->phantom) : loadScene(o->scene);
        applySettings(scene, o->set);
        auto ctx = HeadlessContext::create(glBackend);
        const std::string backend(glBackendName(ctx->backend()));
        const std::string rendererString = ctx->description();
        // Two renderers: the baseline and mip both use the one-channel table, so sharing one
        // renderer would rebuild it whenever the round-robin alternates them.
        Renderer modeRenderer(ctx->limits()), baseRenderer(ctx->limits());
        const Camera cam = scene.effectiveCamera();
        const VolumeSize vs = scene.volume->size();
        char whatBuf[512];
        std::snprintf(whatBuf, sizeof whatBuf, "%s (%dx%dx%d, D %d, step %g)",
                      (scene.name.empty() ? o->scene : scene.name).c_str(), vs.x, vs.y, vs.z, scene.volume->dims(),
                      scene.settings.stepSize);
        const std::string what = whatBuf;
        std::printf("bench %s on %s\n", what.c_str(), rendererString.c_str());

        std::vector<Row> rows;
        std::vector<std::vector<double>> speedups(sizes.size(), std::vector<double>(modes.size(), NAN));
        for (std::size_t si = 0; si < sizes.size(); ++si) {
            const auto [w, h] = sizes[si];
            std::vector<Config> configs{Config{}};
            for (RenderMode m : modes) {
                if (!modeHasEmptySpaceSkipping(m)) {
                    configs.push_back(Config{m, essList.front(), {}}); // the same pass either way: once
                    continue;
                }
                for (bool ess : essList) configs.push_back(Config{m, ess, {}});
            }
            auto renderOnce = [&](Config& c) {
                if (!c.mode) return baseRenderer.renderBaseline(scene, cam, w, h, BaselinePass::Composite1D).gpuMs;
                scene.settings.mode = *c.mode;
                scene.settings.emptySpaceSkipping = c.ess;
                if (isFullDataMode(*c.mode)) {
                    // A repeat of the same view would only find its positions cached: every run is
                    // a new view's frame (the index stays in memory), positions and composite.
                    Renderer fresh(ctx->limits());
                    fresh.fullData().setProgress(stderrProgress("[" + sizeNames[si] + " " + c.label() + "]"));
                    const FrameStats st = fresh.render(scene, cam, w, h);
                    c.bricks = st.bricks;
                    return st.cpuPrepareMs + st.gpuMs;
                }
                const FrameStats st = modeRenderer.render(scene, cam, w, h);
                c.bricks = st.bricks;
                return st.gpuMs;
            };
            for (Config& c : configs)
                for (int i = 0; i < o->warmup; ++i) {
                    const double ms = renderOnce(c);
                    std::printf("[%s] warm-up %s: %.1f ms\n", sizeNames[si].c_str(), c.label().c_str(), ms);
                    std::fflush(stdout);
                }
            for (int run = 0; run < o->runs; ++run) {
                std::printf("[%s] run %d/%d:", sizeNames[si].c_str(), run + 1, o->runs);
                for (Config& c : configs) {
                    c.times.push_back(renderOnce(c));
                    std::printf(" %s %.1f", c.label().c_str(), c.times.back());
                    std::fflush(stdout);
                }
                std::printf(" ms\n");
            }
            const double base = median(configs[0].times);
            for (const Config& c : configs) {
                Row r;
                r.size = sizeNames[si];
                r.mode = c.mode ? std::string(renderModeName(*c.mode)) : "baseline";
                r.ess = c.essName();
                r.median = median(c.times);
                r.min = *std::min_element(c.times.begin(), c.times.end());
                r.max = *std::max_element(c.times.begin(), c.times.end());
                r.ratio = base > 0 ? r.median / base : NAN;
                r.runs = int(c.times.size());
                rows.push_back(r);
            }
            if (essList.size() == 2)
                for (std::size_t mi = 0; mi < modes.size(); ++mi) {
                    // A mode without an occupancy grid (mip, full-data, material) renders the same
                    // pass either way and was measured once: its speed-up is n/a (NaN).
                    const Config *cOn = nullptr, *cOff = nullptr;
                    for (const Config& c : configs)
                        if (c.mode == modes[mi] && modeHasEmptySpaceSkipping(modes[mi])) (c.ess ? cOn : cOff) = &c;
                    if (!cOn || !cOff) continue;
                    const double on = median(cOn->times), off = median(cOff->times);
                    speedups[si][mi] = cOn->bricks > 0 && on > 0 ? off / on : NAN;
                }
        }

        std::printf("\n%-10s %-10s %-4s %10s %10s %10s %8s\n", "size", "mode", "ess", "median ms", "min ms", "max ms",
                    "ratio");
        for (const Row& r : rows)
            std::printf("%-10s %-10s %-4s %10.1f %10.1f %10.1f %7.2fx\n", r.size.c_str(), r.mode.c_str(),
                        r.ess.c_str(), r.median, r.min, r.max, r.ratio);
        if (essList.size() == 2) {
            std::printf("\nESS speed-up (median ESS off / median ESS on):\n");
            for (std::size_t si = 0; si < sizes.size(); ++si)
                for (std::size_t mi = 0; mi < modes.size(); ++mi) {
                    const std::string m(renderModeName(modes[mi]));
                    if (std::isfinite(speedups[si][mi]))
                        std::printf("%-10s %-10s %7.2fx\n", sizeNames[si].c_str(), m.c_str(), speedups[si][mi]);
                    else
                        std::printf("%-10s %-10s     n/a (no empty-space skipping in this mode)\n",
                                    sizeNames[si].c_str(), m.c_str());
                }
        }

        const std::filesystem::path dir(o->out);
        std::filesystem::create_directories(dir);
        {
            io::AtomicFile file(dir / "bench.csv");
            std::ofstream& csv = file.stream();
            csv << "size,mode,ess,median_ms,min_ms,max_ms,ratio_to_baseline,runs,backend,renderer_string\n";
            char buf[160];
            for (const Row& r : rows) {
                std::snprintf(buf, sizeof buf, "%.3f,%.3f,%.3f,%.4f,%d", r.median, r.min, r.max, r.ratio, r.runs);
                csv << r.size << ',' << r.mode << ',' << r.ess << ',' << buf << ',' << backend << ','
                    << csvField(rendererString) << '\n';
            }
            file.commit();
        }
        const std::filesystem::path essCsv = dir / "ess_speedup.csv";
        if (essList.size() == 2) {
            io::AtomicFile file(essCsv);
            std::ofstream& csv = file.stream();
            csv << "size,mode,speedup\n";
            for (std::size_t si = 0; si < sizes.size(); ++si)
                for (std::size_t mi = 0; mi < modes.size(); ++mi)
                    csv << sizeNames[si] << ',' << renderModeName(modes[mi]) << ','
                        << (std::isfinite(speedups[si][mi]) ? std::to_string(speedups[si][mi]) : "n/a") << '\n';
            file.commit();
        } else {
            // An earlier --ess both run's speed-ups would sit beside this run's bench.csv as if measured with it.
            std::error_code ec;
            std::filesystem::remove(essCsv, ec);
            if (ec) throw std::runtime_error(essCsv.string() + ": cannot remove the stale file: " + ec.message());
        }
        std::printf("\nwrote %s%s\n", (dir / "bench.csv").string().c_str(),
                    essList.size() == 2 ? (", " + essCsv.string()).c_str() : "");
        // mvr-plot finds ess_speedup.csv beside bench.csv; the figure is optional (the exit code is the CSVs').
        drawPlot("bench", dir / "bench.csv", dir / "bench.png");
        return 0;
    };
}

} // namespace mvr::cli
#endif // MVR_HAVE_RENDER
