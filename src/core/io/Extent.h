#pragma once
// File headers carry sizes as 64-bit (or wider) numbers; VolumeSize holds int. Narrowing first
// would turn 10^10 into a plausible-looking extent, so check the wide value against the limits.
#include "core/Error.h"
#include "core/Volume.h"

#include <cstdint>
#include <string>

namespace mvr::io {

inline int checkedExtent(std::int64_t n, const std::string& source, const std::string& field) {
    if (n < 1 || n > Volume::kMaxExtent)
        throw InputError(source, field, "an extent in [1, " + std::to_string(Volume::kMaxExtent) + "]", std::to_string(n));
    return int(n);
}

} // namespace mvr::io
