#pragma once
// Volume ▸ Load region… behind the dialog: loads a region of the shown scene's files at a level
// (core/VolumeRegion.h) on a worker thread and shows it in the document with the same TF,
// settings and file; "Back to overview" shows the scene as it was before the first region again.
//
// The TF is one for every level: a region's embedding rows are the file's rows and keep the whole
// file's bounds (extractRegion), so a TF region drawn on the overview selects the same points at
// every level. TF edits made at any level are kept when switching (SceneDocument::setRegionData
// keeps the TF and its undo history). The camera is re-fitted to a loaded region; going back
// restores the overview's camera as it was left.
//
// The load runs loadSceneData (the scenes' own loading path, src/core/SceneJson.cpp) with the new
// region. That call reports no progress, so progress is a stage (busy) and Cancel abandons the
// load: the document is left as it was, the read finishes on its thread and its result is dropped.
#include "core/Camera.h"
#include "core/Embedding.h"
#include "core/Volume.h"
#include "core/VolumeRegion.h"
#include "ui/RegionOfInterest.h"

#include <QObject>
#include <QString>

#include <memory>
#include <optional>
#include <thread>
#include <vector>

namespace mvr::ui {

class SceneDocument;

class RegionOfInterestLoader : public QObject {
    Q_OBJECT
public:
    explicit RegionOfInterestLoader(SceneDocument* doc, QObject* parent = nullptr);
    ~RegionOfInterestLoader() override; // abandons a running load and waits for its read to end

    SceneDocument* document() const { return doc_; }
    // Why no region can be loaded now, or "" when one can: no data, or data no file backs (a
    // generated phantom: save it first).
    QString unavailableReason() const;
    // The shown volume in file voxels (regionFrame of the document's region and volume).
    RegionFrame frame() const;

    // Starts loading `r` (file voxels, as regionFromBox gives; loadSceneData checks it against the
    // file and its InputError is the finished() message). Returns false with the reason in *error
    // when it cannot start (unavailable, a load already running).
    bool load(const VolumeRegion& r, QString* error = nullptr);
    // Abandons the running load (nothing changes); emits cancelled().
    void cancel();
    bool busy() const { return job_ != nullptr; }
    // Reads still running on their threads (an abandoned one too, until its read ends).
    int runningReads() const;

    // The document shows a region loaded here; backToOverview() shows the scene from before again.
    bool hasOverview() const { return overview_.has_value(); }
    VolumeRegion overviewRegion() const { return overview_ ? overview_->region : VolumeRegion{}; }
    void backToOverview();

    // "region 16:48,8:32,0: at level 1 (32×24×64 voxels)", or "whole volume at level 1 (…)".
    static QString describe(const VolumeRegion& r, VolumeSize size);

signals:
    void busyChanged(bool busy);
    void stageChanged(const QString& stage);
    // A load ended: ok with the description of what is shown, or the error (InputError text).
    void finished(bool ok, const QString& message);
    void cancelled();
    void overviewChanged(bool has);

private:
    struct Job;
    struct Overview {
        VolumeRegion region;
        std::shared_ptr<const Volume> volume;
        std::shared_ptr<const Embedding> embedding;
        std::optional<Camera> camera; // absent: it was the framing
    };
    void deliver(const std::shared_ptr<Job>& job);
    void show(const VolumeRegion& r, std::shared_ptr<const Volume> v, std::shared_ptr<const Embedding> e,
              std::optional<Camera> camera);
    void endJob();
    void joinEnded(); // the threads whose read has ended

    SceneDocument* doc_;
    std::shared_ptr<Job> job_;
    struct Worker {
        std::thread thread;
        std::shared_ptr<Job> job;
    };
    std::vector<Worker> workers_; // a cancelled load's read may still run beside a new one
    std::optional<Overview> overview_;
    bool applying_ = false; // our own data change (not a new scene)
};

} // namespace mvr::ui
