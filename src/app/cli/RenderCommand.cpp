// `mvr render --scene S.json [--mode M] [--set key=value …] [--size WxH] [--gl osmesa|egl] [--repeat N]
//            [--view iso|±x|±y|±z] [--azimuth A] [--elevation E] [--zoom Z] --out out.png`
//
// The camera: the scene's (or the default framing, fitted to the image's aspect); --view, --azimuth
// or --elevation replace it by that view fitted to the drawn voxels (Camera::fitted: the preset's
// angles, default iso, with the given ones instead); --zoom divides the camera's distance to its
// target (2 = closer, the object about twice as large).
//
// The options (--mode, --size, --gl) are checked before the scene is loaded. The first frame builds
// the mode's derived resources (colour volume, occupancy, …), so it is reported apart (its GPU time
// and CPU prepare time); "ms per frame" is the median GPU time of frames 2..N (for N = 1, the one
// frame). A full-data mode's first frame computes the positions; its repeats find them cached.
#include "Commands.h"
#include "CliCommon.h"

#include "core/Scene.h"
#include "core/io/AtomicFile.h"
#include "core/io/Png.h"
#include "render/HeadlessContext.h"
#include "render/RenderSession.h"
#include "render/Renderer.h"
#include "render/ViewOverlay.h"

#include <chrono>
#include <cstdio>
#include <thread>
#include <memory>
#include <optional>
#include <vector>

namespace mvr::cli {

Action addRenderCommand(CLI::App& app) {
    auto* cmd = app.add_subcommand("render", "Render a scene headless into a PNG and print the frame time");
    struct Opts {
        std::string scene, mode, size = "512x512", gl, out, roi;
        std::vector<std::string> set;
        int repeat = 1, downsample = 0;
        std::string view;
        std::optional<double> azimuth, elevation, zoom;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("--scene", o->scene, "scene JSON")->required();
    cmd->add_option("--mode", o->mode, "render mode, overrides the scene's: " + renderModeChoices());
    cmd->add_option("--size", o->size, "image size WxH")->capture_default_str();
    addGlOption(cmd, o->gl);
    cmd->add_option("--out", o->out, "output PNG")->required();
    cmd->add_option("--repeat", o->repeat,
                    "render this many times; report the first frame and the median of the others")
        ->check(CLI::Range(1, 1000));
    addSetOption(cmd, o->set);
    cmd->add_option("--roi", o->roi,
                    "region of interest x0:x1,y0:y1,z0:z1 (half-open voxel ranges of the volume file; an empty "
                    "bound = start or end), overrides the scene's volume.region");
    cmd->add_option("--downsample", o->downsample,
                    "keep every f-th voxel per axis (the one nearest each f-block's centre), overrides the scene's")
        ->check(CLI::Range(1, VolumeRegion::kMaxDownsample));
    cmd->add_option("--view", o->view, "view the volume from " + viewPresetChoices() +
                                           " (iso: the three-quarter view; +x: from the +x side), fitted to the image")
        ->check(CLI::IsMember([] {
            std::vector<std::string> names;
            for (ViewPreset p : kViewPresets) names.emplace_back(viewPresetName(p));
            return names;
        }()));
    cmd->add_option("--azimuth", o->azimuth, "degrees about +y from +z towards +x (default: the view's)")
        ->check(CLI::Range(-360.0, 360.0));
    cmd->add_option("--elevation", o->elevation, "degrees towards +y (default: the view's)")
        ->check(CLI::Range(-90.0, 90.0));
    cmd->add_option("--zoom", o->zoom, "divide the camera's distance to its target by Z (2 = twice as close)")
        ->check(CLI::Range(0.01, 100.0));
    return [o]() {
        // Options first: a typo must not wait for (or be hidden by) loading the scene; an unusable
        // --out fails now, not after the whole frame was rendered.
        io::checkWritableTarget(o->out);
        const bool hasMode = !o->mode.empty();
        const RenderMode mode = hasMode ? parseModeOption(o->mode) : RenderMode::NN;
        const auto [w, h] = parseSize(o->size);
        const GlBackend backend = glBackendOption(o->gl);
        checkSettingAssignments(o->set);
        const std::optional<VolumeRegion> roi =
            o->roi.empty() ? std::nullopt : std::optional<VolumeRegion>(parseRoiText(o->roi, "<command line>"));
        Scene scene = loadScene(o->scene, false);
        if (roi || o->downsample > 0) {
            if (roi) {
                scene.region.min = roi->min;
                scene.region.max = roi->max;
            }
            if (o->downsample > 0) scene.region.downsample = o->downsample;
            // The scene's camera was placed for what the scene shows; frame the new part instead.
            if (scene.camera) std::fprintf(stderr, "--roi/--downsample: the view is framed to the region (the scene's camera is not used)\n");
            scene.camera.reset();
        }
        loadSceneData(scene);
        if (hasMode) scene.settings.mode = mode;
        applySettings(scene, o->set);
        if (isMaterialMode(scene.settings.mode)) { // material modes draw only the transitions
            const auto& t = scene.tf.transitions();
            bool visible = false;
            for (int a = 0; a < t.order() && !visible; ++a)
                for (int b = 0; b < t.order() && !visible; ++b) visible = t.at(a, b).a > 0.f;
            if (!visible)
                std::fprintf(stderr,
                             "warning: %s: every material transition (transfer_function.transitions) is transparent "
                             "(absent or α = 0): the %s image shows only the background\n",
                             o->scene.c_str(), std::string(renderModeName(scene.settings.mode)).c_str());
        }
        auto ctx = HeadlessContext::create(backend);
        Renderer renderer(ctx->limits());
        Camera cam = scene.effectiveCamera(double(w) / double(h));
        if (!o->view.empty() || o->azimuth || o->elevation) {
            ViewAngles a = viewPresetAngles(parseViewPreset(o->view.empty() ? "iso" : o->view).value());
            if (o->azimuth) a.azimuthDeg = *o->azimuth;
            if (o->elevation) a.elevationDeg = *o->elevation;
            std::vector<glm::dvec3> pts = framingPoints(*scene.volume);
            if (pts.empty()) pts = framingPoints(scene.volume->size());
            cam = Camera::fitted(pts, a, double(w) / double(h), 1.0, cam.fovYDeg);
        }
        if (o->zoom) cam.eye = cam.target + (cam.eye - cam.target) / *o->zoom;
        std::vector<double> times, prepares; // frames 2..N
        FrameStats st, first;
        if (isFullDataMode(scene.settings.mode)) {
            // A full-data view is a run of steps, its index built on a worker: the render session does
            // it (as in mvr-studio) and its progress goes to stderr. Timed on the wall clock, index
            // build included; "composite" is the steps' GPU time.
            const auto t0 = std::chrono::steady_clock::now();
            RenderSession session;
            session.onProgress(stderrProgress("[" + std::string(renderModeName(scene.settings.mode)) + "]"));
            session.attach(&renderer);
            do {
                first.gpuMs += session.frame(scene, cam, w, h).stats.gpuMs;
                if (session.pollIntervalMs() > 0)
                    std::this_thread::sleep_for(std::chrono::milliseconds(session.pollIntervalMs()));
            } while (session.wantsFrame());
            if (session.errorException()) std::rethrow_exception(session.errorException());
            session.detach();
            first.cpuPrepareMs =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() - first.gpuMs;
        }
        for (int i = isFullDataMode(scene.settings.mode) ? 1 : 0; i < o->repeat; ++i) {
            st = renderer.render(scene, cam, w, h);
            if (i == 0) {
                first = st;
            } else {
                times.push_back(st.gpuMs);
                prepares.push_back(st.cpuPrepareMs);
            }
        }
        io::Image8 image = renderer.readImage();
        // show_axes / show_bbox: the view overlay's lines over the frame, as mvr-studio draws them.
        drawSegments(image, viewOverlaySegments(cam, scene.volume->size(), scene.settings, {}, w, h));
        io::writePng(o->out, image);
        if (isFullDataMode(scene.settings.mode)) {
            // The first frame computes the positions; a repeat of the same view finds them (and the
            // image) cached, so the two are reported apart.
            std::printf("%s %dx%d %s: first frame %.1f ms (positions %.1f ms, composite %.2f ms)",
                        std::string(renderModeName(scene.settings.mode)).c_str(), w, h,
                        std::string(glBackendName(ctx->backend())).c_str(), first.cpuPrepareMs + first.gpuMs,
                        first.cpuPrepareMs, first.gpuMs);
            if (o->repeat > 1)
                std::printf("; %d repeats of the same view reuse the cache: %.2f ms (median)", o->repeat - 1,
                            median(times));
            std::printf(" -> %s\n", o->out.c_str());
            return 0;
        }
        // "<mode> WxH <gl>: X ms per frame (…)" stays the line's start (scripts/demo.sh reads X).
        std::printf("%s %dx%d %s: ", std::string(renderModeName(scene.settings.mode)).c_str(), w, h,
                    std::string(glBackendName(ctx->backend())).c_str());
        if (o->repeat == 1)
            std::printf("%.2f ms per frame (the first frame; prepare %.1f ms)", first.gpuMs, first.cpuPrepareMs);
        else
            std::printf("%.2f ms per frame (median of frames 2..%d; prepare %.1f ms); first frame %.2f ms "
                        "(prepare %.1f ms)",
                        median(times), o->repeat, median(prepares), first.gpuMs, first.cpuPrepareMs);
        std::printf("; bricks %lld/%lld occupied -> %s\n", static_cast<long long>(st.occupiedBricks),
                    static_cast<long long>(st.bricks), o->out.c_str());
        return 0;
    };
}

} // namespace mvr::cli
