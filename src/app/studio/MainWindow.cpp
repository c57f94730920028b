#include "MainWindow.h"

#include "DockScrollArea.h"
#include "EmbedDialog.h"

#include "ui/FullDataProgressWidget.h"
#include "ui/MaterialMatrixWidget.h"
#include "ui/RegionOfInterestDialog.h"
#include "ui/RegionOfInterestLoader.h"
#include "ui/SceneDocument.h"
#include "ui/SettingsPanel.h"
#include "ui/TfEditorWidget.h"
#include "ui/VolumeViewWidget.h"

#include <QAction>
#include <QAbstractSpinBox>
#include <QApplication>
#include <QCloseEvent>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QScrollArea>
#include <QSettings>
#include <QShowEvent>
#include <QTimer>
#include <QSpinBox>
#include <QStatusBar>
#include <QUndoStack>

#include <algorithm>
#include <exception>

namespace mvr::studio {

namespace {

const QString kSceneFilter = QObject::tr("mvr scenes (*.json);;All files (*)");
const QString kVolumeFilter = QObject::tr("Volumes (*.nrrd *.nhdr *.nii *.nii.gz *.raw *.bin);;All files (*)");
const QString kEmbeddingFilter = QObject::tr("Embeddings (*.npy *.csv *.f32 *.raw *.bin);;All files (*)");
const QString kMaskFilter = QObject::tr("Masks (*.npy *.nrrd *.nii *.nii.gz *.raw);;All files (*)");

// A file field with a browse button.
QWidget* fileRow(QWidget* parent, QLineEdit*& edit, const QString& caption, const QString& filter) {
    auto* w = new QWidget(parent);
    auto* h = new QHBoxLayout(w);
    h->setContentsMargins(0, 0, 0, 0);
    edit = new QLineEdit(w);
    edit->setMinimumWidth(320);
    auto* browse = new QPushButton(QObject::tr("Browse…"), w);
    h->addWidget(edit, 1);
    h->addWidget(browse);
    QLineEdit* e = edit;
    QObject::connect(browse, &QPushButton::clicked, w, [w, e, caption, filter] {
        const QString f = QFileDialog::getOpenFileName(w, caption, QFileInfo(e->text()).path(), filter);
        if (!f.isEmpty()) e->setText(f);
    });
    return w;
}

constexpr int kMaxRecentFiles = 8;

} // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
    doc_ = new ui::SceneDocument(this);
    view_ = new ui::VolumeViewWidget(doc_, this);
    regions_ = new ui::RegionOfInterestLoader(doc_, this);
    setCentralWidget(view_);

    tfEditor_ = new ui::TfEditorWidget(doc_);
    tfDock_ = new QDockWidget(tr("Transfer function"), this);
    tfDock_->setObjectName(QStringLiteral("tfDock"));
    // The canvas's height follows the dock's width: the vertical bar stays (DockScrollArea.h).
    tfDock_->setWidget(new DockScrollArea(tfEditor_, true));
    addDockWidget(Qt::LeftDockWidgetArea, tfDock_);

    settings_ = new ui::SettingsPanel(doc_);
    settingsDock_ = new QDockWidget(tr("Render settings"), this);
    settingsDock_->setObjectName(QStringLiteral("settingsDock"));
    settingsDock_->setWidget(new DockScrollArea(settings_));
    addDockWidget(Qt::RightDockWidgetArea, settingsDock_);

    matrix_ = new ui::MaterialMatrixWidget(doc_);
    matrixDock_ = new QDockWidget(tr("Material transitions"), this);
    matrixDock_->setObjectName(QStringLiteral("matrixDock"));
    matrixDock_->setWidget(new DockScrollArea(matrix_));
    addDockWidget(Qt::RightDockWidgetArea, matrixDock_);
    applyDefaultDockSizes();
    defaultState_ = saveState();

    buildMenus();
    connectFeedback();
    shownMode_ = doc_->scene().settings.mode;
    connect(doc_, &ui::SceneDocument::dirtyChanged, this, [this] { updateTitle(); });
    connect(doc_, &ui::SceneDocument::filePathChanged, this, [this] { updateTitle(); });
    connect(doc_, &ui::SceneDocument::dataChanged, this, [this] { updateTitle(); });
    updateTitle();
    progress_ = new ui::FullDataProgressWidget(view_);
    // No taller than the status bar's text line: the bar keeps its height whether a run shows or not.
    progress_->setMaximumHeight(statusBar()->fontMetrics().height());
    statusBar()->addPermanentWidget(progress_);
    // The view's hover read-out (voxel, region, top channels) on the right of the status bar.
    auto* hover = new QLabel(statusBar());
    hover->setMinimumWidth(1); // a long read-out is cut, never widens the window
    statusBar()->addPermanentWidget(hover);
    connect(view_, &ui::VolumeViewWidget::hoverChanged, hover, &QLabel::setText);
    statusBar()->showMessage(tr("Open a scene (Ctrl+O), a volume + embedding (Ctrl+Shift+O) or a phantom (Ctrl+N)."));
    restoreLayout();
}

MainWindow::~MainWindow() {
    // The document (a child) clears its undo stack when it goes, after this part of the window:
    // no status messages from a window half gone.
    disconnect(doc_->undoStack(), nullptr, this, nullptr);
    disconnect(doc_, nullptr, this, nullptr);
    disconnect(view_, nullptr, this, nullptr);
}

void MainWindow::applyDefaultDockSizes() {
    // The TF canvas is the main work surface: its dock gets the space first (it is square, so
    // its width is its size); the settings get what their fields need.
    // At least the editor's own minimum width (no sideways scrolling of the canvas).
    const int w = std::max(width(), 800);
    const int editor = tfEditor_->minimumSizeHint().width() + 24; // + a vertical scroll bar
    const int settings = std::max(200, std::min(settings_->minimumSizeHint().width() + 24, int(w * 0.3)));
    resizeDocks({tfDock_, settingsDock_}, {std::max(editor, int(w * 0.34)), settings}, Qt::Horizontal);
}

void MainWindow::restoreLayout() {
    QSettings s;
    const QByteArray geometry = s.value(QStringLiteral("window/geometry")).toByteArray();
    const QByteArray state = s.value(QStringLiteral("window/state")).toByteArray();
    if (!geometry.isEmpty()) restoreGeometry(geometry);
    if (!state.isEmpty()) layoutRestored_ = restoreState(state);
    refreshRecentMenu();
}

void MainWindow::saveLayout() {
    QSettings s;
    s.setValue(QStringLiteral("window/geometry"), saveGeometry());
    s.setValue(QStringLiteral("window/state"), saveState());
}

void MainWindow::resetLayout() {
    restoreState(defaultState_);
    for (QDockWidget* d : {tfDock_, matrixDock_, settingsDock_}) {
        d->setFloating(false);
        d->show();
    }
    applyDefaultDockSizes();
    statusBar()->showMessage(tr("Layout reset"), 4000);
}

QStringList MainWindow::recentFiles() const { return QSettings().value(QStringLiteral("recentFiles")).toStringList(); }

void MainWindow::addRecentFile(const QString& path) {
    const QString abs = QFileInfo(path).absoluteFilePath();
    QStringList list = recentFiles();
    list.removeAll(abs);
    list.prepend(abs);
    while (list.size() > kMaxRecentFiles) list.removeLast();
    QSettings().setValue(QStringLiteral("recentFiles"), list);
    refreshRecentMenu();
}

void MainWindow::refreshRecentMenu() {
    if (!recentMenu_) return;
    recentMenu_->clear();
    const QStringList list = recentFiles();
    for (int i = 0; i < list.size(); ++i) {
        const QString path = list[i];
        QAction* a = recentMenu_->addAction(QStringLiteral("&%1 %2").arg(i + 1).arg(QFileInfo(path).fileName()));
        a->setToolTip(path);
        a->setStatusTip(path);
        connect(a, &QAction::triggered, this, [this, path] {
            if (confirmDiscard()) openScene(path);
        });
    }
    if (list.isEmpty()) recentMenu_->addAction(tr("(none)"))->setEnabled(false);
    recentMenu_->setEnabled(true);
}

void MainWindow::buildMenus() {
    QMenu* file = menuBar()->addMenu(tr("&File"));
    file->addAction(tr("&New phantom…"), QKeySequence::New, this, &MainWindow::newPhantomDialog);
    file->addAction(tr("&Open scene…"), QKeySequence::Open, this, &MainWindow::openSceneDialog);
    file->addAction(tr("Open &data…"), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_O), this,
                    &MainWindow::openDataDialog);
    recentMenu_ = file->addMenu(tr("Open &recent"));
    refreshRecentMenu();
    file->addSeparator();
    file->addAction(tr("&Save"), QKeySequence::Save, this, [this] { save(); });
    file->addAction(tr("Save &as…"), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S), this, [this] { saveAs(); });
    file->addSeparator();
    file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);

    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    QAction* undo = doc_->undoStack()->createUndoAction(this, tr("&Undo"));
    undo->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Z));
    QAction* redo = doc_->undoStack()->createRedoAction(this, tr("&Redo"));
    redo->setShortcuts({QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z), QKeySequence(Qt::CTRL | Qt::Key_Y)});
    edit->addAction(undo);
    edit->addAction(redo);

    QMenu* view = menuBar()->addMenu(tr("&View"));
    view->addAction(tr("&Reset camera"), QKeySequence(Qt::CTRL | Qt::Key_0), view_, &ui::VolumeViewWidget::resetCamera);
    view->addAction(tr("&Fit volume"), QKeySequence(Qt::Key_F), view_, &ui::VolumeViewWidget::fitCamera);
    QMenu* presets = view->addMenu(tr("View &from"));
    for (ViewPreset p : kViewPresets) {
        const QString name = QString::fromUtf8(viewPresetName(p).data(), qsizetype(viewPresetName(p).size()));
        presets->addAction(name, view_, [this, p] { view_->setViewPreset(p); })->setObjectName("view-" + name);
    }
    view->addSeparator();
    view->addAction(tfDock_->toggleViewAction());
    view->addAction(matrixDock_->toggleViewAction());
    view->addAction(settingsDock_->toggleViewAction());
    view->addSeparator();
    view->addAction(tr("Reset &layout"), this, &MainWindow::resetLayout);

    QMenu* volume = menuBar()->addMenu(tr("V&olume"));
    volume->addAction(tr("Load &region…"), QKeySequence(Qt::CTRL | Qt::Key_R), this, &MainWindow::loadRegionDialog)
        ->setObjectName(QStringLiteral("load-region"));
    QAction* back = volume->addAction(tr("&Back to overview"), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_R), regions_,
                                      &ui::RegionOfInterestLoader::backToOverview);
    back->setObjectName(QStringLiteral("back-to-overview"));
    back->setEnabled(false);
    connect(regions_, &ui::RegionOfInterestLoader::overviewChanged, back, &QAction::setEnabled);
    connect(regions_, &ui::RegionOfInterestLoader::stageChanged, this, [this](const QString& m) { statusBar()->showMessage(m); });
    connect(regions_, &ui::RegionOfInterestLoader::finished, this, [this](bool ok, const QString& m) {
        if (ok) statusBar()->showMessage(tr("Showing %1").arg(m));
        else report(tr("Cannot load the region"), m);
    });

    QMenu* help = menuBar()->addMenu(tr("&Help"));
    help->addAction(tr("&Keyboard shortcuts"), QKeySequence(Qt::Key_F1), this, [this] {
        lastInfo_ = shortcutsText();
        if (dialogs_) QMessageBox::information(this, tr("Keyboard shortcuts"), lastInfo_);
    });
    help->addAction(tr("&About mvr-studio"), this, [this] {
        lastInfo_ = aboutText();
        if (dialogs_) QMessageBox::about(this, tr("About mvr-studio"), lastInfo_);
    });
}

QString MainWindow::aboutText() const {
    return tr("<b>mvr-studio %1</b> — multivariate volume rendering with transfer functions painted on a "
              "2-D embedding of the voxels.<br><br>Qt %2<br>OpenGL: %3")
        .arg(QStringLiteral(MVR_VERSION), QString::fromLatin1(qVersion()), view_->glDescription().toHtmlEscaped());
}

QString MainWindow::shortcutsText() const {
    // The menus' own shortcuts (so the list cannot drift from them), then the views' keys and mouse.
    QString rows;
    const auto row = [&rows](const QString& keys, const QString& what) {
        rows += QStringLiteral("<tr><td><b>%1</b></td><td>&nbsp;&nbsp;%2</td></tr>").arg(keys.toHtmlEscaped(), what.toHtmlEscaped());
    };
    for (QAction* top : menuBar()->actions()) {
        if (!top->menu()) continue;
        for (QAction* a : top->menu()->actions()) {
            if (a->shortcuts().isEmpty()) continue;
            QStringList keys;
            for (const QKeySequence& k : a->shortcuts()) keys << k.toString(QKeySequence::NativeText);
            row(keys.join(QStringLiteral(", ")), QString(a->text()).remove(QLatin1Char('&')).remove(QStringLiteral("…")));
        }
    }
    row(tr("R / L"), tr("Transfer function: rectangle / lasso tool"));
    row(tr("Delete"), tr("Transfer function: delete the selected region"));
    row(tr("Left drag"), tr("3-D view: rotate"));
    row(tr("Right drag"), tr("3-D view: pan"));
    row(tr("Wheel"), tr("3-D view: zoom"));
    return QStringLiteral("<table>%1</table>").arg(rows);
}

void MainWindow::connectFeedback() {
    // The status bar says what happened: edits (and undo/redo), mode changes, full-data runs.
    QUndoStack* stack = doc_->undoStack();
    connect(stack, &QUndoStack::indexChanged, this, [this, stack](int index) {
        if (index > undoIndex_ && index > 0)
            statusBar()->showMessage(tr("Edited: %1").arg(stack->text(index - 1)), 5000);
        else if (index < undoIndex_)
            statusBar()->showMessage(tr("Undone: %1").arg(stack->text(index)), 5000);
        undoIndex_ = index;
    });
    connect(doc_, &ui::SceneDocument::dataChanged, this, [this, stack] {
        undoIndex_ = stack->index();
        shownMode_ = doc_->scene().settings.mode;
    });
    connect(doc_, &ui::SceneDocument::settingsChanged, this, [this] {
        const RenderMode m = doc_->scene().settings.mode;
        if (m == shownMode_) return;
        shownMode_ = m;
        const ModeInfo& info = modeInfo(m);
        statusBar()->showMessage(tr("Render mode: %1 — %2")
                                     .arg(QString::fromUtf8(info.name.data(), qsizetype(info.name.size())),
                                          QString::fromUtf8(info.label.data(), qsizetype(info.label.size()))),
                                 5000);
    });
    connect(view_, &ui::VolumeViewWidget::runningChanged, this, [this](bool on) {
        if (on) {
            runClock_.start();
            return;
        }
        const double s = runClock_.isValid() ? double(runClock_.elapsed()) / 1000.0 : 0.0;
        if (!view_->errorText().isEmpty())
            statusBar()->showMessage(tr("Full-data run stopped by an error after %1 s").arg(s, 0, 'f', 1));
        else if (view_->progress() >= 1.0)
            statusBar()->showMessage(tr("Full-data run finished in %1 s").arg(s, 0, 'f', 1));
        else
            statusBar()->showMessage(tr("Full-data run cancelled after %1 s (%2 % done); the next change resumes it")
                                         .arg(s, 0, 'f', 1)
                                         .arg(int(view_->progress() * 100.0)));
    });
}

void MainWindow::updateTitle() {
    const ui::SceneDocument& d = *doc_;
    QString name = d.filePath().isEmpty() ? QString::fromStdString(d.scene().name) : QFileInfo(d.filePath()).fileName();
    if (name.isEmpty()) name = tr("untitled");
    if (d.hasData() && !d.scene().region.whole()) // which part and level is shown
        name += QStringLiteral(" [%1]").arg(ui::RegionOfInterestLoader::describe(d.scene().region, d.scene().volume->size()));
    setWindowTitle(tr("%1[*] — mvr-studio").arg(name));
    setWindowModified(d.isDirty());
}

void MainWindow::report(const QString& what, const QString& message) {
    lastError_ = message;
    statusBar()->showMessage(what + QStringLiteral(": ") + message.section(QLatin1Char('\n'), 0, 0));
    if (dialogs_) QMessageBox::critical(this, what, message);
}

bool MainWindow::openScene(const QString& path) {
    try {
        doc_->loadFile(path);
    } catch (const std::exception& e) {
        report(tr("Cannot open %1").arg(QFileInfo(path).fileName()), QString::fromStdString(e.what()));
        return false;
    }
    lastError_.clear();
    addRecentFile(path);
    statusBar()->showMessage(tr("Opened %1").arg(path));
    return true;
}

bool MainWindow::openData(const QString& volume, const QString& embedding, const QString& mask) {
    try {
        doc_->loadData(volume, embedding, mask);
    } catch (const std::exception& e) {
        report(tr("Cannot open the data"), QString::fromStdString(e.what()));
        return false;
    }
    lastError_.clear();
    statusBar()->showMessage(tr("Opened %1 with %2").arg(volume, embedding));
    return true;
}

EmbedDialog* MainWindow::computeEmbedding(const QString& volume, const QString& mask) {
    const EmbedLocation loc = EmbedRunner::locate();
    if (loc.program.isEmpty()) {
        report(tr("Cannot compute an embedding"), loc.error);
        return nullptr;
    }
    auto* dlg = new EmbedDialog(loc.program, volume, mask, this);
    dlg->setAttribute(Qt::WA_DeleteOnClose);
    connect(dlg, &EmbedDialog::sceneReady, this, [this](const QString& scene) { openScene(scene); });
    connect(dlg, &EmbedDialog::failed, this, [this](const QString& message) { // the dialog shows it in full
        lastError_ = message;
        statusBar()->showMessage(tr("mvr-embed: ") + message.section(QLatin1Char('\n'), 0, 0));
    });
    dlg->open();
    return dlg;
}

bool MainWindow::newPhantom(const PhantomParams& p) {
    try {
        doc_->newPhantom(p);
    } catch (const std::exception& e) {
        report(tr("Cannot generate the phantom"), QString::fromStdString(e.what()));
        return false;
    }
    lastError_.clear();
    statusBar()->showMessage(tr("Generated a phantom of %1 voxels with %2 values per voxel")
                                 .arg(QStringLiteral("%1×%1×%1").arg(p.size))
                                 .arg(p.dims));
    return true;
}

bool MainWindow::saveTo(const QString& path) {
    commitPendingEdit();
    try {
        doc_->save(path);
    } catch (const std::exception& e) {
        report(tr("Cannot save %1").arg(QFileInfo(path).fileName()), QString::fromStdString(e.what()));
        return false;
    }
    lastError_.clear();
    addRecentFile(path);
    statusBar()->showMessage(tr("Saved %1").arg(path));
    return true;
}

void MainWindow::commitPendingEdit() {
    // Spin boxes and line edits commit on Enter or focus-out (no keyboard tracking): a value typed
    // but not committed must reach the scene before it is saved or the changes are weighed.
    if (QWidget* w = QApplication::focusWidget()) {
        if (auto* spin = qobject_cast<QAbstractSpinBox*>(w)) spin->interpretText();
        w->clearFocus();
    }
}

bool MainWindow::save() {
    commitPendingEdit(); // before the hasData / file checks too: it may make the document dirty
    if (!doc_->hasData()) return false;
    if (doc_->filePath().isEmpty()) return saveAs();
    return saveTo(doc_->filePath());
}

bool MainWindow::saveAs() {
    commitPendingEdit();
    if (!doc_->hasData()) return false;
    QString start = doc_->filePath();
    if (start.isEmpty()) start = QString::fromStdString(doc_->scene().name) + QStringLiteral(".json");
    const QString path = QFileDialog::getSaveFileName(this, tr("Save scene"), start, kSceneFilter);
    if (path.isEmpty()) return false;
    return saveTo(path);
}

bool MainWindow::confirmDiscard() {
    commitPendingEdit();
    // Without data there is nothing a file could hold (save() refuses): nothing to lose.
    if (!doc_->isDirty() || !dialogs_ || !doc_->hasData()) return true;
    const auto answer = QMessageBox::question(this, tr("Unsaved changes"),
                                              tr("The scene has unsaved changes. Save them first?"),
                                              QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
    if (answer == QMessageBox::Cancel) return false;
    if (answer == QMessageBox::Save) return save();
    return true;
}

void MainWindow::showEvent(QShowEvent* e) {
    QMainWindow::showEvent(e);
    if (shownOnce_) return;
    shownOnce_ = true;
    // The default dock sizes for the size the window is shown at (not the constructor's).
    if (!layoutRestored_) QTimer::singleShot(0, this, [this] { applyDefaultDockSizes(); });
}

void MainWindow::closeEvent(QCloseEvent* e) {
    if (confirmDiscard()) {
        saveLayout();
        e->accept();
    } else {
        e->ignore();
    }
}

void MainWindow::openSceneDialog() {
    if (!confirmDiscard()) return;
    const QString path = QFileDialog::getOpenFileName(this, tr("Open scene"), QFileInfo(doc_->filePath()).path(), kSceneFilter);
    if (!path.isEmpty()) openScene(path);
}

void MainWindow::openDataDialog() {
    if (!confirmDiscard()) return;
    QDialog dlg(this);
    dlg.setWindowTitle(tr("Open volume and embedding"));
    auto* form = new QFormLayout(&dlg);
    QLineEdit *volume = nullptr, *embedding = nullptr, *mask = nullptr;
    form->addRow(tr("Volume"), fileRow(&dlg, volume, tr("Volume file"), kVolumeFilter));
    form->addRow(tr("Embedding (N×2)"), fileRow(&dlg, embedding, tr("Embedding file"), kEmbeddingFilter));
    form->addRow(tr("Mask (optional)"), fileRow(&dlg, mask, tr("Mask file"), kMaskFilter));
    form->addRow(new QLabel(tr("No embedding yet? Leave it empty to compute one with mvr-embed."), &dlg));
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Open | QDialogButtonBox::Cancel, &dlg);
    form->addRow(buttons);
    connect(buttons, &QDialogButtonBox::accepted, &dlg, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, &dlg, &QDialog::reject);
    if (dlg.exec() != QDialog::Accepted) return;
    if (embedding->text().trimmed().isEmpty() && !volume->text().trimmed().isEmpty())
        computeEmbedding(volume->text().trimmed(), mask->text().trimmed());
    else
        openData(volume->text().trimmed(), embedding->text().trimmed(), mask->text().trimmed());
}

void MainWindow::loadRegionDialog() {
    ui::RegionOfInterestDialog dlg(regions_, this);
    dlg.exec();
}

void MainWindow::newPhantomDialog() {
    if (!confirmDiscard()) return;
    QDialog dlg(this);
    dlg.setWindowTitle(tr("New phantom"));
    auto* form = new QFormLayout(&dlg);
    auto* size = new QSpinBox(&dlg);
    size->setRange(4, 512);
    size->setValue(64);
    size->setSuffix(tr(" ³ voxels"));
    auto* dims = new QSpinBox(&dlg);
    dims->setRange(1, 550);
    dims->setValue(8);
    auto* seed = new QSpinBox(&dlg);
    seed->setRange(1, 1000000);
    seed->setValue(1);
    form->addRow(tr("Size N"), size);
    form->addRow(tr("Values per voxel D"), dims);
    form->addRow(tr("Seed"), seed);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dlg);
    form->addRow(buttons);
    connect(buttons, &QDialogButtonBox::accepted, &dlg, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, &dlg, &QDialog::reject);
    if (dlg.exec() != QDialog::Accepted) return;
    PhantomParams p;
    p.size = size->value();
    p.dims = dims->value();
    p.seed = std::uint64_t(seed->value());
    QApplication::setOverrideCursor(Qt::WaitCursor);
    newPhantom(p);
    QApplication::restoreOverrideCursor();
}

} // namespace mvr::studio
