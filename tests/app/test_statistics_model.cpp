// StatisticsModel on the smooth demo style: its figures are libhair's (wisp_* and style_*
// functions on the session's strands), they follow session edits after the debounce, the style's
// come from the worker thread and stale results are dropped, nothing is computed unless wanted,
// and the CSV export is the file the real `hairgen stats` writes. No widgets: runs offscreen.
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>

#include <QElapsedTimer>
#include <QProcess>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>

#include "StatisticsModel.h"
#include "app_fixtures.h"
#include "StyleSession.h"
#include "hair/analysis/hair_statistics.h"
#include "hair/analysis/statistics_export.h"
#include "hair/generation/wisp_generator.h"

namespace {

constexpr std::uint32_t kWisp = 120;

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

} // namespace

class TestStatisticsModel : public QObject
{
    Q_OBJECT

private:
    StyleSession& session() { return *session_; }
    const hair::HairStrands& wispStrands() { return session_->strands(kWisp); }

    //! The wisp's figures in the model equal those of the single-figure libhair functions.
    void checkWispAgainstLibrary(const hair::WispStatistics& w)
    {
        const hair::StyleDocument& doc = session_->document();
        const hair::Head& head = session_->head();
        const hair::HairStrands& strands = wispStrands();
        const hair::StatisticsOptions options;
        const hair::DensityFigures d = hair::wisp_density(doc, head, strands, kWisp, options);
        QCOMPARE(w.density.strand_count, d.strand_count);
        QCOMPARE(w.density.strand_count, std::uint64_t{strands.strand_count()});
        QCOMPARE(w.density.area_cm2, d.area_cm2);
        QCOMPARE(w.density.requested_density, d.requested_density);
        QCOMPARE(w.density.achieved_density, d.achieved_density);
        QCOMPARE(w.key_length, strands.wisps.front().key_length);
        const hair::Histogram h = hair::wisp_length_histogram(doc, head, strands, kWisp, options);
        QCOMPARE(w.length_histogram.counts, h.counts);
        QCOMPARE(w.length_histogram.expected, h.expected);
        const hair::GoodnessOfFit fit = hair::chi_square_fit(h, options.min_expected);
        QCOMPARE(w.length_fit.chi_square, fit.chi_square);
        QCOMPARE(w.length_fit.degrees_of_freedom, fit.degrees_of_freedom);
        QCOMPARE(w.length_fit.p_value, fit.p_value);
        const hair::OffsetProfile p = hair::wisp_offset_profile(doc, head, strands, kWisp, options);
        QCOMPARE(w.offsets.offset.size(), p.offset.size());
        for (std::size_t i = 0; i < p.offset.size(); ++i)
        {
            QCOMPARE(w.offsets.offset[i].count, p.offset[i].count);
            QVERIFY(same(w.offsets.offset[i].mean, p.offset[i].mean));
            QVERIFY(same(w.offsets.offset[i].sd, p.offset[i].sd));
            QVERIFY(same(w.offsets.key_distance[i].mean, p.key_distance[i].mean));
        }
        QCOMPARE(w.offset_growth_fit.slope, hair::fit_offset_growth(p).slope);
    }

private slots:
    void init()
    {
        session_ = std::make_unique<StyleSession>();
        apptest::openDemoStyle(*session_);
        QVERIFY(session_->wisp(kWisp) != nullptr);
        model_ = std::make_unique<StatisticsModel>(session_.get());
    }
    void cleanup()
    {
        model_.reset();
        session_.reset();
    }

    void theWispFiguresAreTheLibraryFunctionsValues()
    {
        model_->setWanted(this, StatisticsModel::Scope::Wisp, true);
        model_->setWisp(kWisp);
        QVERIFY(model_->isCurrent(StatisticsModel::Scope::Wisp));
        const auto w = model_->wispStatistics();
        QVERIFY(w != nullptr);
        QCOMPARE(w->wisp_id, kWisp);
        QVERIFY(w->density.strand_count > 100);
        checkWispAgainstLibrary(*w);
        // The requested density is the wisp's own parameter.
        QCOMPARE(w->density.requested_density, session_->wisp(kWisp)->params.density);

        model_->setWisp(std::nullopt);
        QVERIFY(model_->wispStatistics() == nullptr);
        QVERIFY(!model_->error(StatisticsModel::Scope::Wisp).isEmpty());
    }

    void aDensityChangeThroughTheSessionUpdatesTheFiguresAfterTheDebounce()
    {
        model_->setWanted(this, StatisticsModel::Scope::Wisp, true);
        model_->setWisp(kWisp);
        const auto before = model_->wispStatistics();
        QSignalSpy changed(model_.get(), &StatisticsModel::wispStatisticsChanged);
        hair::DistributionParams p = session_->wisp(kWisp)->params;
        p.density *= 2.5;
        QElapsedTimer clock;
        clock.start();
        QVERIFY(session_->setParams(kWisp, p));
        // Not at once: after the debounce delay.
        QVERIFY(!model_->isCurrent(StatisticsModel::Scope::Wisp));
        QCOMPARE(model_->wispStatistics(), before);
        QVERIFY(changed.wait(5000));
        QVERIFY(clock.elapsed() >= model_->delay() - 10);
        QCOMPARE(changed.count(), 1);
        const auto after = model_->wispStatistics();
        QVERIFY(after != nullptr && after != before);
        checkWispAgainstLibrary(*after);
        QCOMPARE(after->density.requested_density, p.density);
        QVERIFY(after->density.strand_count > 2 * before->density.strand_count);
        QVERIFY(after->length_histogram.counts != before->length_histogram.counts);
    }

    void theStyleFiguresComeFromTheWorkerAndEqualStyleStatistics()
    {
        QVERIFY(model_->styleStatistics() == nullptr);
        QSignalSpy changed(model_.get(), &StatisticsModel::styleStatisticsChanged);
        model_->setWanted(this, StatisticsModel::Scope::Style, true);
        // Computing on the worker: the call returned at once, the figures come later.
        QVERIFY(changed.wait(60000));
        QVERIFY(model_->isCurrent(StatisticsModel::Scope::Style));
        const auto s = model_->styleStatistics();
        QVERIFY(s != nullptr);

        hair::HairStrands strands;
        hair::generate_style(session_->document(), session_->head(), strands);
        const hair::StyleStatistics expected =
            hair::style_statistics(session_->document(), session_->head(), strands, {});
        QCOMPARE(s->wisps.size(), std::size_t{394});
        QCOMPARE(s->density.strand_count, std::uint64_t{strands.strand_count()});
        QCOMPARE(s->root_density.roots, expected.root_density.roots);
        QVERIFY(hair::statistics_csv(*s) == hair::statistics_csv(expected));
    }

    void onlyTheRegeneratedWispIsMeasuredAgainstTheHeadAgain()
    {
        QVERIFY(session_->document().collision.enabled); // the smooth demo keeps hair out
        model_->setWanted(this, StatisticsModel::Scope::Style, true);
        QTRY_VERIFY_WITH_TIMEOUT(model_->isCurrent(StatisticsModel::Scope::Style), 60000);
        QCOMPARE(model_->styleWispsMeasured(), 394);
        hair::DistributionParams p = session_->wisp(kWisp)->params;
        p.density *= 1.5;
        QVERIFY(session_->setParams(kWisp, p));
        QTRY_VERIFY_WITH_TIMEOUT(model_->isCurrent(StatisticsModel::Scope::Style), 60000);
        QCOMPARE(model_->styleWispsMeasured(), 1);
        // The kept figures of the other 393 wisps and the fresh one equal a full measurement.
        const auto s = model_->styleStatistics();
        QVERIFY(s != nullptr && s->head_collision);
        const hair::HairStrands all = session_->styleStrands();
        const hair::HeadPenetration measured =
            hair::measure_head_penetration(all, session_->head());
        QCOMPARE(s->head.points_checked, measured.points_checked);
        QCOMPARE(s->head.points_inside, measured.points_inside);
        QCOMPARE(s->head.points_pushed, measured.points_pushed);
        QCOMPARE(s->head.deepest_cm, measured.deepest_cm);
        QVERIFY(s->head.points_checked > 1000000);
    }

    void aChangeWhileTheWorkerRunsEndsWithTheFiguresOfTheLastState()
    {
        model_->setWanted(this, StatisticsModel::Scope::Style, true);
        QTRY_VERIFY_WITH_TIMEOUT(model_->isCurrent(StatisticsModel::Scope::Style), 60000);
        // Two edits, the second while the first one's computation may still run.
        hair::DistributionParams p = session_->wisp(kWisp)->params;
        p.density = 300.0;
        QVERIFY(session_->setParams(kWisp, p));
        QTest::qWait(model_->delay() + 20);
        p.density = 40.0;
        QVERIFY(session_->setParams(kWisp, p));
        QVERIFY(!model_->isCurrent(StatisticsModel::Scope::Style));
        QTRY_VERIFY_WITH_TIMEOUT(model_->isCurrent(StatisticsModel::Scope::Style), 60000);
        const auto s = model_->styleStatistics();
        QVERIFY(s != nullptr);
        const hair::HairStrands all = session_->styleStrands();
        QCOMPARE(s->density.strand_count, std::uint64_t{all.strand_count()});
        const auto it =
            std::find_if(s->wisps.begin(), s->wisps.end(),
                         [](const hair::WispStatistics& w) { return w.wisp_id == kWisp; });
        QVERIFY(it != s->wisps.end());
        QCOMPARE(it->params.density, 40.0);
        QCOMPARE(it->density.strand_count, std::uint64_t{wispStrands().strand_count()});
    }

    void anotherDocumentDropsTheFiguresOfTheOldOne()
    {
        model_->setWanted(this, StatisticsModel::Scope::Wisp, true);
        model_->setWanted(this, StatisticsModel::Scope::Style, true);
        model_->setWisp(kWisp);
        QTRY_VERIFY_WITH_TIMEOUT(model_->isCurrent(StatisticsModel::Scope::Style), 60000);
        QVERIFY(model_->styleStatistics() != nullptr && model_->wispStatistics() != nullptr);
        // An edit starts a computation for the old document; the new document arrives meanwhile.
        hair::DistributionParams p = session_->wisp(kWisp)->params;
        p.density = 200.0;
        QVERIFY(session_->setParams(kWisp, p));
        QTest::qWait(model_->delay() + 20);
        session_->newStyle(std::const_pointer_cast<hair::Head>(session_->sharedHead()));
        QVERIFY(model_->styleStatistics() == nullptr);
        QVERIFY(model_->wispStatistics() == nullptr);
        QCOMPARE(model_->wisp(), std::optional<std::uint32_t>());
        QTRY_VERIFY_WITH_TIMEOUT(model_->isCurrent(StatisticsModel::Scope::Style), 60000);
        const auto s = model_->styleStatistics();
        QVERIFY(s != nullptr);
        QCOMPARE(s->wisps.size(), std::size_t{0});
        QCOMPARE(s->density.strand_count, std::uint64_t{0});
    }

    void nothingIsComputedUnlessWanted()
    {
        model_->setWisp(kWisp);
        hair::DistributionParams p = session_->wisp(kWisp)->params;
        p.density = 90.0;
        QVERIFY(session_->setParams(kWisp, p));
        QTest::qWait(model_->delay() + 100);
        QVERIFY(model_->wispStatistics() == nullptr);
        QVERIFY(model_->styleStatistics() == nullptr);
        QVERIFY(!model_->isCurrent(StatisticsModel::Scope::Wisp));
        // Wanting it computes it at once (the wisp's on this thread).
        model_->setWanted(this, StatisticsModel::Scope::Wisp, true);
        QVERIFY(model_->wispStatistics() != nullptr);
        QCOMPARE(model_->wispStatistics()->density.requested_density, 90.0);
    }

    void theStyleCsvIsTheFileHairgenStatsWrites()
    {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const QString ours = dir.filePath("app.csv"), theirs = dir.filePath("hairgen.csv");
        // Not wanted by anyone: writeCsv computes what it writes.
        QCOMPARE(model_->writeCsv(StatisticsModel::Scope::Style, ours), QString());
        QProcess hairgen;
        hairgen.start(QStringLiteral(HAIRGEN_PATH),
                      {"stats", "--style", StyleSession::defaultStylePath(), "--out", theirs});
        QVERIFY(hairgen.waitForFinished(120000));
        QCOMPARE(hairgen.exitCode(), 0);
        const std::string a = readFile(ours), b = readFile(theirs);
        QVERIFY(a.size() > 100000);
        QVERIFY2(a == b, "the app's CSV differs from hairgen stats --out");
        QVERIFY(a == hair::statistics_csv(*model_->styleStatistics()));

        // The wisp's file: libhair's wisp writer, which is that wisp's rows of the style file.
        const QString wisp = dir.filePath("wisp.csv");
        QVERIFY(!model_->writeCsv(StatisticsModel::Scope::Wisp, wisp).isEmpty()); // no wisp yet
        model_->setWisp(kWisp);
        QCOMPARE(model_->writeCsv(StatisticsModel::Scope::Wisp, wisp), QString());
        QVERIFY(readFile(wisp) == hair::wisp_statistics_csv(*model_->wispStatistics()));
        // Its rows are those of the style file, but for first_strand: the wisp's strands alone
        // start at 0.
        const std::string rows = readFile(wisp);
        const std::string first = "wisp," + std::to_string(kWisp) + ",first_strand,,";
        QVERIFY(rows.find(first + "0\n") != std::string::npos);
        const std::string afterFirst = rows.substr(rows.find('\n', rows.find(first)) + 1);
        QVERIFY(afterFirst.size() > 10000);
        QVERIFY(a.find(afterFirst) != std::string::npos);
    }

    void theStyleCsvCarriesHairgensSidecarAndHairgenReproducesIt()
    {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const QString ours = dir.filePath("app.csv"), sidecar = ours + ".provenance.json";
        QString note = QStringLiteral("unset");
        QCOMPARE(model_->writeCsv(StatisticsModel::Scope::Style, ours, &note), QString());
        QVERIFY2(note.isEmpty(), qPrintable(note));
        QVERIFY(QFile::exists(sidecar));
        const std::string csv = readFile(ours), record = readFile(sidecar);
        // `hairgen reproduce` of the app's record writes the app's CSV, byte for byte.
        const QString again = dir.filePath("again.csv");
        QProcess reproduce;
        reproduce.start(QStringLiteral(HAIRGEN_PATH), {"reproduce", sidecar, "--out", again});
        QVERIFY(reproduce.waitForFinished(120000));
        QVERIFY2(reproduce.exitCode() == 0, reproduce.readAllStandardError().constData());
        QVERIFY2(readFile(again) == csv, "hairgen reproduce wrote another CSV than the app's");
        QVERIFY(readFile(again + ".provenance.json") == record);
        // The sidecar is the one `hairgen stats --out <the same path>` writes.
        QProcess stats;
        stats.start(QStringLiteral(HAIRGEN_PATH),
                    {"stats", "--style", StyleSession::defaultStylePath(), "--out", ours});
        QVERIFY(stats.waitForFinished(120000));
        QCOMPARE(stats.exitCode(), 0);
        QVERIFY2(readFile(sidecar) == record, "the app's sidecar differs from hairgen stats'");
        QVERIFY(readFile(ours) == csv);
    }

    void anUnsavedStyleGetsNoSidecarAndAnOldOneIsRemoved()
    {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const QString ours = dir.filePath("app.csv"), sidecar = ours + ".provenance.json";
        QCOMPARE(model_->writeCsv(StatisticsModel::Scope::Style, ours), QString());
        QVERIFY(QFile::exists(sidecar));
        hair::DistributionParams p = session_->wisp(kWisp)->params;
        p.density = 90.0;
        QVERIFY(session_->setParams(kWisp, p));
        QString note;
        QCOMPARE(model_->writeCsv(StatisticsModel::Scope::Style, ours, &note), QString());
        QVERIFY2(note.contains("unsaved changes"), qPrintable(note));
        QVERIFY2(!QFile::exists(sidecar),
                 "a sidecar of the saved style stayed beside the CSV of the edited one");
        QVERIFY(readFile(ours) == hair::statistics_csv(*model_->styleStatistics()));
        QVERIFY(model_->styleStatistics()->wisps.size() > 0);
        QVERIFY(!model_->styleRecord(ours, nullptr).has_value());
        // Previewing strands are no hairgen stats run either; a wisp's table never has a record.
        session_->undoStack()->undo();
        QVERIFY(model_->styleRecord(ours, nullptr).has_value());
        session_->setPreviewing(true);
        QString why;
        QVERIFY(!model_->styleRecord(ours, &why).has_value());
        QVERIFY2(why.contains("preview"), qPrintable(why));
        session_->setPreviewing(false);
        model_->setWisp(kWisp);
        QCOMPARE(model_->writeCsv(StatisticsModel::Scope::Wisp, dir.filePath("w.csv"), &note),
                 QString());
        QVERIFY2(note.contains("wisp"), qPrintable(note));
        QVERIFY(!QFile::exists(dir.filePath("w.csv.provenance.json")));
    }

    void anUnwritablePathGivesAMessageInPlainWords()
    {
        model_->setWisp(kWisp);
        const QString path = QStringLiteral("/nonexistent-folder/stats.csv");
        const QString message = model_->writeCsv(StatisticsModel::Scope::Wisp, path);
        QVERIFY2(message.contains(path), qPrintable(message));
        QVERIFY2(message.startsWith("Could not write"), qPrintable(message));
        QVERIFY(!QFile::exists(path));
    }

private:
    std::unique_ptr<StyleSession> session_;
    std::unique_ptr<StatisticsModel> model_;
};

QTEST_GUILESS_MAIN(TestStatisticsModel)

#include "test_statistics_model.moc"
