#pragma once
// Search-time knobs. They change speed and recall but not the built index, so they are not part
// of the cache key and can be changed on a loaded index (hnswlib does not even store `ef`).
#include "core/RenderSettings.h"

namespace mvr::ann {

struct SearchParams {
    int ef = 32;      // hnsw, faiss-hnsw: candidate list size (at least k is used)
    int nprobe = 32;  // faiss-ivf: inverted lists visited per query (clamped to nlist)
    int checks = 128; // flann: leaves visited per query
    bool librarySearch = false; // hnsw: hnswlib's own searchKnn (same results, slower)

    static SearchParams from(const FullDataParams& p) {
        return SearchParams{p.ef, p.nprobe, p.flannChecks, p.librarySearch};
    }
    bool operator==(const SearchParams&) const = default;
};

} // namespace mvr::ann
