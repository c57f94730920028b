#include "ann/FaissFlatIndex.h"

#include <faiss/IndexFlat.h>

#include <stdexcept>

namespace mvr::ann {

FaissFlatIndex::FaissFlatIndex(int buildThreads) : FaissIndexBase(buildThreads) {}
FaissFlatIndex::~FaissFlatIndex() = default;

void FaissFlatIndex::checkLoaded(const faiss::Index& index) const {
    if (!dynamic_cast<const faiss::IndexFlatL2*>(&index)) throw std::runtime_error("faiss payload is not an IndexFlatL2");
}

void FaissFlatIndex::buildImpl(const float* data, std::int64_t n, int d, const ProgressFn& progress) {
    auto index = std::make_unique<faiss::IndexFlatL2>(d);
    addChunked(*index, data, n, d, progress);
    adopt(std::move(index));
}

} // namespace mvr::ann
