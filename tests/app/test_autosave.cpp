// Autosave and crash recovery: the recovery file appears after the interval of unsaved changes,
// holds the document, goes away on a clean save, an undo back to the saved state, a new
// document or a close; recoveries of dead processes are found (and those of live ones are not);
// restoring one gives the document back, unsaved, with its original file name; a failing
// autosave says so and changes nothing.
#include <memory>

#include <QElapsedTimer>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>

#include <unistd.h>

#include "Autosave.h"
#include "StyleSession.h"
#include "app_fixtures.h"
#include "recovery_fixtures.h"
#include "hair/style/style_document.h"
#include "hair/style/style_json.h"

namespace {

using apptest::deadPid;
using apptest::leaveAsCrashed;
using apptest::scalpTriangles;
using apptest::sharedDefaultHead;

} // namespace

class TestAutosave : public QObject
{
    Q_OBJECT

private slots:
    void init()
    {
        dir_ = std::make_unique<QTemporaryDir>();
        QVERIFY(dir_->isValid());
        session_ = std::make_unique<StyleSession>();
        session_->newStyle(sharedDefaultHead());
    }
    void cleanup()
    {
        session_.reset();
        dir_.reset();
    }

    void theRecoveryFileHoldsTheDocumentAfterTheInterval()
    {
        Autosave autosave(session_.get(), dir_->filePath("recovery"), 1);
        QSignalSpy saved(&autosave, &Autosave::saved);
        QVERIFY(autosave.recoveryFile().isEmpty());
        // Not at once: a second after the first unsaved change, however busy the machine (a
        // coarse timer may fire up to 5% early, never more).
        QElapsedTimer sinceChange;
        qint64 savedAfterMs = -1;
        connect(&autosave, &Autosave::saved, this, [&] {
            if (savedAfterMs < 0)
                savedAfterMs = sinceChange.elapsed();
        });
        sinceChange.start();
        QVERIFY(session_->createWisp(scalpTriangles(0, 4)));
        QCOMPARE(saved.count(), 0);
        QTRY_COMPARE_WITH_TIMEOUT(saved.count(), 1, 10000);
        QVERIFY2(savedAfterMs >= 950, qPrintable(QString::number(savedAfterMs)));
        const QString file = autosave.recoveryFile();
        QVERIFY(QFileInfo::exists(file));
        hair::StyleDocument recovered = hair::load_style(file.toStdString());
        QVERIFY(QDir::isAbsolutePath(QString::fromStdString(recovered.head.path)));
        recovered.head.path = session_->document().head.path;
        QVERIFY(recovered == session_->document());
        // Nothing new: no new write.
        QTest::qWait(1300);
        QCOMPARE(saved.count(), 1);
        // A further change is autosaved again.
        QVERIFY(session_->renameWisp(session_->document().wisps[0].id, "fringe"));
        QTRY_COMPARE_WITH_TIMEOUT(saved.count(), 2, 10000);
        QCOMPARE(hair::load_style(file.toStdString()).wisps[0].name, std::string("fringe"));
    }

    void aCleanSaveAnUndoToTheSavedStateOrANewDocumentRemoveIt()
    {
        Autosave autosave(session_.get(), dir_->filePath("recovery"), 60);
        QVERIFY(session_->createWisp(scalpTriangles(0, 4)));
        QVERIFY(autosave.flush());
        QVERIFY(QFileInfo::exists(autosave.recoveryFile()));
        const QString first = autosave.recoveryFile();
        session_->saveStyle(dir_->filePath("saved.json"));
        QVERIFY(!QFileInfo::exists(first));
        QVERIFY(autosave.recoveryFile().isEmpty());

        // Undo to the saved state.
        QVERIFY(session_->createWisp(scalpTriangles(10, 4)));
        QVERIFY(autosave.flush());
        const QString second = autosave.recoveryFile();
        QVERIFY(QFileInfo::exists(second));
        session_->undoStack()->undo();
        QVERIFY(!session_->isDirty());
        QVERIFY(!QFileInfo::exists(second));

        // A new document (the user saved or discarded the old one).
        QVERIFY(session_->createWisp(scalpTriangles(20, 4)));
        QVERIFY(autosave.flush());
        const QString third = autosave.recoveryFile();
        session_->newStyle(sharedDefaultHead());
        QVERIFY(!QFileInfo::exists(third));
        QVERIFY(QDir(dir_->filePath("recovery")).entryList(QDir::Files).isEmpty());
    }

    void aCloseRemovesItAndACrashLeavesItToBeFound()
    {
        const QString dir = dir_->filePath("recovery");
        const QString crashed = dir_->filePath("crashed");
        QVERIFY(QDir().mkpath(crashed));
        hair::StyleDocument atCrash;
        {
            Autosave autosave(session_.get(), dir, 60);
            QVERIFY(session_->createWisp(scalpTriangles(0, 4)));
            session_->saveStyle(dir_->filePath("mine.json"));
            QVERIFY(session_->createWisp(scalpTriangles(30, 4)));
            QVERIFY(autosave.flush());
            atCrash = session_->document();
            // What a crash leaves: the files stay, their process is gone.
            leaveAsCrashed(autosave.recoveryFile(), crashed, deadPid());
            // And one of a Hair Studio that still runs (our parent process stands in for it).
            leaveAsCrashed(autosave.recoveryFile(), dir_->path(), ::getppid());
        }
        // A close (the destructor) removed this session's own files.
        QVERIFY(QDir(dir).entryList(QDir::Files).isEmpty());

        const std::vector<Autosave::Recovery> found = Autosave::orphans(crashed);
        QCOMPARE(found.size(), std::size_t{1});
        QCOMPARE(found[0].originalPath, dir_->filePath("mine.json"));
        QCOMPARE(found[0].name, QString("mine.json"));
        QVERIFY(found[0].savedAt.isValid());
        QVERIFY(found[0].savedAt.secsTo(QDateTime::currentDateTime()) < 60);
        QVERIFY(Autosave::orphans(dir_->path()).empty()); // its writer is alive

        // Restoring: the document as it was at the crash, unsaved, under its own file name.
        StyleSession restored;
        QSignalSpy dirty(&restored, &StyleSession::dirtyChanged);
        restored.adoptRecovered(StyleSession::loadStyle(found[0].styleFile, {}, 1.0),
                                found[0].originalPath);
        hair::StyleDocument doc = restored.document();
        doc.head.path = atCrash.head.path;
        QVERIFY(doc == atCrash);
        QVERIFY(restored.isDirty());
        QCOMPARE(restored.filePath(), dir_->filePath("mine.json"));
        QCOMPARE(restored.totalStrandCount(), session_->totalStrandCount());
        QVERIFY(!dirty.isEmpty());
        // Save writes it back to the original file and the recovery can go.
        restored.saveStyle(restored.filePath());
        QVERIFY(!restored.isDirty());
        Autosave::discard(found[0]);
        QVERIFY(Autosave::orphans(crashed).empty());
    }

    void aFailedAutosaveSaysSoAndChangesNothing()
    {
        // The recovery folder's path is taken by a file.
        QFile blocker(dir_->filePath("recovery"));
        QVERIFY(blocker.open(QIODevice::WriteOnly));
        blocker.close();
        Autosave autosave(session_.get(), dir_->filePath("recovery"), 60);
        QSignalSpy failed(&autosave, &Autosave::failed);
        QVERIFY(session_->createWisp(scalpTriangles(0, 4)));
        const hair::StyleDocument before = session_->document();
        QVERIFY(!autosave.flush());
        QCOMPARE(failed.count(), 1);
        QVERIFY2(failed[0][0].toString().contains("Autosave failed"),
                 qPrintable(failed[0][0].toString()));
        QVERIFY(session_->document() == before);
        QVERIFY(session_->isDirty());
        QCOMPARE(session_->undoStack()->count(), 1);
    }

    void intervalZeroTurnsItOff()
    {
        Autosave autosave(session_.get(), dir_->filePath("recovery"), 0);
        QSignalSpy saved(&autosave, &Autosave::saved);
        QVERIFY(session_->createWisp(scalpTriangles(0, 4)));
        QTest::qWait(1500);
        QCOMPARE(saved.count(), 0);
        autosave.setInterval(1);
        QTRY_COMPARE_WITH_TIMEOUT(saved.count(), 1, 10000);
    }

private:
    std::unique_ptr<QTemporaryDir> dir_;
    std::unique_ptr<StyleSession> session_;
};

QTEST_MAIN(TestAutosave)
#include "test_autosave.moc"
