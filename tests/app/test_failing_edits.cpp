// StyleSession when something fails: an edit whose strands cannot be generated is refused and
// changes nothing; no exception ever escapes an undo command; an undo or redo whose strands
// cannot be generated still moves the document with the history (docs/reliability.md).
#include <memory>
#include <stdexcept>

#include <QSignalSpy>
#include <QtTest>

#include "DocumentEditCommand.h"
#include "StyleSession.h"
#include "app_fixtures.h"
#include "libhair/errors.h"
#include "libhair/wisp_generator.h"

namespace {

using apptest::scalpTriangles;
using apptest::sharedDefaultHead;

hair::HairStrands generated(const StyleSession& s, std::uint32_t id)
{
    hair::HairStrands out;
    hair::generate_wisp(s.document(), id, s.head(), out);
    return out;
}

} // namespace

class TestFailingEdits : public QObject
{
    Q_OBJECT

private slots:
    void init()
    {
        session_ = std::make_unique<StyleSession>();
        session_->newStyle(sharedDefaultHead());
    }
    void cleanup() { session_.reset(); }

    void aRunnerThatGivesUpDuringUndoOfASeedChangeRegeneratesInPlace()
    {
        // Undo offers no cancel, but a runner may still come back without the work done (its
        // dialog closed): the exception that says so used to escape the undo command, after the
        // document had changed and before the strands had.
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 6));
        QVERIFY(s.setStyleSeed(5));
        s.setLongWorkRunner([](const QString&, bool, const std::function<void(const StyleSession::Progress&)>&) {
            return false;
        });
        s.undoStack()->undo();
        QCOMPARE(s.document().seed, std::uint64_t{1});
        QCOMPARE(s.undoStack()->index(), 1);
        QVERIFY(s.strands(a).points == generated(s, a).points);
        s.undoStack()->redo();
        QCOMPARE(s.document().seed, std::uint64_t{5});
        QVERIFY(s.strands(a).points == generated(s, a).points);
    }

private:
    std::unique_ptr<StyleSession> session_;
};

QTEST_MAIN(TestFailingEdits)
#include "test_failing_edits.moc"
