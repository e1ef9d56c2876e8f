#include "StyleSession.h"

#include <algorithm>
#include <exception>
#include <limits>
#include <utility>

#include <glm/geometric.hpp>

#include <QFileInfo>

#include "DocumentEditCommand.h"
#include "hair/base/errors.h"
#include "hair/style/style_editing.h"
#include "hair/generation/wisp_generator.h"
#include "hair/style/style_json.h"

namespace {

std::string toStd(const QString& s)
{
    return s.toUtf8().toStdString();
}

hair::Wisp& wispOrThrow(hair::StyleDocument& doc, std::uint32_t id)
{
    hair::Wisp* w = doc.find_wisp(id);
    if (!w)
        throw hair::InvalidInputException("no wisp with id " + std::to_string(id));
    return *w;
}

void checkDefaults(const hair::StyleDefaults& d)
{
    hair::validate_params(d.params, "style defaults");
    if (!(d.new_wisp_length > 0.0 && d.new_wisp_length <= 1e9))
        throw hair::InvalidInputException(
            "style defaults: a new wisp's length must be in (0, 1e9]");
    if (d.new_wisp_control_points < 2 || d.new_wisp_control_points > 1000)
        throw hair::InvalidInputException(
            "style defaults: a new wisp needs between 2 and 1000 control points");
}

// The name a parameter change has in the Edit menu: the one field changed, when it is one.
QString paramsEditName(const hair::DistributionParams& a, const hair::DistributionParams& b)
{
    int changed = 0;
    QString name = QStringLiteral("Change Wisp Parameters");
    const auto field = [&](bool differs, const char* text) {
        if (differs)
        {
            ++changed;
            name = QString::fromLatin1(text);
        }
    };
    field(a.density != b.density, "Change Density");
    field(a.length_sd != b.length_sd, "Change Length Variation");
    field(a.max_offset != b.max_offset, "Change Initial Offset");
    field(a.offset_growth != b.offset_growth, "Change Offset Growth");
    field(a.shape_variation != b.shape_variation, "Change Shape Variation");
    field(a.samples_per_segment != b.samples_per_segment, "Change Samples per Segment");
    field(a.parameterization != b.parameterization, "Change Parameterisation");
    field(a.root_sampling != b.root_sampling, "Change Root Sampling");
    field(a.shape.curl != b.shape.curl, "Change Curl");
    field(a.shape.wave != b.shape.wave, "Change Wave");
    field(a.shape.twist != b.shape.twist, "Change Twist");
    field(a.shape.clump != b.shape.clump, "Change Clump");
    field(a.shape.frizz != b.shape.frizz, "Change Frizz");
    return changed == 1 ? name : QStringLiteral("Change Wisp Parameters");
}

} // namespace

StyleSession::StyleSession(QObject* parent) : QObject(parent)
{
    // Signals carry wisp ids as std::uint32_t: queued connections and QSignalSpy need the name.
    qRegisterMetaType<std::uint32_t>("std::uint32_t");
    qRegisterMetaType<std::uint32_t>("uint32_t");
    connect(&undo_, &QUndoStack::cleanChanged, this,
            [this](bool clean) { emit dirtyChanged(!clean); });
    // Undo, redo or a jump in the history ends any drag: its next move is a new step.
    connect(&undo_, &QUndoStack::indexChanged, this, [this] {
        if (!pushing_)
            openDrag_.reset();
    });
}

StyleSession::~StyleSession() = default;

QString StyleSession::displayName() const
{
    return filePath_.isEmpty() ? QStringLiteral("untitled") : QFileInfo(filePath_).fileName();
}

bool StyleSession::isDirty() const
{
    return !undo_.isClean();
}

// --- generated strands ---

const hair::HairStrands& StyleSession::strands(std::uint32_t wispId) const
{
    return cache_.strands(wispId);
}

std::size_t StyleSession::totalStrandCount() const
{
    return cache_.totalStrandCount();
}

hair::HairStrands StyleSession::styleStrands() const
{
    hair::HairStrands all;
    styleStrands(all);
    return all;
}

void StyleSession::styleStrands(hair::HairStrands& all) const
{
    cache_.styleStrands(doc_, all);
}

double StyleSession::achievedDensity(std::uint32_t wispId) const
{
    return cache_.achievedDensity(wispId);
}

std::uint64_t StyleSession::generationCount(std::uint32_t wispId) const
{
    return cache_.generationCount(wispId);
}

std::uint64_t StyleSession::strandsStamp(std::uint32_t wispId) const
{
    return cache_.strandsStamp(wispId);
}

void StyleSession::setPreviewFraction(double fraction)
{
    cache_.setPreviewFraction(fraction);
}

void StyleSession::setPreviewing(bool on)
{
    for (std::uint32_t id : cache_.setPreviewing(on))
        if (doc_.find_wisp(id))
        {
            regenerate_(id);
            emit strandsChanged(id);
        }
}

void StyleSession::regenerate_(std::uint32_t id)
{
    try
    {
        cache_.regenerate(*head_, doc_, id);
    }
    catch (const std::exception& e)
    {
        // The edit was generated when it was made; this is the full generation after a preview
        // (or memory running out). The wisp stays in the document, without strands.
        report_(tr("The strands of wisp %1 could not be generated: %2")
                    .arg(id)
                    .arg(QString::fromStdString(e.what())));
    }
}

StyleSession::StrandsById StyleSession::generateEveryWisp_(const hair::StyleDocument& doc,
                                                           bool cancellable)
{
    return cache_.generateEveryWisp(*head_, doc, cancellable, runner_,
                                    tr("Regenerating every wisp of %1...").arg(displayName()));
}

void StyleSession::report_(const QString& message) noexcept
{
    try
    {
        emit errorOccurred(message);
    }
    catch (...)
    {
        // A view that fails to show an error has nothing better to be told.
    }
}

// --- edits ---

void StyleSession::keepKeyStrandsOutside_(hair::StyleDocument& after) const
{
    // Only the key strands the edit changed (or made): a control point dragged or pasted into the
    // head lands on its surface plus the margin, so the drag slides over the head.
    if (!after.collision.enabled)
        return;
    for (const hair::Wisp& w : after.wisps)
    {
        const hair::Wisp* before = doc_.find_wisp(w.id);
        if (!before || before->control_points != w.control_points || !doc_.collision.enabled ||
            doc_.collision.margin != after.collision.margin)
            hair::edit::keep_key_strand_outside(after, *head_, w.id);
    }
}

template <class Edit>
bool StyleSession::apply_(const QString& name, Edit&& edit, const std::optional<MoveKey>& move,
                          StrandsById prepared)
{
    if (!head_)
    {
        report_(tr("Could not %1: no head is loaded.").arg(name.toLower()));
        return false;
    }
    if (!move)
        openDrag_.reset(); // any other edit ends a drag

    // Everything that can fail, before anything changes: the edit on a copy, the delta, and the
    // strands of the wisps it changes (the push only adopts them).
    std::unique_ptr<DocumentEditCommand> command;
    try
    {
        hair::StyleDocument after = doc_;
        edit(after);
        // Live symmetry: the twin of a linked wisp the edit changed follows it, in the same step;
        // then every changed key strand (the twin's too) is kept out of the head.
        hair::edit::propagate_symmetry(doc_, after, *head_);
        keepKeyStrandsOutside_(after);
        DocumentDelta delta = DocumentDelta::between(doc_, after);
        if (!delta.isEmpty())
        {
            for (std::uint32_t id : wispsToGenerate_(delta, true, after))
            {
                if (prepared.count(id))
                    continue;
                try
                {
                    // A preview must not accept what the full generation at the end of the drag
                    // would refuse.
                    cache_.generateInto(*head_, after, id, prepared[id], true);
                }
                catch (const hair::HairError& e)
                {
                    throw hair::InvalidInputException("the strands of wisp " + std::to_string(id) +
                                                      " cannot be generated: " + e.what());
                }
            }
            command = std::make_unique<DocumentEditCommand>(this, name, std::move(delta), -1,
                                                            std::move(prepared));
        }
    }
    catch (const std::bad_alloc&)
    {
        report_(tr("Could not %1: not enough memory.").arg(name.toLower()));
        return false;
    }
    catch (const std::exception& e)
    {
        report_(tr("Could not %1: %2.").arg(name.toLower(), QString::fromStdString(e.what())));
        return false;
    }

    std::optional<MoveKey> openAfter;
    int serialAfter = dragSerial_;
    const int mergeId = move ? moveMergeId_(*move, openAfter, serialAfter) : -1;
    openDrag_ = openAfter;
    dragSerial_ = serialAfter;
    if (!command)
        return true; // the same value again: nothing to undo

    command->setMergeId(mergeId);
    struct Pushing
    {
        bool& flag;
        explicit Pushing(bool& f) : flag(f) { flag = true; }
        ~Pushing() { flag = false; }
    } pushing(pushing_);
    // The command's first redo adopts the strands made above; it cannot fail but in the
    // bookkeeping of a few bytes, which it reports (and then QUndoStack drops the command).
    undo_.push(command.release());
    return true;
}

int StyleSession::moveMergeId_(const MoveKey& move, std::optional<MoveKey>& openAfter,
                               int& serialAfter) const
{
    const bool continues = openDrag_ && openDrag_->wispId == move.wispId &&
                           openDrag_->index == move.index && openDrag_->turn == move.turn &&
                           openDrag_->brush == move.brush;
    if (move.dragging)
    {
        if (!continues)
            ++serialAfter; // a new drag: an id of its own, so it never merges with the last one
        openAfter = move;
        return serialAfter;
    }
    // A plain move: the release of the open drag (merges, then closes it), or a step of its own.
    openAfter.reset();
    return continues ? serialAfter : -1;
}

std::optional<std::uint32_t> StyleSession::createWisp(std::vector<std::uint32_t> triangles)
{
    std::uint32_t id = 0;
    const bool ok = apply_(tr("Create Wisp"), [&](hair::StyleDocument& doc) {
        id = hair::edit::create_wisp(doc, *head_, std::move(triangles));
    });
    return ok ? std::optional<std::uint32_t>(id) : std::nullopt;
}

bool StyleSession::setWispTriangles(std::uint32_t id, std::vector<std::uint32_t> triangles)
{
    return apply_(tr("Change Wisp Triangles"), [&](hair::StyleDocument& doc) {
        hair::edit::set_wisp_triangles(doc, *head_, id, std::move(triangles));
    });
}

bool StyleSession::deleteWisp(std::uint32_t id)
{
    return apply_(tr("Delete Wisp"),
                  [&](hair::StyleDocument& doc) { hair::edit::delete_wisp(doc, id); });
}

bool StyleSession::renameWisp(std::uint32_t id, const QString& name)
{
    const QString trimmed = name.trimmed();
    return apply_(tr("Rename Wisp"), [&](hair::StyleDocument& doc) {
        hair::Wisp& w = wispOrThrow(doc, id);
        if (trimmed.isEmpty())
            throw hair::InvalidInputException("a wisp needs a name");
        w.name = toStd(trimmed);
    });
}

bool StyleSession::setWispColour(std::uint32_t id, const std::array<float, 3>& colour)
{
    return apply_(tr("Change Wisp Colour"), [&](hair::StyleDocument& doc) {
        hair::Wisp& w = wispOrThrow(doc, id);
        for (float c : colour)
            if (!(c >= 0.0f && c <= 1.0f))
                throw hair::InvalidInputException("colour components must be between 0 and 1");
        w.colour = colour;
    });
}

bool StyleSession::setWispSeed(std::uint32_t id, std::uint64_t seed)
{
    return apply_(tr("Change Wisp Seed"),
                  [&](hair::StyleDocument& doc) { wispOrThrow(doc, id).seed = seed; });
}

bool StyleSession::setParams(std::uint32_t id, const hair::DistributionParams& params)
{
    const hair::Wisp* w = doc_.find_wisp(id);
    const QString name = w ? paramsEditName(w->params, params) : tr("Change Wisp Parameters");
    return apply_(name, [&](hair::StyleDocument& doc) { hair::edit::set_params(doc, id, params); });
}

bool StyleSession::addControlPoint(std::uint32_t id, const glm::dvec3& position)
{
    return apply_(tr("Add Control Point"), [&](hair::StyleDocument& doc) {
        hair::edit::add_control_point(doc, id, position);
    });
}

bool StyleSession::insertControlPoint(std::uint32_t id, std::size_t index,
                                      const glm::dvec3& position)
{
    return apply_(tr("Insert Control Point"), [&](hair::StyleDocument& doc) {
        hair::edit::insert_control_point(doc, id, index, position);
    });
}

bool StyleSession::moveControlPoint(std::uint32_t id, std::size_t index, const glm::dvec3& position,
                                    bool dragging, std::optional<hair::StylingAxis> keepAxis)
{
    return apply_(
        tr("Move Control Point"),
        [&](hair::StyleDocument& doc) {
            hair::edit::move_control_point(doc, id, index, position);
            if (keepAxis)
                hair::edit::carry_styling_frame(doc, *head_, *doc_.find_wisp(id), index, *keepAxis);
        },
        MoveKey{id, index, dragging});
}

bool StyleSession::moveControlPoints(std::uint32_t id, std::size_t index,
                                     const std::vector<glm::dvec3>& positions, bool dragging,
                                     std::optional<hair::StylingAxis> keepAxis)
{
    return apply_(
        tr("Move Control Point"),
        [&](hair::StyleDocument& doc) {
            hair::edit::set_control_point_positions(doc, id, positions);
            if (keepAxis)
                hair::edit::carry_styling_frame(doc, *head_, *doc_.find_wisp(id), index, *keepAxis);
        },
        MoveKey{id, index, dragging});
}

void StyleSession::finishDrag()
{
    openDrag_.reset();
}

bool StyleSession::deleteControlPoint(std::uint32_t id, std::size_t index)
{
    return apply_(tr("Delete Control Point"), [&](hair::StyleDocument& doc) {
        hair::edit::delete_control_point(doc, id, index);
    });
}

bool StyleSession::rotateStylingFrame(std::uint32_t id, std::size_t index, hair::StylingAxis about,
                                      double angle, bool dragging)
{
    return apply_(
        tr("Rotate Styling Axes"),
        [&](hair::StyleDocument& doc) {
            hair::edit::rotate_styling_frame(doc, id, index, about, angle);
        },
        MoveKey{id, index, dragging, true});
}

bool StyleSession::pasteKeyStrand(std::uint32_t sourceId, std::uint32_t targetId)
{
    return apply_(tr("Paste Key Strand"), [&](hair::StyleDocument& doc) {
        hair::edit::paste_key_strand(doc, sourceId, targetId);
    });
}

bool StyleSession::mirrorKeyStrand(std::uint32_t sourceId, std::uint32_t targetId)
{
    return apply_(tr("Mirror Key Strand"), [&](hair::StyleDocument& doc) {
        hair::edit::mirror_key_strand(doc, sourceId, targetId);
    });
}

std::optional<std::uint32_t> StyleSession::mirrorWisp(std::uint32_t sourceId, bool linked)
{
    std::uint32_t id = 0;
    const bool ok = apply_(linked ? tr("Mirror Wisp, Linked") : tr("Mirror Wisp"),
                           [&](hair::StyleDocument& doc) {
                               id = linked ? hair::edit::mirror_wisp_linked(doc, *head_, sourceId)
                                           : hair::edit::mirror_wisp(doc, *head_, sourceId);
                           });
    return ok ? std::optional<std::uint32_t>(id) : std::nullopt;
}

// --- brushes ---

double StyleSession::brushHeadMargin() const
{
    const double cm =
        doc_.collision.enabled ? doc_.collision.margin : hair::edit::brush_head_margin_cm;
    return head_ ? hair::to_head_units(cm, head_->units()) : cm;
}

bool StyleSession::brushKeyStrands(
    hair::edit::BrushKind kind, const std::map<std::uint32_t, std::vector<glm::dvec3>>& positions,
    bool dragging)
{
    QString name = tr("Comb");
    if (kind == hair::edit::BrushKind::Length)
        name = tr("Length");
    else if (kind == hair::edit::BrushKind::Smooth)
        name = tr("Smooth");
    return apply_(
        name,
        [&](hair::StyleDocument& doc) {
            const auto moved = [&](std::uint32_t id) {
                double sum = 0.0;
                const hair::Wisp* w = doc_.find_wisp(id);
                const auto& p = positions.at(id);
                for (std::size_t i = 0; w && i < p.size() && i < w->control_points.size(); ++i)
                    sum += glm::length(p[i] - w->control_points[i].position);
                return sum;
            };
            for (const auto& [id, p] : positions)
            {
                // Both twins under the brush: the one moved more leads (propagate_symmetry then
                // makes the other its mirror), so the pair stays symmetric.
                const hair::Wisp* w = doc_.find_wisp(id);
                if (doc.live_symmetry && w && w->mirror_of && positions.count(*w->mirror_of))
                {
                    const double mine = moved(id), theirs = moved(*w->mirror_of);
                    if (mine < theirs || (mine == theirs && id > *w->mirror_of))
                        continue;
                }
                hair::edit::set_control_point_positions(doc, id, p);
            }
            // The twins follow here, kept outside the head as the brushed points are (the
            // propagation in apply_ then finds both sides changed and leaves them).
            const hair::Head& head = *head_;
            const double margin = brushHeadMargin();
            hair::edit::propagate_symmetry(doc_, doc, head, [&](const glm::dvec3& p) {
                return head.volume().push_out(p, margin);
            });
        },
        MoveKey{std::numeric_limits<std::uint32_t>::max(), 0, dragging, false, true});
}

// --- live symmetry ---

bool StyleSession::unlinkMirrorTwin(std::uint32_t id)
{
    return apply_(tr("Unlink Mirror Twin"),
                  [&](hair::StyleDocument& doc) { hair::edit::unlink_mirror_twin(doc, id); });
}

bool StyleSession::setLiveSymmetry(bool on)
{
    return apply_(on ? tr("Turn Live Symmetry On") : tr("Turn Live Symmetry Off"),
                  [&](hair::StyleDocument& doc) { doc.live_symmetry = on; });
}

bool StyleSession::setDefaults(const hair::StyleDefaults& defaults)
{
    return apply_(tr("Change Style Defaults"), [&](hair::StyleDocument& doc) {
        checkDefaults(defaults);
        doc.defaults = defaults;
    });
}

bool StyleSession::setHeadCollision(const hair::HeadCollision& collision)
{
    return apply_(
        collision.enabled ? tr("Keep Hair out of the Head") : tr("Let Hair into the Head"),
        [&](hair::StyleDocument& doc) { hair::edit::set_head_collision(doc, collision); });
}

bool StyleSession::setStyleSeed(std::uint64_t seed)
{
    if (!head_ || seed == doc_.seed)
        return apply_(tr("Change Style Seed"), [&](hair::StyleDocument& doc) { doc.seed = seed; });
    // Generate the new strands first, where the user can cancel; the push then takes them (a
    // wisp missing there, after a failure, is generated by apply_, which refuses what fails).
    StrandsById strands;
    try
    {
        hair::StyleDocument after = doc_;
        after.seed = seed;
        strands = generateEveryWisp_(after, true);
    }
    catch (const hair::GenerationCancelled&)
    {
        return false;
    }
    catch (const std::exception& e)
    {
        report_(tr("Could not change style seed: %1.").arg(QString::fromStdString(e.what())));
        return false;
    }
    return apply_(
        tr("Change Style Seed"), [&](hair::StyleDocument& doc) { doc.seed = seed; }, {},
        std::move(strands));
}

bool StyleSession::fillScalp(std::vector<hair::Wisp> wisps, bool replaceAll)
{
    const QString name = tr("Fill Scalp");
    if (!head_)
        return apply_(name, [](hair::StyleDocument&) {});
    const auto fill = [&](hair::StyleDocument& doc) {
        if (replaceAll)
            doc.wisps.clear();
        for (const hair::Wisp& w : wisps)
        {
            if (doc.find_wisp(w.id))
                throw hair::InvalidInputException("the new wisp id " + std::to_string(w.id) +
                                                  " is taken");
            doc.wisps.push_back(w);
        }
        hair::validate_against_head(doc, *head_);
    };
    // The new wisps' strands first, all at once where the user can cancel; the push takes them.
    StrandsById strands;
    try
    {
        hair::StyleDocument fresh = doc_;
        fresh.wisps = wisps;
        strands = generateEveryWisp_(fresh, true);
    }
    catch (const hair::GenerationCancelled&)
    {
        return false;
    }
    catch (const std::exception& e)
    {
        report_(tr("Could not fill the scalp: %1.").arg(QString::fromStdString(e.what())));
        return false;
    }
    return apply_(name, fill, {}, std::move(strands));
}

bool StyleSession::applyFit(const hair::StyleDocument& fitted)
{
    const QString name = tr("Fit Wisps to Reference");
    if (!head_)
        return apply_(name, [](hair::StyleDocument&) {});
    hair::StyleDocument after = doc_;
    after.wisps = fitted.wisps;
    after.seed = fitted.seed;
    after.defaults = fitted.defaults;
    after.collision = fitted.collision;
    StrandsById strands;
    try
    {
        hair::validate_against_head(after, *head_);
        // What apply_ would do to the key strands, before their strands are generated.
        keepKeyStrandsOutside_(after);
        strands = generateEveryWisp_(after, true);
    }
    catch (const hair::GenerationCancelled&)
    {
        return false;
    }
    catch (const std::exception& e)
    {
        report_(tr("Could not fit the wisps to the reference: %1.")
                    .arg(QString::fromStdString(e.what())));
        return false;
    }
    return apply_(
        name, [&](hair::StyleDocument& doc) { doc = after; }, {}, std::move(strands));
}

// --- view state ---

void StyleSession::setWispVisible(std::uint32_t id, bool visible)
{
    if (!doc_.find_wisp(id) || isWispVisible(id) == visible)
        return;
    if (visible)
        hidden_.erase(id);
    else
        hidden_.insert(id);
    emit wispVisibilityChanged(id, visible);
}

bool StyleSession::isWispVisible(std::uint32_t id) const
{
    return hidden_.count(id) == 0;
}
