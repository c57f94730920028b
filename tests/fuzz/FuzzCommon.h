#pragma once
// What every target shares: an InputError is the expected answer to bad input and is swallowed;
// anything else (another exception, a crash, a leak, UB) ends the run as a finding.
#include "FuzzFile.h"
#include "core/Error.h"
#include "core/Volume.h"

#include <cmath>
#include <cstdlib>

namespace mvr::fuzz {

template <class F> void expectInputErrorOnly(F&& f) {
    try {
        f();
    } catch (const InputError&) {
    }
}

// A volume that was read must be what Volume promises: finite values, W·H·Z·D of them.
inline void checkVolume(const Volume& v) {
    if (std::int64_t(v.values().size()) != v.voxelCount() * v.dims()) std::abort();
    for (float x : v.values())
        if (!std::isfinite(x)) std::abort();
}

} // namespace mvr::fuzz
