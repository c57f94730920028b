#include "core/RenderSettings.h"

#include "core/Error.h"
#include "core/SettingsSchema.h"

#include <cmath>

namespace mvr {

namespace {
constexpr std::array<std::string_view, 7> kBackendNames = {"hnsw",  "faiss-ivf", "faiss-hnsw", "faiss-flat",
                                                           "flann", "exact",     "kdtree"};
constexpr std::array<std::string_view, 3> kAggregationNames = {"weighted-mean", "median", "nearest"};
constexpr std::array<std::string_view, 4> kSubsampleNames = {"auto", "off", "random", "kmeans"};

template <typename E, std::size_t N>
std::optional<E> parseName(const std::array<std::string_view, N>& names, std::string_view s) {
    for (std::size_t i = 0; i < N; ++i)
        if (names[i] == s) return E(i);
    return std::nullopt;
}
} // namespace

std::string_view annBackendName(AnnBackend b) { return kBackendNames[std::size_t(b)]; }
std::optional<AnnBackend> parseAnnBackend(std::string_view s) { return parseName<AnnBackend>(kBackendNames, s); }
std::string_view aggregationName(Aggregation a) { return kAggregationNames[std::size_t(a)]; }
std::optional<Aggregation> parseAggregation(std::string_view s) {
    return parseName<Aggregation>(kAggregationNames, s);
}
std::string_view indexSubsampleName(IndexSubsample s) { return kSubsampleNames[std::size_t(s)]; }
std::optional<IndexSubsample> parseIndexSubsample(std::string_view s) {
    return parseName<IndexSubsample>(kSubsampleNames, s);
}

FullDataParams FullDataParams::reference() {
    // The reference plugin (docs/decisions.md D7): hnswlib M 16, efC 32, ef 8, k 1, plain weighted mean
    // with the MST filter (it only acts for k > 1), no skipping.
    FullDataParams p;
    p.backend = AnnBackend::Hnsw;
    p.k = 1;
    p.M = 16;
    p.efConstruction = 32;
    p.ef = 8;
    p.aggregation = Aggregation::WeightedMean;
    p.mstFilter = true;
    p.skipMasked = false;
    p.waveErt = false;
    p.skipTightCells = false;
    p.seedFromCorner = false;
    p.fieldFactor = 0;
    p.exactMaxPoints = 0; // the reference plugin always used hnswlib
    p.mixtureSearch = false;
    p.librarySearch = true; // its batchSearch: searchKnn per query under `omp parallel for`
    return p;
}

FullDataParams FullDataParams::defaults() {
    // Chosen with `mvr bench-full` on the 128³ × 8 phantom at 512² (src/pipeline/README.md has the
    // numbers and the commands), errors on 20 000 seeded rays (930 k relevant samples) against
    // exact search on four index builds (three threaded, one deterministic):
    //  * rays retired at α ≥ 0.998 (retireFactor 0.2), not at the ERT threshold: rays cut short
    //    by one slightly too opaque position were a quarter of the error (0.84 → 0.62 % on build
    //    B at ef 16) for 10 % more searches; the image does not change;
    //  * hnswlib M 16 / efC 200, ef 10, k = 2, and a second search at ef 32 for the searched
    //    samples whose two neighbours lie more than 0.1 apart in the embedding (≈ 7 % of them):
    //    region error 0.56 / 0.58 / 0.66 / 0.59 % (mean 0.60 %) against the reference preset's
    //    1.11 / 0.71 / 0.79 / 0.56 % (mean 0.79 %), whole view ≈ 27× faster than the reference.
    //    The reference's error moves by 0.55 % from build to build (it is a pure search error on
    //    a graph built with efC 32); on its best build (0.56 %) no configuration with tight cells
    //    is below it: their floor is ≈ 0.35 %. Without the second search ef 12 took the same time
    //    at a mean of 0.66 %; ef 8 with it is 10 % faster at 0.61 %, but on a 16³ phantom
    //    (FullDataPipelineTest) only 98.9 % of its samples agree with exact search (ef 10 with it
    //    99.33 %, ef 12 alone 99.23 %). Larger k costs time without lowering the error (recall
    //    saturates on clustered data; the MST filter turns the remaining misses into position
    //    jumps);
    //  * every skipping strategy on; tight-cell / corner thresholds 0.3 · spread (data) and 0.1
    //    (embedding): 0.4 / 0.5 are faster at a higher error; an embedding threshold of 0.05
    //    removes three quarters of the tight-cell error at 11× the time.
    //  * exact search up to 2048 unmasked voxels: on the real scenes (600–1 800 voxels, D 40–102)
    //    hnswlib's misses were most of the error (agreement 98.4–99.7 %); a faiss Flat scan there
    //    costs 1.2–1.8× (about N/1000 × a graph search) and gives 99.5–99.7 %.
    FullDataParams p;
    p.backend = AnnBackend::Hnsw;
    p.M = 16;
    p.efConstruction = 200;
    p.ef = 10;
    p.refineSpread = 0.1;
    p.refineEf = 32;
    p.k = 2;
    p.aggregation = Aggregation::WeightedMean;
    p.mstFilter = true;
    p.mstSlack = 0.02;
    p.skipMasked = true;
    p.waveErt = true;
    p.retireFactor = 0.2;
    p.skipTightCells = true;
    p.tightCellDataEps = 0.3;
    p.tightCellEmbeddingEps = 0.1;
    p.seedFromCorner = true;
    p.fieldFactor = 0;
    p.exactMaxPoints = 2048;
    p.mixtureSearch = true;
    //  * the index over all unique voxels up to ann::kAutoSubsampleAbove points, a subsample above
    //    (auto: ann/IndexSubsample.h; the measurement behind it in src/ann/README.md).
    p.indexSubsample = IndexSubsample::Auto;
    return p;
}

void RenderSettings::validate(const std::string& source, int dims) const {
    // Ranges come from the settings schema; what relates two settings is checked here.
    for (const SettingSpec& spec : settingsSchema()) checkSettingValue(spec, spec.get(*this), source, dims);
    for (int i = 0; i < 3; ++i)
        if (clipMin[i] > clipMax[i])
            throw InputError(source, "settings.clip_min", "clip_min ≤ clip_max on every axis",
                             std::to_string(clipMin[i]) + " > " + std::to_string(clipMax[i]));
}

} // namespace mvr
