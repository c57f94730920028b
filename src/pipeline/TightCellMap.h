#pragma once
// Which dual cells (see Footprint) are "tight": the cell's unmasked corner voxels (at least one)
// lie in one tight cluster both in data space (every such corner within dataEps · spread of their
// mean, spread = √(Σ_d var_d) over the unmasked voxels, so the threshold is scale-free) and in the
// embedding (every such corner within embeddingEps of their mean, normalised units). A sample in a
// tight cell gets the o-weighted trilinear interpolation of its unmasked corners' normalised
// embedding positions — the `embedded` mode's answer — instead of a neighbour search: when the
// corners agree in data and embedding, the search could only return a point of the same cluster.
// Masked corners do not break tightness: the sample's own data is the o-weighted mean of the
// unmasked corners too (SampleCollector), so the silhouette of a masked volume stays cheap.
//
// A derived resource: built once per (volume, embedding, eps) and shared by every frame.
#include "core/Embedding.h"
#include "core/Revision.h"
#include "core/Volume.h"

#include <cstdint>
#include <vector>

namespace mvr::pipeline {

class TightCellMap {
public:
    struct Key {
        Revision volume = 0, embedding = 0;
        double dataEps = 0, embeddingEps = 0;
        bool operator==(const Key&) const = default;
    };

    TightCellMap() = default;
    TightCellMap(const Volume& v, const Embedding& e, double dataEps, double embeddingEps, int threads = 0);

    bool tight(std::int64_t cell) const { return (bits_[std::size_t(cell >> 6)] >> (cell & 63)) & 1u; }
    // Tight and none of its eight corners masked: every sample in it has weight o = 1, so the
    // collector and the resolver need no mask lookups there (most tight cells of any volume).
    bool tightUnmasked(std::int64_t cell) const { return (full_[std::size_t(cell >> 6)] >> (cell & 63)) & 1u; }
    std::int64_t cells() const { return cells_; }
    std::int64_t tightCount() const { return tightCount_; }
    double spread() const { return spread_; } // data spread used for the threshold
    const Key& key() const { return key_; }

    // √(Σ_d var_d) over the unmasked voxels (0 for none).
    static double dataSpread(const Volume& v);

private:
    Key key_;
    std::vector<std::uint64_t> bits_, full_;
    std::int64_t cells_ = 0, tightCount_ = 0;
    double spread_ = 0;
};

} // namespace mvr::pipeline
