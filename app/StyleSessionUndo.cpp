// StyleSession's undo steps applied: DocumentEditCommand's redo and undo call applyDelta_, which
// builds the step's document, regenerates the wisps it changes (StrandCache) and announces them;
// a step that cannot be applied loses the history (loseHistory_).

#include "StyleSession.h"

#include <algorithm>
#include <exception>
#include <utility>

#include "DocumentEditCommand.h"

std::vector<std::uint32_t> StyleSession::wispsToGenerate_(const DocumentDelta& delta, bool forward,
                                                          const hair::StyleDocument& next)
{
    std::vector<std::uint32_t> ids;
    if ((forward ? delta.seedAfter : delta.seedBefore).has_value() ||
        (forward ? delta.collisionAfter : delta.collisionBefore).has_value())
    {
        // The style seed feeds every wisp's streams; keeping out of the head changes every wisp.
        for (const hair::Wisp& w : next.wisps)
            ids.push_back(w.id);
        return ids;
    }
    for (const DocumentDelta::WispChange& change : delta.wisps)
        if ((forward ? change.after : change.before) && DocumentDelta::changesStrands(change))
            ids.push_back(change.id);
    return ids;
}

bool StyleSession::applyDelta_(const QString& name, const DocumentDelta& delta, bool forward,
                               StrandsById* prepared) noexcept
{
    // While a lost history waits to be cleared, its steps change nothing; a new edit (a first
    // redo, with its strands) applies as usual and stays, as the document.
    if (historyLost_ && !prepared)
        return true;
    struct Busy
    {
        int& count;
        explicit Busy(int& c) : count(c) { ++count; }
        ~Busy() { --count; }
    } busy(busy_);

    // 1. The new document, on a copy: a failure here leaves everything as it was.
    hair::StyleDocument next;
    std::vector<std::uint32_t> regenerate;
    try
    {
        next = doc_;
        delta.applyTo(next, forward);
        regenerate = wispsToGenerate_(delta, forward, next);
    }
    catch (const std::exception& e)
    {
        report_(
            tr("Could not %1 \"%2\": %3")
                .arg(forward ? tr("redo") : tr("undo"), name, QString::fromStdString(e.what())));
        return false;
    }

    // 2. Strands: those prepared by the edit, the others generated now (a seed change all at
    //    once, in parallel, through the runner). A wisp that fails is reported and left empty.
    StrandsById fresh;
    if (prepared)
        fresh.swap(*prepared);
    QStringList failures;
    try
    {
        const bool seedChanged = (forward ? delta.seedAfter : delta.seedBefore).has_value();
        if (seedChanged && fresh.empty() && !regenerate.empty())
            fresh = generateEveryWisp_(next, false);
        for (std::uint32_t id : regenerate)
        {
            if (fresh.count(id))
                continue;
            try
            {
                cache_.generateInto(*head_, next, id, fresh[id]);
            }
            catch (const std::exception& e)
            {
                fresh.erase(id);
                failures << tr("The strands of wisp %1 could not be generated: %2")
                                .arg(id)
                                .arg(QString::fromStdString(e.what()));
            }
        }
    }
    catch (const std::exception& e)
    {
        failures << tr("Strands could not be generated: %1").arg(QString::fromStdString(e.what()));
    }

    // 3. Commit: moves and swaps, the document first.
    std::vector<std::uint32_t> removed, added, changed;
    try
    {
        doc_ = std::move(next);
        for (const DocumentDelta::WispChange& change : delta.wisps)
        {
            const std::optional<hair::Wisp>& from = forward ? change.before : change.after;
            const std::optional<hair::Wisp>& to = forward ? change.after : change.before;
            if (!to)
            {
                cache_.erase(change.id);
                hidden_.erase(change.id);
                removed.push_back(change.id);
                continue;
            }
            if (std::find(regenerate.begin(), regenerate.end(), change.id) == regenerate.end())
                cache_.setColour(change.id, to->colour);
            (from ? changed : added).push_back(change.id);
        }
        for (std::uint32_t id : regenerate)
            cache_.adopt(id, fresh);
    }
    catch (const std::exception& e)
    {
        failures << tr("Strands could not be updated: %1").arg(QString::fromStdString(e.what()));
    }
    for (const QString& failure : failures)
        report_(failure);

    // 4. Signals. A view that throws must not take the command with it: the session's state is
    //    complete by now.
    try
    {
        // A new seed or a new head collision setting changes every wisp's strands.
        const bool seedChanged =
            (forward ? delta.seedAfter : delta.seedBefore).has_value() ||
            (forward ? delta.collisionAfter : delta.collisionBefore).has_value();
        for (std::uint32_t id : removed)
            emit wispRemoved(id);
        for (std::uint32_t id : added)
            emit wispAdded(id);
        for (std::uint32_t id : changed)
            emit wispChanged(id);
        if (seedChanged)
            for (const hair::Wisp& w : doc_.wisps)
                if (std::find(changed.begin(), changed.end(), w.id) == changed.end() &&
                    std::find(added.begin(), added.end(), w.id) == added.end())
                    emit strandsChanged(w.id);
        if (seedChanged || (forward ? delta.defaultsAfter : delta.defaultsBefore))
            emit defaultsChanged();
    }
    catch (const std::exception& e)
    {
        report_(tr("A view could not follow the change: %1").arg(QString::fromStdString(e.what())));
    }
    catch (...)
    {
        report_(tr("A view could not follow the change."));
    }
    return true;
}

void StyleSession::loseHistory_() noexcept
{
    if (historyLost_)
        return;
    historyLost_ = true;
    report_(tr("An undo step could not be applied, so the undo history no longer matches the "
               "document and has been cleared. The document is kept as it is now; save it to "
               "keep it."));
    // Not now: QUndoStack is inside this command's undo() or redo() and would delete it.
    const auto clear = [this](const auto& self) -> void {
        if (!historyLost_)
            return;
        if (busy_ > 0) // a nested event loop inside an undo or redo: later
        {
            QMetaObject::invokeMethod(
                this, [this, self] { self(self); }, Qt::QueuedConnection);
            return;
        }
        undo_.clear();
        undo_.resetClean(); // no state of the (empty) history is the saved file
        historyLost_ = false;
        openDrag_.reset();
    };
    try
    {
        QMetaObject::invokeMethod(
            this, [this, clear] { clear(clear); }, Qt::QueuedConnection);
    }
    catch (...)
    {
        // Out of memory even for this: the undo steps stay; the message above has been shown.
    }
}
