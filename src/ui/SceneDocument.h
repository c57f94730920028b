#pragma once
// The Scene a host edits, wrapped for Qt: the single source of truth of every widget in src/ui
// (docs/architecture.md). Widgets never keep their own copy of the state; they edit through this object
// and repaint from it when it signals a change. TF edits go through an undo stack; settings and
// camera changes mark the document dirty but are not undoable (they are view state, not work).
#include "core/Camera.h"
#include "core/Phantom.h"
#include "core/RenderSettings.h"
#include "core/Scene.h"
#include "core/TransferFunction.h"

#include <QObject>
#include <QString>
#include <QUndoStack>

#include <functional>
#include <memory>
#include <optional>

namespace mvr::ui {

class SceneDocument : public QObject {
    Q_OBJECT
public:
    explicit SceneDocument(QObject* parent = nullptr);
    ~SceneDocument() override;

    const Scene& scene() const { return scene_; }
    const TransferFunction& tf() const { return scene_.tf; }
    bool hasData() const { return scene_.volume && scene_.embedding; }

    // Replaces the whole scene (new data): clears the undo stack, marks the document clean and
    // emits every signal. A scene with data but no camera gets the trackball's reset camera
    // (docs/decisions.md K1: centre = volume centre, distance 2·W), so what is shown is what is saved.
    // Like the loaders, it refuses data that does not fit (checkSceneData: N = W·H·Z,
    // mip_dimension < D) with InputError and changes nothing.
    void setScene(Scene s, const QString& filePath = {});
    // Each loader either replaces the scene or throws InputError and changes nothing.
    void loadFile(const QString& sceneJson);
    // Shows another region or level of the same files (RegionOfInterestLoader): region, volume and
    // embedding replaced; TF, settings, file path and undo history kept (the TF is the same at every
    // level: a region's embedding keeps the file's bounds). `camera` absent = the framing of the new
    // volume. Marks the document dirty (the file no longer says what is shown). Checked like
    // setScene (InputError, nothing changes); emits every signal.
    void setRegionData(const VolumeRegion& region, std::shared_ptr<const Volume> volume,
                       std::shared_ptr<const Embedding> embedding, std::optional<Camera> camera = std::nullopt);
    void loadData(const QString& volumeFile, const QString& embeddingFile, const QString& maskFile = {});
    void newPhantom(const PhantomParams& p);
    // Writes the scene JSON (TF, camera, settings; data files are referenced, not rewritten).
    // Data that no file backs yet (a generated phantom) is written next to the scene first as
    // <stem>.volume.nrrd, <stem>.embedding.npy and <stem>.mask.npy. File references are rewritten
    // relative to the scene's folder. Throws InputError / std::runtime_error; marks clean on success.
    void save(const QString& sceneJson);

    QString filePath() const { return filePath_; }
    // True when the volume/embedding are not backed by files (saving writes them).
    bool hasGeneratedData() const { return hasData() && scene_.files.volume.empty(); }
    bool isDirty() const { return dirty_; }
    QUndoStack* undoStack() { return &undo_; }

    // One undoable TF edit: `edit` is applied to a copy of the TF; if it throws (std::exception)
    // nothing changes and the message is returned in *error (if given). An edit that changes
    // nothing pushes no step. Consecutive edits with the same non-zero mergeKey collapse into
    // one undo step until endMerge() (or an edit with another key) — e.g. one drag, one slider move.
    bool editTf(const QString& text, const std::function<void(TransferFunction&)>& edit, int mergeKey = 0,
                QString* error = nullptr);
    void endMerge();

    // Validated against the volume (InputError); emits settingsChanged when different.
    void setSettings(const RenderSettings& s);
    void setCamera(const Camera& c);
    // True while the camera is the default framing setScene() gave a scene without one (no user
    // change since): the view refits it to its own aspect with setFramingCamera, which changes
    // nothing the user made, so it does not mark the document dirty.
    bool cameraIsFraming() const { return cameraIsFraming_; }
    void setFramingCamera(const Camera& c);

signals:
    void tfChanged();
    void settingsChanged();
    void cameraChanged();
    // Volume/embedding replaced (a new scene); tfChanged/settingsChanged/cameraChanged follow.
    void dataChanged();
    void dirtyChanged(bool dirty);
    void filePathChanged(const QString& path);

private:
    friend class TfUndoCommand;
    void applyTf(const TransferFunction& tf); // from the undo stack
    void updateDirty();

    Scene scene_;
    QString filePath_;
    QUndoStack undo_;
    int mergeSerial_ = 1;
    int lastMergeKey_ = 0;
    bool viewDirty_ = false; // settings or camera changed since the last save/load
    bool cameraIsFraming_ = false;
    bool dirty_ = false;
};

} // namespace mvr::ui
