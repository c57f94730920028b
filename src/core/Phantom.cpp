#include "core/Phantom.h"

#include "core/Random.h"
#include "core/io/EmbeddingIO.h"
#include "core/io/Npy.h"
#include "core/io/VolumeIO.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mvr {

std::string_view phantomLabelName(PhantomLabel l) {
    switch (l) {
    case PhantomLabel::Background: return "background";
    case PhantomLabel::OuterShell: return "outer-shell";
    case PhantomLabel::InnerShell: return "inner-shell";
    case PhantomLabel::Tube: return "tube";
    case PhantomLabel::Blob: return "blob";
    case PhantomLabel::Tissue: return "tissue";
    }
    return "?";
}

namespace {

struct Structure {
    PhantomLabel label;  // hard label
    PhantomLabel blend;  // second cluster for smooth boundaries
    double weight;       // weight of `label` against `blend` (1 = pure)
};

// Geometry in normalised coordinates q = (p − centre)/(N/2), so the phantom scales with N.
Structure classify(const glm::dvec3& q) {
    const double r = glm::length(q);
    if (r >= 0.85) return {PhantomLabel::Background, PhantomLabel::Background, 1.0};
    // Tube along x through (y, z) = (0.25, −0.2): crosses both shells, sharp boundary.
    const double dy = q.y - 0.25, dz = q.z + 0.2;
    if (dy * dy + dz * dz < 0.1 * 0.1) return {PhantomLabel::Tube, PhantomLabel::Tube, 1.0};
    if (r >= 0.70) return {PhantomLabel::OuterShell, PhantomLabel::OuterShell, 1.0};
    if (r >= 0.45 && r < 0.55) return {PhantomLabel::InnerShell, PhantomLabel::InnerShell, 1.0};
    // Four Gaussian blobs between the shells: smooth boundary into the tissue.
    static const glm::dvec3 blobs[4] = {{0.62, 0.0, 0.0}, {-0.44, 0.44, 0.0}, {0.0, -0.44, 0.44}, {0.0, 0.0, -0.62}};
    double w = 0.0;
    for (const auto& b : blobs) {
        const glm::dvec3 d = q - b;
        w = std::max(w, std::exp(-glm::dot(d, d) / (2.0 * 0.08 * 0.08)));
    }
    if (w > 0.02) return {PhantomLabel::Blob, PhantomLabel::Tissue, w};
    return {PhantomLabel::Tissue, PhantomLabel::Tissue, 1.0};
}

Rgba clusterColor(int k, float alpha) {
    static const Rgba colours[kPhantomClusters] = {{0, 0, 0, 0},          {1.0f, 0.55f, 0.1f, 0},
                                                   {0.2f, 0.8f, 1.0f, 0}, {0.9f, 0.15f, 0.2f, 0},
                                                   {0.3f, 0.9f, 0.3f, 0}, {0.7f, 0.7f, 0.85f, 0}};
    Rgba c = colours[k];
    c.a = alpha;
    return c;
}

} // namespace

namespace {

void checkParams(const PhantomParams& p) {
    if (p.size < 1 || p.size > 1024) throw std::invalid_argument("phantom size must be in [1, 1024]");
    if (p.dims < 1 || p.dims > Volume::kMaxDims)
        throw std::invalid_argument("phantom dims must be in [1, " + std::to_string(Volume::kMaxDims) + "]");
}

// The clusters' D-dim centres and 2-D layout positions; draws the centres from `rng`.
void makeClusters(const PhantomParams& p, Random& rng, std::vector<std::vector<float>>& centres,
                  std::vector<std::array<float, 2>>& layout) {
    // Cluster centres: background exactly 0 (identical voxels); the others well separated. For
    // small D the first coordinate alone separates them (k/5), so D = 1 still has distinct clusters.
    centres.assign(kPhantomClusters, std::vector<float>(std::size_t(p.dims), 0.f));
    for (int k = 1; k < kPhantomClusters; ++k)
        for (int d = 0; d < p.dims; ++d)
            centres[std::size_t(k)][std::size_t(d)] = d == 0 ? float(k) / 5.f : float(rng.uniform(0.2, 1.0));
    layout.resize(kPhantomClusters);
    layout[0] = {0.f, 0.f};
    for (int k = 1; k < kPhantomClusters; ++k) {
        const double a = 1.5707963267948966 + (k - 1) * 1.2566370614359172; // 90° + k·72°
        layout[std::size_t(k)] = {float(10.0 * std::cos(a)), float(10.0 * std::sin(a))};
    }
}

// Calls f(v, hard label, D values, x, y) for every voxel v in order (x fastest), drawing the
// random numbers in one fixed order, so every caller sees the same phantom.
template <typename F>
void forEachVoxel(const PhantomParams& p, const std::vector<std::vector<float>>& centres,
                  const std::vector<std::array<float, 2>>& layout, Random& rng, F&& f) {
    const int n = p.size;
    const double half = n / 2.0;
    std::vector<float> values(std::size_t(p.dims));
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const std::int64_t v = x + std::int64_t(n) * (y + std::int64_t(n) * z);
                const glm::dvec3 q = (glm::dvec3(x + 0.5, y + 0.5, z + 0.5) - half) / half;
                const Structure s = classify(q);
                const int a = int(s.label), b = int(s.blend);
                const double w = s.weight;
                const PhantomLabel hard = (s.label == PhantomLabel::Blob && w <= 0.5) ? s.blend : s.label;
                if (s.label == PhantomLabel::Background) {
                    for (int d = 0; d < p.dims; ++d) values[std::size_t(d)] = 0.f;
                } else {
                    for (int d = 0; d < p.dims; ++d) {
                        const double c = w * centres[std::size_t(a)][std::size_t(d)] +
                                         (1.0 - w) * centres[std::size_t(b)][std::size_t(d)];
                        values[std::size_t(d)] = float(c + p.dataNoise * rng.normal());
                    }
                }
                const double ex = w * layout[std::size_t(a)][0] + (1.0 - w) * layout[std::size_t(b)][0];
                const double ey = w * layout[std::size_t(a)][1] + (1.0 - w) * layout[std::size_t(b)][1];
                const float px = float(ex + p.embeddingSpread * rng.normal());
                const float py = float(ey + p.embeddingSpread * rng.normal());
                f(v, hard, s.label == PhantomLabel::Background, values.data(), px, py);
            }
}

std::vector<std::string> channelNames(int dims) {
    std::vector<std::string> names;
    for (int d = 0; d < dims; ++d) names.push_back("channel" + std::to_string(d));
    return names;
}

// Default TF: a rectangle of ±3σ around each cluster's layout position, in normalised units.
TransferFunction phantomTf(const PhantomParams& p, const std::vector<std::array<float, 2>>& layout,
                           const EmbeddingBounds& eb) {
    TransferFunction tf;
    const double sx = eb.maxX > eb.minX ? 1.0 / (eb.maxX - eb.minX) : 0.0;
    const double sy = eb.maxY > eb.minY ? 1.0 / (eb.maxY - eb.minY) : 0.0;
    static const float tfAlpha[kPhantomClusters] = {0.f, 0.05f, 0.3f, 0.6f, 0.6f, 0.01f};
    static const float interiorAlpha[kPhantomClusters] = {0.f, 0.05f, 0.1f, 0.2f, 0.2f, 0.0f};
    const double r = 3.0 * p.embeddingSpread;
    for (int k = 1; k < kPhantomClusters; ++k) {
        TfRegion reg;
        reg.name = std::string(phantomLabelName(PhantomLabel(k)));
        reg.shape = RegionShape::Rectangle;
        const double cx = layout[std::size_t(k)][0], cy = layout[std::size_t(k)][1];
        reg.rectMin = {(cx - r - eb.minX) * sx, (cy - r - eb.minY) * sy};
        reg.rectMax = {(cx + r - eb.minX) * sx, (cy + r - eb.minY) * sy};
        // A constant embedding axis (a one-voxel phantom) normalises to ½: span the whole axis.
        if (sx == 0.0) reg.rectMin.x = 0.0, reg.rectMax.x = 1.0;
        if (sy == 0.0) reg.rectMin.y = 0.0, reg.rectMax.y = 1.0;
        reg.color = clusterColor(k, tfAlpha[k]);
        tf.addRegion(reg);
    }
    const bool layered = p.materials == PhantomMaterials::Layered;
    for (int k = 1; k < kPhantomClusters; ++k) {
        const bool outer = k == int(PhantomLabel::OuterShell);
        const bool tissue = k == int(PhantomLabel::Tissue);
        // Tissue fills the space between the structures: invisible in the layered matrix, also where
        // interpolated embedding positions (material-embedded) make it border the air.
        const float surface = layered ? (outer ? 0.3f : tissue ? 0.f : 0.6f) : 0.85f;
        const float into = tissue ? 0.f : (layered && outer ? 0.3f : 0.6f);
        tf.setTransition(k, k, clusterColor(k, interiorAlpha[k]));       // interior
        tf.setTransition(0, k, clusterColor(k, surface));                // air → k surface
        for (int j = 1; j < kPhantomClusters; ++j)
            if (j != k) tf.setTransition(j, k, clusterColor(k, into));
    }
    return tf;
}

} // namespace

Phantom makePhantom(const PhantomParams& p) {
    checkParams(p);
    Phantom ph;
    ph.params = p;
    Random rng(p.seed);
    makeClusters(p, rng, ph.centres, ph.layout);

    const std::int64_t voxels = std::int64_t(p.size) * p.size * p.size;
    std::vector<float> values(static_cast<std::size_t>(voxels * p.dims));
    std::vector<float> xy(static_cast<std::size_t>(voxels * 2));
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(voxels));
    ph.labels.resize(std::size_t(voxels));
    forEachVoxel(p, ph.centres, ph.layout, rng,
                 [&](std::int64_t v, PhantomLabel hard, bool background, const float* d, float x, float y) {
                     ph.labels[std::size_t(v)] = std::uint8_t(hard);
                     mask[std::size_t(v)] = background ? 1 : 0;
                     std::copy(d, d + p.dims, values.data() + v * p.dims);
                     xy[std::size_t(2 * v)] = x;
                     xy[std::size_t(2 * v + 1)] = y;
                 });

    ph.volume = Volume({p.size, p.size, p.size}, p.dims, std::move(values), "<phantom>");
    ph.volume.setDimensionNames(channelNames(p.dims));
    ph.volume.setMask(std::move(mask));
    ph.embedding = Embedding(std::move(xy), "<phantom>");
    ph.tf = phantomTf(p, ph.layout, ph.embedding.bounds());
    return ph;
}

namespace {
std::string phantomName(const PhantomParams& p) {
    return "phantom-" + std::to_string(p.size) + "-d" + std::to_string(p.dims) + "-s" + std::to_string(p.seed);
}
} // namespace

Camera phantomCamera(int n) {
    Camera cam;
    cam.target = glm::dvec3(n / 2.0);
    cam.eye = cam.target + glm::dvec3(0.8, 0.55, 1.2) * double(n);
    return cam;
}

Scene makePhantomScene(Phantom ph) {
    Scene s;
    s.name = phantomName(ph.params);
    s.tf = ph.tf;
    s.camera = phantomCamera(ph.params.size);
    s.volume = std::make_shared<Volume>(std::move(ph.volume));
    s.embedding = std::make_shared<Embedding>(std::move(ph.embedding));
    return s;
}

Scene writePhantom(const Phantom& ph, const std::filesystem::path& dir) {
    Scene s = writePhantomFiles(ph, dir);
    loadSceneData(s);
    return s;
}

namespace {
Scene writeSceneFile(const PhantomParams& p, const TransferFunction& tf, const std::filesystem::path& dir) {
    Scene s;
    s.name = phantomName(p);
    s.files = {"volume.nrrd", "mask.npy", "embedding.npy"};
    s.tf = tf;
    s.camera = phantomCamera(p.size);
    saveScene(s, dir / "scene.json");
    return loadScene(dir / "scene.json", /*loadData=*/false);
}
} // namespace

Scene writePhantomFiles(const Phantom& ph, const std::filesystem::path& dir) {
    std::filesystem::create_directories(dir);
    io::writeVolume(ph.volume, dir / "volume.nrrd");
    io::writeEmbedding(ph.embedding, dir / "embedding.npy");
    io::writeMaskNpy(ph.volume.mask(), ph.volume.size(), dir / "mask.npy");
    io::writeNpyUint8(dir / "labels.npy", ph.labels.data(), {std::int64_t(ph.labels.size())});
    return writeSceneFile(ph.params, ph.tf, dir);
}

PhantomWritten writePhantomInPasses(const PhantomParams& p, const std::filesystem::path& dir) {
    checkParams(p);
    std::filesystem::create_directories(dir);
    const std::int64_t voxels = std::int64_t(p.size) * p.size * p.size;
    std::vector<std::vector<float>> centres;
    std::vector<std::array<float, 2>> layout;
    PhantomWritten out;
    {
        // Pass 1: values, mask, labels.
        Random rng(p.seed);
        makeClusters(p, rng, centres, layout);
        std::vector<float> values(static_cast<std::size_t>(voxels * p.dims));
        std::vector<std::uint8_t> mask(static_cast<std::size_t>(voxels));
        std::vector<std::uint8_t> labels(static_cast<std::size_t>(voxels));
        forEachVoxel(p, centres, layout, rng,
                     [&](std::int64_t v, PhantomLabel hard, bool background, const float* d, float, float) {
                         labels[std::size_t(v)] = std::uint8_t(hard);
                         mask[std::size_t(v)] = background ? 1 : 0;
                         std::copy(d, d + p.dims, values.data() + v * p.dims);
                     });
        for (std::uint8_t l : labels) ++out.labelCounts[l];
        Volume volume({p.size, p.size, p.size}, p.dims, std::move(values), "<phantom>");
        volume.setDimensionNames(channelNames(p.dims));
        volume.setMask(std::move(mask));
        out.masked = volume.maskedCount();
        io::writeVolume(volume, dir / "volume.nrrd");
        io::writeMaskNpy(volume.mask(), volume.size(), dir / "mask.npy");
        io::writeNpyUint8(dir / "labels.npy", labels.data(), {voxels});
    }
    // Pass 2: the same random numbers again, keeping only the embedding.
    Random rng(p.seed);
    makeClusters(p, rng, centres, layout);
    std::vector<float> xy(static_cast<std::size_t>(voxels * 2));
    forEachVoxel(p, centres, layout, rng, [&](std::int64_t v, PhantomLabel, bool, const float*, float x, float y) {
        xy[std::size_t(2 * v)] = x;
        xy[std::size_t(2 * v + 1)] = y;
    });
    const Embedding embedding(std::move(xy), "<phantom>");
    io::writeEmbedding(embedding, dir / "embedding.npy");
    out.scene = writeSceneFile(p, phantomTf(p, layout, embedding.bounds()), dir);
    return out;
}

} // namespace mvr
