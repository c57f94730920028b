#include "ui/RegionOfInterestLoader.h"

#include "core/Scene.h"
#include "ui/SceneDocument.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <utility>

namespace mvr::ui {

struct RegionOfInterestLoader::Job {
    Scene scene;                                  // the description with the new region; data filled by the worker
    std::shared_ptr<const Volume> shownAtStart;   // the document's volume when the load started
    std::string error;
    std::atomic<bool> cancelled{false};
    std::atomic<bool> done{false};
};

RegionOfInterestLoader::RegionOfInterestLoader(SceneDocument* doc, QObject* parent) : QObject(parent), doc_(doc) {
    // Another scene (File ▸ Open, New phantom): the overview belongs to the scene that is gone.
    connect(doc_, &SceneDocument::dataChanged, this, [this] {
        if (applying_ || !overview_) return;
        overview_.reset();
        emit overviewChanged(false);
    });
}

RegionOfInterestLoader::~RegionOfInterestLoader() {
    if (job_) job_->cancelled = true;
    for (Worker& w : workers_) w.thread.join();
}

QString RegionOfInterestLoader::unavailableReason() const {
    if (!doc_->hasData()) return tr("Open a scene first.");
    if (doc_->hasGeneratedData())
        return tr("The data are not in files yet (a generated phantom): save the scene (File ▸ Save as) to load "
                  "regions of it.");
    return {};
}

RegionFrame RegionOfInterestLoader::frame() const {
    const Scene& s = doc_->scene();
    return regionFrame(s.region, s.volume ? s.volume->size() : VolumeSize{1, 1, 1});
}

bool RegionOfInterestLoader::load(const VolumeRegion& r, QString* error) {
    QString why = unavailableReason();
    if (why.isEmpty() && job_) why = tr("A region is being loaded already.");
    if (!why.isEmpty()) {
        if (error) *error = why;
        return false;
    }
    joinEnded();
    auto job = std::make_shared<Job>();
    const Scene& cur = doc_->scene();
    job->scene.name = cur.name;
    job->scene.baseDir = cur.baseDir;
    job->scene.files = cur.files;
    job->scene.settings = cur.settings; // loadSceneData checks them against the data's D
    job->scene.region = r;
    job->shownAtStart = cur.volume;
    job_ = job;
    emit busyChanged(true);
    emit stageChanged(tr("Reading %1: %2 at level %3")
                          .arg(QString::fromStdString(cur.files.volume),
                               r.min == glm::ivec3(0) && r.max == glm::ivec3(-1) ? tr("the whole volume")
                                                                                   : tr("region %1").arg(QString::fromStdString(roiText(r))))
                          .arg(r.downsample));
    workers_.push_back({std::thread([this, job] {
        try {
            loadSceneData(job->scene);
        } catch (const std::exception& e) {
            job->error = e.what();
            job->scene.volume.reset();
            job->scene.embedding.reset();
        }
        job->done = true;
        // The destructor joins this thread before the object goes, so `this` is alive here; the
        // queued call is dropped with the object if it goes first.
        QMetaObject::invokeMethod(this, [this, job] { deliver(job); }, Qt::QueuedConnection);
    }), job});
    return true;
}

void RegionOfInterestLoader::cancel() {
    if (!job_) return;
    job_->cancelled = true;
    endJob();
    emit stageChanged(tr("Cancelled; the scene is as it was"));
    emit cancelled();
}

int RegionOfInterestLoader::runningReads() const {
    return int(std::count_if(workers_.begin(), workers_.end(), [](const Worker& w) { return !w.job->done; }));
}

void RegionOfInterestLoader::joinEnded() {
    // A done job's thread is at its last statement: joining it waits no longer than that.
    for (auto it = workers_.begin(); it != workers_.end();) {
        if (!it->job->done) {
            ++it;
            continue;
        }
        it->thread.join();
        it = workers_.erase(it);
    }
}

void RegionOfInterestLoader::endJob() {
    job_.reset();
    emit busyChanged(false);
}

void RegionOfInterestLoader::deliver(const std::shared_ptr<Job>& job) {
    joinEnded(); // this job's thread among them
    if (job->cancelled || job_ != job) return; // abandoned: nothing changes
    endJob();
    if (!job->error.empty()) {
        emit finished(false, QString::fromStdString(job->error));
        return;
    }
    if (doc_->scene().volume != job->shownAtStart) {
        emit finished(false, tr("The scene changed while the region was read; nothing was loaded."));
        return;
    }
    // The first region remembers the scene it was loaded from (later ones keep that overview).
    const Scene& cur = doc_->scene();
    Overview before{cur.region, cur.volume, cur.embedding,
                    doc_->cameraIsFraming() ? std::nullopt : std::optional<Camera>(cur.camera)};
    try {
        show(job->scene.region, job->scene.volume, job->scene.embedding, std::nullopt);
    } catch (const std::exception& e) {
        emit finished(false, QString::fromStdString(e.what()));
        return;
    }
    if (!overview_) {
        overview_ = std::move(before);
        emit overviewChanged(true);
    }
    emit finished(true, describe(job->scene.region, job->scene.volume->size()));
}

void RegionOfInterestLoader::show(const VolumeRegion& r, std::shared_ptr<const Volume> v,
                                  std::shared_ptr<const Embedding> e, std::optional<Camera> camera) {
    applying_ = true;
    try {
        doc_->setRegionData(r, std::move(v), std::move(e), std::move(camera));
    } catch (...) {
        applying_ = false;
        throw;
    }
    applying_ = false;
}

void RegionOfInterestLoader::backToOverview() {
    if (!overview_ || job_) return;
    Overview ov = std::move(*overview_);
    overview_.reset();
    show(ov.region, ov.volume, ov.embedding, ov.camera);
    emit overviewChanged(false);
}

QString RegionOfInterestLoader::describe(const VolumeRegion& r, VolumeSize size) {
    const QString what = r.min == glm::ivec3(0) && r.max == glm::ivec3(-1)
                             ? tr("whole volume")
                             : tr("region %1").arg(QString::fromStdString(roiText(r)));
    return tr("%1 at level %2 (%3×%4×%5 voxels)").arg(what).arg(r.downsample).arg(size.x).arg(size.y).arg(size.z);
}

} // namespace mvr::ui
