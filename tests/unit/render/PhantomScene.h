#pragma once
// The phantom (core/Phantom.h) of size n³ with `dims` values per voxel as a scene: volume,
// embedding and the phantom's TF, default settings. Tests then set the mode and settings.
#include "core/Phantom.h"
#include "core/Scene.h"

#include <cstdint>
#include <memory>
#include <string>

namespace mvr::test {

inline Scene phantomScene(int n, int dims, std::uint64_t seed, std::string name = "phantom-test") {
    PhantomParams p;
    p.size = n;
    p.dims = dims;
    p.seed = seed;
    const Phantom ph = makePhantom(p);
    Scene s;
    s.name = std::move(name);
    s.volume = std::make_shared<Volume>(ph.volume);
    s.embedding = std::make_shared<Embedding>(ph.embedding);
    s.tf = ph.tf;
    return s;
}

} // namespace mvr::test
