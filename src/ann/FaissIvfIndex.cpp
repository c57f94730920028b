#include "ann/FaissIvfIndex.h"

#include "core/Random.h"

#include <faiss/IndexFlat.h>
#include <faiss/IndexIVFFlat.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace mvr::ann {

FaissIvfIndex::FaissIvfIndex(int nlist, int nprobe, int buildThreads)
    : FaissIndexBase(buildThreads), nlist_(nlist), nprobe_(nprobe) {
    if (nlist < 1) throw std::invalid_argument("FaissIvfIndex: nlist must be ≥ 1");
    if (nprobe < 1) throw std::invalid_argument("FaissIvfIndex: nprobe must be ≥ 1");
}

FaissIvfIndex::~FaissIvfIndex() = default;

std::string FaissIvfIndex::buildParams() const {
    return "nlist=" + std::to_string(nlist_) + ";train=" + std::to_string(kTrainPointsPerList) +
           "/list;seed=" + std::to_string(kSampleSeed);
}

SearchParams FaissIvfIndex::searchParams() const {
    SearchParams p;
    p.nprobe = nprobe_;
    return p;
}

int FaissIvfIndex::effectiveNlist(int nlist, std::int64_t n) {
    return int(std::clamp<std::int64_t>(n / kMinPointsPerList, 1, nlist));
}

int FaissIvfIndex::effectiveNlist() const {
    const auto* ivf = dynamic_cast<const faiss::IndexIVF*>(index());
    return ivf ? int(ivf->nlist) : 0;
}

void FaissIvfIndex::setNprobe(int nprobe) {
    if (nprobe < 1) throw std::invalid_argument("FaissIvfIndex: nprobe must be ≥ 1");
    nprobe_ = nprobe;
    if (index()) applySearchParams(*index());
}

void FaissIvfIndex::applySearchParams(faiss::Index& index) const {
    auto& ivf = dynamic_cast<faiss::IndexIVF&>(index);
    ivf.nprobe = std::size_t(std::min<std::int64_t>(nprobe_, std::int64_t(ivf.nlist)));
}

void FaissIvfIndex::checkLoaded(const faiss::Index& index) const {
    if (!dynamic_cast<const faiss::IndexIVFFlat*>(&index)) throw std::runtime_error("faiss payload is not an IndexIVFFlat");
}

void FaissIvfIndex::buildImpl(const float* data, std::int64_t n, int d, const ProgressFn& progress) {
    const int lists = effectiveNlist(nlist_, n);
    auto quantizer = std::make_unique<faiss::IndexFlatL2>(d);
    auto ivf = std::make_unique<faiss::IndexIVFFlat>(quantizer.get(), std::size_t(d), std::size_t(lists));
    ivf->own_fields = true;
    (void)quantizer.release();
    ivf->verbose = false;
    ivf->cp.verbose = false;
    // Tiny indexes (n < 39, one list) are legitimate here; keep faiss from warning about them.
    if (n < kMinPointsPerList) ivf->cp.min_points_per_centroid = 1;

    // Training sample: one point from each of `m` equal strata of the point order, at a seeded
    // random offset — reproducible, spread over the whole volume, no O(n) permutation.
    const std::int64_t m = std::min<std::int64_t>(n, std::int64_t(lists) * kTrainPointsPerList);
    std::vector<float> sample;
    const float* train = data;
    if (m < n) {
        sample.resize(std::size_t(m) * std::size_t(d));
        Random rng(kSampleSeed);
        for (std::int64_t j = 0; j < m; ++j) {
            const double lo = double(j) * double(n) / double(m), hi = double(j + 1) * double(n) / double(m);
            const std::int64_t i = std::min<std::int64_t>(std::int64_t(rng.uniform(lo, hi)), n - 1);
            std::copy_n(data + std::size_t(i) * std::size_t(d), d, sample.data() + std::size_t(j) * std::size_t(d));
        }
        train = sample.data();
    }
    if (progress) progress(0.0, "train");
    {
        // k-means on a small sample is a few milliseconds of BLAS; OpenMP workers spinning around
        // those calls cost far more than they save (measured on a loaded 2-core machine: 5000
        // points, 64 lists, 0.03 s with one thread, 1–10 s with two).
        OmpThreadsScope threads(m < kSerialTrainBelow ? 1 : buildThreads());
        ivf->train(m, train);
    }
    if (progress) progress(1.0, "train");
    sample = {};
    addChunked(*ivf, data, n, d, progress);
    adopt(std::move(ivf));
}

} // namespace mvr::ann
