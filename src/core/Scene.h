#pragma once
// The Scene: the single source of truth shared by every host (docs/architecture.md).
#include "core/Camera.h"
#include "core/Embedding.h"
#include "core/RenderSettings.h"
#include "core/TransferFunction.h"
#include "core/Volume.h"
#include "core/VolumeRegion.h"

#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

namespace mvr {

struct SceneFiles {
    std::string volume;    // as written in the scene (relative to the scene's folder or absolute)
    std::string mask;      // optional
    std::string embedding;
    bool operator==(const SceneFiles&) const = default;
};

struct Scene {
    static constexpr int kVersion = 1;

    std::string name;
    std::filesystem::path baseDir;     // folder the file paths are relative to
    SceneFiles files;
    VolumeRegion region;                         // the part of the volume file shown (default: all)
    std::shared_ptr<const Volume> volume;        // null until loaded
    std::shared_ptr<const Embedding> embedding;  // null until loaded
    TransferFunction tf;
    std::optional<Camera> camera;                // absent = framing of the volume
    RenderSettings settings;

    std::filesystem::path resolve(const std::string& file) const;
    // The camera to render with: the scene's own, or the default framing of the volume
    // (Camera::framing) for an image of width/height `aspect`.
    Camera effectiveCamera(double aspect = 1.0) const;
    // Everything but the loaded data and baseDir.
    bool sameDescription(const Scene& o) const;
};

// JSON ↔ Scene (no file I/O of data). `source` names the file in errors.
Scene sceneFromJson(const nlohmann::json& j, const std::string& source);
nlohmann::json sceneToJson(const Scene& s);

// Reads the scene file; with loadData also reads volume, mask and embedding and cross-checks them
// (N = W·H·Z, mip_dimension < D). Throws InputError.
Scene loadScene(const std::filesystem::path& file, bool loadData = true);
// Loads volume, mask and embedding of an already parsed scene and cross-checks them
// (checkSceneData). Throws InputError.
void loadSceneData(Scene& s);
// The loaders' cross-check of data and description, for every scene however it was built (a file,
// the phantom, a host's own data): one embedding point per voxel (N = W·H·Z) and settings valid
// for the volume's D (mip_dimension < D). Checks what is loaded (the settings alone without a
// volume). Throws InputError naming `source`.
void checkSceneData(const Scene& s, const std::string& source);
// Writes the scene JSON atomically (data files are not touched).
void saveScene(const Scene& s, const std::filesystem::path& file);

} // namespace mvr
