// StyleSession: every edit through the undo stack, undo/redo exactness, regeneration of only the
// touched wisps, refused edits, documents (new/open/save) and the dirty flag.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <memory>

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>

#include "DocumentEditCommand.h"
#include "StyleSession.h"
#include "app_fixtures.h"
#include "hair/base/errors.h"
#include "hair/style/style_editing.h"
#include "hair/style/styling_frame.h"
#include "hair/generation/wisp_generator.h"
#include "hair/style/style_json.h"

namespace {

using apptest::scalpTriangles;
using apptest::sharedDefaultHead;

// A triangle of the head that is not on the scalp.
std::uint32_t offScalpTriangle()
{
    const hair::Head& head = *sharedDefaultHead();
    for (std::uint32_t t = 0; t < head.mesh().triangle_count(); ++t)
        if (!head.is_scalp(t))
            return t;
    return 0;
}

QStringList undoTexts(QUndoStack* stack)
{
    QStringList texts;
    for (int i = 0; i < stack->count(); ++i)
        texts << stack->text(i);
    return texts;
}

const DocumentEditCommand* topCommand(QUndoStack* stack)
{
    return dynamic_cast<const DocumentEditCommand*>(stack->command(stack->index() - 1));
}

} // namespace

class TestStyleSession : public QObject
{
    Q_OBJECT

private slots:
    void init()
    {
        session_ = std::make_unique<StyleSession>();
        session_->newStyle(sharedDefaultHead());
    }
    void cleanup() { session_.reset(); }

    void createWispPushesCreateWispAndGeneratesItsStrands()
    {
        QSignalSpy added(session_.get(), &StyleSession::wispAdded);
        const auto id = session_->createWisp(scalpTriangles(0, 30));
        QVERIFY(id);
        QCOMPARE(added.count(), 1);
        QCOMPARE(added.at(0).at(0).value<std::uint32_t>(), *id);
        QCOMPARE(undoTexts(session_->undoStack()), QStringList{"Create Wisp"});
        QCOMPARE(session_->document().wisps.size(), std::size_t{1});
        QVERIFY(session_->strands(*id).strand_count() > 0);
        QCOMPARE(session_->generationCount(*id), std::uint64_t{1});
        // Same strands as libhair generates for that wisp on its own.
        hair::HairStrands expected;
        hair::generate_wisp(session_->document(), *id, session_->head(), expected);
        QCOMPARE(session_->strands(*id).points, expected.points);
        QCOMPARE(session_->totalStrandCount(), expected.strand_count());
    }

    void everyEditUndoesToTheInitialDocumentAndRedoesToTheFinal()
    {
        const hair::StyleDocument initial = session_->document();
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 20));
        const std::uint32_t b = *s.createWisp(scalpTriangles(40, 10));
        hair::DistributionParams p = s.wisp(a)->params;
        p.density = 200.0;
        QVERIFY(s.setParams(a, p));
        p.length_sd = 0.1;
        p.max_offset = 0.3;
        QVERIFY(s.setParams(a, p));
        const glm::dvec3 tip = s.wisp(a)->control_points.back().position;
        QVERIFY(s.addControlPoint(a, tip + glm::dvec3(0.0, -1.0, 0.5)));
        const glm::dvec3 p1 = s.wisp(a)->control_points[1].position;
        const glm::dvec3 p2 = s.wisp(a)->control_points[2].position;
        QVERIFY(s.insertControlPoint(a, 2, 0.5 * (p1 + p2) + glm::dvec3(0.2, 0.0, 0.0)));
        for (int step = 1; step <= 5; ++step)
            QVERIFY(s.moveControlPoint(a, 3, p2 + glm::dvec3(0.1 * step, 0.0, 0.0), true));
        QVERIFY(s.moveControlPoint(a, 3, p2 + glm::dvec3(0.6, 0.0, 0.0), false));
        QVERIFY(s.deleteControlPoint(a, 1));
        QVERIFY(s.rotateStylingFrame(a, 2, hair::StylingAxis::Tangent, 0.25));
        QVERIFY(s.pasteKeyStrand(a, b));
        const auto m = s.mirrorWisp(a);
        QVERIFY(m);
        QVERIFY(s.mirrorKeyStrand(b, *m));
        QVERIFY(s.renameWisp(b, "fringe"));
        QVERIFY(s.setWispColour(b, {0.5f, 0.4f, 0.1f}));
        QVERIFY(s.setWispSeed(b, 77));
        QVERIFY(s.setWispTriangles(b, scalpTriangles(41, 12)));
        hair::StyleDefaults d = s.document().defaults;
        d.new_wisp_length = 5.0;
        QVERIFY(s.setDefaults(d));
        QVERIFY(s.setStyleSeed(9));
        QVERIFY(s.deleteWisp(b));
        const hair::StyleDocument final = s.document();

        QCOMPARE(undoTexts(s.undoStack()),
                 (QStringList{"Create Wisp", "Create Wisp", "Change Density",
                              "Change Wisp Parameters", "Add Control Point", "Insert Control Point",
                              "Move Control Point", "Delete Control Point", "Rotate Styling Axes",
                              "Paste Key Strand", "Mirror Wisp", "Mirror Key Strand", "Rename Wisp",
                              "Change Wisp Colour", "Change Wisp Seed", "Change Wisp Triangles",
                              "Change Style Defaults", "Change Style Seed", "Delete Wisp"}));

        while (s.undoStack()->canUndo())
            s.undoStack()->undo();
        QVERIFY(s.document() == initial);
        QCOMPARE(s.totalStrandCount(), std::size_t{0});
        while (s.undoStack()->canRedo())
            s.undoStack()->redo();
        QVERIFY(s.document() == final);
        // The strands after redo are those of a fresh generation of the final document.
        hair::HairStrands all;
        hair::generate_style(final, s.head(), all);
        QCOMPARE(s.totalStrandCount(), all.strand_count());
        // The parallel per-wisp generation of the session is bit-identical to generate_style.
        for (const hair::HairStrands::WispRange& r : all.wisps)
        {
            const hair::HairStrands& mine = s.strands(r.wisp_id);
            QCOMPARE(mine.strand_count(), std::size_t{r.strand_count});
            const std::size_t first = all.strand_offsets[r.first_strand];
            const std::size_t end = all.strand_offsets[r.first_strand + r.strand_count];
            QCOMPARE(mine.points.size(), 3 * (end - first));
            QVERIFY(std::equal(mine.points.begin(), mine.points.end(),
                               all.points.begin() + static_cast<std::ptrdiff_t>(3 * first)));
        }
        for (const hair::Wisp& w : final.wisps)
        {
            hair::HairStrands one;
            hair::generate_wisp(final, w.id, s.head(), one);
            QCOMPARE(s.strands(w.id).points, one.points);
        }
    }

    void aDragIsOneUndoStepAndTheNextDragAnother()
    {
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 5));
        const hair::Wisp before = *s.wisp(a);
        const glm::dvec3 start = before.control_points[2].position;
        for (int step = 1; step <= 10; ++step)
            QVERIFY(s.moveControlPoint(a, 2, start + glm::dvec3(0.05 * step, 0.0, 0.0), true));
        QCOMPARE(s.undoStack()->count(), 2);
        QCOMPARE(s.wisp(a)->control_points[2].position, start + glm::dvec3(0.5, 0.0, 0.0));
        s.finishDrag();
        // A second drag of the same point: a step of its own.
        for (int step = 1; step <= 3; ++step)
            QVERIFY(s.moveControlPoint(a, 2, start + glm::dvec3(0.5, 0.1 * step, 0.0), true));
        QVERIFY(s.moveControlPoint(a, 2, start + glm::dvec3(0.5, 0.4, 0.0)));
        QCOMPARE(s.undoStack()->count(), 3);
        // A plain move after a released drag does not merge either.
        QVERIFY(s.moveControlPoint(a, 2, start + glm::dvec3(0.5, 0.5, 0.0)));
        QCOMPARE(s.undoStack()->count(), 4);
        // Dragging another point starts another step.
        QVERIFY(s.moveControlPoint(
            a, 3, s.wisp(a)->control_points[3].position + glm::dvec3(0.0, 0.0, 0.2), true));
        QCOMPARE(s.undoStack()->count(), 5);

        s.undoStack()->undo();
        s.undoStack()->undo();
        s.undoStack()->undo();
        QCOMPARE(s.wisp(a)->control_points[2].position, start + glm::dvec3(0.5, 0.0, 0.0));
        s.undoStack()->undo();
        QVERIFY(*s.wisp(a) == before);
    }

    void aTurnDragIsOneUndoStepApartFromMoves()
    {
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 5));
        const hair::Wisp before = *s.wisp(a);
        const std::uint64_t generated = s.generationCount(a);
        constexpr double step = 0.05;
        for (int i = 0; i < 10; ++i)
            QVERIFY(s.rotateStylingFrame(a, 2, hair::StylingAxis::Tangent, step, true));
        QCOMPARE(s.undoStack()->count(), 2);
        QCOMPARE(s.undoStack()->undoText(), QString("Rotate Styling Axes"));
        // Ten turns of 0.05 about the same local axis are one turn of 0.5.
        const glm::dquat expected = hair::rotate_about_axis(before.control_points[2].frame_rotation,
                                                            hair::StylingAxis::Tangent, 10 * step);
        QVERIFY(std::abs(std::abs(glm::dot(s.wisp(a)->control_points[2].frame_rotation, expected)) -
                         1.0) < 1e-12);
        QCOMPARE(s.generationCount(a), generated); // a frame turn changes no strand
        // A move of the same point while the turn is open is a step of its own, and so is the
        // next turn after finishDrag.
        QVERIFY(s.moveControlPoint(a, 2, before.control_points[2].position + glm::dvec3(0.1, 0, 0),
                                   true));
        QCOMPARE(s.undoStack()->count(), 3);
        s.finishDrag();
        QVERIFY(s.rotateStylingFrame(a, 2, hair::StylingAxis::Cross, step, true));
        s.finishDrag();
        QVERIFY(s.rotateStylingFrame(a, 2, hair::StylingAxis::Cross, step, true));
        QCOMPARE(s.undoStack()->count(), 5);
        s.finishDrag(); // the view calls it when the mouse is released
        // Key presses (dragging = false) are a step each.
        QVERIFY(s.rotateStylingFrame(a, 2, hair::StylingAxis::Normal, step));
        QVERIFY(s.rotateStylingFrame(a, 2, hair::StylingAxis::Normal, step));
        QCOMPARE(s.undoStack()->count(), 7);
        while (s.undoStack()->index() > 1)
            s.undoStack()->undo();
        QVERIFY(*s.wisp(a) == before);
    }

    void aDragKeepingAnArrowCarriesTheFrameInTheSameUndoStep()
    {
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 5));
        const hair::Wisp before = *s.wisp(a);
        const std::size_t tip = before.control_points.size() - 1;
        const hair::StylingAxis normal = hair::StylingAxis::Normal;
        const glm::dvec3 arrow = hair::styling_frame(before, s.head(), tip).axis(normal);
        // Along the normal arrow, a step at a time, as the view drags the handle.
        for (int step = 1; step <= 8; ++step)
        {
            const glm::dvec3 at = before.control_points[tip].position + (0.1 * step) * arrow;
            QVERIFY(s.moveControlPoint(a, tip, at, true, normal));
            const glm::dvec3 now = hair::styling_frame(*s.wisp(a), s.head(), tip).axis(normal);
            QVERIFY2(glm::length(now - arrow) < 1e-9,
                     qPrintable(QString("step %1: the arrow moved by %2")
                                    .arg(step)
                                    .arg(glm::length(now - arrow))));
        }
        s.finishDrag();
        QCOMPARE(s.undoStack()->count(), 2);
        QCOMPARE(s.undoStack()->undoText(), QString("Move Control Point"));
        QVERIFY(s.wisp(a)->control_points[tip].frame_rotation !=
                before.control_points[tip].frame_rotation);
        s.undoStack()->undo();
        QVERIFY(*s.wisp(a) == before); // position and frame back in one step
        // Without keepAxis the frame rotation stays as it is.
        QVERIFY(s.moveControlPoint(a, tip, before.control_points[tip].position + 0.3 * arrow));
        QCOMPARE(s.wisp(a)->control_points[tip].frame_rotation,
                 before.control_points[tip].frame_rotation);
    }

    void aProportionalDragMovesTheKeyStrandInOneUndoStep()
    {
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 5));
        QVERIFY(s.addControlPoint(a, s.wisp(a)->control_points.back().position +
                                         glm::dvec3(0.0, 0.0, 1.0)));
        s.undoStack()->clear();
        const hair::Wisp before = *s.wisp(a);
        std::vector<glm::dvec3> start;
        for (const hair::ControlPoint& c : before.control_points)
            start.push_back(c.position);
        const double radius = 1.5; // head units: cm on the default head
        std::vector<glm::dvec3> last;
        for (int step = 1; step <= 6; ++step)
        {
            last =
                hair::edit::proportional_move(start, 2, glm::dvec3(0.1 * step, 0.0, 0.0), radius);
            QVERIFY(s.moveControlPoints(a, 2, last, true, hair::StylingAxis::Normal));
        }
        s.finishDrag();
        QCOMPARE(s.undoStack()->count(), 1);
        QCOMPARE(s.undoStack()->undoText(), QString("Move Control Point"));
        for (std::size_t i = 0; i < last.size(); ++i)
            QCOMPARE(s.wisp(a)->control_points[i].position, last[i]);
        QCOMPARE(last[0], start[0]);
        QVERIFY(last[1] != start[1] && last[3] != start[3]); // the neighbours moved too
        s.undoStack()->undo();
        QVERIFY(*s.wisp(a) == before);
        // A root moved off its triangle is refused, changing nothing.
        QSignalSpy errors(&s, &StyleSession::errorOccurred);
        std::vector<glm::dvec3> bad = start;
        bad[0] += glm::dvec3(0.1, 0.0, 0.0);
        QVERIFY(!s.moveControlPoints(a, 2, bad, true));
        QCOMPARE(errors.count(), 1);
        QVERIFY(*s.wisp(a) == before);
    }

    void loadStyleReportsProgressAndCancelLeavesTheSessionAsItWas()
    {
        StyleSession& s = *session_;
        QVERIFY(s.createWisp(scalpTriangles(0, 5)));
        const hair::StyleDocument before = s.document();
        const int steps = s.undoStack()->count();

        // Progress: from the generating threads, one call at a time, never backwards, ending at 1.
        std::vector<double> seen;
        std::atomic<int> inside{0};
        bool overlapped = false;
        StyleSession::LoadedStyle loaded =
            StyleSession::loadStyle(StyleSession::defaultStylePath(), {}, 1.0, [&](double f) {
                overlapped = overlapped || inside++ != 0;
                seen.push_back(f);
                --inside;
                return true;
            });
        QVERIFY(!overlapped);
        QVERIFY(seen.size() > 394); // at least once per wisp
        QVERIFY(std::is_sorted(seen.begin(), seen.end()));
        QVERIFY(seen.front() >= 0.0);
        QCOMPARE(seen.back(), 1.0);
        QCOMPARE(loaded.doc.wisps.size(), std::size_t{394});
        // Nothing reached the session yet.
        QVERIFY(s.document() == before);

        // Cancelled half way: GenerationCancelled, and nothing changes.
        int calls = 0;
        QVERIFY_EXCEPTION_THROWN(StyleSession::loadStyle(StyleSession::defaultStylePath(), {}, 1.0,
                                                         [&](double f) {
                                                             ++calls;
                                                             return f < 0.5;
                                                         }),
                                 hair::GenerationCancelled);
        QVERIFY(calls > 0);
        QVERIFY(s.document() == before);
        QCOMPARE(s.undoStack()->count(), steps);

        // Adopting what was loaded is opening the file.
        QSignalSpy reset(&s, &StyleSession::documentReset);
        s.adoptStyle(std::move(loaded));
        QCOMPARE(reset.count(), 1);
        StyleSession opened;
        opened.openStyle(StyleSession::defaultStylePath());
        QVERIFY(s.document() == opened.document());
        QCOMPARE(s.totalStrandCount(), opened.totalStrandCount());
        QCOMPARE(s.filePath(), opened.filePath());
        QVERIFY(!s.isDirty());
        QCOMPARE(s.undoStack()->count(), 0);
    }

    void aStyleSeedChangeRegeneratesEveryWispThroughTheRunnerAndCanBeCancelled()
    {
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 6));
        const std::uint32_t b = *s.createWisp(scalpTriangles(40, 6));
        const hair::HairStrands beforeA = s.strands(a);
        struct Call
        {
            QString label;
            bool cancellable;
        };
        std::vector<Call> calls;
        bool cancelNext = false;
        s.setLongWorkRunner([&](const QString& label, bool cancellable,
                                const std::function<void(const StyleSession::Progress&)>& work) {
            calls.push_back({label, cancellable});
            try
            {
                work([&](double) { return !cancelNext; });
            }
            catch (const hair::GenerationCancelled&)
            {
                return false;
            }
            return true;
        });

        // A cancel in the runner refuses the change.
        const int steps = s.undoStack()->count();
        cancelNext = true;
        QVERIFY(!s.setStyleSeed(77));
        QCOMPARE(calls.size(), std::size_t{1});
        QVERIFY(calls.back().cancellable);
        QCOMPARE(s.document().seed, std::uint64_t{1});
        QCOMPARE(s.undoStack()->count(), steps);
        QVERIFY(s.strands(a).points == beforeA.points);

        // Accepted: one run of the runner, each wisp generated once, as libhair makes it.
        cancelNext = false;
        const std::uint64_t genA = s.generationCount(a), genB = s.generationCount(b);
        QVERIFY(s.setStyleSeed(77));
        QCOMPARE(calls.size(), std::size_t{2});
        QVERIFY(calls.back().label.contains("Regenerating"));
        QCOMPARE(s.generationCount(a), genA + 1);
        QCOMPARE(s.generationCount(b), genB + 1);
        for (std::uint32_t id : {a, b})
        {
            hair::HairStrands expected;
            hair::generate_wisp(s.document(), id, s.head(), expected);
            QVERIFY(s.strands(id).points == expected.points);
        }
        QVERIFY(s.strands(a).points != beforeA.points);

        // Undo regenerates through the runner too, without a cancel, back to the same bytes.
        s.undoStack()->undo();
        QCOMPARE(calls.size(), std::size_t{3});
        QVERIFY(!calls.back().cancellable);
        QVERIFY(s.strands(a).points == beforeA.points);
        s.setLongWorkRunner({});
        s.undoStack()->redo(); // without a runner: in place
        QCOMPARE(calls.size(), std::size_t{3});
        QCOMPARE(s.document().seed, std::uint64_t{77});
    }

    void saveAsNamesTheStyleAfterItsFileAndItsHeadRelativeSoTheFolderCanMove()
    {
        // A folder of heads and styles, as a user keeps them: root/heads/head.obj and
        // root/styles/, inside a folder the test can move root out of.
        QTemporaryDir outer;
        QVERIFY(QDir(outer.path()).mkpath("root/heads") &&
                QDir(outer.path()).mkpath("root/styles"));
        const QString root = outer.filePath("root");
        const QString head = root + "/heads/head.obj";
        QVERIFY(QFile::copy(QStringLiteral(HAIR_DATA_DIR "/mannequin_head.obj"), head));
        QVERIFY(QFile::copy(QStringLiteral(HAIR_DATA_DIR "/mannequin_head.scalp.txt"),
                            root + "/heads/head.scalp.txt"));
        StyleSession s;
        s.newStyle(std::make_shared<hair::Head>(hair::Head::load(
            QFileInfo(head).absoluteFilePath().toStdString(), hair::LengthUnit{"cm", 1.0})));
        QCOMPARE(s.document().name, std::string("untitled"));
        QVERIFY(s.createWisp(scalpTriangles(0, 5)));

        // Save As mystyle.json: named after the file, the head written relative to the style.
        const QString mystyle = root + "/styles/mystyle.json";
        s.saveStyle(mystyle);
        const hair::StyleDocument written = hair::load_style(mystyle.toStdString());
        QCOMPARE(written.name, std::string("mystyle"));
        QCOMPARE(written.head.path, std::string("../heads/head.obj"));
        QCOMPARE(s.document().name, std::string("mystyle"));
        QVERIFY(!s.isDirty());
        // Save As again: the name still follows the file (it was the file's own).
        const QString other = root + "/styles/other.json";
        s.saveStyle(other);
        QCOMPARE(hair::load_style(other.toStdString()).name, std::string("other"));
        QCOMPARE(hair::load_style(other.toStdString()).head.path, std::string("../heads/head.obj"));

        // A name the user gave in the file stays through Save As.
        hair::StyleDocument named = written;
        named.name = "Long bob";
        hair::save_style(named, mystyle.toStdString());
        StyleSession reopened;
        reopened.openStyle(mystyle);
        reopened.saveStyle(root + "/styles/bob_v2.json");
        QCOMPARE(hair::load_style((root + "/styles/bob_v2.json").toStdString()).name,
                 std::string("Long bob"));

        // The whole folder moves: the style opens on its head at the new place, unchanged.
        const QString movedRoot = outer.filePath("moved_root");
        QVERIFY(QDir().rename(root, movedRoot));
        StyleSession moved;
        moved.openStyle(movedRoot + "/styles/other.json");
        QCOMPARE(moved.document().wisps, s.document().wisps);
        QCOMPARE(QFileInfo(QString::fromStdString(moved.head().source_path())).canonicalFilePath(),
                 QFileInfo(movedRoot + "/heads/head.obj").canonicalFilePath());
        QVERIFY(!moved.isDirty());
        QCOMPARE(moved.totalStrandCount(), s.totalStrandCount());
    }

    void aMovedHeadIsReportedAndLocatingItKeepsTheWisps()
    {
        QTemporaryDir dir;
        const QString head = dir.filePath("head.obj");
        QVERIFY(QFile::copy(QStringLiteral(HAIR_DATA_DIR "/mannequin_head.obj"), head));
        QVERIFY(QFile::copy(QStringLiteral(HAIR_DATA_DIR "/mannequin_head.scalp.txt"),
                            dir.filePath("head.scalp.txt")));
        StyleSession s;
        s.newStyle(std::make_shared<hair::Head>(
            hair::Head::load(head.toStdString(), hair::LengthUnit{"cm", 1.0})));
        QVERIFY(s.createWisp(scalpTriangles(0, 5)));
        const QString style = dir.filePath("style.json");
        s.saveStyle(style);
        const hair::StyleDocument saved = s.document();

        // Moved: HeadNotFound naming where the style looked.
        const QString moved = dir.filePath("elsewhere.obj");
        QVERIFY(QFile::rename(head, moved));
        QVERIFY(QFile::rename(dir.filePath("head.scalp.txt"), dir.filePath("elsewhere.scalp.txt")));
        try
        {
            StyleSession::loadStyle(style, {}, 1.0);
            QFAIL("no exception");
        }
        catch (const StyleSession::HeadNotFound& e)
        {
            QCOMPARE(QFileInfo(e.headPath).fileName(), QString("head.obj"));
            QVERIFY2(QString(e.what()).contains("was not found"), e.what());
        }
        // Located: the same wisps, the head reference rewritten, unsaved.
        StyleSession reopened;
        reopened.adoptStyle(StyleSession::loadStyle(style, moved, 1.0));
        QCOMPARE(reopened.document().wisps, saved.wisps);
        QCOMPARE(
            QFileInfo(QString::fromStdString(reopened.document().head.path)).canonicalFilePath(),
            QFileInfo(moved).canonicalFilePath());
        QCOMPARE(reopened.document().head.sha256, saved.head.sha256);
        QVERIFY(reopened.isDirty());
        QCOMPARE(reopened.totalStrandCount(), s.totalStrandCount());
    }

    void aChangedHeadIsReportedAndCanBeAccepted()
    {
        QTemporaryDir dir;
        const QString head = dir.filePath("head.obj");
        QVERIFY(QFile::copy(QStringLiteral(HAIR_DATA_DIR "/mannequin_head.obj"), head));
        QVERIFY(QFile::copy(QStringLiteral(HAIR_DATA_DIR "/mannequin_head.scalp.txt"),
                            dir.filePath("head.scalp.txt")));
        StyleSession s;
        s.newStyle(std::make_shared<hair::Head>(
            hair::Head::load(head.toStdString(), hair::LengthUnit{"cm", 1.0})));
        QVERIFY(s.createWisp(scalpTriangles(0, 5)));
        const QString style = dir.filePath("style.json");
        s.saveStyle(style);
        const hair::StyleDocument saved = s.document();
        QVERIFY(!saved.head.sha256.empty());

        // Same geometry, other bytes (a comment): another hash.
        QFile file(head);
        QVERIFY(file.open(QIODevice::Append));
        file.write("# edited\n");
        file.close();
        try
        {
            StyleSession::loadStyle(style, {}, 1.0);
            QFAIL("no exception");
        }
        catch (const StyleSession::HeadChanged& e)
        {
            QVERIFY2(QString(e.what()).contains("has changed") &&
                         QString(e.what()).contains(QString::fromStdString(saved.head.sha256)),
                     e.what());
        }
        StyleSession accepted;
        accepted.adoptStyle(StyleSession::loadStyle(style, {}, 1.0, {}, true));
        QCOMPARE(accepted.document().wisps, saved.wisps);
        QVERIFY(accepted.document().head.sha256 != saved.head.sha256);
        QCOMPARE(accepted.document().head.sha256, accepted.head().content_hash());
        QVERIFY(accepted.isDirty());
        // Saved, it opens without a question.
        accepted.saveStyle(style);
        StyleSession again;
        again.openStyle(style);
        QVERIFY(!again.isDirty());
    }

    void aFailedSaveThrowsAndKeepsTheDocumentOpenAndUnsaved()
    {
        StyleSession& s = *session_;
        QVERIFY(s.createWisp(scalpTriangles(0, 5)));
        QTemporaryDir dir;
        const QString good = dir.filePath("good.json");
        s.saveStyle(good);
        QVERIFY(s.renameWisp(s.document().wisps[0].id, "changed"));
        QVERIFY(s.isDirty());
        const hair::StyleDocument before = s.document();
        QSignalSpy paths(&s, &StyleSession::filePathChanged);
        // Path gone; a folder in the way.
        for (const QString& bad : {dir.filePath("gone/x.json"), dir.path()})
        {
            try
            {
                s.saveStyle(bad);
                QFAIL("no exception");
            }
            catch (const hair::IOException& e)
            {
                QVERIFY2(QString(e.what()).contains(bad), e.what());
            }
            QVERIFY(s.isDirty());
            QCOMPARE(s.filePath(), good);
            QVERIFY(s.document() == before);
        }
        QCOMPARE(paths.count(), 0);
        // The file on disk is still the last good save.
        QVERIFY(hair::load_style(good.toStdString()).wisps[0].name != "changed");
    }

    void aDragBackToItsStartLeavesNoUndoStep()
    {
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 5));
        const glm::dvec3 start = s.wisp(a)->control_points[1].position;
        QVERIFY(s.moveControlPoint(a, 1, start + glm::dvec3(0.3, 0.0, 0.0), true));
        QVERIFY(s.moveControlPoint(a, 1, start, false));
        QCOMPARE(undoTexts(s.undoStack()), QStringList{"Create Wisp"});
    }

    void editsRegenerateOnlyTheWispsTheyTouch()
    {
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 20));
        const std::uint32_t b = *s.createWisp(scalpTriangles(30, 20));
        const float* bPoints = s.strands(b).points.data();
        const hair::PointBuffer bCopy = s.strands(b).points;

        hair::DistributionParams p = s.wisp(a)->params;
        p.density = 300.0;
        QVERIFY(s.setParams(a, p));
        QVERIFY(s.moveControlPoint(
            a, 2, s.wisp(a)->control_points[2].position + glm::dvec3(0.2, 0.0, 0.0)));
        QCOMPARE(s.generationCount(a), std::uint64_t{3});
        QCOMPARE(s.generationCount(b), std::uint64_t{1});
        QCOMPARE(s.strands(b).points.data(), bPoints);
        QCOMPARE(s.strands(b).points, bCopy);

        // Undo and redo regenerate the same single wisp.
        s.undoStack()->undo();
        s.undoStack()->redo();
        QCOMPARE(s.generationCount(a), std::uint64_t{5});
        QCOMPARE(s.generationCount(b), std::uint64_t{1});

        // Name, colour and frame rotation do not change strands: nothing is regenerated.
        QVERIFY(s.renameWisp(a, "crown"));
        QVERIFY(s.setWispColour(a, {0.1f, 0.2f, 0.3f}));
        QVERIFY(s.rotateStylingFrame(a, 1, hair::StylingAxis::Normal, 0.5));
        QCOMPARE(s.generationCount(a), std::uint64_t{5});
        QCOMPARE(s.strands(a).wisps.front().colour, (std::array<float, 3>{0.1f, 0.2f, 0.3f}));

        // The style seed feeds every wisp's streams: all are regenerated.
        QSignalSpy strandsChanged(&s, &StyleSession::strandsChanged);
        QVERIFY(s.setStyleSeed(12345));
        QCOMPARE(s.generationCount(a), std::uint64_t{6});
        QCOMPARE(s.generationCount(b), std::uint64_t{2});
        QCOMPARE(strandsChanged.count(), 2);
        QVERIFY(s.strands(b).points != bCopy);
    }

    void anUndoStepStoresOnlyWhatChanged()
    {
        StyleSession& s = *session_;
        std::vector<std::uint32_t> ids;
        for (std::size_t i = 0; i < 8; ++i)
            ids.push_back(*s.createWisp(scalpTriangles(5 * i, 5)));
        QVERIFY(s.moveControlPoint(
            ids[3], 1, s.wisp(ids[3])->control_points[1].position + glm::dvec3(0.0, 0.1, 0.0)));
        const DocumentDelta& move = topCommand(s.undoStack())->delta();
        QCOMPARE(move.wisps.size(), std::size_t{1});
        QCOMPARE(move.wisps[0].id, ids[3]);
        QVERIFY(!move.orderBefore && !move.defaultsBefore && !move.seedBefore);

        QVERIFY(s.deleteWisp(ids[5]));
        const DocumentDelta& del = topCommand(s.undoStack())->delta();
        QCOMPARE(del.wisps.size(), std::size_t{1});
        QVERIFY(del.wisps[0].before && !del.wisps[0].after);
        QVERIFY(del.orderBefore && del.orderAfter);
    }

    void undoingADeleteBringsTheWispBackInPlace()
    {
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 5));
        const std::uint32_t b = *s.createWisp(scalpTriangles(10, 5));
        const std::uint32_t c = *s.createWisp(scalpTriangles(20, 5));
        s.setWispVisible(b, false);
        QSignalSpy removed(&s, &StyleSession::wispRemoved);
        QSignalSpy added(&s, &StyleSession::wispAdded);
        QVERIFY(s.deleteWisp(b));
        QCOMPARE(removed.count(), 1);
        QCOMPARE(s.strands(b).strand_count(), std::size_t{0});
        s.undoStack()->undo();
        QCOMPARE(added.count(), 1);
        QCOMPARE(s.document().wisps[0].id, a);
        QCOMPARE(s.document().wisps[1].id, b);
        QCOMPARE(s.document().wisps[2].id, c);
        QVERIFY(s.strands(b).strand_count() > 0);
        QVERIFY(s.isWispVisible(b)); // view state went with the wisp
    }

    void refusedEditsPushNothingAndTellTheUser()
    {
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 5));
        const hair::StyleDocument before = s.document();
        QSignalSpy errors(&s, &StyleSession::errorOccurred);

        QVERIFY(!s.moveControlPoint(a, 0, glm::dvec3(1.0, 2.0, 3.0)));
        QVERIFY(!s.createWisp({offScalpTriangle()}));
        QVERIFY(!s.createWisp({}));
        hair::DistributionParams p = s.wisp(a)->params;
        p.density = 5000.0;
        QVERIFY(!s.setParams(a, p));
        QVERIFY(!s.deleteWisp(a + 100));
        QVERIFY(!s.renameWisp(a, "   "));
        QVERIFY(!s.setWispColour(a, {1.5f, 0.0f, 0.0f}));
        QVERIFY(!s.insertControlPoint(a, 0, glm::dvec3(0.0)));
        hair::StyleDefaults d = s.document().defaults;
        d.new_wisp_control_points = 1;
        QVERIFY(!s.setDefaults(d));

        QCOMPARE(errors.count(), 9);
        QVERIFY(errors.at(0).at(0).toString().startsWith("Could not move control point:"));
        QVERIFY(errors.at(0).at(0).toString().contains("root"));
        QVERIFY(errors.at(1).at(0).toString().contains("not on the scalp"));
        QCOMPARE(s.undoStack()->count(), 1);
        QVERIFY(s.document() == before);
        QCOMPARE(s.generationCount(a), std::uint64_t{1});
    }

    void anEditThatChangesNothingPushesNothing()
    {
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 5));
        QVERIFY(s.setParams(a, s.wisp(a)->params));
        QVERIFY(s.renameWisp(a, QString::fromStdString(s.wisp(a)->name)));
        QCOMPARE(s.undoStack()->count(), 1);
    }

    void saveThenOpenGivesTheSameDocumentAndACleanState()
    {
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 10));
        QVERIFY(s.moveControlPoint(
            a, 2, s.wisp(a)->control_points[2].position + glm::dvec3(0.3, 0.0, 0.1)));
        QVERIFY(s.mirrorWisp(a));
        QVERIFY(s.isDirty());
        QTemporaryDir dir;
        const QString path = dir.filePath("style.json");
        QSignalSpy pathChanged(&s, &StyleSession::filePathChanged);
        s.saveStyle(path);
        QVERIFY(!s.isDirty());
        QCOMPARE(s.filePath(), path);
        QCOMPARE(s.displayName(), QString("style.json"));
        QCOMPARE(pathChanged.count(), 1);

        StyleSession reopened;
        QSignalSpy reset(&reopened, &StyleSession::documentReset);
        reopened.openStyle(path);
        QCOMPARE(reset.count(), 1);
        QVERIFY(reopened.document() == s.document());
        QVERIFY(!reopened.isDirty());
        QCOMPARE(reopened.undoStack()->count(), 0);
        QCOMPARE(reopened.totalStrandCount(), s.totalStrandCount());
        for (const hair::Wisp& w : s.document().wisps)
            QCOMPARE(reopened.strands(w.id).points, s.strands(w.id).points);
    }

    void openingABrokenFileThrowsAndLeavesTheSessionAsItWas()
    {
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 10));
        const hair::StyleDocument before = s.document();
        QTemporaryDir dir;

        const QString broken = dir.filePath("broken.json");
        std::ofstream(broken.toStdString()) << "{ \"format\": \"hair-studio-style\", ";
        QVERIFY_EXCEPTION_THROWN(s.openStyle(broken), hair::HairError);

        // A valid document that does not fit the head: a wisp triangle off the scalp.
        hair::StyleDocument offScalp = before;
        offScalp.wisps[0].triangles.push_back(offScalpTriangle());
        const QString misfit = dir.filePath("misfit.json");
        hair::save_style(offScalp, misfit.toStdString());
        try
        {
            s.openStyle(misfit);
            QFAIL("opening a style that does not fit its head must throw");
        }
        catch (const hair::HairError& e)
        {
            QVERIFY(QString(e.what()).contains("misfit.json"));
            QVERIFY(QString(e.what()).contains("not on the"));
        }
        QVERIFY_EXCEPTION_THROWN(s.openStyle(dir.filePath("missing.json")), hair::HairError);

        QVERIFY(s.document() == before);
        QCOMPARE(s.undoStack()->count(), 1);
        QVERIFY(s.strands(a).strand_count() > 0);
        QVERIFY(s.filePath().isEmpty());
    }

    void theDirtyFlagFollowsUndoRedoAndSave()
    {
        StyleSession& s = *session_;
        QSignalSpy dirty(&s, &StyleSession::dirtyChanged);
        QVERIFY(!s.isDirty());
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 5));
        QVERIFY(s.isDirty());
        QCOMPARE(dirty.count(), 1);
        QCOMPARE(dirty.last().at(0).toBool(), true);
        s.undoStack()->undo();
        QVERIFY(!s.isDirty());
        QCOMPARE(dirty.last().at(0).toBool(), false);
        s.undoStack()->redo();
        QVERIFY(s.isDirty());
        QTemporaryDir dir;
        s.saveStyle(dir.filePath("a.json"));
        QVERIFY(!s.isDirty());
        QCOMPARE(dirty.last().at(0).toBool(), false);
        QVERIFY(s.renameWisp(a, "side"));
        QVERIFY(s.isDirty());
        s.undoStack()->undo();
        QVERIFY(!s.isDirty());
        s.newStyle(sharedDefaultHead());
        QVERIFY(!s.isDirty());
    }

    void savingElsewhereKeepsTheHeadReachable()
    {
        // The demo style names its head relatively ("../mannequin_head.obj"); saved into another
        // folder the path must still lead to the head.
        StyleSession s;
        s.openStyle(StyleSession::defaultStylePath());
        QTemporaryDir dir;
        const QString path = dir.filePath("copy.json");
        s.saveStyle(path);
        StyleSession reopened;
        reopened.openStyle(path);
        QVERIFY(reopened.document() == s.document());
        QCOMPARE(reopened.head().content_hash(), s.head().content_hash());
    }

    void previewGeneratesAFractionAndFullHairWhenItEnds()
    {
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 40));
        const std::size_t full = s.strands(a).strand_count();
        QVERIFY(full >= 20);
        s.setPreviewFraction(0.25);
        s.setPreviewing(true);
        QVERIFY(s.moveControlPoint(
            a, 3, s.wisp(a)->control_points[3].position + glm::dvec3(0.2, 0.0, 0.0), true));
        QVERIFY(s.strands(a).strand_count() < full);
        QSignalSpy strandsChanged(&s, &StyleSession::strandsChanged);
        s.setPreviewing(false);
        QCOMPARE(strandsChanged.count(), 1);
        QCOMPARE(s.strands(a).strand_count(), full);
    }

    void visibilityIsViewStateOnly()
    {
        StyleSession& s = *session_;
        const std::uint32_t a = *s.createWisp(scalpTriangles(0, 5));
        QSignalSpy visibility(&s, &StyleSession::wispVisibilityChanged);
        s.setWispVisible(a, false);
        QVERIFY(!s.isWispVisible(a));
        s.setWispVisible(a, false);
        QCOMPARE(visibility.count(), 1);
        QCOMPARE(s.undoStack()->count(), 1);
        s.setWispVisible(a, true);
        QVERIFY(s.isWispVisible(a));
    }

    void styleStrandsAreTheStyleGenerationInDocumentOrder()
    {
        const std::uint32_t a = *session_->createWisp(scalpTriangles(0, 30));
        const std::uint32_t b = *session_->createWisp(scalpTriangles(40, 12));
        const std::uint32_t c = *session_->createWisp(scalpTriangles(70, 20));
        QVERIFY(session_->deleteWisp(b)); // a gap in the ids
        hair::DistributionParams p = session_->wisp(c)->params;
        p.density = 300.0;
        QVERIFY(session_->setParams(c, p));
        const hair::HairStrands all = session_->styleStrands();
        hair::HairStrands expected;
        hair::generate_style(session_->document(), session_->head(), expected);
        QCOMPARE(all.strand_offsets, expected.strand_offsets);
        QCOMPARE(all.lengths, expected.lengths);
        QCOMPARE(all.points, expected.points);
        QCOMPARE(all.wisps.size(), std::size_t{2});
        QCOMPARE(all.wisps[0].wisp_id, a);
        QCOMPARE(all.wisps[1].wisp_id, c);
        QCOMPARE(all.wisps[1].first_strand, all.wisps[0].strand_count);
        QCOMPARE(all.strand_count(), session_->totalStrandCount());
    }

    void openingTheDemoStyleGeneratesEveryWisp()
    {
        StyleSession s;
        const auto start = std::chrono::steady_clock::now();
        s.openStyle(StyleSession::defaultStylePath());
        const double openMs =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        QCOMPARE(s.document().wisps.size(), std::size_t{394});
        QCOMPARE(s.displayName(), QString("smooth_medium.json"));
        hair::HairStrands all;
        const auto styleStart = std::chrono::steady_clock::now();
        hair::generate_style(s.document(), s.head(), all);
        const double styleMs =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - styleStart)
                .count();
        QCOMPARE(s.totalStrandCount(), all.strand_count());

        // The alternatives to the session's parallel per-wisp generation, for comparison.
        const auto perWispStart = std::chrono::steady_clock::now();
        hair::HairStrands one;
        std::size_t perWispStrands = 0;
        for (const hair::Wisp& w : s.document().wisps)
        {
            hair::generate_wisp(s.document(), w.id, s.head(), one);
            perWispStrands += one.strand_count();
        }
        const double perWispMs = std::chrono::duration<double, std::milli>(
                                     std::chrono::steady_clock::now() - perWispStart)
                                     .count();
        QCOMPARE(perWispStrands, all.strand_count());
        qInfo("demo style: %zu strands; open %.0f ms, of which generation %.0f ms; "
              "one generate_style %.0f ms; generate_wisp one wisp after another %.0f ms",
              all.strand_count(), openMs, s.lastResetGenerationMs(), styleMs, perWispMs);

        // A handle drag on the full style: each step copies the document, diffs it, pushes (or
        // merges) and regenerates the one wisp.
        const hair::Wisp& w = s.document().wisps[100];
        const std::uint32_t id = w.id;
        const glm::dvec3 from = w.control_points[1].position;
        const std::uint64_t others = s.generationCount(s.document().wisps[0].id);
        const auto dragStart = std::chrono::steady_clock::now();
        const int steps = 20;
        for (int i = 1; i <= steps; ++i)
            QVERIFY(s.moveControlPoint(id, 1, from + glm::dvec3(0.01 * i, 0.0, 0.0), true));
        const double stepMs =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - dragStart)
                .count() /
            steps;
        QCOMPARE(s.undoStack()->count(), 1);
        QCOMPARE(s.generationCount(s.document().wisps[0].id), others);
        qInfo("drag step on the demo style (wisp %u, %zu strands): %.2f ms", id,
              s.strands(id).strand_count(), stepMs);
    }

    void aControlPointDraggedIntoTheHeadSlidesOverItsSurface()
    {
        // New styles keep hair out of the head: a drag step that puts the point inside lands it
        // on the surface plus the margin, the drag stays one undo step, and the strands follow.
        QVERIFY(session_->document().collision.enabled);
        const auto id = session_->createWisp(scalpTriangles(0, 30));
        QVERIFY(id);
        const hair::Head& head = session_->head();
        const glm::dvec3 root = session_->document().wisps[0].control_points[0].position;
        const glm::dvec3 normal = head.closest_scalp_point(root).normal;
        const glm::dvec3 before = session_->document().wisps[0].control_points[1].position;
        for (int i = 1; i <= 4; ++i)
            QVERIFY(session_->moveControlPoint(*id, 1, root - (0.5 * i) * normal, true));
        session_->finishDrag();
        const glm::dvec3 at = session_->document().wisps[0].control_points[1].position;
        const double margin =
            hair::to_head_units(session_->document().collision.margin, head.units());
        QVERIFY(std::abs(head.volume().signed_distance(at) - margin) < 1e-9);
        QCOMPARE(session_->undoStack()->count(), 2);
        hair::HairStrands expected;
        hair::generate_wisp(session_->document(), *id, head, expected);
        QCOMPARE(session_->strands(*id).points, expected.points);
        session_->undoStack()->undo();
        QCOMPARE(session_->document().wisps[0].control_points[1].position, before);
    }

    void turningHeadCollisionOffIsOneUndoStepThatRegeneratesEveryWisp()
    {
        const auto a = session_->createWisp(scalpTriangles(0, 30));
        const auto b = session_->createWisp(scalpTriangles(40, 30));
        QVERIFY(a && b);
        const std::uint64_t generatedA = session_->generationCount(*a);
        QVERIFY(session_->setHeadCollision({false, 0.1}));
        QVERIFY(!session_->document().collision.enabled);
        QCOMPARE(session_->undoStack()->text(session_->undoStack()->index() - 1),
                 QStringLiteral("Let Hair into the Head"));
        QCOMPARE(session_->generationCount(*a), generatedA + 1);
        // Refused: a margin outside [0, 5] cm changes nothing and says why.
        QSignalSpy errors(session_.get(), &StyleSession::errorOccurred);
        QVERIFY(!session_->setHeadCollision({true, 9.0}));
        QCOMPARE(errors.count(), 1);
        QVERIFY(errors.at(0).at(0).toString().contains(QStringLiteral("margin")));
        session_->undoStack()->undo();
        QVERIFY(session_->document().collision.enabled);
    }

private:
    std::unique_ptr<StyleSession> session_;
};

QTEST_MAIN(TestStyleSession)
#include "test_style_session.moc"
