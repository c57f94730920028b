#pragma once
// The loader's reading step: only mvr's own readers (src/core/io, loadScene), no ManiVault. Every
// file is read and cross-checked before the loader creates a single dataset, so a bad file leaves
// nothing behind. Throws mvr::InputError (its text is what the user sees).
#include "core/Embedding.h"
#include "core/Scene.h"
#include "core/Volume.h"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace mvr::mvplugin {

struct LoadedFiles {
    std::shared_ptr<const Volume> volume;       // always set; holds the mask (Volume::mask), if any
    std::shared_ptr<const Embedding> embedding; // null: no embedding file
    std::optional<Scene> scene;                 // set when read from a scene file
    std::string volumeName, embeddingName;      // dataset names (file names)

    // The voxels the mask keeps, ascending (only asked for when masks()).
    std::vector<std::uint32_t> keptVoxels() const;
    bool masks() const { return volume->maskedCount() > 0; } // the mask masks at least one voxel
};

// A volume file (.nii/.nii.gz, .nrrd/.nhdr, .raw/.bin + "<file>.json") with, optionally, an
// embedding file (.npy/.csv/.f32, one point per voxel) and a mask (.npy or a D = 1 volume).
LoadedFiles readVolumeFiles(const std::filesystem::path& volume, const std::filesystem::path& embedding,
                            const std::filesystem::path& mask);
// An mvr scene file (scene.json) with its volume, mask and embedding.
LoadedFiles readSceneFiles(const std::filesystem::path& scene);

// Whether the loader treats `file` as a scene (a .json file) rather than a volume.
bool isSceneFile(const std::filesystem::path& file);

} // namespace mvr::mvplugin
