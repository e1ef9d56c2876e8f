// The real main window under Xvfb (xcb platform, llvmpipe): triangles selected by mouse clicks
// on the VTK widget, wisps created, control points added and dragged along the active styling
// axis with the handle widget, copy/paste, mirror, delete, undo to the start and redo to the end,
// save and reopen, and screenshots compared against baselines in tests/app/baselines/.
//
// The workflow slots run in order on one window and build on each other. Without a display the
// whole suite skips (initTestCase says why). HAIR_UPDATE_BASELINES=1 rewrites the baselines.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <optional>
#include <set>
#include <vector>

#include <QAction>
#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QImage>
#include <QInputDialog>
#include <QLabel>
#include <QDoubleSpinBox>
#include <QScreen>
#include <QTableWidget>
#include <QMouseEvent>
#include <QProgressDialog>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTimer>
#include <QUndoStack>
#include <QVTKOpenGLNativeWidget.h>
#include <QWindow>
#include <QtTest>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include <vtkActor.h>
#include <vtkActorCollection.h>
#include <vtkCellData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkMapper.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include "HairView.h"
#include "MainWindow.h"
#include "StyleSession.h"
#include "window_fixtures.h"
#include "Autosave.h"
#include "StatisticsDock.h"
#include "WispListDock.h"
#include "WispParamsDock.h"
#include "vtkHairConversions.h"
#include "recovery_fixtures.h"
#include "hair/geometry/mesh.h"
#include "hair/style/style_document.h"
#include "hair/style/style_json.h"
#include "hair/style/styling_frame.h"
#include "vtkHairScalpPicker.h"
#include "vtkHairStylingAxes.h"

namespace {

constexpr int kWindowWidth = 1200;
constexpr int kWindowHeight = 800;
constexpr int kShotWidth = 400;
constexpr int kShotHeight = 300;

using apptest::haveDisplay;

//! Image comparison with a tolerance: the mean absolute difference of each channel and the
//! fraction of pixels where some channel differs by more than `pixelThreshold`.
struct ImageDiff
{
    double meanAbs[3]{0, 0, 0}; //!< per channel, in 0..255
    double badFraction{0};
    QImage diff; //!< |actual - expected| per channel, amplified 4x
};

ImageDiff compareImages(const QImage& actual, const QImage& expected, int pixelThreshold)
{
    ImageDiff r;
    const QImage a = actual.convertToFormat(QImage::Format_RGB888);
    const QImage e = expected.convertToFormat(QImage::Format_RGB888);
    r.diff = QImage(a.size(), QImage::Format_RGB888);
    double sum[3]{0, 0, 0};
    long bad = 0;
    for (int y = 0; y < a.height(); ++y)
    {
        const uchar* pa = a.constScanLine(y);
        const uchar* pe = e.constScanLine(y);
        uchar* pd = r.diff.scanLine(y);
        for (int x = 0; x < a.width(); ++x)
        {
            int worst = 0;
            for (int c = 0; c < 3; ++c)
            {
                const int d = std::abs(int(pa[3 * x + c]) - int(pe[3 * x + c]));
                sum[c] += d;
                worst = std::max(worst, d);
                pd[3 * x + c] = static_cast<uchar>(std::min(255, 4 * d));
            }
            if (worst > pixelThreshold)
                ++bad;
        }
    }
    const double n = static_cast<double>(a.width()) * a.height();
    for (int c = 0; c < 3; ++c)
        r.meanAbs[c] = sum[c] / n;
    r.badFraction = static_cast<double>(bad) / n;
    return r;
}

//! Signed distance of `p` from the edges of a 2D triangle, positive inside: the smallest one.
double insideMargin(const glm::dvec2& p, const glm::dvec2 v[3])
{
    const auto cross = [](const glm::dvec2& a, const glm::dvec2& b) {
        return a.x * b.y - a.y * b.x;
    };
    const double orientation = cross(v[1] - v[0], v[2] - v[0]) > 0 ? 1.0 : -1.0;
    double margin = 1e300;
    for (int i = 0; i < 3; ++i)
    {
        const glm::dvec2 a = v[i], b = v[(i + 1) % 3];
        const double len = glm::length(b - a);
        if (len <= 0)
            return -1;
        margin = std::min(margin, orientation * cross(b - a, p - a) / len);
    }
    return margin;
}

//! An sRGB byte colour's relative luminance (WCAG 2: linear RGB weighted 0.2126, 0.7152, 0.0722).
double relativeLuminance(const std::array<int, 3>& srgb)
{
    double linear[3];
    for (int c = 0; c < 3; ++c)
    {
        const double v = srgb[static_cast<std::size_t>(c)] / 255.0;
        linear[c] = v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
    }
    return 0.2126 * linear[0] + 0.7152 * linear[1] + 0.0722 * linear[2];
}

//! WCAG 2's contrast ratio of two colours, 1 (the same) to 21 (black on white).
double contrastRatio(const std::array<int, 3>& a, const std::array<int, 3>& b)
{
    const double la = relativeLuminance(a), lb = relativeLuminance(b);
    return (std::max(la, lb) + 0.05) / (std::min(la, lb) + 0.05);
}

//! CIE76 colour difference (Euclidean distance in CIE L*a*b*, D65) of two sRGB byte colours:
//! about 2 is just noticeable, 50 two clearly different colours.
double deltaE76(const std::array<int, 3>& a, const std::array<int, 3>& b)
{
    const auto lab = [](const std::array<int, 3>& srgb) {
        double l[3];
        for (int c = 0; c < 3; ++c)
        {
            const double v = srgb[static_cast<std::size_t>(c)] / 255.0;
            l[c] = v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
        }
        const double x = (0.4124 * l[0] + 0.3576 * l[1] + 0.1805 * l[2]) / 0.95047;
        const double y = 0.2126 * l[0] + 0.7152 * l[1] + 0.0722 * l[2];
        const double z = (0.0193 * l[0] + 0.1192 * l[1] + 0.9505 * l[2]) / 1.08883;
        const auto f = [](double t) {
            return t > 216.0 / 24389.0 ? std::cbrt(t) : (24389.0 / 27.0 * t + 16.0) / 116.0;
        };
        return std::array<double, 3>{116.0 * f(y) - 16.0, 500.0 * (f(x) - f(y)),
                                     200.0 * (f(y) - f(z))};
    };
    const auto p = lab(a), q = lab(b);
    return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                     (p[2] - q[2]) * (p[2] - q[2]));
}

//! Counts the events of one type that reach the objects it filters.
class EventCounter : public QObject
{
public:
    explicit EventCounter(QEvent::Type type) : type_(type) {}
    int count{0};

protected:
    bool eventFilter(QObject*, QEvent* event) override
    {
        if (event->type() == type_)
            ++count;
        return false;
    }

private:
    QEvent::Type type_;
};

} // namespace

class TestMainWindow : public QObject
{
    Q_OBJECT

private:
    HairView* view() const { return window_->view(); }
    QVTKOpenGLNativeWidget* vtkWidget() const { return view()->vtkWidget(); }
    vtkRenderer* renderer() const { return view()->renderer(); }
    const hair::Head& head() const { return session_->head(); }
    QUndoStack* undo() const { return session_->undoStack(); }
    double dpr() const { return vtkWidget()->devicePixelRatioF(); }
    int vtkHeight() const { return vtkWidget()->renderWindow()->GetSize()[1]; }

    //! World to VTK display coordinates (origin bottom-left, pixels).
    glm::dvec2 toDisplay(const glm::dvec3& p) const
    {
        renderer()->SetWorldPoint(p.x, p.y, p.z, 1.0);
        renderer()->WorldToDisplay();
        double d[3];
        renderer()->GetDisplayPoint(d);
        return {d[0], d[1]};
    }
    //! VTK display to Qt widget coordinates of the VTK widget (nearest Qt pixel), and back:
    //! vtk_x = qt_x * dpr, vtk_y = H_vtk - 1 - qt_y * dpr.
    QPoint toQt(const glm::dvec2& d) const
    {
        return {static_cast<int>(std::lround(d.x / dpr())),
                static_cast<int>(std::lround((vtkHeight() - 1 - d.y) / dpr()))};
    }
    glm::dvec2 toVtk(const QPoint& q) const
    {
        return {q.x() * dpr(), vtkHeight() - 1 - q.y() * dpr()};
    }

    //! The head's actor in the view's renderer (its polydata has one cell per head triangle).
    vtkActor* headActor() const
    {
        vtkActorCollection* actors = renderer()->GetActors();
        actors->InitTraversal();
        while (vtkActor* a = actors->GetNextActor())
            if (auto* data = vtkPolyData::SafeDownCast(a->GetMapper() ? a->GetMapper()->GetInput()
                                                                      : nullptr))
                if (static_cast<std::size_t>(data->GetNumberOfPolys()) ==
                        head().mesh().triangle_count() &&
                    static_cast<std::size_t>(data->GetNumberOfCells()) ==
                        head().mesh().triangle_count())
                    return a;
        return nullptr;
    }

    //! The scalp triangle nearest `target` (by centroid) that a click can hit for sure: facing
    //! the camera, the Qt pixel nearest its projected centroid at least 1.5 display pixels inside
    //! its projection, and a scalp picker on the view's head actor returns it at that pixel.
    std::optional<std::pair<std::uint32_t, QPoint>>
    clickableTriangle(const glm::dvec3& target, const std::set<std::uint32_t>& avoid)
    {
        view()->render();
        auto picker = vtkSmartPointer<vtkHairScalpPicker>::New();
        picker->SetHead(&head());
        picker->SetHeadActor(headActor());
        picker->SetRenderer(renderer());
        std::vector<std::uint32_t> order = head().scalp_triangles();
        const auto& mesh = head().mesh();
        std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
            return glm::length(hair::triangle_centroid(mesh, a) - target) <
                   glm::length(hair::triangle_centroid(mesh, b) - target);
        });
        for (std::size_t k = 0; k < std::min<std::size_t>(order.size(), 200); ++k)
        {
            const std::uint32_t t = order[k];
            if (avoid.count(t))
                continue;
            glm::dvec2 v[3];
            for (int i = 0; i < 3; ++i)
                v[i] = toDisplay(mesh.positions[mesh.triangles[t][static_cast<std::size_t>(i)]]);
            const QPoint q = toQt(toDisplay(hair::triangle_centroid(mesh, t)));
            const glm::dvec2 d = toVtk(q);
            if (insideMargin(d, v) < 1.5)
                continue;
            const auto hit = picker->Pick(d.x, d.y);
            if (hit && hit->triangle == t)
                return std::make_pair(t, q);
        }
        return std::nullopt;
    }

    void click(const QPoint& q, Qt::KeyboardModifiers modifiers = Qt::NoModifier)
    {
        QTest::mouseClick(vtkWidget(), Qt::LeftButton, modifiers, q);
    }

    //! A mouse move with the left button held (QTest::mouseMove on a QWidget moves the cursor
    //! instead of sending an event with buttons).
    void dragMove(const QPoint& q, Qt::KeyboardModifiers modifiers = Qt::NoModifier)
    {
        QMouseEvent move(QEvent::MouseMove, QPointF(q), QPointF(vtkWidget()->mapToGlobal(q)),
                         Qt::NoButton, Qt::LeftButton, modifiers);
        QApplication::sendEvent(vtkWidget(), &move);
    }

    std::uint32_t head_scalp(std::size_t i) const { return head().scalp_triangles()[i]; }

    QAction* action(const char* name) const
    {
        QAction* a = window_->action(QString::fromLatin1(name));
        if (!a)
            qFatal("no action %s", name);
        return a;
    }

    //! Drags the handle of the selected control point `pixels` display pixels along the screen
    //! image of `axis`; returns the control point's displacement.
    glm::dvec3 dragSelectedPoint(std::uint32_t wisp, std::size_t index, const glm::dvec3& axis,
                                 double pixels)
    {
        view()->render();
        const glm::dvec3 start = session_->wisp(wisp)->control_points[index].position;
        const glm::dvec2 a = toDisplay(start);
        const glm::dvec2 screenDir = glm::normalize(toDisplay(start + axis) - a);
        const QPoint pressAt = toQt(a);
        QTest::mousePress(vtkWidget(), Qt::LeftButton, Qt::NoModifier, pressAt);
        constexpr int steps = 6;
        QPoint last = pressAt;
        for (int s = 1; s <= steps; ++s)
        {
            last = toQt(a + screenDir * (pixels * s / steps));
            dragMove(last);
        }
        QTest::mouseRelease(vtkWidget(), Qt::LeftButton, Qt::NoModifier, last);
        return session_->wisp(wisp)->control_points[index].position - start;
    }

    //! Compares a grab of the view with a baseline (or writes it under HAIR_UPDATE_BASELINES=1).
    void checkScreenshot(const QString& name)
    {
        QImage shot = view()->grabImage().convertToFormat(QImage::Format_RGB888);
        QCOMPARE(shot.size(), QSize(kShotWidth, kShotHeight));
        const QString baseline =
            QDir(QStringLiteral(HAIR_APP_BASELINE_DIR)).filePath(name + ".png");
        if (qEnvironmentVariableIntValue("HAIR_UPDATE_BASELINES") == 1)
        {
            QDir().mkpath(QFileInfo(baseline).absolutePath());
            QVERIFY2(shot.save(baseline), qPrintable(baseline));
            qInfo("wrote baseline %s", qPrintable(baseline));
            return;
        }
        const QString outDir = QCoreApplication::applicationDirPath();
        const QString actualPath = QDir(outDir).filePath(name + "_actual.png");
        const QString diffPath = QDir(outDir).filePath(name + "_diff.png");
        QFile::remove(actualPath); // images of an earlier failure
        QFile::remove(diffPath);
        const QImage expected(baseline);
        if (expected.isNull() || expected.size() != shot.size())
        {
            shot.save(actualPath);
            QFAIL(qPrintable(QString("baseline %1 missing or of another size; actual image: %2 "
                                     "(HAIR_UPDATE_BASELINES=1 writes the baseline)")
                                 .arg(baseline, actualPath)));
        }
        const ImageDiff d = compareImages(shot, expected, 40);
        const double worstMean = std::max({d.meanAbs[0], d.meanAbs[1], d.meanAbs[2]});
        qInfo("%s: mean abs diff per channel %.3f %.3f %.3f (of 255), %.3f%% pixels off by > 40",
              qPrintable(name), d.meanAbs[0], d.meanAbs[1], d.meanAbs[2], 100.0 * d.badFraction);
        if (worstMean >= 6.0 || d.badFraction >= 0.02)
        {
            shot.save(actualPath);
            d.diff.save(diffPath);
            QFAIL(qPrintable(QString("%1 differs from %2: mean abs diff %3/255, %4% pixels off; "
                                     "actual image: %5, diff image: %6")
                                 .arg(name, baseline)
                                 .arg(worstMean, 0, 'f', 2)
                                 .arg(100.0 * d.badFraction, 0, 'f', 2)
                                 .arg(actualPath, diffPath)));
        }
    }

    //! Fixes the view at the screenshot size and lets the window lay out and repaint.
    void setShotSize()
    {
        view()->setFixedSize(kShotWidth, kShotHeight);
        QTRY_COMPARE(vtkWidget()->renderWindow()->GetSize()[0],
                     static_cast<int>(kShotWidth * dpr()));
        QTest::qWait(50);
    }

    //! A wisp of the open style: the first, else a new one on the scalp.
    std::uint32_t someWisp()
    {
        if (session_->document().wisps.empty())
            session_->createWisp({head_scalp(20), head_scalp(21)});
        return session_->document().wisps.front().id;
    }

    //! The cell colour of head triangle `t` in the view.
    std::array<int, 3> headColour(std::uint32_t t) const
    {
        auto* colours = vtkUnsignedCharArray::SafeDownCast(
            view()->headData()->GetCellData()->GetArray(hairvtk::ColoursArrayName));
        if (!colours)
            qFatal("the head has no colours");
        return {colours->GetTypedComponent(t, 0), colours->GetTypedComponent(t, 1),
                colours->GetTypedComponent(t, 2)};
    }

    std::unique_ptr<QTemporaryDir> tmp_;
    std::unique_ptr<StyleSession> session_;
    std::unique_ptr<MainWindow> window_;
    apptest::DialogCloser dialogCloser_;
    QStringList& dialogs_{dialogCloser_.texts};
    hair::StyleDocument initial_, final_;
    std::uint32_t t1_{0}, t2_{0};
    std::uint32_t wispA_{0}, wispB_{0}, mirrored_{0};
    std::set<std::uint32_t> used_;

private slots:
    void initTestCase()
    {
        APPTEST_REQUIRE_WINDOW("the VTK view needs");
        // Settings (window layout, recent files) go to a folder of the test's own.
        tmp_ = std::make_unique<QTemporaryDir>();
        QVERIFY(tmp_->isValid());
        apptest::isolateSettings(*tmp_, "test_main_window");

        dialogCloser_.start(100);

        session_ = std::make_unique<StyleSession>();
        session_->newStyle(StyleSession::loadDefaultHead());
        initial_ = session_->document();
        window_ = std::make_unique<MainWindow>(session_.get());
        window_->resize(kWindowWidth, kWindowHeight);
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        QTRY_VERIFY(vtkWidget()->renderWindow()->GetSize()[0] > 100);
        QVERIFY(headActor() != nullptr);
        view()->setCameraView(HairView::CameraView::Top);
    }

    void cleanup() { QVERIFY2(dialogs_.isEmpty(), qPrintable(dialogs_.join("\n"))); }

    void cleanupTestCase()
    {
        window_.reset();
        session_.reset();
    }

    void clicksSelectAddAndRemoveTriangles()
    {
        // Two triangles on the right of the crown (x > 0, so the mirror lands elsewhere).
        const auto first = clickableTriangle({3.0, 12.0, 1.0}, used_);
        QVERIFY(first);
        used_.insert(first->first);
        const auto second = clickableTriangle({3.5, 12.0, -1.0}, used_);
        QVERIFY(second);
        used_.insert(second->first);
        t1_ = first->first;
        t2_ = second->first;
        qInfo("triangles %u at Qt (%d, %d) and %u at Qt (%d, %d), view %d x %d, dpr %.1f", t1_,
              first->second.x(), first->second.y(), t2_, second->second.x(), second->second.y(),
              vtkWidget()->width(), vtkWidget()->height(), dpr());

        action("actionToolTriangles")->trigger();
        QCOMPARE(view()->tool(), HairView::Tool::SelectTriangles);
        click(first->second);
        QCOMPARE(view()->selectedTriangles(), std::vector<std::uint32_t>{t1_});
        click(second->second, Qt::ShiftModifier);
        QCOMPARE(view()->selectedTriangles(), (std::vector<std::uint32_t>{t1_, t2_}));
        click(first->second, Qt::ControlModifier);
        QCOMPARE(view()->selectedTriangles(), std::vector<std::uint32_t>{t2_});
        // Clicking off the head changes nothing.
        click(QPoint(5, 5));
        QCOMPARE(view()->selectedTriangles(), std::vector<std::uint32_t>{t2_});
        // Shift adds the first again, after the second: the second now roots the wisp.
        click(first->second, Qt::ShiftModifier);
        QCOMPARE(view()->selectedTriangles(), (std::vector<std::uint32_t>{t2_, t1_}));
        QVERIFY(undo()->count() == 0); // selection is view state, not an edit
    }

    void altDragPaintsWithTheBrushAndCtrlAltDragErases()
    {
        // On the left of the crown, away from the two clicked triangles.
        const std::vector<std::uint32_t> before = view()->selectedTriangles();
        const auto start = clickableTriangle({-3.0, 12.0, 1.5}, used_);
        const auto end = clickableTriangle({-3.0, 12.0, -1.5}, used_);
        QVERIFY(start && end);
        QCOMPARE(view()->brushRadius(), 1.0);
        QTest::mousePress(vtkWidget(), Qt::LeftButton, Qt::AltModifier, start->second);
        constexpr int steps = 8;
        for (int s = 1; s <= steps; ++s)
            dragMove(start->second + (end->second - start->second) * s / steps, Qt::AltModifier);
        QTest::mouseRelease(vtkWidget(), Qt::LeftButton, Qt::AltModifier, end->second);

        const std::vector<std::uint32_t> painted = view()->selectedTriangles();
        const std::set<std::uint32_t> unique(painted.begin(), painted.end());
        QCOMPARE(unique.size(), painted.size());                            // each triangle once
        QVERIFY(std::equal(before.begin(), before.end(), painted.begin())); // added after
        QVERIFY(unique.count(start->first) && unique.count(end->first));
        const std::vector<std::uint32_t>& scalp = head().scalp_triangles();
        for (std::uint32_t t : painted)
            QVERIFY2(std::binary_search(scalp.begin(), scalp.end(), t),
                     qPrintable(QString("triangle %1 is not on the scalp").arg(t)));
        // A 1 cm brush along a 3 cm stroke covers several square centimetres of ~0.1 cm^2
        // triangles; the selection gained no edit.
        const std::size_t gained = painted.size() - before.size();
        qInfo("brush stroke painted %zu triangles", gained);
        QVERIFY2(gained >= 20, qPrintable(QString("only %1 triangles painted").arg(gained)));
        QCOMPARE(undo()->count(), 0);

        // The same stroke with Ctrl erases exactly what it painted.
        const Qt::KeyboardModifiers erase = Qt::AltModifier | Qt::ControlModifier;
        QTest::mousePress(vtkWidget(), Qt::LeftButton, erase, start->second);
        for (int s = 1; s <= steps; ++s)
            dragMove(start->second + (end->second - start->second) * s / steps, erase);
        QTest::mouseRelease(vtkWidget(), Qt::LeftButton, erase, end->second);
        QCOMPARE(view()->selectedTriangles(), before);
    }

    void createWispRootsItAtTheFirstSelectedTriangle()
    {
        QVERIFY(action("actionCreateWisp")->isEnabled());
        action("actionCreateWisp")->trigger();
        const auto& wisps = session_->document().wisps;
        QCOMPARE(wisps.size(), std::size_t{1});
        wispA_ = wisps[0].id;
        QCOMPARE(wisps[0].triangles, (std::vector<std::uint32_t>{t2_, t1_}));
        const glm::dvec3 root = wisps[0].control_points[0].position;
        QVERIFY(glm::length(root - hair::triangle_centroid(head().mesh(), t2_)) < 1e-12);
        QVERIFY(session_->strands(wispA_).strand_count() > 0);
        QCOMPARE(view()->selectedWisp(), std::optional<std::uint32_t>(wispA_));
        QVERIFY(view()->selectedTriangles().empty());
        QCOMPARE(view()->tool(), HairView::Tool::EditKeyStrand);
        QCOMPARE(undo()->undoText(), QString("Create Wisp"));
        QVERIFY(window_->isWindowModified());
    }

    void addControlPointTwice()
    {
        const std::size_t before = session_->wisp(wispA_)->control_points.size();
        const int steps = undo()->count();
        action("actionAddControlPoint")->trigger();
        action("actionAddControlPoint")->trigger();
        QCOMPARE(session_->wisp(wispA_)->control_points.size(), before + 2);
        QCOMPARE(undo()->count(), steps + 2);
        QCOMPARE(undo()->undoText(), QString("Add Control Point"));
        QCOMPARE(action("actionUndo")->text(), QString("&Undo Add Control Point"));
        QCOMPARE(view()->selectedControlPoint(), std::optional<std::size_t>(before + 1));
    }

    void dragMovesTheTipAlongTheActiveAxisInOneUndoStep()
    {
        view()->setCameraView(HairView::CameraView::Side);
        const hair::Wisp* w = session_->wisp(wispA_);
        const std::size_t tip = w->control_points.size() - 1;
        view()->selectWisp(wispA_);
        view()->selectControlPoint(tip);
        QCOMPARE(view()->selectedControlPoint(), std::optional<std::size_t>(tip));

        // The non-tangent axis whose screen image is longest (the tangent of a straight key
        // strand grown along the normal may point at the viewer).
        const hair::StylingFrame frame = hair::styling_frame(*w, head(), tip);
        hair::StylingAxis axis = hair::StylingAxis::Normal;
        double best = 0;
        view()->render();
        for (hair::StylingAxis a : {hair::StylingAxis::Normal, hair::StylingAxis::Cross})
        {
            const glm::dvec3 p = w->control_points[tip].position;
            const double len = glm::length(toDisplay(p + frame.axis(a)) - toDisplay(p));
            if (len > best)
            {
                best = len;
                axis = a;
            }
        }
        QVERIFY2(best > 10, "the axes are too short on screen to drag along");
        view()->setActiveAxis(axis);
        QCOMPARE(view()->activeAxis(), axis);
        const glm::dvec3 dir = frame.axis(axis);

        const int steps = undo()->count();
        const glm::dvec3 d = dragSelectedPoint(wispA_, tip, dir, 40.0);
        const double moved = glm::length(d);
        const double offAxis = glm::length(d - glm::dot(d, dir) * dir);
        qInfo("drag along %s: moved %.6g cm (%.1f px/cm), off-axis %.3g (relative %.3g)",
              axis == hair::StylingAxis::Normal ? "normal" : "cross", moved, best, offAxis,
              offAxis / moved);
        QVERIFY2(moved > 20.0 / best, qPrintable(QString("moved only %1").arg(moved)));
        QVERIFY2(offAxis <= 1e-9 * moved,
                 qPrintable(QString("off-axis %1 of %2").arg(offAxis).arg(moved)));
        QVERIFY(glm::dot(d, dir) > 0); // towards where the mouse went
        QCOMPARE(undo()->count(), steps + 1);
        QCOMPARE(undo()->undoText(), QString("Move Control Point"));
        // The full hair is back after the drag's preview.
        QVERIFY(!session_->isPreviewing());

        // A second drag of the same point is a step of its own.
        const hair::StylingFrame frame2 = hair::styling_frame(*session_->wisp(wispA_), head(), tip);
        const glm::dvec3 dir2 = frame2.axis(axis);
        const glm::dvec3 d2 = dragSelectedPoint(wispA_, tip, -dir2, 20.0);
        const double offAxis2 = glm::length(d2 - glm::dot(d2, dir2) * dir2);
        QVERIFY(glm::length(d2) > 0);
        QVERIFY2(offAxis2 <= 1e-9 * glm::length(d2),
                 qPrintable(QString("off-axis %1").arg(offAxis2)));
        QCOMPARE(undo()->count(), steps + 2);
        QCOMPARE(undo()->undoText(), QString("Move Control Point"));
        view()->setCameraView(HairView::CameraView::Top);
    }

    //! The Qt position of a point `fraction` of the way along an arrow of the selected point.
    QPoint onArrow(hair::StylingAxis axis, double fraction)
    {
        vtkHairStylingAxes* axes = view()->stylingAxes();
        double o[3];
        axes->GetOrigin(o);
        return toQt(toDisplay(glm::dvec3(o[0], o[1], o[2]) +
                              fraction * axes->GetLength() * axes->GetFrame().axis(axis)));
    }

    //! The screen angle (radians, counter-clockwise) of an arrow of the selected point.
    double screenAngle(hair::StylingAxis axis)
    {
        vtkHairStylingAxes* axes = view()->stylingAxes();
        double o[3];
        axes->GetOrigin(o);
        const glm::dvec3 origin(o[0], o[1], o[2]);
        const glm::dvec2 d =
            toDisplay(origin + axes->GetLength() * axes->GetFrame().axis(axis)) - toDisplay(origin);
        return std::atan2(d.y, d.x);
    }

    //! Looks at the selected control point along the diagonal of its styling frame, zoomed in
    //! as a user does to work on a point: the three arrows fan out 120 degrees apart on screen
    //! and reach well past the handle's 14-pixel hot spot.
    void closeUpOnSelectedPoint(std::optional<hair::StylingAxis> along = std::nullopt)
    {
        view()->render();
        vtkHairStylingAxes* axes = view()->stylingAxes();
        double o[3];
        axes->GetOrigin(o);
        const hair::StylingFrame& f = axes->GetFrame();
        // Or, with `along`, straight down that arrow (the other two then lie in the screen plane).
        const glm::dvec3 sight =
            along ? f.axis(*along) : glm::normalize(f.axes[0] + f.axes[1] + f.axes[2]);
        const glm::dvec3 up = f.axes[along && *along == hair::StylingAxis::Normal ? 0 : 1];
        const glm::dvec3 eye = glm::dvec3(o[0], o[1], o[2]) + 12.0 * axes->GetLength() * sight;
        vtkCamera* camera = renderer()->GetActiveCamera();
        camera->SetFocalPoint(o);
        camera->SetPosition(eye.x, eye.y, eye.z);
        camera->SetViewUp(up.x, up.y, up.z);
        camera->SetViewAngle(30.0);
        renderer()->ResetCameraClippingRange();
        view()->render();
    }

    void clickingAYellowArrowMakesItActive()
    {
        const std::size_t tip = session_->wisp(wispA_)->control_points.size() - 1;
        view()->selectWisp(wispA_);
        view()->selectControlPoint(tip);
        view()->setActiveAxis(hair::StylingAxis::Normal);
        closeUpOnSelectedPoint();
        const int steps = undo()->count();
        // Each yellow arrow whose screen image is long enough to aim at, clicked two thirds out.
        int clicked = 0;
        for (hair::StylingAxis axis : {hair::StylingAxis::Cross, hair::StylingAxis::Tangent})
        {
            const QPoint at = onArrow(axis, 0.66);
            const QPoint origin = onArrow(axis, 0.0);
            if ((at - origin).manhattanLength() < 30)
                continue; // seen end-on
            QVERIFY(view()->activeAxis() != axis);
            int activated = 0;
            const auto counter =
                connect(view(), &HairView::activeAxisChanged, this, [&] { ++activated; });
            click(at);
            disconnect(counter);
            QCOMPARE(int(view()->activeAxis()), int(axis));
            QCOMPARE(activated, 1);
            const auto& red = vtkHairStylingAxes::ActiveColour;
            double c[3];
            view()->stylingAxes()->GetArrowActor(axis)->GetProperty()->GetColor(c);
            QCOMPARE(glm::dvec3(c[0], c[1], c[2]), glm::dvec3(red[0], red[1], red[2]));
            ++clicked;
        }
        QVERIFY2(clicked >= 1, "no yellow arrow was long enough on screen to click");
        QCOMPARE(undo()->count(), steps); // choosing an arrow is not an edit
        QCOMPARE(view()->selectedControlPoint(), std::optional<std::size_t>(tip));
    }

    void draggingTheRedArrowTurnsItInOneUndoStep()
    {
        const std::size_t tip = session_->wisp(wispA_)->control_points.size() - 1;
        QCOMPARE(view()->selectedControlPoint(), std::optional<std::size_t>(tip));
        // Looking down the tangent, the red normal arrow turns about it, in the screen plane.
        const hair::StylingAxis red = hair::StylingAxis::Normal;
        view()->setActiveAxis(red);
        closeUpOnSelectedPoint(hair::StylingAxis::Tangent);
        const auto about = view()->stylingAxes()->GetTurnAxis();
        QCOMPARE(int(about.value_or(red)), int(hair::StylingAxis::Tangent));
        const hair::StyleDocument start = session_->document();
        const glm::dvec3 position = session_->wisp(wispA_)->control_points[tip].position;
        const glm::dvec3 aboutBefore = view()->stylingAxes()->GetFrame().axis(*about);
        const double angleBefore = screenAngle(red);
        const int steps = undo()->count();

        // Press on the red arrow, sweep 40 degrees counter-clockwise around its origin on screen.
        const QPoint pressAt = onArrow(red, 0.7);
        const glm::dvec2 centre = toVtk(onArrow(red, 0.0));
        const glm::dvec2 arm = toVtk(pressAt) - centre;
        QTest::mousePress(vtkWidget(), Qt::LeftButton, Qt::NoModifier, pressAt);
        constexpr double sweep = 40.0 * M_PI / 180.0;
        QPoint last = pressAt;
        for (int s = 1; s <= 8; ++s)
        {
            const double a = sweep * s / 8;
            const glm::dvec2 r(arm.x * std::cos(a) - arm.y * std::sin(a),
                               arm.x * std::sin(a) + arm.y * std::cos(a));
            last = toQt(centre + r);
            dragMove(last);
        }
        QTest::mouseRelease(vtkWidget(), Qt::LeftButton, Qt::NoModifier, last);

        QCOMPARE(undo()->count(), steps + 1);
        QCOMPARE(undo()->undoText(), QString("Rotate Styling Axes"));
        const hair::Wisp& w = *session_->wisp(wispA_);
        QCOMPARE(w.control_points[tip].position, position); // a turn moves no point
        const hair::StylingFrame f = hair::styling_frame(w, head(), tip);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                QVERIFY(std::abs(glm::dot(f.axes[i], f.axes[j]) - (i == j ? 1.0 : 0.0)) < 1e-12);
        // The turn axis stayed put, and the red arrow followed the mouse on screen by the angle
        // swept (the perspective bends it a little: within 3 degrees).
        QVERIFY(glm::length(f.axis(*about) - aboutBefore) < 1e-9);
        view()->render();
        double turned = screenAngle(red) - angleBefore;
        turned = std::remainder(turned, 2 * M_PI);
        qInfo("red arrow turned %.2f degrees on screen for a %.0f degree sweep",
              turned * 180 / M_PI, sweep * 180 / M_PI);
        QVERIFY2(std::abs(turned - sweep) < 3.0 * M_PI / 180.0,
                 qPrintable(QString("turned %1 degrees").arg(turned * 180 / M_PI)));
        const glm::dquat qStart = start.find_wisp(wispA_)->control_points[tip].frame_rotation;
        const double turnedInFrame =
            2.0 * std::acos(std::min(
                      1.0, std::abs(glm::dot(qStart, w.control_points[tip].frame_rotation))));
        QVERIFY2(
            std::abs(turnedInFrame - sweep) < 3.0 * M_PI / 180.0,
            qPrintable(QString("the frame turned %1 degrees").arg(turnedInFrame * 180 / M_PI)));

        // With Shift the turn snaps to 15 degree steps: 22 degrees of sweep give 15 or 30.
        const glm::dquat q0 = w.control_points[tip].frame_rotation;
        const QPoint press2 = onArrow(red, 0.7);
        const glm::dvec2 centre2 = toVtk(onArrow(red, 0.0));
        const glm::dvec2 arm2 = toVtk(press2) - centre2;
        QTest::mousePress(vtkWidget(), Qt::LeftButton, Qt::NoModifier, press2);
        const double a2 = 22.0 * M_PI / 180.0;
        const QPoint end2 =
            toQt(centre2 + glm::dvec2(arm2.x * std::cos(a2) - arm2.y * std::sin(a2),
                                      arm2.x * std::sin(a2) + arm2.y * std::cos(a2)));
        dragMove(end2, Qt::ShiftModifier);
        QTest::mouseRelease(vtkWidget(), Qt::LeftButton, Qt::ShiftModifier, end2);
        QCOMPARE(undo()->count(), steps + 2);
        const glm::dquat q1 = session_->wisp(wispA_)->control_points[tip].frame_rotation;
        const double step = 2.0 * std::acos(std::min(1.0, std::abs(glm::dot(q0, q1))));
        qInfo("shift-drag turned %.6f degrees", step * 180 / M_PI);
        QVERIFY2(std::abs(step - 15.0 * M_PI / 180.0) < 1e-9 ||
                     std::abs(step - 30.0 * M_PI / 180.0) < 1e-9,
                 qPrintable(QString("turned %1 degrees").arg(step * 180 / M_PI)));

        // Two undo steps give the frame back exactly.
        action("actionUndo")->trigger();
        action("actionUndo")->trigger();
        QVERIFY(session_->document() == start);
        // Redo both: the workflow's end state keeps the turn (undo/redo below covers it).
        action("actionRedo")->trigger();
        action("actionRedo")->trigger();
        view()->setCameraView(HairView::CameraView::Top);
    }

    void frameSelectedClosesInOnTheSelectedPoint()
    {
        const std::size_t tip = session_->wisp(wispA_)->control_points.size() - 1;
        view()->selectWisp(wispA_);
        view()->selectControlPoint(tip);
        view()->setCameraView(HairView::CameraView::Side);
        vtkCamera* camera = renderer()->GetActiveCamera();
        const glm::dvec3 directionBefore(camera->GetDirectionOfProjection()[0],
                                         camera->GetDirectionOfProjection()[1],
                                         camera->GetDirectionOfProjection()[2]);
        const double distanceBefore = camera->GetDistance();
        action("actionFrameSelected")->trigger();
        const glm::dvec3 p = session_->wisp(wispA_)->control_points[tip].position;
        const double* f = camera->GetFocalPoint();
        QVERIFY(glm::length(glm::dvec3(f[0], f[1], f[2]) - p) < 1e-9);
        const double* d = camera->GetDirectionOfProjection();
        QVERIFY(glm::length(glm::dvec3(d[0], d[1], d[2]) - directionBefore) < 1e-9);
        qInfo("frame selected: camera distance %.2f -> %.2f cm", distanceBefore,
              camera->GetDistance());
        QVERIFY(camera->GetDistance() < 0.5 * distanceBefore);
        // The point is in the middle of the view, and its arrows are long on screen.
        const glm::dvec2 at = toDisplay(p);
        const int* size = vtkWidget()->renderWindow()->GetSize();
        QVERIFY(std::abs(at.x - 0.5 * size[0]) < 2.0 && std::abs(at.y - 0.5 * size[1]) < 2.0);
        QVERIFY(
            (onArrow(hair::StylingAxis::Tangent, 1.0) - onArrow(hair::StylingAxis::Tangent, 0.0))
                    .manhattanLength() > 40 ||
            (onArrow(hair::StylingAxis::Normal, 1.0) - onArrow(hair::StylingAxis::Normal, 0.0))
                    .manhattanLength() > 40);
        // Nothing selected: nothing to frame, the camera stays.
        view()->selectWisp(std::nullopt);
        view()->setSelectedTriangles({});
        const double distance = camera->GetDistance();
        QVERIFY(!view()->frameSelection());
        QCOMPARE(camera->GetDistance(), distance);
        view()->selectWisp(wispA_);
        view()->selectControlPoint(tip);
        view()->setCameraView(HairView::CameraView::Top);
    }

    void copyPasteAndMirror()
    {
        QVERIFY(session_->wisp(wispA_));
        view()->setCameraView(HairView::CameraView::Top);
        // A second wisp on two triangles at the back of the crown.
        action("actionToolTriangles")->trigger();
        const auto third = clickableTriangle({2.5, 10.0, -6.0}, used_);
        QVERIFY(third);
        used_.insert(third->first);
        const auto fourth = clickableTriangle({3.5, 10.0, -6.5}, used_);
        QVERIFY(fourth);
        used_.insert(fourth->first);
        click(third->second);
        click(fourth->second, Qt::ShiftModifier);
        QCOMPARE(view()->selectedTriangles(),
                 (std::vector<std::uint32_t>{third->first, fourth->first}));
        action("actionCreateWisp")->trigger();
        QCOMPARE(session_->document().wisps.size(), std::size_t{2});
        wispB_ = session_->document().wisps[1].id;
        QCOMPARE(view()->selectedWisp(), std::optional<std::uint32_t>(wispB_));

        // Select the first wisp by clicking one of its triangles (key strand tool).
        QCOMPARE(view()->tool(), HairView::Tool::EditKeyStrand);
        view()->render();
        click(toQt(toDisplay(hair::triangle_centroid(head().mesh(), t1_))));
        QCOMPARE(view()->selectedWisp(), std::optional<std::uint32_t>(wispA_));
        QVERIFY(!action("actionPasteKeyStrand")->isEnabled());
        action("actionCopyKeyStrand")->trigger();
        click(third->second);
        QCOMPARE(view()->selectedWisp(), std::optional<std::uint32_t>(wispB_));
        QVERIFY(action("actionPasteKeyStrand")->isEnabled());
        action("actionPasteKeyStrand")->trigger();
        QCOMPARE(undo()->undoText(), QString("Paste Key Strand"));

        const hair::Wisp& a = *session_->wisp(wispA_);
        const hair::Wisp& b = *session_->wisp(wispB_);
        QCOMPARE(b.control_points.size(), a.control_points.size());
        QVERIFY(glm::length(b.control_points[0].position -
                            hair::triangle_centroid(head().mesh(), third->first)) < 1e-12);
        for (std::size_t i = 0; i < a.control_points.size(); ++i)
        {
            const glm::dvec3 ra = a.control_points[i].position - a.control_points[0].position;
            const glm::dvec3 rb = b.control_points[i].position - b.control_points[0].position;
            QVERIFY2(glm::length(ra - rb) < 1e-12, qPrintable(QString("control point %1").arg(i)));
            QVERIFY(a.control_points[i].frame_rotation == b.control_points[i].frame_rotation);
        }

        // Mirror the first wisp: the default head is symmetric about x = 0.
        view()->selectWisp(wispA_);
        action("actionMirrorWisp")->trigger();
        QCOMPARE(session_->document().wisps.size(), std::size_t{3});
        mirrored_ = session_->document().wisps[2].id;
        QCOMPARE(view()->selectedWisp(), std::optional<std::uint32_t>(mirrored_));
        const hair::Wisp& src = *session_->wisp(wispA_);
        const hair::Wisp& m = *session_->wisp(mirrored_);
        QCOMPARE(m.triangles.size(), src.triangles.size());
        double worst = 0;
        for (std::size_t i = 0; i < m.triangles.size(); ++i)
        {
            const glm::dvec3 c = hair::triangle_centroid(head().mesh(), src.triangles[i]);
            const glm::dvec3 cm = hair::triangle_centroid(head().mesh(), m.triangles[i]);
            worst = std::max(worst, glm::length(cm - glm::dvec3(-c.x, c.y, c.z)));
        }
        qInfo("mirrored triangle centroids off the mirror image by at most %.3g cm", worst);
        QVERIFY2(worst < 1e-6, qPrintable(QString("%1").arg(worst)));
        QVERIFY(session_->strands(mirrored_).strand_count() > 0);
    }

    void deleteTheMirroredWisp()
    {
        QVERIFY(session_->wisp(mirrored_));
        QCOMPARE(view()->selectedWisp(), std::optional<std::uint32_t>(mirrored_));
        action("actionDeleteWisp")->trigger();
        QVERIFY(session_->wisp(mirrored_) == nullptr);
        QCOMPARE(session_->document().wisps.size(), std::size_t{2});
        QVERIFY2(!view()->selectedWisp(),
                 qPrintable(QString("wisp %1 selected after the delete (A %2, B %3)")
                                .arg(view()->selectedWisp().value_or(999))
                                .arg(wispA_)
                                .arg(wispB_)));
        QCOMPARE(undo()->undoText(), QString("Delete Wisp"));
        // Nothing is selected, so a second Delete deletes nothing.
        QVERIFY(!action("actionDeleteWisp")->isEnabled());
        QVERIFY(!window_->wispListDock()->selectedWisp());
    }

    void undoToTheStartAndRedoToTheEnd()
    {
        final_ = session_->document();
        const int steps = undo()->count();
        QVERIFY(steps >= 8);
        int undone = 0;
        while (undo()->canUndo())
        {
            QVERIFY(action("actionUndo")->isEnabled());
            action("actionUndo")->trigger();
            QVERIFY(++undone <= steps);
        }
        QCOMPARE(undone, steps);
        QVERIFY(session_->document() == initial_);
        QVERIFY(!session_->isDirty());
        QVERIFY(!window_->isWindowModified());
        QVERIFY(session_->document().wisps.empty());
        while (undo()->canRedo())
            action("actionRedo")->trigger();
        QVERIFY(session_->document() == final_);
        QCOMPARE(session_->document().wisps.size(), std::size_t{2});
        for (const hair::Wisp& w : session_->document().wisps)
            QVERIFY(session_->strands(w.id).strand_count() > 0);
        QVERIFY(window_->isWindowModified());
    }

    void saveAndReopen()
    {
        QVERIFY(window_->windowHandle()->title().contains('*'));
        const QString path = tmp_->filePath("styled.json");
        QVERIFY(window_->saveTo(path));
        QVERIFY(QFileInfo::exists(path));
        QVERIFY(!session_->isDirty());
        QVERIFY(!window_->isWindowModified());
        const QString title = window_->windowHandle()->title();
        QVERIFY2(!title.contains('*') && title.contains("styled.json"), qPrintable(title));

        StyleSession reopened;
        reopened.openStyle(path);
        QVERIFY(reopened.document() == session_->document());
        QCOMPARE(reopened.totalStrandCount(), session_->totalStrandCount());
        // A failed save says so and leaves the document open, unsaved, under its own name.
        QVERIFY(
            session_->renameWisp(session_->document().wisps[0].id, "renamed before a failed save"));
        QVERIFY(window_->windowHandle()->title().contains('*'));
        QVERIFY(!window_->saveTo(tmp_->filePath("no/such/folder/styled.json")));
        QCOMPARE(dialogs_.size(), 1);
        QVERIFY2(dialogs_.front().contains("no/such/folder"), qPrintable(dialogs_.front()));
        dialogs_.clear();
        QVERIFY(session_->isDirty());
        QVERIFY(window_->windowHandle()->title().contains('*'));
        QCOMPARE(session_->filePath(), path);
        QVERIFY(window_->saveTo(path));
        QVERIFY(!session_->isDirty());
    }

    void exportWritesEveryStrandOfTheStyle()
    {
        const QString path = tmp_->filePath("styled.obj");
        QVERIFY(window_->exportHairTo(path));
        QFile file(path);
        QVERIFY(file.open(QIODevice::ReadOnly | QIODevice::Text));
        // One two-vertex `l` per segment (the default layout, what Blender reads whole): as
        // many as points less strands.
        std::size_t segments = 0, vertices = 0;
        while (!file.atEnd())
        {
            const QByteArray line = file.readLine();
            if (line.startsWith("l "))
                ++segments;
            else if (line.startsWith("v "))
                ++vertices;
        }
        QVERIFY(session_->totalStrandCount() > 0);
        QCOMPARE(segments, vertices - session_->totalStrandCount());
        QVERIFY(
            !window_->exportHairTo(tmp_->filePath("no/such/folder/x.obj"))); // reported, not thrown
        QVERIFY(!dialogs_.isEmpty());
        dialogs_.clear();
    }

    void pasteOrMirrorFromAClickedWispAsInFigure6()
    {
        QVERIFY(session_->wisp(wispA_));
        view()->setCameraView(HairView::CameraView::Top);
        action("actionToolTriangles")->trigger();
        const auto t = clickableTriangle({-3.0, 9.5, 1.5}, used_);
        QVERIFY(t);
        used_.insert(t->first);
        click(t->second);
        QCOMPARE(view()->selectedTriangles(), std::vector<std::uint32_t>{t->first});
        const std::size_t before = session_->document().wisps.size();
        const int steps = undo()->index();

        // Select triangles, then click the wisp to copy from: one new wisp, one undo step.
        QVERIFY(action("actionPasteFromWisp")->isEnabled());
        action("actionPasteFromWisp")->trigger();
        QVERIFY(view()->isWispPickArmed());
        click(toQt(toDisplay(hair::triangle_centroid(head().mesh(), t1_))));
        QVERIFY(!view()->isWispPickArmed());
        QCOMPARE(session_->document().wisps.size(), before + 1);
        QCOMPARE(undo()->index(), steps + 1);
        QCOMPARE(undo()->undoText(), QString("Create Wisp with Pasted Key Strand"));
        const hair::Wisp made = session_->document().wisps.back();
        const hair::Wisp a = *session_->wisp(wispA_);
        QCOMPARE(made.triangles, std::vector<std::uint32_t>{t->first});
        QCOMPARE(made.control_points.size(), a.control_points.size());
        for (std::size_t i = 0; i < a.control_points.size(); ++i)
            QVERIFY(
                glm::length((made.control_points[i].position - made.control_points[0].position) -
                            (a.control_points[i].position - a.control_points[0].position)) < 1e-12);
        QCOMPARE(view()->selectedWisp(), std::optional<std::uint32_t>(made.id));

        // On the selected wisp: the mirrored key strand of the clicked one.
        action("actionMirrorFromWisp")->trigger();
        click(toQt(toDisplay(hair::triangle_centroid(head().mesh(), t1_))));
        QCOMPARE(undo()->undoText(), QString("Mirror Key Strand"));
        const hair::Wisp mirrored = *session_->wisp(made.id);
        for (std::size_t i = 0; i < a.control_points.size(); ++i)
        {
            const glm::dvec3 ra = a.control_points[i].position - a.control_points[0].position;
            const glm::dvec3 rm =
                mirrored.control_points[i].position - mirrored.control_points[0].position;
            QVERIFY(glm::length(rm - glm::dvec3(-ra.x, ra.y, ra.z)) < 1e-12);
        }

        // A click on no wisp cancels and changes nothing.
        action("actionPasteFromWisp")->trigger();
        click(QPoint(5, 5));
        QVERIFY(!view()->isWispPickArmed());
        QCOMPARE(undo()->undoText(), QString("Mirror Key Strand"));

        // Two undo steps take it all back (the screenshots below show the workflow's two wisps).
        action("actionUndo")->trigger();
        action("actionUndo")->trigger();
        QCOMPARE(session_->document().wisps.size(), before);
        QCOMPARE(undo()->index(), steps);
        action("actionToolKeyStrand")->trigger();
    }

    void openingAStyleShowsProgressAndCancelKeepsTheOpenStyle()
    {
        // The demo style, its generation held past a quarter until it is cancelled, so that it
        // is running when its dialog shows and is cancelled, in a Debug build or a Release one.
        const QString path = StyleSession::defaultStylePath();
        const hair::StyleDocument before = session_->document();
        const int steps = undo()->count();
        apptest::ProgressHold hold(*window_, "openProgress", 0.25);

        // Cancel from the progress dialog once it shows (after 400 ms) with the quarter on its
        // bar: the window keeps handling events while the work runs (this timer runs inside
        // openFile, and the dialog draws the progress that the worker thread reported).
        bool seen = false;
        QString label;
        int shownValue = -1;
        EventCounter reshown(QEvent::Show);
        QTimer canceller;
        connect(&canceller, &QTimer::timeout, this, [&] {
            auto* dialog = window_->findChild<QProgressDialog*>("openProgress");
            if (!seen && dialog && dialog->isVisible() && hold.held() && dialog->value() >= 250)
            {
                seen = true;
                label = dialog->labelText();
                shownValue = dialog->value();
                dialog->cancel();
                dialog->installEventFilter(&reshown);
            }
        });
        canceller.start(20);
        QElapsedTimer clock;
        clock.start();
        const bool opened = window_->openFile(path);
        canceller.stop();
        qInfo("open cancelled after %lld ms", static_cast<long long>(clock.elapsed()));

        QVERIFY2(seen, "the progress dialog never showed the held work's progress");
        QVERIFY2(label.contains(QFileInfo(path).fileName()), qPrintable(label));
        QVERIFY2(shownValue >= 250 && shownValue < 1000, qPrintable(QString::number(shownValue)));
        QVERIFY(!opened);
        QVERIFY(session_->document() == before);
        QCOMPARE(undo()->count(), steps);
        QVERIFY2(window_->statusBar()->currentMessage().contains("cancelled"),
                 qPrintable(window_->statusBar()->currentMessage()));
        QCOMPARE(reshown.count, 0); // cancelled, the dialog stayed hidden while the work stopped
    }

    void screenshotOfAWispBeingEdited()
    {
        // The workflow's two wisps, the first one's tip selected: its arrows and handle show.
        QVERIFY(session_->wisp(wispA_));
        setShotSize();
        view()->selectWisp(wispA_);
        view()->selectControlPoint(session_->wisp(wispA_)->control_points.size() - 1);
        view()->setActiveAxis(hair::StylingAxis::Normal);
        view()->setCameraView(HairView::CameraView::Side);
        // Close up on the selected tip, seen from the same side.
        vtkCamera* camera = renderer()->GetActiveCamera();
        const glm::dvec3 tip = session_->wisp(wispA_)->control_points.back().position;
        double position[3], focal[3];
        camera->GetPosition(position);
        camera->GetFocalPoint(focal);
        camera->SetFocalPoint(tip.x, tip.y - 1.5, tip.z);
        camera->SetPosition(tip.x + position[0] - focal[0], tip.y - 1.5 + position[1] - focal[1],
                            tip.z + position[2] - focal[2]);
        camera->Zoom(3.0);
        checkScreenshot("edited_wisp_side");
    }

    void screenshotOfTheDemoStyle()
    {
        setShotSize();
        QVERIFY(window_->openFile(StyleSession::defaultStylePath()));
        QCOMPARE(session_->document().wisps.size(), std::size_t{394});
        view()->setCameraView(HairView::CameraView::Front);
        checkScreenshot("demo_style_front");
    }

    void aCrashedSessionsWorkIsOfferedAndRestored()
    {
        // Work autosaved by a Hair Studio that then crashed: a style with one wisp, saved once.
        QDir(window_->autosave()->directory()).removeRecursively();
        hair::StyleDocument atCrash;
        const QString original = tmp_->filePath("before_crash.json");
        {
            QTemporaryDir other;
            StyleSession crashed;
            crashed.newStyle(StyleSession::loadDefaultHead());
            crashed.saveStyle(original);
            Autosave autosave(&crashed, other.filePath("r"), 60);
            QVERIFY(crashed.createWisp({head().scalp_triangles()[5], head().scalp_triangles()[6]}));
            QVERIFY(autosave.flush());
            atCrash = crashed.document();
            QVERIFY(QDir().mkpath(window_->autosave()->directory()));
            apptest::leaveAsCrashed(autosave.recoveryFile(), window_->autosave()->directory(),
                                    apptest::deadPid());
        }
        QCOMPARE(Autosave::orphans(window_->autosave()->directory()).size(), std::size_t{1});

        // The prompt names the file; Restore.
        dialogCloser_.stop();
        QString prompt;
        QTimer answer;
        connect(&answer, &QTimer::timeout, this, [&] {
            auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
            if (!box || box->objectName() != "recoveryPrompt")
                return;
            prompt = box->text();
            // What the user sees, for a person to look at (next to the test binary).
            box->grab().save(
                QDir(QCoreApplication::applicationDirPath()).filePath("recovery_prompt.png"));
            for (QAbstractButton* b : box->buttons())
                if (b->text() == "Restore")
                    b->click();
        });
        answer.start(50);
        const bool restored = window_->offerRecovery();
        answer.stop();
        dialogCloser_.start(100);
        QVERIFY(restored);
        QVERIFY2(prompt.contains("before_crash.json"), qPrintable(prompt));
        hair::StyleDocument doc = session_->document();
        doc.head.path = atCrash.head.path;
        QVERIFY(doc == atCrash);
        QVERIFY(session_->isDirty());
        QCOMPARE(session_->filePath(), original);
        QVERIFY(window_->windowHandle()->title().contains("before_crash.json"));
        QVERIFY(window_->windowHandle()->title().contains('*'));
        // The old recovery is gone once this window holds its own.
        QVERIFY(QFileInfo::exists(window_->autosave()->recoveryFile()));
        QVERIFY(Autosave::orphans(window_->autosave()->directory()).size() <=
                1); // only our own file
        for (const auto& r : Autosave::orphans(window_->autosave()->directory()))
            QCOMPARE(r.styleFile, window_->autosave()->recoveryFile());
        // Saving writes it back to its file and removes the recovery.
        const QString ours = window_->autosave()->recoveryFile();
        QVERIFY(window_->saveTo(original));
        QVERIFY(!QFileInfo::exists(ours));
        QVERIFY(Autosave::orphans(window_->autosave()->directory()).empty());
    }

    void openingAStyleWhoseHeadMovedAsksForItAndKeepsTheWisps()
    {
        // A style on a copy of the default head, which then moves.
        QTemporaryDir dir;
        const QString head = dir.filePath("head.obj");
        QVERIFY(QFile::copy(QStringLiteral(HAIR_DATA_DIR "/mannequin_head.obj"), head));
        QVERIFY(QFile::copy(QStringLiteral(HAIR_DATA_DIR "/mannequin_head.scalp.txt"),
                            dir.filePath("head.scalp.txt")));
        StyleSession maker;
        maker.newStyle(std::make_shared<hair::Head>(
            hair::Head::load(head.toStdString(), hair::LengthUnit{"cm", 1.0})));
        QVERIFY(maker.createWisp({head_scalp(3), head_scalp(4)}));
        const QString style = dir.filePath("moved_head.json");
        maker.saveStyle(style);
        QVERIFY(QDir().mkpath(dir.filePath("new_place")));
        const QString moved = dir.filePath("new_place/head.obj");
        QVERIFY(QFile::rename(head, moved));
        QVERIFY(QFile::rename(dir.filePath("head.scalp.txt"),
                              dir.filePath("new_place/head.scalp.txt")));

        // The prompt, then the file dialog: point it at the new place.
        dialogCloser_.stop();
        QString prompt;
        bool dialogSeen = false;
        int fileDialogTries = 0;
        QStringList unexpected;
        QTimer answer;
        connect(&answer, &QTimer::timeout, this, [&] {
            QWidget* modal = QApplication::activeModalWidget();
            if (auto* box = qobject_cast<QMessageBox*>(modal);
                box && box->objectName() == "headPrompt")
            {
                prompt = box->text();
                box->grab().save(
                    QDir(QCoreApplication::applicationDirPath()).filePath("head_prompt.png"));
                for (QAbstractButton* b : box->buttons())
                    if (b->text() == "Locate Head...")
                        b->click();
            }
            else if (auto* files = qobject_cast<QFileDialog*>(modal))
            {
                dialogSeen = true;
                if (++fileDialogTries > 40)
                {
                    // Two seconds of tries: say so and close it rather than hang.
                    unexpected << "the file dialog did not take " + moved;
                    files->reject();
                    return;
                }
                // selectFile() writes the name into the dialog's file-name box only while that
                // box does not have the focus (qfiledialog.cpp), and the box takes it when the
                // dialog's window is activated, sooner or later than this timer's first tick as
                // the X server and the machine's load have it: with the box focused, the name
                // was never written, Open had nothing to open and the test waited for ever.
                // Without the focus the choice is made either way.
                if (QWidget* focused = files->focusWidget())
                    focused->clearFocus();
                files->selectFile(moved);
                QMetaObject::invokeMethod(files, "accept"); // a slot: what the Open button does
            }
            else if (modal && !qobject_cast<QProgressDialog*>(modal))
            {
                // Anything else would hang the test: say what it was and close it.
                const auto* other = qobject_cast<QMessageBox*>(modal);
                unexpected << modal->windowTitle() + ": " + (other ? other->text() : QString());
                modal->close();
            }
        });
        answer.start(50);
        const bool opened = window_->openFile(style);
        answer.stop();
        dialogCloser_.start(100);
        QVERIFY2(unexpected.isEmpty(), qPrintable(unexpected.join("\n")));
        QVERIFY(opened);
        QVERIFY(dialogSeen);
        QVERIFY2(prompt.contains("moved_head.json") && prompt.contains("head.obj"),
                 qPrintable(prompt));
        QCOMPARE(session_->document().wisps, maker.document().wisps);
        QCOMPARE(
            QFileInfo(QString::fromStdString(session_->document().head.path)).canonicalFilePath(),
            QFileInfo(moved).canonicalFilePath());
        QVERIFY(session_->isDirty()); // the new head reference is not saved yet
        QVERIFY(window_->saveTo(style));
    }

    void theMemoryBudgetRefusesAnOpenBeforeGeneratingAndIsKept()
    {
        const hair::StyleDocument before = session_->document();
        QCOMPARE(session_->memoryBudget(), hair::default_memory_budget_bytes);
        // Not a size: said, and nothing changes.
        const QString problem = window_->applyMemoryBudget("lots");
        QVERIFY2(problem.contains("'lots' is not a size"), qPrintable(problem));
        QCOMPARE(session_->memoryBudget(), hair::default_memory_budget_bytes);
        // 1 MiB: the demo style (94,446 strands, about 51 MiB) is refused with the estimate, and
        // the open style stays.
        QVERIFY(window_->applyMemoryBudget("1 MiB").isEmpty());
        QCOMPARE(session_->memoryBudget(), std::uint64_t{1} << 20);
        QCOMPARE(MainWindow::savedMemoryBudget(), std::uint64_t{1} << 20);
        dialogs_.clear();
        QVERIFY(!window_->openFile(StyleSession::defaultStylePath()));
        QTRY_VERIFY(!dialogs_.isEmpty());
        QVERIFY2(dialogs_.last().contains("over the memory budget of 1.00 MiB (1048576 bytes"),
                 qPrintable(dialogs_.join("\n")));
        QVERIFY(session_->document() == before);
        dialogs_.clear(); // the refusal was expected
        // Through the menu: File > Generation Memory Budget, answered with 4G.
        dialogCloser_.stop();
        QString asked;
        QTimer answer;
        connect(&answer, &QTimer::timeout, this, [&] {
            if (auto* input = qobject_cast<QInputDialog*>(QApplication::activeModalWidget()))
            {
                asked = input->textValue();
                input->setTextValue("4G");
                input->accept();
            }
        });
        answer.start(50);
        window_->action("actionMemoryBudget")->trigger();
        answer.stop();
        dialogCloser_.start(100);
        QCOMPARE(asked, QString("1.00 MiB")); // it offers the current budget
        QCOMPARE(session_->memoryBudget(), std::uint64_t{4} << 30);
        QVERIFY(window_->openFile(StyleSession::defaultStylePath()));
        QVERIFY(session_->document().wisps.size() > 300);
        QVERIFY(window_->applyMemoryBudget("4 GiB").isEmpty()); // the default again
    }

    // Faults of issue 12, each test on its own: on the style the workflow above left open, or on
    // a window of its own with fresh settings.

    void delInTheWispListDeletesTheSelectedWisp()
    {
        const std::uint32_t id = someWisp();
        const std::size_t wisps = session_->document().wisps.size();
        window_->activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(window_.get()));
        WispListDock* list = window_->wispListDock();
        list->selectWisp(id);
        QCOMPARE(view()->selectedWisp(), std::optional<std::uint32_t>(id));
        QVERIFY(action("actionDeleteWisp")->isEnabled());
        QTableWidget* table = list->table();
        table->setFocus();
        QTRY_VERIFY(table->hasFocus());
        // Edit > Delete Wisp (Del) and the list's own Delete key used to be two shortcuts on one
        // key: Qt called them ambiguous and ran neither.
        QTest::keyClick(table, Qt::Key_Delete);
        QVERIFY2(!session_->wisp(id), "Del in the wisp list deleted nothing");
        QCOMPARE(session_->document().wisps.size(), wisps - 1);
        QCOMPARE(undo()->undoText(), QString("Delete Wisp"));
        QCOMPARE(list->rowOf(id), -1);
        // Nothing is selected now: a second Del deletes nothing.
        QVERIFY(!list->selectedWisp());
        QTest::keyClick(table, Qt::Key_Delete);
        QCOMPARE(session_->document().wisps.size(), wisps - 1);
        // In the view, Del deletes the selected wisp as before.
        undo()->undo();
        QVERIFY(session_->wisp(id));
        view()->selectWisp(id);
        vtkWidget()->setFocus();
        QTRY_VERIFY(vtkWidget()->hasFocus());
        QTest::keyClick(vtkWidget(), Qt::Key_Delete);
        QVERIFY(!session_->wisp(id));
        undo()->undo();
        QVERIFY(session_->wisp(id));
    }

    void ctrlZInAParameterFieldUndoesTheDocument()
    {
        const std::uint32_t id = someWisp();
        window_->activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(window_.get()));
        view()->selectWisp(id);
        window_->wispParamsDock()->show();
        window_->wispParamsDock()->raise();
        auto* density = window_->wispParamsDock()->findChild<QDoubleSpinBox*>("density");
        QVERIFY(density && density->isEnabled());
        const double before = session_->wisp(id)->params.density;
        const double edited = before >= 150.0 ? before - 40.0 : before + 40.0;
        density->setFocus();
        QTRY_VERIFY(density->hasFocus());
        // Keys go where the user's go: to the focus widget, the spin box.
        QWidget* field = QApplication::focusWidget();
        QCOMPARE(field, static_cast<QWidget*>(density));
        density->selectAll();
        QTest::keyClicks(field, QString::number(edited));
        QTest::keyClick(field, Qt::Key_Return);
        QCOMPARE(session_->wisp(id)->params.density, edited);
        const int index = undo()->index();

        // Ctrl+Z with the focus still in the field: the document's Undo, the field follows.
        QTest::keyClick(field, Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(session_->wisp(id)->params.density, before);
        QCOMPARE(undo()->index(), index - 1);
        QCOMPARE(density->value(), before);
        QVERIFY(density->hasFocus());
        // Ctrl+Shift+Z: the document's Redo.
        QTest::keyClick(field, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
        QCOMPARE(session_->wisp(id)->params.density, edited);
        QCOMPARE(undo()->index(), index);
        QCOMPARE(density->value(), edited);

        // A value typed but not committed: the first Ctrl+Z drops it and undoes nothing else,
        // the next undoes the document.
        density->selectAll();
        QTest::keyClicks(field, "7");
        QCOMPARE(density->cleanText(), QString("7"));
        QTest::keyClick(field, Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(density->cleanText(), density->textFromValue(edited));
        QCOMPARE(undo()->index(), index);
        QCOMPARE(session_->wisp(id)->params.density, edited);
        QTest::keyClick(field, Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(session_->wisp(id)->params.density, before);
        QCOMPARE(undo()->index(), index - 1);
        vtkWidget()->setFocus();
    }

    void selectedTrianglesStandOutFromTheScalp()
    {
        // Two scalp triangles of a new style (no wisp tints them), one selected: plain brown
        // against selected.
        session_->newStyle(StyleSession::loadDefaultHead());
        const std::vector<std::uint32_t> plain{head_scalp(40), head_scalp(41)};
        QVERIFY(!view()->isDensityMapVisible());
        view()->setSelectedTriangles({});
        QCOMPARE(headColour(plain[0]), headColour(plain[1]));
        const std::array<int, 3> scalp = headColour(plain[1]);
        view()->setSelectedTriangles({plain[0]});
        const std::array<int, 3> selected = headColour(plain[0]);
        QCOMPARE(headColour(plain[1]), scalp);
        const double difference = deltaE76(selected, scalp);
        const double contrast = contrastRatio(selected, scalp);
        qInfo("selected (%d, %d, %d) on scalp (%d, %d, %d): Delta E %.1f, contrast %.2f:1",
              selected[0], selected[1], selected[2], scalp[0], scalp[1], scalp[2], difference,
              contrast);
        // Clearly another colour (the old darker brown was Delta E 25, contrast 2.1:1), and
        // WCAG's 3:1 for graphical objects.
        QVERIFY2(difference >= 50.0, qPrintable(QString::number(difference)));
        QVERIFY2(contrast >= 3.0, qPrintable(QString::number(contrast)));
        view()->setSelectedTriangles({});
        QCOMPARE(headColour(plain[0]), scalp);
    }

    void theViewHasTheKeyboardAtStartAndTabCyclesTheArrows()
    {
        QSettings().remove("window"); // a fresh start's layout
        StyleSession fresh;
        fresh.newStyle(StyleSession::loadDefaultHead());
        const auto id = fresh.createWisp({head_scalp(30), head_scalp(31)});
        QVERIFY(id);
        MainWindow started(&fresh);
        started.show();
        started.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&started));
        QCOMPARE(QApplication::focusWidget(), static_cast<QWidget*>(started.view()->vtkWidget()));
        started.view()->selectWisp(*id);
        started.view()->selectControlPoint(1);
        const hair::StylingAxis first = started.view()->activeAxis();
        // Every Tab reaches the view and cycles the three arrows; the focus stays there.
        std::vector<hair::StylingAxis> seen{first};
        for (int i = 0; i < 3; ++i)
        {
            QTest::keyClick(QApplication::focusWidget(), Qt::Key_Tab);
            QCOMPARE(QApplication::focusWidget(),
                     static_cast<QWidget*>(started.view()->vtkWidget()));
            seen.push_back(started.view()->activeAxis());
        }
        QVERIFY(seen[1] != seen[0] && seen[2] != seen[1] && seen[2] != seen[0]);
        QCOMPARE(seen[3], first);
        // Shift+Tab goes back.
        QTest::keyClick(QApplication::focusWidget(), Qt::Key_Backtab, Qt::ShiftModifier);
        QCOMPARE(started.view()->activeAxis(), seen[2]);
    }

    void showingTheStatisticsKeepsAFreshWindowOnItsScreen()
    {
        QSettings().remove("window"); // fresh settings
        StyleSession fresh;
        fresh.newStyle(StyleSession::loadDefaultHead());
        MainWindow started(&fresh);
        started.show();
        QVERIFY(QTest::qWaitForWindowExposed(&started));
        const QRect screen = started.screen()->availableGeometry();
        QTRY_COMPARE(started.width(), std::min(1280, screen.width()));
        const int width = started.width();
        for (int tab : {0, 1})
        {
            if (tab == 0)
                started.statisticsDock()->toggleViewAction()->trigger();
            started.statisticsDock()->showTab(tab);
            QVERIFY(started.statisticsDock()->isVisible());
            QTest::qWait(300); // the layout settles
            qInfo("tab %d: window %d px on a %d px screen, view %d px, side docks %d + %d px", tab,
                  started.width(), screen.width(), started.view()->width(),
                  started.wispListDock()->width(), started.wispParamsDock()->width());
            QCOMPARE(started.width(), width); // not widened
            QVERIFY(screen.contains(started.frameGeometry()));
            QVERIFY2(started.view()->width() >= started.width() * 45 / 100,
                     qPrintable(QString::number(started.view()->width())));
            // The parameter fields stay on the screen.
            auto* density = started.wispParamsDock()->findChild<QDoubleSpinBox*>("density");
            QVERIFY(density);
            const QRect field(density->mapToGlobal(QPoint(0, 0)), density->size());
            QVERIFY2(screen.contains(field),
                     qPrintable(QString("%1 %2").arg(field.right()).arg(screen.right())));
        }
        started.close(); // keeps the layout, as at the end of a session
        // The next start restores it as it was: on the screen.
        MainWindow again(&fresh);
        again.show();
        QVERIFY(QTest::qWaitForWindowExposed(&again));
        QTest::qWait(300);
        QVERIFY(again.statisticsDock()->isVisible());
        QCOMPARE(again.width(), width);
        QVERIFY(screen.contains(again.frameGeometry()));
        again.statisticsDock()->hide();
        again.close();
        QSettings().remove("window");
    }

    void aSavedLayoutLargerThanTheScreenIsShrunkToItOnRestore()
    {
        QSettings().remove("window");
        StyleSession fresh;
        fresh.newStyle(StyleSession::loadDefaultHead());
        const QRect screen = window_->screen()->availableGeometry();
        {
            // As on a larger monitor: wider and taller than this screen, the statistics shown.
            MainWindow big(&fresh);
            big.show();
            QVERIFY(QTest::qWaitForWindowExposed(&big));
            big.statisticsDock()->show();
            QTest::qWait(100);
            big.resize(screen.width() + 400, screen.height() + 200);
            QTRY_VERIFY(big.width() > screen.width());
            big.close(); // saves the layout
        }
        MainWindow restored(&fresh);
        restored.show();
        QVERIFY(QTest::qWaitForWindowExposed(&restored));
        QTRY_VERIFY2(restored.width() <= screen.width() && restored.height() <= screen.height(),
                     qPrintable(QString("%1 x %2 on %3 x %4")
                                    .arg(restored.width())
                                    .arg(restored.height())
                                    .arg(screen.width())
                                    .arg(screen.height())));
        QTRY_VERIFY(screen.contains(restored.frameGeometry()));
        QVERIFY2(restored.view()->width() >= restored.width() * 45 / 100,
                 qPrintable(QString::number(restored.view()->width())));
        restored.statisticsDock()->hide();
        restored.close();
        QSettings().remove("window");
    }
};

int main(int argc, char** argv)
{
    // Before the QApplication exists, or VTK gets no usable OpenGL context. Without a display
    // the xcb platform cannot start: use the offscreen one so initTestCase can skip cleanly.
    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    if (!haveDisplay())
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    TestMainWindow test;
    QTEST_SET_MAIN_SOURCE_PATH
    return QTest::qExec(&test, argc, argv);
}

#include "test_main_window.moc"
