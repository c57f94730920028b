// Adding a mode takes a row of the mode table, a pass (shader + bindings + oracle) and nothing else:
// this test registers a trial mode that exists only in the test binary — its shader is a string
// here, its oracle a lambda — and renders it on both backends against its oracle. It would fail if
// the renderer, the oracle or scene JSON still enumerated the modes themselves.
#include "core/Error.h"
#include "PhantomScene.h"
#include "core/RenderMode.h"
#include "render/FloatImageCompare.h"
#include "render/GlTestContext.h"
#include "render/ModePass.h"
#include "render/ReferenceRenderer.h"
#include "render/Renderer.h"
#include "render/ShaderLibrary.h"

#include <gtest/gtest.h>

#include <map>

using namespace mvr;

namespace {

constexpr RenderMode kTrial = RenderMode(77);

// Colour = the sample's normalised position, faint; masked voxels (channel 0 of the embedding
// volume's weight) do not matter here: the mode reads only the geometry and the step.
constexpr const char* kTrialShader = R"(
#include "common/ray_setup.glsl"
vec4 sampleColor(vec3 p) { return vec4(p / uVolumeSize, 0.08); }
#include "common/raymarch.glsl"
)";

ShaderLibrary trialLibrary() {
    std::map<std::string, std::string, std::less<>> files;
    for (const EmbeddedShader& e : embeddedShaders()) files.emplace(std::string(e.path), std::string(e.source));
    files.emplace("trial/position.frag", kTrialShader);
    return ShaderLibrary(std::move(files));
}

class TrialPass : public ModePass {
public:
    TrialPass() : lib_(trialLibrary()) {}
    std::string fragment(const RenderSettings&) const override { return "trial/position.frag"; }
    const ShaderLibrary& shaders() const override { return lib_; }
    const OccupancyTable* bind(DerivedTables&, const Scene&, TextureBinder&) const override { return nullptr; }
    std::unique_ptr<ModeOracle> oracle(const Scene& s) const override {
        const glm::dvec3 size(s.volume->width(), s.volume->height(), s.volume->depth());
        return makeRaymarchOracle(s, [size](const glm::dvec3& p) { return glm::dvec4(p / size, 0.08); });
    }

private:
    ShaderLibrary lib_;
};

class TrialMode : public test::GlContextTest {
protected:
    void SetUp() override {
        test::GlContextTest::SetUp();
        registerMode({kTrial, "trial-position", "sample position as colour", "A mode only this test knows.",
                      ModeFamily::Basic, kColorTf, false, false, {}});
        registerModePass(kTrial, std::make_shared<TrialPass>());
    }
    void TearDown() override {
        unregisterModePass(kTrial);
        unregisterMode(kTrial);
        test::GlContextTest::TearDown();
    }
};

TEST_P(TrialMode, ARegisteredModeRendersAgainstItsOracle) {
    Scene s = test::phantomScene(20, 3, 1, "trial");
    s.settings.mode = *parseRenderMode("trial-position");
    s.settings.clipMin = {0.1, 0.0, 0.2};
    Camera cam;
    cam.target = glm::dvec3(10.0);
    cam.eye = glm::dvec3(38.0, 26.0, 44.0);
    const int w = 48, h = 40;
    Renderer renderer(context().limits());
    renderer.render(s, cam, w, h);
    const std::vector<float> gl = renderer.readFloat();
    const std::vector<float> cpu = ReferenceRenderer(s).render(cam, w, h);
    const test::FloatDiff d = test::compareFloat(gl, cpu, w, h, 2.0 / 255.0);
    EXPECT_LE(d.fractionOver, 0.001) << "max diff " << d.maxDiff * 255 << "/255";
    EXPECT_LT(d.maxDiff, 2.0 / 255.0);
    // Not vacuous: the image is not the background and varies with position.
    double minR = 1, maxR = 0;
    int drawn = 0;
    for (std::size_t i = 0; i < cpu.size(); i += 4) {
        if (cpu[i + 3] > 0.5 && (cpu[i] > 0.01 || cpu[i + 1] > 0.01 || cpu[i + 2] > 0.01)) ++drawn;
        minR = std::min(minR, double(cpu[i]));
        maxR = std::max(maxR, double(cpu[i]));
    }
    EXPECT_GT(drawn, w * h / 4);
    EXPECT_GT(maxR - minR, 0.1);
    // No table was built: the trial pass binds none.
    for (const auto& [name, builds] : renderer.buildCounts()) EXPECT_EQ(builds, 0) << name;
}

TEST_P(TrialMode, AModeWithoutAPassIsAClearError) {
    unregisterModePass(kTrial);
    Scene s = test::phantomScene(8, 2, 1);
    s.settings.mode = kTrial;
    Renderer renderer(context().limits());
    try {
        renderer.render(s, Camera{}, 8, 8);
        ADD_FAILURE() << "rendered a mode without a pass";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("settings.mode"), std::string::npos) << e.what();
    }
    EXPECT_THROW(ReferenceRenderer{s}, InputError);
}

MVR_INSTANTIATE_FOR_BACKENDS(TrialMode);

} // namespace
