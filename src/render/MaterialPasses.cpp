// The passes of the two-step material modes (material-nn, material-embedded, material-mc,
// material-surfacenets): their shaders and tables; the oracle of all four is MaterialReference.
#include "render/MaterialReference.h"
#include "render/ModePass.h"

namespace mvr {

namespace {

class MaterialPass : public ModePass {
public:
    std::string fragment(const RenderSettings& s) const override {
        switch (s.mode) {
        case RenderMode::MaterialNN: return "modes/material_nn.frag";
        case RenderMode::MaterialEmbedded:
            // The refinement code is compiled only where it is used (material_embedded.frag).
            return s.shading ? "modes/material_embedded_shaded.frag" : "modes/material_embedded.frag";
        case RenderMode::MaterialSurfaceNets: return "modes/material_surfacenets.frag";
        default: return "modes/material_mc.frag";
        }
    }
    const OccupancyTable* bind(DerivedTables& t, const Scene& s, TextureBinder& b) const override {
        const RenderSettings& rs = s.settings;
        t.materialIds.update(s.tf);
        t.materialVolume.update(*s.volume, *s.embedding, t.materialIds);
        t.transitions.update(s.tf);
        const gl::Texture* materials = &t.materialVolume.texture();
        const bool voxelSurface = rs.mode == RenderMode::MaterialMC || rs.mode == RenderMode::MaterialSurfaceNets;
        if (voxelSurface && rs.clutterRemoval) {
            t.cleanMaterialVolume.update(*s.volume, t.materialVolume);
            materials = &t.cleanMaterialVolume.texture();
        }
        b.bind("uMaterialVolume", *materials);
        b.bind("uTransitions", t.transitions.texture());
        b.program().setUniform("uShading", rs.shading);
        b.program().setUniform("uClutterRemoval", rs.clutterRemoval);
        if (rs.mode == RenderMode::MaterialEmbedded) {
            t.embeddingVolume.update(*s.volume, *s.embedding);
            b.bind("uEmbeddingVolume", t.embeddingVolume.texture());
            b.bind("uMaterialIds", t.materialIds.texture());
        }
        if (rs.mode == RenderMode::MaterialMC) {
            t.mcTables.update();
            b.bind("uMcTriTable", t.mcTables.texture());
        }
        if (rs.mode == RenderMode::MaterialSurfaceNets) {
            t.surfaceNet.update(*s.volume, t.materialVolume, rs.clutterRemoval, rs.surfaceNetsSmoothing);
            b.bind("uSnVertices", t.surfaceNet.texture());
            b.bind("uSnNormals", t.surfaceNet.normals());
        }
        return nullptr;
    }
    std::unique_ptr<ModeOracle> oracle(const Scene& s) const override {
        return std::make_unique<MaterialReference>(s);
    }
};

} // namespace

const ModePass* materialModePass(RenderMode m) {
    static const MaterialPass pass;
    return isTwoStepMaterialMode(m) ? &pass : nullptr;
}

} // namespace mvr
