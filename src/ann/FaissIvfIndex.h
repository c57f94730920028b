#pragma once
// faiss IndexIVFFlat with an exact IndexFlatL2 coarse quantizer. `nprobe` is a real search
// parameter here (the reference plugin left faiss's default of 1 in force, docs/decisions.md D23:
// recall ≈ 0.66 instead of ≈ 0.9997 at nprobe 32, measured at N = 200 k).
//
// Build: the number of lists actually used is min(nlist, n / 39) (faiss wants ≥ 39 training points
// per centroid), and k-means is trained on at most 64 points per list, drawn by a seeded stratified
// sample, so builds of the same data are reproducible and training time stays bounded.
#include "ann/FaissIndexBase.h"

namespace mvr::ann {

class FaissIvfIndex final : public FaissIndexBase {
public:
    static constexpr int kTrainPointsPerList = 64;
    static constexpr int kMinPointsPerList = 39;
    static constexpr std::uint64_t kSampleSeed = 0x5EED1F;
    static constexpr std::int64_t kSerialTrainBelow = 20000; // training points

    explicit FaissIvfIndex(int nlist = 1024, int nprobe = 32, int buildThreads = 0);
    ~FaissIvfIndex() override;

    AnnBackend backend() const override { return AnnBackend::FaissIvf; }
    std::string buildParams() const override;

    void setSearchParams(const SearchParams& p) override { setNprobe(p.nprobe); }
    SearchParams searchParams() const override;
    void setNprobe(int nprobe);
    int nprobe() const { return nprobe_; }
    int nlist() const { return nlist_; }
    // Lists in the built index (see above); 0 before build.
    int effectiveNlist() const;
    static int effectiveNlist(int nlist, std::int64_t n);

protected:
    void buildImpl(const float* data, std::int64_t n, int d, const ProgressFn& progress) override;
    void applySearchParams(faiss::Index& index) const override;
    void checkLoaded(const faiss::Index& index) const override;

private:
    int nlist_, nprobe_;
};

} // namespace mvr::ann
