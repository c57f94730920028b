#pragma once
// What goes into a voxel index: the non-masked voxels of a Volume with identical D-vectors merged
// (e.g. an all-zero background of millions of voxels becomes one point). Duplicates cost memory
// and build time, and they hurt graph indexes (hnswlib links among copies of one point). Each
// merged group is represented by its smallest voxel index, which is the label stored in the index;
// `members` gives every voxel of the group (ascending, the representative first) so callers can
// use all their embedding positions.
//
// "Identical" means equal as floats in every dimension (−0 equals +0; NaN cannot occur in a Volume).
#include "ann/ProgressReporter.h"
#include "core/Volume.h"

#include <cstdint>
#include <span>
#include <vector>

namespace mvr::ann {

class ContentHash;

class VoxelIndexSource {
public:
    VoxelIndexSource() = default;
    // `threads` 0 = all cores (hashing runs in parallel; merging is sequential so results never
    // depend on the thread count). Throws std::invalid_argument for an empty volume.
    static VoxelIndexSource fromVolume(const Volume& volume, const ProgressFn& progress = {}, int threads = 0);

    int dims() const { return dims_; }
    std::int64_t voxelCount() const { return voxels_; }
    std::int64_t maskedCount() const { return masked_; }
    std::int64_t keptCount() const { return voxels_ - masked_; }     // non-masked voxels
    std::int64_t uniqueCount() const { return std::int64_t(reps_.size()); } // points in the index
    std::int64_t duplicatesRemoved() const { return keptCount() - uniqueCount(); }

    // Representative voxel index of every group, ascending (= the labels of the index points).
    const std::vector<std::int64_t>& representatives() const { return reps_; }
    // Group number of a representative voxel, or −1 if `label` is not one (masked, or a duplicate).
    std::int64_t groupOf(std::int64_t label) const;
    // All voxels that share the representative's values; empty for a non-representative.
    std::span<const std::int64_t> members(std::int64_t representative) const;
    std::span<const std::int64_t> groupMembers(std::int64_t group) const;

    // The same analysis restricted to some groups (`groups`: ascending group numbers of this
    // source, e.g. ann::chooseSubsample's picks): their representatives and members only, so the
    // voxels of the other groups are in no group. Throws std::invalid_argument for a group
    // number out of range or out of order.
    VoxelIndexSource subset(const std::vector<std::int64_t>& groups) const;
    // Unique points of the source a subset() was taken from (= uniqueCount() for a full one).
    std::int64_t fullUniqueCount() const { return fullUnique_ >= 0 ? fullUnique_ : uniqueCount(); }

    // The unique vectors, uniqueCount() × dims() floats, in representative order.
    std::vector<float> gatherUnique(const Volume& volume, int threads = 0) const;

    // Heap bytes of the groups (representatives, offsets, members).
    std::size_t memoryBytes() const {
        return (reps_.capacity() + groupStart_.capacity() + members_.capacity()) * sizeof(std::int64_t);
    }

    // Feeds the merge result into a hash (part of the index-cache key).
    void hashInto(ContentHash& hash) const;

private:
    int dims_ = 0;
    std::int64_t voxels_ = 0, masked_ = 0;
    std::int64_t fullUnique_ = -1; // set by subset()
    std::vector<std::int64_t> reps_;
    std::vector<std::int64_t> groupStart_; // uniqueCount()+1 offsets into members_
    std::vector<std::int64_t> members_;
};

} // namespace mvr::ann
