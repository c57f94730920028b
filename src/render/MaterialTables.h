#pragma once
// GPU tables of the two-step material modes (docs/decisions.md K4, D5). Like VolumeTables, each table
// rebuilds only when its inputs changed:
//  * a transition-matrix colour edit re-uploads only the transition texture;
//  * a region geometry edit rebuilds the material-ID image and the material volume(s), never the
//    embedding volume (that table depends on volume and embedding only);
//  * the marching-cubes triangle table is uploaded once.
#include "core/Scene.h"
#include "core/TfTextures.h"
#include "core/derived/SurfaceNets.h"
#include "render/GpuTable.h"

#include <cstdint>
#include <vector>

namespace mvr {

// The 1024² material-ID image (R8UI, NEAREST) of the TF's regions; keeps the CPU image for the
// material volume derived from it.
class MaterialIdImageTable : public GpuTable {
public:
    MaterialIdImageTable() : GpuTable("material-ids") {}
    void update(const TransferFunction& tf);
    const MaterialIdImage& image() const { return image_; }
    Revision revision() const { return revision_; }
private:
    MaterialIdImage image_;
    Revision revision_ = 0;
};

// Per-voxel material IDs (R8UI 3-D, NEAREST): the material-ID texel at each voxel's embedding
// position, masked voxels air (materialVolume()).
class MaterialVolumeTable : public GpuTable {
public:
    MaterialVolumeTable() : GpuTable("material-volume") {}
    void update(const Volume& v, const Embedding& e, const MaterialIdImageTable& ids);
    const std::vector<std::uint8_t>& data() const { return data_; }
    Revision revision() const { return revision_; }
private:
    std::vector<std::uint8_t> data_;
    Revision revision_ = 0;
};

// The material volume with isolated voxels replaced (removeIsolatedVoxels): material-mc's clutter
// removal. Built only when that mode renders with clutter removal on.
class CleanMaterialVolumeTable : public GpuTable {
public:
    CleanMaterialVolumeTable() : GpuTable("material-volume-clean") {}
    void update(const Volume& v, const MaterialVolumeTable& raw);
};

// The 256² transition image (RGBA32F, NEAREST, read with texelFetch): texel (to, from) = T[from][to].
// Keeps the CPU image for the full-data compositor (pipeline/MaterialRayCompositor).
class TransitionTable : public GpuTable {
public:
    TransitionTable() : GpuTable("transitions") {}
    void update(const TransferFunction& tf);
    const TransitionImage& image() const { return image_; }
    Revision revision() const { return revision_; }
private:
    TransitionImage image_;
    Revision revision_ = 0;
};

// material-surfacenets' surface (core/derived/SurfaceNets): two (W+1)×(H+1)×(D+1) textures, NEAREST,
// read with texelFetch — texture(): RGBA32F vertex xyz + 12-bit edge pattern, normals(): RGBA16F
// vertex normal. Built from the material volume (clutter-cleaned with clutter removal on), so only
// a change of the material assignment, of clutter removal or of the smoothing count rebuilds it.
// Throws InputError for a volume whose textures exceed GL_MAX_3D_TEXTURE_SIZE or
// kSurfaceNetMaxBytes.
class SurfaceNetTable : public GpuTable {
public:
    SurfaceNetTable() : GpuTable("surface-net") {}
    void update(const Volume& v, const MaterialVolumeTable& raw, bool clutterRemoval, int smoothing);
    void release() override;
    const gl::Texture& normals() const { return normals_; }
    // Of the last build (the CPU arrays are dropped once uploaded).
    std::int64_t surfaceCubes() const { return surfaceCubes_; }
    std::int64_t gpuBytes() const { return gpuBytes_; }
    double lastExtractionSeconds() const { return seconds_; }
private:
    gl::Texture normals_;
    std::int64_t surfaceCubes_ = 0, gpuBytes_ = 0;
    double seconds_ = 0.0;
};

// The marching-cubes triangle table as a 16×256 R8I texture (row = case, −1 terminated).
class McTriangleTable : public GpuTable {
public:
    McTriangleTable() : GpuTable("mc-tables") {}
    void update();
};

} // namespace mvr
