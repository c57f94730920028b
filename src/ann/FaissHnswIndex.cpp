#include "ann/FaissHnswIndex.h"

#include <faiss/IndexHNSW.h>

#include <stdexcept>

namespace mvr::ann {

FaissHnswIndex::FaissHnswIndex(int M, int efConstruction, int efSearch, int buildThreads)
    : FaissIndexBase(buildThreads), M_(M), efConstruction_(efConstruction), efSearch_(efSearch) {
    if (M < 2) throw std::invalid_argument("FaissHnswIndex: M must be ≥ 2");
    if (efConstruction < 1) throw std::invalid_argument("FaissHnswIndex: efConstruction must be ≥ 1");
    if (efSearch < 1) throw std::invalid_argument("FaissHnswIndex: efSearch must be ≥ 1");
}

FaissHnswIndex::~FaissHnswIndex() = default;

std::string FaissHnswIndex::buildParams() const {
    return "M=" + std::to_string(M_) + ";efC=" + std::to_string(efConstruction_);
}

SearchParams FaissHnswIndex::searchParams() const {
    SearchParams p;
    p.ef = efSearch_;
    return p;
}

void FaissHnswIndex::setEfSearch(int ef) {
    if (ef < 1) throw std::invalid_argument("FaissHnswIndex: efSearch must be ≥ 1");
    efSearch_ = ef;
    if (index()) applySearchParams(*index());
}

void FaissHnswIndex::applySearchParams(faiss::Index& index) const {
    dynamic_cast<faiss::IndexHNSW&>(index).hnsw.efSearch = efSearch_;
}

void FaissHnswIndex::checkLoaded(const faiss::Index& index) const {
    const auto* h = dynamic_cast<const faiss::IndexHNSWFlat*>(&index);
    if (!h) throw std::runtime_error("faiss payload is not an IndexHNSWFlat");
    if (h->hnsw.efConstruction != efConstruction_) throw std::runtime_error("faiss HNSW payload has another efConstruction");
}

void FaissHnswIndex::buildImpl(const float* data, std::int64_t n, int d, const ProgressFn& progress) {
    auto index = std::make_unique<faiss::IndexHNSWFlat>(d, M_);
    index->hnsw.efConstruction = efConstruction_;
    index->verbose = false;
    addChunked(*index, data, n, d, progress);
    adopt(std::move(index));
}

std::size_t FaissHnswIndex::implMemoryBytes() const {
    const auto* h = dynamic_cast<const faiss::IndexHNSW*>(index());
    if (!h) return 0;
    return FaissIndexBase::implMemoryBytes() + h->hnsw.neighbors.size() * sizeof(faiss::HNSW::storage_idx_t) +
           h->hnsw.levels.size() * sizeof(int) + h->hnsw.offsets.size() * sizeof(std::size_t);
}

} // namespace mvr::ann
