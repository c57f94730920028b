// PositionEstimator: MST filter in normalised units with deterministic ties (docs/decisions.md D22), safe
// weights (zero distance, scale-free ε), median, nearest, missing labels (D22).
#include "PipelineTestUtil.h"

#include <algorithm>

using namespace mvr;
using namespace mvr::pipeline;
using namespace mvr::pipeline::test;

namespace {
std::vector<Candidate> cluster() {
    // Five candidates near (0.2, 0.2) and two far outliers near (0.8, 0.8).
    return {{10, 0.10, {0.20, 0.20}}, {11, 0.11, {0.21, 0.20}}, {3, 0.12, {0.80, 0.80}},
            {12, 0.13, {0.20, 0.215}}, {13, 0.14, {0.205, 0.205}}, {4, 0.15, {0.81, 0.80}},
            {14, 0.16, {0.215, 0.21}}};
}
} // namespace

TEST(PositionEstimator, MstFilterKeepsTheLargestCluster) {
    PositionEstimator est({Aggregation::WeightedMean, true, 0.02});
    const auto c = cluster();
    int keep[PositionEstimator::kMaxCandidates];
    const int m = est.filter(c, keep);
    ASSERT_EQ(m, 5);
    for (int i = 0; i < m; ++i) EXPECT_LT(c[std::size_t(keep[i])].position.x, 0.5);
    glm::dvec2 p;
    ASSERT_TRUE(est.estimate(c, p));
    EXPECT_LT(p.x, 0.25);
    EXPECT_LT(p.y, 0.25);
    // Without the filter the outliers drag the mean.
    PositionEstimator off({Aggregation::WeightedMean, false, 0.02});
    glm::dvec2 q;
    ASSERT_TRUE(off.estimate(c, q));
    EXPECT_GT(q.x, 0.3);
}

TEST(PositionEstimator, SlackIsInNormalisedUnitsSoTheEmbeddingScaleDoesNotMatter) {
    // The same embedding at two raw scales normalises to the same [0,1]² positions, so the filter
    // (and the position) must agree bit for bit — the reference used texture pixels (512 vs 1024).
    SmallScene s = smallPhantom(10, 3);
    std::vector<float> raw = s.embedding->rawCopy();
    for (float& v : raw) v *= 37.5f;
    const Embedding scaled(raw);
    const ann::VoxelIndexSource src = ann::VoxelIndexSource::fromVolume(*s.volume);
    const LabelPositions a(*s.volume, *s.embedding, src), b(*s.volume, scaled, src);
    PositionEstimator est({Aggregation::WeightedMean, true, 0.05});
    const auto& reps = src.representatives();
    for (std::size_t start = 0; start + 9 < reps.size(); start += 37) {
        std::vector<Candidate> ca, cb;
        for (std::size_t j = 0; j < 9; ++j) {
            const std::int64_t l = reps[start + j];
            ca.push_back({l, 0.1 + 0.01 * double(j), a.at(l)});
            cb.push_back({l, 0.1 + 0.01 * double(j), b.at(l)});
        }
        glm::dvec2 pa, pb;
        ASSERT_TRUE(est.estimate(ca, pa));
        ASSERT_TRUE(est.estimate(cb, pb));
        EXPECT_NEAR(pa.x, pb.x, 1e-6);
        EXPECT_NEAR(pa.y, pb.y, 1e-6);
    }
}

TEST(PositionEstimator, TiesBetweenEqualComponentsGoToTheSmallestLabel) {
    // Two pairs, equally far apart: the pair holding label 2 wins whatever the input order.
    std::vector<Candidate> c = {{7, 0.1, {0.1, 0.1}}, {9, 0.1, {0.1, 0.11}}, {2, 0.1, {0.9, 0.9}}, {5, 0.1, {0.9, 0.91}}};
    // Slack 0.001: both pairs (≈ 0.01 apart; not bit-equal in double) stay joined, far pairs are cut.
    PositionEstimator est({Aggregation::WeightedMean, true, 0.001});
    glm::dvec2 first;
    ASSERT_TRUE(est.estimate(c, first));
    EXPECT_NEAR(first.x, 0.9, 1e-12);
    std::sort(c.begin(), c.end(), [](const Candidate& a, const Candidate& b) { return a.label < b.label; });
    do {
        glm::dvec2 p;
        ASSERT_TRUE(est.estimate(c, p));
        EXPECT_EQ(p, first);
    } while (std::next_permutation(c.begin(), c.end(),
                                   [](const Candidate& a, const Candidate& b) { return a.label < b.label; }));
}

TEST(PositionEstimator, WeightsAreSafeAndScaleFree) {
    PositionEstimator est({Aggregation::WeightedMean, false, 0.0});
    // An exact hit dominates without dividing by zero.
    std::vector<Candidate> c = {{1, 0.0, {0.3, 0.3}}, {2, 0.5, {0.9, 0.9}}, {3, 0.6, {0.1, 0.9}}};
    glm::dvec2 p;
    ASSERT_TRUE(est.estimate(c, p));
    EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
    EXPECT_NEAR(p.x, 0.3, 0.01);
    // All distances zero: equal weights.
    std::vector<Candidate> z = {{1, 0.0, {0.2, 0.4}}, {2, 0.0, {0.4, 0.6}}};
    ASSERT_TRUE(est.estimate(z, p));
    EXPECT_NEAR(p.x, 0.3, 1e-12);
    EXPECT_NEAR(p.y, 0.5, 1e-12);
    // Scaling every distance leaves the result unchanged (ε is relative).
    std::vector<Candidate> a = {{1, 0.2, {0.2, 0.4}}, {2, 0.4, {0.6, 0.2}}, {3, 0.9, {0.9, 0.9}}};
    std::vector<Candidate> b = a;
    for (auto& k : b) k.distance *= 1000.0;
    glm::dvec2 pa, pb;
    ASSERT_TRUE(est.estimate(a, pa));
    ASSERT_TRUE(est.estimate(b, pb));
    EXPECT_NEAR(pa.x, pb.x, 1e-12);
    EXPECT_NEAR(pa.y, pb.y, 1e-12);
    // True distance: weights 1/(d + ε), so 0.2 vs 0.4 weigh 2:1 (not 4:1 as squared would).
    std::vector<Candidate> two = {{1, 0.2, {0.0, 0.0}}, {2, 0.4, {1.0, 0.0}}};
    ASSERT_TRUE(est.estimate(two, p));
    EXPECT_NEAR(p.x, 1.0 / 3.0, 2e-3);
}

TEST(PositionEstimator, MedianAndNearest) {
    const std::vector<Candidate> c = {{1, 0.1, {0.1, 0.9}}, {2, 0.2, {0.5, 0.1}}, {3, 0.3, {0.3, 0.5}},
                                      {4, 0.4, {0.35, 0.45}}};
    glm::dvec2 p;
    ASSERT_TRUE(PositionEstimator({Aggregation::Median, false, 0}).estimate(c, p));
    EXPECT_NEAR(p.x, 0.325, 1e-12);
    EXPECT_NEAR(p.y, 0.475, 1e-12);
    ASSERT_TRUE(PositionEstimator({Aggregation::Nearest, false, 0}).estimate(c, p));
    EXPECT_EQ(p, glm::dvec2(0.1, 0.9));
    EXPECT_FALSE(PositionEstimator({Aggregation::Nearest, false, 0}).estimate({}, p));
}

TEST(PositionEstimator, MissingLabelsAreSkippedNeverUsedAsIndices) {
    const SmallScene s = smallPhantom(8, 2);
    const ann::VoxelIndexSource src = ann::VoxelIndexSource::fromVolume(*s.volume);
    const LabelPositions pos(*s.volume, *s.embedding, src);
    const std::int64_t l = src.representatives().front();
    const std::int64_t labels[4] = {l, -1, -1, -1};
    const float dist[4] = {0.01f, std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
                           std::numeric_limits<float>::infinity()};
    PositionEstimator est({Aggregation::WeightedMean, true, 0.02});
    glm::dvec2 p;
    ASSERT_TRUE(PositionResolver::estimateFromRow(est, pos, labels, dist, 4, p));
    EXPECT_NEAR(p.x, pos.at(l).x, 1e-7);
    const std::int64_t none[2] = {-1, -1};
    EXPECT_FALSE(PositionResolver::estimateFromRow(est, pos, none, dist + 1, 2, p));
}

// The MST slack pinned at intermediate values with positions worked out by hand. Candidates on
// the line y = ½ with gaps 0.01 (A–B), 0.025 (B–C), 0.045 (C–D), 0.12 (D–E), and F far away
// (0.72 from E) but the nearest in data space. The shortest MST edge is 0.01, so slack s keeps
// the component of edges ≤ 0.01 + s holding A:
//   s = 0.005 → {A, B}; 0.02 (the default) → {A, B, C}; 0.04 → {A…D}; 0.2 → {A…E}; 1 → all six.
// Weighted mean with w = 1/(d + ε), ε = 10⁻³ · (largest kept d); e.g. for s = 0.005:
//   ε = 2·10⁻⁴, w_A = 1/0.1002, w_B = 1/0.2002, x = (0.10 w_A + 0.11 w_B)/(w_A + w_B) = 0.1033355…
// A slack off by a factor (×10: 0.02 → 0.2) moves the default's answer from 0.1079 to 0.1265.
TEST(PositionEstimator, IntermediateSlacksGiveTheHandComputedPositions) {
    const std::vector<Candidate> c = {{6, 0.05, {0.90, 0.10}}, {1, 0.10, {0.10, 0.50}}, {2, 0.20, {0.11, 0.50}},
                                      {3, 0.40, {0.135, 0.50}}, {4, 0.50, {0.18, 0.50}}, {5, 0.80, {0.30, 0.50}}};
    struct Pin {
        double slack;
        int kept;
        glm::dvec2 want;
    };
    const Pin pins[] = {{0.005, 2, {0.103335552596538, 0.5}},
                        {0.02, 3, {0.107869973124736, 0.5}},
                        {0.04, 4, {0.115289014496973, 0.5}},
                        {0.2, 5, {0.126481922625452, 0.5}},
                        {1.0, 6, {0.504069902102659, 0.304742518360370}}};
    for (const Pin& pin : pins) {
        const PositionEstimator est({Aggregation::WeightedMean, true, pin.slack});
        int keep[PositionEstimator::kMaxCandidates];
        EXPECT_EQ(est.filter(c, keep), pin.kept) << "slack " << pin.slack;
        glm::dvec2 p;
        ASSERT_TRUE(est.estimate(c, p));
        EXPECT_NEAR(p.x, pin.want.x, 1e-12) << "slack " << pin.slack;
        EXPECT_NEAR(p.y, pin.want.y, 1e-12) << "slack " << pin.slack;
    }
    // The default parameters are the s = 0.02 row.
    glm::dvec2 p;
    ASSERT_TRUE(PositionEstimator().estimate(c, p));
    EXPECT_NEAR(p.x, 0.107869973124736, 1e-12);
    // Median of the default's {A, B, C}: x = 0.11 (the middle one), y = ½.
    ASSERT_TRUE(PositionEstimator({Aggregation::Median, true, 0.02}).estimate(c, p));
    EXPECT_EQ(p, glm::dvec2(0.11, 0.5));
    // Nearest: the first kept candidate (A), not F — F is cut off although nearest in data space.
    ASSERT_TRUE(PositionEstimator({Aggregation::Nearest, true, 0.02}).estimate(c, p));
    EXPECT_EQ(p, glm::dvec2(0.10, 0.5));
}
