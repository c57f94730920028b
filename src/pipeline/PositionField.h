#pragma once
// The camera-independent alternative of the full-data modes (FullDataParams::fieldFactor = s):
// full-data positions resolved once on a grid s× finer than the volume — grid point j at voxel
// position (j + ½)/s per axis, i.e. the texel centres of an (s·W)×(s·H)×(s·Z) texture over the
// same box — and afterwards rendered like `embedded` mode from that grid at real-time cost. Each
// grid point stores (u·o, v·o, o, 0) with o = 1 where a position was found and 0 for air, so the
// renderer's trilinear filter, its o < ½ air rule and its TF lookup apply unchanged.
//
// Grid points are resolved exactly like frame samples (PositionResolver: air, tight cells,
// corners, batched search), in slabs bounded by the memory budget. Keyed by volume, embedding,
// index and position parameters, and s — not by the camera.
#include "ann/ProgressReporter.h"
#include "core/Volume.h"
#include "pipeline/PositionCacheKey.h"
#include "pipeline/PositionResolver.h"
#include "pipeline/SearchResources.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <atomic>
#include <cstdint>
#include <vector>

namespace mvr::pipeline {

class PositionField {
public:
    static constexpr std::int64_t kMaxBytes = std::int64_t(3) << 29; // 1.5 GiB of RGBA32F

    struct Key {
        Revision volume = 0, embedding = 0;
        std::uint64_t indexGeneration = 0;
        FullDataParams params; // position-relevant part (PositionCacheKey::positionParams)
        int factor = 0;
        bool operator==(const Key&) const = default;
    };

    PositionField() = default;
    // Resolves every grid point. Returns false if `cancel` was set (the field is then empty).
    // Throws InputError when the grid would exceed kMaxBytes.
    bool build(const Volume& volume, const Embedding& embedding, const FullDataParams& params, int factor,
               const SearchResources& resources, const ann::ProgressFn& progress = {},
               const std::atomic<bool>* cancel = nullptr);

    bool valid() const { return !data_.empty(); }
    const Key& key() const { return key_; }
    static Key keyFor(const Volume& v, const Embedding& e, const FullDataParams& p, int factor,
                      std::uint64_t indexGeneration);
    glm::ivec3 size() const { return size_; }
    int factor() const { return key_.factor; }
    const std::vector<float>& data() const { return data_; } // 4 floats per grid point, x fastest
    const ResolveCounts& counts() const { return counts_; }
    double buildSeconds() const { return seconds_; }

    // The position the field gives at voxel-space position p: trilinear (GL_LINEAR,
    // CLAMP_TO_EDGE) interpolation of the grid, (u, v) = (u·o, v·o)/o, air when o < ½.
    glm::vec2 positionAt(const glm::dvec3& p) const;

private:
    Key key_;
    glm::ivec3 size_{0};
    std::vector<float> data_;
    ResolveCounts counts_;
    double seconds_ = 0;
};

} // namespace mvr::pipeline
