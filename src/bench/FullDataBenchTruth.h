#pragma once
// The ground truth of `mvr bench-full` (FullDataBench.h): the exact kMax nearest neighbours
// (ExactKnn, cross-checked against ann::ExactIndex brute force on a seeded sample of 100
// queries) of every non-air sample of the measured rays, over every unmasked voxel, and from
// them each estimator's positions (k, aggregation, MST filter and slack of a configuration).
#include "core/Scene.h"
#include "pipeline/LabelPositions.h"
#include "pipeline/RayPlan.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace mvr::bench {

class ExactTruth {
public:
    using Log = std::function<void(const std::string&)>;
    using Stage = std::function<void(double, const std::string&)>;
    // Throws std::runtime_error if the pruned exact search disagrees with brute force.
    ExactTruth(const Scene& scene, const pipeline::RayPlan& rays, int kMax, int threads, std::uint64_t seed,
               const Log& log, const Stage& stage);

    // The positions the estimator of `p` gives from the exact neighbours (air = kAirPosition).
    const std::vector<glm::vec2>& positionsFor(const FullDataParams& p);
    std::int64_t queries() const { return queries_; }
    double seconds() const { return seconds_; }
    // The k a configuration's estimator needs from the truth.
    static int kOf(const FullDataParams& p);

private:
    struct Key {
        int k;
        Aggregation a;
        bool mst;
        double slack;
        bool operator<(const Key& o) const { return std::tie(k, a, mst, slack) < std::tie(o.k, o.a, o.mst, o.slack); }
    };
    static Key keyOf(const FullDataParams& p);

    std::int64_t samples_ = 0;
    int kMax_ = 0;
    std::vector<std::int64_t> row_; // per sample: row into labels_/dist_, −1 = air
    std::vector<std::int64_t> labels_;
    std::vector<float> dist_;
    double seconds_ = 0;
    std::int64_t queries_ = 0;
    pipeline::LabelPositions labelPositions_;
    std::map<Key, std::vector<glm::vec2>> positions_;
};

} // namespace mvr::bench
