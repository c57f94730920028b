#include "render/ModePass.h"

#include "core/Color.h"
#include "core/RayGeometry.h"
#include "render/ReferenceRenderer.h"
#include "render/ShaderLibrary.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace mvr {

void TextureBinder::bind(std::string_view sampler, const gl::Texture& t) {
    t.bind(GLuint(next_));
    program_.setUniform(sampler, next_);
    ++next_;
}

const ShaderLibrary& ModePass::shaders() const { return ShaderLibrary::embedded(); }

namespace {

class RaymarchOracle : public ModeOracle {
public:
    RaymarchOracle(const Scene& scene, SampleColorFn sample)
        : sample_(std::move(sample)), step_(float(scene.settings.stepSize)), ert_(scene.settings.ertThreshold) {
        const FloatBox box = shaderClipBox(scene);
        lo_ = glm::dvec3(box.lo);
        hi_ = glm::dvec3(box.hi);
    }
    glm::dvec4 accumulate(const Camera& camera, int px, int py, int width, int height) const override {
        const FloatRay r = shaderRay(camera, lo_, hi_, step_, px, py, width, height);
        glm::dvec4 acc(0.0);
        for (int i = 0; i < r.samples; ++i) {
            const float t = r.tEnter + float(i) * step_;
            const glm::vec3 p = r.origin + t * r.dir;
            const glm::dvec4 c = sample_(glm::dvec3(p));
            if (c.a <= 0.0) continue;
            const double len = std::min(double(step_), double(r.tExit) - double(t));
            const double a = c.a >= 1.0 ? 1.0 : 1.0 - std::pow(1.0 - std::clamp(c.a, 0.0, 1.0), len);
            const double w = (1.0 - acc.a) * a;
            acc += glm::dvec4(w * glm::dvec3(c), w);
            if (acc.a >= ert_) break;
        }
        return acc;
    }

private:
    SampleColorFn sample_;
    float step_;
    double ert_;
    glm::dvec3 lo_{0.0}, hi_{0.0};
};

using PassMap = std::map<int, std::shared_ptr<const ModePass>>;
PassMap& registered() {
    static PassMap m;
    return m;
}

} // namespace

std::unique_ptr<ModeOracle> makeRaymarchOracle(const Scene& scene, SampleColorFn sample) {
    return std::make_unique<RaymarchOracle>(scene, std::move(sample));
}

const ModePass* basicModePass(RenderMode m);    // BasicPasses.cpp
const ModePass* materialModePass(RenderMode m); // MaterialPasses.cpp

const ModePass* modePass(RenderMode m) {
    const PassMap& r = registered();
    if (auto it = r.find(int(m)); it != r.end()) return it->second.get();
    if (const ModePass* p = basicModePass(m)) return p;
    return materialModePass(m);
}

void registerModePass(RenderMode m, std::shared_ptr<const ModePass> pass) { registered()[int(m)] = std::move(pass); }
void unregisterModePass(RenderMode m) { registered().erase(int(m)); }

} // namespace mvr
