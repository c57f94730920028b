#pragma once
// mvr-studio's main window: the volume view in the centre, docks for the TF editor, the material
// matrix and the render settings, and the File menu that opens a scene JSON, a volume +
// embedding pair or a generated phantom, and saves the user's work (TF, camera, settings) into
// the scene JSON. Errors from bad files are shown with the full InputError text. The status bar
// shows a full-data run's progress with a Cancel button.
#include "core/Phantom.h"

#include "core/RenderMode.h"

#include <QByteArray>
#include <QElapsedTimer>
#include <QMainWindow>
#include <QString>
#include <QStringList>

class QDockWidget;
class QMenu;

namespace mvr::ui {
class FullDataProgressWidget;
class MaterialMatrixWidget;
class RegionOfInterestLoader;
class SceneDocument;
class SettingsPanel;
class TfEditorWidget;
class VolumeViewWidget;
} // namespace mvr::ui

namespace mvr::studio {

class EmbedDialog;

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    ui::SceneDocument* document() const { return doc_; }
    ui::VolumeViewWidget* view() const { return view_; }
    ui::TfEditorWidget* tfEditor() const { return tfEditor_; }
    ui::MaterialMatrixWidget* materialMatrix() const { return matrix_; }
    ui::SettingsPanel* settingsPanel() const { return settings_; }
    // Volume ▸ Load region… / Back to overview (src/ui/RegionOfInterestLoader.h).
    ui::RegionOfInterestLoader* regionLoader() const { return regions_; }
    QDockWidget* tfDock() const { return tfDock_; }
    // In the status bar while a full-data run is in progress: stage, progress, Cancel.
    ui::FullDataProgressWidget* runProgress() const { return progress_; }

    // Each returns false after reporting the error (a message box, or only lastError() when
    // dialogs are off, as in tests).
    bool openScene(const QString& path);
    bool openData(const QString& volume, const QString& embedding, const QString& mask = {});
    bool newPhantom(const PhantomParams& p);
    // Open data… with a volume but no embedding: the "Compute an embedding with mvr-embed" dialog
    // (EmbedDialog.h, shown window-modal; it opens the scene it wrote), or nullptr after reporting
    // that mvr-embed is missing and how to install it (EmbedRunner::locate).
    EmbedDialog* computeEmbedding(const QString& volume, const QString& mask = {});
    bool saveTo(const QString& path);
    bool save(); // to the current file, or Save As when there is none

    void setDialogsEnabled(bool on) { dialogs_ = on; }

    // Layout and recent files live in QSettings (organisation "mvr", application "mvr-studio"):
    // geometry and dock state are restored at construction and saved on close.
    void resetLayout(); // View ▸ Reset layout: the docks where and how large they start
    QStringList recentFiles() const;
    QMenu* recentMenu() const { return recentMenu_; }
    QDockWidget* matrixDock() const { return matrixDock_; }
    QDockWidget* settingsDock() const { return settingsDock_; }
    QString lastError() const { return lastError_; }
    // The text the last Help ▸ Keyboard shortcuts / About showed (also with dialogs off).
    QString lastInfo() const { return lastInfo_; }
    QString aboutText() const;     // name, version, Qt, GL renderer
    QString shortcutsText() const; // every menu shortcut, the canvas keys, the view's mouse

protected:
    void closeEvent(QCloseEvent* e) override;
    void showEvent(QShowEvent* e) override;

private:
    void buildMenus();
    void connectFeedback();
    void applyDefaultDockSizes();
    void restoreLayout();
    void saveLayout();
    void addRecentFile(const QString& path);
    void refreshRecentMenu();
    void updateTitle();
    void report(const QString& what, const QString& message);
    bool saveAs();
    void openSceneDialog();
    void openDataDialog();
    void newPhantomDialog();
    void loadRegionDialog();
    bool confirmDiscard();
    void commitPendingEdit(); // the focused field's typed value, before a save or a discard prompt

    ui::SceneDocument* doc_ = nullptr;
    ui::VolumeViewWidget* view_ = nullptr;
    ui::TfEditorWidget* tfEditor_ = nullptr;
    ui::MaterialMatrixWidget* matrix_ = nullptr;
    ui::SettingsPanel* settings_ = nullptr;
    ui::FullDataProgressWidget* progress_ = nullptr;
    ui::RegionOfInterestLoader* regions_ = nullptr;
    QDockWidget* tfDock_ = nullptr;
    QDockWidget* matrixDock_ = nullptr;
    QDockWidget* settingsDock_ = nullptr;
    QMenu* recentMenu_ = nullptr;
    QByteArray defaultState_;
    bool layoutRestored_ = false, shownOnce_ = false;
    bool dialogs_ = true;
    QString lastError_;
    QString lastInfo_;
    int undoIndex_ = 0;
    RenderMode shownMode_ = RenderMode::NN;
    QElapsedTimer runClock_;
};

} // namespace mvr::studio
