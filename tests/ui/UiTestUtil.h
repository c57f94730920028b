#pragma once
// Helpers shared by the UI tests.
#include "core/Phantom.h"
#include "core/RenderSettings.h"
#include "core/Scene.h"

#include <QObject>
#include <QString>

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace mvr::uitest {

// The phantom as an in-memory scene (no files), like File ▸ New phantom.
inline Scene phantomScene(int size, int dims = 4) {
    PhantomParams p;
    p.size = size;
    p.dims = dims;
    Phantom ph = makePhantom(p);
    Scene s;
    s.name = "phantom-test";
    s.tf = ph.tf;
    s.volume = std::make_shared<Volume>(std::move(ph.volume));
    s.embedding = std::make_shared<Embedding>(std::move(ph.embedding));
    return s;
}

inline bool near(double a, double b, double tol = 1e-12) { return std::abs(a - b) <= tol; }

// Field-by-field comparison of full-data parameters; doubles within `tol`. "" when equal, else
// the first differing field.
inline std::string fullDataDifference(const FullDataParams& a, const FullDataParams& b, double tol) {
    if (a.backend != b.backend) return "full_data.backend";
    if (a.k != b.k) return "full_data.k";
    if (a.M != b.M) return "full_data.M";
    if (a.efConstruction != b.efConstruction) return "full_data.ef_construction";
    if (a.ef != b.ef) return "full_data.ef";
    if (a.nlist != b.nlist) return "full_data.nlist";
    if (a.nprobe != b.nprobe) return "full_data.nprobe";
    if (a.flannTrees != b.flannTrees) return "full_data.flann_trees";
    if (a.flannChecks != b.flannChecks) return "full_data.flann_checks";
    if (a.aggregation != b.aggregation) return "full_data.aggregation";
    if (a.mstFilter != b.mstFilter) return "full_data.mst_filter";
    if (!near(a.mstSlack, b.mstSlack, tol)) return "full_data.mst_slack";
    if (a.indexCache != b.indexCache) return "full_data.index_cache";
    if (a.memoryBudgetMB != b.memoryBudgetMB) return "full_data.memory_budget_mb";
    if (a.threads != b.threads) return "full_data.threads";
    if (a.skipMasked != b.skipMasked) return "full_data.skip_masked";
    if (a.waveErt != b.waveErt) return "full_data.wave_ert";
    if (!near(a.retireFactor, b.retireFactor, tol)) return "full_data.retire_factor";
    if (!near(a.refineSpread, b.refineSpread, tol)) return "full_data.refine_spread";
    if (a.refineEf != b.refineEf) return "full_data.refine_ef";
    if (a.skipTightCells != b.skipTightCells) return "full_data.skip_tight_cells";
    if (!near(a.tightCellDataEps, b.tightCellDataEps, tol)) return "full_data.tight_cell_data_eps";
    if (!near(a.tightCellEmbeddingEps, b.tightCellEmbeddingEps, tol)) return "full_data.tight_cell_embedding_eps";
    if (a.seedFromCorner != b.seedFromCorner) return "full_data.seed_from_corner";
    if (a.fieldFactor != b.fieldFactor) return "full_data.field_factor";
    if (a.exactMaxPoints != b.exactMaxPoints) return "full_data.exact_max_points";
    if (a.mixtureSearch != b.mixtureSearch) return "full_data.mixture_search";
    if (a.librarySearch != b.librarySearch) return "full_data.library_search";
    if (a.indexSubsample != b.indexSubsample) return "full_data.index_subsample";
    if (!near(a.indexSubsampleFraction, b.indexSubsampleFraction, tol)) return "full_data.index_subsample_fraction";
    // A field added later without a line above still counts.
    FullDataParams x = a;
    x.mstSlack = b.mstSlack;
    x.retireFactor = b.retireFactor;
    x.refineSpread = b.refineSpread;
    x.tightCellDataEps = b.tightCellDataEps;
    x.tightCellEmbeddingEps = b.tightCellEmbeddingEps;
    x.indexSubsampleFraction = b.indexSubsampleFraction;
    if (!(x == b)) return "full_data (a field not compared above)";
    return {};
}

// Field-by-field comparison; doubles within `tol` (the panel shows 4 decimals). Returns "" when
// equal, else the first differing field.
inline std::string settingsDifference(const RenderSettings& a, const RenderSettings& b, double tol) {
    if (a.mode != b.mode) return "mode " + std::string(renderModeName(a.mode)) + " vs " + std::string(renderModeName(b.mode));
    if (!near(a.stepSize, b.stepSize, tol)) return "step_size";
    for (int i = 0; i < 3; ++i) {
        if (!near(a.clipMin[i], b.clipMin[i], tol)) return "clip_min[" + std::to_string(i) + "]";
        if (!near(a.clipMax[i], b.clipMax[i], tol)) return "clip_max[" + std::to_string(i) + "]";
    }
    if (!near(a.ertThreshold, b.ertThreshold, tol)) return "ert_threshold";
    if (a.shading != b.shading) return "shading";
    if (a.clutterRemoval != b.clutterRemoval) return "clutter_removal";
    if (a.mipDimension != b.mipDimension) return "mip_dimension";
    if (a.emptySpaceSkipping != b.emptySpaceSkipping) return "empty_space_skipping";
    for (int i = 0; i < 4; ++i)
        if (!near(a.background[i], b.background[i], 1.0 / 65535.0 + 1e-9)) return "background";
    return fullDataDifference(a.fullData, b.fullData, tol);
}

// Test classes register themselves here; UiTestMain runs one (by class name) or all.
struct TestRegistry {
    static std::vector<std::function<QObject*()>>& factories() {
        static std::vector<std::function<QObject*()>> f;
        return f;
    }
    explicit TestRegistry(std::function<QObject*()> f) { factories().push_back(std::move(f)); }
};

} // namespace mvr::uitest

#define MVR_UI_TEST(Class) static const mvr::uitest::TestRegistry registry##Class([]() -> QObject* { return new Class; })
