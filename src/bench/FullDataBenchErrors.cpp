#include "bench/FullDataBenchErrors.h"

#include "core/Color.h"
#include "pipeline/Footprint.h"
#include "pipeline/RayCompositor.h"

#include <algorithm>
#include <cmath>

namespace mvr::bench {

namespace {
int regionOf(const MaterialIdImage& ids, const glm::vec2& p) {
    if (pipeline::isAir(p)) return -1;
    return ids.at(texelIndex(p.x, ids.size), texelIndex(p.y, ids.size));
}
} // namespace

ErrorStats compareWithTruth(const pipeline::RayPlan& plan, const std::vector<glm::vec2>& pos,
                            const std::vector<std::int32_t>& known, const std::vector<glm::vec2>& truth,
                            const pipeline::ColorRayCompositor& comp, const MaterialIdImage& ids, const glm::dvec4& bg,
                            const pipeline::TightCellMap* tight, VolumeSize size) {
    ErrorStats e;
    std::int64_t differ = 0, relevant = 0, over = 0;
    double absSum = 0;
    for (std::size_t r = 0; r < plan.rays.size(); ++r) {
        const pipeline::PlannedRay& ray = plan.rays[r];
        const glm::vec2* t = truth.data() + ray.firstSample;
        const glm::vec2* p = pos.data() + ray.firstSample;
        pipeline::CompositeState st;
        comp.advance(st, ray, t, ray.samples, true);
        const std::int32_t last = st.terminated ? st.next : ray.samples; // samples [0, last) matter
        for (std::int32_t i = 0; i < last; ++i) {
            if (pipeline::isAir(t[i])) continue;
            ++relevant;
            const bool unresolved = i >= known[r];
            const bool wrong = unresolved || regionOf(ids, p[i]) != regionOf(ids, t[i]);
            differ += wrong;
            e.unresolved += unresolved;
            if (tight && tight->tight(pipeline::cellOf(ray.samplePosition(i, plan.view.step), size))) {
                ++e.relevantTight;
                e.differTight += wrong && !unresolved;
            }
        }
        const glm::dvec4 a = overBackground(st.acc, bg), b = overBackground(comp.composite(ray, p, known[r]), bg);
        double m = 0;
        for (int k = 0; k < 3; ++k) {
            absSum += std::abs(a[k] - b[k]);
            m = std::max(m, std::abs(a[k] - b[k]));
        }
        over += m > 2.0 / 255.0;
    }
    e.relevant = relevant;
    e.differ = differ;
    e.region = relevant ? double(differ) / double(relevant) : 0.0;
    e.meanAbs = plan.rays.empty() ? 0.0 : absSum / (3.0 * double(plan.rays.size()));
    e.over = plan.rays.empty() ? 0.0 : double(over) / double(plan.rays.size());
    return e;
}

} // namespace mvr::bench
