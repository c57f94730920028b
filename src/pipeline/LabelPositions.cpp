#include "pipeline/LabelPositions.h"

namespace mvr::pipeline {

LabelPositions::LabelPositions(const Volume& volume, const Embedding& embedding, const ann::VoxelIndexSource& source) {
    const std::int64_t n = volume.voxelCount();
    embedding.requireSize(n);
    xy_ = embedding.normalizedAll();
    for (std::int64_t g = 0; g < source.uniqueCount(); ++g) {
        const auto members = source.groupMembers(g);
        if (members.size() < 2) continue;
        glm::dvec2 acc(0.0);
        for (std::int64_t v : members) acc += embedding.normalized(v);
        acc /= double(members.size());
        for (std::int64_t v : members) {
            xy_[std::size_t(2 * v)] = float(acc.x);
            xy_[std::size_t(2 * v + 1)] = float(acc.y);
        }
    }
}

} // namespace mvr::pipeline
