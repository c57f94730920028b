// `mvr info <scene|volume|embedding>`: sizes, value ranges and the validation result.
#include "Commands.h"

#include "core/Scene.h"
#include "core/io/EmbeddingIO.h"
#include "core/io/VolumeIO.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

namespace mvr::cli {

namespace {

void printVolume(const Volume& v) {
    std::printf("volume     %s\n", v.source().c_str());
    std::printf("  size     %d x %d x %d voxels, D = %d values per voxel (%lld values)\n", v.width(), v.height(),
                v.depth(), v.dims(), static_cast<long long>(v.voxelCount() * v.dims()));
    std::printf("  spacing  %g %g %g   origin %g %g %g\n", v.spacing().x, v.spacing().y, v.spacing().z, v.origin().x,
                v.origin().y, v.origin().z);
    if (v.hasMask())
        std::printf("  mask     %lld of %lld voxels excluded\n", static_cast<long long>(v.maskedCount()),
                    static_cast<long long>(v.voxelCount()));
    const int shown = std::min(v.dims(), 8);
    for (int k = 0; k < shown; ++k)
        std::printf("  [%3d] %-16s min %-12g max %g\n", k, v.dimensionName(k).c_str(), double(v.range(k).min),
                    double(v.range(k).max));
    if (shown < v.dims()) std::printf("  ... %d more dimensions\n", v.dims() - shown);
}

void printEmbedding(const Embedding& e) {
    const auto& b = e.bounds();
    std::printf("embedding  %s\n", e.source().c_str());
    std::printf("  points   %lld   x [%g, %g]   y [%g, %g]\n", static_cast<long long>(e.size()), b.minX, b.maxX,
                b.minY, b.maxY);
}

void printScene(const Scene& s) {
    std::printf("scene      %s (schema %d)\n", s.name.empty() ? "(unnamed)" : s.name.c_str(), Scene::kVersion);
    printVolume(*s.volume);
    printEmbedding(*s.embedding);
    std::printf("tf         %d regions, %d x %d transition matrix, global alpha %s\n", s.tf.regionCount(),
                s.tf.transitions().order(), s.tf.transitions().order(), s.tf.globalAlpha().enabled ? "on" : "off");
    for (int i = 0; i < s.tf.regionCount(); ++i) {
        const auto& r = s.tf.region(i);
        std::printf("  material %3d %-12s %-9s rgba %.3f %.3f %.3f %.3f%s\n", i + 1, r.name.c_str(),
                    r.shape == RegionShape::Rectangle ? "rectangle" : "polygon", double(r.color.r), double(r.color.g),
                    double(r.color.b), double(r.color.a), r.gradient.enabled ? " gradient" : "");
    }
    const Camera c = s.effectiveCamera();
    std::printf("camera     eye %g %g %g  target %g %g %g  fov %g%s\n", c.eye.x, c.eye.y, c.eye.z, c.target.x,
                c.target.y, c.target.z, c.fovYDeg, s.camera ? "" : " (default framing)");
    std::printf("settings   mode %s, step %g, ert %g, shading %s, clutter removal %s\n",
                std::string(renderModeName(s.settings.mode)).c_str(), s.settings.stepSize, s.settings.ertThreshold,
                s.settings.shading ? "on" : "off", s.settings.clutterRemoval ? "on" : "off");
}

} // namespace

Action addInfoCommand(CLI::App& app) {
    auto* cmd = app.add_subcommand("info", "Print sizes and value ranges of a scene, volume or embedding and validate it");
    auto path = std::make_shared<std::string>();
    cmd->add_option("file", *path, "scene .json, volume (.nii/.nii.gz/.nrrd/.nhdr/.raw/.bin) or embedding (.npy/.csv/.f32)")
        ->required();
    return [path]() {
        const std::filesystem::path p(*path);
        const std::string ext = p.extension().string();
        if (ext == ".json") {
            printScene(loadScene(p));
        } else if (ext == ".npy" || ext == ".csv" || ext == ".f32") {
            printEmbedding(io::readEmbedding(p));
        } else {
            printVolume(io::readVolume(p));
        }
        std::printf("validation OK\n");
        return 0;
    };
}

} // namespace mvr::cli
