// Frame rates of the real window (issue 12), a timed command under an X server:
//
//   xvfb-run -a -s "-screen 0 1280x1024x24" build/release/benchmarks/bench_view [--style S]
//       [--full] [--no-lod] [--frames N]
//
// Opens the main window at 1280x960 on the smooth demo style (94,446 strands; as the application
// does on software OpenGL, in preview: 10% of them drawn, all generated; --full draws all) and
// drives it with the mouse through Qt (QTest events on the VTK widget, the path a hand takes):
//  - orbit: a left-button drag across the view, N mouse moves, the camera turning at each;
//  - drag: wisp 120's last control point dragged along its active arrow by its handle, N moves;
//  - after each release, the time until the full detail is on screen (ViewRefresh's signal).
// Each move's time is from the event to its frame finished (GL work included) and Qt's paint
// done. It prints the median and the 90th percentile of the frame times, frames/s (1 / median),
// and the interactive point budget the level of detail settled on. --no-lod pins the budget at
// "everything" (the drawing as before the level of detail), for the ratio.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <QAction>
#include <QApplication>
#include <QCommandLineParser>
#include <QElapsedTimer>
#include <QSettings>
#include <QStandardPaths>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QVTKOpenGLNativeWidget.h>
#include <QtTest>

#include <vtkCoordinate.h>
#include <vtkPointHandleRepresentation3D.h>
#include <vtkRenderer.h>

#include "HairScene.h"
#include "HairView.h"
#include "MainWindow.h"
#include "StyleSession.h"
#include "ViewRefresh.h"

namespace {

struct Figures
{
    double medianMs{0.0}, p90Ms{0.0};
    double settleMs{-1.0};
};

double percentile(std::vector<double> v, double q)
{
    if (v.empty())
        return 0.0;
    std::sort(v.begin(), v.end());
    const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
    return v[std::min(i, v.size() - 1)];
}

//! Waits (handling events) for the full detail after a release; its time from the release.
double waitForFullDetail(HairView* view, QElapsedTimer& sinceRelease)
{
    ViewRefresh* refresh = view->refresh();
    QElapsedTimer limit;
    limit.start();
    while ((refresh->isRefining() || refresh->isInteracting()) && limit.elapsed() < 60000)
        QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
    return static_cast<double>(sinceRelease.nsecsElapsed()) / 1e6;
}

//! A drag of the left button from `from` to `to` in `moves` steps on the VTK widget.
Figures dragMouse(HairView* view, QPoint from, QPoint to, int moves)
{
    QWidget* w = view->vtkWidget();
    std::vector<double> frames;
    QTest::mousePress(w, Qt::LeftButton, Qt::NoModifier, from);
    QCoreApplication::processEvents();
    QElapsedTimer t;
    for (int i = 1; i <= moves; ++i)
    {
        const QPoint p = from + (to - from) * i / moves;
        t.start();
        QMouseEvent move(QEvent::MouseMove, p, w->mapToGlobal(p), Qt::NoButton, Qt::LeftButton,
                         Qt::NoModifier);
        const std::size_t before = view->refresh()->framesDrawn();
        QApplication::sendEvent(w, &move);
        const std::size_t afterEvent = view->refresh()->framesDrawn();
        QCoreApplication::processEvents();
        if (std::getenv("HAIR_VIEW_TRACE"))
            std::fprintf(stderr, "move %d: %zu frames in the event, %zu in the paint\n", i,
                         afterEvent - before, view->refresh()->framesDrawn() - afterEvent);
        frames.push_back(static_cast<double>(t.nsecsElapsed()) / 1e6);
    }
    QElapsedTimer sinceRelease;
    sinceRelease.start();
    QTest::mouseRelease(w, Qt::LeftButton, Qt::NoModifier, to);
    Figures f;
    f.settleMs = waitForFullDetail(view, sinceRelease);
    f.medianMs = percentile(frames, 0.5);
    f.p90Ms = percentile(frames, 0.9);
    return f;
}

void print(const char* what, const Figures& f, const HairView* view)
{
    std::printf("%-8s frame median %7.1f ms  p90 %7.1f ms  %6.1f frames/s  full detail %7.0f ms "
                "after release  (budget %zu points)\n",
                what, f.medianMs, f.p90Ms, f.medianMs > 0 ? 1000.0 / f.medianMs : 0.0, f.settleMs,
                view->refresh() ? const_cast<HairView*>(view)->refresh()->lastFramePoints() : 0);
}

} // namespace

int main(int argc, char** argv)
{
    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    QApplication app(argc, argv);
    QTemporaryDir settings;
    QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope,
                       settings.filePath("settings"));
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName("HairStudioBench");
    QCoreApplication::setApplicationName("bench_view");

    QCommandLineParser parser;
    parser.addHelpOption();
    QCommandLineOption styleOption("style", "The style to open (default: the smooth demo style).",
                                   "file");
    QCommandLineOption fullOption("full", "Draw every strand (no preview).");
    QCommandLineOption noLodOption("no-lod", "No interactive level of detail (for the ratio).");
    QCommandLineOption framesOption("frames", "Mouse moves per drag (default 40).", "n", "40");
    QCommandLineOption rounds("rounds", "Orbits and drags each (default 3).", "n", "3");
    QCommandLineOption hideKeysOption("hide-keys", "Key strands hidden (View > Show Key Strands).");
    QCommandLineOption hideHairOption("hide-hair", "Hair hidden (View > Show Hair).");
    QCommandLineOption flatOption("flat", "Per-wisp colours (View > Hair Shading), not lit.");
    parser.addOptions({styleOption, fullOption, noLodOption, framesOption, rounds, hideKeysOption,
                       hideHairOption});
    parser.process(app);
    const int moves = std::max(2, parser.value(framesOption).toInt());

    StyleSession session;
    session.openStyle(parser.isSet(styleOption) ? parser.value(styleOption)
                                                : StyleSession::defaultStylePath());
    MainWindow window(&session);
    window.resize(1280, 960);
    window.action("actionPreview")->setChecked(!parser.isSet(fullOption));
    if (parser.isSet(hideKeysOption))
        window.action("actionShowKeys")->setChecked(false);
    if (parser.isSet(flatOption))
        window.action("actionShadingFlat")->trigger();
    if (parser.isSet(hideHairOption))
        window.action("actionShowHair")->setChecked(false);
    window.show();
    if (!QTest::qWaitForWindowExposed(&window))
    {
        std::fprintf(stderr, "bench_view: the window was not shown (no X server?)\n");
        return 1;
    }
    HairView* view = window.view();
    view->finishDrawing();
    QCoreApplication::processEvents();
    if (parser.isSet(noLodOption))
        view->refresh()->setFixedBudget(std::size_t{1} << 40);

    std::printf("bench_view: %zu strands generated, %s, view %dx%d\n", session.totalStrandCount(),
                parser.isSet(fullOption) ? "all drawn" : "preview (10% drawn)",
                view->vtkWidget()->width(), view->vtkWidget()->height());
    const QSize size = view->vtkWidget()->size();
    const QPoint centre(size.width() / 2, size.height() / 2);
    // A first click off the head, as a hand gives the view its focus.
    QTest::mouseClick(view->vtkWidget(), Qt::LeftButton, Qt::NoModifier, QPoint(5, 5));
    waitForFullDetail(view, *std::make_unique<QElapsedTimer>());
    std::vector<double> orbitMedian, orbitP90, orbitSettle, dragMedian, dragP90, dragSettle;
    for (int round = 0; round < parser.value(rounds).toInt(); ++round)
    {
        // Orbit: a horizontal drag across half the view (the camera turns about 90 degrees).
        const Figures orbit = dragMouse(view, centre - QPoint(size.width() / 4, 0),
                                        centre + QPoint(size.width() / 4, 0), moves);
        print("orbit", orbit, view);
        orbitMedian.push_back(orbit.medianMs);
        orbitP90.push_back(orbit.p90Ms);
        orbitSettle.push_back(orbit.settleMs);
    }
    // Drag: wisp 120's last control point, framed, by its handle along the active arrow.
    const std::uint32_t wisp = session.wisp(120) ? 120 : session.document().wisps.front().id;
    view->selectWisp(wisp);
    view->selectControlPoint(session.wisp(wisp)->control_points.size() - 1);
    view->resetCamera();
    view->finishDrawing();
    QCoreApplication::processEvents();
    for (int round = 0; round < parser.value(rounds).toInt(); ++round)
    {
        double world[3];
        view->handlePosition(world);
        vtkNew<vtkCoordinate> c;
        c->SetCoordinateSystemToWorld();
        c->SetValue(world);
        const int* d = c->GetComputedDisplayValue(view->renderer());
        const double dpr = view->vtkWidget()->devicePixelRatioF();
        const QPoint handle(static_cast<int>(d[0] / dpr),
                            static_cast<int>((size.height() * dpr - 1 - d[1]) / dpr));
        const int sign = round % 2 ? -1 : 1;
        const Figures drag = dragMouse(view, handle, handle + QPoint(0, sign * -60), moves);
        print("drag", drag, view);
        dragMedian.push_back(drag.medianMs);
        dragP90.push_back(drag.p90Ms);
        dragSettle.push_back(drag.settleMs);
    }
    // Preview off and on again: how long the window is held by the switch itself (the strands
    // copied into the view's buffers), then how long until the full detail is on screen.
    view->selectWisp(std::nullopt);
    view->finishDrawing();
    for (const bool preview : {false, true})
    {
        if (preview == window.action("actionPreview")->isChecked())
            continue;
        QElapsedTimer t;
        t.start();
        window.action("actionPreview")->setChecked(preview);
        const double heldMs = static_cast<double>(t.nsecsElapsed()) / 1e6;
        view->refresh()->resetLongestFrame();
        const double drawnMs = waitForFullDetail(view, t);
        std::printf("preview %-3s the switch held the window %.0f ms; full detail on screen after "
                    "%.0f ms (longest frame while drawing it: %.0f ms)\n",
                    preview ? "on:" : "off:", heldMs, drawnMs, view->refresh()->longestFrameMs());
    }
    const auto med = [](const std::vector<double>& v) { return percentile(v, 0.5); };
    std::printf("summary: orbit %.1f frames/s (median frame %.1f ms, p90 %.1f ms), full detail "
                "%.0f ms after release; drag %.1f frames/s (median %.1f ms, p90 %.1f ms), full "
                "detail %.0f ms after release\n",
                1000.0 / med(orbitMedian), med(orbitMedian), med(orbitP90), med(orbitSettle),
                1000.0 / med(dragMedian), med(dragMedian), med(dragP90), med(dragSettle));
    return 0;
}
