#pragma once
// `material-full`: the estimated position → material id (nearest texel of the material-ID image,
// air samples → 0) → the two-step material compositing (docs/decisions.md K4), with exactly the semantics
// of the other material modes (shaders/common/two_step.glsl, used by material-embedded; this is
// its CPU mirror for the full-data pipeline, which cannot depend on src/render):
//  * the ray's current material starts as air (0) when it enters the clip box through a face,
//    as its first sample's material when it starts inside (camera inside the box);
//  * every sample c is one piece of length min(Δ, tExit − t_c): a material different from the
//    current one first composites the interface T[cur][new] once at full α, then the piece
//    composites the interior T[m][m] with α' = 1 − (1 − α)^len — interiors whatever the
//    interface α. No shading (the reference's material-full had none);
//  * clutter removal (docs/decisions.md D14: the reference never enabled it in material-full) uses
//    the 5-sample spike rule on the window m[c−2 … c+2] (the two slots before the first sample
//    hold the outside material, indices past the end repeat the last sample) and replaces a spike
//    by the material of the voxel containing the sample (per-voxel materials in voxel units — the
//    reference used unnormalised texture coordinates); the replacement is written back so the
//    following windows see it;
//  * ERT once α ≥ ertThreshold; the caller composites the background (degenerate rays too).
#include "core/TfTextures.h"
#include "core/Volume.h"
#include "pipeline/RayCompositor.h"

#include <cstdint>
#include <vector>

namespace mvr::pipeline {

class MaterialRayCompositor final : public RayCompositor {
public:
    // All references must outlive the compositor. `voxelMaterials`: one id per voxel
    // (core materialVolume), used only with clutter removal.
    MaterialRayCompositor(const MaterialIdImage& ids, const TransitionImage& transitions,
                          const std::vector<std::uint8_t>& voxelMaterials, VolumeSize size, bool clutterRemoval,
                          double step, double ertThreshold)
        : RayCompositor(step, ertThreshold), ids_(ids), transitions_(transitions), voxelMaterials_(voxelMaterials),
          size_(size), clutter_(clutterRemoval) {}
    void advanceTo(CompositeState& s, const PlannedRay& ray, const glm::vec2* pos, std::int32_t known,
                   bool complete, double ert) const override;
    int materialAt(const glm::vec2& p) const;

private:
    int voxelMaterialAt(const glm::dvec3& p) const;
    const MaterialIdImage& ids_;
    const TransitionImage& transitions_;
    const std::vector<std::uint8_t>& voxelMaterials_;
    VolumeSize size_;
    bool clutter_;
};

} // namespace mvr::pipeline
