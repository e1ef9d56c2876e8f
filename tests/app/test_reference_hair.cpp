// Reference hair in the real main window under Xvfb (xcb, llvmpipe): File > Import Reference
// Hair... for each of the five formats (fixtures written here), drawn as polylines after the unit
// conversion and the alignment; a broken file reported by name and fault with nothing changed;
// the Reference hair scope of the Statistics dock against libhair's functions; the Comparison tab
// against the real `hairgen compare` binary, byte for byte; and one timing of the interactive
// level of detail on a reference of 100,000 strands.
//
// The slots run in order on one window. Without a display the suite skips (initTestCase says why).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QLabel>
#include <QMessageBox>
#include <QProcess>
#include <QProgressDialog>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTimer>
#include <QUndoStack>
#include <QVTKOpenGLNativeWidget.h>
#include <QtTest>

#include <glm/gtc/quaternion.hpp>

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkPlot.h>
#include <vtkPlotBar.h>
#include <vtkMapper.h>
#include <vtkProperty.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTable.h>

#include "ComparisonPanel.h"
#include "HairView.h"
#include "MainWindow.h"
#include "ReferenceAlignDialog.h"
#include "ReferenceHair.h"
#include "StatisticsDock.h"
#include "StatisticsModel.h"
#include "StyleSession.h"
#include "window_fixtures.h"
#include "hair/analysis/comparison_export.h"
#include "hair/io/hair_export.h"
#include "hair/analysis/hair_statistics.h"
#include "hair/style/style_document.h"
#include "hair/style/style_json.h"
#include "hair/generation/wisp_generator.h"

namespace {

using apptest::haveDisplay;

std::string readFile(const QString& path)
{
    std::ifstream in(path.toStdString(), std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

void writeBytes(const QString& path, const std::string& bytes)
{
    std::ofstream out(path.toStdString(), std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

void putU32(std::string& out, std::uint32_t v)
{
    for (int i = 0; i < 4; ++i)
        out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}

void putF32(std::string& out, float f)
{
    std::uint32_t v;
    std::memcpy(&v, &f, 4);
    putU32(out, v);
}

//! Three strands of four points (mm-sized numbers), each point distinct.
hair::HairStrands fixtureStrands()
{
    hair::HairStrands s;
    s.strand_offsets.push_back(0);
    for (int k = 0; k < 3; ++k)
    {
        for (int i = 0; i < 4; ++i)
        {
            s.points.push_back(static_cast<float>(10 * k + i));
            s.points.push_back(static_cast<float>(20 + 5 * i));
            s.points.push_back(static_cast<float>(-3 * k + 2 * i));
        }
        s.strand_offsets.push_back(static_cast<std::uint32_t>(s.points.size() / 3));
        s.lengths.push_back(0.0f);
    }
    hair::HairStrands::WispRange range;
    range.strand_count = 3;
    s.wisps.push_back(range);
    hair::compute_strand_lengths(s);
    return s;
}

//! The fixture in `ext`'s format: libhair's writers for HAIR, OBJ and USDA, bytes for the others.
QString writeFixture(const QDir& dir, const QString& ext)
{
    const hair::HairStrands s = fixtureStrands();
    const QString path = dir.filePath("fixture." + ext);
    const std::string file = path.toStdString();
    if (ext == "hair")
        hair::write_hair_file(s, file);
    else if (ext == "obj")
        hair::write_obj_polylines(s, file);
    else if (ext == "usda")
        hair::write_usda_curves(s, hair::make_length_unit("mm"), file);
    else if (ext == "data")
    {
        std::string b;
        putU32(b, 3);
        for (std::size_t k = 0; k < 3; ++k)
        {
            putU32(b, 4);
            for (std::size_t i = 0; i < 12; ++i)
                putF32(b, s.points[12 * k + i]);
        }
        writeBytes(path, b);
    }
    else if (ext == "tfx")
    {
        std::string b;
        putF32(b, 4.0f);
        putU32(b, 3);   // strands
        putU32(b, 4);   // vertices per strand
        putU32(b, 160); // positions
        for (int i = 0; i < 4 + 32; ++i)
            putU32(b, 0); // no UV, thickness or colour arrays; reserved
        for (std::size_t p = 0; p < 12; ++p)
        {
            for (std::size_t c = 0; c < 3; ++c)
                putF32(b, s.points[3 * p + c]);
            putF32(b, 1.0f); // inverse mass
        }
        writeBytes(path, b);
    }
    return path;
}

} // namespace

class TestReferenceHair : public QObject
{
    Q_OBJECT

private:
    HairView* view() const { return window_->view(); }
    ReferenceHair* reference() const { return window_->referenceHair(); }
    StatisticsDock* dock() const { return window_->statisticsDock(); }
    QLabel* label(QWidget* parent, const char* name) const
    {
        auto* l = parent->findChild<QLabel*>(QString::fromLatin1(name));
        if (!l)
            qFatal("no label %s", name);
        return l;
    }

    //! The alignment the tests use: the file in mm, scaled by 2, turned 90 degrees about z, moved.
    static ReferenceHair::Alignment testAlignment()
    {
        ReferenceHair::Alignment a;
        a.declaredUnits = hair::make_length_unit("mm");
        a.transform.scale = 2.0;
        a.transform.rotation = glm::angleAxis(glm::radians(90.0), glm::dvec3(0.0, 0.0, 1.0));
        a.transform.translation = glm::dvec3(1.0, 2.0, 3.0);
        return a;
    }

    //! The drawn reference is the fixture, converted from mm to cm, then aligned.
    void checkDrawnFixture(const ReferenceHair::Alignment& a)
    {
        vtkPolyData* data = view()->referenceData();
        QCOMPARE(data->GetNumberOfLines(), vtkIdType{3});
        QCOMPARE(data->GetNumberOfPoints(), vtkIdType{12});
        const hair::HairStrands s = fixtureStrands();
        for (vtkIdType p = 0; p < 12; ++p)
        {
            const glm::dvec3 file(s.points[3 * p], s.points[3 * p + 1], s.points[3 * p + 2]);
            const glm::dvec3 expected =
                a.transform.scale * (a.transform.rotation * (0.1 * file)) + a.transform.translation;
            double got[3];
            data->GetPoint(p, got);
            for (int c = 0; c < 3; ++c)
                QVERIFY2(std::abs(got[c] - expected[c]) < 1e-5 * (1.0 + std::abs(expected[c])),
                         qPrintable(QString("point %1 axis %2: %3, expected %4")
                                        .arg(p)
                                        .arg(c)
                                        .arg(got[c])
                                        .arg(expected[c])));
        }
    }

private slots:
    void initTestCase()
    {
        APPTEST_REQUIRE_WINDOW("the VTK view needs");
        tmp_ = std::make_unique<QTemporaryDir>();
        QVERIFY(tmp_->isValid());
        apptest::isolateSettings(*tmp_, "test_reference_hair");
        dialogCloser_.start(50);

        // A small style (three wisps of the demo) saved here, so that hairgen reads the same file.
        hair::StyleDocument doc = hair::load_style(StyleSession::defaultStylePath().toStdString());
        doc.head.path = QDir(HAIR_DATA_DIR).filePath("mannequin_head.obj").toStdString();
        doc.wisps.resize(3);
        stylePath_ = tmp_->filePath("three_wisps.json");
        hair::save_style(doc, stylePath_.toStdString());

        session_ = std::make_unique<StyleSession>();
        session_->openStyle(stylePath_);
        window_ = std::make_unique<MainWindow>(session_.get());
        window_->resize(1400, 900);
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        QVERIFY(!session_->isDirty());
        QVERIFY(!window_->action("actionRemoveReference")->isEnabled());
    }

    void cleanup() { QVERIFY2(dialogs_.isEmpty(), qPrintable(dialogs_.join("\n"))); }

    void cleanupTestCase()
    {
        window_.reset();
        session_.reset();
    }

    void importsEveryFormatAndDrawsItAligned()
    {
        const QDir dir(tmp_->path());
        const int undo = session_->undoStack()->count();
        for (const QString ext : {"hair", "data", "tfx", "obj", "usda"})
        {
            const QString path = writeFixture(dir, ext);
            QVERIFY2(window_->importReferenceHair(path, testAlignment()), qPrintable(ext));
            QCOMPARE(reference()->path(), path);
            QCOMPARE(reference()->raw().strands.strand_count(), std::size_t{3});
            checkDrawnFixture(testAlignment());
            QVERIFY(view()->referenceActor()->GetVisibility());
            // Not a style edit.
            QVERIFY(!session_->isDirty());
            QCOMPARE(session_->undoStack()->count(), undo);
        }
        // USD has a unit of its own (metersPerUnit 0.001, as written): no declared unit needed.
        ReferenceHair::Alignment own = testAlignment();
        own.declaredUnits.reset();
        reference()->setAlignment(own);
        QCOMPARE(reference()->sourceUnits()->name, std::string("mm"));
        checkDrawnFixture(testAlignment());
        QVERIFY(window_->action("actionRemoveReference")->isEnabled());

        // View > Show Reference Hair.
        window_->action("actionShowReference")->setChecked(false);
        QVERIFY(!view()->referenceActor()->GetVisibility());
        window_->action("actionShowReference")->setChecked(true);
        QVERIFY(view()->referenceActor()->GetVisibility());
        // The reference draws in its own colour, not the file's.
        double colour[3];
        view()->referenceActor()->GetProperty()->GetColor(colour);
        QCOMPARE(colour[0], HairView::referenceColour[0]);
        QVERIFY(!view()->referenceActor()->GetMapper()->GetScalarVisibility());
    }

    void theAlignmentDialogMovesTheReferenceLive()
    {
        const QString path = writeFixture(QDir(tmp_->path()), "obj");
        QVERIFY(window_->importReferenceHair(path, {}, true));
        ReferenceAlignDialog* dialog = window_->alignmentDialog();
        QVERIFY(dialog && dialog->isVisible());
        auto* units = dialog->findChild<QComboBox*>("referenceUnits");
        units->setCurrentIndex(units->findData("mm"));
        dialog->findChild<QDoubleSpinBox*>("referenceScale")->setValue(2.0);
        dialog->findChild<QDoubleSpinBox*>("referenceAngleZ")->setValue(90.0);
        dialog->findChild<QDoubleSpinBox*>("referenceTranslationX")->setValue(1.0);
        dialog->findChild<QDoubleSpinBox*>("referenceTranslationY")->setValue(2.0);
        dialog->findChild<QDoubleSpinBox*>("referenceTranslationZ")->setValue(3.0);
        checkDrawnFixture(testAlignment());
        QCOMPARE(reference()->alignment().declaredUnits->name, std::string("mm"));
        // Cancel puts back the alignment it opened with (none): the file as it is, in head units.
        dialog->reject();
        QVERIFY(reference()->alignment().transform.is_identity());
        QVERIFY(!reference()->alignment().declaredUnits);
        double p[3];
        view()->referenceData()->GetPoint(1, p);
        QCOMPARE(p[0], 1.0);
        QCOMPARE(p[1], 25.0);
        QVERIFY(!session_->isDirty());
    }

    void aBrokenFileIsReportedAndChangesNothing()
    {
        const QString good = writeFixture(QDir(tmp_->path()), "hair");
        QVERIFY(window_->importReferenceHair(good, testAlignment()));
        const auto before = reference()->strands();
        // A HAIR file cut short: libhair's FormatException names the file and the fault.
        std::string bytes = readFile(good);
        bytes.resize(bytes.size() - 7);
        const QString broken = tmp_->filePath("broken.hair");
        writeBytes(broken, bytes);
        QVERIFY(!window_->importReferenceHair(broken));
        QTRY_COMPARE(dialogs_.size(), 1);
        QVERIFY2(dialogs_.front().contains("broken.hair"), qPrintable(dialogs_.front()));
        QVERIFY2(dialogs_.front().contains("Could not import the reference hair"),
                 qPrintable(dialogs_.front()));
        QVERIFY2(dialogs_.front().contains("bytes"),
                 qPrintable(dialogs_.front())); // the size mismatch
        dialogs_.clear();
        QCOMPARE(reference()->path(), good);
        QCOMPARE(reference()->strands(), before);
        checkDrawnFixture(testAlignment());
        QVERIFY(!session_->isDirty());
        // An unknown extension: the reader's InvalidInputException.
        const QString other = tmp_->filePath("strands.txt");
        writeBytes(other, "1 2 3\n");
        QVERIFY(!window_->importReferenceHair(other));
        QTRY_COMPARE(dialogs_.size(), 1);
        QVERIFY2(dialogs_.front().contains("strands.txt"), qPrintable(dialogs_.front()));
        dialogs_.clear();
        QCOMPARE(reference()->path(), good);

        // File > Remove Reference Hair.
        window_->action("actionRemoveReference")->trigger();
        QVERIFY(!reference()->isLoaded());
        QCOMPARE(view()->referenceData()->GetNumberOfPoints(), vtkIdType{0});
        QVERIFY(!window_->action("actionRemoveReference")->isEnabled());
        QVERIFY(!session_->isDirty());
    }

    void theReferenceScopeShowsLibhairsFigures()
    {
        // A real reference: the demo's curly style, generated, in cm, aligned by identity.
        hair::StyleDocument curly =
            hair::load_style(QDir(HAIR_DATA_DIR).filePath("styles/curly_short.json").toStdString());
        curly.wisps.resize(4);
        hair::HairStrands strands;
        hair::generate_style(curly, session_->head(), strands);
        referencePath_ = tmp_->filePath("curly.obj");
        hair::write_obj_polylines(strands, referencePath_.toStdString());
        ReferenceHair::Alignment a;
        a.declaredUnits = hair::make_length_unit("cm");
        a.transform.translation = glm::dvec3(0.05, 0.0, 0.0);
        QVERIFY(window_->importReferenceHair(referencePath_, a));

        dock()->show();
        dock()->setScope(StatisticsModel::Scope::Reference);
        QCOMPARE(dock()->findChild<QComboBox*>("scope")->currentIndex(), 2);
        QTRY_VERIFY_WITH_TIMEOUT(reference()->statistics() != nullptr, 60000);
        QTest::qWait(50);
        const hair::HairStrands& r = *reference()->strands();
        const hair::StatisticsOptions options = window_->statisticsModel()->options();
        const hair::SampleStatistics l = hair::length_statistics(r, hair::all_strands(r));
        const hair::RootDensityMap m =
            hair::root_density_map(r, session_->head(), hair::all_strands(r), options);
        QCOMPARE(label(dock(), "strandCount")->property("value").toDouble(),
                 static_cast<double>(r.strand_count()));
        QCOMPARE(label(dock(), "keyLength")->property("value").toDouble(), l.mean);
        QCOMPARE(label(dock(), "area")->property("value").toDouble(), m.domain_area_cm2);
        QCOMPARE(label(dock(), "achievedDensity")->property("value").toDouble(),
                 static_cast<double>(m.roots) / m.domain_area_cm2);
        QVERIFY(label(dock(), "lengthFit")->text().contains("does not apply"));
        QVERIFY(label(dock(), "scopeTitle")->text().contains("curly.obj"));
        // The histogram's bars: libhair's length histogram over the lengths' range.
        const hair::Histogram h =
            hair::length_histogram(r, hair::all_strands(r), l.min, l.max, options.bins);
        vtkTable* table = dock()->lengthBars()->GetInput();
        vtkDataArray* counts = vtkDataArray::SafeDownCast(table->GetColumnByName("count"));
        QCOMPARE(counts->GetNumberOfTuples(), static_cast<vtkIdType>(h.bins()));
        for (int i = 0; i < h.bins(); ++i)
            QCOMPARE(counts->GetTuple1(i),
                     static_cast<double>(h.counts[static_cast<std::size_t>(i)]));
        QVERIFY(!dock()->offsetMean()->GetVisible());

        // CSV: the reference's table, through the dock's export.
        const QString csv = tmp_->filePath("reference_stats.csv");
        QVERIFY(dock()->exportCsv(csv));
        const std::string written = readFile(csv);
        QVERIFY(written == reference_statistics_csv(*reference()->statistics()));
        QVERIFY(written.find("reference,,strand_count,," + std::to_string(r.strand_count()) +
                             "\n") != std::string::npos);
        // PNG of the histogram.
        const QString png = tmp_->filePath("reference_lengths.png");
        QVERIFY(dock()->exportPlotPng(StatisticsDock::Plot::LengthHistogram, png));
        QVERIFY(QImage(png).width() > 100);
        QVERIFY(!session_->isDirty());
    }

    void theComparisonIsHairgenCompares()
    {
        QVERIFY(reference()->isLoaded());
        dock()->showTab(1);
        ComparisonPanel* panel = dock()->comparisonPanel();
        QVERIFY(label(panel, "comparisonStatus")->text().contains("Press Compare"));
        QVERIFY(window_->compareWithReference());
        QVERIFY(reference()->isComparisonCurrent());
        const hair::HairComparison& c = *reference()->comparison();
        QCOMPARE(label(panel, "nearestAToB")->property("value").toDouble(),
                 c.distances.a_to_b.summary.mean);
        QCOMPARE(label(panel, "coverageJaccard")->property("value").toDouble(), c.coverage.jaccard);
        QCOMPARE(label(panel, "lengthKs")->property("value").toDouble(),
                 c.lengths.absolute.ks_statistic);

        // The same bytes as hairgen compare writing the same path, its provenance record
        // included (the style is saved and unmodified), and hairgen reproduce gives them again.
        const auto runHairgen = [](const QStringList& args) {
            QProcess hairgen;
            hairgen.start(QStringLiteral(HAIRGEN_PATH), args);
            if (!hairgen.waitForFinished(300000) || hairgen.exitCode() != 0)
                return QString::fromUtf8(hairgen.readAllStandardError()) + " (exit " +
                       QString::number(hairgen.exitCode()) + ")";
            return QString();
        };
        for (const QString& name :
             {QStringLiteral("compared.json"), QStringLiteral("compared.csv")})
        {
            const QString out = tmp_->filePath(name);
            const QString sidecar = out + ".provenance.json";
            QSignalSpy exported(panel, &ComparisonPanel::exported);
            QVERIFY(panel->exportComparison(out));
            QVERIFY2(!exported.last().at(0).toString().contains("No provenance record"),
                     qPrintable(exported.last().at(0).toString()));
            const std::string ours = readFile(out);
            const std::string ourRecord = name.endsWith(".csv") ? readFile(sidecar) : std::string();
            QVERIFY(ours.size() > 1000);
            if (name.endsWith(".json"))
                QVERIFY(ours.find("\"provenance\"") != std::string::npos);
            else
                QVERIFY(ourRecord.find("\"compare\"") != std::string::npos);
            const QString error =
                runHairgen({"compare", "--style", stylePath_, "--reference", referencePath_,
                            "--reference-units", "cm", "--reference-transform", "1", "1", "0", "0",
                            "0", "0.05", "0", "0", "--out", out});
            QVERIFY2(error.isEmpty(), qPrintable(error));
            QVERIFY2(readFile(out) == ours,
                     qPrintable("the app's " + name + " differs from hairgen compare --out"));
            if (name.endsWith(".csv"))
                QVERIFY(readFile(sidecar) == ourRecord);
            const QString again = tmp_->filePath("reproduced_" + name);
            const QString record = name.endsWith(".csv") ? sidecar : out;
            const QString reproduceError = runHairgen({"reproduce", record, "--out", again});
            QVERIFY2(reproduceError.isEmpty(), qPrintable(reproduceError));
            QVERIFY(readFile(again) == ours);
        }

        // Other settings (K = 8, tolerance 0.05 cm): said to need a new comparison, then the
        // same bytes as hairgen compare --samples 8 --off-scalp-tolerance 0.05.
        hair::CompareOptions other;
        other.samples = 8;
        other.off_scalp_tolerance_cm = 0.05;
        panel->setCompareOptions(other);
        QVERIFY2(label(panel, "comparisonStatus")
                     ->text()
                     .contains("Compare again for the settings below"),
                 qPrintable(label(panel, "comparisonStatus")->text()));
        QVERIFY(window_->compareWithReference());
        QCOMPARE(reference()->comparison()->options.samples, 8);
        QVERIFY2(label(panel, "comparisonStatus")
                         ->text()
                         .contains("K = 8, off-scalp tolerance 0.05 cm.") &&
                     !label(panel, "comparisonStatus")->text().contains("Compare again"),
                 qPrintable(label(panel, "comparisonStatus")->text()));
        {
            const QString out = tmp_->filePath("compared_k8.json");
            QVERIFY(panel->exportComparison(out));
            const std::string ours = readFile(out);
            const QString error = runHairgen({"compare",
                                              "--style",
                                              stylePath_,
                                              "--reference",
                                              referencePath_,
                                              "--reference-units",
                                              "cm",
                                              "--reference-transform",
                                              "1",
                                              "1",
                                              "0",
                                              "0",
                                              "0",
                                              "0.05",
                                              "0",
                                              "0",
                                              "--samples",
                                              "8",
                                              "--off-scalp-tolerance",
                                              "0.05",
                                              "--out",
                                              out});
            QVERIFY2(error.isEmpty(), qPrintable(error));
            QVERIFY2(readFile(out) == ours,
                     "the app's K = 8 comparison differs from hairgen compare --samples 8");
        }
        panel->setCompareOptions(hair::CompareOptions{});

        // A style edit makes it out of date; it stays exportable.
        const std::uint32_t id = session_->document().wisps.front().id;
        hair::DistributionParams params = session_->wisp(id)->params;
        params.density *= 0.5;
        QVERIFY(session_->setParams(id, params));
        QVERIFY(!reference()->isComparisonCurrent());
        QVERIFY(label(panel, "comparisonStatus")->text().contains("Out of date"));
        // Compared while unsaved, the file gets no record (no file holds that style), says so,
        // and an old sidecar beside the CSV goes.
        QVERIFY(window_->compareWithReference());
        {
            const QString out = tmp_->filePath("compared.csv");
            QSignalSpy exported(panel, &ComparisonPanel::exported);
            QVERIFY(panel->exportComparison(out));
            QVERIFY2(exported.last().at(0).toString().contains("No provenance record"),
                     qPrintable(exported.last().at(0).toString()));
            QVERIFY(!QFile::exists(out + ".provenance.json"));
        }
        session_->undoStack()->undo();
    }

    void theComparisonFiguresAreShownWhole()
    {
        // The figures of a comparison (the test above left one, out of date after its undo:
        // compared again), at the window's width and in a narrow window: every row wraps inside
        // the panel, none is cut ("max 2.587" was).
        dock()->show();
        dock()->raise();
        dock()->showTab(1);
        QVERIFY(window_->compareWithReference());
        const QStringList figures{"nearestAToB",  "nearestBToA",       "hausdorff",
                                  "lengthKs",     "lengthWasserstein", "relativeLengthKs",
                                  "rootCoverage", "coverageJaccard"};
        const QSize size = window_->size();
        for (int width : {size.width(), 1000})
        {
            window_->resize(width, size.height());
            QTest::qWait(300);
            const QString cut = apptest::labelsCut(dock()->comparisonPanel(), figures);
            QVERIFY2(cut.isEmpty(), qPrintable(QString("window %1 px: ").arg(width) + cut));
        }
        window_->resize(size);
    }

    void aLargeReferenceDragsAtTheInteractiveLevelOfDetail()
    {
        // 100,000 strands of 50 points (5 million points): drawn whole at rest, at most
        // referenceInteractivePoints while the camera moves. One measurement of each, printed.
        hair::HairStrands big;
        big.strand_offsets.push_back(0);
        const std::size_t n = 100000, points = 50;
        big.points.reserve(3 * n * points);
        for (std::size_t k = 0; k < n; ++k)
        {
            const double phi = 2.0 * M_PI * static_cast<double>(k) / static_cast<double>(n);
            for (std::size_t i = 0; i < points; ++i)
            {
                const double r = 9.0 + 0.02 * static_cast<double>(i);
                big.points.push_back(static_cast<float>(r * std::cos(phi)));
                big.points.push_back(static_cast<float>(5.0 - 0.2 * static_cast<double>(i)));
                big.points.push_back(static_cast<float>(r * std::sin(phi)));
            }
            big.strand_offsets.push_back(static_cast<std::uint32_t>(big.points.size() / 3));
            big.lengths.push_back(0.0f);
        }
        hair::HairStrands::WispRange range;
        range.strand_count = static_cast<std::uint32_t>(n);
        big.wisps.push_back(range);
        hair::compute_strand_lengths(big);
        const QString path = tmp_->filePath("big.hair");
        hair::write_hair_file(big, path.toStdString());
        dock()->hide();
        QVERIFY(window_->importReferenceHair(path));
        QCOMPARE(view()->referenceData()->GetNumberOfLines(), static_cast<vtkIdType>(n));
        const vtkIdType coarse = view()->referenceInteractiveData()->GetNumberOfPoints();
        QVERIFY(coarse > 0);
        QVERIFY(static_cast<std::size_t>(coarse) <= HairView::referenceInteractivePoints);

        auto timeRenders = [&] {
            QElapsedTimer t;
            t.start();
            for (int i = 0; i < 3; ++i)
                view()->render();
            return static_cast<double>(t.nsecsElapsed()) / 3e6;
        };
        view()->render(); // uploads the buffers once
        const double full = timeRenders();
        view()->setInteracting(true);
        view()->render();
        const double dragging = timeRenders();
        view()->setInteracting(false);
        qInfo("100,000-strand reference (5,000,000 points): %.1f ms a frame at rest, %.1f ms while "
              "dragging (%lld points)",
              full, dragging, static_cast<long long>(coarse));
        QVERIFY(!view()->isInteracting());

        // Compared with it, cancelled once the dialog names the comparison stage: the work is
        // held in hair::compare_hair (past the half of the job that generates the style) until
        // the cancel reaches it through its progress callback, whatever the build's speed; the
        // last comparison stays. Not drawn meanwhile, so that the window's repaints under the
        // dialog stay cheap.
        view()->setReferenceVisible(false);
        const auto before = reference()->comparison();
        apptest::ProgressHold hold(*window_, "compareProgress", 0.5);
        QString stage;
        QTimer canceller;
        connect(&canceller, &QTimer::timeout, this, [&] {
            auto* dialog = window_->findChild<QProgressDialog*>("compareProgress");
            if (dialog && stage.isEmpty() && hold.held() &&
                dialog->labelText().startsWith("Comparing"))
            {
                stage = dialog->labelText();
                dialog->cancel();
            }
        });
        canceller.start(5);
        QElapsedTimer clock;
        clock.start();
        const bool compared = window_->compareWithReference();
        canceller.stop();
        qInfo("comparison with the 100,000-strand reference cancelled after %lld ms",
              static_cast<long long>(clock.elapsed()));
        QVERIFY2(stage.contains("with 100000 reference strands"), qPrintable(stage));
        QVERIFY(hold.held());
        QVERIFY(!compared);
        QVERIFY(reference()->comparison() == before);
        QVERIFY2(window_->statusBar()->currentMessage().contains("Comparison cancelled"),
                 qPrintable(window_->statusBar()->currentMessage()));
        view()->setReferenceVisible(true);
        window_->action("actionRemoveReference")->trigger();
    }

private:
    std::unique_ptr<QTemporaryDir> tmp_;
    std::unique_ptr<StyleSession> session_;
    std::unique_ptr<MainWindow> window_;
    QString stylePath_;
    QString referencePath_;
    apptest::DialogCloser dialogCloser_;
    QStringList& dialogs_{dialogCloser_.texts};
};

int main(int argc, char** argv)
{
    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    if (!haveDisplay())
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    TestReferenceHair test;
    QTEST_SET_MAIN_SOURCE_PATH
    return QTest::qExec(&test, argc, argv);
}

#include "test_reference_hair.moc"
