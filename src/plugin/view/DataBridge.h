#pragma once
// ManiVault Points datasets → mvr's Volume and Embedding (the only place that reads them).
// Volume: a full Points dataset, N × D, one point per voxel, x fastest; the grid is the integer
// properties xDim/yDim/zDim (VolumeViewerPlugin's convention) or, without them, `fallbackGrid`.
// Embedding: a 2-D Points dataset whose point i belongs to voxel getGlobalIndices()[i] of the
// volume — typically the t-SNE/UMAP output, derived from the volume or from a subset of it; a
// non-derived one must have one point per voxel. Voxels no embedding point maps to are background
// (masked). Every refusal throws mvr::InputError with a message for the user.
#include "core/Embedding.h"
#include "core/Volume.h"

#include <Dataset.h>
#include <PointData/PointData.h>

#include <memory>

namespace mvr::mvplugin {

struct BridgedData {
    std::shared_ptr<const Volume> volume;
    std::shared_ptr<const Embedding> embedding;
    std::int64_t embeddedVoxels = 0; // voxels an embedding point maps to (the rest are masked)
};

// The grid of a volume dataset from its xDim/yDim/zDim properties; all zero when it has none.
VolumeSize datasetGrid(const mv::Dataset<Points>& volume);

BridgedData bridgeDatasets(const mv::Dataset<Points>& volume, const mv::Dataset<Points>& embedding,
                           VolumeSize fallbackGrid);

} // namespace mvr::mvplugin
