// Live symmetry and the grooming brushes in the real window (xcb under Xvfb, llvmpipe), issue 13:
// Ctrl+M mirrors the selected wisp linked to it, a handle drag of one twin moves the mirrored
// point of the other live and one Ctrl+Z restores both, Unlink Mirror Twin keeps both wisps.
// Without a display the suite skips.
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include <QAction>
#include <QApplication>
#include <QDoubleSpinBox>
#include <QMouseEvent>
#include <QSettings>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QUndoStack>
#include <QVTKOpenGLNativeWidget.h>
#include <QtTest>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkRenderer.h>

#include "HairView.h"
#include "MainWindow.h"
#include "StyleSession.h"
#include "WispListDock.h"
#include "window_fixtures.h"
#include "hair/geometry/mesh.h"
#include "hair/style/style_editing.h"
#include "hair/style/styling_frame.h"
#include "vtkHairStylingAxes.h"

class TestSymmetryBrushes : public QObject
{
    Q_OBJECT

private:
    HairView* view() const { return window_->view(); }
    QVTKOpenGLNativeWidget* vtkWidget() const { return view()->vtkWidget(); }
    vtkRenderer* renderer() const { return view()->renderer(); }
    QUndoStack* undo() const { return session_->undoStack(); }
    double dpr() const { return vtkWidget()->devicePixelRatioF(); }
    int vtkHeight() const { return vtkWidget()->renderWindow()->GetSize()[1]; }
    const hair::Wisp& wisp(std::uint32_t id) const { return *session_->wisp(id); }
    glm::dvec3 point(std::uint32_t id, std::size_t i) const
    {
        return wisp(id).control_points[i].position;
    }

    glm::dvec2 toDisplay(const glm::dvec3& p) const
    {
        renderer()->SetWorldPoint(p.x, p.y, p.z, 1.0);
        renderer()->WorldToDisplay();
        double d[3];
        renderer()->GetDisplayPoint(d);
        return {d[0], d[1]};
    }
    QPoint toQt(const glm::dvec2& d) const
    {
        return {static_cast<int>(std::lround(d.x / dpr())),
                static_cast<int>(std::lround((vtkHeight() - 1 - d.y) / dpr()))};
    }

    void mouseMove(const QPoint& q, Qt::MouseButtons buttons, Qt::KeyboardModifiers modifiers)
    {
        QMouseEvent move(QEvent::MouseMove, QPointF(q), QPointF(vtkWidget()->mapToGlobal(q)),
                         Qt::NoButton, buttons, modifiers);
        QApplication::sendEvent(vtkWidget(), &move);
    }

    //! Presses at `from`, moves the mouse in `steps` steps to `to` (Qt pixels), releases there.
    void drag(const QPoint& from, const QPoint& to, int steps = 6,
              Qt::KeyboardModifiers modifiers = Qt::NoModifier)
    {
        QTest::mousePress(vtkWidget(), Qt::LeftButton, modifiers, from);
        for (int s = 1; s <= steps; ++s)
            mouseMove(from + (to - from) * s / steps, Qt::LeftButton, modifiers);
        QTest::mouseRelease(vtkWidget(), Qt::LeftButton, modifiers, to);
    }

    //! The Qt pixel `pixels` along the screen image of the active arrow from control point
    //! `index` of the selected wisp.
    QPoint alongActiveArrow(std::uint32_t id, std::size_t index, double pixels)
    {
        view()->render();
        const glm::dvec3 p = point(id, index);
        const glm::dvec3 arrow = view()->stylingAxes()->GetFrame().axis(view()->activeAxis());
        const glm::dvec2 a = toDisplay(p);
        const glm::dvec2 dir = glm::normalize(toDisplay(p + arrow) - a);
        return toQt(a + pixels * dir);
    }

    void pressShortcut(Qt::Key key, Qt::KeyboardModifiers modifiers)
    {
        window_->activateWindow();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        QVERIFY(QTest::qWaitForWindowActive(window_.get()));
        vtkWidget()->setFocus();
        QTest::keyClick(vtkWidget(), key, modifiers);
    }

    QString twinText(std::uint32_t id) const
    {
        auto* dock = window_->findChild<WispListDock*>();
        auto* table = window_->findChild<QTableWidget*>("wispTable");
        if (!dock || !table || dock->rowOf(id) < 0)
            return QStringLiteral("(no row)");
        return table->item(dock->rowOf(id), WispListDock::TwinColumn)->text();
    }

    std::unique_ptr<QTemporaryDir> tmp_;
    std::unique_ptr<StyleSession> session_;
    std::unique_ptr<MainWindow> window_;
    apptest::DialogCloser dialogCloser_;
    std::uint32_t source_{0};

private slots:
    void initTestCase()
    {
        APPTEST_REQUIRE_WINDOW("the VTK view needs");
        tmp_ = std::make_unique<QTemporaryDir>();
        QVERIFY(tmp_->isValid());
        apptest::isolateSettings(*tmp_, "test_symmetry_brushes");
        dialogCloser_.start(100);

        session_ = std::make_unique<StyleSession>();
        session_->newStyle(StyleSession::loadDefaultHead());
        // A wisp on one side of the head, 5 cm off the symmetry plane: its mirror is apart.
        const hair::Head& head = session_->head();
        const hair::Plane& plane = session_->document().head.symmetry_plane;
        std::vector<std::uint32_t> scalp = head.scalp_triangles();
        const auto side = [&](std::uint32_t t) {
            return glm::dot(hair::triangle_centroid(head.mesh(), t) - plane.point, plane.normal);
        };
        std::sort(scalp.begin(), scalp.end(), [&](std::uint32_t a, std::uint32_t b) {
            return std::abs(side(a) - 5.0) < std::abs(side(b) - 5.0);
        });
        const auto id = session_->createWisp({scalp.begin(), scalp.begin() + 6});
        QVERIFY(id);
        source_ = *id;

        window_ = std::make_unique<MainWindow>(session_.get());
        window_->resize(1200, 800);
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        QTRY_VERIFY(vtkWidget()->renderWindow()->GetSize()[0] > 100);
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

    void ctrlMMirrorsLinkedAndADragOfOneTwinMovesBothInOneUndoStep()
    {
        QAction* link = window_->action("actionLinkMirroredWisps");
        QAction* live = window_->action("actionLiveSymmetry");
        QVERIFY(link && live);
        QVERIFY(link->isChecked()); // linked by default
        QVERIFY(live->isChecked() && live->isEnabled());

        view()->selectWisp(source_);
        const std::size_t wisps = session_->document().wisps.size();
        pressShortcut(Qt::Key_M, Qt::ControlModifier);
        QCOMPARE(session_->document().wisps.size(), wisps + 1);
        const std::uint32_t twin = session_->document().wisps.back().id;
        QCOMPARE(wisp(source_).mirror_of, std::optional<std::uint32_t>(twin));
        QCOMPARE(wisp(twin).mirror_of, std::optional<std::uint32_t>(source_));
        QCOMPARE(twinText(source_), QString("linked to %1").arg(twin));
        QCOMPARE(twinText(twin), QString("linked to %1").arg(source_));
        QVERIFY(window_->action("actionUnlinkMirrorTwin")->isEnabled());

        // Drag control point 2 of the source by its handle along the normal arrow.
        view()->selectWisp(source_);
        view()->selectControlPoint(2);
        view()->setActiveAxis(hair::StylingAxis::Normal);
        view()->frameSelection();
        view()->render();
        const hair::StyleDocument start = session_->document();
        const int steps = undo()->index();
        const QPoint press = toQt(toDisplay(point(source_, 2)));
        drag(press, alongActiveArrow(source_, 2, 40.0));
        const glm::dvec3 moved =
            point(source_, 2) - start.find_wisp(source_)->control_points[2].position;
        QVERIFY2(glm::length(moved) > 0.05,
                 qPrintable(QString("the drag moved the point %1 cm").arg(glm::length(moved))));
        // The twin's point 2 moved by the mirror image of that.
        const hair::Plane& plane = start.head.symmetry_plane;
        const glm::dvec3 expected = moved - 2.0 * glm::dot(moved, plane.normal) * plane.normal;
        const glm::dvec3 twinMoved =
            point(twin, 2) - start.find_wisp(twin)->control_points[2].position;
        QVERIFY2(glm::length(twinMoved - expected) < 1e-9,
                 qPrintable(QString("the twin moved %1 cm, %2 cm off the mirror image")
                                .arg(glm::length(twinMoved))
                                .arg(glm::length(twinMoved - expected))));
        QCOMPARE(undo()->index(), steps + 1);

        // One Ctrl+Z restores both.
        pressShortcut(Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(undo()->index(), steps);
        QVERIFY(*session_->wisp(source_) == *start.find_wisp(source_));
        QVERIFY(*session_->wisp(twin) == *start.find_wisp(twin));
    }

    void unlinkMirrorTwinKeepsBothWisps()
    {
        const std::uint32_t twin = *wisp(source_).mirror_of;
        const hair::Wisp before = wisp(twin);
        view()->selectWisp(twin);
        QAction* unlink = window_->action("actionUnlinkMirrorTwin");
        QVERIFY(unlink->isEnabled());
        unlink->trigger();
        QVERIFY(session_->wisp(source_) && session_->wisp(twin));
        QVERIFY(!wisp(source_).mirror_of && !wisp(twin).mirror_of);
        QCOMPARE(wisp(twin).control_points, before.control_points);
        QCOMPARE(twinText(twin), QString());
        QVERIFY(!unlink->isEnabled());
        // Mirroring an unlinked wisp again with linking off gives a plain copy.
        window_->action("actionLinkMirroredWisps")->setChecked(false);
        view()->selectWisp(source_);
        window_->action("actionMirrorWisp")->trigger();
        QVERIFY(!session_->document().wisps.back().mirror_of);
        QVERIFY(!wisp(source_).mirror_of);
        window_->action("actionLinkMirroredWisps")->setChecked(true);
        undo()->undo();
        undo()->undo(); // the unlink: linked again
        QCOMPARE(wisp(source_).mirror_of, std::optional<std::uint32_t>(twin));
    }

    void aCombStrokeMovesTheKeyStrandsUnderItAndOneUndoRestoresThem()
    {
        // The linked pair of the first test: the twin follows the combed source.
        const std::uint32_t twin = *wisp(source_).mirror_of;
        auto* radius = window_->findChild<QDoubleSpinBox*>("brushRadius");
        auto* strength = window_->findChild<QDoubleSpinBox*>("brushStrength");
        QVERIFY(radius && strength);
        QCOMPARE(radius->suffix(), QString(" cm"));
        radius->setValue(2.0);
        strength->setValue(1.0);
        QCOMPARE(view()->brushStrength(), 1.0);

        // Look at the source's key strand from outside the head, 30 cm away.
        const hair::Head& head = session_->head();
        const glm::dvec3 tip = point(source_, wisp(source_).control_points.size() - 1);
        const glm::dvec3 mid = 0.5 * (tip + point(source_, 1));
        double b[6];
        view()->scene()->headActor()->GetBounds(b);
        const glm::dvec3 centre(0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]));
        const glm::dvec3 eye = mid + 30.0 * glm::normalize(mid - centre);
        vtkCamera* camera = renderer()->GetActiveCamera();
        camera->SetFocalPoint(mid.x, mid.y, mid.z);
        camera->SetPosition(eye.x, eye.y, eye.z);
        camera->SetViewAngle(30.0);
        renderer()->ResetCameraClippingRange();
        view()->render();

        pressShortcut(Qt::Key_B, Qt::NoModifier);
        QCOMPARE(view()->tool(), HairView::Tool::Brush);
        QVERIFY(window_->action("actionBrushComb")->isChecked());
        QCOMPARE(view()->brushKind(), hair::edit::BrushKind::Comb);

        const hair::StyleDocument start = session_->document();
        const int steps = undo()->index();
        const glm::dvec2 tipBefore = toDisplay(tip);
        // 60 pixels across the tip, sideways on the screen.
        const QPoint press = toQt(toDisplay(tip));
        drag(press, press + QPoint(60, 0), 10);

        const hair::Wisp& combed = wisp(source_);
        const hair::Wisp& was = *start.find_wisp(source_);
        QCOMPARE(combed.control_points[0].position, was.control_points[0].position);
        const glm::dvec2 tipAfter = toDisplay(combed.control_points.back().position);
        qInfo("the tip moved %.1f pixels right, %.1f up on the screen", tipAfter.x - tipBefore.x,
              tipAfter.y - tipBefore.y);
        QVERIFY2(
            tipAfter.x - tipBefore.x > 10.0,
            qPrintable(QString("the tip moved %1 pixels right").arg(tipAfter.x - tipBefore.x)));
        // Segment lengths kept, and every point outside the head.
        for (std::size_t i = 1; i < combed.control_points.size(); ++i)
        {
            const double before =
                glm::length(was.control_points[i].position - was.control_points[i - 1].position);
            const double now = glm::length(combed.control_points[i].position -
                                           combed.control_points[i - 1].position);
            QVERIFY(std::abs(now - before) < 1e-6 * before ||
                    head.volume().signed_distance(combed.control_points[i].position) <
                        session_->brushHeadMargin() + 1e-6);
            QVERIFY(head.volume().signed_distance(combed.control_points[i].position) >= -1e-9);
        }
        // The twin is the combed source's mirror image.
        const hair::Plane& plane = start.head.symmetry_plane;
        const hair::Wisp& mirrored = wisp(twin);
        for (std::size_t i = 0; i < combed.control_points.size(); ++i)
        {
            const glm::dvec3 d =
                combed.control_points[i].position - combed.control_points[0].position;
            const glm::dvec3 e =
                mirrored.control_points[i].position - mirrored.control_points[0].position;
            QVERIFY(glm::length(e - (d - 2.0 * glm::dot(d, plane.normal) * plane.normal)) < 1e-9);
        }
        // One stroke, one undo step, named after the brush.
        QCOMPARE(undo()->index(), steps + 1);
        QCOMPARE(undo()->text(steps), QString("Comb"));
        pressShortcut(Qt::Key_Z, Qt::ControlModifier);
        QVERIFY(*session_->wisp(source_) == was);
        QVERIFY(*session_->wisp(twin) == *start.find_wisp(twin));

        // Shift+L: the Length brush; a stroke along the strand lengthens it, Ctrl shortens.
        pressShortcut(Qt::Key_L, Qt::ShiftModifier);
        QCOMPARE(view()->brushKind(), hair::edit::BrushKind::Length);
        QVERIFY(window_->action("actionBrushLength")->isChecked());
        const auto keyLength = [this] {
            const hair::Wisp& w = wisp(source_);
            double sum = 0.0;
            for (std::size_t i = 1; i < w.control_points.size(); ++i)
                sum += glm::length(w.control_points[i].position - w.control_points[i - 1].position);
            return sum;
        };
        const double length0 = keyLength();
        drag(press, press + QPoint(0, -40), 8);
        const double longer = keyLength();
        drag(press, press + QPoint(0, -40), 8, Qt::ControlModifier);
        const double shorter = keyLength();
        qInfo("key strand length %.3f cm, lengthened to %.3f, then shortened to %.3f", length0,
              longer, shorter);
        QVERIFY(longer > 1.05 * length0);
        QVERIFY(shorter < 0.98 * longer);
        QCOMPARE(undo()->index(), steps + 2);
        QCOMPARE(undo()->text(steps), QString("Length"));
        undo()->undo();
        undo()->undo();
        QVERIFY(*session_->wisp(source_) == was);

        // Shift+S: the Smooth brush.
        pressShortcut(Qt::Key_S, Qt::ShiftModifier);
        QCOMPARE(view()->brushKind(), hair::edit::BrushKind::Smooth);

        pressShortcut(Qt::Key_K, Qt::NoModifier);
        QCOMPARE(view()->tool(), HairView::Tool::EditKeyStrand);
    }

    void liveSymmetryFollowsTheDocumentAndItsUndo()
    {
        QAction* live = window_->action("actionLiveSymmetry");
        live->trigger(); // off
        QVERIFY(!session_->liveSymmetry());
        QVERIFY(!live->isChecked());
        undo()->undo();
        QVERIFY(session_->liveSymmetry());
        QVERIFY(live->isChecked());
    }
};

QTEST_MAIN(TestSymmetryBrushes)
#include "test_symmetry_brushes.moc"
