#pragma once
// A deterministic synthetic scene whose right answer is known: a multichannel volume with
// nested spherical shells (sharp boundaries), a tube along x, Gaussian blobs (smooth boundaries)
// in a filling "tissue", and an all-zero background; each structure's D-dim values form a tight
// cluster around a known centre, and the embedding places the clusters at fixed 2-D positions
// with spread (a blob's smooth boundary blends both the data and the embedding linearly).
#include "core/Embedding.h"
#include "core/Scene.h"
#include "core/TransferFunction.h"
#include "core/Volume.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

namespace mvr {

enum class PhantomLabel : std::uint8_t { Background = 0, OuterShell = 1, InnerShell = 2, Tube = 3, Blob = 4, Tissue = 5 };
inline constexpr int kPhantomClusters = 6; // including background
std::string_view phantomLabelName(PhantomLabel l);

// The material matrix of the phantom's default TF. Layered (the default): the outer shell's
// surface and the interfaces into it are translucent (0.3), every other structure's 0.6 and the
// tissue's 0, so the inner shell, the tube and the blobs show through the outer shell in every
// material mode.
// OpaqueShell: the matrix before that (every surface from air 0.85), which hid everything behind
// the outer shell; the render regression cases on the in-memory phantom keep it
// (tests/render/RegressionCase.cpp), so their reference images stay what they were.
enum class PhantomMaterials { Layered, OpaqueShell };

struct PhantomParams {
    int size = 64;          // N: the volume is N³
    int dims = 8;           // D: values per voxel, 1..550 (more allowed)
    std::uint64_t seed = 1;
    double dataNoise = 0.03;     // per-dimension σ of the D-dim values around their cluster centre
    double embeddingSpread = 0.6; // σ of the 2-D spread around a cluster's layout position
    PhantomMaterials materials = PhantomMaterials::Layered;
};

struct Phantom {
    PhantomParams params;
    Volume volume;                       // mask = background voxels
    Embedding embedding;
    std::vector<std::uint8_t> labels;    // PhantomLabel per voxel (blob = where its weight > ½)
    std::vector<std::array<float, 2>> layout; // layout position per cluster (raw embedding units)
    std::vector<std::vector<float>> centres;  // D-dim centre per cluster
    TransferFunction tf;                 // one rectangle per non-background cluster
};

Phantom makePhantom(const PhantomParams& p);

// The phantom as an in-memory scene: its name, TF, the camera below, volume and embedding.
Scene makePhantomScene(Phantom ph);
// The camera of a phantom scene: looking at the centre from (0.8, 0.55, 1.2)·N away.
Camera phantomCamera(int n);

// Writes DIR/volume.nrrd, DIR/embedding.npy, DIR/mask.npy, DIR/labels.npy and DIR/scene.json
// (created folder if needed); returns the scene as loaded from those files.
Scene writePhantom(const Phantom& ph, const std::filesystem::path& dir);
// The same files, returning the scene as parsed from DIR/scene.json without loading its data: a
// caller that still holds `ph` (`mvr phantom`) would otherwise hold the volume twice.
Scene writePhantomFiles(const Phantom& ph, const std::filesystem::path& dir);

// What writePhantomInPasses wrote: the scene as parsed from DIR/scene.json (no data loaded), the
// number of masked (background) voxels and the voxels of each label.
struct PhantomWritten {
    Scene scene;
    std::int64_t masked = 0;
    std::array<std::int64_t, kPhantomClusters> labelCounts{};
};
// The files of writePhantomFiles(makePhantom(p), dir), byte for byte, without holding the volume
// and the embedding at once (`mvr phantom`): the voxels are generated twice with the same random
// numbers, first for the values, mask and labels (written, then freed), then for the embedding. The
// peak is about the volume's bytes instead of volume + embedding + mask + labels.
PhantomWritten writePhantomInPasses(const PhantomParams& p, const std::filesystem::path& dir);

} // namespace mvr
