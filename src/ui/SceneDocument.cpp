#include "ui/SceneDocument.h"

#include "core/Error.h"
#include "core/io/EmbeddingIO.h"
#include "core/io/VolumeIO.h"

#include <QUndoCommand>

#include <filesystem>
#include <memory>
#include <utility>

namespace mvr::ui {

namespace fs = std::filesystem;

// Before/after snapshots of the whole TF: edits are small (≤ 255 regions, a matrix ≤ 256²) and a
// snapshot restores exactly, including the re-indexed matrix after a region deletion.
class TfUndoCommand : public QUndoCommand {
public:
    TfUndoCommand(SceneDocument* doc, TransferFunction before, TransferFunction after, const QString& text, int key,
                  int serial)
        : QUndoCommand(text), doc_(doc), before_(std::move(before)), after_(std::move(after)), key_(key),
          serial_(serial) {}

    void undo() override { doc_->applyTf(before_); }
    void redo() override { doc_->applyTf(after_); }
    int id() const override { return key_ > 0 ? key_ : -1; }
    bool mergeWith(const QUndoCommand* other) override {
        const auto* o = static_cast<const TfUndoCommand*>(other);
        if (o->key_ != key_ || o->serial_ != serial_) return false;
        after_ = o->after_;
        setObsolete(after_ == before_); // a drag that ends where it started leaves no step
        return true;
    }

private:
    SceneDocument* doc_;
    TransferFunction before_, after_;
    int key_, serial_;
};

namespace {

std::string pathString(const QString& p) { return p.toStdString(); }

// `file` (as written in a scene with base folder `base`) re-expressed for a scene in `newDir`.
std::string rebase(const std::string& file, const fs::path& base, const fs::path& newDir) {
    if (file.empty()) return file;
    const fs::path p(file);
    const fs::path abs = fs::weakly_canonical(fs::absolute(p.is_absolute() ? p : base / p));
    const fs::path rel = abs.lexically_relative(fs::weakly_canonical(fs::absolute(newDir)));
    return rel.empty() ? abs.string() : rel.generic_string();
}

} // namespace

SceneDocument::SceneDocument(QObject* parent) : QObject(parent) {
    connect(&undo_, &QUndoStack::cleanChanged, this, [this] { updateDirty(); });
}

SceneDocument::~SceneDocument() {
    // The commands point back at us; drop them before the members they would touch.
    undo_.clear();
}

void SceneDocument::setScene(Scene s, const QString& filePath) {
    checkSceneData(s, s.name.empty() ? "<scene>" : s.name); // before anything changes
    cameraIsFraming_ = s.volume && !s.camera;
    if (cameraIsFraming_) s.camera = Camera::framing(*s.volume); // square; the view refits it to its aspect
    scene_ = std::move(s);
    undo_.clear();
    undo_.setClean();
    ++mergeSerial_;
    lastMergeKey_ = 0;
    viewDirty_ = false;
    if (filePath_ != filePath) {
        filePath_ = filePath;
        emit filePathChanged(filePath_);
    }
    updateDirty();
    emit dataChanged();
    emit tfChanged();
    emit settingsChanged();
    emit cameraChanged();
}

void SceneDocument::setRegionData(const VolumeRegion& region, std::shared_ptr<const Volume> volume,
                                  std::shared_ptr<const Embedding> embedding, std::optional<Camera> camera) {
    Scene next = scene_;
    next.region = region;
    next.volume = std::move(volume);
    next.embedding = std::move(embedding);
    next.camera = std::move(camera);
    checkSceneData(next, next.name.empty() ? "<scene>" : next.name);
    if (!next.volume || !next.embedding) throw InputError(next.name, "volume", "loaded data", "none");
    if (next.camera) next.camera->validate();
    cameraIsFraming_ = !next.camera;
    if (cameraIsFraming_) next.camera = Camera::framing(*next.volume);
    scene_ = std::move(next);
    ++mergeSerial_; // no drag merges across the switch
    lastMergeKey_ = 0;
    viewDirty_ = true;
    updateDirty();
    emit dataChanged();
    emit tfChanged();
    emit settingsChanged();
    emit cameraChanged();
}

void SceneDocument::loadFile(const QString& sceneJson) {
    Scene s = loadScene(fs::path(pathString(sceneJson)));
    setScene(std::move(s), sceneJson);
}

void SceneDocument::loadData(const QString& volumeFile, const QString& embeddingFile, const QString& maskFile) {
    const fs::path vp = fs::absolute(pathString(volumeFile));
    const fs::path ep = fs::absolute(pathString(embeddingFile));
    auto volume = std::make_shared<Volume>(io::readVolume(vp));
    if (!maskFile.isEmpty()) {
        const fs::path mp = fs::absolute(pathString(maskFile));
        volume->setMask(io::readMask(mp, volume->size()), mp.string());
    }
    auto embedding = std::make_shared<Embedding>(io::readEmbedding(ep, volume->voxelCount()));
    Scene s;
    s.name = vp.stem().string();
    s.files.volume = vp.string();
    s.files.embedding = ep.string();
    if (!maskFile.isEmpty()) s.files.mask = fs::absolute(pathString(maskFile)).string();
    s.volume = std::move(volume);
    s.embedding = std::move(embedding);
    setScene(std::move(s));
}

void SceneDocument::newPhantom(const PhantomParams& p) {
    Phantom ph = makePhantom(p);
    Scene s;
    s.name = "phantom-" + std::to_string(p.size) + "-d" + std::to_string(p.dims);
    s.tf = ph.tf;
    s.volume = std::make_shared<Volume>(std::move(ph.volume));
    s.embedding = std::make_shared<Embedding>(std::move(ph.embedding));
    setScene(std::move(s));
}

void SceneDocument::save(const QString& sceneJson) {
    const fs::path file = fs::absolute(pathString(sceneJson));
    const fs::path dir = file.parent_path();
    Scene out = scene_;
    if (hasGeneratedData()) {
        // Write the data first: a scene must never reference files that are not there.
        const std::string stem = file.stem().string();
        out.files.volume = stem + ".volume.nrrd";
        out.files.embedding = stem + ".embedding.npy";
        out.files.mask = scene_.volume->hasMask() ? stem + ".mask.npy" : std::string();
        io::writeVolume(*scene_.volume, dir / out.files.volume);
        io::writeEmbedding(*scene_.embedding, dir / out.files.embedding);
        if (!out.files.mask.empty()) io::writeMaskNpy(scene_.volume->mask(), scene_.volume->size(), dir / out.files.mask);
    } else {
        out.files.volume = rebase(scene_.files.volume, scene_.baseDir, dir);
        out.files.mask = rebase(scene_.files.mask, scene_.baseDir, dir);
        out.files.embedding = rebase(scene_.files.embedding, scene_.baseDir, dir);
    }
    // In memory the index cache folder is as used (absolute once loaded, or as typed: relative to
    // the working directory); in the file it is relative to the scene's folder like the data files,
    // so a copied project folder keeps its cache.
    out.settings.fullData.indexCache = rebase(scene_.settings.fullData.indexCache, fs::current_path(), dir);
    if (out.name.empty()) out.name = file.stem().string();
    saveScene(out, file);
    scene_.files = out.files;
    scene_.name = out.name;
    scene_.baseDir = dir;
    viewDirty_ = false;
    undo_.setClean();
    ++mergeSerial_;
    if (filePath_ != sceneJson) {
        filePath_ = sceneJson;
        emit filePathChanged(filePath_);
    }
    updateDirty();
}

bool SceneDocument::editTf(const QString& text, const std::function<void(TransferFunction&)>& edit, int mergeKey,
                           QString* error) {
    TransferFunction next = scene_.tf;
    try {
        edit(next);
    } catch (const std::exception& e) {
        if (error) *error = QString::fromStdString(e.what());
        return false;
    }
    if (mergeKey != lastMergeKey_) ++mergeSerial_;
    lastMergeKey_ = mergeKey;
    if (next == scene_.tf) return true;
    undo_.push(new TfUndoCommand(this, scene_.tf, std::move(next), text, mergeKey, mergeSerial_));
    return true;
}

void SceneDocument::endMerge() {
    ++mergeSerial_;
    lastMergeKey_ = 0;
}

void SceneDocument::applyTf(const TransferFunction& tf) {
    scene_.tf = tf;
    emit tfChanged();
}

void SceneDocument::setSettings(const RenderSettings& s) {
    s.validate(scene_.name.empty() ? "<settings>" : scene_.name, scene_.volume ? scene_.volume->dims() : 0);
    if (s == scene_.settings) return;
    scene_.settings = s;
    viewDirty_ = true;
    updateDirty();
    emit settingsChanged();
}

void SceneDocument::setCamera(const Camera& c) {
    c.validate();
    if (scene_.camera && *scene_.camera == c) return;
    scene_.camera = c;
    cameraIsFraming_ = false;
    viewDirty_ = true;
    updateDirty();
    emit cameraChanged();
}

void SceneDocument::setFramingCamera(const Camera& c) {
    c.validate();
    if (!cameraIsFraming_ || (scene_.camera && *scene_.camera == c)) return;
    scene_.camera = c;
    emit cameraChanged();
}

void SceneDocument::updateDirty() {
    const bool d = viewDirty_ || !undo_.isClean();
    if (d == dirty_) return;
    dirty_ = d;
    emit dirtyChanged(dirty_);
}

} // namespace mvr::ui
