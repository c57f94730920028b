#include "ann/FlannIndex.h"

#include "ann/IndexFile.h"
#include "ann/ThreadCount.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wnull-dereference"
#pragma GCC diagnostic ignored "-Wcast-align"
#include <flann/flann.hpp>
#pragma GCC diagnostic pop

#include <limits>
#include <stdexcept>

namespace mvr::ann {

using KdForest = flann::KDTreeIndex<flann::L2<float>>;

struct FlannIndex::Impl {
    // The forest points into `points`; declared first so it outlives the forest.
    std::vector<float> points;
    std::unique_ptr<KdForest> forest;
};

FlannIndex::FlannIndex(int trees, int checks) : impl_(std::make_unique<Impl>()), trees_(trees), checks_(checks) {
    if (trees < 1) throw std::invalid_argument("FlannIndex: trees must be ≥ 1");
    if (checks < 1) throw std::invalid_argument("FlannIndex: checks must be ≥ 1");
}

FlannIndex::~FlannIndex() = default;

std::string FlannIndex::buildParams() const {
    return "trees=" + std::to_string(trees_) + ";seed=" + std::to_string(kSeed);
}

SearchParams FlannIndex::searchParams() const {
    SearchParams p;
    p.checks = checks_;
    return p;
}

void FlannIndex::setChecks(int checks) {
    if (checks < 1) throw std::invalid_argument("FlannIndex: checks must be ≥ 1");
    checks_ = checks;
}

void FlannIndex::clearImpl() {
    impl_->forest.reset();
    impl_->points = {};
}

void FlannIndex::buildImpl(const float* data, std::int64_t n, int d, const ProgressFn& progress) {
    // FLANN has no progress hook; the forest builds in seconds even for 10⁶ points.
    if (progress) progress(0.0, "build");
    auto fresh = std::make_unique<Impl>();
    fresh->points.assign(data, data + std::size_t(n) * std::size_t(d));
    flann::Matrix<float> m(fresh->points.data(), std::size_t(n), std::size_t(d));
    try {
        fresh->forest = std::make_unique<KdForest>(m, flann::KDTreeIndexParams(trees_));
        flann::seed_random(kSeed);
        fresh->forest->buildIndex();
    } catch (const flann::FLANNException& e) {
        throw std::runtime_error(std::string("FLANN build failed: ") + e.what());
    }
    impl_ = std::move(fresh);
    if (progress) progress(1.0, "build");
}

void FlannIndex::searchImpl(const float* queries, std::int64_t nq, int k, std::int64_t* ids, float* sqDist,
                            int threads) const {
    const int d = dims();
    // FLANN only writes the results it found; pre-fill so the rest reads as "missing".
    std::vector<std::size_t> idx(std::size_t(nq) * std::size_t(k), std::numeric_limits<std::size_t>::max());
    std::fill(sqDist, sqDist + idx.size(), std::numeric_limits<float>::infinity());
    flann::Matrix<float> q(const_cast<float*>(queries), std::size_t(nq), std::size_t(d));
    flann::Matrix<std::size_t> mi(idx.data(), std::size_t(nq), std::size_t(k));
    flann::Matrix<float> md(sqDist, std::size_t(nq), std::size_t(k));
    flann::SearchParams sp(checks_);
    sp.cores = resolveThreads(threads);
    impl_->forest->knnSearch(q, mi, md, std::size_t(k), sp);
    for (std::size_t i = 0; i < idx.size(); ++i)
        ids[i] = idx[i] == std::numeric_limits<std::size_t>::max() ? -1 : std::int64_t(idx[i]);
}

void FlannIndex::writePayload(std::FILE* f, const std::filesystem::path&) const {
    IndexFile::writeAll(f, impl_->points.data(), impl_->points.size() * sizeof(float), "<flann payload>");
    // FLANN's archive ignores fwrite errors; NeighborIndex::save checks ferror afterwards.
    impl_->forest->saveIndex(f);
}

void FlannIndex::readPayload(std::FILE* f, std::uint64_t bytes, std::int64_t n, int d) {
    const std::uint64_t pointBytes = std::uint64_t(n) * std::uint64_t(d) * sizeof(float);
    if (bytes <= pointBytes) throw std::runtime_error("FLANN payload too short");
    auto fresh = std::make_unique<Impl>();
    fresh->points.resize(std::size_t(n) * std::size_t(d));
    IndexFile::readAll(f, fresh->points.data(), pointBytes, "<flann payload>");
    flann::Matrix<float> m(fresh->points.data(), std::size_t(n), std::size_t(d));
    try {
        // Constructing with the dataset but without building, then loading the trees.
        fresh->forest = std::make_unique<KdForest>(m, flann::KDTreeIndexParams(trees_));
        fresh->forest->loadIndex(f);
    } catch (const flann::FLANNException& e) {
        throw std::runtime_error(std::string("FLANN load failed: ") + e.what());
    }
    if (std::int64_t(fresh->forest->size()) != n || int(fresh->forest->veclen()) != d)
        throw std::runtime_error("FLANN payload does not match its header (n or d)");
    impl_ = std::move(fresh);
}

std::size_t FlannIndex::implMemoryBytes() const {
    if (!impl_->forest) return 0;
    return impl_->points.capacity() * sizeof(float) + std::size_t(impl_->forest->usedMemory()) +
           std::size_t(size()) * sizeof(float*);
}

} // namespace mvr::ann
