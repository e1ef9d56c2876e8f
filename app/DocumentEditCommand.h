#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <QString>
#include <QUndoCommand>

#include "hair/generation/hair_strands.h"
#include "hair/style/style_document.h"

class StyleSession;

//! What one edit changed in a StyleDocument, in both directions, and nothing else: the touched
//! wisps before and after (by id; absent = the wisp did not exist on that side), the wisp id
//! order when it changed, and the defaults and seed when they changed. An undo step therefore
//! costs memory in proportion to the edit, not to the document. The name, head, units and scalp
//! are not recorded: no edit of the session changes them.
struct DocumentDelta
{
    struct WispChange
    {
        std::uint32_t id{0};
        std::optional<hair::Wisp> before;
        std::optional<hair::Wisp> after;
    };
    std::vector<WispChange> wisps;
    std::optional<std::vector<std::uint32_t>> orderBefore, orderAfter;
    std::optional<hair::StyleDefaults> defaultsBefore, defaultsAfter;
    std::optional<std::uint64_t> seedBefore, seedAfter;
    std::optional<hair::HeadCollision> collisionBefore, collisionAfter;

    //! The changes that turn `before` into `after`, which must have the same name, head, units
    //! and scalp.
    static DocumentDelta between(const hair::StyleDocument& before,
                                 const hair::StyleDocument& after);

    bool isEmpty() const;
    //! Turns the `before` document into the `after` one (forward) or back (!forward).
    void applyTo(hair::StyleDocument& doc, bool forward) const;
    //! Whether wisp `change`'s strands differ between its two sides (geometry, params, seed:
    //! not name, colour or frame rotations, which generation does not read).
    static bool changesStrands(const WispChange& change);
};

//! One undoable edit of a StyleSession's document. It stores a DocumentDelta; undo/redo hand it
//! to the session, which applies it and regenerates only the wisps it names.
//! Commands with the same id() (>= 0: the session gives each handle drag its own) merge: the
//! merged step keeps the first one's "before" and takes the last one's "after".
//! No exception leaves undo() or redo() (QUndoStack is not exception-safe). A first redo (the
//! push) whose document cannot be built marks the command obsolete, so QUndoStack::push drops it
//! and the document stays as it was; a later undo or redo that fails so makes the session clear
//! its history (StyleSession).
class DocumentEditCommand : public QUndoCommand
{
public:
    //! `prepared`: the strands of the "after" side that the session generated before pushing,
    //! adopted by the first redo instead of generating them again.
    DocumentEditCommand(StyleSession* session, const QString& text, DocumentDelta delta,
                        int mergeId = -1, std::map<std::uint32_t, hair::HairStrands> prepared = {});

    void undo() override;
    void redo() override;
    int id() const override { return mergeId_; }
    void setMergeId(int id) { mergeId_ = id; }
    bool mergeWith(const QUndoCommand* other) override;

    const DocumentDelta& delta() const { return delta_; }

private:
    StyleSession* session_;
    DocumentDelta delta_;
    int mergeId_;
    std::map<std::uint32_t, hair::HairStrands> prepared_;
    bool pushed_{false}; //!< redo has run once
};
