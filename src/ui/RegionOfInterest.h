#pragma once
// The arithmetic of Volume ▸ Load region… (RegionOfInterestDialog): where the shown volume — a
// region of its file at level f (core/VolumeRegion.h) — lies in the file's full-resolution voxels,
// a box drawn on it as the VolumeRegion to load, the size and memory of the result, and the
// projection image the box is drawn on. No Qt: the dialog and its tests share these functions.
#include "core/Volume.h"
#include "core/VolumeRegion.h"

#include <glm/vec3.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace mvr::ui {

// One axis of the shown volume in file voxels. Shown voxel i is the one kept of the file's block
// [lo + i·f, min(lo + (i+1)·f, top)).
struct RegionAxis {
    int lo = 0;         // the first file voxel of the shown region
    int top = 1;        // its end (exclusive): the region's max, or lo + n·f when it runs to the file's end
    bool toEnd = false; // the region runs to the file's end (max −1): the file's extent is in (top − f, top]
    int f = 1;          // the shown level
    int n = 1;          // shown voxels on this axis

    // The file coordinate of position c (in shown voxels, 0 = the region's start edge, n = its end
    // edge): lo + c·f rounded, clamped into [lo, top].
    int toFile(double c) const;
    // The inverse: the position in shown voxels of file coordinate x.
    double fromFile(int x) const { return double(x - lo) / f; }
    // The largest start a box may have: the last block's start (inside the file even where its
    // extent is known only to within f), or top − 1 where the extent is known.
    int lastStart() const { return toEnd && f > 1 ? lo + (n - 1) * f : top - 1; }
};

struct RegionFrame {
    RegionAxis axis[3];
};

// The frame of a volume of `shownSize` that is region `shown` of its file.
RegionFrame regionFrame(const VolumeRegion& shown, VolumeSize shownSize);

// The box [lo, hi) in file voxels (clamped into the frame: starts to lastStart, ends into
// (start, top]) as the region to load at level f. An end at top on an axis that runs to the
// file's end is written −1 (to the end), so the region is valid whatever the exact extent.
VolumeRegion regionFromBox(const RegionFrame& frame, glm::ivec3 lo, glm::ivec3 hi, int f);

// The size of `r` loaded: exact, except on an axis that runs to the file's end at a shown level
// f > 1, where the file's extent is taken as top (at most f − 1 voxels more than the file has).
VolumeSize regionResultSize(const RegionFrame& frame, const VolumeRegion& r);

// Memory of a loaded region: D float values, an embedding point (2 floats) and, with a mask, a
// byte per voxel.
std::uint64_t regionBytes(VolumeSize size, int dims, bool mask);
std::string byteText(std::uint64_t bytes); // "12.3 MiB"

// The maximum along z of channel `channel` of `v` over the shown slices [z0, z1), W·H values,
// x fastest, row y = 0 first; background voxels (the mask's 1s) do not count, and a column with
// none else gives the minimum over the non-background voxels. Slices are clamped into [0, Z).
std::vector<float> projectMax(const Volume& v, int channel, int z0, int z1);

} // namespace mvr::ui
