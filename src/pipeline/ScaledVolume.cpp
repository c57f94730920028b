#include "pipeline/ScaledVolume.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <vector>

namespace mvr::pipeline {

namespace {

constexpr int kSafeExponent = 40; // [2^-40, 2^40]: squared distances of D ≤ 4096 stay normal floats

struct Entry {
    Revision source = 0;
    std::shared_ptr<const Volume> copy;
};

std::mutex cacheMutex;
std::vector<Entry> cache; // the last few, newest last

} // namespace

double fullDataScale(const Volume& v) {
    double maxAbs = 0.0;
    for (int k = 0; k < v.dims(); ++k) {
        const ValueRange r = v.range(k);
        maxAbs = std::max({maxAbs, std::fabs(double(r.min)), std::fabs(double(r.max))});
    }
    if (maxAbs == 0.0) return 1.0;
    const int e = std::ilogb(maxAbs);
    if (e >= -kSafeExponent && e <= kSafeExponent) return 1.0;
    return std::ldexp(1.0, -e);
}

std::shared_ptr<const Volume> scaledCopyFor(const Volume& v) {
    const double s = fullDataScale(v);
    if (s == 1.0) return nullptr;
    std::lock_guard<std::mutex> lock(cacheMutex);
    for (const Entry& e : cache)
        if (e.source == v.revision()) return e.copy;
    std::vector<float> values(v.values().size());
    std::transform(v.values().begin(), v.values().end(), values.begin(), [s](float x) { return float(double(x) * s); });
    auto copy = std::make_shared<Volume>(v.size(), v.dims(), std::move(values), v.source());
    copy->setSpacing(v.spacing());
    copy->setOrigin(v.origin());
    if (!v.dimensionNames().empty()) copy->setDimensionNames(v.dimensionNames());
    if (v.hasMask()) copy->setMask(v.mask(), v.source());
    if (cache.size() >= 2) cache.erase(cache.begin());
    cache.push_back({v.revision(), copy});
    return copy;
}

std::shared_ptr<const Volume> workingVolume(const std::shared_ptr<const Volume>& v) {
    if (!v) return v;
    auto s = scaledCopyFor(*v);
    return s ? s : v;
}

} // namespace mvr::pipeline
