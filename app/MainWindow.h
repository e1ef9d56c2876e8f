#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <utility>

#include <QMainWindow>

#include "ReferenceHair.h"
#include "vtkHairStrandShading.h"

class Autosave;
class HairView;
class QAction;
class QMenu;
class QThreadPool;
class QDoubleSpinBox;
class FillScalpDialog;
class FitWispsDialog;
class ReferenceAlignDialog;
class HairShadingDock;
class StatisticsDock;
class StatisticsModel;
class StyleSession;
class StyleSettingsDock;
class WispListDock;
class WispParamsDock;

//! The Hair Studio main window: the 3D view in the centre, docks for the wisp list, the selected
//! wisp's parameters, the style's settings and the statistics (below the view), and the File /
//! Edit / Tools / View menus.
class MainWindow : public QMainWindow
{
    Q_OBJECT

public:
    explicit MainWindow(StyleSession* session, QWidget* parent = nullptr);
    ~MainWindow() override;

    HairView* view() const { return view_; }
    WispListDock* wispListDock() const { return wispList_; }
    WispParamsDock* wispParamsDock() const { return wispParams_; }
    StyleSettingsDock* styleSettingsDock() const { return styleSettings_; }
    StatisticsDock* statisticsDock() const { return statisticsDock_; }
    HairShadingDock* hairShadingDock() const { return shadingDock_; }
    //! How the hair is drawn (View > Hair Shading): the view, the dock and the View menu's mode
    //! follow; `keep` stores it in the settings for the next start (hairstudio --shading does
    //! not).
    void setHairShading(const hairvtk::HairShadingSettings& settings, bool keep = true);
    //! The statistics of the selected wisp and of the style, for the dock and the density map.
    StatisticsModel* statisticsModel() const { return statistics_; }
    Autosave* autosave() const { return autosave_; }
    //! The reference hair drawn over the head and compared with the style.
    ReferenceHair* referenceHair() const { return reference_; }
    //! The alignment dialog (created by the first import or File > Align Reference Hair...).
    ReferenceAlignDialog* alignmentDialog() const { return alignDialog_; }
    //! Tools > Fill Scalp...'s dialog while it is open (null otherwise).
    FillScalpDialog* fillScalpDialog() const { return fillDialog_; }

    //! File > Import Reference Hair...: reads `path` (any format hair::read_hair reads) on a
    //! worker thread under a progress dialog, places it by `alignment` and draws it; with
    //! `showAlignment` opens the alignment dialog. A file that cannot be read is reported in a
    //! message box naming the file and libhair's fault, and changes nothing (the reference held
    //! before stays). Makes no undo step and leaves the document clean. Returns whether it loaded.
    bool importReferenceHair(const QString& path, const ReferenceHair::Alignment& alignment = {},
                             bool showAlignment = false);
    //! Generates the whole style and compares it with the reference (hair::compare_hair) on a
    //! worker thread under a progress dialog that can cancel; the result goes to the Comparison
    //! tab. Returns whether a comparison was made.
    bool compareWithReference();
    //! Tools > Fit Wisps to Reference... once its dialog is accepted: hair::fit_style of the
    //! reference on the head with `options` on a worker thread under a progress dialog that can
    //! cancel ("fitProgress"); the fitted wisps, seed and settings then replace the style's as one
    //! undo step (StyleSession::applyFit), the view shows the key strands over the reference (the
    //! hair layer off, View > Show Hair brings it back), and the style is compared with the
    //! reference (compareWithReference), the Comparison tab showing the fit and its figures.
    //! A fit that fails is reported naming the reason and changes nothing; so does a cancel.
    //! Returns whether the style was replaced.
    bool fitWispsToReference(hair::FitOptions options);
    //! Tools > Fit Wisps to Reference...'s dialog while it is open (null otherwise).
    FitWispsDialog* fitWispsDialog() const { return fitDialog_; }
    //! Offers to restore the recoveries that crashed Hair Studios left (Autosave::orphans),
    //! newest first: Restore opens it as the document (its original file, unsaved), Discard
    //! deletes it, Not Now keeps it for the next start. Returns whether one was restored.
    bool offerRecovery();
    //! Opens a recovery as the document (what Restore does). False, with the reason shown, when
    //! it cannot be opened.
    bool restoreRecovery(const QString& styleFile, const QString& originalPath);
    //! The memory budget of generation kept in the settings (File > Generation Memory Budget),
    //! else libhair's default (4 GiB).
    static std::uint64_t savedMemoryBudget();
    //! Sets the session's memory budget from text such as "512M" or "4 GiB" (hair::
    //! parse_byte_size) and keeps it in the settings. Returns an empty string, or what is wrong
    //! with `text` (nothing changes then).
    QString applyMemoryBudget(const QString& text);
    //! File > Generation Memory Budget: asks for the budget, again while the text is not a size.
    void askMemoryBudget();
    //! Makes the window fit the available area of the screen it is on (a saved layout from a
    //! larger screen, a dock that was shown): no wider or taller than it, moved inside it, and
    //! the side docks narrowed so that the 3D view keeps at least half the width. Called on the
    //! first show and whenever a dock is shown.
    void fitToScreen();
    //! The action with this object name (tests trigger menu entries through it).
    QAction* action(const QString& objectName) const;

    //! What setProgressHold() installs: called with the object name of the job's progress
    //! dialog ("openProgress", "compareProgress", ...), the fraction it reports, and a function
    //! that says whether the job has been cancelled yet (the dialog's Cancel passes on within a
    //! tick of its 30 ms timer).
    using ProgressHold = std::function<void(const QString& dialogName, double fraction,
                                            const std::function<bool()>& cancelled)>;
    //! For tests that must catch a background job while it runs, whatever the speed of the
    //! machine or the build: every progress report of a later job (on the thread that reports,
    //! which is never this one) first calls `hold`, and waits for it to return; a job cancelled
    //! meanwhile stops at that report. Empty (the default): no hold. Set it between jobs only.
    void setProgressHold(ProgressHold hold) { progressHold_ = std::move(hold); }

    //! Opens a style (its head: `headPath`, else the one it names), generating it on a worker
    //! thread with a progress dialog that can cancel (the open style then stays); reports
    //! failure to the user; returns whether the style was opened.
    bool openFile(const QString& path, const QString& headPath = {});
    bool saveTo(const QString& path);
    //! Generates the whole style and writes it (.hair, .obj or .usda) with a progress dialog that
    //! can cancel; returns whether the file was written.
    bool exportHairTo(const QString& path);

protected:
    void closeEvent(QCloseEvent* event) override;
    //! Ctrl+Z / Ctrl+Shift+Z in a parameter field (the Wisp Parameters and Style Settings docks,
    //! the brush radius): the document's Undo and Redo, not the field's own. An edit typed but not
    //! committed yet (no Enter, no focus out) is discarded by the first Ctrl+Z instead.
    bool eventFilter(QObject* watched, QEvent* event) override;
    //! The first show fits the window to its screen (fitToScreen).
    void showEvent(QShowEvent* event) override;

private:
    void createActions_();
    void createMenus_();
    void updateTitle_();
    void updateActions_();
    void addRecentFile_(const QString& path);
    void rebuildRecentMenu_();
    //! Asks to save unsaved changes; false if the user cancels.
    bool maybeSave_();
    void showError_(const QString& message);
    //! Routes the undo and redo keys of the spin boxes and line edits in `parent` (and of
    //! `parent` itself) to the document (eventFilter).
    void routeFieldUndo_(QWidget* parent);

    //! What long work on a worker thread may do: report progress (false = the user cancelled)
    //! and name its current stage in the dialog. Thread-safe.
    class BackgroundTask;
    enum class WorkResult
    {
        Done,
        Cancelled,
        Failed
    };
    //! Runs `work` on a worker thread (QtConcurrent, workers_) and returns when it has finished,
    //! while a window-modal progress dialog (object name `objectName`, shown after 400 ms) keeps
    //! the window drawing and offers Cancel (unless not `cancellable`). A
    //! hair::GenerationCancelled or hair::ComparisonCancelled from `work` is a cancel; any other
    //! exception a failure, its message in `error`.
    WorkResult runInBackground_(const QString& label, const QString& objectName,
                                const std::function<void(BackgroundTask&)>& work, QString& error,
                                bool cancellable = true);

    void newStyle_();
    void open_();
    bool save_();
    bool saveAs_();
    void importHead_();
    void exportHair_(const QString& format);
    void saveScreenshot_();
    //! The Statistics dock on screen (a plot is exported as drawn), then its export.
    void exportStatisticsPlot_(int plot);
    //! Shows the style's root density map on the head when it is on and the statistics have it.
    void updateDensityMap_();
    void createWisp_();
    void setWispTriangles_();
    void addControlPoint_();
    void insertControlPoint_();
    void deleteControlPoint_();
    void copyKeyStrand_();
    void pasteKeyStrand_();
    void mirrorKeyStrand_();
    void mirrorWisp_();
    //! Tools > Fill Scalp...: opens the dialog (window-modal); OK applies its wisps as one undo
    //! step (StyleSession::fillScalp).
    void fillScalp_();
    //! Tools > Fit Wisps to Reference...: opens the dialog (window-modal) with the last fit's
    //! options; its Fit runs fitWispsToReference.
    void fitWisps_();
    //! Figure 6: use the key strand of the wisp clicked next on the selected triangles (a new
    //! wisp) or on the selected wisp, copied or mirrored.
    void pasteFromClickedWisp_(bool mirrored);
    void onWispPicked_(std::uint32_t source);
    void deleteWisp_();
    void importReference_();
    void showAlignment_();

    StyleSession* session_;
    HairView* view_;
    WispListDock* wispList_;
    WispParamsDock* wispParams_;
    StyleSettingsDock* styleSettings_;
    StatisticsModel* statistics_;
    StatisticsDock* statisticsDock_;
    HairShadingDock* shadingDock_{nullptr};
    QThreadPool* workers_; //!< runInBackground_'s threads
    ProgressHold progressHold_;
    QMenu* recentMenu_{nullptr};
    Autosave* autosave_{nullptr};
    ReferenceHair* reference_{nullptr};
    ReferenceAlignDialog* alignDialog_{nullptr};
    FillScalpDialog* fillDialog_{nullptr};
    FitWispsDialog* fitDialog_{nullptr};
    QDoubleSpinBox* brushRadius_{nullptr};
    //! Tools > Proportional Editing's radius, cm (kept in the settings with the toggle).
    QDoubleSpinBox* proportionalRadius_{nullptr};
    std::optional<std::uint32_t> copiedWisp_;
    bool pickMirrors_{false};
};
