#include "MainWindow.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QKeyEvent>
#include <QEventLoop>
#include <QFileDialog>
#include <QFileInfo>
#include <QFutureWatcher>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QMenuBar>
#include <QLocale>
#include <QMessageBox>
#include <QPushButton>
#include <QProgressDialog>
#include <QSpinBox>
#include <QScreen>
#include <QSettings>
#include <QShowEvent>
#include <QStatusBar>
#include <QThreadPool>
#include <QTimer>
#include <QToolBar>
#include <QUndoStack>
#include <QtConcurrent/QtConcurrentRun>
#include <QVTKOpenGLNativeWidget.h>

#include <algorithm>
#include <atomic>
#include <tuple>

#include "SavePath.h"
#include "Autosave.h"
#include "ComparisonPanel.h"
#include "FitWispsDialog.h"
#include "HairView.h"
#include "FillScalpDialog.h"
#include "ReferenceAlignDialog.h"
#include "HairShadingDock.h"
#include "SeedEdit.h"
#include "StatisticsDock.h"
#include "StatisticsModel.h"
#include "StyleSession.h"
#include "StyleSettingsDock.h"
#include "WispListDock.h"
#include "WispParamsDock.h"
#include "hair/geometry/catmull_rom.h"
#include "hair/analysis/hair_compare.h"
#include "hair/base/errors.h"
#include "hair/io/hair_export.h"
#include "hair/generation/wisp_generator.h"

namespace {
constexpr int kMaxRecent = 8;

//! The field that gets the keys: a spin box (it hands them to its line edit itself, past any
//! event filter of the line edit) or a line edit that is no spin box's.
QWidget* fieldOf(QObject* object)
{
    if (auto* box = qobject_cast<QAbstractSpinBox*>(object))
        return box;
    if (auto* edit = qobject_cast<QLineEdit*>(object);
        edit && !qobject_cast<QAbstractSpinBox*>(edit->parentWidget()))
        return edit;
    return nullptr;
}

//! Whether `field` shows text the user typed that is not its value yet (keyboard tracking is off
//! in the parameter fields: a value is committed by Enter or on leaving the field).
bool hasUncommittedEdit(QWidget* field)
{
    if (auto* real = qobject_cast<QDoubleSpinBox*>(field))
        return real->cleanText() != real->textFromValue(real->value());
    if (auto* whole = qobject_cast<QSpinBox*>(field))
    {
        bool ok = false;
        const int typed = whole->locale().toInt(whole->cleanText(), &ok);
        return !ok || typed != whole->value();
    }
    if (auto* seed = qobject_cast<SeedEdit*>(field))
        return seed->text() != QString::number(seed->seed());
    return false;
}

//! Shows `field`'s value again in place of what was typed.
void discardUncommittedEdit(QWidget* field)
{
    if (auto* real = qobject_cast<QDoubleSpinBox*>(field))
        real->setValue(real->value());
    else if (auto* whole = qobject_cast<QSpinBox*>(field))
        whole->setValue(whole->value());
    else if (auto* seed = qobject_cast<SeedEdit*>(field))
        seed->setSeed(seed->seed());
}
} // namespace

class MainWindow::BackgroundTask
{
public:
    BackgroundTask(QProgressDialog* dialog, ProgressHold hold)
        : dialog_(dialog), dialogName_(dialog->objectName()), hold_(std::move(hold))
    {}

    //! For hair::GenerationOptions::progress and StyleSession::Progress.
    bool report(double fraction)
    {
        permille_ = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 1000.0);
        if (hold_)
            hold_(dialogName_, fraction, [this] { return cancel_.load(); });
        return !cancel_.load();
    }
    void setStage(const QString& text)
    {
        // A few stages a job: each is a queued call on the dialog's thread (dropped if the
        // dialog has gone), unlike the fraction, which changes far too often for one event each.
        QProgressDialog* dialog = dialog_;
        QMetaObject::invokeMethod(
            dialog, [dialog, text] { dialog->setLabelText(text); }, Qt::QueuedConnection);
    }

private:
    friend class MainWindow;
    QProgressDialog* dialog_;
    const QString dialogName_; // read on the worker threads: a copy, not the dialog's
    const ProgressHold hold_;
    std::atomic<int> permille_{0};
    std::atomic<bool> cancel_{false};
};

MainWindow::MainWindow(StyleSession* session, QWidget* parent)
    : QMainWindow(parent), session_(session), view_(new HairView(session, this)),
      wispList_(new WispListDock(session, this)), wispParams_(new WispParamsDock(session, this)),
      styleSettings_(new StyleSettingsDock(session, this)),
      statistics_(new StatisticsModel(session, this)),
      statisticsDock_(new StatisticsDock(statistics_, this)), workers_(new QThreadPool(this))
{
    setObjectName("MainWindow");
    setCentralWidget(view_);
    reference_ = new ReferenceHair(session_, this);
    statistics_->setReference(reference_);
    autosave_ = new Autosave(session_, Autosave::defaultDirectory(),
                             QSettings().value("autosave/intervalSeconds", 60).toInt(), this);
    connect(autosave_, &Autosave::failed, this,
            [this](const QString& message) { statusBar()->showMessage(message, 10000); });
    // The session's long work (regenerating every wisp) runs here under a progress dialog.
    session_->setLongWorkRunner(
        [this](const QString& label, bool cancellable,
               const std::function<void(const StyleSession::Progress&)>& work) {
            QString error; // the session's work catches its own errors
            return runInBackground_(
                       label, "regenerateProgress",
                       [&work](BackgroundTask& task) {
                           work([&task](double f) { return task.report(f); });
                       },
                       error, cancellable) != WorkResult::Cancelled;
        });
    wispList_->setObjectName("WispListDock");
    wispParams_->setObjectName("WispParamsDock");
    styleSettings_->setObjectName("StyleSettingsDock");
    addDockWidget(Qt::LeftDockWidgetArea, wispList_);
    addDockWidget(Qt::RightDockWidgetArea, wispParams_);
    addDockWidget(Qt::RightDockWidgetArea, styleSettings_);
    tabifyDockWidget(wispParams_, styleSettings_);
    wispParams_->raise();
    // The statistics below the 3D view only: the side docks keep their full height.
    setCorner(Qt::BottomLeftCorner, Qt::LeftDockWidgetArea);
    setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
    // Hidden at first (View > Statistics, or the toolbar, shows it): it takes a third of the
    // view's height, and it computes only while shown.
    addDockWidget(Qt::BottomDockWidgetArea, statisticsDock_);
    resizeDocks({statisticsDock_}, {340}, Qt::Vertical);
    statisticsDock_->hide();
    // Hair shading: with the style settings on the right, hidden at first (View > Hair Shading >
    // Settings... shows it); the kept settings are drawn from the start.
    shadingDock_ = new HairShadingDock(this);
    addDockWidget(Qt::RightDockWidgetArea, shadingDock_);
    tabifyDockWidget(styleSettings_, shadingDock_);
    shadingDock_->hide();
    wispParams_->raise();

    createActions_();
    createMenus_();
    setHairShading(HairShadingDock::loadSettings(), false);
    connect(shadingDock_, &HairShadingDock::settingsChanged, this,
            [this](const hairvtk::HairShadingSettings& s) { setHairShading(s); });

    connect(view_, &HairView::hint, this,
            [this](const QString& text) { statusBar()->showMessage(text); });
    connect(view_, &HairView::wispSelected, this, [this](std::optional<std::uint32_t> id) {
        statistics_->setWisp(id);
        if (id)
        {
            wispList_->selectWisp(*id);
            wispParams_->setWisp(*id);
        }
        else
        {
            wispList_->clearSelection();
            wispParams_->clearWisp();
        }
        updateActions_();
    });
    connect(view_, &HairView::selectionChanged, this, [this] { updateActions_(); });
    connect(view_, &HairView::wispPicked, this, [this](std::uint32_t id) { onWispPicked_(id); });
    connect(view_, &HairView::wispPickCancelled, this,
            [this] { statusBar()->showMessage(tr("No wisp there: nothing pasted"), 4000); });
    connect(view_, &HairView::controlPointSelected, this, [this](auto) { updateActions_(); });
    connect(wispList_, &WispListDock::wispSelected, this,
            [this](std::uint32_t id) { view_->selectWisp(id); });
    connect(wispList_, &WispListDock::selectionCleared, this,
            [this] { view_->selectWisp(std::nullopt); });
    connect(session_, &StyleSession::errorOccurred, this,
            [this](const QString& m) { showError_(m); });
    connect(statisticsDock_, &StatisticsDock::errorOccurred, this,
            [this](const QString& m) { showError_(m); });
    connect(statisticsDock_, &StatisticsDock::exported, this,
            [this](const QString& m) { statusBar()->showMessage(m, 6000); });
    connect(statistics_, &StatisticsModel::styleStatisticsChanged, this,
            [this] { updateDensityMap_(); });
    connect(reference_, &ReferenceHair::changed, this, [this] {
        view_->setReferenceStrands(reference_->strands());
        updateActions_();
    });
    connect(statisticsDock_->comparisonPanel(), &ComparisonPanel::compareRequested, this,
            [this] { compareWithReference(); });
    connect(session_, &StyleSession::dirtyChanged, this, [this](bool) { updateTitle_(); });
    connect(session_, &StyleSession::filePathChanged, this,
            [this](const QString&) { updateTitle_(); });
    connect(session_, &StyleSession::documentReset, this, [this] {
        copiedWisp_.reset();
        updateTitle_();
        updateActions_();
    });
    connect(session_->undoStack(), &QUndoStack::indexChanged, this,
            [this](int) { updateActions_(); });

    // A dock shown (View menu, toolbar, restored state) may widen the window past its screen.
    for (QDockWidget* dock : std::initializer_list<QDockWidget*>{wispList_, wispParams_,
                                                                 styleSettings_, statisticsDock_})
        connect(dock, &QDockWidget::visibilityChanged, this, [this](bool visible) {
            if (visible && isVisible())
                QTimer::singleShot(0, this, [this] { fitToScreen(); });
        });
    routeFieldUndo_(wispParams_);
    routeFieldUndo_(styleSettings_);
    routeFieldUndo_(brushRadius_);
    routeFieldUndo_(findChild<QDoubleSpinBox*>("brushStrength"));

    QSettings settings;
    restoreGeometry(settings.value("window/geometry").toByteArray());
    restoreState(settings.value("window/state").toByteArray());
    if (settings.value("window/geometry").isNull())
        resize(1280, 800);
    updateTitle_();
    updateActions_();
    // The keyboard starts in the 3D view: its keys (Tab, Q/E, A/D) work without a click first.
    view_->vtkWidget()->setFocus(Qt::OtherFocusReason);
}

MainWindow::~MainWindow()
{
    session_->setLongWorkRunner({});
    // The dock uses the statistics model, which as the older child would go first.
    delete statisticsDock_;
}

void MainWindow::setHairShading(const hairvtk::HairShadingSettings& settings, bool keep)
{
    const hairvtk::HairShadingSettings s = settings.Clamped();
    shadingDock_->setSettings(s);
    const bool lit = s.mode == hairvtk::HairShadingSettings::Mode::Lit;
    action("actionShadingLit")->setChecked(lit);
    action("actionShadingFlat")->setChecked(!lit);
    view_->setHairShading(s);
    if (keep)
        HairShadingDock::saveSettings(s);
}

QAction* MainWindow::action(const QString& objectName) const
{
    return findChild<QAction*>(objectName);
}

void MainWindow::createActions_()
{
    auto make = [this](const QString& name, const QString& text, const QKeySequence& key,
                       auto&& slot) {
        auto* a = new QAction(text, this);
        a->setObjectName(name);
        if (!key.isEmpty())
            a->setShortcut(key);
        connect(a, &QAction::triggered, this, slot);
        addAction(a);
        return a;
    };
    make("actionNew", tr("&New"), QKeySequence::New, [this] { newStyle_(); });
    make("actionOpen", tr("&Open..."), QKeySequence::Open, [this] { open_(); });
    make("actionSave", tr("&Save"), QKeySequence::Save, [this] { save_(); });
    make("actionSaveAs", tr("Save &As..."), QKeySequence::SaveAs, [this] { saveAs_(); });
    make("actionImportHead", tr("&Import Head..."), QKeySequence(), [this] { importHead_(); });
    make("actionExportHair", tr("Export Hair as &HAIR..."), QKeySequence(tr("Ctrl+E")),
         [this] { exportHair_("hair"); });
    make("actionExportObj", tr("Export Hair as &OBJ..."), QKeySequence(),
         [this] { exportHair_("obj"); });
    make("actionExportUsda", tr("Export Hair as &USDA..."), QKeySequence(),
         [this] { exportHair_("usda"); });
    make("actionImportReference", tr("Import &Reference Hair..."), QKeySequence(),
         [this] { importReference_(); });
    make("actionAlignReference", tr("A&lign Reference Hair..."), QKeySequence(),
         [this] { showAlignment_(); });
    make("actionRemoveReference", tr("Remo&ve Reference Hair"), QKeySequence(), [this] {
        reference_->clear();
        statusBar()->showMessage(tr("Reference hair removed"), 4000);
    });
    make("actionCompareReference", tr("&Compare Style with Reference"), QKeySequence(), [this] {
        statisticsDock_->show();
        statisticsDock_->raise();
        statisticsDock_->showTab(1);
        compareWithReference();
    });
    make("actionFitWisps", tr("Fi&t Wisps to Reference..."), QKeySequence(),
         [this] { fitWisps_(); });
    make("actionScreenshot", tr("Save Screens&hot..."), QKeySequence(tr("F12")),
         [this] { saveScreenshot_(); });
    make("actionExportStatistics", tr("&Numbers (CSV)..."), QKeySequence(),
         [this] { statisticsDock_->chooseAndExportCsv(); });
    make("actionExportLengthPlot", tr("Length &Histogram (PNG)..."), QKeySequence(), [this] {
        exportStatisticsPlot_(static_cast<int>(StatisticsDock::Plot::LengthHistogram));
    });
    make("actionExportOffsetPlot", tr("&Offset Plot (PNG)..."), QKeySequence(),
         [this] { exportStatisticsPlot_(static_cast<int>(StatisticsDock::Plot::Offsets)); });
    make("actionQuit", tr("&Quit"), QKeySequence::Quit, [this] { close(); });

    QAction* undo = session_->undoStack()->createUndoAction(this, tr("&Undo"));
    undo->setObjectName("actionUndo");
    undo->setShortcut(QKeySequence::Undo);
    QAction* redo = session_->undoStack()->createRedoAction(this, tr("&Redo"));
    redo->setObjectName("actionRedo");
    redo->setShortcut(QKeySequence::Redo);
    addAction(undo);
    addAction(redo);

    make("actionCreateWisp", tr("&Create Wisp from Selection"), QKeySequence(tr("Ctrl+Return")),
         [this] { createWisp_(); });
    make("actionSetTriangles", tr("Set Wisp &Triangles to Selection"), QKeySequence(),
         [this] { setWispTriangles_(); });
    make("actionAddControlPoint", tr("&Add Control Point at Tip"), QKeySequence(tr("Ins")),
         [this] { addControlPoint_(); });
    make("actionInsertControlPoint", tr("I&nsert Control Point After Selected"),
         QKeySequence(tr("Shift+Ins")), [this] { insertControlPoint_(); });
    make("actionDeleteControlPoint", tr("Delete Control &Point"), QKeySequence(tr("Backspace")),
         [this] { deleteControlPoint_(); });
    make("actionCopyKeyStrand", tr("&Copy Key Strand"), QKeySequence::Copy,
         [this] { copyKeyStrand_(); });
    make("actionPasteKeyStrand", tr("&Paste Key Strand"), QKeySequence::Paste,
         [this] { pasteKeyStrand_(); });
    make("actionMirrorKeyStrand", tr("Paste &Mirrored Key Strand"),
         QKeySequence(tr("Ctrl+Shift+V")), [this] { mirrorKeyStrand_(); });
    make("actionMirrorWisp", tr("Mirror &Wisp"), QKeySequence(tr("Ctrl+M")),
         [this] { mirrorWisp_(); });
    make("actionPasteFromWisp", tr("Paste Key Strand from Clicked &Wisp..."),
         QKeySequence(tr("Ctrl+Alt+V")), [this] { pasteFromClickedWisp_(false); });
    make("actionMirrorFromWisp", tr("Paste Mirrored Key Strand from Clicked W&isp..."),
         QKeySequence(tr("Ctrl+Alt+M")), [this] { pasteFromClickedWisp_(true); });
    make("actionDeleteWisp", tr("&Delete Wisp"), QKeySequence::Delete, [this] { deleteWisp_(); });
    make("actionFillScalp", tr("&Fill Scalp..."), QKeySequence(tr("Ctrl+Shift+F")),
         [this] { fillScalp_(); });

    // Live symmetry (issue 13): Mirror Wisp links the new wisp to its source while "Link
    // Mirrored Wisps" is on (kept between sessions); Live Symmetry is the document's setting.
    QAction* linkMirrors =
        make("actionLinkMirroredWisps", tr("&Link Mirrored Wisps"), QKeySequence(), [] {});
    linkMirrors->setCheckable(true);
    linkMirrors->setToolTip(tr("Mirror Wisp links the new wisp to its source: an edit of either "
                               "changes both while Live Symmetry is on"));
    linkMirrors->setChecked(QSettings().value("editing/linkMirroredWisps", true).toBool());
    connect(linkMirrors, &QAction::toggled, this,
            [](bool on) { QSettings().setValue("editing/linkMirroredWisps", on); });
    make("actionUnlinkMirrorTwin", tr("&Unlink Mirror Twin"), QKeySequence(), [this] {
        if (const auto id = view_->selectedWisp())
            session_->unlinkMirrorTwin(*id);
    });
    QAction* live = make("actionLiveSymmetry", tr("Live S&ymmetry"), QKeySequence(),
                         [this](bool on) { session_->setLiveSymmetry(on); });
    live->setCheckable(true);
    live->setToolTip(tr("Edits of a linked wisp change its mirror twin too (saved with the "
                        "style)"));
    const auto showLive = [this] {
        const QSignalBlocker quiet(action("actionLiveSymmetry"));
        action("actionLiveSymmetry")->setChecked(session_->hasHead() && session_->liveSymmetry());
    };
    connect(session_, &StyleSession::liveSymmetryChanged, this, showLive);
    connect(session_, &StyleSession::documentReset, this, showLive);
    showLive();

    auto* tools = new QActionGroup(this);
    QAction* selectTool =
        make("actionToolTriangles", tr("Select &Triangles"), QKeySequence(tr("T")),
             [this] { view_->setTool(HairView::Tool::SelectTriangles); });
    QAction* keyTool = make("actionToolKeyStrand", tr("Edit &Key Strand"), QKeySequence(tr("K")),
                            [this] { view_->setTool(HairView::Tool::EditKeyStrand); });
    // Grooming brushes (issue 13): the Brush tool (B) and its kind (Shift+C/L/S, which also
    // take the tool); the radius is the toolbar's Brush radius (cm), the strength beside it.
    QAction* brushTool = make("actionToolBrush", tr("&Brush"), QKeySequence(tr("B")),
                              [this] { view_->setTool(HairView::Tool::Brush); });
    brushTool->setToolTip(tr("Drag across key strands to comb, lengthen or smooth them (B)"));
    for (QAction* a : {selectTool, keyTool, brushTool})
    {
        a->setCheckable(true);
        tools->addAction(a);
    }
    keyTool->setChecked(true);
    auto* brushKinds = new QActionGroup(this);
    const auto makeBrush = [&](const char* name, const QString& text, const char* key,
                               hair::edit::BrushKind kind) {
        QAction* a = make(name, text, QKeySequence(tr(key)), [this, kind] {
            view_->setBrushKind(kind);
            action("actionToolBrush")->setChecked(true);
            view_->setTool(HairView::Tool::Brush);
        });
        a->setCheckable(true);
        brushKinds->addAction(a);
        return a;
    };
    makeBrush("actionBrushComb", tr("&Comb Brush"), "Shift+C", hair::edit::BrushKind::Comb)
        ->setChecked(true);
    makeBrush("actionBrushLength", tr("&Length Brush"), "Shift+L", hair::edit::BrushKind::Length);
    makeBrush("actionBrushSmooth", tr("S&mooth Brush"), "Shift+S", hair::edit::BrushKind::Smooth);

    // Proportional editing (Blender's O): a handle drag moves the neighbours along the key
    // strand with a smooth falloff. Off by default; the toggle and radius are kept.
    QAction* proportional = make("actionProportionalEditing", tr("&Proportional Editing"),
                                 QKeySequence(tr("O")), [] {});
    proportional->setCheckable(true);
    proportional->setToolTip(tr("A handle drag moves the control points within the proportional "
                                "radius along the key strand with it, by a smooth falloff (O)"));
    connect(proportional, &QAction::toggled, this, [this](bool on) {
        view_->setProportionalEditing(on); // its hint in the status bar says so
        QSettings().setValue("editing/proportional", on);
    });

    make("actionAutosaveInterval", tr("Autosave &Interval..."), QKeySequence(), [this] {
        bool ok = false;
        const int seconds = QInputDialog::getInt(
            this, tr("Autosave"),
            tr("Autosave unsaved changes after this many seconds (0 turns autosave off):"),
            autosave_->interval(), 0, 3600, 10, &ok);
        if (!ok)
            return;
        autosave_->setInterval(seconds);
        QSettings().setValue("autosave/intervalSeconds", seconds);
    });
    make("actionMemoryBudget", tr("Generation &Memory Budget..."), QKeySequence(),
         [this] { askMemoryBudget(); });
    make("actionViewFront", tr("&Front"), QKeySequence(tr("1")),
         [this] { view_->setCameraView(HairView::CameraView::Front); });
    make("actionViewSide", tr("&Side"), QKeySequence(tr("2")),
         [this] { view_->setCameraView(HairView::CameraView::Side); });
    make("actionViewTop", tr("&Top"), QKeySequence(tr("3")),
         [this] { view_->setCameraView(HairView::CameraView::Top); });
    make("actionViewBack", tr("&Back"), QKeySequence(tr("4")),
         [this] { view_->setCameraView(HairView::CameraView::Back); });
    make("actionViewReset", tr("&Reset Camera"), QKeySequence(tr("0")),
         [this] { view_->resetCamera(); });
    make("actionFrameSelected", tr("&Frame Selected"), QKeySequence(tr("F")), [this] {
        if (!view_->frameSelection())
            statusBar()->showMessage(tr("Nothing is selected to frame"), 4000);
    });
    auto toggle = [&](const QString& name, const QString& text, bool on, auto&& fn) {
        QAction* a = make(name, text, QKeySequence(), [] {});
        a->setCheckable(true);
        a->setChecked(on);
        connect(a, &QAction::toggled, this, fn);
        return a;
    };
    toggle("actionShowScalp", tr("Show &Scalp"), true,
           [this](bool on) { view_->setScalpVisible(on); });
    toggle("actionShowKeys", tr("Show &Key Strands"), true,
           [this](bool on) { view_->setKeyStrandsVisible(on); });
    toggle("actionShowHair", tr("Show &Hair"), true,
           [this](bool on) { view_->setHairVisible(on); });
    toggle("actionShowReference", tr("Show &Reference Hair"), true,
           [this](bool on) { view_->setReferenceVisible(on); });
    toggle("actionDensityMap", tr("Colour Scalp by Root &Density"), false, [this](bool on) {
        statistics_->setWanted(view_, StatisticsModel::Scope::Style, on);
        view_->setDensityMapVisible(on);
        updateDensityMap_();
        if (on && !statistics_->styleStatistics())
            statusBar()->showMessage(tr("Computing the root density of the whole style..."));
        else if (on && view_->isHairVisible())
            statusBar()->showMessage(tr("Hide the hair (View > Show Hair) to see the whole scalp"),
                                     6000);
    });
    // The shading mode (the dock has it too): checking one unchecks the other.
    auto* shadingModes = new QActionGroup(this);
    for (const auto& [name, text, mode] :
         {std::tuple{"actionShadingLit", tr("&Lit as Hair"),
                     hairvtk::HairShadingSettings::Mode::Lit},
          std::tuple{"actionShadingFlat", tr("&Per-Wisp Colours (flat)"),
                     hairvtk::HairShadingSettings::Mode::PerWispColour}})
    {
        QAction* a = make(QString::fromLatin1(name), text, QKeySequence(), [] {});
        a->setCheckable(true);
        shadingModes->addAction(a);
        connect(a, &QAction::triggered, this, [this, mode = mode] {
            hairvtk::HairShadingSettings s = shadingDock_->settings();
            s.mode = mode;
            setHairShading(s);
        });
    }
    toggle("actionPreview", tr("&Preview (reduced detail)"), false, [this](bool on) {
        view_->setDisplayFraction(on ? session_->previewFraction() : 1.0);
        statusBar()->showMessage(
            on ? tr("Preview: drawing %1% of the strands (View > Preview for all)")
                     .arg(session_->previewFraction() * 100.0)
               : tr("Drawing all strands"),
            6000);
    });
}

void MainWindow::createMenus_()
{
    QMenu* file = menuBar()->addMenu(tr("&File"));
    file->addAction(action("actionNew"));
    file->addAction(action("actionOpen"));
    recentMenu_ = file->addMenu(tr("Open &Recent"));
    rebuildRecentMenu_();
    file->addAction(action("actionSave"));
    file->addAction(action("actionSaveAs"));
    file->addSeparator();
    file->addAction(action("actionImportHead"));
    file->addAction(action("actionExportHair"));
    file->addAction(action("actionExportObj"));
    file->addAction(action("actionExportUsda"));
    file->addSeparator();
    file->addAction(action("actionImportReference"));
    file->addAction(action("actionAlignReference"));
    file->addAction(action("actionRemoveReference"));
    file->addSeparator();
    file->addAction(action("actionScreenshot"));
    QMenu* stats = file->addMenu(tr("Export S&tatistics"));
    stats->setObjectName("menuExportStatistics");
    stats->addAction(action("actionExportStatistics"));
    stats->addAction(action("actionExportLengthPlot"));
    stats->addAction(action("actionExportOffsetPlot"));
    file->addSeparator();
    file->addAction(action("actionAutosaveInterval"));
    file->addAction(action("actionMemoryBudget"));
    file->addSeparator();
    file->addAction(action("actionQuit"));

    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    edit->addAction(action("actionUndo"));
    edit->addAction(action("actionRedo"));
    edit->addSeparator();
    edit->addAction(action("actionCreateWisp"));
    edit->addAction(action("actionSetTriangles"));
    edit->addSeparator();
    edit->addAction(action("actionAddControlPoint"));
    edit->addAction(action("actionInsertControlPoint"));
    edit->addAction(action("actionDeleteControlPoint"));
    edit->addSeparator();
    edit->addAction(action("actionCopyKeyStrand"));
    edit->addAction(action("actionPasteKeyStrand"));
    edit->addAction(action("actionMirrorKeyStrand"));
    edit->addAction(action("actionPasteFromWisp"));
    edit->addAction(action("actionMirrorFromWisp"));
    edit->addAction(action("actionMirrorWisp"));
    edit->addAction(action("actionDeleteWisp"));
    edit->addSeparator();
    edit->addAction(action("actionLinkMirroredWisps"));
    edit->addAction(action("actionUnlinkMirrorTwin"));
    edit->addAction(action("actionLiveSymmetry"));

    QMenu* tools = menuBar()->addMenu(tr("&Tools"));
    tools->addAction(action("actionToolTriangles"));
    tools->addAction(action("actionToolKeyStrand"));
    tools->addAction(action("actionToolBrush"));
    QMenu* brushes = tools->addMenu(tr("Brush &Kind"));
    brushes->setObjectName("menuBrushKind");
    for (const char* name : {"actionBrushComb", "actionBrushLength", "actionBrushSmooth"})
        brushes->addAction(action(name));
    tools->addSeparator();
    tools->addAction(action("actionProportionalEditing"));
    tools->addSeparator();
    tools->addAction(action("actionFillScalp"));
    tools->addSeparator();
    tools->addAction(action("actionCompareReference"));
    tools->addAction(action("actionFitWisps"));

    QMenu* view = menuBar()->addMenu(tr("&View"));
    for (const char* name : {"actionViewFront", "actionViewSide", "actionViewTop", "actionViewBack",
                             "actionViewReset", "actionFrameSelected"})
        view->addAction(action(name));
    view->addSeparator();
    for (const char* name : {"actionShowScalp", "actionDensityMap", "actionShowKeys",
                             "actionShowHair", "actionShowReference", "actionPreview"})
        view->addAction(action(name));
    QMenu* shading = view->addMenu(tr("Hair S&hading"));
    shading->setObjectName("menuHairShading");
    shading->addAction(action("actionShadingLit"));
    shading->addAction(action("actionShadingFlat"));
    shading->addSeparator();
    QAction* shadingSettings = shadingDock_->toggleViewAction();
    shadingSettings->setText(tr("&Settings (colours, highlights)"));
    shading->addAction(shadingSettings);
    view->addSeparator();
    for (QDockWidget* dock : std::initializer_list<QDockWidget*>{wispList_, wispParams_,
                                                                 styleSettings_, statisticsDock_})
        view->addAction(dock->toggleViewAction());

    QToolBar* bar = addToolBar(tr("Tools"));
    bar->setObjectName("ToolsToolBar");
    bar->addAction(action("actionToolTriangles"));
    bar->addAction(action("actionToolKeyStrand"));
    bar->addAction(action("actionToolBrush"));
    for (const char* name : {"actionBrushComb", "actionBrushLength", "actionBrushSmooth"})
        bar->addAction(action(name));
    bar->addSeparator();
    bar->addWidget(new QLabel(tr(" Brush radius "), bar));
    brushRadius_ = new QDoubleSpinBox(bar);
    brushRadius_->setObjectName("brushRadius");
    brushRadius_->setRange(0.1, 10.0);
    brushRadius_->setSingleStep(0.25);
    brushRadius_->setValue(1.0);
    // cm on every head, like every length the user sets; the view converts it to head units.
    brushRadius_->setSuffix(tr(" cm"));
    brushRadius_->setToolTip(tr("Radius of the triangle brush (Alt-drag in Select Triangles) and "
                                "of the grooming brushes (Brush tool), cm"));
    connect(brushRadius_, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
            [this](double r) { view_->setBrushRadius(r); });
    bar->addWidget(brushRadius_);
    bar->addWidget(new QLabel(tr(" Strength "), bar));
    auto* strength = new QDoubleSpinBox(bar);
    strength->setObjectName("brushStrength");
    strength->setToolTip(tr("Grooming brush strength: how much of the stroke's effect the key "
                            "strands at the brush's centre take (it fades to nothing at the "
                            "radius)"));
    strength->setRange(0.05, 1.0);
    strength->setSingleStep(0.05);
    strength->setValue(view_->brushStrength());
    connect(strength, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
            [this](double v) { view_->setBrushStrength(v); });
    bar->addWidget(strength);
    bar->addSeparator();
    bar->addAction(action("actionProportionalEditing"));
    proportionalRadius_ = new QDoubleSpinBox(bar);
    proportionalRadius_->setObjectName("proportionalRadius");
    proportionalRadius_->setToolTip(tr("Proportional editing radius: arc length along the key "
                                       "strand within which neighbours follow a drag"));
    proportionalRadius_->setRange(0.1, 50.0);
    proportionalRadius_->setSingleStep(0.5);
    proportionalRadius_->setSuffix(tr(" cm"));
    {
        QSettings settings;
        proportionalRadius_->setValue(
            settings.value("editing/proportionalRadiusCm", 2.0).toDouble());
        view_->setProportionalRadius(proportionalRadius_->value());
        // As the last session left it, without its status message.
        const bool on = settings.value("editing/proportional", false).toBool();
        const QSignalBlocker quiet(action("actionProportionalEditing"));
        action("actionProportionalEditing")->setChecked(on);
        view_->setProportionalEditing(on);
    }
    connect(proportionalRadius_, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
            [this](double r) {
                view_->setProportionalRadius(r);
                QSettings().setValue("editing/proportionalRadiusCm", r);
            });
    bar->addWidget(proportionalRadius_);
    bar->addSeparator();
    bar->addAction(action("actionCreateWisp"));
    bar->addAction(action("actionAddControlPoint"));
    bar->addAction(action("actionCopyKeyStrand"));
    bar->addAction(action("actionPasteKeyStrand"));
    bar->addAction(action("actionMirrorWisp"));
    bar->addAction(action("actionPreview"));
    bar->addAction(statisticsDock_->toggleViewAction());
}

void MainWindow::updateTitle_()
{
    setWindowTitle(tr("Hair Studio - %1[*]").arg(session_->displayName()));
    setWindowModified(session_->isDirty());
}

void MainWindow::updateActions_()
{
    const auto wisp = view_->selectedWisp();
    const auto point = view_->selectedControlPoint();
    const bool hasSelection = !view_->selectedTriangles().empty();
    action("actionCreateWisp")->setEnabled(hasSelection);
    action("actionSetTriangles")->setEnabled(hasSelection && wisp.has_value());
    action("actionAddControlPoint")->setEnabled(wisp.has_value());
    action("actionInsertControlPoint")->setEnabled(wisp.has_value() && point.has_value());
    action("actionDeleteControlPoint")
        ->setEnabled(wisp.has_value() && point.has_value() && *point > 0);
    action("actionCopyKeyStrand")->setEnabled(wisp.has_value());
    const bool canPaste =
        wisp && copiedWisp_ && session_->wisp(*copiedWisp_) && *wisp != *copiedWisp_;
    action("actionPasteKeyStrand")->setEnabled(canPaste);
    action("actionMirrorKeyStrand")->setEnabled(canPaste);
    action("actionMirrorWisp")->setEnabled(wisp.has_value());
    action("actionPasteFromWisp")->setEnabled(hasSelection || wisp.has_value());
    action("actionMirrorFromWisp")->setEnabled(hasSelection || wisp.has_value());
    action("actionDeleteWisp")->setEnabled(wisp.has_value());
    const hair::Wisp* selected = wisp ? session_->wisp(*wisp) : nullptr;
    action("actionUnlinkMirrorTwin")->setEnabled(selected && selected->mirror_of);
    action("actionLiveSymmetry")->setEnabled(session_->hasHead());
    const bool reference = reference_ && reference_->isLoaded();
    action("actionAlignReference")->setEnabled(reference);
    action("actionRemoveReference")->setEnabled(reference);
    action("actionCompareReference")->setEnabled(reference);
    action("actionFitWisps")->setEnabled(reference && session_->hasHead());
}

void MainWindow::showEvent(QShowEvent* event)
{
    QMainWindow::showEvent(event);
    if (!event->spontaneous())
        QTimer::singleShot(0, this, [this] { fitToScreen(); });
}

void MainWindow::fitToScreen()
{
    const QScreen* where = screen();
    if (!where || isMaximized() || isFullScreen())
        return;
    const QRect available = where->availableGeometry();
    // The window manager's frame around the window (none under a bare X server).
    const QSize frame = frameGeometry().size() - size();
    const QSize room = available.size() - frame;
    if (width() > room.width() || height() > room.height())
        resize(size().boundedTo(room));
    // The side docks give way first: the view keeps at least half the width.
    QList<QDockWidget*> sides;
    QList<int> widths;
    int sideWidth = 0;
    for (QDockWidget* dock : std::initializer_list<QDockWidget*>{wispList_, wispParams_})
        if (dock->isVisible() && !dock->isFloating())
        {
            sides << dock;
            widths << dock->width();
            sideWidth += dock->width();
        }
    if (sideWidth > width() / 2)
    {
        for (int i = 0; i < sides.size(); ++i)
            widths[i] = std::max(widths[i] * (width() / 2) / sideWidth,
                                 sides[i]->minimumSizeHint().width());
        resizeDocks(sides, widths, Qt::Horizontal);
    }
    QRect placed = frameGeometry();
    placed.moveRight(std::min(placed.right(), available.right()));
    placed.moveBottom(std::min(placed.bottom(), available.bottom()));
    placed.moveLeft(std::max(placed.left(), available.left()));
    placed.moveTop(std::max(placed.top(), available.top()));
    if (placed.topLeft() != frameGeometry().topLeft())
        move(placed.topLeft());
}

void MainWindow::routeFieldUndo_(QWidget* parent)
{
    if (fieldOf(parent))
        parent->installEventFilter(this);
    for (QWidget* child : parent->findChildren<QWidget*>())
        if (fieldOf(child))
            child->installEventFilter(this);
}

bool MainWindow::eventFilter(QObject* watched, QEvent* event)
{
    QWidget* field = fieldOf(watched);
    if (!field || (event->type() != QEvent::ShortcutOverride && event->type() != QEvent::KeyPress))
        return QMainWindow::eventFilter(watched, event);
    auto* key = static_cast<QKeyEvent*>(event);
    const bool undo = key->matches(QKeySequence::Undo);
    const bool redo = key->matches(QKeySequence::Redo);
    if (!undo && !redo)
        return QMainWindow::eventFilter(watched, event);
    if (hasUncommittedEdit(field))
    {
        // Ctrl+Z first drops what was typed (the key then comes here as a key press); Redo
        // stays the field's own while it holds typed text.
        if (!undo)
            return QMainWindow::eventFilter(watched, event);
        if (event->type() == QEvent::KeyPress)
            discardUncommittedEdit(field);
        event->accept();
        return true;
    }
    // Nothing typed: the key is the window's Undo or Redo shortcut (the line edit would take it
    // for its own undo history otherwise).
    if (event->type() == QEvent::ShortcutOverride)
    {
        event->ignore();
        return true;
    }
    return QMainWindow::eventFilter(watched, event);
}

void MainWindow::showError_(const QString& message)
{
    statusBar()->showMessage(message, 8000);
    QMessageBox::warning(this, tr("Hair Studio"), message);
}

bool MainWindow::maybeSave_()
{
    if (!session_->isDirty())
        return true;
    const auto answer = QMessageBox::question(
        this, tr("Hair Studio"),
        tr("%1 has unsaved changes. Save them?").arg(session_->displayName()),
        QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
    if (answer == QMessageBox::Save)
        return save_();
    return answer == QMessageBox::Discard;
}

void MainWindow::closeEvent(QCloseEvent* event)
{
    if (!maybeSave_())
    {
        event->ignore();
        return;
    }
    QSettings settings;
    settings.setValue("window/geometry", saveGeometry());
    settings.setValue("window/state", saveState());
    event->accept();
}

void MainWindow::addRecentFile_(const QString& path)
{
    QSettings settings;
    QStringList files = settings.value("recentFiles").toStringList();
    const QString absolute = QFileInfo(path).absoluteFilePath();
    files.removeAll(absolute);
    files.prepend(absolute);
    while (files.size() > kMaxRecent)
        files.removeLast();
    settings.setValue("recentFiles", files);
    rebuildRecentMenu_();
}

void MainWindow::rebuildRecentMenu_()
{
    recentMenu_->clear();
    const QStringList files = QSettings().value("recentFiles").toStringList();
    for (const QString& f : files)
        recentMenu_
            ->addAction(QFileInfo(f).fileName(), this,
                        [this, f] {
                            if (maybeSave_())
                                openFile(f);
                        })
            ->setToolTip(f);
    recentMenu_->setEnabled(!files.isEmpty());
}

std::uint64_t MainWindow::savedMemoryBudget()
{
    bool ok = false;
    const qulonglong bytes =
        QSettings()
            .value("generation/memoryBudgetBytes", qulonglong{hair::default_memory_budget_bytes})
            .toULongLong(&ok);
    return ok && bytes > 0 ? bytes : hair::default_memory_budget_bytes;
}

QString MainWindow::applyMemoryBudget(const QString& text)
{
    const std::optional<std::uint64_t> bytes = hair::parse_byte_size(text.toStdString());
    if (!bytes)
        return tr("'%1' is not a size: write a number of bytes with an optional unit K, M, G or T "
                  "(powers of 1024), such as 512M, 4G or 1.5 GiB.")
            .arg(text);
    session_->setMemoryBudget(*bytes);
    QSettings().setValue("generation/memoryBudgetBytes", qulonglong{*bytes});
    statusBar()->showMessage(tr("Generations estimated to need more than %1 are refused")
                                 .arg(QString::fromStdString(hair::format_bytes(*bytes))),
                             10000);
    return {};
}

void MainWindow::askMemoryBudget()
{
    QString text = QString::fromStdString(hair::format_bytes(session_->memoryBudget()));
    for (;;)
    {
        bool ok = false;
        text = QInputDialog::getText(
            this, tr("Generation Memory Budget"),
            tr("Refuse a generation (opening a style, an edit, an export) estimated to need more "
               "memory than this, before anything is allocated (512M, 4G, ...):"),
            QLineEdit::Normal, text, &ok);
        if (!ok)
            return;
        const QString problem = applyMemoryBudget(text);
        if (problem.isEmpty())
            return;
        QMessageBox::warning(this, tr("Generation Memory Budget"), problem);
    }
}

bool MainWindow::offerRecovery()
{
    for (const Autosave::Recovery& r : Autosave::orphans(autosave_->directory()))
    {
        QMessageBox box(QMessageBox::Warning, tr("Recover Unsaved Work"),
                        tr("Hair Studio closed without saving %1. Its last autosave is from %2.\n\n"
                           "Restore it?")
                            .arg(r.originalPath.isEmpty() ? tr("an untitled style")
                                                          : QFileInfo(r.originalPath).fileName())
                            .arg(QLocale().toString(r.savedAt, QLocale::LongFormat)),
                        QMessageBox::NoButton, this);
        box.setObjectName("recoveryPrompt");
        if (!r.originalPath.isEmpty())
            box.setInformativeText(r.originalPath);
        QPushButton* restore = box.addButton(tr("Restore"), QMessageBox::AcceptRole);
        QPushButton* discard = box.addButton(tr("Discard"), QMessageBox::DestructiveRole);
        box.addButton(tr("Not Now"), QMessageBox::RejectRole);
        box.setDefaultButton(restore);
        box.exec();
        if (box.clickedButton() == discard)
        {
            Autosave::discard(r);
            continue;
        }
        if (box.clickedButton() != restore)
            continue;
        if (!restoreRecovery(r.styleFile, r.originalPath))
            return false;
        // Safe in this session's own recovery file before the old one goes.
        autosave_->flush();
        Autosave::discard(r);
        return true; // one document at a time: the others wait for the next start
    }
    return false;
}

bool MainWindow::restoreRecovery(const QString& styleFile, const QString& originalPath)
{
    StyleSession::LoadedStyle loaded;
    const double fraction = session_->generationFraction();
    const std::uint64_t budget = session_->memoryBudget();
    QString error;
    const WorkResult result = runInBackground_(
        tr("Restoring %1...")
            .arg(originalPath.isEmpty() ? tr("an untitled style")
                                        : QFileInfo(originalPath).fileName()),
        "openProgress",
        [&](BackgroundTask& task) {
            loaded = StyleSession::loadStyle(
                styleFile, {}, fraction, [&task](double f) { return task.report(f); }, false,
                budget);
        },
        error);
    if (result == WorkResult::Cancelled)
        return false;
    if (result == WorkResult::Failed)
    {
        showError_(tr("Could not restore the autosaved style %1:\n%2").arg(styleFile, error));
        return false;
    }
    session_->adoptRecovered(std::move(loaded), originalPath);
    statusBar()->showMessage(tr("Restored unsaved work; save it to keep it"), 10000);
    return true;
}

bool MainWindow::openFile(const QString& path, const QString& headPath)
{
    // Reading and generating run on a worker thread that touches no session state; the session
    // takes the result on this thread, so a cancel or a failure leaves the open style as it was.
    // A head that moved or changed is asked about, and the style opens on the head the user
    // points to (or the changed one), keeping its wisps.
    QString head = headPath;
    bool acceptChanged = false;
    for (;;)
    {
        StyleSession::LoadedStyle loaded;
        const double fraction = session_->generationFraction();
        const std::uint64_t budget = session_->memoryBudget();
        QString error, headProblem, problemHead;
        bool headMissing = false;
        const WorkResult result = runInBackground_(
            tr("Opening %1...").arg(QFileInfo(path).fileName()), "openProgress",
            [&](BackgroundTask& task) {
                try
                {
                    loaded = StyleSession::loadStyle(
                        path, head, fraction, [&task](double f) { return task.report(f); },
                        acceptChanged, budget);
                }
                catch (const StyleSession::HeadNotFound& e)
                {
                    headMissing = true;
                    headProblem = QString::fromUtf8(e.what());
                    problemHead = e.headPath;
                }
                catch (const StyleSession::HeadChanged& e)
                {
                    headProblem = QString::fromUtf8(e.what());
                    problemHead = e.headPath;
                }
            },
            error);
        if (result == WorkResult::Cancelled)
        {
            statusBar()->showMessage(tr("Opening %1 cancelled; %2 is still open")
                                         .arg(QFileInfo(path).fileName(), session_->displayName()),
                                     6000);
            return false;
        }
        if (result == WorkResult::Failed)
        {
            showError_(tr("Could not open %1:\n%2").arg(path, error));
            return false;
        }
        if (!headProblem.isEmpty())
        {
            QMessageBox box(QMessageBox::Warning, tr("Head Not Found"), QString(),
                            QMessageBox::NoButton, this);
            box.setObjectName("headPrompt");
            if (headMissing)
                box.setText(tr("The head of %1 is not where the style says:\n%2\n\nLocate the head "
                               "file to open the style on it; its wisps are kept.")
                                .arg(QFileInfo(path).fileName(), problemHead));
            else
            {
                box.setWindowTitle(tr("Head Changed"));
                box.setText(
                    tr("The head file of %1 has changed since the style was made:\n%2\n\n"
                       "Use it anyway (the wisps are kept if they still fit), or locate the "
                       "head the style was made on.")
                        .arg(QFileInfo(path).fileName(), problemHead));
            }
            box.setDetailedText(headProblem);
            QPushButton* locate = box.addButton(tr("Locate Head..."), QMessageBox::AcceptRole);
            QPushButton* useIt =
                headMissing ? nullptr : box.addButton(tr("Use It Anyway"), QMessageBox::AcceptRole);
            box.addButton(QMessageBox::Cancel);
            box.setDefaultButton(locate);
            box.exec();
            if (useIt && box.clickedButton() == useIt)
            {
                acceptChanged = true;
                continue;
            }
            if (box.clickedButton() != locate)
                return false;
            const QString chosen = QFileDialog::getOpenFileName(
                this, tr("Locate the Head of %1").arg(QFileInfo(path).fileName()),
                QFileInfo(problemHead).absolutePath(), tr("Meshes (*.obj *.ply *.stl *.off)"));
            if (chosen.isEmpty())
                return false;
            head = chosen;
            continue;
        }
        session_->adoptStyle(std::move(loaded));
        addRecentFile_(path);
        if (session_->isDirty())
            statusBar()->showMessage(
                tr("%1 now refers to head %2: save to keep that")
                    .arg(QFileInfo(path).fileName(),
                         QString::fromStdString(session_->document().head.path)),
                10000);
        return true;
    }
}

bool MainWindow::saveTo(const QString& path)
{
    try
    {
        session_->saveStyle(path);
    }
    catch (const std::exception& e)
    {
        showError_(tr("Could not save %1:\n%2").arg(path, QString::fromUtf8(e.what())));
        return false;
    }
    addRecentFile_(path);
    statusBar()->showMessage(tr("Saved %1").arg(path), 4000);
    return true;
}

void MainWindow::newStyle_()
{
    if (!maybeSave_())
        return;
    session_->newStyle(std::const_pointer_cast<hair::Head>(session_->sharedHead()));
}

void MainWindow::open_()
{
    if (!maybeSave_())
        return;
    const QString path = QFileDialog::getOpenFileName(this, tr("Open Style"), QString(),
                                                      tr("Hair Studio styles (*.json)"));
    if (!path.isEmpty())
        openFile(path);
}

bool MainWindow::save_()
{
    if (session_->filePath().isEmpty())
        return saveAs_();
    return saveTo(session_->filePath());
}

bool MainWindow::saveAs_()
{
    const QString path = askSavePath(this, tr("Save Style"), session_->filePath(),
                                     tr("Hair Studio styles (*.json)"), QStringLiteral("json"));
    return !path.isEmpty() && saveTo(path);
}

void MainWindow::importHead_()
{
    if (!maybeSave_())
        return;
    const QString path = QFileDialog::getOpenFileName(this, tr("Import Head"), QString(),
                                                      tr("Meshes (*.obj *.ply *.stl *.off)"));
    if (path.isEmpty())
        return;
    bool ok = false;
    const QString unit = QInputDialog::getItem(this, tr("Head Units"),
                                               tr("Units of %1:").arg(QFileInfo(path).fileName()),
                                               {"cm", "mm", "dm", "m", "unitless"}, 0, false, &ok);
    if (!ok)
        return;
    double scale = 1.0;
    if (unit == "unitless")
    {
        scale = QInputDialog::getDouble(this, tr("Head Scale"), tr("Centimetres per unit:"), 1.0,
                                        1e-6, 1e6, 6, &ok);
        if (!ok)
            return;
    }
    try
    {
        session_->importHead(path, hair::make_length_unit(unit.toStdString(), scale));
    }
    catch (const std::exception& e)
    {
        showError_(tr("Could not import %1:\n%2").arg(path, QString::fromUtf8(e.what())));
    }
}

void MainWindow::exportHair_(const QString& format)
{
    const QString filter = format == "hair"  ? tr("HAIR files (*.hair)")
                           : format == "obj" ? tr("OBJ polylines (*.obj)")
                                             : tr("USD ASCII (*.usda)");
    const QString path = askSavePath(this, tr("Export Hair"), QString(), filter, format);
    if (!path.isEmpty())
        exportHairTo(path);
}

MainWindow::WorkResult
MainWindow::runInBackground_(const QString& label, const QString& objectName,
                             const std::function<void(BackgroundTask&)>& work, QString& error,
                             bool cancellable)
{
    QProgressDialog dialog(label, tr("Cancel"), 0, 1000, this);
    dialog.setObjectName(objectName);
    if (!cancellable)
        dialog.setCancelButton(nullptr);
    dialog.setWindowModality(Qt::WindowModal);
    dialog.setMinimumDuration(400);
    BackgroundTask task(&dialog, progressHold_);

    // The work reports its fraction from generating threads thousands of times a second: a
    // timer on this thread reads the latest one at a steady rate instead of a queued signal for
    // each report. Its stages, a few a job, arrive as queued calls (BackgroundTask::setStage).
    // The timer also passes a cancel on, read from wasCanceled(): QProgressDialog::cancel(), a
    // slot anyone may call, sets it without emitting canceled().
    QTimer progress;
    // Once cancelled, the value is left alone: a setValue() on the hidden dialog would show it
    // again.
    connect(&progress, &QTimer::timeout, &dialog, [&dialog, &task, cancellable] {
        if (cancellable && dialog.wasCanceled())
        {
            task.cancel_ = true;
            return;
        }
        dialog.setValue(std::min(task.permille_.load(), 999));
    });
    progress.start(30);

    // Our callers return the job's result, so this waits in a local event loop (as a modal
    // dialog's exec() would, but keeping QProgressDialog's 400 ms before it shows) that the
    // watcher ends. The pool is the window's own: the statistics' computations in the global
    // pool must not hold this job back.
    WorkResult result = WorkResult::Done;
    QEventLoop loop;
    QFutureWatcher<void> watcher;
    connect(&watcher, &QFutureWatcher<void>::finished, &loop, &QEventLoop::quit);
    watcher.setFuture(QtConcurrent::run(workers_, [&] {
        try
        {
            work(task);
        }
        catch (const hair::GenerationCancelled&)
        {
            result = WorkResult::Cancelled;
        }
        catch (const hair::ComparisonCancelled&)
        {
            result = WorkResult::Cancelled;
        }
        catch (const hair::FitCancelled&)
        {
            result = WorkResult::Cancelled;
        }
        catch (const std::exception& e)
        {
            result = WorkResult::Failed;
            error = QString::fromUtf8(e.what());
        }
        catch (...)
        {
            result = WorkResult::Failed;
            error = tr("an unexpected error");
        }
    }));
    if (!watcher.isFinished())
        loop.exec();
    progress.stop();
    dialog.reset();
    return result;
}

bool MainWindow::exportHairTo(const QString& path)
{
    // Generation and writing run on a worker thread; the window keeps repainting and the dialog
    // can cancel the generation (writing, a fraction of a second, runs to its end).
    const hair::StyleDocument doc = session_->document();
    const std::shared_ptr<const hair::Head> head = session_->sharedHead();
    const std::uint64_t budget = session_->memoryBudget();
    std::size_t written = 0;
    QString error;
    const WorkResult result = runInBackground_(
        tr("Generating the strands of %1...").arg(session_->displayName()), "exportProgress",
        [&](BackgroundTask& task) {
            hair::GenerationOptions options;
            options.memory_budget_bytes = budget;
            options.progress = [&task](double f) { return task.report(f); };
            hair::HairStrands strands;
            hair::generate_style(doc, *head, strands, options);
            task.setStage(tr("Writing %1...").arg(QFileInfo(path).fileName()));
            hair::write_hair(strands, head->units(), path.toStdString());
            written = strands.strand_count();
        },
        error);
    if (result == WorkResult::Cancelled)
        statusBar()->showMessage(tr("Export cancelled; nothing was written"), 6000);
    else if (result == WorkResult::Failed)
        showError_(tr("Could not export %1:\n%2").arg(path, error));
    else
        statusBar()->showMessage(tr("Exported %1 strands to %2").arg(written).arg(path), 6000);
    return result == WorkResult::Done;
}

void MainWindow::importReference_()
{
    const QString path = QFileDialog::getOpenFileName(
        this, tr("Import Reference Hair"), QString(),
        tr("Hair files (*.hair *.data *.tfx *.obj *.usda *.usd);;All files (*)"));
    if (!path.isEmpty())
        importReferenceHair(path, {}, true);
}

bool MainWindow::importReferenceHair(const QString& path, const ReferenceHair::Alignment& alignment,
                                     bool showAlignment)
{
    // Read on a worker thread (no session state touched); adopted here, so a failure leaves the
    // reference held before, and the style, as they were.
    hair::ImportedHair raw;
    QString error;
    const WorkResult result = runInBackground_(
        tr("Reading %1...").arg(QFileInfo(path).fileName()), "importReferenceProgress",
        [&](BackgroundTask&) { raw = ReferenceHair::read(path); }, error, false);
    if (result == WorkResult::Done)
    {
        try
        {
            reference_->adopt(path, std::move(raw), alignment);
        }
        catch (const std::exception& e)
        {
            error = QString::fromUtf8(e.what());
        }
    }
    if (!error.isEmpty() || result != WorkResult::Done)
    {
        showError_(tr("Could not import the reference hair %1:\n%2").arg(path, error));
        return false;
    }
    const hair::ImportedHair& r = reference_->raw();
    statusBar()->showMessage(
        tr("Reference hair: %1 strands from %2 (%3)%4")
            .arg(r.strands.strand_count())
            .arg(QFileInfo(path).fileName(),
                 QString::fromLatin1(hair::hair_file_format_name(r.format)),
                 r.dropped_strands > 0
                     ? tr("; %1 strands of one point dropped").arg(r.dropped_strands)
                     : QString()),
        10000);
    if (alignDialog_)
        alignDialog_->reload();
    if (showAlignment)
        showAlignment_();
    return true;
}

void MainWindow::showAlignment_()
{
    if (!reference_->isLoaded())
        return;
    if (!alignDialog_)
        alignDialog_ = new ReferenceAlignDialog(reference_, this);
    else
        alignDialog_->reload();
    alignDialog_->show();
    alignDialog_->raise();
}

bool MainWindow::compareWithReference()
{
    const std::shared_ptr<const hair::HairStrands> reference = reference_->strands();
    if (!reference)
    {
        showError_(tr("Import reference hair first (File > Import Reference Hair...)."));
        return false;
    }
    const hair::StyleDocument doc = session_->document();
    const std::shared_ptr<const hair::Head> head = session_->sharedHead();
    const hair::CompareOptions compareOptions =
        statisticsDock_->comparisonPanel()->compareOptions();
    const std::uint64_t budget = session_->memoryBudget();
    std::optional<hair::HairComparison> comparison;
    QString error;
    const WorkResult result = runInBackground_(
        tr("Generating the strands of %1...").arg(session_->displayName()), "compareProgress",
        [&](BackgroundTask& task) {
            // The whole style, with its seed, as hairgen compare --style generates it.
            hair::GenerationOptions options;
            options.memory_budget_bytes = budget;
            options.progress = [&task](double f) { return task.report(0.5 * f); };
            hair::HairStrands strands;
            hair::generate_style(doc, *head, strands, options);
            task.setStage(tr("Comparing %1 strands with %2 reference strands...")
                              .arg(strands.strand_count())
                              .arg(reference->strand_count()));
            hair::CompareOptions compare = compareOptions;
            compare.progress = [&task](double f) { return task.report(0.5 + 0.5 * f); };
            comparison = hair::compare_hair(strands, *reference, *head, compare);
        },
        error);
    if (result == WorkResult::Cancelled)
    {
        statusBar()->showMessage(tr("Comparison cancelled"), 6000);
        return false;
    }
    if (result == WorkResult::Failed)
    {
        showError_(tr("Could not compare %1 with the reference hair %2:\n%3")
                       .arg(session_->displayName(), reference_->path(), error));
        return false;
    }
    hair::ComparisonSources sources{reference_->styleSource(), reference_->source(),
                                    head->source_path(), head->content_hash()};
    reference_->setComparison(std::make_shared<const hair::HairComparison>(std::move(*comparison)),
                              std::move(sources));
    const hair::HairComparison& c = *reference_->comparison();
    statusBar()->showMessage(
        tr("Compared %1 strands with %2 reference strands: mean nearest-strand "
           "distance %3 and %4 %5, Jaccard %6")
            .arg(c.strands_a)
            .arg(c.strands_b)
            .arg(c.distances.a_to_b.summary.mean, 0, 'g', 4)
            .arg(c.distances.b_to_a.summary.mean, 0, 'g', 4)
            .arg(tr("cm"))
            .arg(c.coverage.jaccard, 0, 'g', 4),
        10000);
    return true;
}

void MainWindow::saveScreenshot_()
{
    const QString path = askSavePath(this, tr("Save Screenshot"), QString(),
                                     tr("PNG images (*.png)"), QStringLiteral("png"));
    if (path.isEmpty())
        return;
    if (!view_->grabImage().save(path))
        showError_(tr("Could not write %1").arg(path));
}

void MainWindow::exportStatisticsPlot_(int plot)
{
    statisticsDock_->show();
    statisticsDock_->raise();
    statisticsDock_->chooseAndExportPlot(static_cast<StatisticsDock::Plot>(plot));
}

void MainWindow::updateDensityMap_()
{
    if (!view_->isDensityMapVisible())
        return;
    const std::shared_ptr<const hair::StyleStatistics> stats = statistics_->styleStatistics();
    if (statusBar()->currentMessage() == tr("Computing the root density of the whole style..."))
        statusBar()->showMessage(stats ? tr("Scalp coloured by root density")
                                       : statistics_->error(StatisticsModel::Scope::Style),
                                 4000);
    // The map lives inside the statistics: share their ownership.
    view_->setRootDensityMap(
        stats ? std::shared_ptr<const hair::RootDensityMap>(stats, &stats->root_density) : nullptr);
}

void MainWindow::createWisp_()
{
    const auto id = session_->createWisp(view_->selectedTriangles());
    if (!id)
        return;
    view_->setSelectedTriangles({});
    view_->selectWisp(*id);
    view_->selectControlPoint(session_->wisp(*id)->control_points.size() - 1);
    action("actionToolKeyStrand")->trigger();
}

void MainWindow::setWispTriangles_()
{
    if (const auto id = view_->selectedWisp())
        if (session_->setWispTriangles(*id, view_->selectedTriangles()))
            view_->setSelectedTriangles({});
}

void MainWindow::addControlPoint_()
{
    const auto id = view_->selectedWisp();
    if (!id)
        return;
    const hair::Wisp* w = session_->wisp(*id);
    const auto& cps = w->control_points;
    // Continue the tip along its last segment, the same length again.
    const glm::dvec3 tip = cps.back().position;
    const glm::dvec3 next = tip + (tip - cps[cps.size() - 2].position);
    if (session_->addControlPoint(*id, next))
        view_->selectControlPoint(session_->wisp(*id)->control_points.size() - 1);
}

void MainWindow::insertControlPoint_()
{
    const auto id = view_->selectedWisp();
    const auto point = view_->selectedControlPoint();
    if (!id || !point)
        return;
    const hair::Wisp* w = session_->wisp(*id);
    const std::size_t segment = *point + 1 < w->control_points.size() ? *point : *point - 1;
    // The new point lies on the curve, half way along the segment: the shape does not jump.
    const glm::dvec3 mid = hair::key_strand_spline(*w).evaluate(segment, 0.5);
    if (session_->insertControlPoint(*id, segment + 1, mid))
        view_->selectControlPoint(segment + 1);
}

void MainWindow::deleteControlPoint_()
{
    const auto id = view_->selectedWisp();
    const auto point = view_->selectedControlPoint();
    if (id && point && session_->deleteControlPoint(*id, *point))
        view_->selectControlPoint(std::nullopt);
}

void MainWindow::copyKeyStrand_()
{
    copiedWisp_ = view_->selectedWisp();
    if (copiedWisp_)
        statusBar()->showMessage(
            tr("Copied the key strand of %1: select or create a wisp and paste")
                .arg(QString::fromStdString(session_->wisp(*copiedWisp_)->name)),
            6000);
    updateActions_();
}

void MainWindow::pasteKeyStrand_()
{
    if (const auto id = view_->selectedWisp(); id && copiedWisp_)
        session_->pasteKeyStrand(*copiedWisp_, *id);
}

void MainWindow::mirrorKeyStrand_()
{
    if (const auto id = view_->selectedWisp(); id && copiedWisp_)
        session_->mirrorKeyStrand(*copiedWisp_, *id);
}

void MainWindow::mirrorWisp_()
{
    const auto id = view_->selectedWisp();
    const hair::Wisp* source = id ? session_->wisp(*id) : nullptr;
    if (!source)
        return;
    // A wisp that already has a twin is mirrored as a plain copy (a wisp has one twin).
    const bool wanted = action("actionLinkMirroredWisps")->isChecked();
    const bool linked = wanted && !source->mirror_of;
    const std::optional<std::uint32_t> twin = source->mirror_of;
    if (const auto m = session_->mirrorWisp(*id, linked))
    {
        view_->selectWisp(*m);
        if (linked)
            statusBar()->showMessage(
                tr("Wisp %1 is linked to wisp %2 as its mirror twin%3")
                    .arg(*m)
                    .arg(*id)
                    .arg(session_->liveSymmetry() ? QString() : tr(" (Live Symmetry is off)")),
                6000);
        else if (wanted)
            statusBar()->showMessage(tr("Wisp %1 already has a mirror twin (wisp %2): the mirror "
                                        "is not linked")
                                         .arg(*id)
                                         .arg(*twin),
                                     6000);
    }
}

void MainWindow::fillScalp_()
{
    if (!session_->hasHead())
    {
        showError_(tr("Open a style or import a head first."));
        return;
    }
    if (fillDialog_)
    {
        fillDialog_->raise();
        return;
    }
    fillDialog_ = new FillScalpDialog(session_->sharedHead(), session_->document(), this,
                                      view_->selectedTriangles());
    fillDialog_->setAttribute(Qt::WA_DeleteOnClose);
    connect(fillDialog_, &QDialog::accepted, this, [this] {
        FillScalpDialog* dialog = fillDialog_;
        std::vector<hair::Wisp> wisps = dialog->wisps();
        const QString error = dialog->errorText();
        const bool replace = dialog->replaceAll();
        // Applied once the dialog is closed and gone: the strands' progress dialog runs an event
        // loop, in which the closing dialog would be deleted under its own accepted() signal.
        QTimer::singleShot(0, this, [this, wisps = std::move(wisps), error, replace] {
            if (wisps.empty())
                showError_(tr("Could not fill the scalp: %1").arg(error));
            else
                session_->fillScalp(wisps, replace);
        });
    });
    connect(fillDialog_, &QObject::destroyed, this, [this] { fillDialog_ = nullptr; });
    fillDialog_->open();
}

void MainWindow::fitWisps_()
{
    const std::shared_ptr<const hair::HairStrands> reference = reference_->strands();
    if (!reference || !session_->hasHead())
    {
        showError_(tr("Import reference hair first (File > Import Reference Hair...)."));
        return;
    }
    if (fitDialog_)
    {
        fitDialog_->raise();
        return;
    }
    const int wisps = session_->document().wisps.empty()
                          ? hair::FitOptions{}.wisps
                          : static_cast<int>(session_->document().wisps.size());
    fitDialog_ = new FitWispsDialog(QFileInfo(reference_->path()).fileName(),
                                    reference->strand_count(), wisps, this);
    fitDialog_->setAttribute(Qt::WA_DeleteOnClose);
    if (const auto last = reference_->lastFit())
        fitDialog_->setOptions(last->options);
    connect(fitDialog_, &QDialog::accepted, this, [this] {
        const hair::FitOptions options = fitDialog_->options();
        // Run once the dialog is closed and gone (the progress dialog runs an event loop).
        QTimer::singleShot(0, this, [this, options] { fitWispsToReference(options); });
    });
    connect(fitDialog_, &QObject::destroyed, this, [this] { fitDialog_ = nullptr; });
    fitDialog_->open();
}

bool MainWindow::fitWispsToReference(hair::FitOptions options)
{
    const std::shared_ptr<const hair::HairStrands> reference = reference_->strands();
    if (!reference || !session_->hasHead())
    {
        showError_(tr("Import reference hair first (File > Import Reference Hair...)."));
        return false;
    }
    const std::shared_ptr<const hair::Head> head = session_->sharedHead();
    options.name = session_->document().name;
    options.threads = 0;
    options.progress = nullptr;
    std::optional<hair::StyleFit> fit;
    QString error;
    const WorkResult result = runInBackground_(
        tr("Fitting %1 wisps to %2 reference strands...")
            .arg(options.wisps)
            .arg(reference->strand_count()),
        "fitProgress",
        [&](BackgroundTask& task) {
            hair::FitOptions o = options;
            o.progress = [&task](double f) { return task.report(f); };
            fit = hair::fit_style(*reference, *head, o);
        },
        error);
    if (result == WorkResult::Cancelled)
    {
        statusBar()->showMessage(tr("Fit cancelled: the style is unchanged"), 6000);
        return false;
    }
    if (result == WorkResult::Failed)
    {
        showError_(tr("Could not fit %1 wisps to the reference hair %2:\n%3")
                       .arg(options.wisps)
                       .arg(reference_->path(), error));
        return false;
    }
    if (!session_->applyFit(fit->document))
    {
        statusBar()->showMessage(tr("Fit not applied: the style is unchanged"), 6000);
        return false;
    }
    reference_->setFit(std::make_shared<const ReferenceHair::Fit>(
        ReferenceHair::Fit{options, std::move(fit->report)}));
    // The fitted key strands over the reference.
    action("actionShowKeys")->setChecked(true);
    action("actionShowReference")->setChecked(true);
    action("actionShowHair")->setChecked(false);
    view_->selectWisp(std::nullopt);
    statisticsDock_->show();
    statisticsDock_->raise();
    statisticsDock_->showTab(1);
    const hair::FitReport& report = reference_->lastFit()->report;
    const QString fitted = tr("Fitted %1 wisps to %2 of %3 reference strands (key strands within "
                              "%4 cm RMS on average)")
                               .arg(report.wisps.size())
                               .arg(report.fitted_strands)
                               .arg(report.reference_strands)
                               .arg(report.key_rms_mean_cm, 0, 'g', 3);
    if (!compareWithReference())
    {
        statusBar()->showMessage(fitted + tr("; not compared (Compare in the Comparison tab)"),
                                 10000);
        return true;
    }
    const hair::HairComparison& c = *reference_->comparison();
    QString f1;
    if (c.point_match && !c.point_match->scores.empty())
        f1 = tr(", point F1 %1 at %2 mm and %3°")
                 .arg(c.point_match->scores.front().f1, 0, 'g', 3)
                 .arg(10.0 * c.point_match->scores.front().threshold.distance_cm, 0, 'g', 3)
                 .arg(c.point_match->scores.front().threshold.angle_deg, 0, 'g', 3);
    statusBar()->showMessage(fitted +
                                 tr("; regenerated hair: mean nearest-strand distance %1 cm")
                                     .arg(c.distances.symmetric.mean, 0, 'g', 3) +
                                 f1 + tr(". View > Show Hair shows it."),
                             15000);
    return true;
}

void MainWindow::deleteWisp_()
{
    if (const auto id = view_->selectedWisp())
        session_->deleteWisp(*id);
}

void MainWindow::pasteFromClickedWisp_(bool mirrored)
{
    pickMirrors_ = mirrored;
    view_->armWispPick();
}

void MainWindow::onWispPicked_(std::uint32_t source)
{
    const bool mirrored = pickMirrors_;
    QUndoStack* undo = session_->undoStack();
    if (!view_->selectedTriangles().empty())
    {
        // A new wisp on the selection, shaped like the clicked one: one undo step.
        undo->beginMacro(mirrored ? tr("Create Wisp with Mirrored Key Strand")
                                  : tr("Create Wisp with Pasted Key Strand"));
        const auto id = session_->createWisp(view_->selectedTriangles());
        if (id)
        {
            if (mirrored)
                session_->mirrorKeyStrand(source, *id);
            else
                session_->pasteKeyStrand(source, *id);
        }
        undo->endMacro();
        if (id)
        {
            view_->setSelectedTriangles({});
            view_->selectWisp(*id);
        }
        return;
    }
    if (const auto target = view_->selectedWisp(); target && *target != source)
    {
        if (mirrored)
            session_->mirrorKeyStrand(source, *target);
        else
            session_->pasteKeyStrand(source, *target);
    }
}
