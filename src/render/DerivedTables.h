#pragma once
// The renderer's derived GPU tables in one place: the passes of every mode update and bind the ones
// they need (each table rebuilds only when its inputs changed), the renderer reports their build
// counts and releases them together. docs/architecture.md describes the cache.
#include "render/MaterialTables.h"
#include "render/ProgramCache.h"
#include "render/VolumeTables.h"

#include <array>
#include <map>
#include <string>

namespace mvr {

struct DerivedTables {
    ColorTfTable colorTf;
    ColorVolumeTable colorVolume;
    EmbeddingVolumeTable embeddingVolume;
    ChannelVolumeTable channelVolume;
    RampTable ramp;
    OccupancyTable occupancyColor;
    OccupancyTable occupancyEmbedding;
    // The two-step material modes' tables.
    MaterialIdImageTable materialIds;
    MaterialVolumeTable materialVolume;
    CleanMaterialVolumeTable cleanMaterialVolume;
    TransitionTable transitions;
    McTriangleTable mcTables;
    SurfaceNetTable surfaceNet;
    // The compiled programs of every mode (fragment passes and full-data compute shaders).
    ProgramCache programs;

    void release() {
        for (GpuTable* t : std::array<GpuTable*, 13>{&colorTf, &colorVolume, &embeddingVolume, &channelVolume, &ramp,
                                                     &occupancyColor, &occupancyEmbedding, &materialIds,
                                                     &materialVolume, &cleanMaterialVolume, &transitions, &mcTables,
                                                     &surfaceNet})
            t->release();
        programs.clear();
    }
    // How often each table was built (names as Renderer::buildCounts reports them).
    std::map<std::string, int> buildCounts() const {
        return {{colorTf.name(), colorTf.builds()},
                {colorVolume.name(), colorVolume.builds()},
                {embeddingVolume.name(), embeddingVolume.builds()},
                {channelVolume.name(), channelVolume.builds()},
                {"occupancy-color", occupancyColor.builds()},
                {"occupancy-embedding", occupancyEmbedding.builds()},
                {"embedding-bounds", occupancyEmbedding.boundsBuilds()},
                {materialIds.name(), materialIds.builds()},
                {materialVolume.name(), materialVolume.builds()},
                {cleanMaterialVolume.name(), cleanMaterialVolume.builds()},
                {transitions.name(), transitions.builds()},
                {mcTables.name(), mcTables.builds()},
                {surfaceNet.name(), surfaceNet.builds()}};
    }
};

} // namespace mvr
