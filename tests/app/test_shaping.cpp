// Shaping a key strand in the real window (xcb under Xvfb, llvmpipe), as grooming tools do: the
// active arrow keeps its direction from drag to drag, Ctrl-drag moves a control point freely in
// the screen plane under the cursor, and proportional editing (O) moves the neighbours along the
// key strand with a smooth falloff, each drag one undo step. Without a display the suite skips.
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include <QAction>
#include <QApplication>
#include <QDoubleSpinBox>
#include <QMouseEvent>
#include <QSettings>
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
#include "window_fixtures.h"
#include "hair/geometry/mesh.h"
#include "hair/style/style_editing.h"
#include "hair/style/styling_frame.h"
#include "vtkHairStylingAxes.h"

namespace {

double angleBetween(const glm::dvec3& a, const glm::dvec3& b)
{
    return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0));
}

} // namespace

class TestShaping : public QObject
{
    Q_OBJECT

private:
    HairView* view() const { return window_->view(); }
    QVTKOpenGLNativeWidget* vtkWidget() const { return view()->vtkWidget(); }
    vtkRenderer* renderer() const { return view()->renderer(); }
    QUndoStack* undo() const { return session_->undoStack(); }
    double dpr() const { return vtkWidget()->devicePixelRatioF(); }
    int vtkHeight() const { return vtkWidget()->renderWindow()->GetSize()[1]; }
    const hair::Wisp& wisp() const { return *session_->wisp(wisp_); }
    glm::dvec3 point(std::size_t i) const { return wisp().control_points[i].position; }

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
    glm::dvec2 toVtk(const QPoint& q) const
    {
        return {q.x() * dpr(), vtkHeight() - 1 - q.y() * dpr()};
    }

    void dragMove(const QPoint& q, Qt::KeyboardModifiers modifiers)
    {
        QMouseEvent move(QEvent::MouseMove, QPointF(q), QPointF(vtkWidget()->mapToGlobal(q)),
                         Qt::NoButton, Qt::LeftButton, modifiers);
        QApplication::sendEvent(vtkWidget(), &move);
    }

    //! Presses on the handle of the selected control point `index`, moves the mouse in six steps
    //! to `end` (Qt pixels) and releases there.
    void dragHandleTo(std::size_t index, const QPoint& end,
                      Qt::KeyboardModifiers modifiers = Qt::NoModifier)
    {
        view()->render();
        const QPoint press = toQt(toDisplay(point(index)));
        QTest::mousePress(vtkWidget(), Qt::LeftButton, modifiers, press);
        for (int s = 1; s <= 6; ++s)
            dragMove(press + (end - press) * s / 6, modifiers);
        QTest::mouseRelease(vtkWidget(), Qt::LeftButton, modifiers, end);
    }

    //! The Qt pixel `pixels` along the screen image of the active arrow from the selected point.
    QPoint alongActiveArrow(std::size_t index, double pixels)
    {
        view()->render();
        const glm::dvec3 p = point(index);
        const glm::dvec3 arrow = view()->stylingAxes()->GetFrame().axis(view()->activeAxis());
        const glm::dvec2 a = toDisplay(p);
        const glm::dvec2 dir = glm::normalize(toDisplay(p + arrow) - a);
        return toQt(a + pixels * dir);
    }

    //! Looks at the selected control point along the diagonal of its styling frame, close up:
    //! every arrow shows at a good length on screen.
    void closeUp()
    {
        view()->render();
        vtkHairStylingAxes* axes = view()->stylingAxes();
        double o[3];
        axes->GetOrigin(o);
        const hair::StylingFrame& f = axes->GetFrame();
        const glm::dvec3 sight = glm::normalize(f.axes[0] + f.axes[1] + f.axes[2]);
        const glm::dvec3 eye = glm::dvec3(o[0], o[1], o[2]) + 20.0 * axes->GetLength() * sight;
        vtkCamera* camera = renderer()->GetActiveCamera();
        camera->SetFocalPoint(o);
        camera->SetPosition(eye.x, eye.y, eye.z);
        camera->SetViewUp(f.axes[1].x, f.axes[1].y, f.axes[1].z);
        camera->SetViewAngle(30.0);
        renderer()->ResetCameraClippingRange();
        view()->render();
    }

    void selectPoint(std::size_t index, hair::StylingAxis axis)
    {
        view()->selectWisp(wisp_);
        view()->selectControlPoint(index);
        view()->setActiveAxis(axis);
        QCOMPARE(view()->selectedControlPoint(), std::optional<std::size_t>(index));
    }

    std::unique_ptr<QTemporaryDir> tmp_;
    std::unique_ptr<StyleSession> session_;
    std::unique_ptr<MainWindow> window_;
    apptest::DialogCloser dialogCloser_;
    std::uint32_t wisp_{0};

private slots:
    void initTestCase()
    {
        APPTEST_REQUIRE_WINDOW("the VTK view needs");
        tmp_ = std::make_unique<QTemporaryDir>();
        QVERIFY(tmp_->isValid());
        apptest::isolateSettings(*tmp_, "test_shaping");
        dialogCloser_.start(100);

        session_ = std::make_unique<StyleSession>();
        session_->newStyle(StyleSession::loadDefaultHead());
        // A wisp on the crown: its new key strand grows straight along the scalp normal, where
        // the default styling frame's normal arrow is least well defined.
        const hair::Head& head = session_->head();
        std::vector<std::uint32_t> scalp = head.scalp_triangles();
        const glm::dvec3 crown(2.0, 12.0, 0.0);
        std::sort(scalp.begin(), scalp.end(), [&](std::uint32_t a, std::uint32_t b) {
            return glm::length(hair::triangle_centroid(head.mesh(), a) - crown) <
                   glm::length(hair::triangle_centroid(head.mesh(), b) - crown);
        });
        const auto id = session_->createWisp({scalp.begin(), scalp.begin() + 6});
        QVERIFY(id);
        wisp_ = *id;
        QCOMPARE(wisp().control_points.size(), std::size_t{4});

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

    void dragsAlongTheNormalArrowKeepItsDirection()
    {
        const std::size_t tip = wisp().control_points.size() - 1;
        selectPoint(tip, hair::StylingAxis::Normal);
        closeUp();
        const hair::StyleDocument start = session_->document();
        const int steps = undo()->index();
        glm::dvec3 arrow = view()->stylingAxes()->GetFrame().axis(hair::StylingAxis::Normal);
        constexpr int drags = 4;
        for (int d = 1; d <= drags; ++d)
        {
            const glm::dvec3 from = point(tip);
            dragHandleTo(tip, alongActiveArrow(tip, 25.0));
            const glm::dvec3 moved = point(tip) - from;
            QVERIFY2(glm::length(moved) > 0.0, qPrintable(QString("drag %1 moved nothing").arg(d)));
            // Along the arrow as it was.
            QVERIFY(glm::length(moved - glm::dot(moved, arrow) * arrow) <=
                    1e-9 * glm::length(moved));
            QVERIFY(glm::dot(moved, arrow) > 0.0);
            view()->render();
            const glm::dvec3 now =
                view()->stylingAxes()->GetFrame().axis(hair::StylingAxis::Normal);
            const double turned = angleBetween(arrow, now);
            qInfo("drag %d: moved %.4g cm, the active arrow turned %.4g degrees", d,
                  glm::length(moved), turned * 180.0 / M_PI);
            QVERIFY2(turned < 1.0 * M_PI / 180.0,
                     qPrintable(QString("drag %1 turned the active arrow by %2 degrees")
                                    .arg(d)
                                    .arg(turned * 180.0 / M_PI)));
            // What the arrows show is the document's frame (turning it later turns this one).
            const glm::dvec3 inDocument =
                hair::styling_frame(wisp(), session_->head(), tip).axis(hair::StylingAxis::Normal);
            QVERIFY(glm::length(inDocument - now) < 1e-12);
            arrow = now;
        }
        QCOMPARE(undo()->index(), steps + drags);
        for (int d = 0; d < drags; ++d)
            undo()->undo();
        QVERIFY(session_->document() == start);
    }

    void ctrlDragMovesThePointFreelyInTheScreenPlaneUnderTheCursor()
    {
        const std::size_t index = 2;
        selectPoint(index, hair::StylingAxis::Normal);
        closeUp();
        const hair::StyleDocument start = session_->document();
        const int steps = undo()->index();
        const glm::dvec3 from = point(index);
        const glm::dvec3 arrow = view()->stylingAxes()->GetFrame().axis(hair::StylingAxis::Normal);
        // 40 pixels across the arrow's screen image: off any arrow.
        const glm::dvec2 a = toDisplay(from);
        const glm::dvec2 along = glm::normalize(toDisplay(from + arrow) - a);
        const QPoint end = toQt(a + 40.0 * glm::dvec2(-along.y, along.x));
        double dop[3];
        renderer()->GetActiveCamera()->GetDirectionOfProjection(dop);
        dragHandleTo(index, end, Qt::ControlModifier);

        const glm::dvec3 to = point(index);
        const glm::dvec3 moved = to - from;
        qInfo("ctrl-drag moved %.4g cm, %.3g off the arrow's line", glm::length(moved),
              glm::length(moved - glm::dot(moved, arrow) * arrow));
        // Under the cursor where it was released, in the plane through it facing the camera, off
        // the arrow it would have been held to.
        view()->render();
        const glm::dvec2 shown = toDisplay(to);
        const glm::dvec2 released = toVtk(end);
        QVERIFY2(glm::length(shown - released) < 1.0,
                 qPrintable(QString("the point is at (%1, %2), the cursor at (%3, %4)")
                                .arg(shown.x)
                                .arg(shown.y)
                                .arg(released.x)
                                .arg(released.y)));
        QVERIFY(std::abs(glm::dot(moved, glm::dvec3(dop[0], dop[1], dop[2]))) <
                1e-9 * glm::length(moved));
        QVERIFY(glm::length(moved - glm::dot(moved, arrow) * arrow) > 0.5 * glm::length(moved));
        // The neighbours stayed (proportional editing is off), one undo step.
        QCOMPARE(point(1), start.find_wisp(wisp_)->control_points[1].position);
        QCOMPARE(point(3), start.find_wisp(wisp_)->control_points[3].position);
        QCOMPARE(undo()->index(), steps + 1);
        QCOMPARE(undo()->undoText(), QString("Move Control Point"));

        // The next plain drag is held to the arrow again.
        const glm::dvec3 arrow2 = view()->stylingAxes()->GetFrame().axis(hair::StylingAxis::Normal);
        const glm::dvec3 from2 = point(index);
        dragHandleTo(index, alongActiveArrow(index, 20.0));
        const glm::dvec3 moved2 = point(index) - from2;
        QVERIFY(glm::length(moved2) > 0.0);
        QVERIFY(glm::length(moved2 - glm::dot(moved2, arrow2) * arrow2) <=
                1e-9 * glm::length(moved2));
        undo()->undo();
        undo()->undo();
        QVERIFY(session_->document() == start);
    }

    void shiftDragStaysOnTheActiveArrow()
    {
        // Shift is the turn's 15° snap; on the handle it must not switch to VTK's own
        // world-axis constraint, which would leave the arrow.
        const std::size_t index = 2;
        selectPoint(index, hair::StylingAxis::Normal);
        closeUp();
        const hair::StyleDocument start = session_->document();
        const glm::dvec3 arrow = view()->stylingAxes()->GetFrame().axis(hair::StylingAxis::Normal);
        const glm::dvec3 from = point(index);
        dragHandleTo(index, alongActiveArrow(index, 30.0), Qt::ShiftModifier);
        const glm::dvec3 moved = point(index) - from;
        qInfo("shift-drag moved %.4g cm, %.3g off the arrow", glm::length(moved),
              glm::length(moved - glm::dot(moved, arrow) * arrow));
        QVERIFY(glm::length(moved) > 0.0);
        QVERIFY(glm::length(moved - glm::dot(moved, arrow) * arrow) <= 1e-9 * glm::length(moved));
        undo()->undo();
        QVERIFY(session_->document() == start);
    }

    void proportionalEditingMovesTheNeighboursWithTheFalloffInOneUndoStep()
    {
        QAction* toggle = window_->action("actionProportionalEditing");
        QVERIFY(toggle);
        auto* radius = window_->findChild<QDoubleSpinBox*>("proportionalRadius");
        QVERIFY(radius);
        QVERIFY(!toggle->isChecked()); // off by default
        QVERIFY(!view()->isProportionalEditing());
        QCOMPARE(radius->suffix(), QString(" cm"));
        radius->setValue(1.5);
        QCOMPARE(view()->proportionalRadius(), 1.5);

        const std::size_t index = 2;
        selectPoint(index, hair::StylingAxis::Normal);
        closeUp();
        // O with the 3D view focused turns it on, as in Blender (a shortcut of the active window).
        window_->activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(window_.get()));
        vtkWidget()->setFocus();
        QTest::keyClick(vtkWidget(), Qt::Key_O);
        QVERIFY(toggle->isChecked());
        QVERIFY(view()->isProportionalEditing());
        QCOMPARE(QSettings().value("editing/proportional").toBool(), true);
        QCOMPARE(QSettings().value("editing/proportionalRadiusCm").toDouble(), 1.5);

        const hair::StyleDocument start = session_->document();
        std::vector<glm::dvec3> before;
        for (const hair::ControlPoint& c : wisp().control_points)
            before.push_back(c.position);
        const int steps = undo()->index();
        dragHandleTo(index, alongActiveArrow(index, 30.0));

        const glm::dvec3 d = point(index) - before[index];
        QVERIFY(glm::length(d) > 0.0);
        // Every point where libhair's falloff over the arc length from the drag's start puts it
        // (1.5 cm on this centimetre head), the root where it was.
        const std::vector<glm::dvec3> expected =
            hair::edit::proportional_move(before, index, d, 1.5);
        for (std::size_t i = 0; i < before.size(); ++i)
            QVERIFY2(glm::length(point(i) - expected[i]) < 1e-12,
                     qPrintable(QString("control point %1").arg(i)));
        QCOMPARE(point(0), before[0]);
        const double arc1 = glm::length(before[2] - before[1]);
        qInfo("point 2 moved %.4g cm, point 1 (%.3g cm away) %.4g, point 3 %.4g", glm::length(d),
              arc1, glm::length(point(1) - before[1]), glm::length(point(3) - before[3]));
        QVERIFY(arc1 < 1.5); // a neighbour within the radius: it moved, by less
        QVERIFY(glm::length(point(1) - before[1]) > 0.0);
        QVERIFY(glm::length(point(1) - before[1]) < glm::length(d));
        QCOMPARE(undo()->index(), steps + 1);
        QCOMPARE(undo()->undoText(), QString("Move Control Point"));
        undo()->undo();
        QVERIFY(session_->document() == start);

        // O again turns it off; a drag then moves only the point.
        QTest::keyClick(vtkWidget(), Qt::Key_O);
        QVERIFY(!toggle->isChecked());
        QCOMPARE(QSettings().value("editing/proportional").toBool(), false);
        dragHandleTo(index, alongActiveArrow(index, 30.0));
        QVERIFY(point(index) != before[index]);
        QCOMPARE(point(1), before[1]);
        QCOMPARE(point(3), before[3]);
        undo()->undo();
        QVERIFY(session_->document() == start);
    }

    void theProportionalSettingsAreKeptForTheNextWindow()
    {
        window_->action("actionProportionalEditing")->setChecked(true);
        window_->findChild<QDoubleSpinBox*>("proportionalRadius")->setValue(3.25);
        MainWindow next(session_.get());
        QVERIFY(next.action("actionProportionalEditing")->isChecked());
        QVERIFY(next.view()->isProportionalEditing());
        QCOMPARE(next.findChild<QDoubleSpinBox*>("proportionalRadius")->value(), 3.25);
        QCOMPARE(next.view()->proportionalRadius(), 3.25);
        window_->action("actionProportionalEditing")->setChecked(false);
    }
};

QTEST_MAIN(TestShaping)
#include "test_shaping.moc"
