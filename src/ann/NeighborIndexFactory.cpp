#include "ann/NeighborIndexFactory.h"

#include "ann/ExactIndex.h"
#include "ann/FaissFlatIndex.h"
#include "ann/FaissHnswIndex.h"
#include "ann/FaissIvfIndex.h"
#include "ann/FlannIndex.h"
#include "ann/HnswIndex.h"
#include "ann/KdTreeIndex.h"
#include "core/Error.h"

#include <string>

namespace mvr::ann {

std::unique_ptr<NeighborIndex> makeNeighborIndex(const FullDataParams& p) {
    auto check = [](const char* key, int v, int lo, int hi) {
        if (v < lo || v > hi)
            throw InputError("<settings>", std::string("settings.full_data.") + key,
                             "a value in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", std::to_string(v));
    };
    check("threads", p.threads, 0, 1024);
    std::unique_ptr<NeighborIndex> index;
    switch (p.backend) {
    case AnnBackend::Hnsw:
        check("M", p.M, 2, 128);
        check("ef_construction", p.efConstruction, 1, 4096);
        check("ef", p.ef, 1, 4096);
        index = std::make_unique<HnswIndex>(p.M, p.efConstruction, p.ef, p.threads);
        break;
    case AnnBackend::FaissIvf:
        check("nlist", p.nlist, 1, 1 << 20);
        check("nprobe", p.nprobe, 1, 1 << 20);
        index = std::make_unique<FaissIvfIndex>(p.nlist, p.nprobe, p.threads);
        break;
    case AnnBackend::FaissHnsw:
        check("M", p.M, 2, 128);
        check("ef_construction", p.efConstruction, 1, 4096);
        check("ef", p.ef, 1, 4096);
        index = std::make_unique<FaissHnswIndex>(p.M, p.efConstruction, p.ef, p.threads);
        break;
    case AnnBackend::FaissFlat:
        index = std::make_unique<FaissFlatIndex>(p.threads);
        break;
    case AnnBackend::Flann:
        check("flann_trees", p.flannTrees, 1, 64);
        check("flann_checks", p.flannChecks, 1, 1 << 20);
        index = std::make_unique<FlannIndex>(p.flannTrees, p.flannChecks);
        break;
    case AnnBackend::Exact:
        index = std::make_unique<ExactIndex>();
        break;
    case AnnBackend::KdTree:
        index = std::make_unique<KdTreeIndex>();
        break;
    }
    if (!index)
        throw InputError("<settings>", "settings.full_data.backend", "a known backend", std::to_string(int(p.backend)));
    return index;
}

} // namespace mvr::ann
