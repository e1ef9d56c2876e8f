// Tools > Fit Wisps to Reference... in the real window (issue 14; xcb under Xvfb): the action
// needs reference hair; the dialog offers K and the fit's settings and refuses more wisps than
// strands; the fit runs on a worker thread under a progress dialog that cancels, replaces the
// style as ONE undo step that undoes and redoes whole, shows the key strands over the reference,
// and fills the Comparison tab with the fit and libhair's own figures; a fit libhair refuses is
// reported and changes nothing. The reference is hair the generator made from a fill of the
// default head, so the fit with its true K should regenerate it closely.
//
// The slots run in order on one window. Without a display the suite skips.
#include <memory>
#include <vector>

#include <QAction>
#include <QApplication>
#include <QDir>
#include <QLabel>
#include <QProgressDialog>
#include <QPushButton>
#include <QSpinBox>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTimer>
#include <QUndoStack>
#include <QVTKOpenGLNativeWidget.h>
#include <QtTest>

#include <vtkGenericOpenGLRenderWindow.h>

#include "ComparisonPanel.h"
#include "FitWispsDialog.h"
#include "HairView.h"
#include "MainWindow.h"
#include "ReferenceHair.h"
#include "StatisticsDock.h"
#include "StyleSession.h"
#include "window_fixtures.h"
#include "hair/analysis/hair_compare.h"
#include "hair/fit/style_fit.h"
#include "hair/generation/wisp_generator.h"
#include "hair/io/hair_export.h"
#include "hair/style/scalp_fill.h"
#include "hair/style/style_document.h"
#include "hair/style/style_editing.h"
#include "hair/style/style_json.h"

namespace {

constexpr int kTrueWisps = 12;

} // namespace

class TestFitWisps : public QObject
{
    Q_OBJECT

private:
    QUndoStack* undo() const { return session_->undoStack(); }
    ReferenceHair* reference() const { return window_->referenceHair(); }
    QLabel* label(const char* name) const
    {
        auto* l = window_->statisticsDock()->comparisonPanel()->findChild<QLabel*>(
            QString::fromLatin1(name));
        if (!l)
            qFatal("no label %s", name);
        return l;
    }
    //! The options the tests fit with: the true K, a seed of their own.
    static hair::FitOptions trueK()
    {
        hair::FitOptions o;
        o.wisps = kTrueWisps;
        o.seed = 5;
        return o;
    }

    std::unique_ptr<QTemporaryDir> tmp_;
    std::unique_ptr<StyleSession> session_;
    std::unique_ptr<MainWindow> window_;
    apptest::DialogCloser dialogCloser_;
    hair::HairStrands truthHair_;
    QString referencePath_;
    std::string before_; //!< the user's style before any fit, serialised

private slots:
    void initTestCase()
    {
        APPTEST_REQUIRE_WINDOW("the VTK view needs");
        tmp_ = std::make_unique<QTemporaryDir>();
        QVERIFY(tmp_->isValid());
        apptest::isolateSettings(*tmp_, "test_fit_wisps");
        dialogCloser_.start(100);

        session_ = std::make_unique<StyleSession>();
        session_->newStyle(StyleSession::loadDefaultHead());
        // The user's style: one wisp of their own, which the fit replaces.
        const std::vector<std::uint32_t>& scalp = session_->head().scalp_triangles();
        QVERIFY(session_->createWisp({scalp.begin(), scalp.begin() + 40}));
        before_ = hair::serialize_style(session_->document());

        // The reference: a fill of the default head into 12 wisps, generated (30 strands/cm^2).
        hair::StyleDocument truth = hair::edit::new_document(session_->head(), "truth");
        truth.defaults.params.density = 30.0;
        hair::FillOptions fill;
        fill.wisps = kTrueWisps;
        fill.length_cm = 12.0;
        hair::fill_document(truth, session_->head(), fill, hair::FillMode::ReplaceAll);
        hair::generate_style(truth, session_->head(), truthHair_);
        referencePath_ = tmp_->filePath("truth.hair");
        hair::write_hair(truthHair_, session_->head().units(), referencePath_.toStdString());

        window_ = std::make_unique<MainWindow>(session_.get());
        window_->resize(1280, 900);
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        QTRY_VERIFY(window_->view()->vtkWidget()->renderWindow()->GetSize()[0] > 100);
    }

    void cleanup()
    {
        QVERIFY2(dialogCloser_.texts.isEmpty(), qPrintable(dialogCloser_.texts.join("\n")));
        if (FitWispsDialog* dialog = window_->fitWispsDialog())
        {
            dialogCloser_.start(100);
            dialog->reject();
        }
    }

    void cleanupTestCase()
    {
        window_.reset();
        session_.reset();
    }

    void theToolNeedsReferenceHair()
    {
        QAction* fit = window_->action("actionFitWisps");
        QVERIFY(fit);
        QCOMPARE(fit->text(), QStringLiteral("Fi&t Wisps to Reference..."));
        QVERIFY(!fit->isEnabled());
        QVERIFY(!window_->fitWispsToReference(trueK()));
        QVERIFY2(dialogCloser_.texts.size() == 1 &&
                     dialogCloser_.texts.front().contains("Import reference hair first"),
                 qPrintable(dialogCloser_.texts.join("\n")));
        dialogCloser_.texts.clear();
        QCOMPARE(hair::serialize_style(session_->document()), before_);

        QVERIFY(window_->importReferenceHair(referencePath_));
        QCOMPARE(reference()->strands()->strand_count(), truthHair_.strand_count());
        QVERIFY(fit->isEnabled());
    }

    void theDialogOffersKAndRefusesMoreWispsThanStrands()
    {
        dialogCloser_.stop(); // it would close the window-modal dialog too
        window_->action("actionFitWisps")->trigger();
        FitWispsDialog* dialog = window_->fitWispsDialog();
        QVERIFY(dialog);
        QVERIFY(dialog->isVisible());
        // K starts at the style's wisp count; every other field at hairgen fit's defaults.
        const hair::FitOptions shown = dialog->options();
        QCOMPARE(shown.wisps, 1);
        const hair::FitOptions defaults;
        QCOMPARE(shown.seed, defaults.seed);
        QCOMPARE(shown.root_tolerance_cm, defaults.root_tolerance_cm);
        QCOMPARE(shown.key_tolerance_cm, defaults.key_tolerance_cm);
        QCOMPARE(shown.restarts, defaults.restarts);
        QVERIFY(shown.key == defaults.key);
        QVERIFY(dialog->problem().isEmpty());

        auto* count = dialog->findChild<QSpinBox*>("fitWispCount");
        QVERIFY(count);
        count->setValue(static_cast<int>(truthHair_.strand_count()) + 1);
        QVERIFY2(dialog->problem().contains("a wisp needs a strand"),
                 qPrintable(dialog->problem()));
        dialog->accept(); // refused: stays open
        QVERIFY(dialog->isVisible());
        QCOMPARE(dialog->findChild<QLabel*>("fitStatus")->text(), dialog->problem());
        dialogCloser_.start(100);
        dialog->reject();
        QTRY_VERIFY(!window_->fitWispsDialog());
        QCOMPARE(undo()->count(), 1); // the user's wisp only
    }

    void aCancelledFitChangesNothing()
    {
        const int steps = undo()->count();
        apptest::ProgressHold hold(*window_, "fitProgress", 0.1);
        QTimer canceller;
        connect(&canceller, &QTimer::timeout, this, [&] {
            if (auto* dialog = window_->findChild<QProgressDialog*>("fitProgress");
                dialog && hold.held())
                dialog->cancel();
        });
        canceller.start(5);
        const bool fitted = window_->fitWispsToReference(trueK());
        canceller.stop();
        QVERIFY(hold.held());
        QVERIFY(!fitted);
        QCOMPARE(undo()->count(), steps);
        QCOMPARE(hair::serialize_style(session_->document()), before_);
        QVERIFY(!reference()->lastFit());
        QVERIFY2(window_->statusBar()->currentMessage().contains("Fit cancelled"),
                 qPrintable(window_->statusBar()->currentMessage()));
    }

    void aFitLibhairRefusesIsReportedAndChangesNothing()
    {
        hair::FitOptions o = trueK();
        o.wisps = static_cast<int>(truthHair_.strand_count()) + 1;
        QVERIFY(!window_->fitWispsToReference(o));
        QVERIFY2(dialogCloser_.texts.size() == 1 &&
                     dialogCloser_.texts.front().contains("Could not fit") &&
                     dialogCloser_.texts.front().contains("a wisp needs a strand"),
                 qPrintable(dialogCloser_.texts.join("\n")));
        dialogCloser_.texts.clear();
        QCOMPARE(hair::serialize_style(session_->document()), before_);
        QVERIFY(!reference()->lastFit());
    }

    void aFitReplacesTheStyleInOneUndoStepAndFillsTheComparisonTab()
    {
        const int steps = undo()->count();
        const std::string name = session_->document().name;
        QVERIFY(window_->fitWispsToReference(trueK()));
        QCOMPARE(undo()->count(), steps + 1);
        QCOMPARE(undo()->undoText(), QStringLiteral("Fit Wisps to Reference"));

        // The style is libhair's fit of the same reference on the same head, under the
        // document's own name.
        hair::FitOptions o = trueK();
        o.name = name;
        const hair::StyleFit expected =
            hair::fit_style(*reference()->strands(), session_->head(), o);
        const hair::StyleDocument& doc = session_->document();
        QCOMPARE(doc.name, name);
        QCOMPARE(doc.wisps.size(), std::size_t{kTrueWisps});
        QVERIFY(doc.wisps == expected.document.wisps);
        QCOMPARE(doc.seed, expected.document.seed);
        QVERIFY(doc.defaults == expected.document.defaults);
        QVERIFY(doc.collision == expected.document.collision);
        const std::string fitted = hair::serialize_style(doc);

        // The key strands over the reference: hair hidden, key strands and reference shown.
        QVERIFY(!window_->action("actionShowHair")->isChecked());
        QVERIFY(window_->action("actionShowKeys")->isChecked());
        QVERIFY(window_->action("actionShowReference")->isChecked());
        QVERIFY(window_->view()->isReferenceVisible());

        // The Comparison tab: the fit's summary and hair::compare_hair of the regenerated style.
        QCOMPARE(window_->statisticsDock()->currentTab(), 1);
        QVERIFY(reference()->isFitCurrent());
        QVERIFY(reference()->isComparisonCurrent());
        QCOMPARE(label("fitSummary")->property("value").toDouble(), double{kTrueWisps});
        QCOMPARE(label("fitSummary")->property("fitted").toULongLong(),
                 static_cast<qulonglong>(expected.report.fitted_strands));
        QVERIFY(label("fitSummary")->isVisible());
        hair::HairStrands regenerated;
        hair::generate_style(doc, session_->head(), regenerated);
        const hair::HairComparison c =
            hair::compare_hair(regenerated, *reference()->strands(), session_->head(),
                               window_->statisticsDock()->comparisonPanel()->compareOptions());
        const hair::HairComparison& shown = *reference()->comparison();
        QCOMPARE(shown.distances.symmetric.mean, c.distances.symmetric.mean);
        QVERIFY(c.point_match && shown.point_match);
        QCOMPARE(label("pointMatch")->property("value").toDouble(),
                 c.point_match->scores.front().f1);
        QCOMPARE(label("pointMatch")->property("recall_2").toDouble(),
                 c.point_match->scores[2].recall);
        // The true K on the model's own hair: the regenerated hair matches (issue 14's bound).
        QVERIFY2(c.point_match->scores.front().f1 >= 0.9,
                 qPrintable(QString::number(c.point_match->scores.front().f1)));
        QVERIFY2(window_->statusBar()->currentMessage().contains("Fitted 12 wisps"),
                 qPrintable(window_->statusBar()->currentMessage()));

        // One step: undo gives back the user's style whole, redo the fit whole.
        undo()->undo();
        QCOMPARE(hair::serialize_style(session_->document()), before_);
        QVERIFY(!reference()->isFitCurrent());
        QVERIFY(label("fitSummary")->text().contains("the style was edited since"));
        undo()->redo();
        QCOMPARE(hair::serialize_style(session_->document()), fitted);
        QCOMPARE(session_->totalStrandCount(), std::size_t{regenerated.strand_count()});
        window_->action("actionShowHair")->setChecked(true);
    }

    void theDialogsFitButtonFitsWithItsFields()
    {
        dialogCloser_.stop();
        window_->action("actionFitWisps")->trigger();
        FitWispsDialog* dialog = window_->fitWispsDialog();
        QVERIFY(dialog);
        // The last fit's options come back.
        QCOMPARE(dialog->options().wisps, kTrueWisps);
        QCOMPARE(dialog->options().seed, std::uint64_t{5});
        dialog->findChild<QSpinBox*>("fitWispCount")->setValue(6);
        const int steps = undo()->count();
        dialogCloser_.start(100);
        QTest::mouseClick(dialog->findChild<QPushButton*>("fitOk"), Qt::LeftButton);
        QTRY_VERIFY(!window_->fitWispsDialog());
        QTRY_VERIFY_WITH_TIMEOUT(undo()->count() == steps + 1 || !dialogCloser_.texts.isEmpty(),
                                 120000);
        QCOMPARE(session_->document().wisps.size(), std::size_t{6});
        QCOMPARE(reference()->lastFit()->options.wisps, 6);
        QTRY_VERIFY_WITH_TIMEOUT(reference()->isComparisonCurrent(), 120000);
        window_->action("actionShowHair")->setChecked(true);
    }
};

int main(int argc, char** argv)
{
    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    if (!apptest::haveDisplay())
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    TestFitWisps test;
    QTEST_SET_MAIN_SOURCE_PATH
    return QTest::qExec(&test, argc, argv);
}

#include "test_fit_wisps.moc"
