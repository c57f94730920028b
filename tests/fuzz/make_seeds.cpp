// Writes the seed corpus from mvr's own writers (a 3×3×2 phantom-like volume, D = 2; its embedding,
// mask and scene): `make_seeds <folder>`. make_corpus.py turns these into corpus/<target>/ files,
// adding the NRRD encodings Teem reads (gzip, bzip2, ascii, hex), the detached header and NIfTI-2.
#include "core/Phantom.h"
#include "core/Scene.h"
#include "core/io/EmbeddingIO.h"
#include "core/io/VolumeIO.h"

#include <cstdio>
#include <filesystem>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: make_seeds <folder>\n");
        return 2;
    }
    const std::filesystem::path out(argv[1]);
    std::filesystem::create_directories(out);
    mvr::PhantomParams p;
    p.size = 3;
    p.dims = 2;
    const mvr::Phantom ph = mvr::makePhantom(p);
    for (const char* name : {"v.nii", "v.nii.gz", "v.nrrd", "v.raw"}) mvr::io::writeVolume(ph.volume, out / name);
    for (const char* name : {"e.npy", "e.csv", "e.f32"}) mvr::io::writeEmbedding(ph.embedding, out / name);
    mvr::io::writeMaskNpy(ph.volume.mask(), ph.volume.size(), out / "m.npy");
    mvr::Scene s = mvr::makePhantomScene(ph);
    s.files.volume = "v.nrrd";
    s.files.embedding = "e.npy";
    s.files.mask = "m.npy";
    mvr::saveScene(s, out / "scene.json");
    return 0;
}
