// The passes of the basic-TF modes (nn, preclass, embedded) and of mip: shader, tables, oracle.
// Each oracle is a plain double-precision twin of its shader's sampleColor (or of mip.frag).
#include "render/ModePass.h"

#include "core/RayGeometry.h"
#include "core/TfTextures.h"
#include "core/derived/VoxelTables.h"
#include "render/LinearSample.h"
#include "render/ReferenceRenderer.h"
#include "render/oracle/ClassificationOracle.h"

#include <algorithm>

namespace mvr {

namespace {

glm::ivec3 volumeSize(const Scene& s) { return {s.volume->width(), s.volume->height(), s.volume->depth()}; }

// nn and preclass share the premultiplied colour volume and its occupancy.
const OccupancyTable* bindColorVolume(DerivedTables& t, const Scene& s, TextureBinder& b) {
    t.colorTf.update(s.tf);
    t.colorVolume.update(*s.volume, *s.embedding, t.colorTf);
    t.occupancyColor.updateFromColorVolume(*s.volume, *s.embedding, t.colorTf, Revision(t.colorVolume.builds()));
    b.bind("uColorVolume", t.colorVolume.texture());
    return &t.occupancyColor;
}

// The oracles' colour volume for nn and preclass: the independent classification
// (render/oracle), never the production table builders the GPU path uploads.
std::vector<float> oracleColorVolume(const Scene& s) {
    const oracle::ColorGrid tf(oracle::TfOracle(s.tf), kColorTfSize);
    return oracle::voxelColors(*s.volume, *s.embedding, tf);
}

class NnPass : public ModePass {
public:
    std::string fragment(const RenderSettings&) const override { return "modes/nn.frag"; }
    const OccupancyTable* bind(DerivedTables& t, const Scene& s, TextureBinder& b) const override {
        return bindColorVolume(t, s, b);
    }
    std::unique_ptr<ModeOracle> oracle(const Scene& s) const override {
        const glm::ivec3 size = volumeSize(s);
        const FloatBox box = shaderClipBox(s);
        return makeRaymarchOracle(s, [colors = oracleColorVolume(s), size, box](const glm::dvec3& p) {
            const glm::ivec3 v = voxelInClip(glm::vec3(p), box.lo, box.hi, size);
            const float* c = colors.data() + 4 * (v.x + std::int64_t(size.x) * (v.y + std::int64_t(size.y) * v.z));
            if (c[3] <= 0.f) return glm::dvec4(0.0);
            return glm::dvec4(double(c[0]) / c[3], double(c[1]) / c[3], double(c[2]) / c[3], c[3]);
        });
    }
};

class PreclassPass : public ModePass {
public:
    std::string fragment(const RenderSettings&) const override { return "modes/preclass.frag"; }
    const OccupancyTable* bind(DerivedTables& t, const Scene& s, TextureBinder& b) const override {
        return bindColorVolume(t, s, b);
    }
    std::unique_ptr<ModeOracle> oracle(const Scene& s) const override {
        const glm::ivec3 size = volumeSize(s);
        return makeRaymarchOracle(s, [colors = oracleColorVolume(s), size](const glm::dvec3& p) {
            const glm::dvec4 c = sampleLinear3D<4>(colors.data(), size, p);
            if (c.a <= 0.0) return glm::dvec4(0.0);
            return glm::dvec4(c.r / c.a, c.g / c.a, c.b / c.a, c.a);
        });
    }
};

class EmbeddedPass : public ModePass {
public:
    std::string fragment(const RenderSettings&) const override { return "modes/embedded.frag"; }
    const OccupancyTable* bind(DerivedTables& t, const Scene& s, TextureBinder& b) const override {
        t.colorTf.update(s.tf);
        t.embeddingVolume.update(*s.volume, *s.embedding);
        t.occupancyEmbedding.updateFromEmbedding(*s.volume, *s.embedding, t.colorTf);
        b.bind("uEmbeddingVolume", t.embeddingVolume.texture());
        b.bind("uColorTf", t.colorTf.texture());
        return &t.occupancyEmbedding;
    }
    std::unique_ptr<ModeOracle> oracle(const Scene& s) const override {
        const glm::ivec3 size = volumeSize(s);
        std::vector<float> emb = oracle::voxelEmbedding(*s.volume, *s.embedding);
        return makeRaymarchOracle(
            s, [emb = std::move(emb), tf = oracle::ColorGrid(oracle::TfOracle(s.tf), kColorTfSize),
                size](const glm::dvec3& p) {
                const glm::dvec4 e = sampleLinear3D<4>(emb.data(), size, p);
                if (e.z < 0.5) return glm::dvec4(0.0);
                return tf.sample(e.x / e.z, e.y / e.z);
            });
    }
};

// mip: the maximum of one dimension along the ray (mip.frag), not a composite.
class MipOracle : public ModeOracle {
public:
    explicit MipOracle(const Scene& s)
        : size_(volumeSize(s)), step_(float(s.settings.stepSize)),
          channel_(oracle::voxelChannel(*s.volume, s.settings.mipDimension)) {
        const glm::dvec2 r = oracle::channelRange(*s.volume, s.settings.mipDimension);
        min_ = double(float(r.x)); // the shader's float uniform uChannelRange
        max_ = double(float(r.y));
        const FloatBox box = shaderClipBox(s);
        lo_ = glm::dvec3(box.lo);
        hi_ = glm::dvec3(box.hi);
    }
    glm::dvec4 accumulate(const Camera& camera, int px, int py, int width, int height) const override {
        const FloatRay r = shaderRay(camera, lo_, hi_, step_, px, py, width, height);
        double m = min_;
        bool hit = false;
        for (int i = 0; i < r.samples; ++i) {
            const glm::vec3 p = r.origin + (r.tEnter + float(i) * step_) * r.dir;
            const glm::dvec4 xo = sampleLinear3D<2>(channel_.data(), size_, glm::dvec3(p)); // (x·o, o)
            if (xo.y < 0.5) continue;                                                         // air
            hit = true;
            m = std::max(m, xo.x / xo.y);
        }
        if (!hit) return glm::dvec4(0.0);
        const double g = std::clamp((m - min_) / std::max(max_ - min_, 1e-30), 0.0, 1.0);
        return {g, g, g, 1.0};
    }

private:
    glm::ivec3 size_;
    float step_;
    std::vector<float> channel_;
    double min_ = 0, max_ = 0;
    glm::dvec3 lo_{0.0}, hi_{0.0};
};

class MipPass : public ModePass {
public:
    std::string fragment(const RenderSettings&) const override { return "modes/mip.frag"; }
    const OccupancyTable* bind(DerivedTables& t, const Scene& s, TextureBinder& b) const override {
        t.channelVolume.update(*s.volume, s.settings.mipDimension);
        b.bind("uChannelVolume", t.channelVolume.texture());
        const ValueRange r = s.volume->unmaskedRange(s.settings.mipDimension); // what shows; masked voxels are air
        const double scale = channelScale(*s.volume, s.settings.mipDimension); // the table's (VoxelTables.h)
        b.program().setUniform("uChannelRange", glm::vec2(float(r.min * scale), float(r.max * scale)));
        return nullptr;
    }
    std::unique_ptr<ModeOracle> oracle(const Scene& s) const override { return std::make_unique<MipOracle>(s); }
};

} // namespace

const ModePass* basicModePass(RenderMode m) {
    static const NnPass nn;
    static const PreclassPass preclass;
    static const EmbeddedPass embedded;
    static const MipPass mip;
    switch (m) {
    case RenderMode::NN: return &nn;
    case RenderMode::Preclass: return &preclass;
    case RenderMode::Embedded: return &embedded;
    case RenderMode::MIP: return &mip;
    default: return nullptr;
    }
}

} // namespace mvr
