#pragma once
// The mode table: one row per render mode, the single place that says what a mode is called, what
// it shows, which family of passes draws it, which derived resources it needs and which settings
// it reads. Every list of modes (CLI choices and defaults, error texts, the settings panel's labels
// and enabling rules, the docs' table) is derived from it. docs/architecture.md explains the table;
// src/render/README.md says which files a new mode touches.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mvr {

// The built-in modes. The enumerators are the modes' identities in code; their names, order and
// properties live in the table (modeTable()). A value outside this list is valid when a row was
// registered for it (registerMode, used by tests to add a trial mode).
enum class RenderMode : int { NN, Preclass, Embedded, Full, MaterialNN, MaterialMC, MaterialEmbedded, MaterialFull, MIP,
                             MaterialSurfaceNets };

// How a mode is drawn: one fragment pass with a basic (colour) TF, one fragment pass with the
// two-step material TF, the full-data pipeline (CPU search, GPU composite), or a maximum
// intensity projection of one dimension (a fragment pass without a TF).
enum class ModeFamily { Basic, TwoStep, FullData, Mip };
std::string_view modeFamilyName(ModeFamily f); // "basic", "two-step", "full-data", "mip"

// The derived resources a mode's pass builds (on demand, cached by input version). A bit set.
enum ModeResource : std::uint32_t {
    kColorTf = 1u << 0,            // 2-D colour TF table (512×512, kColorTfSize)
    kColorVolume = 1u << 1,        // per-voxel premultiplied colour
    kEmbeddingVolume = 1u << 2,    // per-voxel (u·o, v·o, o)
    kChannelVolume = 1u << 3,      // one dimension (x·o, o)
    kMaterialIds = 1u << 4,        // 2-D material-ID image
    kMaterialVolume = 1u << 5,     // per-voxel material ID
    kCleanMaterialVolume = 1u << 6,// material IDs after the clutter rule
    kTransitions = 1u << 7,        // material-transition matrix
    kMcTables = 1u << 8,           // marching-cubes triangle table
    kNeighborIndex = 1u << 9,      // ANN index of the D-dim data (full-data modes)
    kDataAtlas = 1u << 10,         // the D-dim data on the GPU (full-data sample collection)
    kSurfaceNet = 1u << 11,        // SurfaceNets vertices, edge patterns and normals (core/derived/SurfaceNets)
};
std::vector<std::string_view> modeResourceNames(std::uint32_t set); // in bit order, e.g. "color-tf"

struct ModeInfo {
    RenderMode mode;
    std::string_view name;  // the scene/CLI name: "nn"
    std::string_view label; // what a menu shows: "nearest voxel, colour TF"
    std::string_view help;  // one sentence for tooltips and docs
    ModeFamily family;
    std::uint32_t resources; // ModeResource bits
    bool emptySpaceSkipping; // brick occupancy skipping applies
    bool shading;            // surface shading applies
    // Setting keys of the schema this mode reads beyond those every mode reads (step size, clip
    // box, ERT threshold, background); "full_data" stands for every key under it.
    std::vector<std::string_view> settings;

    bool reads(std::string_view settingKey) const; // a common key, one of `settings`, or under one
};

// Every mode, built-in ones first in the order menus show them, then registered ones.
std::span<const ModeInfo> modeTable();
// Throws std::invalid_argument for a mode without a row.
const ModeInfo& modeInfo(RenderMode m);
// For tests and extensions: adds a row (its name and value must be new). Not thread-safe: call
// before any renderer or host reads the table.
void registerMode(ModeInfo info);
// Removes a registered row again (built-in rows cannot be removed).
void unregisterMode(RenderMode m);

// Keys every mode reads.
bool isCommonSetting(std::string_view key);

std::string_view renderModeName(RenderMode m);
std::optional<RenderMode> parseRenderMode(std::string_view s);
std::string renderModeChoices(std::string_view separator = "|"); // "nn|preclass|…" for messages
// Modes of one family, in table order, joined for messages ("nn, preclass, embedded").
std::string renderModeList(ModeFamily f, std::string_view separator = ", ");

// The Markdown table of docs/scene-format.md (mode, family, what it shows, resources, settings).
std::string modeMarkdownTable();

// Family predicates, read from the table.
bool isMaterialMode(RenderMode m);        // two-step and material-full: the material TF
bool isTwoStepMaterialMode(RenderMode m); // the fragment-pass material modes
bool isFullDataMode(RenderMode m);
bool modeUsesShading(RenderMode m);
bool modeHasEmptySpaceSkipping(RenderMode m);

} // namespace mvr
