#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <vector>

#include <QObject>
#include <QString>
#include <QUndoStack>

#include <glm/vec3.hpp>

#include "StrandCache.h"
#include "hair/base/errors.h"
#include "hair/generation/hair_strands.h"
#include "hair/head/head.h"
#include "hair/style/brushes.h"
#include "hair/style/style_document.h"
#include "hair/style/styling_frame.h"
#include "hair/generation/wisp_generator.h"

struct DocumentDelta;

//! The open hairstyle: head, document, undo history and the generated strands of every wisp.
//! The application's single source of truth; views listen to its signals. Every edit goes through
//! hair::edit (libhair) inside a QUndoCommand named as the Edit menu shows it. Strands are
//! regenerated only for the wisps an edit touches.
//!
//! Its parts live apart: loading and saving documents in StyleSessionLoading.cpp (on
//! hair::open_style), the strands and their (re)generation in StrandCache, the application of an
//! undo step (DocumentEditCommand's redo and undo) in StyleSessionUndo.cpp; StyleSession.cpp
//! makes the edits.
//!
//! Failures (docs/reliability.md): an edit fails as a whole or not at all. The strands of the
//! wisps it touches are generated before it is pushed, so an edit that libhair refuses, or whose
//! strands cannot be generated (GenerationOptions::max_points, a degenerate key strand, out of
//! memory: any std::exception), changes nothing (document, strands, undo history, drag), emits
//! errorOccurred and returns false. No exception leaves an undo command: an undo or redo always
//! takes the document to that step's other side, as the history says; a wisp whose strands cannot
//! be generated then is left without strands and errorOccurred names it. Should the step's
//! document itself fail to build (out of memory), the document stays as it is, errorOccurred says
//! the history is lost, and the history is cleared (from the event loop) with the document marked
//! modified.
class StyleSession : public QObject
{
    Q_OBJECT

public:
    explicit StyleSession(QObject* parent = nullptr);
    ~StyleSession() override;

    //! The built-in head (mannequin_head.obj of hair::data_folder(), centimetres, its sidecar
    //! scalp). \throw hair::HairError when there is no data folder or the file cannot be loaded.
    static std::shared_ptr<hair::Head> loadDefaultHead();
    //! The demo style the application opens on start (styles/smooth_medium.json of
    //! hair::data_folder()). \throw hair::IOException when there is no data folder.
    static QString defaultStylePath();

    //! Reports the fraction done in [0, 1]; returning false cancels. As hair::GenerationOptions::
    //! progress, but it may be called from any of the generating threads (one call at a time).
    using Progress = StrandCache::Progress;

    //! A style read from its file with its head, and every wisp generated: what openStyle shows,
    //! before the session takes it (adoptStyle).
    struct LoadedStyle
    {
        std::shared_ptr<hair::Head> head;
        hair::StyleDocument doc;
        std::map<std::uint32_t, hair::HairStrands> strands;
        QString path;
        double generationMs{0.0};
        //! The document's head reference was rewritten (another head file, or a changed one
        //! accepted): the document differs from its file, so it opens with unsaved changes.
        bool headChanged{false};
    };

    //! The head a style names is not where it says (moved, renamed, deleted): libhair's, with the
    //! path for the window's prompt.
    class HeadNotFound : public hair::HeadNotFoundException
    {
    public:
        explicit HeadNotFound(const hair::HeadNotFoundException& e)
            : hair::HeadNotFoundException(e), headPath(QString::fromStdString(e.head_path()))
        {}
        QString headPath; //!< where the style says it is (resolved against the style file)
    };
    //! The head file is there but its content is not the one the style was made on.
    class HeadChanged : public hair::HeadChangedException
    {
    public:
        explicit HeadChanged(const hair::HeadChangedException& e)
            : hair::HeadChangedException(e), headPath(QString::fromStdString(e.head_path()))
        {}
        QString headPath;
    };

    //! Runs long work (`work`, given a Progress to report to) so that the window stays
    //! responsive, e.g. on a worker thread under a progress dialog; returns false when the user
    //! cancelled it (the work then threw hair::GenerationCancelled). `cancellable` = false: no
    //! cancel is offered. `work` catches its own errors. Without a runner work runs in place.
    using LongWorkRunner = StrandCache::LongWorkRunner;
    void setLongWorkRunner(LongWorkRunner runner) { runner_ = std::move(runner); }

    // --- documents (throw hair::HairError with a message naming the file on failure; the session
    //     is unchanged then). Each clears the undo history and emits documentReset. ---
    //! A new, empty style on `head`. \throw hair::InvalidInputException for a null head.
    void newStyle(std::shared_ptr<hair::Head> head);
    //! Opens a style; its head is `headPath` if given, else the head the style names (relative
    //! paths are relative to the style file), else the default head: hair::open_style, whose
    //! rule hairgen and the Python module share. The style's scalp list replaces the head's, and
    //! the style must fit the head (hair::validate_against_head).
    void openStyle(const QString& path, const QString& headPath = {});
    //! The work of openStyle without touching any session: reads the style and its head, checks
    //! that they fit, and generates every wisp at `fraction` (the wisps in parallel), reporting
    //! to `progress`. Safe on a worker thread (the window runs it so, with a progress dialog).
    //! \throw hair::GenerationCancelled when `progress` returns false; hair::HairError naming the
    //! style and head files.
    //! A `headPath` given instead of the style's own head, or `acceptChangedHead`, rewrites the
    //! document's head reference (path, hash) to the head used, keeping the wisps (they must
    //! still fit it), and sets LoadedStyle::headChanged. A `headPath` is taken whatever its hash
    //! (the user located it).
    //! \throw HeadNotFound when the style's own head file does not exist (no `headPath`);
    //! HeadChanged when its hash differs from the recorded one and not `acceptChangedHead`.
    //! The whole style, and each wisp, must fit `memoryBudget` bytes (hair::check_memory_budget;
    //! over it, hair::InvalidInputException with the estimate).
    static LoadedStyle loadStyle(const QString& path, const QString& headPath, double fraction,
                                 const Progress& progress = {}, bool acceptChangedHead = false,
                                 std::uint64_t memoryBudget = hair::default_memory_budget_bytes);
    //! Makes a loaded style the session's document (as openStyle does after loading); with
    //! unsaved changes when its head reference was rewritten.
    void adoptStyle(LoadedStyle loaded);
    //! Makes a style restored from a recovery file the document: its file is `originalPath`
    //! (empty = untitled) and it has unsaved changes from the start (Save writes it back there).
    void adoptRecovered(LoadedStyle loaded, const QString& originalPath);
    //! Saves to `path` (and makes it the current file); clears the dirty state. The head path is
    //! written as hair::head_path_to_save says: relative to `path`'s folder when the style and the
    //! head share a folder below the root (a folder of styles and heads can move), else absolute.
    //! The document's name follows the file's base name ("mystyle" for mystyle.json) while it is
    //! a new style's "untitled" or the base name of the file it had before; a name given in the
    //! file is kept. Both change outside the undo history, like the file path.
    void saveStyle(const QString& path);
    //! Loads a head file and starts a new style on it.
    void importHead(const QString& path, const hair::LengthUnit& units);

    //! False until the first newStyle/openStyle/importHead; head() needs one.
    bool hasHead() const { return head_ != nullptr; }
    const hair::Head& head() const { return *head_; }
    std::shared_ptr<const hair::Head> sharedHead() const { return head_; }
    const hair::StyleDocument& document() const { return doc_; }
    const hair::Wisp* wisp(std::uint32_t id) const { return doc_.find_wisp(id); }
    QString filePath() const { return filePath_; }
    //! The document's display name: the file name, or "untitled".
    QString displayName() const;
    bool isDirty() const;
    QUndoStack* undoStack() { return &undo_; }

    // --- generated strands ---
    //! The strands of one wisp (full, or the preview fraction while previewing).
    const hair::HairStrands& strands(std::uint32_t wispId) const;
    std::size_t totalStrandCount() const;
    //! Every wisp's strands in document order in one buffer (hair::append_strands): what
    //! hair::generate_style makes for the document (the same bytes when nothing is previewed),
    //! for the whole-style statistics. A copy: about 12 bytes a point.
    //! \throw hair::InvalidInputException as hair::append_strands (it does not happen for
    //! strands the session generated).
    hair::HairStrands styleStrands() const;
    //! The same into `out` (cleared first; its buffers keep their capacity, so a reused `out`
    //! is a plain copy without fresh pages).
    void styleStrands(hair::HairStrands& out) const;
    //! Strands per cm^2 actually generated for a wisp (0 for an unknown or zero-area wisp).
    double achievedDensity(std::uint32_t wispId) const;
    //! How many times a wisp's strands have been generated since the last reset (new, open,
    //! import count as one): lets tests and the status bar see that an edit regenerated only
    //! what it touched. 0 for an unknown wisp.
    std::uint64_t generationCount(std::uint32_t wispId) const;
    //! StrandCache::strandsStamp: equal stamps of a wisp mean the same strands.
    std::uint64_t strandsStamp(std::uint32_t wispId) const;
    //! Wall time of the last reset's full generation, in milliseconds.
    double lastResetGenerationMs() const { return lastResetGenerationMs_; }
    //! Fraction of strands generated while `previewing` (0, 1]. Default 0.1.
    void setPreviewFraction(double fraction);
    double previewFraction() const { return cache_.previewFraction(); }
    //! The fraction wisps are generated at now: previewFraction() while previewing, else 1.
    double generationFraction() const { return cache_.fraction(); }
    //! While on, wisps are (re)generated at the preview fraction; turning it off regenerates all
    //! touched wisps in full.
    void setPreviewing(bool on);
    bool isPreviewing() const { return cache_.isPreviewing(); }
    //! The memory one wisp's generation may take, in bytes (hair::GenerationOptions::
    //! memory_budget_bytes, for every generation the session makes; a style seed change checks
    //! each wisp, an edit made at the preview fraction is checked as generated in full). An edit
    //! over it is refused with libhair's estimate; 0 is taken as 1. Default: libhair's (4 GiB).
    void setMemoryBudget(std::uint64_t bytes) { cache_.setMemoryBudget(bytes); }
    std::uint64_t memoryBudget() const { return cache_.memoryBudget(); }

    // --- edits (undoable) ---
    std::optional<std::uint32_t> createWisp(std::vector<std::uint32_t> triangles);
    bool setWispTriangles(std::uint32_t id, std::vector<std::uint32_t> triangles);
    bool deleteWisp(std::uint32_t id);
    bool renameWisp(std::uint32_t id, const QString& name);
    bool setWispColour(std::uint32_t id, const std::array<float, 3>& colour);
    bool setWispSeed(std::uint32_t id, std::uint64_t seed);
    bool setParams(std::uint32_t id, const hair::DistributionParams& params);
    bool addControlPoint(std::uint32_t id, const glm::dvec3& position);
    bool insertControlPoint(std::uint32_t id, std::size_t index, const glm::dvec3& position);
    //! `dragging`: consecutive moves of the same point with dragging = true merge into one undo
    //! step (a whole handle drag undoes at once). A move with dragging = false right after such
    //! moves of the same point is the drag's last one: it merges and closes the step, so the
    //! next drag is a step of its own. finishDrag() closes it without moving.
    //! `keepAxis`: the styling arrow of the point to keep where it is (the active one, as the
    //! view drags): the point's frame is carried over the move in the same step
    //! (hair::edit::carry_styling_frame), so its arrows stay continuous from drag to drag rather
    //! than being recomputed from the moved key strand. Without it the frame rotation stays.
    bool moveControlPoint(std::uint32_t id, std::size_t index, const glm::dvec3& position,
                          bool dragging = false,
                          std::optional<hair::StylingAxis> keepAxis = std::nullopt);
    //! A move of control point `index` that moves others with it (proportional editing): every
    //! control point of the key strand goes to `positions` (one per control point, the root
    //! where it is: hair::edit::set_control_point_positions), e.g. hair::edit::proportional_move
    //! of the positions at the drag's start. Named, merged (with moves of the same point) and
    //! carried (`keepAxis`) as moveControlPoint.
    bool moveControlPoints(std::uint32_t id, std::size_t index,
                           const std::vector<glm::dvec3>& positions, bool dragging = false,
                           std::optional<hair::StylingAxis> keepAxis = std::nullopt);
    //! Ends the open drag step, if any (the handle was released without a final move).
    void finishDrag();
    bool deleteControlPoint(std::uint32_t id, std::size_t index);
    //! `dragging`: as moveControlPoint, consecutive turns of the same point's frame with
    //! dragging = true merge into one undo step (a whole arrow drag undoes at once); finishDrag()
    //! or a turn with dragging = false closes it.
    bool rotateStylingFrame(std::uint32_t id, std::size_t index, hair::StylingAxis about,
                            double angle, bool dragging = false);
    bool pasteKeyStrand(std::uint32_t sourceId, std::uint32_t targetId);
    bool mirrorKeyStrand(std::uint32_t sourceId, std::uint32_t targetId);
    //! A new wisp mirroring `sourceId`; `linked`: linked to it as its mirror twin (live
    //! symmetry; refused when the source already has a twin).
    std::optional<std::uint32_t> mirrorWisp(std::uint32_t sourceId, bool linked = false);
    // Live symmetry: while the document's live_symmetry is on, every edit of a linked wisp is
    // followed by its twin in the same undo step (hair::edit::propagate_symmetry in apply_).
    //! Removes the link of wisp `id` and its twin; both wisps stay.
    bool unlinkMirrorTwin(std::uint32_t id);
    //! Turns live symmetry on or off for the style (undoable; the links stay either way).
    //! Emits liveSymmetryChanged.
    bool setLiveSymmetry(bool on);
    bool liveSymmetry() const { return doc_.live_symmetry; }
    //! One step of a brush stroke (hair::edit::brush_step's result): each listed key strand's
    //! control points go to `positions` (root first, where it is). Named after the brush ("Comb",
    //! "Length", "Smooth"). `dragging`: consecutive steps with dragging = true merge into one undo
    //! step, the stroke, until finishDrag(). Where both twins of a linked pair are listed while
    //! live symmetry is on, the one moved more leads and the other follows it as its mirror
    //! (kept brushHeadMargin() outside the head, like the brushed points).
    //! How far outside the head brushed control points (and their twins') are kept, in head
    //! units: the style's head collision margin while it is on, else
    //! hair::edit::brush_head_margin_cm (the brushes never take a key strand into the head).
    double brushHeadMargin() const;
    bool brushKeyStrands(hair::edit::BrushKind kind,
                         const std::map<std::uint32_t, std::vector<glm::dvec3>>& positions,
                         bool dragging = false);
    //! Defaults apply to wisps created later; nothing is regenerated. Emits defaultsChanged.
    bool setDefaults(const hair::StyleDefaults& defaults);
    //! The style seed feeds every wisp's random streams: every wisp is regenerated, the wisps
    //! in parallel through the long-work runner (strandsChanged for each), then defaultsChanged.
    //! A cancel there refuses the change (false, nothing pushed); undo and redo of the change
    //! regenerate the same way, without a cancel.
    bool setStyleSeed(std::uint64_t seed);
    //! Keeping hair out of the head on or off, and its margin (cm): one undo step; every wisp's
    //! strands are made again, and key strands inside are moved out when it is turned on.
    bool setHeadCollision(const hair::HeadCollision& collision);
    //! Fill Scalp (issue 13, hair/style/scalp_fill.h): `wisps` (hair::fill_wisps of this
    //! document) replace every wisp (`replaceAll`) or are added to them, as ONE undo step
    //! "Fill Scalp". Their strands are generated first, in parallel through the long-work runner
    //! (a cancel there refuses the fill: false, nothing changes). Wisps whose ids clash with
    //! wisps that stay, or triangles that are not on the scalp, are refused likewise.
    bool fillScalp(std::vector<hair::Wisp> wisps, bool replaceAll);
    //! Tools > Fit Wisps to Reference... (issue 14, hair/fit/style_fit.h): the wisps, seed,
    //! defaults and head collision of `fitted` (a hair::fit_style document on this head) replace
    //! the document's, as ONE undo step "Fit Wisps to Reference"; the name, file and live symmetry
    //! stay. Key strands inside the head are moved out first when collision is on, then every
    //! strand is generated, in parallel through the long-work runner (a cancel there refuses the
    //! fit: false, nothing changes). A document that does not fit the head is refused likewise.
    bool applyFit(const hair::StyleDocument& fitted);

    // --- view state (not in the document, not undoable) ---
    void setWispVisible(std::uint32_t id, bool visible);
    bool isWispVisible(std::uint32_t id) const;

signals:
    //! Everything changed (new, open, import): views rebuild.
    void documentReset();
    void wispAdded(std::uint32_t id);
    void wispRemoved(std::uint32_t id);
    //! The wisp's document data changed, and its strands with it where they depend on what
    //! changed (name, colour and frame rotations leave the strands as they are; a colour change
    //! updates the colour of the strands' wisp range).
    void wispChanged(std::uint32_t id);
    //! Only the strands changed (preview on/off).
    void strandsChanged(std::uint32_t id);
    void wispVisibilityChanged(std::uint32_t id, bool visible);
    void defaultsChanged();
    //! The document's live symmetry setting changed (an edit, its undo or redo).
    void liveSymmetryChanged(bool on);
    void dirtyChanged(bool dirty);
    void filePathChanged(const QString& path);
    //! An edit or a load was refused; `message` is for the user, in plain words.
    void errorOccurred(const QString& message);

private:
    friend class DocumentEditCommand;
    //! The control point a move (or a frame turn) concerns, for merging drags.
    struct MoveKey
    {
        std::uint32_t wispId{0};
        std::size_t index{0};
        bool dragging{false};
        bool turn{false};  //!< a turn of the styling frame rather than a move of the point
        bool brush{false}; //!< a brush stroke (wispId and index unused)
    };
    using StrandsById = StrandCache::StrandsById;
    //! Applies `edit` to a copy of the document and generates the strands of the wisps that
    //! changes (those in `prepared` are taken as they are); when all of it succeeds, pushes an
    //! undo command named `name` holding what changed (DocumentDelta) and those strands, whose
    //! first redo adopts them and emits the signals. Any failure (std::exception) emits
    //! errorOccurred and changes nothing.
    template <class Edit>
    bool apply_(const QString& name, Edit&& edit, const std::optional<MoveKey>& move = {},
                StrandsById prepared = {});
    //! hair::edit::keep_key_strand_outside for each wisp of `after` whose key strand differs from
    //! the document's (all of them when the setting was just turned on or its margin changed).
    void keepKeyStrandsOutside_(hair::StyleDocument& after) const;
    //! The merge id a move gets (a drag's own id, or -1), updating the open drag on success.
    int moveMergeId_(const MoveKey& move, std::optional<MoveKey>& openAfter,
                     int& serialAfter) const;
    //! Applies step `name`'s delta forward (redo) or backward (undo), regenerates and announces
    //! its wisps. `prepared` is given on a command's first redo (the push): its strands are
    //! adopted, the others generated; a wisp whose generation fails is left without strands and
    //! reported. Never throws: false when the new document could not be built (the session is
    //! then unchanged).
    bool applyDelta_(const QString& name, const DocumentDelta& delta, bool forward,
                     StrandsById* prepared) noexcept;
    //! The wisps of `next` (the document once `delta` is applied in that direction) whose strands
    //! the change alters: every wisp for a seed change.
    static std::vector<std::uint32_t> wispsToGenerate_(const DocumentDelta& delta, bool forward,
                                                       const hair::StyleDocument& next);
    //! Regenerates wisp `id` of the document in place (StrandCache::regenerate), reporting a
    //! failure (the wisp is then left without strands).
    void regenerate_(std::uint32_t id);
    //! StrandCache::generateEveryWisp on the session's head, through the long-work runner.
    //! \throw hair::GenerationCancelled only when `cancellable` and the user cancelled.
    StrandsById generateEveryWisp_(const hair::StyleDocument& doc, bool cancellable);
    //! errorOccurred, never throwing (a slot that throws is ignored).
    void report_(const QString& message) noexcept;
    //! An undo or redo whose document could not be built: the history no longer matches the
    //! document, so it is cleared from the event loop (not inside QUndoStack's own call) and the
    //! document marked modified.
    void loseHistory_() noexcept;
    //! Makes head/doc/strands the session's state, clears history and view state, announces.
    void reset_(std::shared_ptr<hair::Head> head, hair::StyleDocument doc,
                std::map<std::uint32_t, hair::HairStrands> strands, const QString& path,
                double generationMs);

    std::shared_ptr<hair::Head> head_;
    hair::StyleDocument doc_;
    QUndoStack undo_;
    QString filePath_;
    StrandCache cache_;
    std::set<std::uint32_t> hidden_;
    double lastResetGenerationMs_{0.0};
    //! The control point of the drag whose moves still merge, and that drag's merge id.
    std::optional<MoveKey> openDrag_;
    int dragSerial_{0};
    bool pushing_{false};
    LongWorkRunner runner_;
    int busy_{0};             //!< applyDelta_ calls under way (a runner may spin the event loop)
    bool historyLost_{false}; //!< the history is being cleared (loseHistory_)
};
