#include "ann/VoxelIndexSource.h"

#include "ann/ContentHash.h"
#include "ann/ThreadCount.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace mvr::ann {
namespace {

constexpr std::uint64_t kMaskedMark = std::numeric_limits<std::uint64_t>::max();

inline std::uint64_t fmix64(std::uint64_t h) {
    h ^= h >> 33;
    h *= 0xFF51AFD7ED558CCDull;
    h ^= h >> 33;
    h *= 0xC4CEB9FE1A85EC53ull;
    h ^= h >> 33;
    return h;
}

// Hash consistent with float equality: −0 is hashed as +0.
inline std::uint64_t vectorHash(const float* v, int d) {
    std::uint64_t h = 0x243F6A8885A308D3ull ^ std::uint64_t(d);
    for (int j = 0; j < d; ++j) {
        std::uint32_t bits;
        std::memcpy(&bits, v + j, sizeof(bits));
        if (bits == 0x80000000u) bits = 0;
        h = (h ^ bits) * 0x9E3779B97F4A7C15ull;
        h ^= h >> 29;
    }
    return fmix64(h);
}

inline bool sameValues(const float* a, const float* b, int d) {
    for (int j = 0; j < d; ++j)
        if (!(a[j] == b[j])) return false;
    return true;
}

// Open addressing over group numbers; Slot is uint32 when the group count fits (halves memory).
template <class Slot>
void mergeGroups(const Volume& vol, std::vector<std::uint64_t>& hashOrGroup, std::vector<std::int64_t>& reps,
                 std::int64_t kept, ProgressReporter& report) {
    const int d = vol.dims();
    const std::int64_t n = vol.voxelCount();
    std::size_t cap = 16;
    while (cap < std::size_t(kept) * 2) cap <<= 1;
    const Slot empty = std::numeric_limits<Slot>::max();
    std::vector<Slot> table(cap, empty);
    std::vector<std::uint64_t> groupHash;
    const std::size_t mask = cap - 1;
    const std::int64_t step = std::max<std::int64_t>(n / 100, 1);
    std::int64_t countdown = step;
    for (std::int64_t v = 0; v < n; ++v) {
        if (--countdown == 0) {
            countdown = step;
            report.update(v);
        }
        const std::uint64_t h = hashOrGroup[std::size_t(v)];
        if (vol.masked(v)) continue;
        const float* x = vol.voxel(v);
        std::size_t slot = std::size_t(h) & mask;
        std::uint64_t g;
        for (;;) {
            const Slot s = table[slot];
            if (s == empty) {
                g = reps.size();
                reps.push_back(v);
                groupHash.push_back(h);
                table[slot] = Slot(g);
                break;
            }
            if (groupHash[s] == h && sameValues(vol.voxel(reps[s]), x, d)) {
                g = s;
                break;
            }
            slot = (slot + 1) & mask;
        }
        hashOrGroup[std::size_t(v)] = g; // the hash is no longer needed: reuse the slot for the group
    }
}

} // namespace

VoxelIndexSource VoxelIndexSource::fromVolume(const Volume& vol, const ProgressFn& progress, int threads) {
    if (vol.empty() || vol.voxelCount() == 0) throw std::invalid_argument("VoxelIndexSource: empty volume");
    VoxelIndexSource s;
    s.dims_ = vol.dims();
    s.voxels_ = vol.voxelCount();
    s.masked_ = vol.maskedCount();
    const std::int64_t n = s.voxels_;
    const int d = s.dims_;
    const int t = resolveThreads(threads);

    // 1. Hash every kept voxel, in parallel, in ~1 % chunks so progress comes from this thread.
    std::vector<std::uint64_t> hashOrGroup(static_cast<std::size_t>(n));
    {
        ProgressReporter report(progress, "dedup-hash", n);
        const std::int64_t chunk = std::max<std::int64_t>(n / 100, 4096);
        for (std::int64_t c0 = 0; c0 < n; c0 += chunk) {
            const std::int64_t c1 = std::min(n, c0 + chunk);
#pragma omp parallel for num_threads(t) schedule(static)
            for (std::int64_t v = c0; v < c1; ++v) {
                std::uint64_t h = vol.masked(v) ? kMaskedMark : vectorHash(vol.voxel(v), d);
                if (h == kMaskedMark && !vol.masked(v)) h = 0; // keep the marker unambiguous
                hashOrGroup[std::size_t(v)] = h;
            }
            report.update(c1);
        }
        report.finish();
    }

    // 2. Merge sequentially in voxel order: the first voxel of each group is its representative,
    // so representatives come out ascending and the result is independent of threads.
    {
        ProgressReporter report(progress, "dedup-merge", n);
        const std::int64_t kept = n - s.masked_;
        if (kept < std::int64_t(std::numeric_limits<std::uint32_t>::max()))
            mergeGroups<std::uint32_t>(vol, hashOrGroup, s.reps_, kept, report);
        else
            mergeGroups<std::uint64_t>(vol, hashOrGroup, s.reps_, kept, report);
        report.finish();
    }

    // 3. Members per group (counting sort, ascending voxel order within each group).
    const std::size_t groups = s.reps_.size();
    s.groupStart_.assign(groups + 1, 0);
    for (std::int64_t v = 0; v < n; ++v)
        if (!vol.masked(v)) ++s.groupStart_[std::size_t(hashOrGroup[std::size_t(v)]) + 1];
    for (std::size_t g = 0; g < groups; ++g) s.groupStart_[g + 1] += s.groupStart_[g];
    s.members_.resize(std::size_t(s.groupStart_[groups]));
    std::vector<std::int64_t> fill(s.groupStart_.begin(), s.groupStart_.end() - 1);
    for (std::int64_t v = 0; v < n; ++v)
        if (!vol.masked(v)) s.members_[std::size_t(fill[std::size_t(hashOrGroup[std::size_t(v)])]++)] = v;
    return s;
}

std::int64_t VoxelIndexSource::groupOf(std::int64_t label) const {
    const auto it = std::lower_bound(reps_.begin(), reps_.end(), label);
    return it != reps_.end() && *it == label ? std::int64_t(it - reps_.begin()) : -1;
}

std::span<const std::int64_t> VoxelIndexSource::groupMembers(std::int64_t group) const {
    if (group < 0 || group >= uniqueCount()) return {};
    const auto b = std::size_t(groupStart_[std::size_t(group)]), e = std::size_t(groupStart_[std::size_t(group) + 1]);
    return {members_.data() + b, e - b};
}

std::span<const std::int64_t> VoxelIndexSource::members(std::int64_t representative) const {
    return groupMembers(groupOf(representative));
}

VoxelIndexSource VoxelIndexSource::subset(const std::vector<std::int64_t>& groups) const {
    VoxelIndexSource s;
    s.dims_ = dims_;
    s.voxels_ = voxels_;
    s.masked_ = masked_;
    s.fullUnique_ = fullUniqueCount();
    s.reps_.reserve(groups.size());
    s.groupStart_.reserve(groups.size() + 1);
    s.groupStart_.push_back(0);
    std::int64_t previous = -1;
    for (const std::int64_t g : groups) {
        if (g <= previous || g >= uniqueCount())
            throw std::invalid_argument("VoxelIndexSource::subset: group " + std::to_string(g) +
                                        " is out of range or out of order");
        previous = g;
        s.reps_.push_back(reps_[std::size_t(g)]);
        const auto m = groupMembers(g);
        s.members_.insert(s.members_.end(), m.begin(), m.end());
        s.groupStart_.push_back(std::int64_t(s.members_.size()));
    }
    return s;
}

std::vector<float> VoxelIndexSource::gatherUnique(const Volume& vol, int threads) const {
    if (vol.dims() != dims_ || vol.voxelCount() != voxels_)
        throw std::invalid_argument("VoxelIndexSource::gatherUnique: volume differs from the one analysed");
    std::vector<float> out(reps_.size() * std::size_t(dims_));
    const std::int64_t m = uniqueCount();
    const int d = dims_;
#pragma omp parallel for num_threads(resolveThreads(threads)) schedule(static)
    for (std::int64_t g = 0; g < m; ++g)
        std::copy_n(vol.voxel(reps_[std::size_t(g)]), d, out.data() + std::size_t(g) * std::size_t(d));
    return out;
}

void VoxelIndexSource::hashInto(ContentHash& hash) const {
    hash.add(std::int64_t(dims_));
    hash.add(voxels_);
    hash.add(masked_);
    hash.add(std::uint64_t(reps_.size()));
    if (fullUnique_ >= 0) hash.add(fullUnique_); // a subset (never hashed by IndexCache, which keys the full source)
    hash.update(reps_.data(), reps_.size() * sizeof(std::int64_t));
    hash.update(groupStart_.data(), groupStart_.size() * sizeof(std::int64_t));
    hash.update(members_.data(), members_.size() * sizeof(std::int64_t));
}

} // namespace mvr::ann
