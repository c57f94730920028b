// The pipeline end to end on small phantoms against the exact CPU oracle: batches, waves,
// cancellation, the cache key and the reference-plugin bugs of docs/decisions.md D3, D7, D8, D9, D10.
#include "PipelineTestUtil.h"

#include "ann/MixtureSearch.h"
#include "core/derived/VoxelTables.h"
#include "pipeline/MaterialRayCompositor.h"
#include "pipeline/Footprint.h"
#include "pipeline/PositionCacheKey.h"
#include "pipeline/PositionField.h"

#include <atomic>
#include <filesystem>
#include <future>

using namespace mvr;
using namespace mvr::pipeline;
using namespace mvr::pipeline::test;

namespace {

std::vector<glm::vec2> runToEnd(const SmallScene& s, const FullDataParams& p, const ViewSpec& v,
                                FullDataPipeline& pipe, const RayCompositor* comp = nullptr) {
    pipe.prepare(s.volume, s.embedding, p, v);
    pipe.setCompositor(comp, 1);
    EXPECT_TRUE(pipe.run());
    return pipe.cache().positions();
}

int regionOf(const MaterialIdImage& ids, const glm::vec2& p) {
    if (isAir(p)) return -1;
    return ids.at(texelIndex(p.x, ids.size), texelIndex(p.y, ids.size));
}

// The TF with every region's alpha set to `a`.
TransferFunction withAlpha(TransferFunction tf, float a) {
    for (int i = 0; i < tf.regionCount(); ++i) {
        Rgba c = tf.region(i).color;
        c.a = a;
        tf.setRegionColor(i, c);
    }
    return tf;
}

} // namespace

TEST(FullDataPipeline, ExactBackendReproducesTheOracle) {
    const SmallScene s = smallPhantom(14, 4);
    const FullDataParams p = exactParams(8);
    const ViewSpec v = viewOf(*s.volume, 24, 20);
    FullDataPipeline pipe;
    const auto pos = runToEnd(s, p, v, pipe);
    const auto oracle = oraclePositions(*s.volume, *s.embedding, pipe.cache().plan(), p);
    ASSERT_EQ(pos.size(), oracle.size());
    EXPECT_EQ(compareWithOracle(pos, oracle), "");
    std::int64_t air = 0;
    for (std::size_t i = 0; i < pos.size(); ++i) {
        EXPECT_EQ(isAir(pos[i]), isAir(oracle[i])) << "sample " << i;
        air += isAir(pos[i]);
    }
    EXPECT_GT(air, 0);
    EXPECT_LT(air, std::int64_t(pos.size()));
    // Planned == collected for every ray (docs/decisions.md D3): every slot was written, none beyond.
    for (std::size_t r = 0; r < pipe.cache().plan().rays.size(); ++r)
        EXPECT_EQ(pipe.cache().resolved(r), pipe.cache().plan().rays[r].samples);
    for (const glm::vec2& q : pos) EXPECT_NE(q.x, kUnresolvedPosition);
    EXPECT_EQ(pipe.stats().counts.total(), pipe.cache().plan().totalSamples);
}

TEST(FullDataPipeline, TinyMemoryBudgetGivesManyBatchesAndTheSamePositions) {
    const SmallScene s = smallPhantom(14, 4);
    const ViewSpec v = viewOf(*s.volume, 24, 20);
    FullDataParams p = exactParams(4);
    FullDataPipeline big, tiny;
    const auto a = runToEnd(s, p, v, big);
    p.memoryBudgetMB = 1;
    tiny.setMaxPositionBytes(8 * 300); // ≤ 300 samples per batch
    const auto b = runToEnd(s, p, v, tiny);
    EXPECT_EQ(big.cache().batches().size(), 1u);
    EXPECT_GT(tiny.cache().batches().size(), 10u);
    EXPECT_EQ(a, b);
}

TEST(FullDataPipeline, DefaultPresetAgreesWithExactSearchOnTfRegions) {
    // The shipped default (hnswlib, its k/ef, MST, tight cells, wave ERT …) against exact search
    // with the same estimator: ≥ 99 % of the non-air samples it resolved land in the same TF region.
    const SmallScene s = smallPhantom(16, 6);
    const ViewSpec v = viewOf(*s.volume, 32, 32);
    FullDataParams p = FullDataParams::defaults();
    p.exactMaxPoints = 0; // the graph search, not the small-volume exact rule
    p.indexCache = tempCacheFolder();
    p.threads = 1; // deterministic hnswlib build
    p.fieldFactor = 0;
    const ColorTfImage tf = rasterizeColorTf(s.tf);
    const MaterialIdImage ids = rasterizeMaterialIds(s.tf);
    const ColorRayCompositor comp(tf, v.step, 0.99);
    FullDataPipeline pipe;
    const auto pos = runToEnd(s, p, v, pipe, &comp);
    const auto oracle = oraclePositions(*s.volume, *s.embedding, pipe.cache().plan(), p);
    std::int64_t same = 0, n = 0;
    for (std::size_t r = 0; r < pipe.cache().plan().rays.size(); ++r) {
        const PlannedRay& ray = pipe.cache().plan().rays[r];
        for (std::int32_t i = 0; i < pipe.cache().resolved(r); ++i) {
            const glm::vec2 o = oracle[std::size_t(ray.firstSample + i)];
            if (isAir(o)) continue;
            ++n;
            same += regionOf(ids, pos[std::size_t(ray.firstSample + i)]) == regionOf(ids, o);
        }
    }
    ASSERT_GT(n, 1000);
    EXPECT_GE(double(same) / double(n), 0.99) << same << " of " << n;
}

TEST(FullDataPipeline, WaveErtGivesTheSameImageWithFewerSearches) {
    const SmallScene s = smallPhantom(16, 4);
    const ViewSpec v = viewOf(*s.volume, 24, 24, 0.5);
    const TransferFunction tf = withAlpha(s.tf, 0.9f); // opaque enough that rays terminate
    const ColorTfImage img = rasterizeColorTf(tf);
    const ColorRayCompositor comp(img, v.step, 0.99);
    FullDataParams p = exactParams(4);
    FullDataPipeline plain, waves;
    runToEnd(s, p, v, plain, &comp);
    p.waveErt = true;
    waves.setWaveLength(4);
    runToEnd(s, p, v, waves, &comp);
    EXPECT_GT(waves.stats().retiredRays, 0);
    EXPECT_LT(waves.stats().counts.searched, plain.stats().counts.searched);
    EXPECT_LE(maxColorDiff(compositeCache(comp, plain.cache()), compositeCache(comp, waves.cache())), 1e-12);
}

TEST(FullDataPipeline, TfEditAfterWaveErtResumesRaysThatAreNoLongerOpaque) {
    const SmallScene s = smallPhantom(16, 4);
    const ViewSpec v = viewOf(*s.volume, 20, 20, 0.5);
    const TransferFunction opaque = withAlpha(s.tf, 0.95f), clear = withAlpha(s.tf, 0.02f);
    const ColorTfImage a = rasterizeColorTf(opaque), b = rasterizeColorTf(clear);
    const ColorRayCompositor ca(a, v.step, 0.99), cb(b, v.step, 0.99);
    FullDataParams p = exactParams(4);
    p.waveErt = true;
    FullDataPipeline pipe;
    pipe.setWaveLength(4);
    runToEnd(s, p, v, pipe, &ca);
    const std::int64_t searchedBefore = pipe.stats().counts.searched;
    ASSERT_GT(pipe.stats().retiredRays, 0);
    // The TF edit keeps the cache (no new run) but resumes the rays that became transparent.
    EXPECT_FALSE(pipe.prepare(s.volume, s.embedding, p, v));
    pipe.setCompositor(&cb, 2);
    EXPECT_GT(pipe.stats().resumedRays, 0);
    EXPECT_FALSE(pipe.done());
    EXPECT_TRUE(pipe.run());
    EXPECT_GT(pipe.stats().counts.searched, searchedBefore);
    FullDataPipeline fresh;
    runToEnd(s, p, v, fresh, &cb);
    EXPECT_LE(maxColorDiff(compositeCache(cb, pipe.cache()), compositeCache(cb, fresh.cache())), 1e-12);
}

namespace {

// Every retired ray's resolved prefix reaches α ≥ `alpha`; the unretired ones are complete.
void expectRetiredAt(const PositionCache& c, const RayCompositor& comp, double alpha) {
    for (std::size_t r = 0; r < c.plan().rays.size(); ++r) {
        const PlannedRay& ray = c.plan().rays[r];
        if (!c.retired(r)) {
            EXPECT_EQ(c.resolved(r), ray.samples) << "ray " << r;
            continue;
        }
        CompositeState st;
        comp.advanceTo(st, ray, c.rayPositions(r), c.resolved(r), false, alpha);
        EXPECT_TRUE(st.terminated) << "ray " << r << " retired at α " << st.acc.a;
    }
}

} // namespace

TEST(FullDataPipeline, RetireFactorResolvesPastTheErtThresholdAndKeepsTheImage) {
    const SmallScene s = smallPhantom(16, 4);
    const ViewSpec v = viewOf(*s.volume, 24, 24, 0.5);
    const TransferFunction tf = withAlpha(s.tf, 0.6f); // rays take a few samples from α 0.99 to 0.999
    const ColorTfImage img = rasterizeColorTf(tf);
    const ColorRayCompositor comp(img, v.step, 0.99);
    FullDataParams p = exactParams(4);
    FullDataPipeline plain;
    runToEnd(s, p, v, plain, &comp);
    p.waveErt = true;
    p.retireFactor = 1.0;
    FullDataPipeline atErt, past;
    atErt.setWaveLength(2);
    runToEnd(s, p, v, atErt, &comp);
    p.retireFactor = 0.1;
    past.setWaveLength(2);
    runToEnd(s, p, v, past, &comp);
    ASSERT_GT(atErt.stats().retiredRays, 0);
    ASSERT_GT(past.stats().retiredRays, 0);
    expectRetiredAt(atErt.cache(), comp, 0.99);
    expectRetiredAt(past.cache(), comp, 1.0 - 0.1 * 0.01);
    // Further along every ray, strictly further on some, the same positions where both resolved.
    std::int64_t extra = 0;
    const PositionCache &a = atErt.cache(), &b = past.cache();
    for (std::size_t r = 0; r < a.plan().rays.size(); ++r) {
        ASSERT_GE(b.resolved(r), a.resolved(r)) << "ray " << r;
        extra += b.resolved(r) - a.resolved(r);
        for (std::int32_t i = 0; i < a.resolved(r); ++i) ASSERT_EQ(a.rayPositions(r)[i], b.rayPositions(r)[i]);
    }
    EXPECT_GT(extra, 0);
    EXPECT_GT(past.stats().counts.searched + past.stats().counts.tight, atErt.stats().counts.searched + atErt.stats().counts.tight);
    // Compositing still stops at the ERT threshold: the image is the one without retirement.
    EXPECT_LE(maxColorDiff(compositeCache(comp, plain.cache()), compositeCache(comp, b)), 1e-12);
    EXPECT_LE(maxColorDiff(compositeCache(comp, a), compositeCache(comp, b)), 1e-12);
}

TEST(FullDataPipeline, ALowerRetireFactorKeepsTheCacheAndResumesRetiredRays) {
    const SmallScene s = smallPhantom(16, 4);
    const ViewSpec v = viewOf(*s.volume, 20, 20, 0.5);
    const TransferFunction tf = withAlpha(s.tf, 0.6f);
    const ColorTfImage img = rasterizeColorTf(tf);
    const ColorRayCompositor comp(img, v.step, 0.99);
    FullDataParams p = exactParams(4);
    p.waveErt = true;
    FullDataPipeline pipe;
    pipe.setWaveLength(2);
    runToEnd(s, p, v, pipe, &comp);
    ASSERT_GT(pipe.stats().retiredRays, 0);
    const std::vector<glm::dvec4> before = compositeCache(comp, pipe.cache());
    // The retirement threshold is not a position input: the cache is kept, the same compositor
    // revision re-checks the retired rays against the new threshold.
    p.retireFactor = 0.05;
    EXPECT_FALSE(pipe.prepare(s.volume, s.embedding, p, v));
    pipe.setCompositor(&comp, 1);
    EXPECT_GT(pipe.stats().resumedRays, 0);
    EXPECT_FALSE(pipe.done());
    EXPECT_TRUE(pipe.run());
    expectRetiredAt(pipe.cache(), comp, 1.0 - 0.05 * 0.01);
    EXPECT_LE(maxColorDiff(before, compositeCache(comp, pipe.cache())), 1e-12);
    // Without a setCompositor call the next step applies a changed factor as well.
    p.retireFactor = 0.01;
    EXPECT_FALSE(pipe.prepare(s.volume, s.embedding, p, v));
    const std::int64_t resumed = pipe.stats().resumedRays;
    pipe.step();
    EXPECT_GT(pipe.stats().resumedRays, resumed);
    EXPECT_TRUE(pipe.run());
    expectRetiredAt(pipe.cache(), comp, 1.0 - 0.01 * 0.01);
}

TEST(FullDataPipeline, RefineSearchesWideSpreadSamplesAgainAndMovesTowardsExactSearch) {
    const SmallScene s = smallPhantom(16, 6);
    const ViewSpec v = viewOf(*s.volume, 32, 32);
    FullDataParams p = FullDataParams::defaults();
    p.exactMaxPoints = 0; // hnswlib, not the small-volume exact rule
    p.indexCache = tempCacheFolder();
    p.threads = 1;
    p.ef = 4;  // a weak search, so that a second one has something to find
    p.refineSpread = 0.0;
    p.waveErt = false;
    const MaterialIdImage ids = rasterizeMaterialIds(s.tf);
    auto agreement = [&](const FullDataParams& q, FullDataPipeline& pipe) {
        const auto pos = runToEnd(s, q, v, pipe);
        const auto oracle = oraclePositions(*s.volume, *s.embedding, pipe.cache().plan(), q);
        std::int64_t same = 0, n = 0;
        for (std::size_t i = 0; i < pos.size(); ++i) {
            if (isAir(oracle[i])) continue;
            ++n;
            same += regionOf(ids, pos[i]) == regionOf(ids, oracle[i]);
        }
        return double(same) / double(std::max<std::int64_t>(n, 1));
    };
    FullDataPipeline off, wide, never;
    const double a0 = agreement(p, off);
    EXPECT_EQ(off.stats().counts.refined, 0);
    FullDataParams q = p;
    q.refineSpread = 0.02;
    q.refineEf = 256; // far above what 4 096 points need
    const double a1 = agreement(q, wide);
    EXPECT_GT(wide.stats().counts.refined, 0);
    EXPECT_LE(wide.stats().counts.refined, wide.stats().counts.searched);
    EXPECT_GT(a1, a0 + 0.02) << a0 << " → " << a1 << ", " << wide.stats().counts.refined << " searched twice";
    // A spread no pair of neighbours reaches, or a second ef no wider than the first: nothing
    // is searched twice, the positions are the ones without it.
    q.refineSpread = 1.0;
    const auto same = runToEnd(s, q, v, never);
    EXPECT_EQ(never.stats().counts.refined, 0);
    EXPECT_EQ(same, off.cache().positions());
    FullDataPipeline narrow;
    q.refineSpread = 0.02;
    q.refineEf = p.ef;
    EXPECT_EQ(runToEnd(s, q, v, narrow), off.cache().positions());
    EXPECT_EQ(narrow.stats().counts.refined, 0);
}

TEST(FullDataPipeline, CancelledRunStaysConsistentAndResumesToTheSameResult) {
    const SmallScene s = smallPhantom(14, 4);
    const ViewSpec v = viewOf(*s.volume, 24, 20);
    FullDataParams p = exactParams(4);
    p.memoryBudgetMB = 1;
    FullDataPipeline ref;
    ref.setMaxPositionBytes(8 * 400);
    const auto want = runToEnd(s, p, v, ref);

    FullDataPipeline pipe;
    pipe.setMaxPositionBytes(8 * 400);
    int calls = 0;
    pipe.setProgress([&](double, const std::string& stage) {
        if (stage == "positions" && ++calls == 3) pipe.requestCancel(); // from "another thread"
    });
    EXPECT_TRUE(pipe.prepare(s.volume, s.embedding, p, v));
    EXPECT_FALSE(pipe.run());
    const PositionCache& c = pipe.cache();
    EXPECT_FALSE(c.complete());
    EXPECT_GT(c.doneSamples(), 0);
    // Consistent: exactly the resolved prefixes are written, and they are correct already.
    for (std::size_t r = 0; r < c.plan().rays.size(); ++r) {
        const PlannedRay& ray = c.plan().rays[r];
        for (std::int32_t i = 0; i < ray.samples; ++i) {
            const glm::vec2 q = c.positions()[std::size_t(ray.firstSample + i)];
            if (i < c.resolved(r)) {
                EXPECT_EQ(q, want[std::size_t(ray.firstSample + i)]);
            } else {
                EXPECT_EQ(q.x, kUnresolvedPosition);
            }
        }
    }
    // The next run with the same inputs resumes (no new run) and ends with the same positions.
    EXPECT_FALSE(pipe.prepare(s.volume, s.embedding, p, v));
    EXPECT_TRUE(pipe.run());
    EXPECT_EQ(pipe.cache().positions(), want);
}

TEST(FullDataPipeline, ViewChangeDuringARunStartsAFreshPlan) {
    // docs/decisions.md D9: in the reference plugin a resize or camera move during a run reused
    // stale pixel lists.
    const SmallScene s = smallPhantom(14, 4);
    FullDataParams p = exactParams(4);
    p.memoryBudgetMB = 1;
    FullDataPipeline pipe;
    pipe.setMaxPositionBytes(8 * 300);
    ViewSpec big = viewOf(*s.volume, 30, 30);
    EXPECT_TRUE(pipe.prepare(s.volume, s.embedding, p, big));
    pipe.step();
    pipe.step();
    ViewSpec small = viewOf(*s.volume, 9, 7, 0.5, 1.1);
    EXPECT_TRUE(pipe.prepare(s.volume, s.embedding, p, small));
    EXPECT_EQ(pipe.cache().plan().view.width, 9);
    for (const PlannedRay& r : pipe.cache().plan().rays) EXPECT_LT(r.pixel, 9 * 7);
    EXPECT_TRUE(pipe.run());
    FullDataPipeline fresh;
    fresh.setMaxPositionBytes(8 * 300);
    EXPECT_EQ(runToEnd(s, p, small, fresh), pipe.cache().positions());
}

TEST(FullDataPipeline, EmptyViewCompletesWithoutBatches) {
    const SmallScene s = smallPhantom(8, 2);
    ViewSpec v = viewOf(*s.volume, 16, 16);
    v.camera.target = v.camera.eye + (v.camera.eye - v.camera.target); // looking away
    FullDataPipeline pipe;
    EXPECT_TRUE(pipe.prepare(s.volume, s.embedding, exactParams(2), v));
    EXPECT_TRUE(pipe.cache().batches().empty());
    const StepReport r = pipe.step();
    EXPECT_TRUE(r.done);
    EXPECT_FALSE(r.batch.has_value());
    EXPECT_DOUBLE_EQ(pipe.progress(), 1.0);
}

TEST(FullDataPipeline, KIsARealSetting) {
    // docs/decisions.md D7: in the reference plugin k was 1 or 9 depending on the shading toggle.
    // Here k alone decides, and the render settings' shading flag is not an input of the pipeline at all.
    const SmallScene s = smallPhantom(12, 4);
    const ViewSpec v = viewOf(*s.volume, 16, 16);
    FullDataPipeline a, b, c;
    FullDataParams p1 = exactParams(1), p5 = exactParams(5);
    const auto k1 = runToEnd(s, p1, v, a), k5 = runToEnd(s, p5, v, b);
    EXPECT_NE(k1, k5);
    EXPECT_EQ(compareWithOracle(k1, oraclePositions(*s.volume, *s.embedding, a.cache().plan(), p1)), "");
    EXPECT_EQ(compareWithOracle(k5, oraclePositions(*s.volume, *s.embedding, b.cache().plan(), p5)), "");
    RenderSettings shaded;
    shaded.shading = true;
    shaded.fullData = p5;
    EXPECT_EQ(runToEnd(s, shaded.fullData, v, c), k5);
}

TEST(FullDataPipeline, CacheKeyHasEveryPositionInputAndNothingElse) {
    // docs/decisions.md D8/D9 (the reference's keys missed their inputs), for the position cache.
    const SmallScene s = smallPhantom(10, 3);
    const ViewSpec v = viewOf(*s.volume, 12, 10);
    const FullDataParams p = exactParams(4);
    FullDataPipeline pipe;
    EXPECT_TRUE(pipe.prepare(s.volume, s.embedding, p, v));
    EXPECT_TRUE(pipe.run());
    // Same inputs, and changes that do not move positions: the cache is kept.
    EXPECT_FALSE(pipe.prepare(s.volume, s.embedding, p, v));
    FullDataParams q = p;
    q.threads = 1;
    q.memoryBudgetMB = 7;
    q.skipMasked = !p.skipMasked;
    q.nprobe = 3; // not a parameter of the exact backend
    q.retireFactor = 0.3; // how far rays are resolved, not what is resolved
    q.fieldFactor = 0;
    EXPECT_FALSE(pipe.prepare(s.volume, s.embedding, q, v));
    EXPECT_TRUE(pipe.done());
    // Every position input invalidates.
    auto changes = [&](auto edit) {
        FullDataPipeline fresh;
        fresh.prepare(s.volume, s.embedding, p, v);
        FullDataParams pp = p;
        ViewSpec vv = v;
        auto vol = s.volume;
        auto emb = s.embedding;
        edit(pp, vv, vol, emb);
        return fresh.prepare(vol, emb, pp, vv);
    };
    using P = FullDataParams;
    using V = ViewSpec;
    using Vol = std::shared_ptr<const Volume>;
    using Emb = std::shared_ptr<const Embedding>;
    EXPECT_TRUE(changes([](P& pp, V&, Vol&, Emb&) { pp.k = 5; }));
    EXPECT_TRUE(changes([](P& pp, V&, Vol&, Emb&) { pp.aggregation = Aggregation::Median; }));
    EXPECT_TRUE(changes([](P& pp, V&, Vol&, Emb&) { pp.mstSlack = 0.3; }));
    EXPECT_TRUE(changes([](P& pp, V&, Vol&, Emb&) { pp.mstFilter = !pp.mstFilter; }));
    EXPECT_TRUE(changes([](P& pp, V&, Vol&, Emb&) { pp.skipTightCells = true; }));
    EXPECT_TRUE(changes([](P& pp, V&, Vol&, Emb&) { pp.seedFromCorner = true; }));
    EXPECT_TRUE(changes([](P&, V& vv, Vol&, Emb&) { vv.width = 13; }));
    EXPECT_TRUE(changes([](P&, V& vv, Vol&, Emb&) { vv.step = 0.25; }));
    EXPECT_TRUE(changes([](P&, V& vv, Vol&, Emb&) { vv.clipMax.x = 0.9; }));
    EXPECT_TRUE(changes([](P&, V& vv, Vol&, Emb&) { vv.camera.eye.x += 0.01; }));
    EXPECT_TRUE(changes([](P&, V&, Vol& vol, Emb&) {
        std::vector<float> values(vol->values().begin(), vol->values().end());
        values[0] += 0.5f; // other data of the same shape (a copy would share the revision)
        auto changed = std::make_shared<Volume>(vol->size(), vol->dims(), values);
        changed->setMask(vol->mask());
        vol = changed;
    }));
    EXPECT_TRUE(changes([](P&, V&, Vol&, Emb& emb) { emb = std::make_shared<const Embedding>(emb->rawCopy()); }));
    FullDataParams h = p, h2 = p;
    h.backend = h2.backend = AnnBackend::Hnsw;
    h2.ef = h.ef + 1;
    EXPECT_NE(PositionCacheKey::positionParams(h), PositionCacheKey::positionParams(h2));
    h.refineSpread = 0.0; // off
    h2 = h;
    h2.k = h.k = 2;
    h2.refineSpread = 0.1;
    h2.refineEf = h.ef + 8;
    EXPECT_NE(PositionCacheKey::positionParams(h), PositionCacheKey::positionParams(h2));
    h2.refineEf = h.ef; // no wider than ef: it does nothing
    EXPECT_EQ(PositionCacheKey::positionParams(h), PositionCacheKey::positionParams(h2));
    // The corner seeds' coherence test uses the embedding threshold too, tight cells on or off.
    h2 = h;
    h2.skipTightCells = false;
    h2.seedFromCorner = true;
    FullDataParams h3 = h2;
    h3.tightCellEmbeddingEps = h2.tightCellEmbeddingEps + 0.05;
    EXPECT_NE(PositionCacheKey::positionParams(h2), PositionCacheKey::positionParams(h3));
    h2.seedFromCorner = h3.seedFromCorner = false; // neither strategy: it is not an input
    EXPECT_EQ(PositionCacheKey::positionParams(h2), PositionCacheKey::positionParams(h3));
    h2 = h;
    h2.nprobe = h.nprobe + 5; // an IVF parameter does not matter to hnswlib
    EXPECT_EQ(PositionCacheKey::positionParams(h), PositionCacheKey::positionParams(h2));
}

TEST(FullDataPipeline, SmallVolumesAreSearchedExactlyUpToExactMaxPoints) {
    const SmallScene s = smallPhantom(12, 4);
    const ViewSpec v = viewOf(*s.volume, 16, 14);
    const std::int64_t unmasked = s.volume->voxelCount() - s.volume->maskedCount();
    ASSERT_GT(unmasked, 10);
    FullDataParams p = exactParams(2);
    p.backend = AnnBackend::Hnsw;
    p.M = 4;
    p.efConstruction = 8;
    p.ef = 2; // a poor graph search, so exact and approximate answers differ
    p.exactMaxPoints = int(unmasked) - 1;
    FullDataPipeline graph;
    const auto approx = runToEnd(s, p, v, graph);
    EXPECT_EQ(graph.resources().index().index->backend(), AnnBackend::Hnsw);
    p.exactMaxPoints = int(unmasked);
    FullDataPipeline small;
    const auto exact = runToEnd(s, p, v, small);
    EXPECT_EQ(small.resources().index().index->backend(), AnnBackend::FaissFlat);
    // The same positions as asking for faiss Flat by name.
    FullDataParams flat = p;
    flat.backend = AnnBackend::FaissFlat;
    flat.exactMaxPoints = 0;
    FullDataPipeline named;
    EXPECT_EQ(exact, runToEnd(s, flat, v, named));
    // And the exact search's answer: within float rounding of the brute-force oracle everywhere.
    const auto oracle = oraclePositions(*s.volume, *s.embedding, small.cache().plan(), p);
    ASSERT_EQ(exact.size(), oracle.size());
    std::int64_t differ = 0, approxDiffer = 0;
    for (std::size_t i = 0; i < exact.size(); ++i) {
        differ += glm::length(exact[i] - oracle[i]) > 1e-4f;
        approxDiffer += glm::length(approx[i] - oracle[i]) > 1e-4f;
    }
    // faiss computes distances through BLAS: a near tie can come out the other way, rarely.
    EXPECT_LE(differ, std::int64_t(exact.size()) / 200) << "of " << exact.size();
    EXPECT_GT(approxDiffer, 5 * differ + 5) << "of " << exact.size(); // the rule changed something
    // The cache key holds the search that runs: a change of the rule that changes the backend is
    // a new key, asking for faiss Flat by name is the same one.
    FullDataParams below = p;
    below.exactMaxPoints = int(unmasked) - 1;
    EXPECT_NE(PositionCacheKey::make(v, *s.volume, *s.embedding, p, 1).search,
              PositionCacheKey::make(v, *s.volume, *s.embedding, below, 1).search);
    EXPECT_EQ(PositionCacheKey::make(v, *s.volume, *s.embedding, p, 1).search,
              PositionCacheKey::make(v, *s.volume, *s.embedding, flat, 1).search);
}

// Exact search on faiss Flat with k 2, shared per cell (ann::MixtureSearch) or per sample.
FullDataParams flatParams(bool mixture) {
    FullDataParams p = exactParams(2);
    p.backend = AnnBackend::FaissFlat;
    p.mixtureSearch = mixture;
    return p;
}

TEST(FullDataPipeline, ExactSearchesSharedPerCellGiveTheBruteForceNeighbours) {
    // D 24 over ≤ 8 corners: ann::MixtureSearch pays from 25 samples per cell, which a 64 × 56
    // view of an 8³ volume has in most searched cells; the phantom's mask gives masked corners.
    const SmallScene s = smallPhantom(8, 24);
    ASSERT_GT(s.volume->maskedCount(), 0);
    const ViewSpec v = viewOf(*s.volume, 64, 56);
    FullDataParams p = flatParams(false);
    FullDataPipeline plain;
    const auto a = runToEnd(s, p, v, plain);
    EXPECT_EQ(plain.stats().counts.byCell, 0);
    EXPECT_EQ(plain.resources().mixture(), nullptr);
    p.mixtureSearch = true;
    FullDataPipeline shared;
    const auto b = runToEnd(s, p, v, shared);
    ASSERT_NE(shared.resources().mixture(), nullptr);
    EXPECT_GT(shared.stats().counts.byCell, shared.stats().counts.searched / 2) << shared.stats().counts.searched;

    const auto oracle = oraclePositions(*s.volume, *s.embedding, shared.cache().plan(), p);
    ASSERT_EQ(b.size(), oracle.size());
    std::int64_t differ = 0, differPlain = 0, onlyShared = 0, searched = 0;
    for (std::size_t i = 0; i < b.size(); ++i) {
        const bool bad = glm::length(b[i] - oracle[i]) > 1e-4f, badPlain = glm::length(a[i] - oracle[i]) > 1e-4f;
        differ += bad;
        differPlain += badPlain;
        onlyShared += bad && !badPlain;
        searched += oracle[i] != glm::vec2(kAirPosition);
    }
    ASSERT_GT(searched, 1000);
    // faiss Flat's BLAS distances can turn a near (or exact) tie the other way; the rows shared per
    // cell re-measure with the oracle's formula, so they add no difference of their own.
    EXPECT_LE(differPlain, searched / 200) << "of " << searched;
    EXPECT_LE(differ, differPlain) << "of " << searched;
    EXPECT_LE(onlyShared, 1) << "of " << searched;
    // On faiss Flat it is part of the position cache key; where it cannot run it is not.
    FullDataParams off = p;
    off.mixtureSearch = false;
    EXPECT_NE(PositionCacheKey::make(v, *s.volume, *s.embedding, p, 1).search,
              PositionCacheKey::make(v, *s.volume, *s.embedding, off, 1).search);
    p.backend = off.backend = AnnBackend::Hnsw;
    EXPECT_EQ(PositionCacheKey::make(v, *s.volume, *s.embedding, p, 1).search,
              PositionCacheKey::make(v, *s.volume, *s.embedding, off, 1).search);
}

TEST(FullDataPipeline, SubBoxesOfCellsGiveTheSameNeighboursAsScanningTheWholeCell) {
    // Hundreds of rows per cell (a 200² view of a 6³ volume): MixtureSearch::restrict narrows the
    // points box by box (the cell, its eighths, …) in the unmasked cells, and every row gets the
    // brute-force neighbours as the rows scanning all points do.
    const SmallScene s = smallPhantom(6, 24);
    const ViewSpec v = viewOf(*s.volume, 200, 200);
    const FullDataParams p = flatParams(true);
    FullDataPipeline shared;
    const auto b = runToEnd(s, p, v, shared);
    const ResolveCounts& c = shared.stats().counts;
    EXPECT_GT(c.inSubBox, c.byCell / 4) << "of " << c.byCell << " rows shared per cell";
    const auto oracle = oraclePositions(*s.volume, *s.embedding, shared.cache().plan(), p);
    ASSERT_EQ(b.size(), oracle.size());
    std::int64_t differ = 0, searched = 0;
    for (std::size_t i = 0; i < b.size(); ++i) {
        differ += glm::length(b[i] - oracle[i]) > 1e-4f;
        searched += oracle[i] != glm::vec2(kAirPosition);
    }
    ASSERT_GT(searched, 20000);
    EXPECT_LE(differ, searched / 2000) << "of " << searched; // only exact ties may go the other way
}

TEST(FullDataPipeline, KAboveTheSharedSearchsLimitSearchesEachSampleInstead) {
    // Settings allow k up to 256, MixtureSearch up to kMaxK; above it every sample is searched on
    // its own (before: an exception inside an OpenMP region, std::terminate).
    const SmallScene s = smallPhantom(8, 24);
    const ViewSpec v = viewOf(*s.volume, 24, 20);
    FullDataParams p = exactParams(ann::MixtureSearch::kMaxK + 1);
    p.backend = AnnBackend::FaissFlat;
    p.mixtureSearch = true;
    FullDataPipeline shared;
    const auto a = runToEnd(s, p, v, shared);
    EXPECT_EQ(shared.resources().mixture(), nullptr);
    EXPECT_EQ(shared.stats().counts.byCell, 0);
    EXPECT_GT(shared.stats().counts.searched, 0);
    p.mixtureSearch = false;
    FullDataPipeline plain;
    EXPECT_EQ(runToEnd(s, p, v, plain), a);
    FullDataParams on = p;
    on.mixtureSearch = true;
    EXPECT_EQ(PositionCacheKey::make(v, *s.volume, *s.embedding, p, 1).search,
              PositionCacheKey::make(v, *s.volume, *s.embedding, on, 1).search);
}

TEST(FullDataPipeline, TightCellsInterpolateLikeEmbeddedModeAndSkipSearches) {
    const SmallScene s = smallPhantom(16, 4);
    const ViewSpec v = viewOf(*s.volume, 24, 24);
    FullDataParams p = exactParams(4);
    p.skipTightCells = true;
    p.tightCellDataEps = 0.6;
    p.tightCellEmbeddingEps = 0.2;
    FullDataPipeline pipe;
    const auto pos = runToEnd(s, p, v, pipe);
    EXPECT_GT(pipe.stats().counts.tight, 0);
    const TightCellMap* map = pipe.resources().tightCells();
    ASSERT_NE(map, nullptr);
    const std::vector<float> ev = embeddingVolume(*s.volume, *s.embedding);
    std::int64_t checked = 0;
    for (const PlannedRay& r : pipe.cache().plan().rays)
        for (std::int32_t i = 0; i < r.samples; ++i) {
            const glm::dvec3 x = r.samplePosition(i, v.step);
            const Footprint fp = footprint(x, s.volume->size());
            float w[8];
            if (CpuSampleCollector::sampleAt(*s.volume, x, w) < 0.5f) continue; // air
            if (!map->tight(fp.cell)) continue;
            glm::dvec3 e(0.0);
            for (int c = 0; c < 8; ++c)
                e += fp.weight[c] * glm::dvec3(ev[std::size_t(4 * fp.voxel[c])], ev[std::size_t(4 * fp.voxel[c] + 1)],
                                               ev[std::size_t(4 * fp.voxel[c] + 2)]);
            const glm::vec2 q = pos[std::size_t(r.firstSample + i)];
            EXPECT_NEAR(q.x, e.x / e.z, 1e-6);
            EXPECT_NEAR(q.y, e.y / e.z, 1e-6);
            ++checked;
        }
    EXPECT_EQ(checked, pipe.stats().counts.tight);
}

TEST(FullDataPipeline, MaskedSamplesAreAirAndOnlySearchedWhenAskedTo) {
    const SmallScene s = smallPhantom(14, 4);
    const ViewSpec v = viewOf(*s.volume, 20, 20);
    FullDataParams p = exactParams(2);
    FullDataPipeline skip, search;
    const auto a = runToEnd(s, p, v, skip);
    p.skipMasked = false;
    const auto b = runToEnd(s, p, v, search);
    EXPECT_EQ(a, b); // air either way
    EXPECT_EQ(skip.stats().counts.airSearched, 0);
    EXPECT_GT(search.stats().counts.airSearched, 0);
    EXPECT_EQ(search.stats().counts.airSearched, search.stats().counts.air);
}

TEST(FullDataPipeline, FieldGridPointsHoldTheirResolvedPositions) {
    const SmallScene s = smallPhantom(8, 3);
    FullDataParams p = exactParams(4);
    SearchResources res;
    res.update(*s.volume, *s.embedding, p);
    PositionField field;
    ASSERT_TRUE(field.build(*s.volume, *s.embedding, p, 2, res));
    EXPECT_EQ(field.size(), glm::ivec3(16));
    const ann::VoxelIndexSource src = ann::VoxelIndexSource::fromVolume(*s.volume);
    const std::vector<float> unique = src.gatherUnique(*s.volume);
    ann::ExactIndex index;
    index.build(unique.data(), src.uniqueCount(), s.volume->dims(), src.representatives());
    const LabelPositions lp(*s.volume, *s.embedding, src);
    const PositionEstimator est(EstimatorParams::from(p));
    std::vector<float> x(3);
    std::int64_t labels[4];
    float dist[4];
    for (int z = 0; z < 16; z += 3)
        for (int y = 0; y < 16; y += 2)
            for (int xx = 0; xx < 16; ++xx) {
                const glm::dvec3 q = (glm::dvec3(xx, y, z) + 0.5) / 2.0;
                const float o = CpuSampleCollector::sampleAt(*s.volume, q, x.data());
                const glm::vec2 f = field.positionAt(q);
                if (o < 0.5f) {
                    EXPECT_TRUE(isAir(f));
                    continue;
                }
                index.search(x.data(), 1, 4, labels, dist, 1);
                glm::dvec2 want;
                ASSERT_TRUE(PositionResolver::estimateFromRow(est, lp, labels, dist, 4, want));
                EXPECT_NEAR(f.x, want.x, 1e-6);
                EXPECT_NEAR(f.y, want.y, 1e-6);
            }
}

TEST(MaterialRayCompositor, ClutterRemovalReplacesOneSampleSpikesAndTheLastSamplesCount) {
    // docs/decisions.md D14: in the reference plugin clutter removal never reached material-full,
    // and its last two samples were never composited.
    TransferFunction tf;
    TfRegion a, b;
    a.rectMin = {0.0, 0.0};
    a.rectMax = {0.5, 1.0};
    b.rectMin = {0.5, 0.0};
    b.rectMax = {1.0, 1.0};
    tf.addRegion(a);
    tf.addRegion(b);
    tf.setTransition(1, 1, {1, 0, 0, 0.1f});
    tf.setTransition(2, 2, {0, 1, 0, 0.1f});
    tf.setTransition(1, 2, {0, 0, 1, 0.5f});
    tf.setTransition(2, 1, {1, 1, 0, 0.5f});
    const MaterialIdImage ids = rasterizeMaterialIds(tf, 64);
    const TransitionImage tr = rasterizeTransitions(tf);
    const std::vector<std::uint8_t> voxels(8 * 8 * 8, 1); // every voxel is material 1
    PlannedRay ray;
    ray.origin = {-0.5, 4.0, 4.0};
    ray.dir = {1, 0, 0};
    ray.tEnter = 1.0; // enters through the x = 0.5 face: the ray starts in air
    ray.tExit = 8.0;
    ray.samples = 7;
    // Materials 1 1 1 2 1 1 1: a one-sample spike of material 2 at sample 3.
    std::vector<glm::vec2> pos(7, glm::vec2(0.25f, 0.5f));
    pos[3] = glm::vec2(0.75f, 0.5f);
    const MaterialRayCompositor off(ids, tr, voxels, {8, 8, 8}, false, 1.0, 0.99);
    const MaterialRayCompositor on(ids, tr, voxels, {8, 8, 8}, true, 1.0, 0.99);
    const glm::dvec4 with = on.composite(ray, pos.data(), 7), without = off.composite(ray, pos.data(), 7);
    EXPECT_GT(without.b, 0.1); // the 1→2 interface (blue) shows without clutter removal
    EXPECT_NEAR(with.b, 0.0, 1e-12);
    // With the spike removed: the (transparent) air → 1 interface, then seven interior pieces of 1,
    // the last two included (the reference never composited them).
    const double expectA = 1.0 - std::pow(0.9, 7);
    EXPECT_NEAR(with.a, expectA, 1e-7); // alpha 0.1f is stored as float
    // Incremental == in one go.
    CompositeState st;
    for (std::int32_t k = 1; k <= 7; ++k) on.advance(st, ray, pos.data(), k, k == 7);
    EXPECT_NEAR(st.acc.a, with.a, 1e-12);
}

// The studio's GUI thread asks for the index it already has while a job builds another: it must
// get it at once (the provider used to hold its lock for the whole build).
TEST(IndexProvider, AReadyIndexIsHandedOutWhileAnotherOneBuilds) {
    const SmallScene s = smallPhantom(12, 3);
    FullDataParams a = FullDataParams::defaults();
    a.exactMaxPoints = 0;
    a.indexCache = tempCacheFolder() + "/provider-ready";
    a.threads = 1;
    FullDataParams b = a;
    b.efConstruction = a.efConstruction + 7; // another index
    IndexProvider provider;
    const IndexHandle ready = provider.get(*s.volume, a);
    std::promise<void> inBuild, release;
    std::shared_future<void> go = release.get_future().share();
    bool signalled = false;
    auto job = std::async(std::launch::async, [&] {
        return provider.get(*s.volume, b, [&](double, const std::string& stage) {
            if (stage == "add" && !signalled) {
                signalled = true;
                inBuild.set_value();
                go.wait(); // the build stands still here until the main thread has its answer
            }
        });
    });
    inBuild.get_future().wait();
    auto other = std::async(std::launch::async, [&] { return provider.get(*s.volume, a); });
    const bool prompt = other.wait_for(std::chrono::seconds(20)) == std::future_status::ready;
    release.set_value();
    EXPECT_TRUE(prompt) << "get() of a ready index waited for another index's build";
    EXPECT_EQ(other.get().generation, ready.generation);
    EXPECT_NE(job.get().generation, ready.generation);
}

// A build aborted by its progress callback (ann::Cancelled: a closing window) leaves nothing in
// the provider or the cache folder, and the next request builds it completely.
TEST(IndexProvider, ACancelledBuildLeavesNothingBehind) {
    const SmallScene s = smallPhantom(12, 3);
    FullDataParams p = FullDataParams::defaults();
    p.exactMaxPoints = 0;
    p.indexCache = tempCacheFolder() + "/provider-cancel";
    std::filesystem::remove_all(p.indexCache);
    for (int threads : {1, 2}) {
        p.threads = threads;
        p.efConstruction = 40 + threads; // a fresh index each round
        IndexProvider provider;
        int reportsAfter = 0;
        bool thrown = false;
        EXPECT_THROW(provider.get(*s.volume, p,
                                  [&](double f, const std::string& stage) {
                                      if (thrown) ++reportsAfter;
                                      if (stage == "add" && f > 0.05 && !thrown) {
                                          thrown = true;
                                          throw ann::Cancelled();
                                      }
                                  }),
                     ann::Cancelled);
        EXPECT_TRUE(thrown);
        EXPECT_EQ(reportsAfter, 0) << "the build went on reporting after it was cancelled";
        for (const auto& e : std::filesystem::directory_iterator(p.indexCache))
            ADD_FAILURE() << "left behind: " << e.path();
        const IndexHandle h = provider.get(*s.volume, p);
        EXPECT_FALSE(h.info.loaded);
        EXPECT_TRUE(h.info.saved) << h.info.note;
        EXPECT_EQ(h.index->size(), h.source->uniqueCount());
        std::filesystem::remove_all(p.indexCache);
    }
}

TEST(IndexProvider, IdentityHasTheBuildParametersOnly) {
    const SmallScene s = smallPhantom(10, 3);
    FullDataParams p = FullDataParams::defaults();
    p.exactMaxPoints = 0;
    const std::string a = IndexProvider::identity(p, *s.volume);
    FullDataParams q = p;
    q.ef += 3;
    q.nprobe += 1;
    q.k = 5;
    q.retireFactor = 1.0;
    EXPECT_EQ(IndexProvider::identity(q, *s.volume), a); // how it is searched, not what it is
    q = p;
    q.efConstruction += 1;
    EXPECT_NE(IndexProvider::identity(q, *s.volume), a);
    q = p;
    q.M = 8;
    EXPECT_NE(IndexProvider::identity(q, *s.volume), a);
    q = p;
    q.exactMaxPoints = 1 << 20; // the exact-search rule turns it into faiss Flat
    EXPECT_NE(IndexProvider::identity(q, *s.volume), a);
    EXPECT_EQ(IndexProvider::identity(q, *s.volume).rfind("faiss-flat", 0), 0u) << IndexProvider::identity(q, *s.volume);
}
