#include "DocumentEditCommand.h"

#include <algorithm>
#include <unordered_map>

#include "StyleSession.h"

namespace {

std::vector<std::uint32_t> wispOrder(const hair::StyleDocument& doc)
{
    std::vector<std::uint32_t> ids;
    ids.reserve(doc.wisps.size());
    for (const hair::Wisp& w : doc.wisps)
        ids.push_back(w.id);
    return ids;
}

bool controlPointPositionsDiffer(const hair::Wisp& a, const hair::Wisp& b)
{
    if (a.control_points.size() != b.control_points.size())
        return true;
    for (std::size_t i = 0; i < a.control_points.size(); ++i)
        if (a.control_points[i].position != b.control_points[i].position)
            return true;
    return false;
}

} // namespace

DocumentDelta DocumentDelta::between(const hair::StyleDocument& before,
                                     const hair::StyleDocument& after)
{
    DocumentDelta delta;
    std::unordered_map<std::uint32_t, const hair::Wisp*> old;
    old.reserve(before.wisps.size());
    for (const hair::Wisp& w : before.wisps)
        old.emplace(w.id, &w);
    for (const hair::Wisp& w : after.wisps)
    {
        const auto it = old.find(w.id);
        if (it == old.end())
            delta.wisps.push_back({w.id, std::nullopt, w});
        else
        {
            if (!(*it->second == w))
                delta.wisps.push_back({w.id, *it->second, w});
            old.erase(it);
        }
    }
    // Removed wisps, in their old document order (deterministic).
    for (const hair::Wisp& w : before.wisps)
        if (old.count(w.id))
            delta.wisps.push_back({w.id, w, std::nullopt});

    std::vector<std::uint32_t> orderBefore = wispOrder(before);
    std::vector<std::uint32_t> orderAfter = wispOrder(after);
    if (orderBefore != orderAfter)
    {
        delta.orderBefore = std::move(orderBefore);
        delta.orderAfter = std::move(orderAfter);
    }
    if (!(before.defaults == after.defaults))
    {
        delta.defaultsBefore = before.defaults;
        delta.defaultsAfter = after.defaults;
    }
    if (before.seed != after.seed)
    {
        delta.seedBefore = before.seed;
        delta.seedAfter = after.seed;
    }
    if (!(before.collision == after.collision))
    {
        delta.collisionBefore = before.collision;
        delta.collisionAfter = after.collision;
    }
    return delta;
}

bool DocumentDelta::isEmpty() const
{
    const bool wispsSame = std::all_of(wisps.begin(), wisps.end(),
                                       [](const WispChange& c) { return c.before == c.after; });
    return wispsSame && orderBefore == orderAfter && defaultsBefore == defaultsAfter &&
           seedBefore == seedAfter && collisionBefore == collisionAfter;
}

void DocumentDelta::applyTo(hair::StyleDocument& doc, bool forward) const
{
    if (const auto& defaults = forward ? defaultsAfter : defaultsBefore)
        doc.defaults = *defaults;
    if (const auto& seed = forward ? seedAfter : seedBefore)
        doc.seed = *seed;
    if (const auto& collision = forward ? collisionAfter : collisionBefore)
        doc.collision = *collision;

    for (const WispChange& change : wisps)
    {
        const std::optional<hair::Wisp>& side = forward ? change.after : change.before;
        const auto it = std::find_if(doc.wisps.begin(), doc.wisps.end(),
                                     [&](const hair::Wisp& w) { return w.id == change.id; });
        if (side)
        {
            if (it != doc.wisps.end())
                *it = *side;
            else
                doc.wisps.push_back(*side);
        }
        else if (it != doc.wisps.end())
            doc.wisps.erase(it);
    }

    if (const auto& order = forward ? orderAfter : orderBefore)
    {
        std::unordered_map<std::uint32_t, std::size_t> rank;
        rank.reserve(order->size());
        for (std::size_t i = 0; i < order->size(); ++i)
            rank.emplace((*order)[i], i);
        std::stable_sort(doc.wisps.begin(), doc.wisps.end(),
                         [&](const hair::Wisp& a, const hair::Wisp& b) {
                             return rank.at(a.id) < rank.at(b.id);
                         });
    }
}

bool DocumentDelta::changesStrands(const WispChange& change)
{
    if (!change.before || !change.after)
        return true;
    const hair::Wisp& a = *change.before;
    const hair::Wisp& b = *change.after;
    return a.triangles != b.triangles || !(a.params == b.params) || a.seed != b.seed ||
           controlPointPositionsDiffer(a, b);
}

DocumentEditCommand::DocumentEditCommand(StyleSession* session, const QString& text,
                                         DocumentDelta delta, int mergeId,
                                         std::map<std::uint32_t, hair::HairStrands> prepared)
    : QUndoCommand(text), session_(session), delta_(std::move(delta)), mergeId_(mergeId),
      prepared_(std::move(prepared))
{}

void DocumentEditCommand::undo()
{
    if (!session_->applyDelta_(text(), delta_, false, nullptr))
        session_->loseHistory_();
}

void DocumentEditCommand::redo()
{
    const bool first = !pushed_;
    pushed_ = true;
    const bool applied = session_->applyDelta_(text(), delta_, true, first ? &prepared_ : nullptr);
    prepared_.clear();
    if (applied)
        return;
    if (first)
        setObsolete(true); // QUndoStack::push deletes it: nothing happened
    else
        session_->loseHistory_();
}

bool DocumentEditCommand::mergeWith(const QUndoCommand* other)
{
    const auto* next = dynamic_cast<const DocumentEditCommand*>(other);
    // An obsolete `next` failed in its first redo: it changed nothing and must not merge.
    if (!next || next->mergeId_ != mergeId_ || mergeId_ < 0 || next->isObsolete())
        return false;
    // `next` starts where this one ends: keep our befores, take its afters.
    for (const DocumentDelta::WispChange& change : next->delta_.wisps)
    {
        const auto it = std::find_if(delta_.wisps.begin(), delta_.wisps.end(),
                                     [&](const auto& c) { return c.id == change.id; });
        if (it != delta_.wisps.end())
            it->after = change.after;
        else
            delta_.wisps.push_back(change);
    }
    if (next->delta_.orderAfter)
    {
        if (!delta_.orderBefore)
            delta_.orderBefore = next->delta_.orderBefore;
        delta_.orderAfter = next->delta_.orderAfter;
    }
    if (next->delta_.defaultsAfter)
    {
        if (!delta_.defaultsBefore)
            delta_.defaultsBefore = next->delta_.defaultsBefore;
        delta_.defaultsAfter = next->delta_.defaultsAfter;
    }
    if (next->delta_.seedAfter)
    {
        if (!delta_.seedBefore)
            delta_.seedBefore = next->delta_.seedBefore;
        delta_.seedAfter = next->delta_.seedAfter;
    }
    if (next->delta_.collisionAfter)
    {
        if (!delta_.collisionBefore)
            delta_.collisionBefore = next->delta_.collisionBefore;
        delta_.collisionAfter = next->delta_.collisionAfter;
    }
    // A drag that ends where it started changes nothing: QUndoStack then drops the step.
    setObsolete(delta_.isEmpty());
    return true;
}
