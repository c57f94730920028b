#include "core/RenderMode.h"

#include <algorithm>
#include <stdexcept>

namespace mvr {

namespace {

std::vector<ModeInfo> builtInModes() {
    const std::uint32_t material = kMaterialIds | kMaterialVolume | kTransitions;
    return {
        {RenderMode::NN, "nn", "nearest voxel, colour TF",
         "Each sample takes the pre-classified colour of the voxel that contains it.", ModeFamily::Basic,
         kColorTf | kColorVolume, true, false, {"empty_space_skipping"}},
        {RenderMode::Preclass, "preclass", "interpolated TF colours",
         "Voxels are classified first; samples interpolate their premultiplied colours trilinearly.",
         ModeFamily::Basic, kColorTf | kColorVolume, true, false, {"empty_space_skipping"}},
        {RenderMode::Embedded, "embedded", "interpolated 2-D positions",
         "Samples interpolate the voxels' embedding positions and look the colour up in the TF.",
         ModeFamily::Basic, kColorTf | kEmbeddingVolume, true, false, {"empty_space_skipping"}},
        {RenderMode::Full, "full", "full-data search",
         "Samples interpolate the D-dim data; its nearest voxels give the embedding position.",
         ModeFamily::FullData, kColorTf | kNeighborIndex | kDataAtlas, false, false, {"full_data"}},
        {RenderMode::MaterialNN, "material-nn", "voxel DDA, materials",
         "Rays step voxel by voxel; material changes composite the transition matrix.", ModeFamily::TwoStep,
         material, false, true, {"shading", "clutter_removal"}},
        {RenderMode::MaterialMC, "material-mc", "marching-cubes surfaces",
         "Material interfaces are marching-cubes surfaces intersected inside each cell.", ModeFamily::TwoStep,
         material | kCleanMaterialVolume | kMcTables, false, true, {"shading", "clutter_removal"}},
        {RenderMode::MaterialSurfaceNets, "material-surfacenets", "SurfaceNets surfaces",
         "A multi-material SurfaceNets surface, extracted once per material assignment, is intersected in the "
         "cubes that hold a vertex.",
         ModeFamily::TwoStep, material | kCleanMaterialVolume | kSurfaceNet, false, true,
         {"shading", "clutter_removal", "surfacenets_smoothing"}},
        {RenderMode::MaterialEmbedded, "material-embedded", "2-D positions → materials",
         "Samples interpolate embedding positions and take the material of the region they fall in.",
         ModeFamily::TwoStep, material | kEmbeddingVolume, false, true, {"shading", "clutter_removal"}},
        {RenderMode::MaterialFull, "material-full", "full data → materials",
         "The full-data positions classified by the material regions, composited with the matrix.",
         ModeFamily::FullData, material | kNeighborIndex | kDataAtlas, false, false,
         {"clutter_removal", "full_data"}},
        {RenderMode::MIP, "mip", "maximum of one dimension",
         "Maximum intensity projection of one data dimension, normalised by its unmasked range.",
         ModeFamily::Mip, kChannelVolume, false, false, {"mip_dimension"}},
    };
}

std::vector<ModeInfo>& table() {
    static std::vector<ModeInfo> t = builtInModes();
    return t;
}

// Built-in rows come first; registered ones after them.
std::size_t builtInCount() {
    static const std::size_t n = builtInModes().size();
    return n;
}

const std::string_view kResourceNames[] = {"color-tf",    "color-volume",          "embedding-volume",
                                           "channel-volume", "material-ids",       "material-volume",
                                           "clean-material-volume", "transitions", "mc-tables",
                                           "neighbor-index", "data-atlas", "surface-net"};

} // namespace

std::string_view modeFamilyName(ModeFamily f) {
    switch (f) {
    case ModeFamily::Basic: return "basic";
    case ModeFamily::TwoStep: return "two-step";
    case ModeFamily::FullData: return "full-data";
    case ModeFamily::Mip: return "mip";
    }
    return "?";
}

std::vector<std::string_view> modeResourceNames(std::uint32_t set) {
    std::vector<std::string_view> out;
    for (std::size_t i = 0; i < std::size(kResourceNames); ++i)
        if (set & (1u << i)) out.push_back(kResourceNames[i]);
    return out;
}

bool isCommonSetting(std::string_view key) {
    return key == "mode" || key == "step_size" || key == "clip_min" || key == "clip_max" || key == "ert_threshold" ||
           key == "background" || key == "show_axes" || key == "show_bbox";
}

bool ModeInfo::reads(std::string_view key) const {
    if (isCommonSetting(key)) return true;
    for (std::string_view s : settings) {
        if (s == key) return true;
        if (key.size() > s.size() && key.substr(0, s.size()) == s && key[s.size()] == '.') return true;
    }
    return false;
}

std::span<const ModeInfo> modeTable() { return table(); }

const ModeInfo& modeInfo(RenderMode m) {
    for (const ModeInfo& i : table())
        if (i.mode == m) return i;
    throw std::invalid_argument("no render mode with value " + std::to_string(int(m)));
}

void registerMode(ModeInfo info) {
    for (const ModeInfo& i : table())
        if (i.mode == info.mode || i.name == info.name)
            throw std::invalid_argument("render mode '" + std::string(info.name) + "' is already registered");
    table().push_back(std::move(info));
}

void unregisterMode(RenderMode m) {
    auto& t = table();
    for (std::size_t i = builtInCount(); i < t.size(); ++i)
        if (t[i].mode == m) {
            t.erase(t.begin() + std::ptrdiff_t(i));
            return;
        }
}

std::string_view renderModeName(RenderMode m) { return modeInfo(m).name; }

std::optional<RenderMode> parseRenderMode(std::string_view s) {
    for (const ModeInfo& i : table())
        if (i.name == s) return i.mode;
    return std::nullopt;
}

std::string renderModeChoices(std::string_view separator) {
    std::string out;
    for (const ModeInfo& i : table()) {
        if (!out.empty()) out += separator;
        out += i.name;
    }
    return out;
}

std::string renderModeList(ModeFamily f, std::string_view separator) {
    std::string out;
    for (const ModeInfo& i : table()) {
        if (i.family != f) continue;
        if (!out.empty()) out += separator;
        out += i.name;
    }
    return out;
}

std::string modeMarkdownTable() {
    auto join = [](const std::vector<std::string_view>& v) {
        std::string out;
        for (std::string_view x : v) out += (out.empty() ? "`" : ", `") + std::string(x) + "`";
        return out.empty() ? std::string("—") : out;
    };
    std::string out = "| mode | family | shows | derived resources | reads besides the common settings |\n"
                      "|---|---|---|---|---|\n";
    for (const ModeInfo& i : table()) {
        std::vector<std::string_view> reads = i.settings;
        out += "| `" + std::string(i.name) + "` | " + std::string(modeFamilyName(i.family)) + " | " +
               std::string(i.label) + ": " + std::string(i.help) + " | " + join(modeResourceNames(i.resources)) +
               " | " + join(reads) + " |\n";
    }
    return out;
}

bool isMaterialMode(RenderMode m) { return (modeInfo(m).resources & kTransitions) != 0; }
bool isTwoStepMaterialMode(RenderMode m) { return modeInfo(m).family == ModeFamily::TwoStep; }
bool isFullDataMode(RenderMode m) { return modeInfo(m).family == ModeFamily::FullData; }
bool modeUsesShading(RenderMode m) { return modeInfo(m).shading; }
bool modeHasEmptySpaceSkipping(RenderMode m) { return modeInfo(m).emptySpaceSkipping; }

} // namespace mvr
