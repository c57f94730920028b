#pragma once
// FLANN 1.9.2 randomised kd-tree forest (KDTreeIndex, L2 = squared Euclidean).
//
// Determinism: FLANN's split choice uses std::rand, which we seed (kSeed) right before building,
// but FLANN 1.9.2 also shuffles the points of every tree with a std::mt19937 seeded from
// std::random_device (kdtree_index.h, buildIndexImpl), which no caller can fix. Two builds of the
// same data are therefore NOT identical; a saved index reloads identically. std::rand is global
// state: do not build FLANN indexes on two threads at once.
//
// FLANN keeps pointers into the dataset instead of copying it, so this class owns a copy of the
// points, and its files contain them (FLANN's own files do not).
#include "ann/NeighborIndex.h"

#include <memory>
#include <vector>

namespace mvr::ann {

class FlannIndex final : public NeighborIndex {
public:
    static constexpr unsigned kSeed = 20240601u;

    explicit FlannIndex(int trees = 8, int checks = 128);
    ~FlannIndex() override;

    AnnBackend backend() const override { return AnnBackend::Flann; }
    std::string buildParams() const override;

    void setSearchParams(const SearchParams& p) override { setChecks(p.checks); }
    SearchParams searchParams() const override;
    void setChecks(int checks);
    int checks() const { return checks_; }

protected:
    void buildImpl(const float* data, std::int64_t n, int d, const ProgressFn& progress) override;
    void searchImpl(const float* queries, std::int64_t nq, int k, std::int64_t* ids, float* sqDist,
                    int threads) const override;
    void writePayload(std::FILE* f, const std::filesystem::path& scratchDir) const override;
    void readPayload(std::FILE* f, std::uint64_t bytes, std::int64_t n, int d) override;
    std::size_t implMemoryBytes() const override;
    void clearImpl() override;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    int trees_, checks_;
};

} // namespace mvr::ann
