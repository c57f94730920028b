#pragma once
// Which dual cells (see Footprint) are "tight": all eight corner voxels unmasked and lying in one
// tight cluster both in data space (every corner within dataEps · spread of the corners' mean,
// spread = √(Σ_d var_d) over the unmasked voxels, so the threshold is scale-free) and in the
// embedding (every corner within embeddingEps of the corners' mean, normalised units). A sample in
// a tight cell gets the trilinear interpolation of its corners' normalised embedding positions —
// the `embedded` mode's answer — instead of a neighbour search: when the corners agree in data and
// embedding, the search could only return a point of the same cluster.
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
    std::int64_t cells() const { return cells_; }
    std::int64_t tightCount() const { return tightCount_; }
    double spread() const { return spread_; } // data spread used for the threshold
    const Key& key() const { return key_; }

    // √(Σ_d var_d) over the unmasked voxels (0 for none).
    static double dataSpread(const Volume& v);

private:
    Key key_;
    std::vector<std::uint64_t> bits_;
    std::int64_t cells_ = 0, tightCount_ = 0;
    double spread_ = 0;
};

} // namespace mvr::pipeline
