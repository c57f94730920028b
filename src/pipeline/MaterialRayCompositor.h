#pragma once
// `material-full`: the estimated position → material id (nearest texel of the material-ID image,
// air samples → 0) → the two-step material compositing of SPEC §B.3 on a 5-sample window, with
// the reference's bugs fixed (§B.9.1 #11):
//  * window slots m[i−2 … i+2] around the composited centre i; sample 0 only serves as the first
//    "previous" (as in the reference); slot i−2 of the first centre is "none" (never equal to an
//    id); past the last sample the window repeats the last id (the ray is padded by two frozen
//    samples, so the last two samples are composited too — the reference dropped them);
//  * colour = T[prev][cur] (transition image at x = cur, y = prev); prev == cur is interior:
//    α corrected by the segment length; otherwise an interface: full α, once per crossing;
//  * clutter removal (when enabled — in the reference its uniform was never set): a one-sample
//    spike (m[i−2] = m[i−1], m[i+1] = m[i+2], m[i] differs from both) is replaced by the material
//    of the voxel that contains the centre's own position (per-voxel materials, addressed in voxel
//    units), and the replacement is written back so later "previous" comparisons see it;
//  * ERT at ertThreshold; the caller composites the background (degenerate rays included).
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
    void advance(CompositeState& s, const PlannedRay& ray, const glm::vec2* pos, std::int32_t known,
                 bool complete) const override;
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
