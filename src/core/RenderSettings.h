#pragma once
// Every render option (docs/scene-format.md) with documented defaults; these are the values a host shows
// at start-up and pushes to the renderer before the first frame (docs/decisions.md D20).
#include "core/RenderMode.h"

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace mvr {

enum class AnnBackend { Hnsw, FaissIvf, FaissHnsw, FaissFlat, Flann, Exact, KdTree };
std::string_view annBackendName(AnnBackend b);
std::optional<AnnBackend> parseAnnBackend(std::string_view s);

enum class Aggregation { WeightedMean, Median, Nearest };
std::string_view aggregationName(Aggregation a);
std::optional<Aggregation> parseAggregation(std::string_view s);

// Which voxels the full-data index holds (ann/IndexSubsample.h): all unique ones (Off), a seeded
// random subset or k-means medoids of them (a fraction of the unique points), or Auto: the rule of
// ann/IndexSubsample.h (off below its point count, measured in src/ann/README.md).
enum class IndexSubsample { Auto, Off, Random, KMeans };
std::string_view indexSubsampleName(IndexSubsample s);
std::optional<IndexSubsample> parseIndexSubsample(std::string_view s);

// Parameters of the full-data pipeline (docs/decisions.md D7). `reference()` is the reference plugin's choice,
// `defaults()` mvr's, picked from the run-time-vs-error benchmark. The member initialisers are not
// a preset (tests and the benchmark's base configuration start from them): a scene's settings
// start from defaults().
struct FullDataParams {
    AnnBackend backend = AnnBackend::Hnsw;
    int k = 8;
    int M = 16;
    int efConstruction = 200;
    int ef = 32;
    int nlist = 1024;
    int nprobe = 32;
    int flannTrees = 8;
    int flannChecks = 128;
    Aggregation aggregation = Aggregation::WeightedMean;
    bool mstFilter = true;
    double mstSlack = 0.02;      // normalised embedding units
    std::string indexCache;      // empty = user cache directory
    int memoryBudgetMB = 32;
    int threads = 0;             // 0 = all cores
    bool skipMasked = true;
    bool waveErt = true;
    // With waveErt: a ray is retired (no more of its samples resolved) once the light its resolved
    // prefix lets through is at most retireFactor × (1 − ertThreshold), i.e. at accumulated
    // α ≥ 1 − retireFactor·(1 − ertThreshold). 1 retires it where the compositor stops; below 1
    // its positions are resolved a little further, so a position that came out slightly more
    // opaque than the exact one cannot cut the ray short of samples the exact answer still sees
    // (and an opacity edit resumes fewer rays). Compositing always stops at ertThreshold. [0, 1].
    double retireFactor = 1.0;
    // A second, wider search for samples between clusters: a searched sample whose k ≥ 2
    // neighbours' positions spread more than refineSpread (normalised embedding units: the
    // farthest from the nearest neighbour's) is searched again with ef = refineEf, where a missed
    // neighbour moves the position most. Only the ef backends (hnsw, faiss-hnsw) and only when
    // refineEf > ef. 0 = off. [0, 1] and [1, 4096].
    double refineSpread = 0.0;
    int refineEf = 32;
    // Whether the second search acts at all (the resolver and the position cache key ask this).
    bool refines() const {
        return refineSpread > 0.0 && k >= 2 && refineEf > ef &&
               (backend == AnnBackend::Hnsw || backend == AnnBackend::FaissHnsw);
    }
    bool skipTightCells = true;
    double tightCellDataEps = 0.05;      // relative to the data's RMS spread
    double tightCellEmbeddingEps = 0.01; // normalised embedding units
    bool seedFromCorner = false;
    int fieldFactor = 0;                 // 0 = off, 2..4 = precomputed field at s× resolution
    // A volume with at most this many unmasked voxels is searched exactly (faiss Flat) whatever
    // `backend` says: on a few thousand points a scan costs about what a graph search costs, and
    // it has no recall loss. 0 = never.
    int exactMaxPoints = 0;
    // Exact searches (faiss Flat) of the samples of one cell share the dot products of its corner
    // voxels with every point (ann::MixtureSearch): the same neighbours, a fraction of the work,
    // where a cell holds many samples. Only the faiss Flat backend uses it; with it the corner
    // seed is not used (the exact answer costs about what the corner test costs).
    bool mixtureSearch = true;
    // hnsw backend: search with hnswlib's own searchKnn, as the reference plugin calls it (one
    // call per query in an OpenMP loop), instead of mvr's scratch-buffer search (ann/HnswSearch.h).
    // The same neighbours; slower — searchKnn bumps two shared atomic counters per hop, locks a
    // mutex for its visited list and allocates per query. The `reference` preset sets it, so the
    // benchmark's reference is the reference plugin's search; positions do not depend on it.
    bool librarySearch = false;
    // The index over a representative subset of the unique voxel vectors: every index point is a
    // real voxel with its own embedding position; voxels left out are not found by searches.
    // indexSubsampleFraction: the share of the unique points kept by random / kmeans (and by auto
    // where it subsamples), (0, 1]. Off here; defaults() says auto.
    IndexSubsample indexSubsample = IndexSubsample::Off;
    double indexSubsampleFraction = 0.25;

    static FullDataParams reference();
    static FullDataParams defaults();
    bool operator==(const FullDataParams&) const = default;
};

struct RenderSettings {
    // Ranges, labels and units of every member: the settings schema (SettingsSchema.h).
    RenderMode mode = RenderMode::Embedded;
    double stepSize = 0.5;                      // voxels
    glm::dvec3 clipMin{0.0}, clipMax{1.0};      // normalised clip box
    double ertThreshold = 0.99;                 // early ray termination at accumulated alpha ≥ this
    bool shading = false;
    bool clutterRemoval = false;
    int surfaceNetsSmoothing = 4;               // material-surfacenets: smoothing iterations
    int mipDimension = 0;
    bool emptySpaceSkipping = true;
    glm::dvec4 background{0.0, 0.0, 0.0, 1.0};
    // Drawn over the image (render/ViewOverlay.h), never into the volume rendering: an orientation
    // triad in the lower-left corner and the volume's box as lines.
    bool showAxes = false;
    bool showBbox = false;
    FullDataParams fullData = FullDataParams::defaults();

    // Throws InputError naming the field (settings.<key>) for out-of-range values; `dims` is the
    // volume's D when known (checks mip_dimension), or 0.
    void validate(const std::string& source, int dims = 0) const;
    bool operator==(const RenderSettings&) const = default;
};

} // namespace mvr
