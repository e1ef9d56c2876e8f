// StyleSession when something fails: an edit whose strands cannot be generated is refused and
// changes nothing; no exception ever escapes an undo command; an undo or redo whose strands
// cannot be generated still moves the document with the history (docs/reliability.md).
#include <memory>
#include <stdexcept>
#include <vector>

#include <QSignalSpy>
#include <QtTest>

#include "DocumentEditCommand.h"
#include "StyleSession.h"
#include "app_fixtures.h"
#include "hair/base/errors.h"
#include "hair/generation/wisp_generator.h"

namespace {

using apptest::scalpTriangles;
using apptest::sharedDefaultHead;

hair::HairStrands generated(const StyleSession& s, std::uint32_t id)
{
    hair::HairStrands out;
    hair::generate_wisp(s.document(), id, s.head(), out);
    return out;
}

//! The bytes libhair estimates for the full generation of wisp `id`: a budget it just fits.
std::uint64_t budgetOf(const StyleSession& s, std::uint32_t id)
{
    return hair::estimate_wisp(s.document(), id, s.head()).bytes;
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
        s.setLongWorkRunner(
            [](const QString&, bool, const std::function<void(const StyleSession::Progress&)>&) {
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

    void anEditOverThePointLimitIsRefusedAndChangesNothing()
    {
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 20));
        const std::uint32_t b = *s.createWisp(scalpTriangles(30, 4));
        const std::uint64_t bound = budgetOf(s, a);
        s.setMemoryBudget(bound); // wisp a just fits
        const hair::StyleDocument before = s.document();
        const hair::PointBuffer pointsA = s.strands(a).points;
        const std::uint64_t genA = s.generationCount(a);
        const int steps = s.undoStack()->count();
        QSignalSpy errors(&s, &StyleSession::errorOccurred);
        QSignalSpy changed(&s, &StyleSession::wispChanged);

        hair::DistributionParams p = s.wisp(a)->params;
        p.density *= 3.0;
        QVERIFY(!s.setParams(a, p));
        QCOMPARE(errors.count(), 1);
        const QString message = errors.last().at(0).toString();
        QVERIFY2(message.startsWith("Could not change density: the strands of wisp " +
                                    QString::number(a) + " cannot be generated"),
                 qPrintable(message));
        QVERIFY2(message.contains("over the memory budget of") &&
                     message.contains("(" + QString::number(bound) + " bytes;"),
                 qPrintable(message));
        // More triangles, and a copy of the too-big wisp elsewhere: refused the same way.
        QVERIFY(!s.setWispTriangles(b, scalpTriangles(30, 60)));
        hair::StyleDefaults d = s.document().defaults;
        d.params.density = 2000.0;
        QVERIFY(s.setDefaults(d)); // nothing is generated for defaults
        QVERIFY(!s.createWisp(scalpTriangles(100, 20)));
        s.undoStack()->undo(); // the defaults back
        const hair::StyleDocument stillBefore = s.document();
        QVERIFY(stillBefore == before);
        // A new style seed that would need more points for any wisp is refused as a whole.
        s.setMemoryBudget(bound - 1);
        QVERIFY(!s.setStyleSeed(99));
        QCOMPARE(errors.count(), 4);
        QVERIFY2(errors.last().at(0).toString().contains("over the memory budget"),
                 qPrintable(errors.last().at(0).toString()));

        QVERIFY(s.document() == before);
        QCOMPARE(s.undoStack()->count(), steps + 1); // the defaults step, undone
        QCOMPARE(s.undoStack()->index(), steps);
        QCOMPARE(s.strands(a).points, pointsA);
        QCOMPARE(s.generationCount(a), genA);
        QCOMPARE(changed.count(), 0);
    }

    void aPreviewCannotAcceptWhatTheFullGenerationWouldRefuse()
    {
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 20));
        const hair::StyleDocument before = s.document();
        s.setPreviewFraction(0.1);
        s.setPreviewing(true); // as the view does while a handle is dragged
        s.setMemoryBudget(budgetOf(s, a));
        // Doubling the density fits at a tenth, not in full.
        hair::DistributionParams p = s.wisp(a)->params;
        p.density *= 2.0;
        QVERIFY(!s.setParams(a, p));
        QVERIFY(s.document() == before);
        // A move that keeps the point count is accepted at the preview fraction, and the full
        // generation at the end of the drag succeeds.
        const glm::dvec3 q = s.wisp(a)->control_points[2].position;
        QVERIFY(s.moveControlPoint(a, 2, q + glm::dvec3(0.2, 0.0, 0.0), true));
        s.finishDrag();
        s.setPreviewing(false);
        QVERIFY(s.strands(a).points == generated(s, a).points);
    }

    void anUndoWhoseStrandsCannotBeGeneratedStillFollowsTheHistory()
    {
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 20)); // density 120
        const hair::StyleDocument dense = s.document();
        hair::DistributionParams p = s.wisp(a)->params;
        p.density = 20.0;
        QVERIFY(s.setParams(a, p));
        const hair::StyleDocument sparse = s.document();
        // Memory is short now: the sparse wisp fits, the dense one does not.
        s.setMemoryBudget(budgetOf(s, a));
        QSignalSpy errors(&s, &StyleSession::errorOccurred);

        s.undoStack()->undo(); // no exception, whatever happens inside
        QVERIFY(s.document() == dense);
        QCOMPARE(s.undoStack()->index(), 1);
        QCOMPARE(s.strands(a).strand_count(), std::size_t{0});
        QCOMPARE(errors.count(), 1);
        QVERIFY2(errors.last().at(0).toString().startsWith(
                     "The strands of wisp " + QString::number(a) + " could not be generated"),
                 qPrintable(errors.last().at(0).toString()));

        s.undoStack()->redo();
        QVERIFY(s.document() == sparse);
        QVERIFY(s.strands(a).points == generated(s, a).points);
        s.setMemoryBudget(hair::default_memory_budget_bytes); // memory is back
        s.undoStack()->undo();
        QVERIFY(s.document() == dense);
        QVERIFY(s.strands(a).points == generated(s, a).points);
        QCOMPARE(errors.count(), 1);
    }

    void aViewThatThrowsCannotTakeAnUndoStepWithIt()
    {
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 6));
        const hair::StyleDocument before = s.document();
        int calls = 0;
        connect(&s, &StyleSession::wispChanged, this, [&calls](std::uint32_t) {
            ++calls;
            throw std::runtime_error("the view fell over");
        });
        QSignalSpy errors(&s, &StyleSession::errorOccurred);
        hair::DistributionParams p = s.wisp(a)->params;
        p.density = 40.0;
        QVERIFY(s.setParams(a, p)); // the edit itself is complete before the views hear of it
        const hair::StyleDocument after = s.document();
        QCOMPARE(s.wisp(a)->params.density, 40.0);
        QCOMPARE(s.undoStack()->count(), 2);
        QVERIFY(s.strands(a).points == generated(s, a).points);
        s.undoStack()->undo();
        QVERIFY(s.document() == before);
        QVERIFY(s.strands(a).points == generated(s, a).points);
        s.undoStack()->redo();
        QVERIFY(s.document() == after);
        QCOMPARE(calls, 3);
        QCOMPARE(errors.count(), 3);
        QVERIFY(errors.last().at(0).toString().contains("the view fell over"));
    }

    void aPushedStepWhoseDocumentCannotBeBuiltIsDropped()
    {
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 6));
        const std::uint32_t b = *s.createWisp(scalpTriangles(20, 6));
        const hair::StyleDocument before = s.document();
        const hair::PointBuffer points = s.strands(a).points;
        QSignalSpy errors(&s, &StyleSession::errorOccurred);
        // A delta that cannot apply to this document: its wisp order lacks the wisps.
        DocumentDelta broken;
        broken.orderBefore = std::vector<std::uint32_t>{a, b};
        broken.orderAfter = std::vector<std::uint32_t>{};
        s.undoStack()->push(new DocumentEditCommand(&s, "Broken", broken));
        QCOMPARE(s.undoStack()->count(), 2);
        QCOMPARE(s.undoStack()->undoText(), QString("Create Wisp"));
        QVERIFY(s.document() == before);
        QCOMPARE(s.strands(a).points, points);
        QCOMPARE(errors.count(), 1);
        QVERIFY2(errors.last().at(0).toString().startsWith("Could not redo \"Broken\": "),
                 qPrintable(errors.last().at(0).toString()));
    }

    void anUndoStepWhoseDocumentCannotBeBuiltClearsTheHistoryAndKeepsTheDocument()
    {
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 6));
        const std::uint32_t b = *s.createWisp(scalpTriangles(20, 6));
        // Applies forward (the order it names is the document's), not backward.
        DocumentDelta broken;
        broken.orderBefore = std::vector<std::uint32_t>{};
        broken.orderAfter = std::vector<std::uint32_t>{a, b};
        s.undoStack()->push(new DocumentEditCommand(&s, "Half Broken", broken));
        QCOMPARE(s.undoStack()->count(), 3);
        const hair::StyleDocument now = s.document();
        QSignalSpy errors(&s, &StyleSession::errorOccurred);

        s.undoStack()->undo();
        QVERIFY(s.document() == now);
        QCOMPARE(errors.count(), 2); // what failed, and that the history is lost
        QVERIFY(errors.first().at(0).toString().startsWith("Could not undo \"Half Broken\": "));
        QVERIFY(errors.last().at(0).toString().contains("undo history"));
        // Until the history is cleared, undo and redo change nothing; a new edit applies.
        s.undoStack()->undo();
        QVERIFY(s.document() == now);
        QVERIFY(s.setWispColour(b, {0.9f, 0.1f, 0.1f}));
        QCOMPARE(s.wisp(b)->colour, (std::array<float, 3>{0.9f, 0.1f, 0.1f}));
        QTRY_COMPARE(s.undoStack()->count(), 0);
        QCOMPARE(s.wisp(b)->colour, (std::array<float, 3>{0.9f, 0.1f, 0.1f}));
        const hair::StyleDocument kept = s.document();
        QVERIFY(s.isDirty());
        QVERIFY(s.strands(a).points == generated(s, a).points);
        QVERIFY(s.strands(b).points == generated(s, b).points);
        // Editing goes on with a fresh history.
        QVERIFY(s.renameWisp(a, "kept"));
        QCOMPARE(s.undoStack()->count(), 1);
        s.undoStack()->undo();
        QVERIFY(s.document() == kept);
    }

private:
    std::unique_ptr<StyleSession> session_;
};

QTEST_MAIN(TestFailingEdits)
#include "test_failing_edits.moc"
