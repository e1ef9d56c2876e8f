// A long randomized editing session through StyleSession, the API the application drives: a
// fixed seed, thousands of random edits (valid ones, and ones libhair must refuse), undo and redo
// along the way, then the whole history undone and redone, with saves and reloads every hundred
// steps. Checks that no edit is lost or half done (docs/reliability.md):
//  - a refused edit leaves the document and the undo stack exactly as they were;
//  - the document after every step is recorded by undo index; every undo and redo, along the way
//    and over the whole history, gives back the recorded document of its index;
//  - every hundred steps the style is saved and reopened in a fresh session: same document, and
//    the regenerated strands are byte for byte the live ones;
//  - at the end the live strands are those of a fresh generation of the document.
// HAIR_LONG_SESSION_SEED and HAIR_LONG_SESSION_STEPS override the seed and the step count.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <QFileInfo>
#include <QTemporaryDir>
#include <QtTest>

#include "StyleSession.h"
#include "app_fixtures.h"
#include "hair/style/style_document.h"
#include "hair/style/styling_frame.h"
#include "hair/generation/wisp_generator.h"

namespace {

using apptest::sharedDefaultHead;

constexpr std::uint64_t defaultSeed = 20240613;
constexpr int defaultSteps = 3000;
constexpr std::size_t maxWisps = 10;
constexpr std::size_t maxControlPoints = 7;

std::uint64_t envOr(const char* name, std::uint64_t fallback)
{
    const QByteArray value = qgetenv(name);
    bool ok = false;
    const qulonglong parsed = value.toULongLong(&ok);
    return ok ? parsed : fallback;
}

template <class Buffer>
bool sameBytes(const Buffer& a, const Buffer& b)
{
    // memcmp of no bytes still needs valid pointers: an empty vector's data() may be null.
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

bool sameBytes(const hair::HairStrands& a, const hair::HairStrands& b)
{
    return a.strand_offsets == b.strand_offsets && sameBytes(a.points, b.points) &&
           sameBytes(a.lengths, b.lengths);
}

//! The undo stack as far as an edit can change it.
struct StackState
{
    int count{0};
    int index{0};
    const QUndoCommand* top{nullptr};
    QString topText;
    bool clean{false};

    static StackState of(QUndoStack* stack)
    {
        return {stack->count(), stack->index(),
                stack->index() > 0 ? stack->command(stack->index() - 1) : nullptr,
                stack->undoText(), stack->isClean()};
    }
    bool operator==(const StackState&) const = default;
};

//! Draws the session's operations. Every call is one step of the session. A drag is one step;
//! it counts as accepted when any of its moves was.
class RandomSession
{
public:
    RandomSession(StyleSession& session, std::uint64_t seed)
        : s_(session), rng_(seed), scalp_(session.head().scalp_triangles())
    {
        const hair::Head& head = session.head();
        for (std::uint32_t t = 0; t < head.mesh().triangle_count(); ++t)
            if (!head.is_scalp(t))
            {
                offScalp_ = t;
                break;
            }
    }

    //! Runs one random operation; `name` says which, `expectRefused` whether it had to fail.
    //! Returns what the session returned.
    bool step(std::string& name, bool& expectRefused)
    {
        expectRefused = false;
        const std::size_t wisps = s_.document().wisps.size();
        int op = pick(0, 99);
        if (wisps == 0)
            op = 0; // something to edit first
        else if (wisps >= maxWisps && (op < 8 || (op >= 59 && op < 62)))
            op = 66; // delete instead of creating or mirroring
        if (op < 8)
        {
            name = "create wisp";
            std::vector<std::uint32_t> tris = triangles(expectRefused);
            return s_.createWisp(std::move(tris)).has_value();
        }
        if (op < 12)
        {
            name = "set wisp triangles";
            const std::uint32_t id = wisp(expectRefused);
            std::vector<std::uint32_t> tris = triangles(expectRefused);
            return s_.setWispTriangles(id, std::move(tris));
        }
        if (op < 18)
        {
            const std::uint32_t id = wisp(expectRefused);
            const hair::Wisp* w = s_.wisp(id);
            if (w && w->control_points.size() >= maxControlPoints)
            {
                name = "delete control point";
                return s_.deleteControlPoint(id, index(*w, 1, w->control_points.size() - 1));
            }
            name = "add control point";
            glm::dvec3 p = w ? w->control_points.back().position + offset(0.8) : glm::dvec3(1.0);
            if (chance(0.05))
            {
                p.y = chance(0.5) ? std::numeric_limits<double>::quiet_NaN() : 2e9;
                expectRefused = true;
            }
            return s_.addControlPoint(id, p);
        }
        if (op < 24)
        {
            const std::uint32_t id = wisp(expectRefused);
            const hair::Wisp* w = s_.wisp(id);
            if (w && w->control_points.size() >= maxControlPoints)
            {
                name = "delete control point";
                return s_.deleteControlPoint(id, index(*w, 1, w->control_points.size() - 1));
            }
            name = "insert control point";
            if (!w)
                return s_.insertControlPoint(id, 1, glm::dvec3(0.0));
            std::size_t i = index(*w, 1, w->control_points.size() - 1);
            if (chance(0.1))
            {
                i = chance(0.5) ? 0 : w->control_points.size() + 3; // before the root, past the tip
                expectRefused = true;
            }
            const std::size_t at = std::min(i, w->control_points.size() - 1);
            const glm::dvec3 mid = 0.5 * (w->control_points[at - (at > 0 ? 1 : 0)].position +
                                          w->control_points[at].position);
            return s_.insertControlPoint(id, i, mid + offset(0.2));
        }
        if (op < 32)
        {
            name = "move control point";
            const std::uint32_t id = wisp(expectRefused);
            const hair::Wisp* w = s_.wisp(id);
            if (!w)
                return s_.moveControlPoint(id, 1, glm::dvec3(0.0));
            std::size_t i = index(*w, 1, w->control_points.size() - 1);
            if (chance(0.1))
            {
                i = chance(0.5) ? 0 : w->control_points.size(); // the root stays; out of range
                expectRefused = true;
            }
            const std::size_t at = std::min(i, w->control_points.size() - 1);
            return s_.moveControlPoint(id, i, w->control_points[at].position + offset(0.4));
        }
        if (op < 37)
        {
            name = "delete control point";
            const std::uint32_t id = wisp(expectRefused);
            const hair::Wisp* w = s_.wisp(id);
            if (!w)
                return s_.deleteControlPoint(id, 1);
            std::size_t i = index(*w, 1, w->control_points.size() - 1);
            if (chance(0.05))
                i = 0;
            if (i == 0 || w->control_points.size() <= 2)
                expectRefused = true; // the root, or one of the last two
            return s_.deleteControlPoint(id, i);
        }
        if (op < 43)
            return drag(name);
        if (op < 47)
        {
            name = "rotate styling frame";
            const std::uint32_t id = wisp(expectRefused);
            const hair::Wisp* w = s_.wisp(id);
            std::size_t i = w ? index(*w, 0, w->control_points.size() - 1) : 0;
            double angle = uniform(-1.0, 1.0);
            if (w && chance(0.08))
            {
                if (chance(0.5))
                    i = w->control_points.size();
                else
                    angle = std::numeric_limits<double>::infinity();
                expectRefused = true;
            }
            return s_.rotateStylingFrame(id, i, axis(), angle);
        }
        if (op < 51)
            return turnDrag(name);
        if (op < 55)
        {
            name = "paste key strand";
            const std::uint32_t source = wisp(expectRefused);
            const std::uint32_t target = wisp(expectRefused);
            return s_.pasteKeyStrand(source, target);
        }
        if (op < 59)
        {
            name = "mirror key strand";
            const std::uint32_t source = wisp(expectRefused);
            const std::uint32_t target = wisp(expectRefused);
            return s_.mirrorKeyStrand(source, target);
        }
        if (op < 62)
        {
            name = "mirror wisp";
            return s_.mirrorWisp(wisp(expectRefused)).has_value();
        }
        if (op < 68)
        {
            name = "delete wisp";
            return s_.deleteWisp(wisp(expectRefused));
        }
        if (op < 71)
        {
            name = "rename wisp";
            const std::uint32_t id = wisp(expectRefused);
            QString text = QStringLiteral("wisp %1").arg(pick(0, 999));
            if (chance(0.1))
            {
                text = QStringLiteral("  ");
                expectRefused = true;
            }
            return s_.renameWisp(id, text);
        }
        if (op < 74)
        {
            name = "set wisp colour";
            const std::uint32_t id = wisp(expectRefused);
            std::array<float, 3> c{float(uniform(0, 1)), float(uniform(0, 1)),
                                   float(uniform(0, 1))};
            if (chance(0.1))
            {
                c[static_cast<std::size_t>(pick(0, 2))] = chance(0.5) ? -0.5f : 1.5f;
                expectRefused = true;
            }
            return s_.setWispColour(id, c);
        }
        if (op < 77)
        {
            name = "set wisp seed";
            return s_.setWispSeed(wisp(expectRefused), rng_());
        }
        if (op < 87)
        {
            name = "set params";
            const std::uint32_t id = wisp(expectRefused);
            return s_.setParams(id, params(expectRefused));
        }
        if (op < 89)
        {
            name = "set style seed";
            return s_.setStyleSeed(rng_() % 1000);
        }
        if (op < 93)
        {
            name = "set defaults";
            hair::StyleDefaults d;
            d.params = params(expectRefused);
            d.new_wisp_length = uniform(1.0, 4.0);
            d.new_wisp_control_points = pick(2, 5);
            if (chance(0.1))
            {
                if (chance(0.5))
                    d.new_wisp_length = chance(0.5) ? 0.0 : 2e9;
                else
                    d.new_wisp_control_points = chance(0.5) ? 1 : 1001;
                expectRefused = true;
            }
            return s_.setDefaults(d);
        }
        name = "undo/redo";
        return true; // the caller moves in the history
    }

    int pick(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
    bool chance(double p) { return uniform(0.0, 1.0) < p; }

private:
    double uniform(double lo, double hi)
    {
        return std::uniform_real_distribution<double>(lo, hi)(rng_);
    }
    glm::dvec3 offset(double r) { return {uniform(-r, r), uniform(-r, r), uniform(-r, r)}; }
    hair::StylingAxis axis() { return static_cast<hair::StylingAxis>(pick(0, 2)); }
    std::size_t index(const hair::Wisp&, std::size_t lo, std::size_t hi)
    {
        return static_cast<std::size_t>(pick(static_cast<int>(lo), static_cast<int>(hi)));
    }

    //! A wisp of the document, or (5%) an id no wisp has.
    std::uint32_t wisp(bool& expectRefused)
    {
        const auto& wisps = s_.document().wisps;
        if (wisps.empty() || chance(0.05))
        {
            expectRefused = true;
            std::uint32_t top = 0;
            for (const hair::Wisp& w : wisps)
                top = std::max(top, w.id);
            return top + 1 + static_cast<std::uint32_t>(pick(0, 1000));
        }
        return wisps[static_cast<std::size_t>(pick(0, static_cast<int>(wisps.size()) - 1))].id;
    }

    //! One to three scalp triangles, or (5%) none, one off the scalp or one past the mesh.
    std::vector<std::uint32_t> triangles(bool& expectRefused)
    {
        std::vector<std::uint32_t> tris;
        const int n = pick(1, 3);
        for (int i = 0; i < n; ++i)
            tris.push_back(
                scalp_[static_cast<std::size_t>(pick(0, static_cast<int>(scalp_.size()) - 1))]);
        if (chance(0.05))
        {
            expectRefused = true;
            switch (pick(0, 2))
            {
            case 0:
                tris.clear();
                break;
            case 1:
                tris.push_back(offScalp_);
                break;
            default:
                tris.push_back(static_cast<std::uint32_t>(s_.head().mesh().triangle_count() + 5));
                break;
            }
        }
        return tris;
    }

    //! Small, cheap parameters, or (10%) one out of its range.
    hair::DistributionParams params(bool& expectRefused)
    {
        hair::DistributionParams p;
        p.density = uniform(5.0, 40.0);
        p.length_sd = uniform(0.0, 0.1);
        p.max_offset = uniform(0.0, 0.3);
        p.offset_growth = uniform(0.0, 0.1);
        p.shape_variation = chance(0.3) ? uniform(0.0, 0.05) : 0.0;
        p.samples_per_segment = pick(1, 4);
        p.parameterization =
            chance(0.5) ? hair::Parameterization::Uniform : hair::Parameterization::Centripetal;
        p.root_sampling = chance(0.2) ? hair::RootSampling::BlueNoise : hair::RootSampling::Uniform;
        if (chance(0.1))
        {
            expectRefused = true;
            switch (pick(0, 6))
            {
            case 6:
                p.parameterization = static_cast<hair::Parameterization>(7);
                break;
            case 0:
                p.density = chance(0.5) ? -1.0 : 2001.0;
                break;
            case 1:
                p.density = std::numeric_limits<double>::quiet_NaN();
                break;
            case 2:
                p.length_sd = 1.5;
                break;
            case 3:
                p.samples_per_segment = chance(0.5) ? 0 : 65;
                break;
            case 4:
                p.max_offset = -0.1;
                break;
            default:
                p.max_offset = std::numeric_limits<double>::infinity();
                break;
            }
        }
        return p;
    }

    //! A handle drag as the view makes it: preview on (sometimes), moves with dragging = true,
    //! then a final move or finishDrag, preview off. One step of the session.
    bool drag(std::string& name)
    {
        name = "drag control point";
        bool refused = false;
        const std::uint32_t id = wisp(refused);
        const hair::Wisp* w = s_.wisp(id);
        if (!w)
            return s_.moveControlPoint(id, 1, glm::dvec3(0.0), true);
        const std::size_t i = index(*w, 1, w->control_points.size() - 1);
        const bool preview = chance(0.5);
        if (preview)
            s_.setPreviewing(true);
        glm::dvec3 p = w->control_points[i].position;
        bool any = false; // a move may be refused (onto a neighbour) and the drag go on
        const int moves = pick(2, 8);
        for (int k = 0; k < moves; ++k)
        {
            p += offset(0.1);
            any = s_.moveControlPoint(id, i, p, true) || any;
        }
        if (chance(0.5))
            any = s_.moveControlPoint(id, i, p + offset(0.05), false) || any;
        else
            s_.finishDrag();
        if (preview)
            s_.setPreviewing(false);
        return any;
    }

    //! An arrow drag: turns with dragging = true, then finishDrag.
    bool turnDrag(std::string& name)
    {
        name = "drag styling arrow";
        bool refused = false;
        const std::uint32_t id = wisp(refused);
        const hair::Wisp* w = s_.wisp(id);
        if (!w)
            return s_.rotateStylingFrame(id, 0, axis(), 0.1, true);
        const std::size_t i = index(*w, 0, w->control_points.size() - 1);
        const hair::StylingAxis about = axis();
        bool any = false;
        const int turns = pick(2, 8);
        for (int k = 0; k < turns; ++k)
            any = s_.rotateStylingFrame(id, i, about, uniform(-0.2, 0.2), true) || any;
        s_.finishDrag();
        return any;
    }

    StyleSession& s_;
    std::mt19937_64 rng_;
    std::vector<std::uint32_t> scalp_;
    std::uint32_t offScalp_{0};
};

} // namespace

class TestLongSession : public QObject
{
    Q_OBJECT

private slots:
    void aLongRandomSessionUndoesRedoesAndReloadsExactly()
    {
        const std::uint64_t seed = envOr("HAIR_LONG_SESSION_SEED", defaultSeed);
        const int steps = static_cast<int>(envOr("HAIR_LONG_SESSION_STEPS", defaultSteps));
        StyleSession s;
        s.newStyle(sharedDefaultHead());
        s.setPreviewFraction(0.25);
        QUndoStack* stack = s.undoStack();
        // The document at each undo index; the strands at each checkpoint.
        std::vector<hair::StyleDocument> docs{s.document()};
        // Cheap wisps from the start: the defaults every new wisp takes.
        hair::StyleDefaults cheap = s.document().defaults;
        cheap.params.density = 20.0;
        cheap.params.samples_per_segment = 2;
        QVERIFY(s.setDefaults(cheap));
        docs.push_back(s.document());
        RandomSession random(s, seed);
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        struct Checkpoint
        {
            int index;
            hair::StyleDocument doc;
            std::map<std::uint32_t, hair::HairStrands> strands;
        };
        std::vector<Checkpoint> checkpoints;
        std::map<std::string, std::pair<int, int>> counts; // accepted, refused
        int historyMoves = 0, reloads = 0;

        const auto liveStrands = [&s] {
            std::map<std::uint32_t, hair::HairStrands> out;
            for (const hair::Wisp& w : s.document().wisps)
                out.emplace(w.id, s.strands(w.id));
            return out;
        };
        const auto docIsRecorded = [&](int index) {
            return index >= 0 && static_cast<std::size_t>(index) < docs.size() &&
                   s.document() == docs[static_cast<std::size_t>(index)];
        };
        const auto at = [](int index) {
            return qPrintable(QStringLiteral("undo index %1").arg(index));
        };

        for (int step = 1; step <= steps; ++step)
        {
            const hair::StyleDocument before = s.document();
            const StackState stackBefore = StackState::of(stack);
            std::string name;
            bool expectRefused = false;
            const bool ok = random.step(name, expectRefused);
            if (name == "undo/redo")
            {
                // Back a few steps, sometimes forward again: every index gives its document.
                const int back = random.pick(1, 4);
                for (int k = 0; k < back && stack->canUndo(); ++k, ++historyMoves)
                {
                    stack->undo();
                    QVERIFY2(docIsRecorded(stack->index()), at(stack->index()));
                }
                const int forward = random.pick(0, back);
                for (int k = 0; k < forward && stack->canRedo(); ++k, ++historyMoves)
                {
                    stack->redo();
                    QVERIFY2(docIsRecorded(stack->index()), at(stack->index()));
                }
            }
            else if (!ok)
            {
                QVERIFY2(s.document() == before,
                         qPrintable(QStringLiteral("step %1 (%2)").arg(step).arg(name.c_str())));
                QVERIFY2(StackState::of(stack) == stackBefore,
                         qPrintable(QStringLiteral("step %1 (%2)").arg(step).arg(name.c_str())));
            }
            else
                QVERIFY2(!expectRefused,
                         qPrintable(QStringLiteral("step %1: %2 should have been refused")
                                        .arg(step)
                                        .arg(name.c_str())));
            auto& [accepted, refused] = counts[name];
            ++(ok ? accepted : refused);
            // A push drops the redo side: the recorded documents follow the stack.
            docs.resize(static_cast<std::size_t>(stack->index()) + 1);
            docs.back() = s.document();

            if (step % 100 == 0)
            {
                const QString path = dir.filePath(QStringLiteral("session_%1.json").arg(step));
                hair::StyleDocument current = s.document();
                s.saveStyle(path);
                // Named after its file (Save As names an untitled style so); the head path
                // needed no rewriting.
                current.name = QFileInfo(path).completeBaseName().toStdString();
                QVERIFY(s.document() == current);
                // The name is outside the undo history, as the file is: every step has it now.
                for (hair::StyleDocument& d : docs)
                    d.name = current.name;
                for (Checkpoint& c : checkpoints)
                    c.doc.name = current.name;
                StyleSession reopened;
                reopened.openStyle(path);
                QVERIFY2(reopened.document() == s.document(),
                         qPrintable(QStringLiteral("step %1").arg(step)));
                for (const hair::Wisp& w : s.document().wisps)
                    QVERIFY2(sameBytes(reopened.strands(w.id), s.strands(w.id)),
                             qPrintable(QStringLiteral("step %1, wisp %2").arg(step).arg(w.id)));
                checkpoints.push_back({stack->index(), s.document(), liveStrands()});
                ++reloads;
            }
        }

        const hair::StyleDocument final = s.document();
        const std::map<std::uint32_t, hair::HairStrands> finalStrands = liveStrands();
        const int depth = stack->index();
        QCOMPARE(static_cast<std::size_t>(depth) + 1, docs.size());
        // The strands of the last step are a fresh generation's.
        for (const hair::Wisp& w : final.wisps)
        {
            hair::HairStrands fresh;
            hair::generate_wisp(final, w.id, s.head(), fresh);
            QVERIFY2(sameBytes(s.strands(w.id), fresh),
                     qPrintable(QStringLiteral("wisp %1").arg(w.id)));
        }

        // The whole history back, then forward: the recorded document at every index, the
        // recorded strands at every checkpoint still in the history.
        const auto strandsAsRecorded = [&](int index) {
            for (const Checkpoint& c : checkpoints)
                if (c.index == index && c.doc == s.document())
                    for (const auto& [id, strands] : c.strands)
                        if (!sameBytes(s.strands(id), strands))
                            return false;
            return true;
        };
        int checkedBack = 0;
        while (stack->canUndo())
        {
            stack->undo();
            QVERIFY2(docIsRecorded(stack->index()), at(stack->index()));
            QVERIFY2(strandsAsRecorded(stack->index()), at(stack->index()));
            ++checkedBack;
        }
        QCOMPARE(s.totalStrandCount(), std::size_t{0}); // a new style has no wisps
        while (stack->canRedo())
        {
            stack->redo();
            QVERIFY2(docIsRecorded(stack->index()), at(stack->index()));
            QVERIFY2(strandsAsRecorded(stack->index()), at(stack->index()));
        }
        QVERIFY(s.document() == final);
        for (const auto& [id, strands] : finalStrands)
            QVERIFY2(sameBytes(s.strands(id), strands),
                     qPrintable(QStringLiteral("wisp %1").arg(id)));

        QString summary;
        int accepted = 0, refused = 0;
        for (const auto& [name, c] : counts)
        {
            summary += QStringLiteral("\n  %1: %2 accepted, %3 refused")
                           .arg(QString::fromStdString(name), -22)
                           .arg(c.first)
                           .arg(c.second);
            accepted += c.first;
            refused += c.second;
        }
        qInfo("seed %llu, %d steps: %d accepted, %d refused; %d undo/redo moves along the way; "
              "%d saves and reloads; undo history %d steps deep, %d wisps at the end%s",
              static_cast<unsigned long long>(seed), steps, accepted, refused, historyMoves,
              reloads, depth, static_cast<int>(final.wisps.size()), qPrintable(summary));
        QVERIFY(checkedBack == depth);
        QVERIFY(refused > steps / 20); // the refusals were exercised
    }
};

QTEST_MAIN(TestLongSession)
#include "test_long_session.moc"
