// `mvr bench-surface [--size N] [--width W] [--height H] [--smoothing K] [--runs R] [--no-clutter]`:
// material-surfacenets against material-mc on the phantom, whose outer shell is an analytic sphere
// (centre N/2, radius 0.85·N/2): the SurfaceNets extraction time (median of R runs, on the
// phantom's material volume as the renderer's surface table builds it) with its size, and, per
// mode, the surface accuracy of render/SurfaceAccuracy — the mean distance of the first crossing
// out of air to the sphere and the mean angle between the shading normal and the sphere's normal.
// Frame times are `mvr bench --modes material-mc,material-surfacenets`.
#include "CliCommon.h"
#include "Commands.h"

#include "core/Phantom.h"
#include "core/derived/MaterialCleanup.h"
#include "core/derived/SurfaceNets.h"
#include "core/derived/VoxelTables.h"
#include "render/SurfaceAccuracy.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <memory>
#include <vector>

namespace mvr::cli {

Action addBenchSurfaceCommand(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "bench-surface", "material-surfacenets vs material-mc on the phantom: extraction time, surface accuracy");
    struct Opts {
        int size = 128, dims = 4, width = 256, height = 256, smoothing = RenderSettings{}.surfaceNetsSmoothing, runs = 5;
        bool noClutter = false;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("--size", o->size, "phantom extent N (N³ voxels)")->check(CLI::Range(8, 512))->capture_default_str();
    cmd->add_option("--dims", o->dims, "phantom values per voxel")->check(CLI::Range(1, 64))->capture_default_str();
    cmd->add_option("--width", o->width, "accuracy image width")->check(CLI::Range(8, 4096))->capture_default_str();
    cmd->add_option("--height", o->height, "accuracy image height")->check(CLI::Range(8, 4096))->capture_default_str();
    cmd->add_option("--smoothing", o->smoothing, "surfacenets_smoothing")
        ->check(CLI::Range(0, kSurfaceNetMaxSmoothing))
        ->capture_default_str();
    cmd->add_option("--runs", o->runs, "extraction runs (the median is reported)")
        ->check(CLI::Range(1, 100))
        ->capture_default_str();
    cmd->add_flag("--no-clutter", o->noClutter, "render without clutter removal (default: on, for both modes)");
    return [o]() {
        PhantomParams p;
        p.size = o->size;
        p.dims = o->dims;
        checkPhantomBytes(p.size, p.dims, "--size/--dims");
        Scene s = makePhantomScene(makePhantom(p));
        s.settings.shading = true;
        s.settings.clutterRemoval = !o->noClutter;
        s.settings.surfaceNetsSmoothing = o->smoothing;
        const glm::dvec3 centre(o->size / 2.0);
        const double radius = 0.85 * o->size / 2.0;
        std::printf("phantom %d³ × %d, outer shell = sphere at (%g, %g, %g) radius %g voxels; camera of the phantom "
                    "scene, %d×%d rays; clutter removal %s\n",
                    o->size, o->dims, centre.x, centre.y, centre.z, radius, o->width, o->height,
                    s.settings.clutterRemoval ? "on" : "off");

        const std::vector<std::uint8_t> raw =
            materialVolume(*s.volume, *s.embedding, rasterizeMaterialIds(s.tf));
        // Wall time and this process's CPU time (single-threaded: on a shared machine the CPU time
        // is the cost, the wall time includes waiting for a core).
        std::vector<double> secs, cpu, clean;
        SurfaceNet net;
        for (int r = 0; r < o->runs; ++r) {
            const auto t0 = std::chrono::steady_clock::now();
            const std::clock_t c0 = std::clock();
            std::vector<std::uint8_t> ids = raw;
            if (s.settings.clutterRemoval) ids = removeIsolatedVoxels(raw, s.volume->size());
            const std::clock_t c1 = std::clock();
            net = extractSurfaceNet(ids, s.volume->size(), o->smoothing);
            const std::clock_t c2 = std::clock();
            secs.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
            cpu.push_back(double(c2 - c0) / CLOCKS_PER_SEC);
            clean.push_back(double(c1 - c0) / CLOCKS_PER_SEC);
        }
        for (auto* v : {&secs, &cpu, &clean}) std::sort(v->begin(), v->end());
        std::printf("extraction (smoothing %d%s): median %.3f s wall (min %.3f, max %.3f), %.3f s CPU (clutter "
                    "removal %.3f of it) of %d runs; %lld surface cubes of %lld; GPU textures %.1f MiB\n",
                    o->smoothing, s.settings.clutterRemoval ? ", after clutter removal" : "", secs[secs.size() / 2],
                    secs.front(), secs.back(), cpu[cpu.size() / 2], clean[clean.size() / 2], o->runs,
                    static_cast<long long>(net.surfaceCubes), static_cast<long long>(net.cubeCount()),
                    double(net.gpuBytes()) / (1 << 20));

        std::printf("%-22s %8s %8s %14s %13s %18s\n", "mode", "rays", "hits", "mean distance", "max distance",
                    "mean normal angle");
        SurfaceAccuracy acc[2];
        const RenderMode modes[2] = {RenderMode::MaterialMC, RenderMode::MaterialSurfaceNets};
        for (int i = 0; i < 2; ++i) {
            s.settings.mode = modes[i];
            acc[i] = sphereSurfaceAccuracy(s, phantomCamera(o->size), o->width, o->height, centre, radius);
            std::printf("%-22s %8lld %8lld %14.4f %13.4f %17.3f°\n", std::string(renderModeName(modes[i])).c_str(),
                        static_cast<long long>(acc[i].rays), static_cast<long long>(acc[i].hits),
                        acc[i].meanDistance, acc[i].maxDistance, acc[i].meanAngleDeg);
        }
        std::printf("material-mc / material-surfacenets: distance %.2f×, normal angle %.2f×\n",
                    acc[1].meanDistance > 0 ? acc[0].meanDistance / acc[1].meanDistance : 0.0,
                    acc[1].meanAngleDeg > 0 ? acc[0].meanAngleDeg / acc[1].meanAngleDeg : 0.0);
        return 0;
    };
}

} // namespace mvr::cli
