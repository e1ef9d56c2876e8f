// The statistics dock and the root density map in the real main window under Xvfb (xcb,
// llvmpipe), on the smooth demo style: the numbers and the plots' input tables are libhair's
// figures, a density change through the session reaches them, the exports (CSV through libhair's
// writer, PNG of each plot) write what they should, an unwritable path is reported, and the
// density map colours scalp triangles through its colour map.
//
// The slots run in order on one window. Without a display the suite skips (initTestCase says why).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QProgressDialog>
#include <QPushButton>
#include <QSettings>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTimer>
#include <QVTKOpenGLNativeWidget.h>
#include <QtTest>

#include <vtkAxis.h>
#include <vtkCellData.h>
#include <vtkChartXY.h>
#include <vtkDataArray.h>
#include <vtkPlot.h>
#include <vtkPlotArea.h>
#include <vtkPlotBar.h>
#include <vtkPolyData.h>
#include <vtkScalarBarActor.h>
#include <vtkContextMapper2D.h>
#include <vtkCharArray.h>
#include <vtkScalarsToColors.h>
#include <vtkTable.h>
#include <vtkUnsignedCharArray.h>

#include "HairScene.h"
#include "HairView.h"
#include "MainWindow.h"
#include "StatisticsChart.h"
#include "StatisticsDock.h"
#include "StatisticsModel.h"
#include "StyleSession.h"
#include "window_fixtures.h"
#include "hair/analysis/hair_statistics.h"
#include "hair/analysis/statistics_export.h"
#include "vtkHairConversions.h"

namespace {

constexpr std::uint32_t kWisp = 120;

using apptest::haveDisplay;

std::string readFile(const QString& path)
{
    std::ifstream in(path.toStdString(), std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

bool same(double a, double b)
{
    return a == b || (std::isnan(a) && std::isnan(b));
}

//! The density of `triangle` in a map (-1 when the map does not list it).
double densityOf(const hair::RootDensityMap& map, std::uint32_t triangle)
{
    const auto it = std::lower_bound(
        map.triangles.begin(), map.triangles.end(), triangle,
        [](const hair::TriangleRoots& a, std::uint32_t v) { return a.triangle < v; });
    return it != map.triangles.end() && it->triangle == triangle ? it->density : -1.0;
}

std::array<int, 3> cellColour(vtkUnsignedCharArray* colours, std::uint32_t cell)
{
    return {colours->GetTypedComponent(cell, 0), colours->GetTypedComponent(cell, 1),
            colours->GetTypedComponent(cell, 2)};
}

std::array<int, 3> mapped(vtkScalarsToColors* map, double value)
{
    const unsigned char* c = map->MapValue(value);
    return {c[0], c[1], c[2]};
}

//! Column `name` of a plot's input table, as doubles.
std::vector<double> columnOf(vtkPlot* plot, const char* name)
{
    std::vector<double> out;
    vtkTable* table = plot ? plot->GetInput() : nullptr;
    vtkDataArray* a = table ? vtkDataArray::SafeDownCast(table->GetColumnByName(name)) : nullptr;
    if (!a)
        return out;
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
        out.push_back(a->GetTuple1(i));
    return out;
}

} // namespace

class TestStatisticsDock : public QObject
{
    Q_OBJECT

private:
    StatisticsDock* dock() const { return window_->statisticsDock(); }
    StatisticsModel* model() const { return window_->statisticsModel(); }
    HairView* view() const { return window_->view(); }
    const hair::StyleDocument& doc() const { return session_->document(); }
    const hair::Head& head() const { return session_->head(); }

    QLabel* label(const char* name) const
    {
        auto* l = dock()->findChild<QLabel*>(QString::fromLatin1(name));
        if (!l)
            qFatal("no label %s", name);
        return l;
    }
    double value(const char* name) const { return label(name)->property("value").toDouble(); }

    //! The dock shows the figures of the model now (the debounce and the worker are done).
    void settle()
    {
        QTRY_VERIFY_WITH_TIMEOUT(model()->isCurrent(dock()->scope()), 60000);
        QTest::qWait(20);
    }

    //! The dock's numbers and plots are the libhair functions' values for the selected wisp.
    void checkWispFigures()
    {
        const hair::HairStrands& strands = session_->strands(kWisp);
        const hair::StatisticsOptions options = model()->options();
        const hair::DensityFigures d = hair::wisp_density(doc(), head(), strands, kWisp, options);
        QCOMPARE(value("strandCount"), static_cast<double>(d.strand_count));
        QVERIFY(label("strandCount")->text().startsWith(QString::number(d.strand_count)));
        QCOMPARE(value("area"), d.area_cm2);
        QVERIFY(label("area")->text().contains(QString::number(d.area_cm2, 'f', 3) + " cm²"));
        QCOMPARE(value("requestedDensity"), d.requested_density);
        QCOMPARE(value("achievedDensity"), d.achieved_density);
        QVERIFY(
            label("achievedDensity")->text().contains(QString::number(d.achieved_density, 'f', 1)));
        QCOMPARE(value("keyLength"), strands.wisps.front().key_length);
        QVERIFY(label("keyLength")->text().endsWith(" cm"));

        const hair::Histogram h =
            hair::wisp_length_histogram(doc(), head(), strands, kWisp, options);
        const hair::GoodnessOfFit fit = hair::chi_square_fit(h, options.min_expected);
        QCOMPARE(label("lengthFit")->property("chi_square").toDouble(), fit.chi_square);
        QCOMPARE(label("lengthFit")->property("degrees_of_freedom").toInt(),
                 fit.degrees_of_freedom);
        QCOMPARE(label("lengthFit")->property("p_value").toDouble(), fit.p_value);
        QVERIFY(label("lengthFit")->text().contains(QString::number(fit.chi_square, 'f', 2)));

        // The bars' and the curve's input tables: one row per bin, the library's counts and
        // expected counts, at the bins' centres.
        const std::vector<double> counts = columnOf(dock()->lengthBars(), "count");
        const std::vector<double> expected = columnOf(dock()->expectedCurve(), "expected");
        const std::vector<double> x = columnOf(dock()->lengthBars(), "length");
        QCOMPARE(counts.size(), static_cast<std::size_t>(h.bins()));
        QCOMPARE(expected.size(), static_cast<std::size_t>(h.bins()));
        for (int i = 0; i < h.bins(); ++i)
        {
            const auto k = static_cast<std::size_t>(i);
            QCOMPARE(counts[k], static_cast<double>(h.counts[k]));
            QCOMPARE(expected[k], h.expected[k]);
            QVERIFY(x[k] > h.bin_lower(i) && x[k] < h.bin_upper(i));
        }
        QCOMPARE(dock()->lengthBars()->GetInput(), dock()->expectedCurve()->GetInput());

        // The offset plot: one point per control point index, the library's means and spreads.
        const hair::OffsetProfile p =
            hair::wisp_offset_profile(doc(), head(), strands, kWisp, options);
        const std::size_t cps = session_->wisp(kWisp)->control_points.size();
        QCOMPARE(p.offset.size(), cps);
        const std::vector<double> index = columnOf(dock()->offsetMean(), "index");
        const std::vector<double> mean = columnOf(dock()->offsetMean(), "offset_mean");
        const std::vector<double> sd = columnOf(dock()->offsetMean(), "offset_sd");
        const std::vector<double> keyMean =
            columnOf(dock()->keyDistanceMean(), "key_distance_mean");
        QCOMPARE(index.size(), cps);
        QCOMPARE(mean.size(), cps);
        QCOMPARE(keyMean.size(), cps);
        for (std::size_t i = 0; i < cps; ++i)
        {
            QCOMPARE(index[i], static_cast<double>(i));
            QVERIFY(same(mean[i], p.offset[i].mean));
            QVERIFY(same(sd[i], p.offset[i].sd));
            QVERIFY(same(keyMean[i], p.key_distance[i].mean));
        }
        QCOMPARE(dock()->offsetBand()->GetInput(), dock()->offsetMean()->GetInput());
        QCOMPARE(value("offsetFit"), hair::fit_offset_growth(p).slope);
    }

private slots:
    void initTestCase()
    {
        APPTEST_REQUIRE_WINDOW("the charts and the 3D view need");
        tmp_ = std::make_unique<QTemporaryDir>();
        QVERIFY(tmp_->isValid());
        apptest::isolateSettings(*tmp_, "test_statistics_dock");
        dialogCloser_.start(100);

        session_ = std::make_unique<StyleSession>();
        session_->openStyle(StyleSession::defaultStylePath());
        window_ = std::make_unique<MainWindow>(session_.get());
        window_->resize(1400, 900);
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        // The software renderer draws a preview of the hair, as the application does there.
        window_->action("actionPreview")->setChecked(true);
        // Hidden at first, shown from the View menu (or the toolbar).
        QVERIFY(!dock()->isVisible());
        QVERIFY(!model()->isWanted(StatisticsModel::Scope::Wisp));
        dock()->toggleViewAction()->trigger();
        QVERIFY(dock()->isVisible());
        QVERIFY(model()->isWanted(StatisticsModel::Scope::Wisp));
        QCOMPARE(dock()->scope(), StatisticsModel::Scope::Wisp);
        QTRY_VERIFY(dock()->chart(StatisticsDock::Plot::LengthHistogram)->vtkWidget()->width() >
                    100);
    }

    void cleanup() { QVERIFY2(dialogs_.isEmpty(), qPrintable(dialogs_.join("\n"))); }

    void cleanupTestCase()
    {
        window_.reset();
        session_.reset();
    }

    void withoutASelectionTheDockSaysWhatToDo()
    {
        QVERIFY(!view()->selectedWisp());
        QVERIFY(label("scopeTitle")->text().contains("Select a wisp"));
        QVERIFY(!dock()->lengthBars()->GetVisible());
        QVERIFY(!dock()->findChild<QPushButton*>("exportCsv")->isEnabled());
    }

    void theDockShowsTheLibraryFiguresOfTheSelectedWisp()
    {
        view()->selectWisp(kWisp);
        QCOMPARE(model()->wisp(), std::optional<std::uint32_t>(kWisp));
        settle();
        QVERIFY(label("scopeTitle")
                    ->text()
                    .contains(QString::fromStdString(session_->wisp(kWisp)->name)));
        QVERIFY(dock()->lengthBars()->GetVisible());
        checkWispFigures();
        // The axes say what they show, with units.
        auto* chart = dock()->chart(StatisticsDock::Plot::LengthHistogram)->chart();
        QCOMPARE(QString::fromStdString(chart->GetAxis(vtkAxis::BOTTOM)->GetTitle()),
                 QString("member length (cm)"));
        QCOMPARE(QString::fromStdString(chart->GetAxis(vtkAxis::LEFT)->GetTitle()),
                 QString("strands per bin"));
        auto* offsets = dock()->chart(StatisticsDock::Plot::Offsets)->chart();
        QCOMPARE(QString::fromStdString(offsets->GetAxis(vtkAxis::BOTTOM)->GetTitle()),
                 QString("control point index"));
        QCOMPARE(QString::fromStdString(offsets->GetAxis(vtkAxis::LEFT)->GetTitle()),
                 QString("distance (cm)"));
    }

    void aDensityChangeThroughTheSessionUpdatesTheDock()
    {
        const double achievedBefore = value("achievedDensity");
        const std::vector<double> countsBefore = columnOf(dock()->lengthBars(), "count");
        hair::DistributionParams p = session_->wisp(kWisp)->params;
        p.density = 420.0;
        QVERIFY(session_->setParams(kWisp, p));
        QTRY_COMPARE_WITH_TIMEOUT(value("requestedDensity"), 420.0, 60000);
        settle();
        QVERIFY(value("achievedDensity") != achievedBefore);
        QVERIFY(columnOf(dock()->lengthBars(), "count") != countsBefore);
        checkWispFigures();
        QVERIFY(std::abs(value("achievedDensity") - 420.0) < 1.0 / value("area"));
    }

    void pngExportWritesEachPlotAtItsSizeAndNotBlank()
    {
        for (const auto plot :
             {StatisticsDock::Plot::LengthHistogram, StatisticsDock::Plot::Offsets})
        {
            const QString path = tmp_->filePath(
                plot == StatisticsDock::Plot::Offsets ? "offsets.png" : "lengths.png");
            QVERIFY(dock()->exportPlotPng(plot, path));
            const QImage image(path);
            QVERIFY(!image.isNull());
            QVTKOpenGLNativeWidget* widget = dock()->chart(plot)->vtkWidget();
            QCOMPARE(image.size(), widget->size() * widget->devicePixelRatioF());
            // Not blank: a white background with dark axis text and coloured plots.
            std::set<QRgb> colours;
            int white = 0, dark = 0;
            for (int y = 0; y < image.height(); y += 2)
                for (int x = 0; x < image.width(); x += 2)
                {
                    const QRgb c = image.pixel(x, y);
                    colours.insert(c);
                    white += qGray(c) > 245;
                    dark += qGray(c) < 100;
                }
            const int samples = (image.height() / 2) * (image.width() / 2);
            QVERIFY2(colours.size() > 20, qPrintable(QString::number(colours.size())));
            QVERIFY(white > samples / 3);
            QVERIFY(dark > samples / 200);
        }
    }

    void theFiguresAreShownWholeInANarrowWindow()
    {
        // The selected wisp's figures and the whole style's (the longest), at the window's width
        // and at 1000 px, where the dock's side panel is at its narrowest: they wrap, none is cut.
        const QStringList figures{"scopeTitle",       "strandCount",     "area",
                                  "requestedDensity", "achievedDensity", "keyLength",
                                  "lengthFit",        "offsetFit",       "shapeFigures"};
        const QSize size = window_->size();
        for (int scope : {0, 1})
        {
            dock()->findChild<QComboBox*>("scope")->setCurrentIndex(scope);
            settle();
            for (int width : {size.width(), 1000})
            {
                window_->resize(width, size.height());
                QTest::qWait(300);
                const QString cut = apptest::labelsCut(dock(), figures);
                QVERIFY2(
                    cut.isEmpty(),
                    qPrintable(QString("scope %1, window %2 px: ").arg(scope).arg(width) + cut));
            }
            window_->resize(size);
        }
        dock()->findChild<QComboBox*>("scope")->setCurrentIndex(0);
        settle();
    }

    void theLegendsCoverNoPointOfThePlots()
    {
        // The selected wisp's figures, as the slots before left them; the whole style's too.
        for (int scope : {0, 1})
        {
            dock()->findChild<QComboBox*>("scope")->setCurrentIndex(scope);
            settle();
            for (const auto which :
                 {StatisticsDock::Plot::LengthHistogram, StatisticsDock::Plot::Offsets})
            {
                StatisticsChart* chart = dock()->chart(which);
                chart->render();
                QTest::qWait(50);
                chart->render(); // with the layout of the first drawing
                QTest::qWait(50);
                const QRectF legend = chart->legendRect();
                const QRectF area = chart->plotRect();
                QVERIFY(!legend.isEmpty() && !area.isEmpty());
                vtkAxis* x = chart->chart()->GetAxis(vtkAxis::BOTTOM);
                vtkAxis* y = chart->chart()->GetAxis(vtkAxis::LEFT);
                const auto scene = [&](double vx, double vy) {
                    return QPointF(
                        area.left() + (vx - x->GetMinimum()) / (x->GetMaximum() - x->GetMinimum()) *
                                          area.width(),
                        area.top() + (vy - y->GetMinimum()) / (y->GetMaximum() - y->GetMinimum()) *
                                         area.height());
                };
                int points = 0;
                for (vtkIdType k = 0; k < chart->chart()->GetNumberOfPlots(); ++k)
                {
                    vtkPlot* plot = chart->chart()->GetPlot(k);
                    vtkTable* table = plot->GetInput();
                    if (!plot->GetVisible() || !table)
                        continue;
                    auto* valid = vtkCharArray::SafeDownCast(table->GetColumnByName("valid"));
                    vtkDataArray* xs = vtkDataArray::SafeDownCast(
                        plot->GetData()->GetInputAbstractArrayToProcess(0, table));
                    QVERIFY(xs);
                    for (int input : {1, 2})
                    {
                        vtkDataArray* ys = vtkDataArray::SafeDownCast(
                            plot->GetData()->GetInputAbstractArrayToProcess(input, table));
                        if (!ys || (input == 2 && !vtkPlotArea::SafeDownCast(plot)))
                            continue;
                        for (vtkIdType r = 0; r < table->GetNumberOfRows(); ++r)
                        {
                            if (valid && valid->GetValue(r) == 0)
                                continue;
                            const QPointF p = scene(xs->GetTuple1(r), ys->GetTuple1(r));
                            ++points;
                            QVERIFY2(!legend.contains(p),
                                     qPrintable(QString("scope %1, %2: %3 (%4, %5) under the "
                                                        "legend (%6, %7, %8 x %9)")
                                                    .arg(scope)
                                                    .arg(chart->objectName())
                                                    .arg(QString::fromUtf8(plot->GetLabel()))
                                                    .arg(p.x())
                                                    .arg(p.y())
                                                    .arg(legend.x())
                                                    .arg(legend.y())
                                                    .arg(legend.width())
                                                    .arg(legend.height())));
                            QVERIFY(area.adjusted(-1, -1, 1, 1).contains(p));
                        }
                    }
                }
                QVERIFY(points > 10);
            }
        }
        dock()->findChild<QComboBox*>("scope")->setCurrentIndex(0);
        settle();
    }

    void theWholeStyleScopeShowsTheStyleFiguresAndExportsTheLibraryCsv()
    {
        auto* scope = dock()->findChild<QComboBox*>("scope");
        scope->setCurrentIndex(1);
        QCOMPARE(dock()->scope(), StatisticsModel::Scope::Style);
        settle();
        const auto s = model()->styleStatistics();
        QVERIFY(s != nullptr);
        const hair::HairStrands all = session_->styleStrands();
        const hair::StatisticsOptions options = model()->options();
        const hair::DensityFigures d = hair::style_density(doc(), head(), all, options);
        QCOMPARE(value("strandCount"), static_cast<double>(d.strand_count));
        QCOMPARE(value("requestedDensity"), d.requested_density);
        QCOMPARE(value("achievedDensity"), d.achieved_density);
        QCOMPARE(value("keyLength"), hair::key_length_statistics(doc(), head()).mean);
        const hair::Histogram h = hair::style_length_histogram(doc(), head(), all, options);
        const std::vector<double> counts = columnOf(dock()->lengthBars(), "count");
        const std::vector<double> expected = columnOf(dock()->expectedCurve(), "expected");
        QCOMPARE(counts.size(), static_cast<std::size_t>(h.bins()));
        for (std::size_t k = 0; k < counts.size(); ++k)
        {
            QCOMPARE(counts[k], static_cast<double>(h.counts[k]));
            QCOMPARE(expected[k], h.expected[k]);
        }
        auto* chart = dock()->chart(StatisticsDock::Plot::LengthHistogram)->chart();
        QCOMPARE(QString::fromStdString(chart->GetAxis(vtkAxis::BOTTOM)->GetTitle()),
                 QString("relative member length L / K"));
        QCOMPARE(columnOf(dock()->offsetMean(), "index").size(),
                 hair::style_offset_profile(doc(), head(), all, options).offset.size());

        // The CSV the dock writes is libhair's writer's text for these figures.
        const QString path = tmp_->filePath("style.csv");
        QVERIFY(dock()->exportCsv(path));
        const std::string written = readFile(path);
        QVERIFY(written ==
                hair::statistics_csv(hair::style_statistics(doc(), head(), all, options)));
        QVERIFY(written.rfind("scope,wisp_id,figure,index,value\nstyle,,wisp_count,,394\n", 0) ==
                0);
        scope->setCurrentIndex(0);
        settle();
        QVERIFY(dock()->exportCsv(path));
        QVERIFY(readFile(path) == hair::wisp_statistics_csv(hair::wisp_statistics(
                                      doc(), head(), session_->strands(kWisp), kWisp, options)));
    }

    void anUnwritableExportPathShowsAnErrorAndDoesNotCrash()
    {
        const QString csv = QStringLiteral("/nonexistent-folder/stats.csv");
        const QString png = QStringLiteral("/nonexistent-folder/plot.png");
        QSignalSpy errors(dock(), &StatisticsDock::errorOccurred);
        QVERIFY(!dock()->exportCsv(csv));
        QVERIFY(!dock()->exportPlotPng(StatisticsDock::Plot::Offsets, png));
        QCOMPARE(errors.count(), 2);
        QVERIFY2(errors.at(0).at(0).toString().contains(csv),
                 qPrintable(errors.at(0).at(0).toString()));
        QVERIFY2(errors.at(1).at(0).toString().contains(png),
                 qPrintable(errors.at(1).at(0).toString()));
        // The window showed each in a message box (closed by the test), in plain words.
        QTRY_COMPARE(dialogs_.size(), 2);
        const QStringList shown = dialogs_;
        dialogs_.clear();
        QVERIFY2(shown.at(0).contains("Could not write") && shown.at(0).contains(csv),
                 qPrintable(shown.at(0)));
        QVERIFY2(shown.at(1).contains("Could not write") && shown.at(1).contains(png),
                 qPrintable(shown.at(1)));
        QVERIFY(!QFile::exists(csv));
        // Still working.
        QVERIFY(dock()->exportCsv(tmp_->filePath("after.csv")));
    }

    void theFileMenuHasTheStatisticsExports()
    {
        QMenu* menu = window_->findChild<QMenu*>("menuExportStatistics");
        QVERIFY(menu != nullptr);
        QStringList names;
        for (QAction* a : menu->actions())
            names << a->objectName();
        QCOMPARE(names, QStringList({"actionExportStatistics", "actionExportLengthPlot",
                                     "actionExportOffsetPlot"}));
    }

    void theDensityMapColoursScalpTrianglesThroughItsColourMap()
    {
        QAction* toggle = window_->action("actionDensityMap");
        QVERIFY(toggle && toggle->isCheckable() && !toggle->isChecked());
        QCOMPARE(toggle->text(), QString("Colour Scalp by Root &Density"));
        toggle->setChecked(true);
        QVERIFY(model()->isWanted(StatisticsModel::Scope::Style));
        QTRY_VERIFY_WITH_TIMEOUT(view()->rootDensityMap() != nullptr, 60000);
        QTRY_VERIFY_WITH_TIMEOUT(model()->isCurrent(StatisticsModel::Scope::Style), 60000);
        QVERIFY(view()->densityLegend()->GetVisibility());
        QCOMPARE(QString::fromUtf8(view()->densityLegend()->GetTitle()), QString("strands/cm²"));

        const hair::HairStrands all = session_->styleStrands();
        const hair::RootDensityMap expected =
            hair::style_root_density_map(doc(), head(), all, model()->options());
        const hair::RootDensityMap& shown = *view()->rootDensityMap();
        QCOMPARE(shown.triangles.size(), expected.triangles.size());
        QCOMPARE(shown.roots, expected.roots);

        // A few triangles, from the emptiest to the densest: their cell colour is the colour map's
        // colour of their density, and colours differ between them.
        std::vector<hair::TriangleRoots> sorted = expected.triangles;
        std::sort(sorted.begin(), sorted.end(),
                  [](const hair::TriangleRoots& a, const hair::TriangleRoots& b) {
                      return a.density < b.density;
                  });
        auto* colours = vtkUnsignedCharArray::SafeDownCast(
            view()->headData()->GetCellData()->GetArray(hairvtk::ColoursArrayName));
        QVERIFY(colours != nullptr);
        vtkScalarsToColors* map = view()->densityColourMap();
        const double* range = map->GetRange();
        QCOMPARE(range[0], 0.0);
        // The scale fits the bulk of the style, not its densest few small triangles: its top
        // is the round number above the density 95% of the rooted area is under.
        std::vector<std::pair<double, double>> rooted; // density, area
        double rootedArea = 0.0;
        for (const hair::TriangleRoots& t : sorted)
            if (t.roots > 0)
            {
                rooted.emplace_back(t.density, t.area_cm2);
                rootedArea += t.area_cm2;
            }
        double below = 0.0, p95 = 0.0, median = 0.0;
        for (const auto& [density, area] : rooted)
        {
            if (below < 0.5 * rootedArea)
                median = density;
            below += area;
            if (p95 == 0.0 && below >= 0.95 * rootedArea)
                p95 = density;
        }
        qInfo("density scale 0-%g strands/cm²: area median %.1f, 95th percentile %.1f, max %.1f",
              range[1], median, p95, sorted.back().density);
        QCOMPARE(range[1], HairScene::densityScaleTop(expected));
        QVERIFY(range[1] >= p95);
        QVERIFY(range[1] <= 1.34 * p95);
        // The typical triangle is in the middle of the scale, not in its dark end (the scale to
        // the maximum put it at a third).
        QVERIFY2(median / range[1] >= 0.4 && median / range[1] <= 0.8,
                 qPrintable(QString("median %1 of %2").arg(median).arg(range[1])));
        // The legend shows that scale, inside the view.
        vtkScalarBarActor* legend = view()->densityLegend();
        QCOMPARE(legend->GetLookupTable(), map);
        const double* at = legend->GetPosition();
        QVERIFY(at[0] >= 0.0 && at[0] + legend->GetWidth() <= 1.0);
        QVERIFY(at[1] >= 0.0 && at[1] + legend->GetHeight() <= 1.0);
        std::set<std::array<int, 3>> seen;
        for (std::size_t k :
             {std::size_t{0}, sorted.size() / 4, sorted.size() / 2, sorted.size() - 1})
        {
            const hair::TriangleRoots& t = sorted[k];
            QCOMPARE(densityOf(shown, t.triangle), t.density);
            QCOMPARE(cellColour(colours, t.triangle), mapped(map, t.density));
            seen.insert(cellColour(colours, t.triangle));
        }
        QVERIFY(sorted.front().density < sorted.back().density);
        QVERIFY(seen.size() >= 3);

        // It follows the strands: a denser wisp makes its triangles denser on the map.
        const std::uint32_t t0 = session_->wisp(kWisp)->triangles.front();
        const double before = densityOf(shown, t0);
        QVERIFY(before >= 0.0);
        hair::DistributionParams p = session_->wisp(kWisp)->params;
        p.density = 1500.0;
        QVERIFY(session_->setParams(kWisp, p));
        QVERIFY(!model()->isCurrent(StatisticsModel::Scope::Style));
        QTRY_VERIFY_WITH_TIMEOUT(model()->isCurrent(StatisticsModel::Scope::Style), 60000);
        const double now = densityOf(*view()->rootDensityMap(), t0);
        QVERIFY2(now > 2.0 * before, qPrintable(QString("%1 -> %2").arg(before).arg(now)));
        QCOMPARE(cellColour(colours, t0), mapped(view()->densityColourMap(), now));

        // Off: the wisp tints come back, the legend goes, the style is no longer computed for it.
        toggle->setChecked(false);
        QVERIFY(!view()->densityLegend()->GetVisibility());
        QVERIFY(!model()->isWanted(StatisticsModel::Scope::Style));
        QVERIFY(cellColour(colours, t0) != mapped(view()->densityColourMap(), now));
    }

    void aHiddenDockComputesNothing()
    {
        dock()->hide();
        QVERIFY(!model()->isWanted(StatisticsModel::Scope::Wisp));
        QVERIFY(!model()->isWanted(StatisticsModel::Scope::Style));
        const auto before = model()->wispStatistics();
        hair::DistributionParams p = session_->wisp(kWisp)->params;
        p.density = 100.0;
        QVERIFY(session_->setParams(kWisp, p));
        QTest::qWait(model()->delay() + 100);
        QCOMPARE(model()->wispStatistics(), before);
        dock()->show();
        QVERIFY(model()->isWanted(StatisticsModel::Scope::Wisp));
        settle();
        QCOMPARE(value("requestedDensity"), 100.0);
    }

    void aCurledWispShowsItsMeasuredCurlBesideTheRequestedOne()
    {
        if (!dock()->isVisible())
            dock()->show();
        dock()->setScope(StatisticsModel::Scope::Wisp);
        view()->selectWisp(kWisp);
        settle();
        QVERIFY(label("shapeFigures")->text().startsWith("no operator on"));
        const hair::DistributionParams before = session_->wisp(kWisp)->params;
        hair::DistributionParams p = before;
        p.shape.curl.enabled = true;
        p.shape.curl.radius = 0.3;
        p.shape.curl.pitch = 1.5;
        QVERIFY(session_->setParams(kWisp, p));
        QTRY_VERIFY_WITH_TIMEOUT(label("shapeFigures")->text().contains("curl radius"), 60000);
        settle();
        const hair::ShapeFigures f = hair::wisp_shape_figures(
            doc(), head(), session_->strands(kWisp), kWisp, model()->options());
        QCOMPARE(label("shapeFigures")->property("curl_radius").toDouble(), f.curl_radius);
        QCOMPARE(label("shapeFigures")->property("curl_pitch").toDouble(), f.curl_pitch);
        const QString text = label("shapeFigures")->text();
        QVERIFY2(text.contains("requested 0.300") && text.contains("requested 1.50"),
                 qPrintable(text));
        // The measured curl is the requested one (statistics.md: within a few %).
        QVERIFY2(std::abs(f.curl_radius - 0.3) < 0.03, qPrintable(QString::number(f.curl_radius)));
        QVERIFY2(std::abs(f.curl_pitch - 1.5) < 0.1, qPrintable(QString::number(f.curl_pitch)));
        QVERIFY(session_->setParams(kWisp, before));
        settle();
    }

    void onAHeadInMillimetresTheDockShowsCentimetres()
    {
        // The default head read as millimetres (10 head units per cm) with a new wisp of the
        // defaults: libhair's bundles report cm and the dock shows them as they are, so the 3 cm
        // key strand reads 3 cm (not 30, its head units, nor 0.3, cm converted again).
        session_->importHead(QString::fromStdString(head().source_path()),
                             hair::LengthUnit{"mm", 0.1});
        QCOMPARE(QString::fromStdString(head().units().name), QString("mm"));
        const std::vector<std::uint32_t>& scalp = head().scalp_triangles();
        const auto id = session_->createWisp(
            std::vector<std::uint32_t>(scalp.begin() + 100, scalp.begin() + 160));
        QVERIFY(id.has_value());
        if (!dock()->isVisible())
            dock()->show();
        dock()->setScope(StatisticsModel::Scope::Wisp);
        view()->selectWisp(*id);
        settle();
        QVERIFY2(std::abs(value("keyLength") - 3.0) < 1e-9,
                 qPrintable(QString::number(value("keyLength"), 'g', 17)));
        QVERIFY(label("keyLength")->text().endsWith(" cm"));
        // The histogram's bins span 90-100% of 3 cm, in cm.
        const std::vector<double> lower = columnOf(dock()->lengthBars(), "lower");
        const std::vector<double> upper = columnOf(dock()->lengthBars(), "upper");
        QVERIFY(!lower.empty() && !upper.empty());
        QVERIFY2(std::abs(lower.front() - 2.7) < 1e-9, qPrintable(QString::number(lower.front())));
        QVERIFY2(std::abs(upper.back() - 3.0) < 1e-9, qPrintable(QString::number(upper.back())));
        // The fitted offset growth per control point beside the requested 0.05 cm.
        const double slope = label("offsetFit")->property("value").toDouble();
        QVERIFY2(std::abs(slope - 0.05) < 1e-3, qPrintable(QString::number(slope)));
        QVERIFY(label("offsetFit")->text().contains(" cm per control point"));
    }

private:
    std::unique_ptr<QTemporaryDir> tmp_;
    std::unique_ptr<StyleSession> session_;
    std::unique_ptr<MainWindow> window_;
    apptest::DialogCloser dialogCloser_;
    QStringList& dialogs_{dialogCloser_.texts};
};

int main(int argc, char** argv)
{
    // Before the QApplication exists, or VTK gets no usable OpenGL context. Without a display
    // the xcb platform cannot start: use the offscreen one so initTestCase can skip cleanly.
    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    if (!haveDisplay())
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    TestStatisticsDock test;
    QTEST_SET_MAIN_SOURCE_PATH
    return QTest::qExec(&test, argc, argv);
}

#include "test_statistics_dock.moc"
