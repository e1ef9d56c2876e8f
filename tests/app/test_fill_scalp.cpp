// Tools > Fill Scalp... in the real window (xcb under Xvfb): the dialog opens from the Tools
// menu, its preview follows the fields (debounced: a burst of changes is one preview), OK fills
// the scalp as ONE undo step that undoes and redoes whole, "fill only the free scalp" keeps the
// wisps there, and Cancel leaves the document untouched. Without a display the suite skips.
#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <vector>

#include <QAction>
#include <QApplication>
#include <QImage>
#include <QTemporaryDir>
#include <QUndoStack>
#include <QVTKOpenGLNativeWidget.h>
#include <QtTest>

#include <vtkGenericOpenGLRenderWindow.h>

#include "FillScalpDialog.h"
#include "HairView.h"
#include "MainWindow.h"
#include "StyleSession.h"
#include "window_fixtures.h"
#include "hair/geometry/mesh.h"
#include "hair/style/scalp_fill.h"
#include "hair/style/style_document.h"

namespace {

constexpr int kPreviewTimeoutMs = 60000;

//! Whether the picture has more than one colour (something was drawn).
bool hasContent(const QImage& image)
{
    const QRgb first = image.pixel(0, 0);
    for (int y = 0; y < image.height(); y += 3)
        for (int x = 0; x < image.width(); x += 3)
            if (image.pixel(x, y) != first)
                return true;
    return false;
}

} // namespace

class TestFillScalp : public QObject
{
    Q_OBJECT

private:
    QUndoStack* undo() const { return session_->undoStack(); }

    //! Opens the dialog. The closer of unexpected dialogs would close it too (it is window-modal):
    //! it pauses until the dialog is accepted or rejected (closeDialog).
    FillScalpDialog* openDialog()
    {
        dialogCloser_.stop();
        window_->action("actionFillScalp")->trigger();
        return window_->fillScalpDialog();
    }

    void closeDialog(FillScalpDialog* dialog, bool accept)
    {
        dialogCloser_.start(100);
        if (accept)
            dialog->accept();
        else
            dialog->reject();
    }

    std::unique_ptr<QTemporaryDir> tmp_;
    std::unique_ptr<StyleSession> session_;
    std::unique_ptr<MainWindow> window_;
    apptest::DialogCloser dialogCloser_;
    std::uint32_t mine_{0};

private slots:
    void initTestCase()
    {
        APPTEST_REQUIRE_WINDOW("the VTK view needs");
        tmp_ = std::make_unique<QTemporaryDir>();
        QVERIFY(tmp_->isValid());
        apptest::isolateSettings(*tmp_, "test_fill_scalp");
        dialogCloser_.start(100);

        session_ = std::make_unique<StyleSession>();
        session_->newStyle(StyleSession::loadDefaultHead());
        // One wisp of the user's, for "fill only the scalp no wisp covers".
        const std::vector<std::uint32_t>& scalp = session_->head().scalp_triangles();
        const auto id = session_->createWisp({scalp.begin(), scalp.begin() + 150});
        QVERIFY(id);
        mine_ = *id;

        window_ = std::make_unique<MainWindow>(session_.get());
        window_->resize(1200, 800);
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        QTRY_VERIFY(window_->view()->vtkWidget()->renderWindow()->GetSize()[0] > 100);
    }

    void cleanup()
    {
        QVERIFY2(dialogCloser_.texts.isEmpty(), qPrintable(dialogCloser_.texts.join("\n")));
        if (FillScalpDialog* dialog = window_->fillScalpDialog())
            closeDialog(dialog, false);
    }

    void cleanupTestCase()
    {
        window_.reset();
        session_.reset();
    }

    void toolsMenuOffersFillScalp()
    {
        QAction* fill = window_->action("actionFillScalp");
        QVERIFY(fill);
        QCOMPARE(fill->text(), QStringLiteral("&Fill Scalp..."));
        QVERIFY(fill->isEnabled());
    }

    void previewFollowsTheFieldsOnceForABurstOfChanges()
    {
        FillScalpDialog* dialog = openDialog();
        QVERIFY(dialog);
        QTRY_VERIFY_WITH_TIMEOUT(dialog->isPreviewCurrent(), kPreviewTimeoutMs);
        QVERIFY(dialog->isVisible());
        QVERIFY(hasContent(dialog->previewImage()));
        const int before = dialog->previewCount();
        const QImage first = dialog->previewImage();
        dialog->setWispCount(40);
        dialog->setLengthCm(6.0);
        dialog->setParting(hair::PartingPreset::Left);
        QTRY_VERIFY_WITH_TIMEOUT(dialog->isPreviewCurrent(), kPreviewTimeoutMs);
        QCOMPARE(dialog->previewCount(), before + 1);
        QVERIFY(dialog->previewImage() != first);
        QCOMPARE(dialog->wisps().size(), std::size_t{40});
        closeDialog(dialog, false);
    }

    void okReplacesEveryWispAsOneUndoStep()
    {
        const hair::StyleDocument start = session_->document();
        const int steps = undo()->count();
        FillScalpDialog* dialog = openDialog();
        QVERIFY(dialog);
        QTRY_VERIFY_WITH_TIMEOUT(dialog->isPreviewCurrent(), kPreviewTimeoutMs);
        dialog->setWispCount(60);
        dialog->setLengthCm(5.0);
        dialog->setFlow(QStringLiteral("back"));
        dialog->setReplaceAll(true);
        QTRY_VERIFY_WITH_TIMEOUT(dialog->isPreviewCurrent(), kPreviewTimeoutMs);
        closeDialog(dialog, true);
        QTRY_VERIFY(!window_->fillScalpDialog());
        QTRY_COMPARE_WITH_TIMEOUT(undo()->count(), steps + 1, kPreviewTimeoutMs);

        const hair::StyleDocument& filled = session_->document();
        QCOMPARE(filled.wisps.size(), std::size_t{60});
        QVERIFY(!filled.find_wisp(mine_) || filled.find_wisp(mine_)->name != "wisp 1");
        std::set<std::uint32_t> seen;
        for (const hair::Wisp& w : filled.wisps)
        {
            QCOMPARE(QString::fromStdString(w.name), QStringLiteral("fill %1").arg(w.id));
            QVERIFY(session_->strands(w.id).strand_count() > 0);
            for (std::uint32_t t : w.triangles)
                QVERIFY2(seen.insert(t).second, "a triangle in two wisps");
        }
        QCOMPARE(seen.size(), session_->head().scalp_triangles().size());
        QCOMPARE(undo()->count(), steps + 1);
        QCOMPARE(undo()->undoText(), QStringLiteral("Fill Scalp"));

        undo()->undo();
        QVERIFY(session_->document() == start);
        QVERIFY(session_->wisp(mine_));
        undo()->redo();
        QCOMPARE(session_->document().wisps.size(), std::size_t{60});
        undo()->undo();
        QVERIFY(session_->document() == start);
    }

    void freeScalpKeepsTheWispsThere()
    {
        const hair::Wisp mine = *session_->wisp(mine_);
        FillScalpDialog* dialog = openDialog();
        QVERIFY(dialog);
        QTRY_VERIFY_WITH_TIMEOUT(dialog->isPreviewCurrent(), kPreviewTimeoutMs);
        dialog->setWispCount(25);
        dialog->setLengthCm(4.0);
        dialog->setReplaceAll(false);
        QTRY_VERIFY_WITH_TIMEOUT(dialog->isPreviewCurrent(), kPreviewTimeoutMs);
        // The index: the count still holds the fill undone above, which this push drops.
        const int steps = undo()->index();
        closeDialog(dialog, true);
        QTRY_VERIFY(!window_->fillScalpDialog());
        QTRY_VERIFY_WITH_TIMEOUT(undo()->index() == steps + 1 || !dialogCloser_.texts.isEmpty(),
                                 kPreviewTimeoutMs);
        QVERIFY2(dialogCloser_.texts.isEmpty(), qPrintable(dialogCloser_.texts.join("\n")));
        const hair::StyleDocument& doc = session_->document();
        QCOMPARE(doc.wisps.size(), std::size_t{26});
        QVERIFY(*session_->wisp(mine_) == mine);
        for (const hair::Wisp& w : doc.wisps)
            if (w.id != mine_)
                for (std::uint32_t t : w.triangles)
                    QVERIFY(std::find(mine.triangles.begin(), mine.triangles.end(), t) ==
                            mine.triangles.end());
        undo()->undo();
        QCOMPARE(session_->document().wisps.size(), std::size_t{1});
    }

    void aPaintedStripOfTrianglesIsADrawnParting()
    {
        // Without a selection the drawn parting is not offered, and says how to make one.
        {
            FillScalpDialog* dialog = openDialog();
            QVERIFY(dialog);
            QVERIFY(!dialog->setDrawnParting());
            QVERIFY2(dialog->drawnPartingError().contains("Select a strip"),
                     qPrintable(dialog->drawnPartingError()));
            closeDialog(dialog, false);
            QTRY_VERIFY(!window_->fillScalpDialog());
        }
        // A strip painted along x = +3 cm on top of the head (the selection): the fill parts
        // there, as libhair's fill with the line parting_line_from_triangles makes of it.
        const hair::Head& head = session_->head();
        std::vector<std::uint32_t> strip;
        double top = -1e300, bottom = 1e300;
        for (const glm::dvec3& p : head.mesh().positions)
        {
            top = std::max(top, p.y);
            bottom = std::min(bottom, p.y);
        }
        for (std::uint32_t t : head.scalp_triangles())
        {
            const glm::dvec3 c = hair::triangle_centroid(head.mesh(), t);
            if (std::abs(c.x - 3.0) < 0.35 && c.y > bottom + 0.75 * (top - bottom))
                strip.push_back(t);
        }
        QVERIFY(strip.size() > 50);
        window_->view()->setSelectedTriangles(strip);
        const hair::StyleDocument start = session_->document();
        FillScalpDialog* dialog = openDialog();
        QVERIFY(dialog);
        dialog->setWispCount(30);
        QVERIFY2(dialog->setDrawnParting(), qPrintable(dialog->drawnPartingError()));
        QCOMPARE(dialog->drawnParting(), hair::parting_line_from_triangles(head, strip));
        const hair::FillOptions options = dialog->options();
        QCOMPARE(options.parting_line, dialog->drawnParting());
        QTRY_VERIFY_WITH_TIMEOUT(dialog->isPreviewCurrent(), kPreviewTimeoutMs);
        const int steps = undo()->index();
        closeDialog(dialog, true);
        QTRY_VERIFY(!window_->fillScalpDialog());
        QTRY_VERIFY_WITH_TIMEOUT(undo()->index() == steps + 1 || !dialogCloser_.texts.isEmpty(),
                                 kPreviewTimeoutMs);
        QVERIFY2(dialogCloser_.texts.isEmpty(), qPrintable(dialogCloser_.texts.join("\n")));
        QVERIFY(session_->document().wisps ==
                hair::fill_wisps(start, head, options, hair::FillMode::ReplaceAll));
        hair::FillOptions preset = options;
        preset.parting_line.clear();
        preset.parting = hair::PartingPreset::Left;
        QVERIFY(session_->document().wisps !=
                hair::fill_wisps(start, head, preset, hair::FillMode::ReplaceAll));
        undo()->undo();
        QVERIFY(session_->document() == start);
        window_->view()->setSelectedTriangles({});
    }

    void cancelLeavesTheDocumentUntouched()
    {
        const hair::StyleDocument start = session_->document();
        const int steps = undo()->count();
        FillScalpDialog* dialog = openDialog();
        QVERIFY(dialog);
        QTRY_VERIFY_WITH_TIMEOUT(dialog->isPreviewCurrent(), kPreviewTimeoutMs);
        dialog->setWispCount(12);
        QTRY_VERIFY_WITH_TIMEOUT(dialog->isPreviewCurrent(), kPreviewTimeoutMs);
        closeDialog(dialog, false);
        QTRY_VERIFY(!window_->fillScalpDialog());
        QVERIFY(session_->document() == start);
        QCOMPARE(undo()->count(), steps);
    }
};

QTEST_MAIN(TestFillScalp)
#include "test_fill_scalp.moc"
