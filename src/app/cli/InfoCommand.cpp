// `mvr info FILE [--all]`: what the file is (a scene, a volume, a raw volume's sidecar, an
// embedding, a mask), its sizes and value ranges, and the validation result. A .npy is told by its
// shape and dtype: (N, 2) float = an embedding, (N,) or (Z, Y, X) = a mask (nonzero = background);
// anything else is an InputError saying what was found. Channels: the first 8, all with --all.
#include "Commands.h"

#include "core/Error.h"
#include "core/Scene.h"
#include "core/io/EmbeddingIO.h"
#include "core/io/Npy.h"
#include "core/io/VolumeIO.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <string>

namespace mvr::cli {

namespace {

void printVolume(const Volume& v, bool all) {
    std::printf("volume     %s\n", v.source().c_str());
    std::printf("  size     %d x %d x %d voxels, D = %d values per voxel (%lld values)\n", v.width(), v.height(),
                v.depth(), v.dims(), static_cast<long long>(v.voxelCount() * v.dims()));
    std::printf("  spacing  %g %g %g   origin %g %g %g\n", v.spacing().x, v.spacing().y, v.spacing().z, v.origin().x,
                v.origin().y, v.origin().z);
    if (v.hasMask())
        std::printf("  mask     %lld of %lld voxels excluded\n", static_cast<long long>(v.maskedCount()),
                    static_cast<long long>(v.voxelCount()));
    const int shown = all ? v.dims() : std::min(v.dims(), 8);
    for (int k = 0; k < shown; ++k)
        std::printf("  [%3d] %-16s min %-12g max %g\n", k, v.dimensionName(k).c_str(), double(v.range(k).min),
                    double(v.range(k).max));
    if (shown < v.dims()) std::printf("  ... %d more dimensions (--all lists them)\n", v.dims() - shown);
}

void printEmbedding(const Embedding& e) {
    const auto& b = e.bounds();
    std::printf("embedding  %s\n", e.source().c_str());
    std::printf("  points   %lld   x [%g, %g]   y [%g, %g]\n", static_cast<long long>(e.size()), b.minX, b.maxX,
                b.minY, b.maxY);
}

void printScene(const Scene& s, bool all) {
    std::printf("scene      %s (schema %d)\n", s.name.empty() ? "(unnamed)" : s.name.c_str(), Scene::kVersion);
    printVolume(*s.volume, all);
    printEmbedding(*s.embedding);
    std::printf("tf         %d regions, %d x %d transition matrix, global alpha %s\n", s.tf.regionCount(),
                s.tf.transitions().order(), s.tf.transitions().order(), s.tf.globalAlpha().enabled ? "on" : "off");
    for (int i = 0; i < s.tf.regionCount(); ++i) {
        const auto& r = s.tf.region(i);
        std::printf("  material %3d %-12s %-9s rgba %.3f %.3f %.3f %.3f%s%s\n", i + 1, r.name.c_str(),
                    r.shape == RegionShape::Rectangle ? "rectangle" : "polygon", double(r.color.r), double(r.color.g),
                    double(r.color.b), double(r.color.a), r.gradient.enabled ? " gradient" : "",
                    r.hidden ? " hidden (classifies nothing)" : "");
    }
    const Camera c = s.effectiveCamera();
    std::printf("camera     eye %g %g %g  target %g %g %g  fov %g%s\n", c.eye.x, c.eye.y, c.eye.z, c.target.x,
                c.target.y, c.target.z, c.fovYDeg, s.camera ? "" : " (default framing, for a square image)");
    std::printf("settings   mode %s, step %g, ert %g, shading %s, clutter removal %s\n",
                std::string(renderModeName(s.settings.mode)).c_str(), s.settings.stepSize, s.settings.ertThreshold,
                s.settings.shading ? "on" : "off", s.settings.clutterRemoval ? "on" : "off");
}

std::string shapeText(const io::NpyArray& a) {
    std::string t = "(";
    for (std::size_t i = 0; i < a.shape.size(); ++i) t += (i ? ", " : "") + std::to_string(a.shape[i]);
    if (a.shape.size() == 1) t += ",";
    return t + ") " + (a.kind == 'f' ? "float" : a.kind == 'b' ? "bool" : a.kind == 'u' ? "uint" : "int") +
           std::to_string(a.kind == 'b' ? 8 : 8 * a.itemSize);
}

// A mask file (core/io/VolumeIO.h readMask: nonzero = background).
void printMask(const std::filesystem::path& p, const io::NpyArray& a) {
    const std::int64_t n = a.count();
    std::int64_t masked = 0;
    std::set<double> distinct;
    for (std::int64_t i = 0; i < n; ++i) {
        const double v = a.value(i);
        masked += v != 0.0;
        if (distinct.size() <= 16) distinct.insert(v);
    }
    std::printf("mask       %s\n", p.string().c_str());
    std::printf("  array    %s", shapeText(a).c_str());
    if (a.shape.size() == 3)
        std::printf(" = %lld x %lld x %lld voxels (W x H x Z; stored Z, Y, X)", static_cast<long long>(a.shape[2]),
                    static_cast<long long>(a.shape[1]), static_cast<long long>(a.shape[0]));
    std::printf("\n  voxels   %lld: %lld masked (nonzero = background, not rendered), %lld kept\n",
                static_cast<long long>(n), static_cast<long long>(masked), static_cast<long long>(n - masked));
    if (distinct.size() > 2 || (distinct.size() == 2 && !(distinct.count(0.0) && distinct.count(1.0))))
        std::printf("  values   %s%zu distinct (not only 0/1: labels? as a mask every nonzero value is background)\n",
                    distinct.size() > 16 ? "more than " : "", std::min<std::size_t>(distinct.size(), 16));
}

// A raw volume's sidecar (core/io/VolumeIO.h: "<file>.json" beside the .raw/.bin).
bool isRawSidecar(const std::filesystem::path& p) {
    const std::string stem = p.stem().string();
    const std::string inner = std::filesystem::path(stem).extension().string();
    return inner == ".raw" || inner == ".bin";
}

} // namespace

Action addInfoCommand(CLI::App& app) {
    auto* cmd = app.add_subcommand("info", "Print sizes and value ranges of a scene, volume or embedding and validate it");
    auto path = std::make_shared<std::string>();
    auto all = std::make_shared<bool>(false);
    cmd->add_option("file", *path,
                    "scene .json, volume (.nii/.nii.gz/.nrrd/.nhdr/.raw/.bin or a raw volume's .json sidecar), "
                    "embedding (.npy/.csv/.f32) or mask (.npy)")
        ->required();
    cmd->add_flag("--all", *all, "list every channel of the volume (default: the first 8)");
    return [path, all]() {
        const std::filesystem::path p(*path);
        const std::string ext = p.extension().string();
        if (ext == ".json" && isRawSidecar(p)) {
            std::printf("sidecar    %s describes the raw volume %s\n", p.string().c_str(),
                        p.parent_path().append(p.stem().string()).string().c_str());
            printVolume(io::readVolume(p.parent_path() / p.stem()), *all);
        } else if (ext == ".json") {
            printScene(loadScene(p), *all);
        } else if (ext == ".npy") {
            const io::NpyArray a = io::readNpy(p);
            const bool embedding = a.shape.size() == 2 && a.shape[1] == 2 && a.kind == 'f';
            const bool mask = (a.shape.size() == 1 || a.shape.size() == 3) && a.count() > 0;
            if (embedding) {
                printEmbedding(io::readEmbedding(p));
            } else if (mask) {
                printMask(p, a);
            } else {
                throw InputError(p.string(), "shape",
                                 "an embedding (N, 2) of floats or a mask (N,) or (Z, Y, X) of one value per voxel",
                                 "an array " + shapeText(a));
            }
        } else if (ext == ".csv" || ext == ".f32") {
            printEmbedding(io::readEmbedding(p));
        } else {
            printVolume(io::readVolume(p), *all);
        }
        std::printf("validation OK\n");
        return 0;
    };
}

} // namespace mvr::cli
