// A full style on a real head in the real window (xcb under Xvfb), issue 13: File > Import Head...
// (the ICT FaceKit head, in cm), Tools > Fill Scalp..., comb strokes with the Brush tool on the
// view, curl on two wisps in the Wisp Parameters dock, and File > Save, each user action counted:
// at most 15. Then the saved style is read back and checked (wisps, scalp coverage, the combed
// and curled wisps) and the hair is measured against the head (no member point inside). With
// HAIR_WRITE_SCREENSHOT=<path> the lit view (key strands hidden) is saved there (the README's
// picture, docs/images/full_style_ict.png). The suite skips without a display, and when the
// shared ICT head is absent.
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <set>
#include <vector>

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QDir>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QMouseEvent>
#include <QScrollArea>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTimer>
#include <QUndoStack>
#include <QVTKOpenGLNativeWidget.h>
#include <QtTest>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkRenderer.h>

#include "FillScalpDialog.h"
#include "HairView.h"
#include "MainWindow.h"
#include "StyleSession.h"
#include "WispListDock.h"
#include "WispParamsDock.h"
#include "window_fixtures.h"
#include "hair/analysis/head_penetration.h"
#include "hair/style/open_style.h"
#include "hair/style/style_document.h"

namespace {

constexpr int kLongWorkMs = 120000;
constexpr int kMaxActions = 15;
//! Of each wisp's strands, the first this fraction is measured against the head (Debug time).
constexpr double kMeasuredFraction = 0.25;

QString ictHeadPath()
{
    return QStringLiteral(HAIR_TEST_SHARED_HEADS "/ict_facekit/ict_head_skin.obj");
}

} // namespace

class TestFullStyle : public QObject
{
    Q_OBJECT

private:
    HairView* view() const { return window_->view(); }
    QVTKOpenGLNativeWidget* vtkWidget() const { return view()->vtkWidget(); }
    vtkRenderer* renderer() const { return view()->renderer(); }
    double dpr() const { return vtkWidget()->devicePixelRatioF(); }
    int vtkHeight() const { return vtkWidget()->renderWindow()->GetSize()[1]; }

    //! One user action: counted and named in the log.
    void act(const QString& what)
    {
        actions_ << what;
        qInfo("action %d (at %.1f s): %s", static_cast<int>(actions_.size()),
              static_cast<double>(clock_.elapsed()) / 1000.0, qPrintable(what));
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

    //! A comb stroke: presses at `from`, moves in steps to `to` (Qt pixels), releases there.
    void stroke(const QPoint& from, const QPoint& to, int steps = 10)
    {
        QTest::mousePress(vtkWidget(), Qt::LeftButton, Qt::NoModifier, from);
        for (int s = 1; s <= steps; ++s)
        {
            const QPoint q = from + (to - from) * s / steps;
            QMouseEvent move(QEvent::MouseMove, QPointF(q), QPointF(vtkWidget()->mapToGlobal(q)),
                             Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
            QApplication::sendEvent(vtkWidget(), &move);
        }
        QTest::mouseRelease(vtkWidget(), Qt::LeftButton, Qt::NoModifier, to);
    }

    void pressShortcut(Qt::Key key, Qt::KeyboardModifiers modifiers)
    {
        window_->activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(window_.get()));
        vtkWidget()->setFocus();
        QTest::keyClick(vtkWidget(), key, modifiers);
    }

    //! Runs `start` (which opens modal dialogs and returns when they are done) while `answer`
    //! handles each modal dialog as it appears (it returns false for one it does not expect,
    //! which is then closed and named in `unexpected_`).
    void withDialogs(const std::function<void()>& start,
                     const std::function<bool(QWidget*)>& answer)
    {
        dialogCloser_.stop();
        QTimer timer;
        connect(&timer, &QTimer::timeout, this, [&] {
            QWidget* modal = QApplication::activeModalWidget();
            if (!modal || qobject_cast<QProgressDialog*>(modal))
                return;
            if (!answer(modal))
            {
                const auto* box = qobject_cast<QMessageBox*>(modal);
                unexpected_ << modal->windowTitle() + ": " + (box ? box->text() : QString());
                modal->close();
            }
        });
        timer.start(50);
        start();
        timer.stop();
        dialogCloser_.start(100);
    }

    //! A file dialog answered with `path`: the name typed in and Open/Save (as test_main_window:
    //! the name box must not have the focus for selectFile to write into it).
    static void chooseFile(QFileDialog* files, const QString& path)
    {
        if (QWidget* focused = files->focusWidget())
            focused->clearFocus();
        files->selectFile(path);
        QMetaObject::invokeMethod(files, "accept");
    }

    //! Clicks the wisp list's row of `id` (selects the wisp: the Wisp Parameters dock shows it).
    void clickWispRow(std::uint32_t id)
    {
        auto* dock = window_->findChild<WispListDock*>();
        auto* table = window_->findChild<QTableWidget*>("wispTable");
        QVERIFY(dock && table);
        const int row = dock->rowOf(id);
        QVERIFY(row >= 0);
        QTableWidgetItem* item = table->item(row, WispListDock::NameColumn);
        table->scrollToItem(item);
        QTest::mouseClick(table->viewport(), Qt::LeftButton, Qt::NoModifier,
                          table->visualItemRect(item).center());
        QCOMPARE(view()->selectedWisp(), std::optional<std::uint32_t>(id));
    }

    void clickCurl()
    {
        // The Wisp Parameters dock's (the Style Settings dock has a Curl of the defaults too).
        auto* dock = window_->findChild<WispParamsDock*>();
        QVERIFY(dock);
        auto* curl = dock->findChild<QCheckBox*>("curlEnabled");
        QVERIFY(curl && curl->isEnabled());
        for (QWidget* w = curl->parentWidget(); w; w = w->parentWidget())
            if (auto* scroll = qobject_cast<QScrollArea*>(w))
            {
                scroll->ensureWidgetVisible(curl);
                break;
            }
        QVERIFY(!curl->isChecked());
        QTest::mouseClick(curl, Qt::LeftButton, Qt::NoModifier, QPoint(8, curl->height() / 2));
        QVERIFY(curl->isChecked());
    }

    std::unique_ptr<QTemporaryDir> tmp_;
    std::unique_ptr<StyleSession> session_;
    std::unique_ptr<MainWindow> window_;
    apptest::DialogCloser dialogCloser_;
    QStringList actions_;
    QElapsedTimer clock_;
    QStringList unexpected_;

private slots:
    void initTestCase()
    {
        APPTEST_REQUIRE_WINDOW("the VTK view needs");
        if (!QFileInfo::exists(ictHeadPath()))
            QSKIP(qPrintable("the ICT FaceKit head is not there: " + ictHeadPath()));
        tmp_ = std::make_unique<QTemporaryDir>();
        QVERIFY(tmp_->isValid());
        apptest::isolateSettings(*tmp_, "test_full_style");
        dialogCloser_.start(100);

        session_ = std::make_unique<StyleSession>();
        session_->newStyle(StyleSession::loadDefaultHead());
        window_ = std::make_unique<MainWindow>(session_.get());
        window_->resize(1280, 800);
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        QTRY_VERIFY(vtkWidget()->renderWindow()->GetSize()[0] > 100);
    }

    void cleanup()
    {
        QVERIFY2(dialogCloser_.texts.isEmpty(), qPrintable(dialogCloser_.texts.join("\n")));
        QVERIFY2(unexpected_.isEmpty(), qPrintable(unexpected_.join("\n")));
    }

    void cleanupTestCase()
    {
        window_.reset();
        session_.reset();
    }

    void aFullStyleOnTheIctHeadInFifteenActions()
    {
        const QString head = ictHeadPath();
        clock_.start();

        // 1-3. File > Import Head..., the head chosen in the file dialog, its units (cm) OK.
        bool askedUnits = false;
        act("File > Import Head...");
        withDialogs([&] { window_->action("actionImportHead")->trigger(); },
                    [&](QWidget* modal) {
                        if (auto* files = qobject_cast<QFileDialog*>(modal))
                        {
                            act("Import Head dialog: ict_head_skin.obj, Open");
                            chooseFile(files, head);
                            return true;
                        }
                        if (auto* input = qobject_cast<QInputDialog*>(modal))
                        {
                            askedUnits = true;
                            if (input->textValue() != "cm")
                                return false;
                            act("Head Units dialog: cm, OK");
                            input->accept();
                            return true;
                        }
                        return false;
                    });
        QVERIFY2(unexpected_.isEmpty(), qPrintable(unexpected_.join("\n")));
        QVERIFY(askedUnits);
        QCOMPARE(QFileInfo(QString::fromStdString(session_->document().head.path)).fileName(),
                 QStringLiteral("ict_head_skin.obj"));
        QCOMPARE(session_->head().units().cm_per_unit, 1.0);
        QVERIFY(session_->document().wisps.empty());
        const std::vector<std::uint32_t> scalp = session_->head().scalp_triangles();
        QVERIFY(!scalp.empty()); // the *_scalp_vertices.txt sidecar, found by itself

        // 4-6. Tools > Fill Scalp..., a length of 15 cm, OK (the dialog's 400 wisps kept).
        act("Tools > Fill Scalp...");
        dialogCloser_.stop();
        window_->action("actionFillScalp")->trigger();
        FillScalpDialog* dialog = window_->fillScalpDialog();
        QVERIFY(dialog);
        QCOMPARE(dialog->options().wisps, 400);
        act("Fill Scalp dialog: key strand length 15 cm");
        dialog->setLengthCm(15.0);
        QTRY_VERIFY_WITH_TIMEOUT(dialog->isPreviewCurrent(), kLongWorkMs);
        QVERIFY2(dialog->errorText().isEmpty(), qPrintable(dialog->errorText()));
        const int steps = session_->undoStack()->index();
        act("Fill Scalp dialog: OK");
        dialogCloser_.start(100);
        dialog->accept();
        QTRY_VERIFY(!window_->fillScalpDialog());
        QTRY_VERIFY_WITH_TIMEOUT(session_->undoStack()->index() == steps + 1 ||
                                     !dialogCloser_.texts.isEmpty(),
                                 kLongWorkMs);
        QVERIFY2(dialogCloser_.texts.isEmpty(), qPrintable(dialogCloser_.texts.join("\n")));
        QCOMPARE(session_->document().wisps.size(), std::size_t{400});
        view()->render();

        // 7-10. Curl on a wisp at the back and one at the side: its row clicked in the wisp
        // list, then Curl in the Wisp Parameters dock's Shape group.
        const hair::StyleDocument& filled = session_->document();
        std::vector<std::uint32_t> curled;
        for (std::size_t i : {filled.wisps.size() / 3, 2 * filled.wisps.size() / 3})
            curled.push_back(filled.wisps[i].id);
        for (std::uint32_t id : curled)
        {
            act(QString("Wisp list: click %1")
                    .arg(QString::fromStdString(filled.find_wisp(id)->name)));
            clickWispRow(id);
            act("Wisp Parameters > Shape: Curl on");
            clickCurl();
            QVERIFY(session_->wisp(id)->params.shape.curl.enabled);
        }

        // 11. B: the Brush tool, combing.
        act("B (Brush tool, Comb)");
        pressShortcut(Qt::Key_B, Qt::NoModifier);
        QCOMPARE(view()->tool(), HairView::Tool::Brush);
        QCOMPARE(view()->brushKind(), hair::edit::BrushKind::Comb);

        // 12-13. Comb strokes across key strand tips the default camera sees near the middle of
        // the view, sideways on the screen.
        view()->selectWisp(std::nullopt);
        view()->render();
        const hair::StyleDocument beforeComb = session_->document();
        const int width = vtkWidget()->renderWindow()->GetSize()[0];
        std::set<std::uint32_t> combed;
        for (int s = 0; s < 2; ++s)
        {
            // The tip nearest a target point of the view (left and right of the middle).
            const glm::dvec2 target(width * (s == 0 ? 0.42 : 0.58), vtkHeight() * 0.55);
            const hair::Wisp* best = nullptr;
            double bestDistance = 1e300;
            for (const hair::Wisp& w : session_->document().wisps)
            {
                const double d = glm::length(toDisplay(w.control_points.back().position) - target);
                if (d < bestDistance)
                {
                    bestDistance = d;
                    best = &w;
                }
            }
            QVERIFY(best);
            const QPoint press = toQt(toDisplay(best->control_points.back().position));
            const hair::StyleDocument before = session_->document();
            act(QString("Comb stroke %1 on the view").arg(s + 1));
            stroke(press, press + QPoint(s == 0 ? -70 : 70, 30));
            int moved = 0;
            for (const hair::Wisp& w : session_->document().wisps)
                if (w.control_points != before.find_wisp(w.id)->control_points)
                {
                    ++moved;
                    combed.insert(w.id);
                }
            qInfo("comb stroke %d moved the key strands of %d wisps", s + 1, moved);
            QVERIFY2(moved > 0, "the stroke combed no key strand");
        }

        // 14-15. File > Save (Ctrl+S): a new style, so the Save dialog, answered with a name.
        const QString path = tmp_->filePath("ict_full_style.json");
        act("Ctrl+S (File > Save)");
        withDialogs([&] { pressShortcut(Qt::Key_S, Qt::ControlModifier); },
                    [&](QWidget* modal) {
                        auto* files = qobject_cast<QFileDialog*>(modal);
                        if (!files)
                            return false;
                        act("Save dialog: ict_full_style.json, Save");
                        chooseFile(files, path);
                        return true;
                    });
        QVERIFY2(unexpected_.isEmpty(), qPrintable(unexpected_.join("\n")));
        QTRY_VERIFY(!session_->isDirty());
        QCOMPARE(session_->filePath(), path);

        qInfo("%d user actions:\n  %s", static_cast<int>(actions_.size()),
              qPrintable(actions_.join("\n  ")));
        QVERIFY2(actions_.size() <= kMaxActions,
                 qPrintable(QString("%1 user actions").arg(actions_.size())));

        // The saved style, read back on its head.
        const hair::StyleOnHead saved = hair::open_style(path.toStdString());
        QCOMPARE(saved.doc.wisps.size(), std::size_t{400});
        QVERIFY(saved.doc.wisps == session_->document().wisps);
        std::set<std::uint32_t> covered;
        for (const hair::Wisp& w : saved.doc.wisps)
            covered.insert(w.triangles.begin(), w.triangles.end());
        double area = 0.0;
        for (std::uint32_t t : covered)
            area += saved.head.triangle_areas()[t];
        const double coverage = area / saved.head.scalp_area();
        qInfo("the wisps cover %.2f%% of the scalp (%.1f cm^2)", 100.0 * coverage,
              saved.head.scalp_area_cm2());
        QVERIFY(coverage >= 0.99);
        // The combed key strands are saved combed; the curled wisps curled.
        QVERIFY(!combed.empty());
        for (std::uint32_t id : combed)
            QVERIFY(saved.doc.find_wisp(id)->control_points !=
                    beforeComb.find_wisp(id)->control_points);
        for (std::uint32_t id : curled)
            QVERIFY(saved.doc.find_wisp(id)->params.shape.curl.enabled);
        std::size_t curledCount = 0;
        for (const hair::Wisp& w : saved.doc.wisps)
            curledCount += w.params.shape.curl.enabled ? 1 : 0;
        QCOMPARE(curledCount, curled.size());

        // The picture, lit (the default shading), when asked for.
        QCOMPARE(view()->hairShading().mode, hairvtk::HairShadingSettings::Mode::Lit);
        QVERIFY(window_->action("actionShadingLit")->isChecked());
        const QByteArray out = qgetenv("HAIR_WRITE_SCREENSHOT");
        if (!out.isEmpty())
        {
            // The hair alone in the picture: View > Show Key Strands off (a look at the result,
            // not one of the actions that make the style).
            window_->action("actionShowKeys")->trigger();
            QVERIFY(!window_->action("actionShowKeys")->isChecked());
            view()->render();
            const QImage image = view()->grabImage();
            QVERIFY(!image.isNull());
            QVERIFY2(image.save(QString::fromLocal8Bit(out)), out.constData());
            qInfo("the view saved to %s", out.constData());
        }

        // No hair inside the head: the member points of the session's strands, every wisp's
        // first kMeasuredFraction of them (the strands a preview at that fraction generates).
        const hair::Head& onHead = session_->head();
        hair::HeadPenetration inside;
        QStringList wispsInside;
        std::size_t measured = 0;
        for (const hair::Wisp& w : session_->document().wisps)
        {
            const hair::HairStrands& strands = session_->strands(w.id);
            const auto count = static_cast<std::size_t>(
                std::ceil(kMeasuredFraction * static_cast<double>(strands.strand_count())));
            const hair::HeadPenetration p =
                hair::measure_head_penetration(strands, onHead, 0, count);
            measured += count;
            inside.points_checked += p.points_checked;
            inside.points_inside += p.points_inside;
            inside.deepest_cm = std::max(inside.deepest_cm, p.deepest_cm);
            if (p.points_inside == 0)
                continue;
            // Where: the strand and point (of its points) of the first one inside.
            QString where;
            for (std::size_t k = 0; k < count && where.isEmpty(); ++k)
            {
                const std::uint32_t begin = strands.strand_offsets[k];
                const std::uint32_t end = strands.strand_offsets[k + 1];
                for (std::uint32_t i = begin + 1; i < end && where.isEmpty(); ++i)
                {
                    const glm::dvec3 q(strands.points[3 * i], strands.points[3 * i + 1],
                                       strands.points[3 * i + 2]);
                    if (onHead.volume().signed_distance(q) < 0.0)
                        where = QString(", first: strand %1, point %2 of %3")
                                    .arg(k)
                                    .arg(i - begin)
                                    .arg(end - begin);
                }
            }
            wispsInside << QString("%1 (%2 points, %3 cm deep%4%5%6)")
                               .arg(QString::fromStdString(w.name))
                               .arg(p.points_inside)
                               .arg(p.deepest_cm, 0, 'f', 3)
                               .arg(w.params.shape.curl.enabled ? ", curled" : "")
                               .arg(combed.count(w.id) ? ", combed" : "")
                               .arg(where);
        }
        qInfo("%zu strands measured, %llu member points, %llu inside (deepest %.3f cm)", measured,
              static_cast<unsigned long long>(inside.points_checked),
              static_cast<unsigned long long>(inside.points_inside), inside.deepest_cm);
        QVERIFY(measured > 5000);
        QVERIFY(inside.points_checked > 0);
        QVERIFY2(inside.points_inside == 0,
                 qPrintable("member points inside the head in " + wispsInside.join(", ")));
    }
};

QTEST_MAIN(TestFullStyle)
#include "test_full_style.moc"
