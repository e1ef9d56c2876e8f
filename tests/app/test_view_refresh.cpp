// How the 3D view draws so that it keeps up with the hand (ViewRefresh, HairScene's levels), in
// the real main window under Xvfb (xcb, llvmpipe) on the smooth demo style in preview: while the
// camera or a handle moves, the hair of every wisp but the edited one is drawn at a level of
// about the point budget and the edited wisp in full; at rest the full detail is drawn over
// several frames, and the picture they make is the one a single frame draws; an interaction
// cancels what is left; the budget follows the frame time; the handle, the selected point and
// the arrows are drawn over the hair, and key strands are not buried in their own hair.
//
// The slots run in order on one window. Without a display the suite skips (initTestCase says why).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

#include <QAction>
#include <QElapsedTimer>
#include <QApplication>
#include <QSignalSpy>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QVTKOpenGLNativeWidget.h>
#include <QtTest>

#include <vtkActor.h>
#include <vtkCoordinate.h>
#include <vtkPolyData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include "HairScene.h"
#include "HairView.h"
#include "MainWindow.h"
#include "StyleSession.h"
#include "ViewRefresh.h"
#include "window_fixtures.h"

namespace {

constexpr std::uint32_t kWisp = 120;

//! The render window's colour buffer as it is now (no new frame), RGB rows bottom up.
std::vector<unsigned char> readPixels(vtkRenderWindow* window)
{
    const int* size = window->GetSize();
    vtkNew<vtkUnsignedCharArray> data;
    window->GetPixelData(0, 0, size[0] - 1, size[1] - 1, 0, data, 0);
    const auto* p = data->GetPointer(0);
    return {p, p + data->GetNumberOfValues()};
}

//! Writes a colour buffer (as readPixels returns it) as a PNG, top row first.
void savePixels(const std::vector<unsigned char>& pixels, vtkRenderWindow* window,
                const QString& name)
{
    const int* size = window->GetSize();
    QImage image(size[0], size[1], QImage::Format_RGB888);
    for (int y = 0; y < size[1]; ++y)
        std::memcpy(image.scanLine(size[1] - 1 - y),
                    &pixels[3 * static_cast<std::size_t>(y) * size[0]],
                    3 * static_cast<std::size_t>(size[0]));
    image.save(QDir(QCoreApplication::applicationDirPath()).filePath(name + ".png"));
}

struct Difference
{
    double meanAbs{0.0};
    double offFraction{0.0}; //!< pixels off by more than 40 in some channel
};

Difference compare(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b)
{
    Difference d;
    if (a.size() != b.size() || a.empty())
        return {255.0, 1.0};
    double sum = 0.0;
    std::size_t off = 0;
    for (std::size_t i = 0; i < a.size(); i += 3)
    {
        int worst = 0;
        for (int c = 0; c < 3; ++c)
        {
            const int diff = std::abs(int(a[i + c]) - int(b[i + c]));
            sum += diff;
            worst = std::max(worst, diff);
        }
        off += worst > 40 ? 1 : 0;
    }
    d.meanAbs = sum / static_cast<double>(a.size());
    d.offFraction = static_cast<double>(off) / static_cast<double>(a.size() / 3);
    return d;
}

//! Pixels within `tolerance` (per channel, of 255) of `rgb` in a colour buffer.
std::size_t countColour(const std::vector<unsigned char>& pixels, const double rgb[3],
                        int tolerance)
{
    std::size_t n = 0;
    for (std::size_t i = 0; i + 2 < pixels.size(); i += 3)
    {
        bool same = true;
        for (int c = 0; c < 3 && same; ++c)
            same = std::abs(int(pixels[i + c]) - int(std::lround(rgb[c] * 255.0))) <= tolerance;
        n += same ? 1 : 0;
    }
    return n;
}

} // namespace

class TestViewRefresh : public QObject
{
    Q_OBJECT

    HairView* view() const { return window_->view(); }
    vtkRenderWindow* renderWindow() const { return view()->vtkWidget()->renderWindow(); }
    ViewRefresh* refresh() const { return view()->refresh(); }
    HairScene* scene() const { return view()->scene(); }

    std::unique_ptr<QTemporaryDir> tmp_;
    std::unique_ptr<StyleSession> session_;
    std::unique_ptr<MainWindow> window_;
    apptest::DialogCloser dialogCloser_;

private slots:
    void initTestCase()
    {
        APPTEST_REQUIRE_WINDOW("the VTK view needs");
        tmp_ = std::make_unique<QTemporaryDir>();
        QVERIFY(tmp_->isValid());
        apptest::isolateSettings(*tmp_, "test_view_refresh");
        dialogCloser_.start(100);

        session_ = std::make_unique<StyleSession>();
        session_->openStyle(StyleSession::defaultStylePath());
        QVERIFY(session_->wisp(kWisp));
        window_ = std::make_unique<MainWindow>(session_.get());
        window_->resize(1000, 760);
        window_->action("actionPreview")->setChecked(true); // 10% drawn, as on llvmpipe
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        QTRY_VERIFY(renderWindow()->GetSize()[0] > 100);
        // A small budget, so that the levels and the groups below have work to do.
        refresh()->setFixedBudget(20000);
        view()->finishDrawing();
    }

    void cleanup()
    {
        QVERIFY2(dialogCloser_.texts.isEmpty(), qPrintable(dialogCloser_.texts.join("\n")));
    }

    void cleanupTestCase()
    {
        window_.reset();
        session_.reset();
    }

    void interactiveLevelDrawsAboutTheBudgetAndTheEditedWispInFull()
    {
        view()->selectWisp(kWisp);
        view()->setInteracting(true);
        QVERIFY(refresh()->isInteracting());
        view()->render();
        const auto lod =
            static_cast<std::size_t>(scene()->interactiveHairData()->GetNumberOfPoints());
        // Each wisp keeps the ceiling of its share of strands and each strand its tip: at most
        // one strand (17 points at every second point of 33) per wisp over the budget.
        const std::size_t wisps = session_->document().wisps.size();
        qInfo("interactive level: %zu points for a budget of %zu (%zu wisps)", lod,
              scene()->interactivePointBudget(), wisps);
        QVERIFY(lod > 0);
        QVERIFY2(lod <= scene()->interactivePointBudget() + 17 * wisps,
                 qPrintable(QString::number(lod)));
        QVERIFY(lod >= scene()->interactivePointBudget() / 2);
        // The edited wisp in full: its strands at the display fraction, every point.
        const hair::HairStrands& mine = session_->strands(kWisp);
        const std::size_t minePoints = scene()->drawnHairPoints() - lod;
        const auto shown = static_cast<std::size_t>(
            std::ceil(static_cast<double>(mine.strand_count()) * view()->displayFraction()));
        std::size_t expected = 0;
        for (std::size_t s = 0; s < shown; ++s)
            expected += mine.strand_size(s);
        QCOMPARE(minePoints, expected);
        view()->setInteracting(false);
        QTRY_VERIFY(!refresh()->isRefining());
    }

    void fullDetailOverSeveralFramesIsTheSingleFramePicture()
    {
        view()->selectWisp(std::nullopt);
        view()->finishDrawing();
        QSignalSpy drawn(refresh(), &ViewRefresh::fullDetailDrawn);
        const std::size_t before = refresh()->framesDrawn();
        view()->render();
        QVERIFY2(refresh()->isRefining(),
                 "the preview's 311,000 points fit in one 30,000-point group?");
        QTRY_COMPARE(drawn.count(), 1);
        const std::size_t frames = refresh()->framesDrawn() - before;
        qInfo("full detail drawn in %zu frames, %.0f ms", frames, drawn.front().front().toDouble());
        QVERIFY(frames >= 5);
        const std::vector<unsigned char> refined = readPixels(renderWindow());
        view()->finishDrawing(); // everything in one frame
        const std::vector<unsigned char> single = readPixels(renderWindow());
        const Difference d = compare(refined, single);
        qInfo("refined vs single frame: mean abs diff %.3f, %.3f%% pixels off", d.meanAbs,
              100.0 * d.offFraction);
        if (!(d.meanAbs < 1.0 && d.offFraction < 0.005))
        {
            savePixels(refined, renderWindow(), "view_refresh_refined");
            savePixels(single, renderWindow(), "view_refresh_single");
        }
        QVERIFY2(d.meanAbs < 1.0 && d.offFraction < 0.005,
                 qPrintable(QString("the groups' picture differs: mean %1, %2% off")
                                .arg(d.meanAbs)
                                .arg(100.0 * d.offFraction)));
    }

    void anInteractionCancelsTheRefinement()
    {
        view()->render();
        QVERIFY(refresh()->isRefining());
        view()->setInteracting(true);
        QVERIFY(!refresh()->isRefining());
        view()->setInteracting(false);
        QVERIFY(refresh()->isRefining()); // at rest again: the full detail starts over
        QTRY_VERIFY(!refresh()->isRefining());
    }

    void aNewSeedDrawsOneFrameNotOneAWisp()
    {
        // Every wisp's strands change (394 signals): the view draws once the change is handled,
        // the first frame of the full detail, instead of one frame each inside the change.
        view()->finishDrawing();
        const std::size_t before = refresh()->framesDrawn();
        QElapsedTimer t;
        t.start();
        QVERIFY(session_->setStyleSeed(session_->document().seed + 1));
        const double changeMs = static_cast<double>(t.nsecsElapsed()) / 1e6;
        QCOMPARE(refresh()->framesDrawn(), before); // nothing drawn inside the change
        QTRY_VERIFY(refresh()->framesDrawn() > before);
        qInfo("new seed: %.0f ms for the change, then %zu frame(s) at once", changeMs,
              refresh()->framesDrawn() - before);
        QVERIFY(refresh()->framesDrawn() - before <= 2);
        QTRY_VERIFY(!refresh()->isRefining());
    }

    void aFrameDuringTheRefinementContinuesIt()
    {
        // A frame asked for while the groups are being drawn (a dock, a progress report) draws
        // what is drawn so far and leaves the rest to go on; a change of the hair starts again.
        view()->render();
        const std::size_t groups = refresh()->pendingGroups();
        QVERIFY(groups >= 3);
        QTRY_VERIFY(refresh()->pendingGroups() < groups);
        const std::size_t left = refresh()->pendingGroups();
        view()->render();
        QCOMPARE(refresh()->pendingGroups(), left);
        hair::DistributionParams p = session_->wisp(kWisp)->params;
        p.density *= 1.1;
        QVERIFY(session_->setParams(kWisp, p));
        view()->render();
        QVERIFY(refresh()->pendingGroups() > left); // started again: all groups but the first
        QTRY_VERIFY(!refresh()->isRefining());
    }

    void budgetFollowsTheFrameTime()
    {
        // Twice the target: half the points; within [0.7, 1.05] x target: unchanged; fast
        // frames: at most 1.5 times more a frame.
        QCOMPARE(ViewRefresh::nextBudget(40000, 2.0 * ViewRefresh::targetFrameMs),
                 std::size_t{20000});
        QCOMPARE(ViewRefresh::nextBudget(40000, 10.0 * ViewRefresh::targetFrameMs),
                 std::size_t{20000});
        QCOMPARE(ViewRefresh::nextBudget(40000, 0.9 * ViewRefresh::targetFrameMs),
                 std::size_t{40000});
        QCOMPARE(ViewRefresh::nextBudget(40000, 0.5 * ViewRefresh::targetFrameMs),
                 std::size_t{60000});
        QCOMPARE(ViewRefresh::nextBudget(40000, 0.8 * ViewRefresh::targetFrameMs),
                 std::size_t{40000});
        // With 20 ms of each frame outside the drawing, the drawing aims at the 20 left: a 30 ms
        // one is over it by half.
        QCOMPARE(ViewRefresh::nextBudget(40000, 30.0, 20.0), std::size_t{26666});
    }

    void selectedPointAndArrowsAreDrawnOverTheHair()
    {
        // A control point half way along wisp 120's key strand, inside its hair, in full.
        window_->action("actionPreview")->setChecked(false);
        view()->selectWisp(kWisp);
        const std::size_t middle = session_->wisp(kWisp)->control_points.size() / 2;
        view()->selectControlPoint(middle);
        view()->frameSelection();
        view()->finishDrawing();
        const std::vector<unsigned char> pixels = readPixels(renderWindow());
        // The selected point's square (12 px, yellow) around its projection.
        const glm::dvec3 p = session_->wisp(kWisp)->control_points[middle].position;
        vtkNew<vtkCoordinate> c;
        c->SetCoordinateSystemToWorld();
        c->SetValue(p.x, p.y, p.z);
        const int* d = c->GetComputedDisplayValue(view()->renderer());
        const int width = renderWindow()->GetSize()[0];
        const auto at = [&](int x, int y) {
            return &pixels[3 * (static_cast<std::size_t>(y) * width + x)];
        };
        int yellow = 0;
        for (int dy = -3; dy <= 3; ++dy)
            for (int dx = -3; dx <= 3; ++dx)
            {
                const unsigned char* px = at(d[0] + dx, d[1] + dy);
                yellow += (px[0] > 220 && px[1] > 180 && px[2] < 90) ? 1 : 0;
            }
        // The arrows start at the point and cover part of its square.
        qInfo("selected point at display (%d, %d): %d of 49 pixels yellow", d[0], d[1], yellow);
        if (yellow < 20)
            savePixels(pixels, renderWindow(), "view_refresh_selected_point");
        QVERIFY2(yellow >= 20, qPrintable(QString("%1 of 49 yellow").arg(yellow)));
    }

    void keyStrandsAreNotBuriedInTheirHair()
    {
        // Every wisp's key strand in its colour (blue, the selected one red) with all strands
        // drawn: most of the key strand pixels that show without the hair show with it.
        view()->selectWisp(std::nullopt);
        view()->resetCamera();
        const double keyBlue[3] = {0.3, 0.5, 1.0};
        window_->action("actionShowHair")->setChecked(false);
        view()->finishDrawing();
        const std::size_t bare = countColour(readPixels(renderWindow()), keyBlue, 12);
        window_->action("actionShowHair")->setChecked(true);
        view()->finishDrawing();
        const std::size_t withHair = countColour(readPixels(renderWindow()), keyBlue, 12);
        qInfo("key strand pixels: %zu without the hair, %zu with all of it", bare, withHair);
        QVERIFY(bare > 500);
        QVERIFY2(withHair >= bare / 2,
                 qPrintable(QString("%1 of %2 key strand pixels left").arg(withHair).arg(bare)));
        window_->action("actionPreview")->setChecked(true);
    }
};

int main(int argc, char** argv)
{
    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    if (!apptest::haveDisplay())
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    TestViewRefresh test;
    return QTest::qExec(&test, argc, argv);
}

#include "test_view_refresh.moc"
