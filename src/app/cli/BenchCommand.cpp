// `mvr bench --scene S.json | --phantom N[,D] [--modes nn,preclass,embedded,mip] [--sizes 256x256,512x512]
//            [--runs 5] [--warmup 1] [--gl egl|osmesa] [--ess on|off|both] --out DIR`
//
// The renderer's cost relative to the plain 1-D TF composite of the same volume (Renderer::
// renderBaseline: same camera, step and clip box). Per image size, every configuration (the
// baseline and each mode × ESS setting) is warmed up, then rendered round-robin `runs` times, so
// slow drifts of the machine (thermal, other load) hit all of them alike; the ratio is
// median(mode) / median(baseline) of the same rounds. Writes DIR/bench.csv, DIR/ess_speedup.csv
// and DIR/bench.png (ratios and ESS speed-ups, drawn by PlotPng). A full-data mode's figure is a
// new view's whole frame (neighbour positions + composite; `mvr bench-full` measures those in
// depth), not the near-free re-composite of a view already computed.
#ifdef MVR_HAVE_RENDER
#include "CliCommon.h"
#include "Commands.h"
#include "PlotPng.h"

#include "core/Scene.h"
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
#include <string>
#include <vector>

namespace mvr::cli {

namespace {

struct Config {
    std::optional<RenderMode> mode; // empty = the baseline
    bool ess = true;
    std::vector<double> times;
    std::int64_t bricks = 0; // 0 = the pass uses no occupancy grid, so ESS cannot change it
    std::string label() const {
        return mode ? std::string(renderModeName(*mode)) + "/ess-" + (ess ? "on" : "off") : "baseline";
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

void writePlot(const std::filesystem::path& file, const std::vector<Row>& rows, const std::vector<std::string>& sizes,
               const std::vector<RenderMode>& modes, const std::vector<bool>& essList,
               const std::vector<std::vector<double>>& speedups, const std::string& title) {
    const bool both = essList.size() == 2;
    plot::BarChart ratio;
    ratio.title = "GPU time / plain 1-D TF composite (median)";
    ratio.yLabel = "ratio to baseline";
    for (RenderMode m : modes) ratio.categories.emplace_back(renderModeName(m));
    for (const std::string& size : sizes)
        for (bool ess : essList) {
            ratio.series.push_back(size + (both || !ess ? std::string(ess ? " ESS on" : " ESS off") : ""));
            std::vector<double> v;
            for (RenderMode m : modes) {
                double r = NAN;
                for (const Row& row : rows)
                    if (row.size == size && row.mode == renderModeName(m) && row.ess == (ess ? "on" : "off"))
                        r = row.ratio;
                v.push_back(r);
            }
            ratio.values.push_back(v);
        }
    const int W = 960, H = both ? 900 : 480;
    plot::Canvas cv(W, H);
    cv.text(W / 2, 6, title, {90, 90, 90}, 1, plot::Align::Centre);
    plot::drawBarChart(cv, 0, 18, W, 450, ratio);
    if (both) {
        plot::BarChart ess;
        ess.title = "ESS speed-up (median ESS off / median ESS on)";
        ess.yLabel = "speed-up";
        ess.categories = ratio.categories;
        ess.series = sizes;
        ess.values = speedups;
        plot::drawBarChart(cv, 0, 18 + 450, W, 430, ess);
    }
    cv.save(file);
}

} // namespace

Action addBenchCommand(CLI::App& app) {
    auto* cmd = app.add_subcommand("bench", "Benchmark the render modes against the plain 1-D TF composite");
    struct Opts {
        std::string scene, phantom, modes = "nn,preclass,embedded,mip", sizes = "256x256,512x512", gl,
                                    ess = "on", out;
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
    cmd->add_option("--gl", o->gl, "GL backend osmesa|egl (default: $MVR_GL or egl)");
    cmd->add_option("--ess", o->ess, "empty-space skipping on|off|both")
        ->check(CLI::IsMember({"on", "off", "both"}))
        ->capture_default_str();
    cmd->add_option("--out", o->out, "output folder (bench.csv, ess_speedup.csv, bench.png)")->required();
    return [o]() {
        if (o->scene.empty() == o->phantom.empty())
            throw CLI::ValidationError("--scene/--phantom", "give exactly one of --scene S.json or --phantom N[,D]");
        std::vector<RenderMode> modes;
        for (const std::string& m : splitCommas(o->modes)) modes.push_back(parseModeOption(m));
        std::vector<std::pair<int, int>> sizes;
        std::vector<std::string> sizeNames;
        for (const std::string& s : splitCommas(o->sizes)) {
            sizes.push_back(parseSize(s));
            sizeNames.push_back(std::to_string(sizes.back().first) + "x" + std::to_string(sizes.back().second));
        }
        if (modes.empty() || sizes.empty()) throw CLI::ValidationError("--modes/--sizes", "at least one entry each");
        const std::vector<bool> essList =
            o->ess == "both" ? std::vector<bool>{true, false} : std::vector<bool>{o->ess == "on"};

        Scene scene = o->scene.empty() ? phantomSceneOption(o->phantom) : loadScene(o->scene);
        auto ctx = HeadlessContext::create(o->gl.empty() ? defaultGlBackend() : parseGlBackend(o->gl));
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
            for (RenderMode m : modes)
                for (bool ess : essList) configs.push_back(Config{m, ess, {}});
            auto renderOnce = [&](Config& c) {
                if (!c.mode) return baseRenderer.renderBaseline(scene, cam, w, h, BaselinePass::Composite1D).gpuMs;
                scene.settings.mode = *c.mode;
                scene.settings.emptySpaceSkipping = c.ess;
                if (isFullDataMode(*c.mode)) {
                    // A repeat of the same view would only find its positions cached: every run is
                    // a new view's frame (the index stays in memory), positions and composite.
                    Renderer fresh(ctx->limits());
                    fresh.fullData().setProgress({});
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
                r.ess = c.mode ? (c.ess ? "on" : "off") : "-";
                r.median = median(c.times);
                r.min = *std::min_element(c.times.begin(), c.times.end());
                r.max = *std::max_element(c.times.begin(), c.times.end());
                r.ratio = base > 0 ? r.median / base : NAN;
                r.runs = int(c.times.size());
                rows.push_back(r);
            }
            if (essList.size() == 2)
                for (std::size_t mi = 0; mi < modes.size(); ++mi) {
                    const Config &cOn = configs[1 + 2 * mi], &cOff = configs[2 + 2 * mi];
                    const double on = median(cOn.times), off = median(cOff.times);
                    // A mode without an occupancy grid (mip) renders the same pass either way:
                    // its "speed-up" would be noise, so it is reported as n/a.
                    speedups[si][mi] = cOn.bricks > 0 && on > 0 ? off / on : NAN;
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
            std::ofstream csv(dir / "bench.csv");
            csv << "size,mode,ess,median_ms,min_ms,max_ms,ratio_to_baseline,runs,backend,renderer_string\n";
            char buf[160];
            for (const Row& r : rows) {
                std::snprintf(buf, sizeof buf, "%.3f,%.3f,%.3f,%.4f,%d", r.median, r.min, r.max, r.ratio, r.runs);
                csv << r.size << ',' << r.mode << ',' << r.ess << ',' << buf << ',' << backend << ','
                    << csvField(rendererString) << '\n';
            }
            if (!csv) throw std::runtime_error("cannot write " + (dir / "bench.csv").string());
        }
        if (essList.size() == 2) {
            std::ofstream csv(dir / "ess_speedup.csv");
            csv << "size,mode,speedup\n";
            for (std::size_t si = 0; si < sizes.size(); ++si)
                for (std::size_t mi = 0; mi < modes.size(); ++mi)
                    csv << sizeNames[si] << ',' << renderModeName(modes[mi]) << ','
                        << (std::isfinite(speedups[si][mi]) ? std::to_string(speedups[si][mi]) : "n/a") << '\n';
        }
        writePlot(dir / "bench.png", rows, sizeNames, modes, essList, speedups,
                  "mvr bench: " + what + ", " + backend + ", " + std::to_string(o->runs) + " runs");
        std::printf("\nwrote %s, %s\n", (dir / "bench.csv").string().c_str(), (dir / "bench.png").string().c_str());
        return 0;
    };
}

} // namespace mvr::cli
#endif // MVR_HAVE_RENDER
