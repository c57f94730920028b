// The `manivault` tests' driver plugin: waits for Studio, then runs the case MVR_MV_TEST names
// (tests/manivault/README.md; the cases are in *Cases.cpp, their helpers in DriverSupport.h).
#include "MvrTestDriver.h"
#include "DriverSupport.h"

#include <Application.h>
#include <ApplicationStartupTask.h>
#include <AbstractProjectManager.h>
#include <CoreInterface.h>

#include <QMainWindow>
#include <QTimer>

#include <cstdio>
#include <cstdlib>

namespace mvr::mvtest {

using namespace mv;

namespace {

void run() {
    const QString which = qEnvironmentVariable("MVR_MV_TEST");
    say("case " + which);
    // Views live in a project: a blank one, unless Studio opened one (-p).
    if (!mv::projects().hasProject()) mv::projects().newBlankProject();
    check(waitFor([] { return mv::projects().hasProject(); }, 20000), "Studio has a project");
    if (which == "modes") caseModes();
    else if (which == "tf-edit") caseTfEdit();
    else if (which == "bad-data") caseBadData();
    else if (which == "project-save") caseProjectSave();
    else if (which == "project-open") caseProjectOpen();
    else if (which == "selection") caseSelection();
    else if (which == "subset") caseSubset();
    else if (which == "screenshot") caseScreenshot();
    else if (which == "tsne") caseTsne();
    else if (which == "tsne-subset") caseTsneSubset();
    else if (which == "user-flow") caseUserFlow();
    else if (which == "loader-volume") caseLoaderVolume();
    else if (which == "loader-scene") caseLoaderScene();
    else if (which == "loader-bad") caseLoaderBad();
    else if (which == "progress") caseProgress();
    else check(false, "unknown case " + which);
    finish();
}

} // namespace

void MvrTestDriverFactory::initialize() {
    ViewPluginFactory::initialize();
    if (qEnvironmentVariableIsEmpty("MVR_MV_TEST")) return; // an ordinary Studio start: do nothing
    // A hang fails instead of blocking: the whole case has this long.
    const int limit = qEnvironmentVariableIntValue("MVR_MV_TIMEOUT_S") > 0 ? qEnvironmentVariableIntValue("MVR_MV_TIMEOUT_S") : 120;
    auto* watchdog = new QTimer(this);
    watchdog->setSingleShot(true);
    connect(watchdog, &QTimer::timeout, this, [limit] {
        say(QString("FAIL timed out after %1 s").arg(limit));
        std::fflush(nullptr);
        std::_Exit(3);
    });
    watchdog->start(limit * 1000);
    // Start once Studio's core is initialised and its main window is shown.
    auto* poll = new QTimer(this);
    connect(poll, &QTimer::timeout, this, [poll] {
        if (!mv::core() || !mv::core()->isInitialized()) return;
        QMainWindow* w = Application::getMainWindow();
        if (!w || !w->isVisible()) return;
        if (!Application::current()->getStartupTask().isFinished()) return;
        poll->stop();
        QTimer::singleShot(0, [] { run(); });
    });
    poll->start(100);
}

QIcon MvrTestDriverFactory::getIcon(const QColor& color) const {
    return Application::getIconFont("FontAwesome").getIcon("vial", color);
}

} // namespace mvr::mvtest

