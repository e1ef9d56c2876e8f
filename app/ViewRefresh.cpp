#include "ViewRefresh.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include <QTimer>

#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkDataSet.h>
#include <vtkMapper.h>
#include <vtkProp.h>
#include <vtkPropCollection.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include "HairScene.h"

namespace {

//! Each view prop's visibility, to put back after a frame that drew only some of them.
class VisibilityKeeper
{
public:
    explicit VisibilityKeeper(vtkRenderer* renderer)
    {
        vtkPropCollection* props = renderer->GetViewProps();
        props->InitTraversal();
        while (vtkProp* p = props->GetNextProp())
            saved_.emplace_back(p, p->GetVisibility());
    }
    ~VisibilityKeeper()
    {
        for (const auto& [prop, visible] : saved_)
            prop->SetVisibility(visible);
    }
    VisibilityKeeper(const VisibilityKeeper&) = delete;
    VisibilityKeeper& operator=(const VisibilityKeeper&) = delete;

    void hideAll()
    {
        for (const auto& [prop, visible] : saved_)
            prop->SetVisibility(false);
    }

private:
    std::vector<std::pair<vtkProp*, vtkTypeBool>> saved_;
};

} // namespace

ViewRefresh::ViewRefresh(vtkRenderWindow* window, vtkRenderer* renderer, HairScene* scene,
                         QObject* parent)
    : QObject(parent), window_(window), renderer_(renderer), scene_(scene), next_(new QTimer(this))
{
    startObserver_ = vtkSmartPointer<vtkCallbackCommand>::New();
    startObserver_->SetCallback(&ViewRefresh::onFrameStart_);
    startObserver_->SetClientData(this);
    endObserver_ = vtkSmartPointer<vtkCallbackCommand>::New();
    endObserver_->SetCallback(&ViewRefresh::onFrameEnd_);
    endObserver_->SetClientData(this);
    window_->AddObserver(vtkCommand::StartEvent, startObserver_);
    window_->AddObserver(vtkCommand::EndEvent, endObserver_);

    // One millisecond, not zero: the input that arrived during a frame is handled before the
    // next group is drawn.
    next_->setSingleShot(true);
    next_->setInterval(1);
    connect(next_, &QTimer::timeout, this, &ViewRefresh::drawNextGroup_);
}

ViewRefresh::~ViewRefresh()
{
    window_->RemoveObserver(startObserver_);
    window_->RemoveObserver(endObserver_);
}

void ViewRefresh::setInteracting(bool on)
{
    if (on == interacting_)
        return;
    interacting_ = on;
    if (on)
    {
        pending_.clear();
        next_->stop();
    }
    lastInteractiveMs_ = -1.0; // the first frame of an interaction follows no other
    scene_->setInteracting(on);
    if (!on)
        requestFrame();
}

void ViewRefresh::requestFrame()
{
    // At rest the frame itself starts the refinement (onFrameStart_), whoever asks for it.
    ownFrame_ = true;
    window_->Render();
    ownFrame_ = false;
}

void ViewRefresh::beginRefinement_()
{
    // A frame in the middle of a refinement of the same hair (a dock, a progress report, the
    // handle's hover): it draws what the refinement has drawn so far, and the refinement goes on
    // with the groups left, instead of starting again (which, with frames coming faster than
    // the groups, would never finish).
    if (!pending_.empty() && refinedVersion_ == scene_->hairVersion())
    {
        for (const auto& group : pending_)
            for (vtkActor* a : group)
                a->SetVisibility(false);
        hiddenForFrame_ = true;
        return;
    }
    refinedVersion_ = scene_->hairVersion();
    pending_.clear();
    next_->stop();
    // Groups of a size of their own, from the group frames' times: a frame that draws a group
    // draws nothing else, so it fits more points in the same time than an interactive one.
    const auto groups = scene_->fullDetailGroups(groupBudget_);
    refineClock_.start();
    if (groups.size() <= 1)
    {
        completeAtFrameEnd_ = true;
        return;
    }
    // This frame: everything but the later groups, shown again when it ends.
    for (std::size_t g = 1; g < groups.size(); ++g)
    {
        std::vector<vtkSmartPointer<vtkActor>> group;
        for (vtkActor* a : groups[g])
        {
            a->SetVisibility(false);
            group.emplace_back(a);
        }
        pending_.push_back(std::move(group));
    }
    hiddenForFrame_ = true;
}

void ViewRefresh::drawNextGroup_()
{
    if (interacting_ || pending_.empty())
        return;
    const std::vector<vtkSmartPointer<vtkActor>> group = std::move(pending_.front());
    pending_.erase(pending_.begin());
    {
        VisibilityKeeper keep(renderer_);
        keep.hideAll();
        groupPoints_ = 0;
        std::vector<vtkActor*> actors;
        for (vtkActor* a : group)
            actors.push_back(a);
        scene_->buildHair(actors);
        for (vtkActor* a : group)
            if (renderer_->HasViewProp(a))
            {
                a->SetVisibility(true);
                groupPoints_ +=
                    static_cast<std::size_t>(a->GetMapper()->GetInput()->GetNumberOfPoints());
            }
        // Over the previous frames: their colours and depths are kept (the renderer still
        // "clears", which clears nothing then but turns the depth test on), so this group is
        // hidden where they are in front of it.
        drawingGroup_ = true;
        renderer_->PreserveColorBufferOn();
        renderer_->PreserveDepthBufferOn();
        window_->Render();
        renderer_->PreserveColorBufferOff();
        renderer_->PreserveDepthBufferOff();
        drawingGroup_ = false;
    }
    if (pending_.empty())
        emit fullDetailDrawn(static_cast<double>(refineClock_.nsecsElapsed()) / 1e6);
    else
        next_->start();
}

void ViewRefresh::finish()
{
    const bool wasRefining = !pending_.empty();
    pending_.clear();
    next_->stop();
    wholeFrame_ = true;
    window_->Render();
    wholeFrame_ = false;
    if (wasRefining)
        emit fullDetailDrawn(static_cast<double>(refineClock_.nsecsElapsed()) / 1e6);
}

void ViewRefresh::onFrameStart_(vtkObject*, unsigned long, void* self, void*)
{
    auto* refresh = static_cast<ViewRefresh*>(self);
    if (!refresh->drawingGroup_)
    {
        // Any frame at rest (ours, a widget's, a Qt repaint's) draws the first group of the
        // full detail with everything else, and leaves the other groups to the next frames.
        if (!refresh->interacting_ && !refresh->wholeFrame_)
            refresh->beginRefinement_();
        // Then what this frame shows is built (the later groups' hair waits for their frames).
        refresh->scene_->prepareFrame();
    }
    // The time between two interactive frames less the first one's drawing: what the rest of
    // a frame costs (Qt's paint, the event), when the frames follow each other (a drag).
    if (refresh->interacting_ && !refresh->drawingGroup_)
    {
        if (refresh->lastInteractiveMs_ >= 0.0 && refresh->sinceInteractiveFrame_.isValid())
        {
            const double interval =
                static_cast<double>(refresh->sinceInteractiveFrame_.nsecsElapsed()) / 1e6;
            if (interval < 4.0 * targetFrameMs)
                refresh->overheadMs_ = 0.8 * refresh->overheadMs_ +
                                       0.2 * std::max(0.0, interval - refresh->lastInteractiveMs_);
        }
        refresh->sinceInteractiveFrame_.start();
    }
    refresh->frameClock_.start();
}

void ViewRefresh::onFrameEnd_(vtkObject*, unsigned long, void* self, void*)
{
    auto* refresh = static_cast<ViewRefresh*>(self);
    // The time of the frame's GL work, not of queueing it.
    refresh->window_->WaitForCompletion();
    refresh->lastFrameMs_ = static_cast<double>(refresh->frameClock_.nsecsElapsed()) / 1e6;
    ++refresh->frames_;
    refresh->longestFrameMs_ = std::max(refresh->longestFrameMs_, refresh->lastFrameMs_);
    static const bool trace = std::getenv("HAIR_VIEW_TRACE") != nullptr;
    if (trace)
        std::fprintf(stderr, "frame %zu: %.1f ms%s%s%s, %zu hair points\n", refresh->frames_,
                     refresh->lastFrameMs_, refresh->drawingGroup_ ? " (group)" : "",
                     refresh->ownFrame_ ? " (requested)" : "",
                     refresh->interacting_ ? " (interactive)" : "",
                     refresh->drawingGroup_ ? 0 : refresh->scene_->drawnHairPoints());
    if (refresh->hiddenForFrame_)
    {
        refresh->hiddenForFrame_ = false;
        for (const auto& group : refresh->pending_)
            for (vtkActor* a : group)
                a->SetVisibility(true);
        refresh->next_->start();
    }
    if (refresh->completeAtFrameEnd_)
    {
        refresh->completeAtFrameEnd_ = false;
        // A Qt signal from inside VTK's render: queued, so receivers may render again.
        QMetaObject::invokeMethod(
            refresh,
            [refresh, ms = static_cast<double>(refresh->refineClock_.nsecsElapsed()) / 1e6] {
                emit refresh->fullDetailDrawn(ms);
            },
            Qt::QueuedConnection);
    }
    if (refresh->drawingGroup_)
    {
        // From the rate the group was drawn at (groups differ in size, the last one is often
        // small), halfway towards what fits the target, at most 4 times more a frame.
        if (!refresh->fixedBudget_ && refresh->groupPoints_ > 0 && refresh->lastFrameMs_ > 0.0)
        {
            const double fits =
                static_cast<double>(refresh->groupPoints_) / refresh->lastFrameMs_ * targetFrameMs;
            const double old = static_cast<double>(refresh->groupBudget_);
            refresh->groupBudget_ = static_cast<std::size_t>(
                std::clamp(0.5 * (old + fits),
                           static_cast<double>(HairScene::minimumInteractivePoints), 4.0 * old));
        }
        return;
    }
    refresh->lastFramePoints_ = refresh->scene_->drawnHairPoints();
    if (refresh->interacting_)
        refresh->lastInteractiveMs_ = refresh->lastFrameMs_;
    if (refresh->interacting_ && !refresh->fixedBudget_ && refresh->lastFramePoints_ > 0)
        refresh->scene_->setInteractivePointBudget(
            nextBudget(refresh->scene_->interactivePointBudget(), refresh->lastFrameMs_,
                       std::max(0.25 * targetFrameMs, targetFrameMs - refresh->overheadMs_)));
}

void ViewRefresh::setFixedBudget(std::size_t points)
{
    fixedBudget_ = true;
    scene_->setInteractivePointBudget(points);
    groupBudget_ = std::max(points, HairScene::minimumInteractivePoints);
}

std::size_t ViewRefresh::nextBudget(std::size_t budget, double ms, double targetMs)
{
    if (!(ms > 0.0) || (ms <= 1.05 * targetMs && ms >= 0.7 * targetMs))
        return budget;
    const double scale = std::clamp(targetMs / ms, 0.5, 1.5);
    return static_cast<std::size_t>(std::min(static_cast<double>(budget) * scale, 50.0e6));
}
