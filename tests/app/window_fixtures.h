#pragma once
// Fixtures of the app/ suites that drive the real window with its VTK view (test_main_window,
// test_statistics_dock, test_reference_hair): they need an X server and the xcb platform (they skip
// without one, and fail on CI), settings of their own, and modal dialogs closed as they appear.

#include <QAbstractScrollArea>
#include <QApplication>
#include <QCoreApplication>
#include <QDeadlineTimer>
#include <QGuiApplication>
#include <QLabel>
#include <QMessageBox>
#include <QProgressDialog>
#include <QSettings>
#include <QStandardPaths>
#include <QString>
#include <QStringList>
#include <QTemporaryDir>
#include <QThread>
#include <QTimer>
#include <QtTest>

#include <atomic>
#include <cstdlib>
#include <cstring>

#include "MainWindow.h"

namespace apptest {

inline bool haveDisplay()
{
    const char* display = std::getenv("DISPLAY");
    return display && *display;
}

//! Why a window test cannot run in this process, or empty when it can: no DISPLAY, or a Qt
//! platform other than xcb (QVTKOpenGLNativeWidget draws only there). `needs` says what needs
//! the display ("the VTK view needs").
inline QString windowTestSkipReason(const QString& needs)
{
    if (!haveDisplay())
        return QStringLiteral("DISPLAY is unset: %1 an X server and the xcb platform (run under "
                              "xvfb-run -a -s \"-screen 0 1600x1000x24\", as scripts/test.sh does)")
            .arg(needs);
    if (QGuiApplication::platformName() != QLatin1String("xcb"))
        return QStringLiteral("the Qt platform is %1: QVTKOpenGLNativeWidget draws only on xcb "
                              "(unset QT_QPA_PLATFORM)")
            .arg(QGuiApplication::platformName());
    return {};
}

//! True on a CI runner (CI=true, as GitHub Actions, GitLab CI and most services set it). There a
//! window suite that cannot open its window is a broken runner, and skipping would hide it.
inline bool onCi()
{
    const char* ci = std::getenv("CI");
    return ci && (std::strcmp(ci, "true") == 0 || std::strcmp(ci, "1") == 0);
}

//! Settings (window layout, recent files, the memory budget) in a folder of the test's own under
//! `dir`, the standard paths (the recovery folder) in test mode, and the application's names.
inline void isolateSettings(const QTemporaryDir& dir, const char* application)
{
    QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, dir.filePath("settings"));
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName("HairStudioTests");
    QCoreApplication::setApplicationName(QString::fromLatin1(application));
}

//! A modal dialog would block a test: while started, closes any modal dialog as it appears and
//! keeps what it said in `texts` ("title: text", a message box's text, else the dialog's first
//! label). Progress dialogs of long work are left alone (closing one cancels the work).
class DialogCloser
{
public:
    DialogCloser()
    {
        QObject::connect(&timer_, &QTimer::timeout, &timer_, [this] {
            QWidget* modal = QApplication::activeModalWidget();
            if (!modal || qobject_cast<QProgressDialog*>(modal))
                return;
            const auto* box = qobject_cast<QMessageBox*>(modal);
            const auto* label = modal->findChild<QLabel*>();
            texts << modal->windowTitle() + ": " +
                         (box     ? box->text()
                          : label ? label->text()
                                  : QString());
            modal->close();
        });
    }
    DialogCloser(const DialogCloser&) = delete;
    DialogCloser& operator=(const DialogCloser&) = delete;

    //! Looks for a dialog every `intervalMs` milliseconds.
    void start(int intervalMs) { timer_.start(intervalMs); }
    void stop() { timer_.stop(); }

    QStringList texts;

private:
    QTimer timer_;
};

//! Holds one background job of `window` (MainWindow::setProgressHold) on its worker thread, at
//! the first progress report of the job whose dialog is `dialogName` with a fraction past
//! `from`, until the job is cancelled: a test that looks at the job's dialog and cancels it then
//! finds the job running, however fast the machine and the build are. held() says it has got
//! there. The hold gives up after a minute, so that a window that never passes the cancel on
//! fails its test (the job then finishes) instead of hanging it.
class ProgressHold
{
public:
    ProgressHold(MainWindow& window, const QString& dialogName, double from) : window_(window)
    {
        window.setProgressHold([this, dialogName, from](const QString& name, double fraction,
                                                        const std::function<bool()>& cancelled) {
            if (name != dialogName || fraction <= from || taken_.exchange(true))
                return;
            held_ = true;
            const QDeadlineTimer deadline(60000);
            while (!cancelled() && !deadline.hasExpired())
                QThread::msleep(1);
        });
    }
    ~ProgressHold() { window_.setProgressHold({}); }
    ProgressHold(const ProgressHold&) = delete;
    ProgressHold& operator=(const ProgressHold&) = delete;

    bool held() const { return held_; }

private:
    MainWindow& window_;
    std::atomic<bool> taken_{false};
    std::atomic<bool> held_{false};
};

//! What is cut of the labels named `names` (children of `panel`) in the scroll area holding them:
//! a label wider than the area's viewport (cut at the right edge), or lower than its text
//! needs at its width (lines cut at the bottom); empty when every label is shown whole.
inline QString labelsCut(QWidget* panel, const QStringList& names)
{
    QStringList cut;
    for (const QString& name : names)
    {
        auto* l = panel->findChild<QLabel*>(name);
        if (!l)
        {
            cut << name + ": no such label";
            continue;
        }
        QWidget* viewport = l->parentWidget();
        while (viewport && !qobject_cast<QAbstractScrollArea*>(viewport->parentWidget()))
            viewport = viewport->parentWidget();
        if (viewport)
        {
            const QRect r(l->mapTo(viewport, QPoint(0, 0)), l->size());
            if (r.right() >= viewport->width())
                cut << QStringLiteral("%1 ('%2'): right edge %3 past the visible width %4")
                           .arg(name, l->text())
                           .arg(r.right())
                           .arg(viewport->width());
        }
        const int needed =
            l->wordWrap() ? l->heightForWidth(l->contentsRect().width()) : l->sizeHint().height();
        if (l->contentsRect().height() < needed)
            cut << QStringLiteral("%1 ('%2'): %3 px high, its text needs %4")
                       .arg(name, l->text())
                       .arg(l->contentsRect().height())
                       .arg(needed);
        if (!l->wordWrap() && l->contentsRect().width() < l->sizeHint().width())
            cut << QStringLiteral("%1 ('%2'): %3 px wide, its text needs %4")
                       .arg(name, l->text())
                       .arg(l->contentsRect().width())
                       .arg(l->sizeHint().width());
    }
    return cut.join('\n');
}

} // namespace apptest

//! In a window suite's initTestCase: skips the suite when the window cannot be shown here
//! (apptest::windowTestSkipReason), or fails it with the reason when apptest::onCi().
#define APPTEST_REQUIRE_WINDOW(needs)                                                              \
    do                                                                                             \
    {                                                                                              \
        if (const QString why_ = apptest::windowTestSkipReason(needs); !why_.isEmpty())            \
        {                                                                                          \
            if (apptest::onCi())                                                                   \
                QFAIL(qPrintable(QStringLiteral("CI=true, so the window tests must run, but ") +   \
                                 why_));                                                           \
            QSKIP(qPrintable(why_));                                                               \
        }                                                                                          \
    } while (false)
