// `mvr render --scene S.json [--mode M] [--size WxH] [--gl osmesa|egl] --out out.png`
#include "Commands.h"
#include "CliCommon.h"

#include "core/Scene.h"
#include "core/io/Png.h"
#include "render/HeadlessContext.h"
#include "render/Renderer.h"

#include <cstdio>
#include <memory>

namespace mvr::cli {

Action addRenderCommand(CLI::App& app) {
    auto* cmd = app.add_subcommand("render", "Render a scene headless into a PNG and print the frame time");
    struct Opts {
        std::string scene, mode, size = "512x512", gl, out;
        int repeat = 1;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("--scene", o->scene, "scene JSON")->required();
    cmd->add_option("--mode", o->mode, "render mode, overrides the scene's: " + renderModeChoices());
    cmd->add_option("--size", o->size, "image size WxH")->capture_default_str();
    cmd->add_option("--gl", o->gl, "GL backend osmesa|egl (default: $MVR_GL or egl)");
    cmd->add_option("--out", o->out, "output PNG")->required();
    cmd->add_option("--repeat", o->repeat, "render this many times and report the median")->check(CLI::Range(1, 1000));
    return [o]() {
        Scene scene = loadScene(o->scene);
        if (!o->mode.empty()) scene.settings.mode = parseModeOption(o->mode);
        const auto [w, h] = parseSize(o->size);
        auto ctx = HeadlessContext::create(o->gl.empty() ? defaultGlBackend() : parseGlBackend(o->gl));
        Renderer renderer(ctx->limits());
        const Camera cam = scene.effectiveCamera();
        std::vector<double> times;
        FrameStats st, first;
        for (int i = 0; i < o->repeat; ++i) {
            st = renderer.render(scene, cam, w, h);
            if (i == 0) first = st;
            times.push_back(st.gpuMs);
        }
        io::writePng(o->out, renderer.readImage());
        if (isFullDataMode(scene.settings.mode)) {
            // The first frame computes the positions; a repeat of the same view finds them (and the
            // image) cached, so the two are reported apart.
            std::printf("%s %dx%d %s: first frame %.1f ms (positions %.1f ms, composite %.2f ms)",
                        std::string(renderModeName(scene.settings.mode)).c_str(), w, h,
                        std::string(glBackendName(ctx->backend())).c_str(), first.cpuPrepareMs + first.gpuMs,
                        first.cpuPrepareMs, first.gpuMs);
            if (o->repeat > 1) {
                std::vector<double> again;
                for (std::size_t i = 1; i < times.size(); ++i) again.push_back(times[i]);
                std::printf("; %d repeats of the same view reuse the cache: %.2f ms (median)", o->repeat - 1,
                            median(again));
            }
            std::printf(" -> %s\n", o->out.c_str());
            return 0;
        }
        std::printf("%s %dx%d %s: %.2f ms per frame (median of %d; prepare %.1f ms; bricks %lld/%lld occupied) -> %s\n",
                    std::string(renderModeName(scene.settings.mode)).c_str(), w, h,
                    std::string(glBackendName(ctx->backend())).c_str(), median(times), o->repeat, st.cpuPrepareMs,
                    static_cast<long long>(st.occupiedBricks), static_cast<long long>(st.bricks), o->out.c_str());
        return 0;
    };
}

} // namespace mvr::cli
