#pragma once
// faiss IndexFlatL2: exact search through BLAS (distances via ‖x‖² + ‖y‖² − 2x·y, so they can
// differ from a direct sum in the last bits). ≈ 1–2k q/s at N = 200k: nightly ground truth, not
// interactive use. ExactIndex is the bit-exact reference for tests.
#include "ann/FaissIndexBase.h"

namespace mvr::ann {

class FaissFlatIndex final : public FaissIndexBase {
public:
    explicit FaissFlatIndex(int buildThreads = 0);
    ~FaissFlatIndex() override;

    AnnBackend backend() const override { return AnnBackend::FaissFlat; }
    std::string buildParams() const override { return "exact"; }
    void setSearchParams(const SearchParams&) override {}
    SearchParams searchParams() const override { return {}; }

protected:
    void buildImpl(const float* data, std::int64_t n, int d, const ProgressFn& progress) override;
    void applySearchParams(faiss::Index&) const override {}
    void checkLoaded(const faiss::Index& index) const override;
};

} // namespace mvr::ann
