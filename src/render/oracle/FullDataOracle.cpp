#include "render/oracle/FullDataOracle.h"

#include "core/Color.h"
#include "core/Error.h"
#include "core/TfTextures.h"
#include "pipeline/CpuSampleCollector.h"
#include "pipeline/RayPlanner.h"
#include "render/oracle/ClassificationOracle.h"
#include "render/oracle/PlainEstimator.h"

#include <algorithm>
#include <cmath>

namespace mvr::oracle {

std::vector<float> renderFullData(const Scene& scene, const Camera& camera, int width, int height) {
    if (!scene.volume || !scene.embedding) throw InputError("<scene>", "volume/embedding", "loaded scene data");
    if (scene.settings.mode != RenderMode::Full)
        throw InputError("<scene>", "settings.mode", "full", std::string(renderModeName(scene.settings.mode)));
    const RenderSettings& st = scene.settings;
    pipeline::ViewSpec view;
    view.camera = camera;
    view.width = width;
    view.height = height;
    view.clipMin = st.clipMin;
    view.clipMax = st.clipMax;
    view.step = st.stepSize;
    view.volumeSize = scene.volume->size();
    const pipeline::RayPlan plan = pipeline::RayPlanner::plan(view);
    const PlainEstimator estimator(*scene.volume, *scene.embedding, st.fullData);
    const ColorGrid tf(TfOracle(scene.tf), kColorTfSize);
    std::vector<glm::dvec4> acc(std::size_t(width) * std::size_t(height), glm::dvec4(0.0));
    const int dims = scene.volume->dims();
#pragma omp parallel for schedule(dynamic, 4)
    for (std::int64_t r = 0; r < std::int64_t(plan.rays.size()); ++r) {
        const pipeline::PlannedRay& ray = plan.rays[std::size_t(r)];
        std::vector<float> x(static_cast<std::size_t>(dims), 0.f);
        glm::dvec4 a(0.0);
        for (std::int32_t i = 0; i < ray.samples && a.a < st.ertThreshold; ++i) {
            if (pipeline::CpuSampleCollector::sampleAt(*scene.volume, ray.samplePosition(i, st.stepSize), x.data()) <
                0.5f)
                continue; // air: the sample's mask weight
            glm::dvec2 p;
            if (!estimator.estimate(x.data(), p)) continue;
            const glm::vec2 stored(p); // the position cache holds float positions
            const glm::dvec4 c = tf.sample(stored.x, stored.y);
            if (!(c.a > 0.0)) continue;
            const double len = std::min(st.stepSize, ray.tExit - ray.sampleT(i, st.stepSize));
            const double alpha = c.a >= 1.0 ? 1.0 : 1.0 - std::pow(1.0 - c.a, len);
            const double w = (1.0 - a.a) * alpha;
            a += glm::dvec4(w * glm::dvec3(c), w);
        }
        acc[std::size_t(ray.pixel)] = a;
    }
    std::vector<float> out(acc.size() * 4);
    for (std::size_t i = 0; i < acc.size(); ++i) {
        const glm::dvec4 c = overBackground(acc[i], st.background);
        for (int k = 0; k < 4; ++k) out[4 * i + std::size_t(k)] = float(c[k]);
    }
    return out;
}

} // namespace mvr::oracle
