#include "HairView.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <set>

#include <QImage>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QKeyEvent>
#include <QTimer>
#include <QVBoxLayout>
#include <QVTKOpenGLNativeWidget.h>

#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellPicker.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkHandleWidget.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkPointHandleRepresentation3D.h>
#include <vtkPointPicker.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>

#include "StyleSession.h"
#include "ViewRefresh.h"
#include "hair/style/style_editing.h"
#include "vtkHairAxisPointPlacer.h"
#include "vtkHairConversions.h"
#include "vtkHairDepthOffset.h"
#include "vtkHairScalpPicker.h"
#include "vtkHairStylingAxes.h"

namespace {

//! One key press, or one Shift-snapped step of an arrow drag, turns the red arrow this much.
constexpr double kTurnStep = 15.0 * M_PI / 180.0;

QString axisName(hair::StylingAxis axis)
{
    switch (axis)
    {
    case hair::StylingAxis::Tangent:
        return HairView::tr("tangent");
    case hair::StylingAxis::Normal:
        return HairView::tr("scalp normal");
    case hair::StylingAxis::Cross:
        return HairView::tr("cross-product");
    }
    return {};
}

} // namespace

HairView::HairView(StyleSession* session, QWidget* parent)
    : QWidget(parent), session_(session), vtkWidget_(new QVTKOpenGLNativeWidget(this))
{
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(vtkWidget_);
    vtkWidget_->installEventFilter(this); // Tab: eventFilter

    window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
    // VTK draws with 8 samples a pixel by default: on software OpenGL that is five times the
    // cost of a frame (the head alone: 200 ms instead of 40 on this project's machines).
    if (isSoftwareOpenGL())
        window_->SetMultiSamples(0);
    vtkWidget_->setRenderWindow(window_);
    renderer_ = vtkSmartPointer<vtkRenderer>::New();
    renderer_->SetBackground(0.20, 0.22, 0.25);
    renderer_->SetBackground2(0.45, 0.47, 0.50);
    renderer_->GradientBackgroundOn();
    window_->AddRenderer(renderer_);

    vtkRenderWindowInteractor* interactor = window_->GetInteractor();
    auto style = vtkSmartPointer<vtkInteractorStyleTrackballCamera>::New();
    interactor->SetInteractorStyle(style);

    scalpPicker_ = vtkSmartPointer<vtkHairScalpPicker>::New();
    scalpPicker_->SetRenderer(renderer_);
    keyPicker_ = vtkSmartPointer<vtkPointPicker>::New();
    keyPicker_->SetTolerance(0.008);
    keyPicker_->PickFromListOn();
    keyLinePicker_ = vtkSmartPointer<vtkCellPicker>::New();
    keyLinePicker_->SetTolerance(0.005);
    keyLinePicker_->PickFromListOn();
    axes_ = vtkSmartPointer<vtkHairStylingAxes>::New();
    axes_->SetRenderer(renderer_);
    axes_->SetVisibility(false);
    // The arrows and the selected point are drawn over everything, the hair included (a depth
    // offset, not a second layer: the full detail drawn over several frames needs one depth
    // buffer that lasts from frame to frame).
    for (auto axis :
         {hair::StylingAxis::Tangent, hair::StylingAxis::Normal, hair::StylingAxis::Cross})
        hairvtk::DrawInFrontOfAll(axes_->GetArrowActor(axis));

    placer_ = vtkSmartPointer<vtkHairAxisPointPlacer>::New();
    handleRep_ = vtkSmartPointer<vtkPointHandleRepresentation3D>::New();
    handleRep_->SetPointPlacer(placer_);
    handleRep_->SetHandleSize(14);
    handleRep_->AllOff();
    handleRep_->GetProperty()->SetColor(1.0, 0.2, 0.2);
    handleRep_->GetSelectedProperty()->SetColor(1.0, 0.6, 0.2);
    handle_ = vtkSmartPointer<vtkHandleWidget>::New();
    handle_->SetInteractor(interactor);
    handle_->SetRepresentation(handleRep_);
    // Shift held at the press would otherwise hold the handle to a world axis of VTK's own,
    // bypassing the placer and leaving the active arrow.
    handle_->EnableAxisConstraintOff();
    handle_->EnabledOff();

    selectedPointData_ = vtkSmartPointer<vtkPolyData>::New();
    selectedPointActor_ = HairScene::makeActor(selectedPointData_);
    selectedPointActor_->GetProperty()->SetColor(1.0, 0.85, 0.1);
    selectedPointActor_->GetProperty()->SetPointSize(12);
    selectedPointActor_->PickableOff();
    hairvtk::DrawInFrontOfAll(selectedPointActor_);
    renderer_->AddActor(selectedPointActor_);

    // After the view's own actors, as before the split: the drawing order stays.
    scene_ = std::make_unique<HairScene>(session_, renderer_);
    refresh_ = new ViewRefresh(window_, renderer_, scene_.get(), this);

    // The mouse: below the handle widget (priority 0.5), above the camera style (0).
    auto observe = [&](unsigned long event, void (*fn)(vtkObject*, unsigned long, void*, void*),
                       vtkObject* subject, float priority) {
        auto cb = vtkSmartPointer<vtkCallbackCommand>::New();
        cb->SetCallback(fn);
        cb->SetClientData(this);
        subject->AddObserver(event, cb, priority);
        callbacks_.push_back(cb);
    };
    observe(vtkCommand::LeftButtonPressEvent, &HairView::onLeftPress_, interactor, 0.3f);
    observe(vtkCommand::MouseMoveEvent, &HairView::onMouseMove_, interactor, 0.3f);
    observe(vtkCommand::LeftButtonReleaseEvent, &HairView::onLeftRelease_, interactor, 0.3f);
    observe(vtkCommand::KeyPressEvent, &HairView::onKeyPress_, interactor, 0.3f);
    observe(vtkCommand::StartInteractionEvent, &HairView::onHandleStart_, handle_, 0.0f);
    observe(vtkCommand::InteractionEvent, &HairView::onHandleInteraction_, handle_, 0.0f);
    observe(vtkCommand::EndInteractionEvent, &HairView::onHandleEnd_, handle_, 0.0f);
    // Camera drags and wheel zooms: the reference hair's interactive level of detail.
    observe(vtkCommand::StartInteractionEvent, &HairView::onCameraInteraction_, style, 0.0f);
    observe(vtkCommand::EndInteractionEvent, &HairView::onCameraInteraction_, style, 0.0f);
    observe(vtkCommand::MouseWheelForwardEvent, &HairView::onCameraInteraction_, interactor, 0.0f);
    observe(vtkCommand::MouseWheelBackwardEvent, &HairView::onCameraInteraction_, interactor, 0.0f);

    wheelTimer_ = new QTimer(this);
    wheelTimer_->setSingleShot(true);
    wheelTimer_->setInterval(250);
    connect(wheelTimer_, &QTimer::timeout, this, [this] { setInteracting(false); });

    connect(session_, &StyleSession::documentReset, this, [this] { rebuildAll_(); });
    // The session's changes draw one frame once the event that made them is handled: a new seed
    // changes every wisp's strands (394 signals on the demo style), and one frame each would
    // hold the window for as many frames.
    frameTimer_ = new QTimer(this);
    frameTimer_->setSingleShot(true);
    frameTimer_->setInterval(0);
    connect(frameTimer_, &QTimer::timeout, this, [this] { render(); });
    connect(session_, &StyleSession::wispAdded, this, [this](std::uint32_t id) {
        updateWisp_(id);
        requestRender_();
    });
    connect(session_, &StyleSession::wispChanged, this, [this](std::uint32_t id) {
        updateWisp_(id);
        requestRender_();
    });
    connect(session_, &StyleSession::strandsChanged, this, [this](std::uint32_t id) {
        scene_->updateHair(id);
        requestRender_();
    });
    connect(session_, &StyleSession::wispRemoved, this, [this](std::uint32_t id) {
        removeWisp_(id);
        requestRender_();
    });
    connect(session_, &StyleSession::wispVisibilityChanged, this, [this](std::uint32_t id, bool) {
        updateWisp_(id);
        requestRender_();
    });
    rebuildAll_();
}

bool HairView::isSoftwareOpenGL()
{
    static const bool software = [] {
        QOffscreenSurface surface;
        surface.create();
        QOpenGLContext context;
        if (!context.create() || !context.makeCurrent(&surface))
            return false;
        const auto* renderer =
            reinterpret_cast<const char*>(context.functions()->glGetString(GL_RENDERER));
        const QString name = renderer ? QString::fromLatin1(renderer) : QString();
        context.doneCurrent();
        return name.contains("llvmpipe", Qt::CaseInsensitive) ||
               name.contains("softpipe", Qt::CaseInsensitive) ||
               name.contains("swrast", Qt::CaseInsensitive);
    }();
    return software;
}

HairView::~HairView()
{
    handle_->EnabledOff();
    // Before the render window and the scene go (a child QObject would outlive both).
    delete refresh_;
    refresh_ = nullptr;
}

void HairView::rebuildAll_()
{
    selection_.clear();
    selectedWisp_.reset();
    selectedPoint_.reset();
    scene_->rebuild();
    scalpPicker_->SetHead(&session_->head());
    scalpPicker_->SetHeadActor(scene_->headActor());
    updateAxesAndHandle_();
    placeDefaultCamera_();
    emit selectionChanged();
    emit wispSelected(selectedWisp_);
    emitHint_();
    render();
}

void HairView::updateWisp_(std::uint32_t id)
{
    scene_->updateWisp(id);
    if (selectedWisp_ && *selectedWisp_ == id)
    {
        const hair::Wisp* w = session_->wisp(id);
        if (selectedPoint_ && (!w || *selectedPoint_ >= w->control_points.size()))
            selectedPoint_.reset();
        updateAxesAndHandle_();
    }
}

void HairView::removeWisp_(std::uint32_t id)
{
    scene_->removeWisp(id);
    if (selectedWisp_ && *selectedWisp_ == id)
        selectWisp(std::nullopt);
}

void HairView::updateAxesAndHandle_()
{
    const hair::Wisp* w = selectedWisp_ ? session_->wisp(*selectedWisp_) : nullptr;
    if (!w || !selectedPoint_ || *selectedPoint_ >= w->control_points.size() ||
        tool_ == Tool::Brush)
    {
        axes_->SetVisibility(false);
        handle_->EnabledOff();
        selectedPointData_->ShallowCopy(hairvtk::MakeVertices({}));
        return;
    }
    const std::size_t i = *selectedPoint_;
    const glm::dvec3 p = w->control_points[i].position;
    const hair::StylingFrame frame = hair::styling_frame(*w, session_->head(), i);
    double origin[3];
    hairvtk::ToVtk(p, origin);
    // Arrows about a third of the typical segment, at least 1 cm.
    double length = 1.0 / session_->head().units().cm_per_unit;
    if (w->control_points.size() > 1)
    {
        const std::size_t j = i + 1 < w->control_points.size() ? i + 1 : i - 1;
        length = std::max(length, 0.6 * glm::length(w->control_points[j].position - p));
    }
    axes_->SetFrame(origin, frame, length);
    axes_->SetActiveAxis(activeAxis_);
    axes_->SetVisibility(true);
    selectedPointData_->ShallowCopy(hairvtk::MakeVertices({p}));

    // During a drag the handle stays on the axis it started on: the frame at the moved point
    // turns with the key strand (its tangent and nearest scalp normal change), and following it
    // would let the point wander off the axis the user is dragging along.
    if (!dragging_)
    {
        double dir[3];
        hairvtk::ToVtk(frame.axis(activeAxis_), dir);
        placer_->SetAxis(origin, dir);
        handleRep_->SetWorldPosition(origin);
    }
    // The root stays at its triangle's centre: it shows its arrows but has no handle.
    if (i == 0)
        handle_->EnabledOff();
    else if (!handle_->GetEnabled())
        handle_->EnabledOn();
}

void HairView::setTool(Tool tool)
{
    tool_ = tool;
    updateAxesAndHandle_(); // the brush has no handle
    emitHint_();
    render();
}

void HairView::setBrushKind(hair::edit::BrushKind kind)
{
    brushKind_ = kind;
    emitHint_();
}

void HairView::setBrushStrength(double strength)
{
    brushStrength_ = std::clamp(strength, 0.01, 1.0);
    emitHint_();
}

double HairView::brushRadiusPixels(int x, int y)
{
    // At the depth of the head under the cursor, else of the camera's focal point.
    glm::dvec3 at;
    if (const auto hit = scalpPicker_->Pick(x, y))
        at = hit->position;
    else
    {
        double f[3];
        renderer_->GetActiveCamera()->GetFocalPoint(f);
        at = {f[0], f[1], f[2]};
    }
    double up[3];
    renderer_->GetActiveCamera()->GetViewUp(up);
    const glm::dvec3 side = at + brushRadiusInHeadUnits_() * glm::normalize(hairvtk::ToGlm(up));
    const auto display = [this](const glm::dvec3& p) {
        renderer_->SetWorldPoint(p.x, p.y, p.z, 1.0);
        renderer_->WorldToDisplay();
        double d[3];
        renderer_->GetDisplayPoint(d);
        return glm::dvec2(d[0], d[1]);
    };
    const double pixels = glm::length(display(side) - display(at));
    return std::isfinite(pixels) && pixels > 1.0 ? pixels : 1.0;
}

bool HairView::brushStep(const double from[2], const double to[2], bool invert, bool dragging)
{
    if (!session_->hasHead())
        return false;
    hair::edit::BrushView brushView;
    brushView.project = [this](const glm::dvec3& p) {
        renderer_->SetWorldPoint(p.x, p.y, p.z, 1.0);
        renderer_->WorldToDisplay();
        double d[3];
        renderer_->GetDisplayPoint(d);
        return glm::dvec2(d[0], d[1]);
    };
    brushView.unproject_motion = [this](const glm::dvec3& p, const glm::dvec2& m) {
        renderer_->SetWorldPoint(p.x, p.y, p.z, 1.0);
        renderer_->WorldToDisplay();
        double d[3];
        renderer_->GetDisplayPoint(d);
        renderer_->SetDisplayPoint(d[0] + m.x, d[1] + m.y, d[2]);
        renderer_->DisplayToWorld();
        double w[4];
        renderer_->GetWorldPoint(w);
        if (w[3] == 0.0)
            return glm::dvec3(0.0);
        return glm::dvec3(w[0] / w[3], w[1] / w[3], w[2] / w[3]) - p;
    };
    // The side of the head facing the camera: a point behind the plane through the head's
    // centre that faces the camera is out of reach (the brush does not comb through the head).
    double b[6];
    scene_->headActor()->GetBounds(b);
    const glm::dvec3 centre(0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]));
    double eye[3];
    renderer_->GetActiveCamera()->GetPosition(eye);
    const glm::dvec3 toEye = hairvtk::ToGlm(eye) - centre;
    brushView.reachable = [centre, toEye](const glm::dvec3& p) {
        return glm::dot(p - centre, toEye) >= 0.0;
    };
    const hair::Head& head = session_->head();
    const double margin = session_->brushHeadMargin();
    brushView.constrain = [&head, margin](const glm::dvec3& p) {
        return head.volume().push_out(p, margin);
    };
    hair::edit::BrushSettings settings;
    settings.kind = brushKind_;
    settings.radius = strokeRadius_;
    settings.strength = brushStrength_;
    settings.invert = invert;
    std::vector<std::uint32_t> ids;
    for (const hair::Wisp& w : session_->document().wisps)
        if (session_->isWispVisible(w.id))
            ids.push_back(w.id);
    try
    {
        const auto moved = hair::edit::brush_step(session_->document(), ids, settings, brushView,
                                                  {from[0], from[1]}, {to[0], to[1]});
        if (moved.empty())
            return false;
        return session_->brushKeyStrands(brushKind_, moved, dragging);
    }
    catch (const std::exception& e)
    {
        emit session_->errorOccurred(QString::fromUtf8(e.what()));
        return false;
    }
}

void HairView::setSelectedTriangles(std::vector<std::uint32_t> triangles)
{
    // Duplicates go, order stays: the first selected triangle roots the new wisp's key strand.
    std::vector<std::uint32_t> unique;
    std::set<std::uint32_t> seen;
    for (std::uint32_t t : triangles)
        if (session_->head().is_scalp(t) && seen.insert(t).second)
            unique.push_back(t);
    selection_ = std::move(unique);
    scene_->setSelectedTriangles(selection_);
    emit selectionChanged();
    emitHint_();
    render();
}

void HairView::selectWisp(std::optional<std::uint32_t> id)
{
    if (id && !session_->wisp(*id))
        id.reset();
    if (id == selectedWisp_)
        return;
    selectedWisp_ = id;
    selectedPoint_.reset();
    scene_->setHighlightedWisp(id);
    updateAxesAndHandle_();
    emit wispSelected(id);
    emit controlPointSelected(selectedPoint_);
    emitHint_();
    render();
}

void HairView::selectControlPoint(std::optional<std::size_t> index)
{
    selectedPoint_ = index;
    updateAxesAndHandle_();
    emit controlPointSelected(index);
    emitHint_();
    render();
}

void HairView::setActiveAxis(hair::StylingAxis axis)
{
    activeAxis_ = axis;
    updateAxesAndHandle_();
    emit activeAxisChanged(axis);
    render();
}

void HairView::setProportionalEditing(bool on)
{
    proportional_ = on;
    emitHint_();
}

void HairView::setProportionalRadius(double radius)
{
    proportionalRadius_ = std::max(radius, 0.01);
    emitHint_();
}

void HairView::setBrushRadius(double radius)
{
    brushRadius_ = std::max(radius, 1e-3);
}

double HairView::brushRadiusInHeadUnits_() const
{
    // Converted at each pick, so a head of other units opened later gets the same brush in cm.
    return session_->hasHead() ? hair::to_head_units(brushRadius_, session_->head().units())
                               : brushRadius_;
}

void HairView::setScalpVisible(bool on)
{
    scene_->setScalpVisible(on);
    render();
}

void HairView::setDensityMapVisible(bool on)
{
    scene_->setDensityMapVisible(on);
    render();
}

void HairView::setRootDensityMap(std::shared_ptr<const hair::RootDensityMap> map)
{
    scene_->setRootDensityMap(std::move(map));
    render();
}

vtkScalarsToColors* HairView::densityColourMap() const
{
    return scene_->densityColourMap();
}

vtkScalarBarActor* HairView::densityLegend() const
{
    return scene_->densityLegend();
}

vtkPolyData* HairView::headData() const
{
    return scene_->headData();
}

void HairView::setKeyStrandsVisible(bool on)
{
    scene_->setKeyStrandsVisible(on);
    render();
}

void HairView::setHairVisible(bool on)
{
    scene_->setHairVisible(on);
    render();
}

void HairView::setHairShading(const hairvtk::HairShadingSettings& settings)
{
    scene_->setShading(settings);
    render();
}

void HairView::setDisplayFraction(double fraction)
{
    scene_->setDisplayFraction(fraction);
    render();
}

void HairView::setReferenceStrands(std::shared_ptr<const hair::HairStrands> strands)
{
    scene_->setReferenceStrands(std::move(strands));
    render();
}

vtkPolyData* HairView::referenceData() const
{
    return scene_->referenceData();
}

vtkPolyData* HairView::referenceInteractiveData() const
{
    return scene_->referenceInteractiveData();
}

vtkActor* HairView::referenceActor() const
{
    return scene_->referenceActor();
}

void HairView::setReferenceVisible(bool on)
{
    scene_->setReferenceVisible(on);
    render();
}

void HairView::setInteracting(bool on)
{
    // At rest again: the full detail starts now, not at the next event.
    refresh_->setInteracting(on);
}

void HairView::endInteractionSoon_()
{
    // After the event that ends it: VTK's camera style and handle widget draw one more frame as
    // they stop, which should be a cheap interactive one, not a first full-detail frame that the
    // full detail then starts again after.
    QTimer::singleShot(0, this, [this] {
        if (!dragging_ && !turning_)
            setInteracting(false);
    });
}

void HairView::onCameraInteraction_(vtkObject*, unsigned long event, void* self, void*)
{
    auto* view = static_cast<HairView*>(self);
    if (event == vtkCommand::StartInteractionEvent)
        view->setInteracting(true);
    else if (event == vtkCommand::EndInteractionEvent)
        view->endInteractionSoon_();
    else
    {
        // A wheel zoom renders once per notch: coarse until the wheel rests.
        view->setInteracting(true);
        view->wheelTimer_->start();
    }
}

void HairView::setCameraView(CameraView view)
{
    placeCamera_(view);
    render();
}

void HairView::placeCamera_(CameraView view)
{
    vtkCamera* cam = renderer_->GetActiveCamera();
    double b[6];
    scene_->headActor()->GetBounds(b);
    const double c[3] = {0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])};
    cam->SetFocalPoint(c);
    switch (view)
    {
    case CameraView::Front:
        cam->SetPosition(c[0], c[1], c[2] + 1.0);
        cam->SetViewUp(0, 1, 0);
        break;
    case CameraView::Side:
        cam->SetPosition(c[0] + 1.0, c[1], c[2]);
        cam->SetViewUp(0, 1, 0);
        break;
    case CameraView::Top:
        cam->SetPosition(c[0], c[1] + 1.0, c[2]);
        cam->SetViewUp(0, 0, -1);
        break;
    case CameraView::Back:
        cam->SetPosition(c[0], c[1], c[2] - 1.0);
        cam->SetViewUp(0, 1, 0);
        break;
    }
    renderer_->ResetCamera();
    resetClippingRange_();
}

void HairView::resetCamera()
{
    placeDefaultCamera_();
    render();
}

bool HairView::frameSelection()
{
    const hair::TriangleMesh& mesh = session_->head().mesh();
    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(std::numeric_limits<double>::lowest());
    const auto grow = [&](const glm::dvec3& p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    };
    const hair::Wisp* w = selectedWisp_ ? session_->wisp(*selectedWisp_) : nullptr;
    if (w && selectedPoint_ && *selectedPoint_ < w->control_points.size())
    {
        // The point and its arrows: a box of twice the arrow length around it.
        const glm::dvec3 p = w->control_points[*selectedPoint_].position;
        const double r = 2.0 * axes_->GetLength();
        grow(p - glm::dvec3(r));
        grow(p + glm::dvec3(r));
    }
    else if (w)
    {
        for (const hair::ControlPoint& c : w->control_points)
            grow(c.position);
        for (std::uint32_t t : w->triangles)
            for (std::uint32_t v : mesh.triangles[t])
                grow(mesh.positions[v]);
    }
    else if (!selection_.empty())
    {
        for (std::uint32_t t : selection_)
            for (std::uint32_t v : mesh.triangles[t])
                grow(mesh.positions[v]);
    }
    else
        return false;
    double bounds[6]{lo.x, hi.x, lo.y, hi.y, lo.z, hi.z};
    renderer_->ResetCamera(bounds);
    resetClippingRange_(); // keep all that is in view drawn, not just the box
    render();
    return true;
}

void HairView::placeDefaultCamera_()
{
    placeCamera_(CameraView::Front);
    vtkCamera* cam = renderer_->GetActiveCamera();
    cam->Azimuth(30);
    cam->Elevation(10);
    renderer_->ResetCamera();
    resetClippingRange_();
}

QImage HairView::grabImage()
{
    resetClippingRange_();
    if (vtkWidget_->isVisible())
        refresh_->finish();
    return vtkWidget_->grabFramebuffer();
}

void HairView::render()
{
    frameTimer_->stop(); // this frame is the one asked for
    resetClippingRange_();
    // Before the widget is shown there is no context; its first paint renders anyway.
    if (vtkWidget_->isVisible() && !handleMoving_)
        refresh_->requestFrame();
}

void HairView::resetClippingRange_()
{
    // What is drawn, the hair not built yet included (it is built as its frame comes, and an
    // actor's bounds are its polydata's).
    double b[6];
    renderer_->ComputeVisiblePropBounds(b);
    scene_->addHairBounds(b);
    if (b[0] <= b[1])
        renderer_->ResetCameraClippingRange(b);
    else
        renderer_->ResetCameraClippingRange();
}

void HairView::requestRender_()
{
    if (handleMoving_)
        return; // the handle widget draws this frame
    if (!frameTimer_->isActive())
        frameTimer_->start();
}

void HairView::finishDrawing()
{
    resetClippingRange_();
    if (vtkWidget_->isVisible())
        refresh_->finish();
}

ViewRefresh* HairView::refresh() const
{
    return refresh_;
}

void HairView::handlePosition(double world[3]) const
{
    handleRep_->GetWorldPosition(world);
}

void HairView::emitHint_()
{
    QString text;
    if (tool_ == Tool::Brush)
        text = tr("Drag across the key strands to %1 them (radius %2 cm, strength %3%4); Shift+C "
                  "comb, Shift+L length, Shift+S smooth; each stroke is one undo step")
                   .arg(brushKind_ == hair::edit::BrushKind::Comb     ? tr("comb")
                        : brushKind_ == hair::edit::BrushKind::Length ? tr("lengthen")
                                                                      : tr("smooth"))
                   .arg(brushRadius_)
                   .arg(brushStrength_)
                   .arg(brushKind_ == hair::edit::BrushKind::Length ? tr("; Ctrl shortens")
                                                                    : QString());
    else if (tool_ == Tool::SelectTriangles)
        text = selection_.empty()
                   ? tr("Click scalp triangles to select them (Shift adds, Ctrl removes, Alt-drag "
                        "paints)")
                   : tr("%n triangle(s) selected: Edit > Create Wisp grows a wisp on them", nullptr,
                        static_cast<int>(selection_.size()));
    else if (!selectedWisp_)
        text = tr("Click a key strand's control point or a wisp's triangles to select it");
    else if (!selectedPoint_)
        text = tr("Click a control point of the selected wisp; Add Control Point extends its tip");
    else if (*selectedPoint_ == 0)
        text = tr("The root stays on its triangle; select another control point to move it");
    else
        text = tr("Drag the handle along the red arrow (Ctrl: freely%1); drag the red arrow to "
                  "turn it (Shift: 15° steps); click a yellow arrow for another; Q/E, A/D turn, "
                  "Tab cycles; O: proportional editing")
                   .arg(proportional_ ? tr(", proportional within %1 cm").arg(proportionalRadius_)
                                      : QString());
    emit hint(text);
}

void HairView::armWispPick()
{
    pickArmed_ = true;
    emit hint(tr("Click the wisp whose key strand to use (its control points, key strand or "
                 "triangles); Esc cancels"));
}

std::optional<std::pair<std::uint32_t, std::size_t>> HairView::pickControlPoint_(int x, int y)
{
    // The scene's key strands of now: wisps come and go between picks.
    keyPicker_->InitializePickList();
    keyPicker_->AddPickList(scene_->keyPointsActor());
    if (keyPicker_->Pick(x, y, 0.0, renderer_) && keyPicker_->GetPointId() >= 0)
        return scene_->keyPointOwner(keyPicker_->GetPointId());
    return std::nullopt;
}

std::optional<std::uint32_t> HairView::pickKeyLine_(int x, int y)
{
    keyLinePicker_->InitializePickList();
    keyLinePicker_->AddPickList(scene_->keyLinesActor());
    if (keyLinePicker_->Pick(x, y, 0.0, renderer_) && keyLinePicker_->GetCellId() >= 0)
        return scene_->keyLineOwner(keyLinePicker_->GetCellId());
    return std::nullopt;
}

std::optional<std::uint32_t> HairView::wispAt(int x, int y)
{
    if (const auto point = pickControlPoint_(x, y))
        return point->first;
    if (const auto line = pickKeyLine_(x, y))
        return line;
    if (const auto hit = scalpPicker_->Pick(x, y))
        for (const hair::Wisp& w : session_->document().wisps)
            if (std::find(w.triangles.begin(), w.triangles.end(), hit->triangle) !=
                w.triangles.end())
                return w.id;
    return std::nullopt;
}

bool HairView::handleLeftPress_(int x, int y, bool shift, bool ctrl, bool alt)
{
    if (pickArmed_)
    {
        pickArmed_ = false;
        if (const auto id = wispAt(x, y))
            emit wispPicked(*id);
        else
            emit wispPickCancelled();
        emitHint_();
        return true;
    }
    if (tool_ == Tool::Brush)
    {
        // A stroke: its steps are the mouse moves, merged into one undo step until the release.
        brushing_ = true;
        strokeLast_[0] = x;
        strokeLast_[1] = y;
        strokeRadius_ = brushRadiusPixels(x, y);
        session_->setPreviewing(true);
        setInteracting(true);
        return true;
    }
    if (tool_ == Tool::SelectTriangles)
    {
        if (alt)
        {
            const auto brush = scalpPicker_->PickBrush(x, y, brushRadiusInHeadUnits_());
            if (brush.empty())
                return false;
            painting_ = true;
            painterRemoves_ = ctrl;
            std::vector<std::uint32_t> next = selection_;
            if (ctrl)
                std::erase_if(next, [&](std::uint32_t t) {
                    return std::find(brush.begin(), brush.end(), t) != brush.end();
                });
            else
                next.insert(next.end(), brush.begin(), brush.end());
            setSelectedTriangles(std::move(next));
            return true;
        }
        const auto hit = scalpPicker_->Pick(x, y);
        if (!hit)
            return false;
        std::vector<std::uint32_t> next;
        if (shift)
        {
            next = selection_;
            next.push_back(hit->triangle);
        }
        else if (ctrl)
        {
            next = selection_;
            std::erase(next, hit->triangle);
        }
        else
            next = {hit->triangle};
        setSelectedTriangles(std::move(next));
        return true;
    }

    // Key strand tool: arrows first, then control points, then a wisp's triangles.
    if (selectedPoint_)
        if (const auto axis = axes_->PickAxis(x, y))
        {
            if (*axis != activeAxis_)
            {
                setActiveAxis(*axis);
                return true;
            }
            // The red arrow: a drag turns it (figure 5). The turn axis is fixed for the whole
            // drag; turning about it leaves it in place.
            if (const auto about = axes_->GetTurnAxis())
            {
                turning_ = true;
                setInteracting(true);
                turnAxis_ = *about;
                turnFrom_[0] = x;
                turnFrom_[1] = y;
                turnApplied_ = 0.0;
                emit hint(tr("Turning the red arrow about the %1 arrow; Shift turns in 15° steps; "
                             "release to finish")
                              .arg(axisName(*about)));
            }
            return true;
        }
    if (const auto point = pickControlPoint_(x, y))
    {
        selectWisp(point->first);
        selectControlPoint(point->second);
        return true;
    }
    if (const auto id = wispAt(x, y))
    {
        selectWisp(*id);
        return true;
    }
    return false;
}

void HairView::onLeftPress_(vtkObject* caller, unsigned long, void* self, void*)
{
    auto* view = static_cast<HairView*>(self);
    auto* interactor = static_cast<vtkRenderWindowInteractor*>(caller);
    int pos[2];
    interactor->GetEventPosition(pos);
    try
    {
        if (view->handleLeftPress_(pos[0], pos[1], interactor->GetShiftKey() != 0,
                                   interactor->GetControlKey() != 0, interactor->GetAltKey() != 0))
            for (auto& cb : view->callbacks_)
                cb->SetAbortFlag(1);
    }
    catch (const std::exception& e)
    {
        emit view->session_->errorOccurred(QString::fromUtf8(e.what()));
    }
}

void HairView::onMouseMove_(vtkObject* caller, unsigned long, void* self, void*)
{
    auto* view = static_cast<HairView*>(self);
    auto* interactor = static_cast<vtkRenderWindowInteractor*>(caller);
    int pos[2];
    interactor->GetEventPosition(pos);
    if (view->turning_)
    {
        if (view->selectedWisp_ && view->selectedPoint_)
        {
            const double to[2]{static_cast<double>(pos[0]), static_cast<double>(pos[1])};
            double total = view->axes_->GetTurnAngle(view->turnAxis_, view->turnFrom_, to);
            if (interactor->GetShiftKey())
                total = std::round(total / kTurnStep) * kTurnStep;
            const double delta = total - view->turnApplied_;
            if (delta != 0.0 &&
                view->session_->rotateStylingFrame(*view->selectedWisp_, *view->selectedPoint_,
                                                   view->turnAxis_, delta, true))
                view->turnApplied_ = total;
        }
        for (auto& cb : view->callbacks_)
            cb->SetAbortFlag(1);
        return;
    }
    if (view->brushing_)
    {
        const double to[2]{static_cast<double>(pos[0]), static_cast<double>(pos[1])};
        if (to[0] != view->strokeLast_[0] || to[1] != view->strokeLast_[1])
        {
            view->brushStep(view->strokeLast_, to, interactor->GetControlKey() != 0, true);
            view->strokeLast_[0] = to[0];
            view->strokeLast_[1] = to[1];
        }
        for (auto& cb : view->callbacks_)
            cb->SetAbortFlag(1);
        return;
    }
    if (!view->painting_)
        return;
    const auto brush =
        view->scalpPicker_->PickBrush(pos[0], pos[1], view->brushRadiusInHeadUnits_());
    std::vector<std::uint32_t> next = view->selection_;
    if (view->painterRemoves_)
        std::erase_if(next, [&](std::uint32_t t) {
            return std::find(brush.begin(), brush.end(), t) != brush.end();
        });
    else
        next.insert(next.end(), brush.begin(), brush.end());
    view->setSelectedTriangles(std::move(next));
    for (auto& cb : view->callbacks_)
        cb->SetAbortFlag(1);
}

void HairView::onLeftRelease_(vtkObject*, unsigned long, void* self, void*)
{
    auto* view = static_cast<HairView*>(self);
    if (view->turning_)
    {
        // The whole turn is one undo step: close it.
        view->turning_ = false;
        view->session_->finishDrag();
        view->endInteractionSoon_();
        view->emitHint_();
        for (auto& cb : view->callbacks_)
            cb->SetAbortFlag(1);
        return;
    }
    if (view->brushing_)
    {
        // The whole stroke is one undo step: close it, then generate in full.
        view->brushing_ = false;
        view->session_->finishDrag();
        view->session_->setPreviewing(false);
        view->endInteractionSoon_();
        for (auto& cb : view->callbacks_)
            cb->SetAbortFlag(1);
        return;
    }
    if (view->painting_)
    {
        view->painting_ = false;
        for (auto& cb : view->callbacks_)
            cb->SetAbortFlag(1);
    }
}

bool HairView::eventFilter(QObject* watched, QEvent* event)
{
    if (watched == vtkWidget_ && event->type() == QEvent::KeyPress)
    {
        const auto* key = static_cast<QKeyEvent*>(event);
        if ((key->key() == Qt::Key_Tab || key->key() == Qt::Key_Backtab) &&
            !(key->modifiers() & (Qt::ControlModifier | Qt::AltModifier)))
        {
            if (selectedWisp_ && selectedPoint_)
            {
                const bool back =
                    key->key() == Qt::Key_Backtab || (key->modifiers() & Qt::ShiftModifier);
                const int active = static_cast<int>(activeAxis_);
                setActiveAxis(static_cast<hair::StylingAxis>((active + (back ? 2 : 1)) % 3));
            }
            return true; // the focus stays in the view
        }
    }
    return QWidget::eventFilter(watched, event);
}

void HairView::onKeyPress_(vtkObject* caller, unsigned long, void* self, void*)
{
    auto* view = static_cast<HairView*>(self);
    auto* interactor = static_cast<vtkRenderWindowInteractor*>(caller);
    const std::string key = interactor->GetKeySym() ? interactor->GetKeySym() : "";
    if (key == "Escape" && view->pickArmed_)
    {
        view->pickArmed_ = false;
        emit view->wispPickCancelled();
        view->emitHint_();
        return;
    }
    if (!view->selectedWisp_ || !view->selectedPoint_)
        return;
    const int active = static_cast<int>(view->activeAxis_);
    // The two non-active arrows, in axis order: Q/E turn the red arrow about the first, A/D about
    // the second, in 15 degree steps.
    const auto first = static_cast<hair::StylingAxis>((active + 1) % 3);
    const auto second = static_cast<hair::StylingAxis>((active + 2) % 3);
    constexpr double step = kTurnStep;
    std::optional<std::pair<hair::StylingAxis, double>> turn;
    if (key == "q" || key == "Q")
        turn = {{first, -step}};
    else if (key == "e" || key == "E")
        turn = {{first, step}};
    else if (key == "a" || key == "A")
        turn = {{second, -step}};
    else if (key == "d" || key == "D")
        turn = {{second, step}};
    if (turn)
        view->session_->rotateStylingFrame(*view->selectedWisp_, *view->selectedPoint_, turn->first,
                                           turn->second);
}

void HairView::onHandleStart_(vtkObject*, unsigned long, void* self, void*)
{
    auto* view = static_cast<HairView*>(self);
    // Ctrl held as the drag starts: free in the screen plane for the whole drag.
    view->placer_->SetScreenPlane(view->window_->GetInteractor()->GetControlKey() != 0);
    view->dragStart_.clear();
    if (const hair::Wisp* w =
            view->selectedWisp_ ? view->session_->wisp(*view->selectedWisp_) : nullptr)
        for (const hair::ControlPoint& c : w->control_points)
            view->dragStart_.push_back(c.position);
}

void HairView::onHandleInteraction_(vtkObject*, unsigned long, void* self, void*)
{
    auto* view = static_cast<HairView*>(self);
    if (!view->selectedWisp_ || !view->selectedPoint_)
        return;
    if (!view->dragging_)
    {
        view->dragging_ = true;
        view->setInteracting(true);
        view->session_->setPreviewing(true);
    }
    double p[3];
    view->handleRep_->GetWorldPosition(p);
    const std::uint32_t id = *view->selectedWisp_;
    const std::size_t index = *view->selectedPoint_;
    const hair::Wisp* w = view->session_->wisp(id);
    const std::vector<glm::dvec3>& start = view->dragStart_;
    // The handle widget draws the frame right after this event: the session's change signals
    // must not draw one more.
    view->handleMoving_ = true;
    struct Reset
    {
        bool& flag;
        ~Reset() { flag = false; }
    } reset{view->handleMoving_};
    if (view->proportional_ && w && start.size() == w->control_points.size() &&
        index < start.size())
    {
        try
        {
            const double radius =
                hair::to_head_units(view->proportionalRadius_, view->session_->head().units());
            view->session_->moveControlPoints(
                id, index,
                hair::edit::proportional_move(start, index, hairvtk::ToGlm(p) - start[index],
                                              radius),
                true, view->activeAxis_);
        }
        catch (const std::exception& e)
        {
            emit view->session_->errorOccurred(QString::fromUtf8(e.what()));
        }
        return;
    }
    view->session_->moveControlPoint(id, index, hairvtk::ToGlm(p), true, view->activeAxis_);
}

void HairView::onHandleEnd_(vtkObject*, unsigned long, void* self, void*)
{
    auto* view = static_cast<HairView*>(self);
    view->placer_->ScreenPlaneOff();
    if (!view->dragging_)
        return;
    view->dragging_ = false;
    // The drag is one undo step: close it, so that the next drag of this point is a step of its own.
    view->session_->finishDrag();
    view->session_->setPreviewing(false);
    view->updateAxesAndHandle_();
    view->endInteractionSoon_(); // then the full detail
}

vtkHairStylingAxes* HairView::stylingAxes() const
{
    return axes_;
}

vtkRenderer* HairView::renderer() const
{
    return renderer_;
}
