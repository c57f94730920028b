#pragma once
// Everything that changes the per-sample positions of a full-data frame (docs/decisions.md D9;
// the reference plugin's keys missed most of their inputs, D8): the view (camera, size, clip box, step,
// volume extent), the volume and embedding revisions, the index instance, and every parameter of
// search and estimation — with the parameters a backend ignores normalised away, so changing e.g.
// nprobe while searching with hnswlib keeps the cache.
//
// Deliberately not in the key: the transfer function and the mode (positions do not depend on
// them; a TF edit or full ↔ material-full re-composites), threads and memory budget (results do
// not depend on them), skipMasked (air is air either way; it only decides whether air samples are
// searched and discarded), waveErt and retireFactor (they only decide how far rays are resolved —
// see PositionCache)
// and fieldFactor (the field is a separate, camera-independent resource).
#include "core/Embedding.h"
#include "core/RenderSettings.h"
#include "core/Volume.h"
#include "pipeline/ViewSpec.h"

#include <cstdint>
#include <string>

namespace mvr::pipeline {

struct PositionCacheKey {
    ViewSpec view;
    Revision volume = 0, embedding = 0;
    std::uint64_t indexGeneration = 0; // changes whenever the pipeline gets a different index object
    std::uint64_t planId = 0;          // 0 = every ray of the view; else a caller-chosen subset
    FullDataParams search;             // normalised: only the position-relevant fields are kept

    static PositionCacheKey make(const ViewSpec& view, const Volume& v, const Embedding& e, const FullDataParams& p,
                                 std::uint64_t indexGeneration);
    // The position-relevant part of the parameters (everything else reset to the defaults).
    static FullDataParams positionParams(const FullDataParams& p);
    bool operator==(const PositionCacheKey&) const = default;
};

} // namespace mvr::pipeline
