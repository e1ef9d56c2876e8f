// Live symmetry in StyleSession (issue 13): an edit of a linked wisp edits its mirror twin in the
// same undo step, the links survive save and open, unlinking keeps both wisps, and the style's
// Live Symmetry setting is an undoable part of the document.
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>

#include <glm/geometric.hpp>

#include "StyleSession.h"
#include "app_fixtures.h"
#include "hair/style/style_editing.h"

namespace {

using apptest::scalpTriangles;
using apptest::sharedDefaultHead;

// The displacement `d` seen in the mirror (a direction: the plane's point does not matter).
glm::dvec3 mirrored(const hair::Plane& plane, const glm::dvec3& d)
{
    return d - 2.0 * glm::dot(d, plane.normal) * plane.normal;
}

} // namespace

class TestLiveSymmetry : public QObject
{
    Q_OBJECT

private slots:
    void init()
    {
        session_ = std::make_unique<StyleSession>();
        session_->newStyle(sharedDefaultHead());
        a_ = *session_->createWisp(scalpTriangles(40, 6));
        const auto b = session_->mirrorWisp(a_, true);
        QVERIFY(b);
        b_ = *b;
    }
    void cleanup() { session_.reset(); }

    void mirrorWispLinkedLinksTheNewWispInOneStep()
    {
        StyleSession& s = *session_;
        QCOMPARE(s.wisp(a_)->mirror_of, std::optional<std::uint32_t>(b_));
        QCOMPARE(s.wisp(b_)->mirror_of, std::optional<std::uint32_t>(a_));
        QCOMPARE(s.undoStack()->text(s.undoStack()->index() - 1), QString("Mirror Wisp, Linked"));
        QVERIFY(s.liveSymmetry());
        // A linked wisp is not linked a second time.
        QSignalSpy errors(&s, &StyleSession::errorOccurred);
        QVERIFY(!s.mirrorWisp(a_, true));
        QCOMPARE(errors.count(), 1);
        QVERIFY(errors.at(0).at(0).toString().contains("already linked to wisp"));
    }

    void aDragOfOneTwinMovesTheMirroredPointOfTheOtherAndOneUndoRestoresBoth()
    {
        StyleSession& s = *session_;
        const hair::Wisp a0 = *s.wisp(a_), b0 = *s.wisp(b_);
        const int steps = s.undoStack()->count();
        const std::uint64_t generatedB = s.generationCount(b_);
        QSignalSpy changed(&s, &StyleSession::wispChanged);
        const glm::dvec3 start = a0.control_points[2].position;
        const glm::dvec3 d(0.4, -0.3, 0.5);
        for (int step = 1; step <= 5; ++step)
        {
            QVERIFY(s.moveControlPoint(a_, 2, start + 0.2 * step * d, true));
            // The twin follows live, each move of the drag.
            const glm::dvec3 moved =
                s.wisp(b_)->control_points[2].position - b0.control_points[2].position;
            QVERIFY(glm::length(moved -
                                mirrored(s.document().head.symmetry_plane, 0.2 * step * d)) < 1e-9);
        }
        s.finishDrag();
        QCOMPARE(s.undoStack()->count(), steps + 1);
        QVERIFY(s.generationCount(b_) > generatedB); // the twin's strands regenerated
        QVERIFY(std::count_if(changed.begin(), changed.end(), [&](const QList<QVariant>& args) {
                    return args.at(0).value<std::uint32_t>() == b_;
                }) >= 5);
        // Its other points stay.
        QCOMPARE(s.wisp(b_)->control_points[1].position, b0.control_points[1].position);
        QCOMPARE(s.wisp(b_)->control_points[0].position, b0.control_points[0].position);

        s.undoStack()->undo();
        QVERIFY(*s.wisp(a_) == a0);
        QVERIFY(*s.wisp(b_) == b0);
        s.undoStack()->redo();
        QVERIFY(glm::length(s.wisp(a_)->control_points[2].position - (start + d)) < 1e-12);
    }

    void parameterAndKeyStrandEditsOfTheTwinAreFollowedByTheSource()
    {
        StyleSession& s = *session_;
        hair::DistributionParams p = s.wisp(b_)->params;
        p.density = 321.0;
        QVERIFY(s.setParams(b_, p));
        QCOMPARE(s.wisp(a_)->params.density, 321.0);
        const glm::dvec3 tip = s.wisp(b_)->control_points.back().position;
        QVERIFY(s.addControlPoint(b_, tip + glm::dvec3(0.0, -1.0, 0.5)));
        QCOMPARE(s.wisp(a_)->control_points.size(), s.wisp(b_)->control_points.size());
        QVERIFY(s.deleteControlPoint(a_, 1));
        QCOMPARE(s.wisp(b_)->control_points.size(), std::size_t{4});
        // Each was one step: three undos restore the linked pair as mirrored.
        s.undoStack()->undo();
        s.undoStack()->undo();
        s.undoStack()->undo();
        QCOMPARE(s.wisp(a_)->params.density, s.wisp(b_)->params.density);
        QVERIFY(s.wisp(a_)->params.density != 321.0);
    }

    void liveSymmetryOffKeepsTheLinksButDoesNotFollowThem()
    {
        StyleSession& s = *session_;
        QSignalSpy live(&s, &StyleSession::liveSymmetryChanged);
        QVERIFY(s.setLiveSymmetry(false));
        QCOMPARE(live.count(), 1);
        QVERIFY(!s.liveSymmetry());
        const hair::Wisp b0 = *s.wisp(b_);
        QVERIFY(s.moveControlPoint(
            a_, 2, s.wisp(a_)->control_points[2].position + glm::dvec3(0.5, 0.0, 0.0)));
        QVERIFY(*s.wisp(b_) == b0);
        QCOMPARE(s.wisp(a_)->mirror_of, std::optional<std::uint32_t>(b_));
        s.undoStack()->undo(); // the move
        s.undoStack()->undo(); // the setting
        QVERIFY(s.liveSymmetry());
        QCOMPARE(live.count(), 2);
        QCOMPARE(s.undoStack()->text(s.undoStack()->index()), QString("Turn Live Symmetry Off"));
    }

    void unlinkingKeepsBothWispsAndIsUndoable()
    {
        StyleSession& s = *session_;
        const hair::Wisp b0 = *s.wisp(b_);
        QVERIFY(s.unlinkMirrorTwin(a_));
        QCOMPARE(s.document().wisps.size(), std::size_t{2});
        QVERIFY(!s.wisp(a_)->mirror_of);
        QVERIFY(!s.wisp(b_)->mirror_of);
        QCOMPARE(s.wisp(b_)->control_points, b0.control_points);
        QVERIFY(s.moveControlPoint(
            a_, 2, s.wisp(a_)->control_points[2].position + glm::dvec3(0.5, 0.0, 0.0)));
        QCOMPARE(s.wisp(b_)->control_points, b0.control_points);
        s.undoStack()->undo();
        s.undoStack()->undo();
        QCOMPARE(s.wisp(a_)->mirror_of, std::optional<std::uint32_t>(b_));
    }

    void deletingOneTwinUnlinksTheOtherAndUndoRelinks()
    {
        StyleSession& s = *session_;
        QVERIFY(s.deleteWisp(a_));
        QVERIFY(!s.wisp(b_)->mirror_of);
        s.undoStack()->undo();
        QCOMPARE(s.wisp(b_)->mirror_of, std::optional<std::uint32_t>(a_));
        QCOMPARE(s.wisp(a_)->mirror_of, std::optional<std::uint32_t>(b_));
    }

    void saveAndOpenKeepTheLinksAndTheSetting()
    {
        StyleSession& s = *session_;
        QVERIFY(s.setLiveSymmetry(false));
        QTemporaryDir dir;
        const QString path = dir.filePath("linked.json");
        s.saveStyle(path);
        StyleSession reopened;
        reopened.openStyle(path);
        QVERIFY(reopened.document() == s.document());
        QCOMPARE(reopened.wisp(a_)->mirror_of, std::optional<std::uint32_t>(b_));
        QVERIFY(!reopened.liveSymmetry());
        QVERIFY(reopened.setLiveSymmetry(true));
        QVERIFY(reopened.moveControlPoint(
            a_, 1, reopened.wisp(a_)->control_points[1].position + glm::dvec3(0.0, 0.3, 0.0)));
        QVERIFY(reopened.wisp(b_)->control_points[1].position !=
                s.wisp(b_)->control_points[1].position);
    }

    void aBrushStrokeOverBothTwinsIsLedByTheOneItMovedMoreAndIsOneStep()
    {
        StyleSession& s = *session_;
        const hair::Wisp a0 = *s.wisp(a_), b0 = *s.wisp(b_);
        const int steps = s.undoStack()->count();
        const auto shifted = [](const hair::Wisp& w, const glm::dvec3& d) {
            std::vector<glm::dvec3> p;
            for (const hair::ControlPoint& c : w.control_points)
                p.push_back(p.empty() ? c.position : c.position + d);
            return p;
        };
        // Two steps of one stroke: both twins under the brush, the source moved more.
        for (int step = 1; step <= 2; ++step)
        {
            const hair::Wisp& a = *s.wisp(a_);
            const hair::Wisp& b = *s.wisp(b_);
            QVERIFY(s.brushKeyStrands(hair::edit::BrushKind::Comb,
                                      {{a_, shifted(a, glm::dvec3(0.0, 0.0, 0.3))},
                                       {b_, shifted(b, glm::dvec3(0.0, 0.1, 0.0))}},
                                      true));
        }
        s.finishDrag();
        QCOMPARE(s.undoStack()->count(), steps + 1);
        QCOMPARE(s.undoStack()->text(steps), QString("Comb"));
        // The source took its motion; the twin is its mirror image (not its own 0.1 up).
        const hair::Plane& plane = s.document().head.symmetry_plane;
        const hair::Wisp& a = *s.wisp(a_);
        const hair::Wisp& b = *s.wisp(b_);
        QVERIFY(glm::length(a.control_points[2].position -
                            (a0.control_points[2].position + glm::dvec3(0.0, 0.0, 0.6))) < 1e-12);
        for (std::size_t i = 1; i < a.control_points.size(); ++i)
        {
            const glm::dvec3 d = a.control_points[i].position - a.control_points[0].position;
            const glm::dvec3 e = b.control_points[i].position - b.control_points[0].position;
            const double outside = s.head().volume().signed_distance(b.control_points[i].position);
            // The mirror image, unless the head pushed it out.
            QVERIFY(glm::length(e - mirrored(plane, d)) < 1e-9 ||
                    std::abs(outside - s.brushHeadMargin()) < 1e-9);
        }
        s.undoStack()->undo();
        QVERIFY(*s.wisp(a_) == a0);
        QVERIFY(*s.wisp(b_) == b0);
    }

private:
    std::unique_ptr<StyleSession> session_;
    std::uint32_t a_{0}, b_{0};
};

QTEST_MAIN(TestLiveSymmetry)
#include "test_live_symmetry.moc"
