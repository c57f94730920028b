#pragma once
// faiss IndexHNSWFlat: an alternative HNSW implementation (2–3× slower than hnswlib at similar
// recall, measured at N = 200 k), kept for the benchmark. Its parallel add is not deterministic.
#include "ann/FaissIndexBase.h"

namespace mvr::ann {

class FaissHnswIndex final : public FaissIndexBase {
public:
    explicit FaissHnswIndex(int M = 16, int efConstruction = 200, int efSearch = 32, int buildThreads = 0);
    ~FaissHnswIndex() override;

    AnnBackend backend() const override { return AnnBackend::FaissHnsw; }
    std::string buildParams() const override;

    void setSearchParams(const SearchParams& p) override { setEfSearch(p.ef); }
    SearchParams searchParams() const override;
    void setEfSearch(int ef);
    int efSearch() const { return efSearch_; }

protected:
    void buildImpl(const float* data, std::int64_t n, int d, const ProgressFn& progress) override;
    void applySearchParams(faiss::Index& index) const override;
    void checkLoaded(const faiss::Index& index) const override;
    std::size_t implMemoryBytes() const override;

private:
    int M_, efConstruction_, efSearch_;
};

} // namespace mvr::ann
