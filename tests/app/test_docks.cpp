// The docks drive the session: each committed widget change is one undoable session edit, and
// the widgets follow the session's signals.
#include <cmath>
#include <memory>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTableWidget>
#include <QtTest>

#include "hair/generation/key_strand.h"

#include "SavePath.h"
#include "SeedEdit.h"
#include "StyleSession.h"
#include "app_fixtures.h"
#include "StyleSettingsDock.h"
#include "WispListDock.h"
#include "WispParamsDock.h"

namespace {

using apptest::scalpTriangles;
using apptest::sharedDefaultHead;

template <class T>
T* child(QWidget* parent, const char* name)
{
    T* w = parent->findChild<T*>(QString::fromLatin1(name));
    if (!w)
        qFatal("no child %s", name);
    return w;
}

} // namespace

class TestDocks : public QObject
{
    Q_OBJECT

private slots:
    // Every Save... and Export... of the application (askSavePath) adds the format's extension
    // once: not again when the chosen name has it in any case.
    void savePathsTakeTheirExtensionOnce()
    {
        QCOMPARE(withExtension(QStringLiteral("/tmp/style"), QStringLiteral("json")),
                 QStringLiteral("/tmp/style.json"));
        QCOMPARE(withExtension(QStringLiteral("/tmp/Style.JSON"), QStringLiteral("json")),
                 QStringLiteral("/tmp/Style.JSON"));
        QCOMPARE(withExtension(QStringLiteral("/tmp/hair.obj"), QStringLiteral("usda")),
                 QStringLiteral("/tmp/hair.obj.usda"));
        QCOMPARE(withExtension(QStringLiteral("/tmp/a.json.csv"), QStringLiteral("csv")),
                 QStringLiteral("/tmp/a.json.csv"));
        QCOMPARE(withExtension(QStringLiteral("/tmp/plotpng"), QStringLiteral("png")),
                 QStringLiteral("/tmp/plotpng.png"));
    }

    void init()
    {
        session_ = std::make_unique<StyleSession>();
        session_->newStyle(sharedDefaultHead());
        a_ = *session_->createWisp(scalpTriangles(0, 40));
        b_ = *session_->createWisp(scalpTriangles(50, 10));
        session_->undoStack()->clear();
    }
    void cleanup() { session_.reset(); }

    void theDensitySpinBoxChangesTheWispThroughOneUndoStep()
    {
        WispParamsDock dock(session_.get());
        dock.setWisp(a_);
        auto* density = child<QDoubleSpinBox>(&dock, "density");
        QCOMPARE(density->value(), 120.0);
        QCOMPARE(density->suffix(), QString(" strands/cm²"));
        QCOMPARE(density->maximum(), 2000.0);
        const std::size_t before = session_->strands(a_).strand_count();
        const std::uint64_t bGenerations = session_->generationCount(b_);

        density->setValue(480.0);
        QCOMPARE(session_->wisp(a_)->params.density, 480.0);
        QCOMPARE(session_->undoStack()->count(), 1);
        QCOMPARE(session_->undoStack()->undoText(), QString("Change Density"));
        const std::size_t after = session_->strands(a_).strand_count();
        QVERIFY2(after > 3 * before, qPrintable(QString("%1 -> %2").arg(before).arg(after)));
        QCOMPARE(child<QLabel>(&dock, "strandCount")->text(), QString::number(after));
        QCOMPARE(session_->generationCount(b_), bGenerations);

        session_->undoStack()->undo();
        QCOMPARE(density->value(), 120.0);
        QCOMPARE(session_->strands(a_).strand_count(), before);
    }

    void theParamsDockShowsUnitsAndEditsEachField()
    {
        WispParamsDock dock(session_.get());
        dock.setWisp(a_);
        auto* lengthSd = child<QDoubleSpinBox>(&dock, "lengthSd");
        auto* maxOffset = child<QDoubleSpinBox>(&dock, "maxOffset");
        QCOMPARE(lengthSd->value(), 2.0); // 0.02 of the key length
        QCOMPARE(maxOffset->suffix(), QString(" cm"));
        lengthSd->setValue(10.0);
        QCOMPARE(session_->wisp(a_)->params.length_sd, 0.1);
        maxOffset->setValue(0.4);
        QCOMPARE(session_->wisp(a_)->params.max_offset, 0.4);
        child<QSpinBox>(&dock, "samplesPerSegment")->setValue(8);
        QCOMPARE(session_->wisp(a_)->params.samples_per_segment, 8);
        child<QComboBox>(&dock, "parameterization")->setCurrentIndex(1);
        QCOMPARE(session_->wisp(a_)->params.parameterization, hair::Parameterization::Centripetal);
        child<QComboBox>(&dock, "rootSampling")->setCurrentIndex(1);
        QCOMPARE(session_->wisp(a_)->params.root_sampling, hair::RootSampling::BlueNoise);
        auto* seed = child<SeedEdit>(&dock, "seed");
        seed->setText("18446744073709551615");
        emit seed->editingFinished();
        QCOMPARE(session_->wisp(a_)->seed, std::uint64_t{18446744073709551615ull});
        QCOMPARE(session_->undoStack()->count(), 6);
        // Untouched fields keep their exact values.
        QCOMPARE(session_->wisp(a_)->params.density, 120.0);
    }

    void theShapeGroupTurnsOperatorsOnAndEditsThemOneUndoStepEach()
    {
        WispParamsDock dock(session_.get());
        dock.setWisp(a_);
        auto* curl = child<QCheckBox>(&dock, "curlEnabled");
        auto* radius = child<QDoubleSpinBox>(&dock, "curlRadius");
        QVERIFY(!curl->isChecked());
        QVERIFY(!radius->isEnabled()); // with its operator
        QCOMPARE(radius->suffix(), QString(" cm"));
        const hair::PointBuffer before = session_->strands(a_).points;

        curl->setChecked(true);
        QVERIFY(session_->wisp(a_)->params.shape.curl.enabled);
        QCOMPARE(session_->undoStack()->count(), 1);
        QCOMPARE(session_->undoStack()->undoText(), QString("Change Curl"));
        QVERIFY(radius->isEnabled());
        QVERIFY(session_->strands(a_).points != before);

        radius->setValue(0.25);
        QCOMPARE(session_->wisp(a_)->params.shape.curl.radius, 0.25);
        child<QCheckBox>(&dock, "curlSharedPhase")->setChecked(true);
        QCOMPARE(session_->wisp(a_)->params.shape.curl.phase, hair::ShapePhase::Shared);
        child<QCheckBox>(&dock, "clumpEnabled")->setChecked(true);
        child<QDoubleSpinBox>(&dock, "clumpStrength")->setValue(60.0); // %
        QCOMPARE(session_->wisp(a_)->params.shape.clump.strength, 0.6);
        QCOMPARE(session_->undoStack()->undoText(), QString("Change Clump"));
        child<QDoubleSpinBox>(&dock, "twistTurns")->setValue(-0.5);
        QCOMPARE(session_->wisp(a_)->params.shape.twist.turns_per_cm, -0.5);
        QCOMPARE(session_->undoStack()->count(), 6);
        // Untouched fields keep their exact values.
        QCOMPARE(session_->wisp(a_)->params.shape.curl.pitch, hair::CurlOperator{}.pitch);
        QCOMPARE(session_->wisp(a_)->params.density, 120.0);

        while (session_->undoStack()->canUndo())
            session_->undoStack()->undo();
        QVERIFY(!curl->isChecked());
        QCOMPARE(radius->value(), hair::CurlOperator{}.radius);
        QCOMPARE(session_->wisp(a_)->params.shape, hair::ShapeOperators{});
        QVERIFY(session_->strands(a_).points == before); // the paper's model, bit for bit
    }

    void theParamsDockIsDisabledWithoutAWisp()
    {
        WispParamsDock dock(session_.get());
        QVERIFY(!dock.widget()->isEnabled());
        dock.setWisp(a_);
        QVERIFY(dock.widget()->isEnabled());
        QVERIFY(session_->deleteWisp(a_));
        QVERIFY(!dock.wisp());
        QVERIFY(!dock.widget()->isEnabled());
    }

    void renamingInTheListRenamesTheWisp()
    {
        WispListDock dock(session_.get());
        QTableWidget* table = child<QTableWidget>(&dock, "wispTable");
        QCOMPARE(table->rowCount(), 2);
        const int row = dock.rowOf(b_);
        QCOMPARE(row, 1);
        table->item(row, WispListDock::NameColumn)->setText("fringe");
        QCOMPARE(session_->wisp(b_)->name, std::string("fringe"));
        QCOMPARE(session_->undoStack()->undoText(), QString("Rename Wisp"));
        session_->undoStack()->undo();
        QCOMPARE(table->item(row, WispListDock::NameColumn)->text(),
                 QString::fromStdString(session_->wisp(b_)->name));
        // An empty name is refused and the old one shown again.
        table->item(row, WispListDock::NameColumn)->setText("");
        QCOMPARE(table->item(row, WispListDock::NameColumn)->text(),
                 QString::fromStdString(session_->wisp(b_)->name));
    }

    void theVisibilityCheckBoxTogglesWispVisibility()
    {
        WispListDock dock(session_.get());
        QTableWidget* table = child<QTableWidget>(&dock, "wispTable");
        QTableWidgetItem* visible = table->item(dock.rowOf(a_), WispListDock::VisibleColumn);
        QCOMPARE(visible->checkState(), Qt::Checked);
        visible->setCheckState(Qt::Unchecked);
        QVERIFY(!session_->isWispVisible(a_));
        QVERIFY(session_->isWispVisible(b_));
        session_->setWispVisible(a_, true);
        QCOMPARE(visible->checkState(), Qt::Checked);
        QCOMPARE(session_->undoStack()->count(), 0);
    }

    void theListShowsStrandCountsAndFollowsEdits()
    {
        WispListDock dock(session_.get());
        QTableWidget* table = child<QTableWidget>(&dock, "wispTable");
        QCOMPARE(table->item(dock.rowOf(a_), WispListDock::StrandsColumn)->text(),
                 QString::number(session_->strands(a_).strand_count()));
        const auto c = session_->mirrorWisp(a_);
        QVERIFY(c);
        QCOMPARE(table->rowCount(), 3);
        QCOMPARE(dock.rowOf(*c), 2);
        QVERIFY(session_->setWispColour(*c, {1.0f, 0.0f, 0.0f}));
        QCOMPARE(table->item(2, WispListDock::ColourColumn)->background().color(), QColor(Qt::red));
        session_->undoStack()->undo();
        session_->undoStack()->undo();
        QCOMPARE(table->rowCount(), 2);
        QCOMPARE(dock.rowOf(*c), -1);
    }

    void selectingARowEmitsWispSelectedAndDeleteDeletesIt()
    {
        WispListDock list(session_.get());
        WispParamsDock params(session_.get());
        connect(&list, &WispListDock::wispSelected, &params, &WispParamsDock::setWisp);
        connect(&list, &WispListDock::selectionCleared, &params, &WispParamsDock::clearWisp);
        QSignalSpy selected(&list, &WispListDock::wispSelected);
        auto* deleteButton = child<QPushButton>(&list, "deleteButton");
        QVERIFY(!deleteButton->isEnabled());

        list.selectWisp(b_);
        QCOMPARE(selected.count(), 1);
        QCOMPARE(selected.at(0).at(0).value<std::uint32_t>(), b_);
        QCOMPARE(params.wisp(), std::optional<std::uint32_t>(b_));
        list.selectWisp(b_);
        QCOMPARE(selected.count(), 1); // no change, no signal

        QVERIFY(deleteButton->isEnabled());
        QTest::mouseClick(deleteButton, Qt::LeftButton);
        QVERIFY(!session_->wisp(b_));
        QCOMPARE(session_->undoStack()->undoText(), QString("Delete Wisp"));
        QCOMPARE(list.table()->rowCount(), 1);
        QVERIFY(!list.selectedWisp());
        QVERIFY(!params.wisp());
        session_->undoStack()->undo();
        QCOMPARE(list.rowOf(b_), 1);
    }

    void theListRebuildsOnReset()
    {
        WispListDock dock(session_.get());
        session_->newStyle(sharedDefaultHead());
        QCOMPARE(dock.table()->rowCount(), 0);
        session_->openStyle(StyleSession::defaultStylePath());
        QCOMPARE(dock.table()->rowCount(), 394);
    }

    void docksMadeBeforeAnyDocumentFollowTheFirstOpen()
    {
        StyleSession fresh;
        WispListDock list(&fresh);
        WispParamsDock params(&fresh);
        StyleSettingsDock settings(&fresh);
        QCOMPARE(list.table()->rowCount(), 0);
        QVERIFY(!params.widget()->isEnabled());
        QVERIFY(!settings.widget()->isEnabled());
        fresh.openStyle(StyleSession::defaultStylePath());
        QCOMPARE(list.table()->rowCount(), 394);
        QVERIFY(settings.widget()->isEnabled());
        QCOMPARE(child<QLabel>(&settings, "headFile")->text(), QString("mannequin_head.obj"));
    }

    void lengthsAreCentimetresOnAHeadInOtherUnits()
    {
        // The default head read as millimetres: its numbers are 10 times more head units per cm.
        session_->importHead(QString::fromStdString(sharedDefaultHead()->source_path()),
                             hair::LengthUnit{"mm", 0.1});
        QCOMPARE(QString::fromStdString(session_->head().units().name), QString("mm"));
        StyleSettingsDock settings(session_.get());
        auto* length = child<QDoubleSpinBox>(&settings, "newWispLength");
        QCOMPARE(length->suffix(), QString(" cm"));
        QCOMPARE(length->value(), 3.0);
        const auto id = session_->createWisp(scalpTriangles(0, 40));
        QVERIFY(id.has_value());
        WispParamsDock dock(session_.get());
        dock.setWisp(*id);
        auto* maxOffset = child<QDoubleSpinBox>(&dock, "maxOffset");
        QCOMPARE(maxOffset->suffix(), QString(" cm"));
        QCOMPARE(maxOffset->value(), 0.15);
        // 3 cm of key strand are 30 head units of this head.
        const double key = hair::build_key_strand(*session_->wisp(*id), session_->head()).length;
        QVERIFY2(std::abs(key - 30.0) < 1e-9, qPrintable(QString::number(key, 'g', 17)));
    }

    void theSettingsDockEditsDefaultsAndShowsTheHead()
    {
        StyleSettingsDock dock(session_.get());
        QCOMPARE(child<QLabel>(&dock, "headFile")->text(), QString("mannequin_head.obj"));
        QVERIFY(child<QLabel>(&dock, "headUnits")->text().startsWith("cm"));
        QVERIFY(child<QLabel>(&dock, "headTriangles")
                    ->text()
                    .startsWith(QString::number(session_->head().mesh().triangle_count())));
        QVERIFY(child<QLabel>(&dock, "scalpArea")->text().endsWith("cm²"));
        QVERIFY(child<QLabel>(&dock, "symmetryPlane")->text().contains("normal"));

        auto* length = child<QDoubleSpinBox>(&dock, "newWispLength");
        QCOMPARE(length->value(), 3.0);
        QCOMPARE(length->suffix(), QString(" cm")); // cm on every head, converted by libhair
        length->setValue(6.0);
        QCOMPARE(session_->document().defaults.new_wisp_length, 6.0);
        child<QSpinBox>(&dock, "newWispControlPoints")->setValue(6);
        QCOMPARE(session_->document().defaults.new_wisp_control_points, 6);
        child<QDoubleSpinBox>(&dock, "density")->setValue(90.0);
        QCOMPARE(session_->document().defaults.params.density, 90.0);
        QCOMPARE(session_->undoStack()->count(), 3);

        const auto c = session_->createWisp(scalpTriangles(70, 3));
        QVERIFY(c);
        QCOMPARE(session_->wisp(*c)->control_points.size(), std::size_t{6});
        QCOMPARE(session_->wisp(*c)->params.density, 90.0);

        const std::uint64_t generations = session_->generationCount(a_);
        auto* seed = child<SeedEdit>(&dock, "styleSeed");
        seed->setText("42");
        emit seed->editingFinished();
        QCOMPARE(session_->document().seed, std::uint64_t{42});
        QCOMPARE(session_->generationCount(a_), generations + 1);

        session_->undoStack()->undo(); // seed
        QCOMPARE(seed->seed(), std::uint64_t{1});
        session_->undoStack()->undo(); // create
        session_->undoStack()->undo(); // density
        QCOMPARE(child<QDoubleSpinBox>(&dock, "density")->value(), 120.0);
    }

private:
    std::unique_ptr<StyleSession> session_;
    std::uint32_t a_{0};
    std::uint32_t b_{0};
};

QTEST_MAIN(TestDocks)
#include "test_docks.moc"
