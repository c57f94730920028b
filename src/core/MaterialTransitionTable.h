#pragma once
// The (M+1)×(M+1) material-transition matrix of the two-step TF (docs/decisions.md K4):
// row = from (previous) material, column = to (current) material; index 0 = air.
// Diagonal cells are interior colours (per unit length, opacity-corrected), off-diagonal cells
// are interface colours (once per crossing). New cells are transparent grey (50,50,50,0)/255.
#include "core/Color.h"

#include <vector>

namespace mvr {

class MaterialTransitionTable {
public:
    static constexpr int kMaxMaterials = 255; // IDs 1..255, 0 = air
    static constexpr Rgba kDefaultCell{50.f / 255.f, 50.f / 255.f, 50.f / 255.f, 0.f};

    MaterialTransitionTable() = default; // air only: 1×1
    // All cells default; throws std::invalid_argument unless 0 ≤ materials ≤ kMaxMaterials.
    explicit MaterialTransitionTable(int materials);

    int materials() const { return materials_; } // M (without air)
    int order() const { return materials_ + 1; }  // M + 1
    // Both throw std::out_of_range outside 0..M; set throws std::invalid_argument for a colour
    // channel that is not finite or outside [0,1].
    const Rgba& at(int from, int to) const;
    void set(int from, int to, const Rgba& c);

    // Appends material M+1 with transparent default cells in its row and column
    // (std::length_error past kMaxMaterials).
    void addMaterial();
    // Removes material `id` (1..M): its row and column go; later materials shift down by one,
    // keeping their cells (docs/decisions.md D5; the reference only truncated rows).
    // Throws std::out_of_range for an id outside 1..M.
    void removeMaterial(int id);

    bool operator==(const MaterialTransitionTable&) const = default;

private:
    int materials_ = 0;
    std::vector<Rgba> cells_ = std::vector<Rgba>(1, kDefaultCell); // row-major, order()²
};

} // namespace mvr
