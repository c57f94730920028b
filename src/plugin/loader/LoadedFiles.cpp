#include "LoadedFiles.h"

#include "core/Error.h"
#include "core/io/EmbeddingIO.h"
#include "core/io/VolumeIO.h"

#include <algorithm>
#include <cctype>

namespace mvr::mvplugin {

std::vector<std::uint32_t> LoadedFiles::keptVoxels() const {
    const std::int64_t n = volume->voxelCount();
    std::vector<std::uint32_t> kept;
    kept.reserve(std::size_t(n - volume->maskedCount()));
    for (std::int64_t v = 0; v < n; ++v)
        if (!volume->masked(v)) kept.push_back(std::uint32_t(v));
    return kept;
}

namespace {

// A mask that keeps no voxel would make an empty subset: refuse it like any other bad input.
void checkMaskKeepsSomething(const Volume& v, const std::string& source) {
    if (v.hasMask() && v.maskedCount() == v.voxelCount())
        throw InputError(source, "mask", "at least one unmasked (zero) voxel", "every voxel masked");
}

} // namespace

LoadedFiles readVolumeFiles(const std::filesystem::path& volume, const std::filesystem::path& embedding,
                            const std::filesystem::path& mask) {
    LoadedFiles f;
    auto vol = std::make_shared<Volume>(io::readVolume(volume));
    f.volumeName = volume.filename().string();
    if (!mask.empty()) {
        vol->setMask(io::readMask(mask, vol->size()), mask.string());
        checkMaskKeepsSomething(*vol, mask.string());
    }
    if (!embedding.empty()) {
        f.embedding = std::make_shared<Embedding>(io::readEmbedding(embedding, vol->voxelCount()));
        f.embeddingName = embedding.filename().string();
    }
    f.volume = std::move(vol);
    return f;
}

LoadedFiles readSceneFiles(const std::filesystem::path& scene) {
    LoadedFiles f;
    Scene s = loadScene(scene, true); // reads and cross-checks volume, mask, embedding
    f.volume = s.volume;
    checkMaskKeepsSomething(*s.volume, scene.string());
    f.embedding = s.embedding;
    f.volumeName = s.name.empty() ? std::filesystem::path(s.files.volume).filename().string() : s.name;
    f.embeddingName = std::filesystem::path(s.files.embedding).filename().string();
    f.scene = std::move(s);
    return f;
}

bool isSceneFile(const std::filesystem::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext == ".json";
}

} // namespace mvr::mvplugin
