#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <vector>

#include <QObject>
#include <QString>
#include <QUndoStack>

#include <glm/vec3.hpp>

#include "libhair/hair_strands.h"
#include "libhair/head.h"
#include "libhair/style_document.h"
#include "libhair/styling_frame.h"

//! The open hairstyle: head, document, undo history and the generated strands of every wisp.
//! The application's single source of truth; views listen to its signals. Every edit goes through
//! hair::edit (libhair) inside a QUndoCommand named as the Edit menu shows it; an edit that
//! libhair refuses changes nothing, pushes nothing, emits errorOccurred and returns false.
//! Strands are regenerated only for the wisps an edit touches.
class StyleSession : public QObject
{
    Q_OBJECT

public:
    explicit StyleSession(QObject* parent = nullptr);
    ~StyleSession() override;

    // --- documents (throw hair::HairError with a message naming the file on failure; the session
    //     is unchanged then) ---
    //! A new, empty style on `head`.
    void newStyle(std::shared_ptr<hair::Head> head);
    //! Opens a style; its head is `headPath` if given, else the head the style names.
    void openStyle(const QString& path, const QString& headPath = {});
    //! Saves to `path` (and makes it the current file); clears the dirty state.
    void saveStyle(const QString& path);
    //! Loads a head file and starts a new style on it.
    void importHead(const QString& path, const hair::LengthUnit& units);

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
    //! Fraction of strands generated while `previewing` (0, 1]. Default 0.1.
    void setPreviewFraction(double fraction);
    double previewFraction() const { return previewFraction_; }
    //! While on, wisps are (re)generated at the preview fraction; turning it off regenerates all
    //! touched wisps in full.
    void setPreviewing(bool on);
    bool isPreviewing() const { return previewing_; }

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
    //! step (a whole handle drag undoes at once).
    bool moveControlPoint(std::uint32_t id, std::size_t index, const glm::dvec3& position,
                          bool dragging = false);
    bool deleteControlPoint(std::uint32_t id, std::size_t index);
    bool rotateStylingFrame(std::uint32_t id, std::size_t index, hair::StylingAxis about, double angle);
    bool pasteKeyStrand(std::uint32_t sourceId, std::uint32_t targetId);
    bool mirrorKeyStrand(std::uint32_t sourceId, std::uint32_t targetId);
    std::optional<std::uint32_t> mirrorWisp(std::uint32_t sourceId);
    bool setDefaults(const hair::StyleDefaults& defaults);
    bool setStyleSeed(std::uint64_t seed);

    // --- view state (not in the document, not undoable) ---
    void setWispVisible(std::uint32_t id, bool visible);
    bool isWispVisible(std::uint32_t id) const;

signals:
    //! Everything changed (new, open, import): views rebuild.
    void documentReset();
    void wispAdded(std::uint32_t id);
    void wispRemoved(std::uint32_t id);
    //! The wisp's document data and its strands changed.
    void wispChanged(std::uint32_t id);
    //! Only the strands changed (preview on/off).
    void strandsChanged(std::uint32_t id);
    void wispVisibilityChanged(std::uint32_t id, bool visible);
    void defaultsChanged();
    void dirtyChanged(bool dirty);
    void filePathChanged(const QString& path);
    //! An edit or a load was refused; `message` is for the user, in plain words.
    void errorOccurred(const QString& message);

private:
    friend class DocumentEditCommand;
    //! Applies `edit` to a copy of the document; on success pushes an undo command named `name`
    //! covering the wisps whose data changed, regenerates them and emits the signals.
    template <class Edit> bool apply_(const QString& name, Edit&& edit, int mergeId = -1);
    //! Swaps in `doc` and regenerates/announces the wisps in `touched` (used by undo/redo).
    void replaceDocument_(hair::StyleDocument doc, const std::set<std::uint32_t>& touched);
    void regenerate_(std::uint32_t id);
    void resetAll_();

    std::shared_ptr<hair::Head> head_;
    hair::StyleDocument doc_;
    QUndoStack undo_;
    QString filePath_;
    std::map<std::uint32_t, hair::HairStrands> strands_;
    std::set<std::uint32_t> hidden_;
    double previewFraction_{0.1};
    bool previewing_{false};
};
