// Renderer: the two-step material modes (material-nn, material-embedded, material-mc). Kept in
// its own file so the basic-mode code in Renderer.cpp stays as it is; the tables live in
// MaterialTables, the oracle in MaterialReference.
#include "render/MaterialReference.h"
#include "render/Renderer.h"

#include "core/Error.h"

#include <algorithm>
#include <chrono>

namespace mvr {

namespace {
const char* materialFragment(RenderMode m, bool shading) {
    switch (m) {
    case RenderMode::MaterialNN: return "modes/material_nn.frag";
    case RenderMode::MaterialEmbedded:
        // The refinement code is compiled only where it is used (material_embedded.frag).
        return shading ? "modes/material_embedded_shaded.frag" : "modes/material_embedded.frag";
    case RenderMode::MaterialMC: return "modes/material_mc.frag";
    default: return nullptr;
    }
}
} // namespace

FrameStats Renderer::renderMaterial(const Scene& scene, const Camera& camera, int width, int height) {
    const std::string name = scene.name.empty() ? "<scene>" : scene.name;
    if (!scene.volume || !scene.embedding) throw InputError(name, "volume/embedding", "loaded scene data");
    const RenderSettings& rs = scene.settings;
    const char* frag = materialFragment(rs.mode, rs.shading);
    if (!frag)
        throw InputError(name, "settings.mode", "material-nn, material-embedded or material-mc",
                         std::string(renderModeName(rs.mode)));
    validateFrame(scene, camera);
    const Volume& vol = *scene.volume;
    const Embedding& emb = *scene.embedding;

    const auto t0 = std::chrono::steady_clock::now();
    prepareTarget(width, height);
    const gl::Program& p = program(frag);
    setCommonUniforms(p, scene, camera, width, height);
    materialIds_.update(scene.tf);
    materialVolume_.update(vol, emb, materialIds_);
    transitions_.update(scene.tf);
    const gl::Texture* materials = &materialVolume_.texture();
    if (rs.mode == RenderMode::MaterialMC && rs.clutterRemoval) {
        cleanMaterialVolume_.update(vol, materialVolume_);
        materials = &cleanMaterialVolume_.texture();
    }
    materials->bind(0);
    transitions_.texture().bind(1);
    p.setUniform("uMaterialVolume", 0);
    p.setUniform("uTransitions", 1);
    p.setUniform("uShading", rs.shading);
    p.setUniform("uClutterRemoval", rs.clutterRemoval);
    if (rs.mode == RenderMode::MaterialEmbedded) {
        embeddingVolume_.update(vol, emb);
        embeddingVolume_.texture().bind(2);
        materialIds_.texture().bind(3);
        p.setUniform("uEmbeddingVolume", 2);
        p.setUniform("uMaterialIds", 3);
    }
    if (rs.mode == RenderMode::MaterialMC) {
        mcTables_.update();
        mcTables_.texture().bind(4);
        p.setUniform("uMcTriTable", 4);
    }
    const double prepare = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    FrameStats st = draw(p);
    st.cpuPrepareMs = prepare;
    return st;
}

} // namespace mvr
