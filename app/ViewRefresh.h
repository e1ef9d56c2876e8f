#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <QElapsedTimer>
#include <QObject>

#include <vtkActor.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

class HairScene;
class QTimer;
class vtkCallbackCommand;
class vtkObject;

//! How the 3D view's frames are drawn, so that the window keeps up with the hand on any graphics
//! (Mesa's software OpenGL included): while the camera or a handle moves, every frame is drawn at
//! the scene's interactive level of detail, whose point budget follows the measured frame time
//! towards targetFrameMs; at rest the full detail is drawn over several frames, a group of wisps
//! each (the first frame clears and draws everything else; the next ones draw only their group
//! over it, with the depth buffer kept), so no frame holds the window for much longer than an
//! interactive one and input is handled between them. An interaction cancels what is left.
//!
//! Any frame that starts while a refinement is under way (a Qt repaint, say) draws the whole
//! scene in full: the groups are shown only for the frame that draws them. Groups have a point
//! budget of their own, adapted from the group frames' times towards the same target.
class ViewRefresh : public QObject
{
    Q_OBJECT

public:
    //! The frame time the interactive level of detail aims at: 25 frames/s, so that the view
    //! holds 20 frames/s with some margin.
    static constexpr double targetFrameMs = 40.0;

    ViewRefresh(vtkRenderWindow* window, vtkRenderer* renderer, HairScene* scene,
                QObject* parent = nullptr);
    ~ViewRefresh() override;

    //! The camera or a handle starts (on) or stops (off) moving. Off starts the full detail.
    void setInteracting(bool on);
    bool isInteracting() const { return interacting_; }
    //! Something changed: one interactive frame now, or at rest the full detail from its first
    //! frame (which is drawn now).
    void requestFrame();
    //! Draws whatever the refinement has left in one frame now (screenshots, tests).
    void finish();
    //! Whether full-detail frames are still to be drawn.
    bool isRefining() const { return !pending_.empty(); }
    //! Full-detail groups still to be drawn.
    std::size_t pendingGroups() const { return pending_.size(); }

    //! The budget after a frame of `ms` drawn with `budget`: scaled by the target over the frame
    //! time, by a factor within [0.5, 1.5]; unchanged while the frame time is within
    //! [0.7, 1.05] x the target (so the level is not rebuilt for noise).
    static std::size_t nextBudget(std::size_t budget, double ms, double targetMs = targetFrameMs);
    //! What a frame takes besides VTK's drawing (Qt's paint of the window, the event): measured
    //! between consecutive interactive frames, a running mean; the drawing aims at the target
    //! less this.
    double overheadMs() const { return overheadMs_; }
    //! Pins the interactive point budget at `points` (no adaptation): benchmarks compare with
    //! drawing everything (a budget above the points drawn) this way.
    void setFixedBudget(std::size_t points);

    //! The last frame's time (ms, GL work finished), and the hair points it drew.
    double lastFrameMs() const { return lastFrameMs_; }
    std::size_t lastFramePoints() const { return lastFramePoints_; }
    //! The longest frame since resetLongestFrame() (ms): what held the window longest.
    double longestFrameMs() const { return longestFrameMs_; }
    void resetLongestFrame() { longestFrameMs_ = 0.0; }
    //! Frames drawn since construction (every kind).
    std::size_t framesDrawn() const { return frames_; }

signals:
    //! The last group of the full detail is on screen (after an interaction, an edit or a new
    //! document); `ms` since the refinement started.
    void fullDetailDrawn(double ms);

private:
    static void onFrameStart_(vtkObject*, unsigned long, void* self, void*);
    static void onFrameEnd_(vtkObject*, unsigned long, void* self, void*);
    void drawNextGroup_();
    //! At the start of a frame at rest: the groups of the full detail; all but the first are
    //! hidden for this frame and drawn by the next ones.
    void beginRefinement_();

    vtkSmartPointer<vtkRenderWindow> window_;
    vtkSmartPointer<vtkRenderer> renderer_;
    HairScene* scene_;
    vtkSmartPointer<vtkCallbackCommand> startObserver_, endObserver_;
    QTimer* next_;
    QElapsedTimer frameClock_, refineClock_;
    std::vector<std::vector<vtkSmartPointer<vtkActor>>> pending_;
    bool interacting_{false};
    bool drawingGroup_{false};
    bool fixedBudget_{false};
    bool wholeFrame_{false};
    bool ownFrame_{
        false}; //!< a frame requestFrame() asked for (HAIR_VIEW_TRACE says so)         //!< finish(): everything in this frame
    bool hiddenForFrame_{false};     //!< the pending groups are hidden until this frame ends
    bool completeAtFrameEnd_{false}; //!< this frame draws all of the full detail
    std::size_t groupBudget_{60000}; //!< points a full-detail group may draw
    std::size_t groupPoints_{0};     //!< points of the group being drawn
    double lastFrameMs_{0.0};
    double longestFrameMs_{0.0};
    double overheadMs_{0.0};
    std::uint64_t refinedVersion_{0};     //!< the scene's hair version the refinement draws
    QElapsedTimer sinceInteractiveFrame_; //!< from the start of the last interactive frame
    double lastInteractiveMs_{-1.0};      //!< that frame's drawing time
    std::size_t lastFramePoints_{0};
    std::size_t frames_{0};
};
