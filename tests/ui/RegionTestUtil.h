#pragma once
// The scene files of the region tests (RegionOfInterestTest, RegionOfInterestStudioTest): a
// phantom written to files (<dir>/full.json with full.volume.nrrd, full.embedding.npy) and the
// same files opened at level f (<dir>/coarse.json: volume.region.downsample = f), as a user who
// opens a large volume coarsely would.
#include "core/Phantom.h"
#include "core/Scene.h"
#include "ui/SceneDocument.h"

#include <QString>

#include <filesystem>

namespace mvr::uitest {

struct RegionScenes {
    QString full, coarse, volumeFile, embeddingFile;
};

inline RegionScenes writeRegionScenes(const QString& dir, int size, int dims, int f) {
    ui::SceneDocument doc;
    PhantomParams p;
    p.size = size;
    p.dims = dims;
    doc.newPhantom(p);
    RegionScenes out;
    out.full = dir + QStringLiteral("/full.json");
    out.coarse = dir + QStringLiteral("/coarse.json");
    out.volumeFile = dir + QStringLiteral("/full.volume.nrrd");
    out.embeddingFile = dir + QStringLiteral("/full.embedding.npy");
    doc.save(out.full);
    Scene s = loadScene(out.full.toStdString(), /*loadData=*/false);
    s.region.downsample = f;
    s.camera.reset(); // framed to the coarse volume
    saveScene(s, out.coarse.toStdString());
    return out;
}

} // namespace mvr::uitest
