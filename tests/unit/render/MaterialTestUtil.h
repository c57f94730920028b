#pragma once
// Shared helpers of the material-mode tests: scenes built from a label volume (label k → material
// k exactly), phantom scenes and cameras (GL-vs-oracle comparison: FloatImageCompare.h).
#include "render/FloatImageCompare.h"
#include "core/Phantom.h"
#include "core/Scene.h"
#include "core/io/Png.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace mvr::test {

// A scene whose material volume equals `labels` (0 = air via the mask): label k places the
// voxel's embedding at the centre of cell k−1 of a 16×16 grid and region k covers that whole cell
// (neighbouring cells touch, so an interpolated position between them never passes through air).
// Every transition starts transparent; set them with scene.tf.setTransition.
inline Scene labelScene(VolumeSize size, const std::vector<std::uint8_t>& labels, int materials) {
    const std::int64_t n = std::int64_t(size.x) * size.y * size.z;
    std::vector<float> values(std::size_t(n), 0.f), xy(std::size_t(2 * n), 0.f);
    std::vector<std::uint8_t> mask(std::size_t(n), 0);
    for (std::int64_t i = 0; i < n; ++i) {
        const int k = labels[std::size_t(i)];
        if (k == 0) {
            mask[std::size_t(i)] = 1;
            continue;
        }
        values[std::size_t(i)] = float(k);
        xy[std::size_t(2 * i)] = float((k - 1) % 16) + 0.5f;
        xy[std::size_t(2 * i + 1)] = float((k - 1) / 16) + 0.5f;
    }
    // Air ignores its embedding position: the air voxels pin the bounds to [0,16]² (the last one
    // at (16,16), the others at (0,0)), so region k covers exactly its grid cell.
    for (std::int64_t i = n - 1; i >= 0; --i)
        if (labels[std::size_t(i)] == 0) {
            xy[std::size_t(2 * i)] = xy[std::size_t(2 * i + 1)] = 16.f;
            break;
        }
    Scene s;
    s.name = "labels";
    auto vol = std::make_shared<Volume>(size, 1, std::move(values), "<labels>");
    vol->setMask(std::move(mask));
    s.volume = vol;
    s.embedding = std::make_shared<Embedding>(std::move(xy), "<labels>");
    const EmbeddingBounds& b = s.embedding->bounds();
    for (int k = 1; k <= materials; ++k) {
        TfRegion r;
        r.name = "m" + std::to_string(k);
        const double cx = (k - 1) % 16, cy = (k - 1) / 16;
        // A constant axis normalises to ½: the region spans it.
        const double rx = b.maxX - b.minX, ry = b.maxY - b.minY;
        r.rectMin = {rx > 0 ? (cx - b.minX) / rx : 0.0, ry > 0 ? (cy - b.minY) / ry : 0.0};
        r.rectMax = {rx > 0 ? (cx + 1.0 - b.minX) / rx : 1.0, ry > 0 ? (cy + 1.0 - b.minY) / ry : 1.0};
        r.color = {1.f, 1.f, 1.f, 1.f};
        s.tf.addRegion(r);
    }
    return s;
}

inline std::shared_ptr<const Phantom> sharedPhantom(int size, int dims = 4, std::uint64_t seed = 7,
                                                    PhantomMaterials materials = PhantomMaterials::Layered) {
    PhantomParams p;
    p.size = size;
    p.dims = dims;
    p.seed = seed;
    p.materials = materials;
    return std::make_shared<const Phantom>(makePhantom(p));
}

inline Scene phantomScene(const Phantom& ph) {
    Scene s;
    s.name = "phantom";
    s.volume = std::make_shared<Volume>(ph.volume);
    s.embedding = std::make_shared<Embedding>(ph.embedding);
    s.tf = ph.tf;
    return s;
}

// Orbit around the centre of an n³ volume; dist in units of n (< 0.5 puts the eye inside).
inline Camera orbitCamera(double n, double azDeg, double elDeg, double dist) {
    Camera c;
    c.target = glm::dvec3(n / 2);
    const double az = glm::radians(azDeg), el = glm::radians(elDeg);
    c.eye = c.target + dist * n * glm::dvec3(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
    if (std::abs(elDeg) > 89.0) c.up = {0, 0, 1};
    return c;
}

inline double colorSum(const std::vector<float>& img) {
    double sum = 0;
    for (std::size_t i = 0; i < img.size(); i += 4) sum += img[i] + img[i + 1] + img[i + 2];
    return sum;
}

inline io::Image8 toImage8(const std::vector<float>& f, int w, int h) {
    io::Image8 img;
    img.width = w;
    img.height = h;
    img.rgba.resize(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
        const float v = std::isfinite(f[i]) ? std::clamp(f[i], 0.f, 1.f) : 0.f;
        img.rgba[i] = std::uint8_t(std::lround(v * 255.f));
    }
    return img;
}


// The renderer's derived-table build counts (Renderer::buildCounts) and the tables whose count
// differs between two snapshots, with the increment.
using Counts = std::map<std::string, int>;
inline Counts changed(const Counts& before, const Counts& after) {
    Counts d;
    for (const auto& [name, n] : after) {
        const auto it = before.find(name);
        const int prev = it == before.end() ? 0 : it->second;
        if (n != prev) d[name] = n - prev;
    }
    return d;
}

// A label per voxel from f(x, y, z), x fastest.
inline std::vector<std::uint8_t> labelsWhere(VolumeSize s, const std::function<int(int, int, int)>& f) {
    std::vector<std::uint8_t> l(std::size_t(s.x) * s.y * s.z);
    for (int z = 0; z < s.z; ++z)
        for (int y = 0; y < s.y; ++y)
            for (int x = 0; x < s.x; ++x) l[std::size_t(x + s.x * (y + s.y * z))] = std::uint8_t(f(x, y, z));
    return l;
}

} // namespace mvr::test
