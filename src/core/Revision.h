#pragma once
// Process-wide revision numbers. Every mutable model object takes a fresh number on each
// change, so a derived resource can remember "built from revision r" and compare cheaply,
// even across objects that were replaced (a new Volume never reuses an old number).
#include <atomic>
#include <cstdint>

namespace mvr {

using Revision = std::uint64_t;

inline Revision nextRevision() {
    static std::atomic<Revision> counter{0};
    return ++counter;
}

} // namespace mvr
