#pragma once
// Brute-force k-NN: the ground truth for tests and the benchmark. Distances are summed in float in
// dimension order (no FMA contraction under -std=c++20, no reassociation), so a naive loop with the
// same formula reproduces them bit for bit; exact ties go to the smaller label.
// Blocked over queries × points so a block of points stays in cache for several queries; OpenMP
// over query blocks.
#include "ann/NeighborIndex.h"

#include <vector>

namespace mvr::ann {

class ExactIndex final : public NeighborIndex {
public:
    ExactIndex() = default;
    ~ExactIndex() override;

    AnnBackend backend() const override { return AnnBackend::Exact; }
    std::string buildParams() const override { return "exact"; }
    void setSearchParams(const SearchParams&) override {}
    SearchParams searchParams() const override { return {}; }

    // The squared distance the index uses (exposed so tests can compare against it).
    static float squaredDistance(const float* a, const float* b, int d) {
        float s = 0.0f;
        for (int j = 0; j < d; ++j) {
            const float t = a[j] - b[j];
            s += t * t;
        }
        return s;
    }

protected:
    void buildImpl(const float* data, std::int64_t n, int d, const ProgressFn& progress) override;
    void searchImpl(const float* queries, std::int64_t nq, int k, std::int64_t* ids, float* sqDist,
                    int threads) const override;
    void writePayload(std::FILE* f, const std::filesystem::path& scratchDir) const override;
    void readPayload(std::FILE* f, std::uint64_t bytes, std::int64_t n, int d) override;
    std::size_t implMemoryBytes() const override { return points_.capacity() * sizeof(float); }
    void clearImpl() override { points_ = {}; }

private:
    std::vector<float> points_;
};

} // namespace mvr::ann
