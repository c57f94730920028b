#include "DataBridge.h"

#include "core/Error.h"

#include <numeric>
#include <string>
#include <vector>

namespace mvr::mvplugin {

VolumeSize datasetGrid(const mv::Dataset<Points>& volume) {
    VolumeSize s;
    if (!volume.isValid()) return s;
    if (!volume->hasProperty("xDim") || !volume->hasProperty("yDim") || !volume->hasProperty("zDim")) return s;
    s.x = volume->getProperty("xDim").toInt();
    s.y = volume->getProperty("yDim").toInt();
    s.z = volume->getProperty("zDim").toInt();
    return s;
}

BridgedData bridgeDatasets(const mv::Dataset<Points>& volume, const mv::Dataset<Points>& embedding,
                           VolumeSize fallbackGrid) {
    if (!volume.isValid()) throw InputError("<ManiVault>", "volume", "a volume Points dataset", "none picked");
    const std::string vname = volume->getGuiName().toStdString();
    if (!volume->isFull())
        throw InputError(vname, "volume", "a full Points dataset (one point per voxel)", "a subset");
    const std::int64_t n = volume->getNumPoints();
    const int d = int(volume->getNumDimensions());
    VolumeSize grid = datasetGrid(volume);
    const bool fromProperties = grid.voxels() > 0;
    if (!fromProperties) grid = fallbackGrid;
    if (grid.voxels() <= 0)
        throw InputError(vname, "xDim/yDim/zDim",
                         "the grid W × H × Z (the dataset has no xDim/yDim/zDim properties: enter it under "
                         "Data → Grid)",
                         "none");
    if (grid.voxels() != n)
        throw InputError(vname, fromProperties ? "xDim/yDim/zDim" : "grid",
                         "W·H·Z = the number of points (" + std::to_string(n) + ")",
                         std::to_string(grid.x) + " × " + std::to_string(grid.y) + " × " + std::to_string(grid.z) +
                             " = " + std::to_string(grid.voxels()));
    // populateDataForDimensions writes into a container of the right size (it does not resize).
    std::vector<float> values(std::size_t(n) * std::size_t(std::max(d, 0)));
    std::vector<int> dimIdx(std::size_t(std::max(d, 0)));
    std::iota(dimIdx.begin(), dimIdx.end(), 0);
    volume->populateDataForDimensions<std::vector<float>, std::vector<int>>(values, dimIdx);
    auto vol = std::make_shared<Volume>(grid, d, std::move(values), vname); // NaN/Inf: InputError
    std::vector<std::string> names;
    for (const QString& s : volume->getDimensionNames()) names.push_back(s.toStdString());
    if (int(names.size()) == d) vol->setDimensionNames(std::move(names));
    // Spacing and origin as the loader stores them (three numbers each); metadata only.
    auto vec3Property = [&](const char* name, glm::dvec3& out) {
        const QVariantList l = volume->getProperty(name).toList();
        if (l.size() != 3) return false;
        for (int i = 0; i < 3; ++i) out[i] = l[i].toDouble();
        return true;
    };
    glm::dvec3 sp(1.0), org(0.0);
    if (vec3Property("spacing", sp)) vol->setSpacing(sp);
    if (vec3Property("origin", org)) vol->setOrigin(org);

    if (!embedding.isValid())
        throw InputError("<ManiVault>", "embedding", "a 2-D embedding Points dataset", "none picked");
    const std::string ename = embedding->getGuiName().toStdString();
    if (embedding->getNumDimensions() != 2)
        throw InputError(ename, "embedding", "a 2-D embedding (2 dimensions per point)",
                         std::to_string(embedding->getNumDimensions()) + " dimensions");
    const std::int64_t m = embedding->getNumPoints();
    std::vector<unsigned int> voxelOf;
    if (embedding->isDerivedData()) {
        const mv::Dataset<Points> root = embedding->getSourceDataset<Points>();
        if (!root.isValid() || root->getRawDataName() != volume->getRawDataName())
            throw InputError(ename, "embedding",
                             "an embedding of the volume \"" + vname + "\" (derived from it or from a subset of it)",
                             "an embedding of \"" + (root.isValid() ? root->getGuiName().toStdString() : "?") + "\"");
        embedding->getGlobalIndices(voxelOf);
    } else if (embedding->getRawDataName() == volume->getRawDataName()) {
        embedding->getGlobalIndices(voxelOf); // a subset of the volume itself cannot be 2-D, but be exact
    } else if (m == n) {
        voxelOf.resize(std::size_t(n));
        std::iota(voxelOf.begin(), voxelOf.end(), 0u);
    } else {
        throw InputError(ename, "embedding",
                         "one point per voxel (" + std::to_string(n) + "), or an embedding derived from the volume",
                         std::to_string(m) + " points, not derived from \"" + vname + "\"");
    }
    if (std::int64_t(voxelOf.size()) != m)
        throw InputError(ename, "embedding", std::to_string(m) + " global indices", std::to_string(voxelOf.size()));

    std::vector<float> xy(std::size_t(2 * m));
    std::vector<int> xyDims{0, 1};
    embedding->populateDataForDimensions<std::vector<float>, std::vector<int>>(xy, xyDims);
    for (std::int64_t i = 0; i < 2 * m; ++i)
        if (!std::isfinite(xy[std::size_t(i)]))
            throw InputError(ename, "embedding", "finite coordinates",
                             "a NaN or infinite value at point " + std::to_string(i / 2));
    // Voxels without an embedding point are background: masked, placed on an embedded point so
    // the embedding's bounds (and so the TF's normalised space) are those of the real points.
    std::vector<std::uint8_t> mask(std::size_t(n), 1);
    std::vector<float> full(std::size_t(2 * n), 0.f);
    const float fx = m > 0 ? xy[0] : 0.f, fy = m > 0 ? xy[1] : 0.f;
    for (std::int64_t v = 0; v < n; ++v) {
        full[std::size_t(2 * v)] = fx;
        full[std::size_t(2 * v + 1)] = fy;
    }
    BridgedData out;
    for (std::int64_t i = 0; i < m; ++i) {
        const unsigned v = voxelOf[std::size_t(i)];
        if (std::int64_t(v) >= n)
            throw InputError(ename, "embedding", "voxel indices below " + std::to_string(n), std::to_string(v));
        if (mask[v]) ++out.embeddedVoxels;
        mask[v] = 0;
        full[2 * std::size_t(v)] = xy[std::size_t(2 * i)];
        full[2 * std::size_t(v) + 1] = xy[std::size_t(2 * i + 1)];
    }
    if (out.embeddedVoxels < n) vol->setMask(std::move(mask), ename);
    out.volume = std::move(vol);
    out.embedding = std::make_shared<Embedding>(std::move(full), ename);
    return out;
}

} // namespace mvr::mvplugin
