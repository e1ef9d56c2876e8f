#include "HairView.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <set>

#include <QImage>
#include <QTimer>
#include <QVBoxLayout>
#include <QVTKOpenGLNativeWidget.h>

#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellPicker.h>
#include <vtkColorTransferFunction.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkHandleWidget.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkPointHandleRepresentation3D.h>
#include <vtkPointPicker.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextProperty.h>

#include "StyleSession.h"
#include "hair/geometry/catmull_rom.h"
#include "hair/base/errors.h"
#include "hair/analysis/hair_statistics.h"
#include "hair/generation/wisp_generator.h"
#include "vtkHairAxisPointPlacer.h"
#include "vtkHairConversions.h"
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

vtkSmartPointer<vtkActor> make_actor(vtkPolyData* data)
{
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(data);
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    return actor;
}

// The sampled key strand of a wisp, as its members are sampled (the polyline the user sees).
std::vector<glm::dvec3> key_polyline(const hair::Wisp& w)
{
    try
    {
        const hair::CatmullRomSpline spline = hair::key_strand_spline(w);
        return hair::sample_curve(spline, std::max(w.params.samples_per_segment, 4)).positions;
    }
    catch (const hair::HairError&)
    {
        std::vector<glm::dvec3> p;
        for (const auto& c : w.control_points)
            p.push_back(c.position);
        return p;
    }
}

// The smallest of 1, 2, 2.5, 5 times a power of ten at or above `v` (v > 0): a legend's top.
double niceCeiling(double v)
{
    if (!(v > 0.0) || !std::isfinite(v))
        return 1.0;
    const double decade = std::pow(10.0, std::floor(std::log10(v)));
    for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
        if (m * decade >= v * (1.0 - 1e-12))
            return m * decade;
    return 10.0 * decade;
}

} // namespace

HairView::HairView(StyleSession* session, QWidget* parent)
    : QWidget(parent), session_(session), vtkWidget_(new QVTKOpenGLNativeWidget(this))
{
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(vtkWidget_);

    window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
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
    handle_->EnabledOff();

    selectedPointData_ = vtkSmartPointer<vtkPolyData>::New();
    selectedPointActor_ = make_actor(selectedPointData_);
    selectedPointActor_->GetProperty()->SetColor(1.0, 0.85, 0.1);
    selectedPointActor_->GetProperty()->SetPointSize(12);
    selectedPointActor_->PickableOff();
    renderer_->AddActor(selectedPointActor_);

    densityColours_ = hairvtk::MakeDensityColourMap(1.0);
    densityLegend_ = vtkSmartPointer<vtkScalarBarActor>::New();
    densityLegend_->SetLookupTable(densityColours_);
    densityLegend_->SetTitle("strands/cm\xC2\xB2");
    densityLegend_->SetNumberOfLabels(5);
    densityLegend_->SetLabelFormat("%.0f");
    densityLegend_->SetPosition(0.90, 0.08);
    densityLegend_->SetWidth(0.08);
    densityLegend_->SetHeight(0.55);
    densityLegend_->SetBarRatio(0.35);
    densityLegend_->UnconstrainedFontSizeOn();
    densityLegend_->GetTitleTextProperty()->SetFontSize(14);
    densityLegend_->GetTitleTextProperty()->ItalicOff();
    densityLegend_->GetLabelTextProperty()->SetFontSize(12);
    densityLegend_->GetLabelTextProperty()->ItalicOff();
    densityLegend_->SetVisibility(false);
    densityLegend_->PickableOff();
    renderer_->AddActor2D(densityLegend_);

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
    observe(vtkCommand::InteractionEvent, &HairView::onHandleInteraction_, handle_, 0.0f);
    observe(vtkCommand::EndInteractionEvent, &HairView::onHandleEnd_, handle_, 0.0f);
    // Camera drags and wheel zooms: the reference hair's interactive level of detail.
    observe(vtkCommand::StartInteractionEvent, &HairView::onCameraInteraction_, style, 0.0f);
    observe(vtkCommand::EndInteractionEvent, &HairView::onCameraInteraction_, style, 0.0f);
    observe(vtkCommand::MouseWheelForwardEvent, &HairView::onCameraInteraction_, interactor, 0.0f);
    observe(vtkCommand::MouseWheelBackwardEvent, &HairView::onCameraInteraction_, interactor, 0.0f);

    referenceData_ = vtkSmartPointer<vtkPolyData>::New();
    referenceCoarseData_ = vtkSmartPointer<vtkPolyData>::New();
    referenceActor_ = make_actor(referenceData_);
    referenceCoarseActor_ = make_actor(referenceCoarseData_);
    for (vtkActor* a : {referenceActor_.Get(), referenceCoarseActor_.Get()})
    {
        a->PickableOff();
        a->GetMapper()->ScalarVisibilityOff(); // its own colour, not the file's wisp colours
        a->GetProperty()->SetLighting(false);
        a->GetProperty()->SetColor(referenceColour[0], referenceColour[1], referenceColour[2]);
        a->SetVisibility(false);
        renderer_->AddActor(a);
    }
    wheelTimer_ = new QTimer(this);
    wheelTimer_->setSingleShot(true);
    wheelTimer_->setInterval(250);
    connect(wheelTimer_, &QTimer::timeout, this, [this] { setInteracting(false); });

    connect(session_, &StyleSession::documentReset, this, [this] { rebuildAll_(); });
    connect(session_, &StyleSession::wispAdded, this, [this](std::uint32_t id) {
        updateWisp_(id);
        render();
    });
    connect(session_, &StyleSession::wispChanged, this, [this](std::uint32_t id) {
        updateWisp_(id);
        render();
    });
    connect(session_, &StyleSession::strandsChanged, this, [this](std::uint32_t id) {
        updateHair_(id);
        render();
    });
    connect(session_, &StyleSession::wispRemoved, this, [this](std::uint32_t id) {
        removeWisp_(id);
        render();
    });
    connect(session_, &StyleSession::wispVisibilityChanged, this, [this](std::uint32_t id, bool) {
        updateWisp_(id);
        render();
    });
    rebuildAll_();
}

HairView::~HairView()
{
    handle_->EnabledOff();
}

void HairView::rebuildAll_()
{
    for (auto& [id, k] : keys_)
    {
        renderer_->RemoveActor(k.linesActor);
        renderer_->RemoveActor(k.pointsActor);
    }
    keys_.clear();
    for (auto& [id, h] : hair_)
        renderer_->RemoveActor(h.actor);
    hair_.clear();
    if (headActor_)
        renderer_->RemoveActor(headActor_);
    selection_.clear();
    selectedWisp_.reset();
    selectedPoint_.reset();
    densityMap_.reset(); // of the previous document's head

    headData_ = hairvtk::MakeHeadPolyData(session_->head());
    headActor_ = make_actor(headData_);
    headActor_->GetProperty()->SetInterpolationToPhong();
    renderer_->AddActor(headActor_);
    scalpPicker_->SetHead(&session_->head());
    scalpPicker_->SetHeadActor(headActor_);
    for (const hair::Wisp& w : session_->document().wisps)
    {
        updateKey_(w.id);
        updateHair_(w.id);
    }
    rebuildHeadColours_();
    updateAxesAndHandle_();
    placeDefaultCamera_();
    emit selectionChanged();
    emit wispSelected(selectedWisp_);
    emitHint_();
    render();
}

void HairView::rebuildHeadColours_()
{
    const bool density = densityMapOn_ && densityMap_;
    densityLegend_->SetVisibility(density);
    if (density)
    {
        hairvtk::SetHeadDensityColours(headData_, session_->head(), *densityMap_, densityColours_,
                                       selection_);
        return;
    }
    std::vector<hairvtk::TriangleTint> tints;
    if (showScalp_)
        for (const hair::Wisp& w : session_->document().wisps)
            if (session_->isWispVisible(w.id))
            {
                std::array<float, 3> c = w.colour;
                if (selectedWisp_ && *selectedWisp_ == w.id)
                    c = {std::min(1.0f, c[0] * 1.6f + 0.15f), std::min(1.0f, c[1] * 1.6f + 0.15f),
                         std::min(1.0f, c[2] * 1.6f + 0.15f)};
                tints.push_back({&w.triangles, c});
            }
    hairvtk::SetHeadColours(headData_, session_->head(), tints, selection_);
}

void HairView::updateWisp_(std::uint32_t id)
{
    updateKey_(id);
    updateHair_(id);
    rebuildHeadColours_();
    if (selectedWisp_ && *selectedWisp_ == id)
    {
        const hair::Wisp* w = session_->wisp(id);
        if (selectedPoint_ && (!w || *selectedPoint_ >= w->control_points.size()))
            selectedPoint_.reset();
        updateAxesAndHandle_();
    }
}

void HairView::updateKey_(std::uint32_t id)
{
    const hair::Wisp* w = session_->wisp(id);
    if (!w)
        return;
    auto it = keys_.find(id);
    if (it == keys_.end())
    {
        KeyActor k;
        k.lines = vtkSmartPointer<vtkPolyData>::New();
        k.points = vtkSmartPointer<vtkPolyData>::New();
        k.linesActor = make_actor(k.lines);
        k.linesActor->GetProperty()->SetLineWidth(2.0);
        k.pointsActor = make_actor(k.points);
        // Squares, as the paper draws control points.
        k.pointsActor->GetProperty()->SetPointSize(7);
        k.pointsActor->GetProperty()->SetRenderPointsAsSpheres(false);
        renderer_->AddActor(k.linesActor);
        renderer_->AddActor(k.pointsActor);
        keyPicker_->AddPickList(k.pointsActor);
        keyLinePicker_->AddPickList(k.linesActor);
        it = keys_.emplace(id, k).first;
    }
    KeyActor& k = it->second;
    k.lines->ShallowCopy(hairvtk::MakePolyline(key_polyline(*w)));
    std::vector<glm::dvec3> cps;
    for (const auto& c : w->control_points)
        cps.push_back(c.position);
    k.points->ShallowCopy(hairvtk::MakeVertices(cps));
    const bool selected = selectedWisp_ && *selectedWisp_ == id;
    k.linesActor->GetProperty()->SetColor(selected ? 1.0 : 0.3, selected ? 0.3 : 0.5,
                                          selected ? 0.3 : 1.0);
    k.pointsActor->GetProperty()->SetColor(0.2, 0.35, 1.0);
    const bool visible = showKeys_ && session_->isWispVisible(id);
    k.linesActor->SetVisibility(visible);
    k.pointsActor->SetVisibility(visible);
}

void HairView::updateHair_(std::uint32_t id)
{
    if (!session_->wisp(id))
        return;
    auto it = hair_.find(id);
    if (it == hair_.end())
    {
        HairActor h;
        h.data = vtkSmartPointer<vtkPolyData>::New();
        h.actor = make_actor(h.data);
        h.actor->PickableOff();
        h.actor->GetProperty()->SetLighting(false);
        renderer_->AddActor(h.actor);
        it = hair_.emplace(id, h).first;
    }
    const hair::HairStrands& all = session_->strands(id);
    if (displayFraction_ >= 1.0)
        hairvtk::MakeStrandsPolyData(all, it->second.data);
    else
    {
        // The prefix of every wisp range: copies only the strands that are drawn.
        hair::HairStrands shown;
        shown.strand_offsets.push_back(0);
        for (const auto& range : all.wisps)
        {
            const auto keep = static_cast<std::uint32_t>(
                std::ceil(static_cast<double>(range.strand_count) * displayFraction_));
            auto copy = range;
            copy.first_strand = static_cast<std::uint32_t>(shown.lengths.size());
            copy.strand_count = keep;
            shown.wisps.push_back(copy);
            for (std::uint32_t k = 0; k < keep; ++k)
            {
                const std::size_t s = range.first_strand + k;
                const float* p = all.strand_points(s);
                shown.points.insert(shown.points.end(), p, p + 3 * all.strand_size(s));
                shown.strand_offsets.push_back(static_cast<std::uint32_t>(shown.points.size() / 3));
                shown.lengths.push_back(all.lengths[s]);
            }
        }
        hairvtk::MakeStrandsPolyData(shown, it->second.data);
    }
    it->second.data->Modified();
    it->second.actor->SetVisibility(showHair_ && session_->isWispVisible(id));
}

void HairView::removeWisp_(std::uint32_t id)
{
    if (auto it = keys_.find(id); it != keys_.end())
    {
        renderer_->RemoveActor(it->second.linesActor);
        renderer_->RemoveActor(it->second.pointsActor);
        keyPicker_->DeletePickList(it->second.pointsActor);
        keyLinePicker_->DeletePickList(it->second.linesActor);
        keys_.erase(it);
    }
    if (auto it = hair_.find(id); it != hair_.end())
    {
        renderer_->RemoveActor(it->second.actor);
        hair_.erase(it);
    }
    if (selectedWisp_ && *selectedWisp_ == id)
        selectWisp(std::nullopt);
    rebuildHeadColours_();
}

void HairView::updateAxesAndHandle_()
{
    const hair::Wisp* w = selectedWisp_ ? session_->wisp(*selectedWisp_) : nullptr;
    if (!w || !selectedPoint_ || *selectedPoint_ >= w->control_points.size())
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
    emitHint_();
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
    rebuildHeadColours_();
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
    const auto previous = selectedWisp_;
    selectedWisp_ = id;
    selectedPoint_.reset();
    if (previous)
        updateKey_(*previous);
    if (id)
        updateKey_(*id);
    rebuildHeadColours_();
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

void HairView::setBrushRadius(double radius)
{
    brushRadius_ = std::max(radius, 1e-3);
}

void HairView::setScalpVisible(bool on)
{
    showScalp_ = on;
    rebuildHeadColours_();
    render();
}

void HairView::setDensityMapVisible(bool on)
{
    densityMapOn_ = on;
    rebuildHeadColours_();
    render();
}

void HairView::setRootDensityMap(std::shared_ptr<const hair::RootDensityMap> map)
{
    densityMap_ = std::move(map);
    if (densityMap_)
    {
        double top = 0.0;
        for (const hair::TriangleRoots& t : densityMap_->triangles)
            top = std::max(top, t.density);
        densityColours_->DeepCopy(hairvtk::MakeDensityColourMap(niceCeiling(top)));
    }
    rebuildHeadColours_();
    render();
}

vtkScalarsToColors* HairView::densityColourMap() const
{
    return densityColours_;
}

vtkScalarBarActor* HairView::densityLegend() const
{
    return densityLegend_;
}

vtkPolyData* HairView::headData() const
{
    return headData_;
}

void HairView::setKeyStrandsVisible(bool on)
{
    showKeys_ = on;
    for (auto& [id, k] : keys_)
    {
        const bool v = on && session_->isWispVisible(id);
        k.linesActor->SetVisibility(v);
        k.pointsActor->SetVisibility(v);
    }
    render();
}

void HairView::setHairVisible(bool on)
{
    showHair_ = on;
    for (auto& [id, h] : hair_)
        h.actor->SetVisibility(on && session_->isWispVisible(id));
    render();
}

void HairView::setDisplayFraction(double fraction)
{
    displayFraction_ = std::clamp(fraction, 1e-3, 1.0);
    for (const hair::Wisp& w : session_->document().wisps)
        updateHair_(w.id);
    updateReference_();
    render();
}

namespace {

// Every `stride`-th strand of `all` (strands 0, stride, 2 stride, ...), one wisp range.
hair::HairStrands everyNth(const hair::HairStrands& all, std::size_t stride)
{
    hair::HairStrands shown;
    shown.strand_offsets.push_back(0);
    for (std::size_t s = 0; s < all.strand_count(); s += stride)
    {
        const float* p = all.strand_points(s);
        shown.points.insert(shown.points.end(), p, p + 3 * all.strand_size(s));
        shown.strand_offsets.push_back(static_cast<std::uint32_t>(shown.points.size() / 3));
        shown.lengths.push_back(all.lengths[s]);
    }
    hair::HairStrands::WispRange range;
    range.strand_count = static_cast<std::uint32_t>(shown.lengths.size());
    shown.wisps.push_back(range);
    return shown;
}

} // namespace

void HairView::setReferenceStrands(std::shared_ptr<const hair::HairStrands> strands)
{
    reference_ = std::move(strands);
    updateReference_();
    render();
}

vtkPolyData* HairView::referenceData() const
{
    return referenceData_;
}

vtkPolyData* HairView::referenceInteractiveData() const
{
    return referenceCoarseData_;
}

vtkActor* HairView::referenceActor() const
{
    return referenceActor_;
}

void HairView::setReferenceVisible(bool on)
{
    showReference_ = on;
    updateReference_();
    render();
}

void HairView::updateReference_()
{
    const bool have = reference_ && reference_->strand_count() > 0;
    if (have)
    {
        const hair::HairStrands& all = *reference_;
        const auto stride =
            static_cast<std::size_t>(std::max(1.0, std::round(1.0 / displayFraction_)));
        if (stride == 1)
            hairvtk::MakeStrandsPolyData(all, referenceData_);
        else
            hairvtk::MakeStrandsPolyData(everyNth(all, stride), referenceData_);
        const auto drawn = static_cast<std::size_t>(referenceData_->GetNumberOfPoints());
        const std::size_t coarse =
            stride * std::max<std::size_t>(1, (drawn + referenceInteractivePoints - 1) /
                                                  referenceInteractivePoints);
        hairvtk::MakeStrandsPolyData(everyNth(all, coarse), referenceCoarseData_);
    }
    else
    {
        referenceData_->Initialize();
        referenceCoarseData_->Initialize();
    }
    referenceData_->Modified();
    referenceCoarseData_->Modified();
    referenceActor_->SetVisibility(have && showReference_ && !interacting_);
    referenceCoarseActor_->SetVisibility(have && showReference_ && interacting_);
}

void HairView::setInteracting(bool on)
{
    if (on == interacting_)
        return;
    interacting_ = on;
    const bool have = reference_ && reference_->strand_count() > 0;
    referenceActor_->SetVisibility(have && showReference_ && !interacting_);
    referenceCoarseActor_->SetVisibility(have && showReference_ && interacting_);
    if (!on)
        render();
}

void HairView::onCameraInteraction_(vtkObject*, unsigned long event, void* self, void*)
{
    auto* view = static_cast<HairView*>(self);
    if (event == vtkCommand::StartInteractionEvent)
        view->setInteracting(true);
    else if (event == vtkCommand::EndInteractionEvent)
        view->setInteracting(false);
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
    headActor_->GetBounds(b);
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
    renderer_->ResetCameraClippingRange();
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
    renderer_->ResetCameraClippingRange(); // keep all that is in view drawn, not just the box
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
    renderer_->ResetCameraClippingRange();
}

QImage HairView::grabImage()
{
    render();
    return vtkWidget_->grabFramebuffer();
}

void HairView::render()
{
    renderer_->ResetCameraClippingRange();
    // Before the widget is shown there is no context; its first paint renders anyway.
    if (vtkWidget_->isVisible())
        window_->Render();
}

void HairView::emitHint_()
{
    QString text;
    if (tool_ == Tool::SelectTriangles)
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
        text = tr("Drag the handle along the red arrow; drag the red arrow to turn it (Shift: 15° "
                  "steps); click a yellow arrow to change direction; Q/E and A/D turn, Tab cycles");
    emit hint(text);
}

void HairView::armWispPick()
{
    pickArmed_ = true;
    emit hint(tr("Click the wisp whose key strand to use (its control points, key strand or "
                 "triangles); Esc cancels"));
}

std::optional<std::uint32_t> HairView::wispAt(int x, int y)
{
    if (keyPicker_->Pick(x, y, 0.0, renderer_) && keyPicker_->GetPointId() >= 0)
        for (const auto& [id, k] : keys_)
            if (keyPicker_->GetActor() == k.pointsActor.GetPointer())
                return id;
    if (keyLinePicker_->Pick(x, y, 0.0, renderer_) && keyLinePicker_->GetCellId() >= 0)
        for (const auto& [id, k] : keys_)
            if (keyLinePicker_->GetActor() == k.linesActor.GetPointer())
                return id;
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
    if (tool_ == Tool::SelectTriangles)
    {
        if (alt)
        {
            const auto brush = scalpPicker_->PickBrush(x, y, brushRadius_);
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
    if (keyPicker_->Pick(x, y, 0.0, renderer_) && keyPicker_->GetPointId() >= 0)
        for (const auto& [id, k] : keys_)
            if (keyPicker_->GetActor() == k.pointsActor.GetPointer())
            {
                selectWisp(id);
                selectControlPoint(static_cast<std::size_t>(keyPicker_->GetPointId()));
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
    if (!view->painting_)
        return;
    const auto brush = view->scalpPicker_->PickBrush(pos[0], pos[1], view->brushRadius_);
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
        view->emitHint_();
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
    else if (key == "Tab")
    {
        view->setActiveAxis(static_cast<hair::StylingAxis>((active + 1) % 3));
        return;
    }
    if (turn)
        view->session_->rotateStylingFrame(*view->selectedWisp_, *view->selectedPoint_, turn->first,
                                           turn->second);
}

void HairView::onHandleInteraction_(vtkObject*, unsigned long, void* self, void*)
{
    auto* view = static_cast<HairView*>(self);
    if (!view->selectedWisp_ || !view->selectedPoint_)
        return;
    if (!view->dragging_)
    {
        view->dragging_ = true;
        view->session_->setPreviewing(true);
    }
    double p[3];
    view->handleRep_->GetWorldPosition(p);
    view->session_->moveControlPoint(*view->selectedWisp_, *view->selectedPoint_, hairvtk::ToGlm(p),
                                     true);
}

void HairView::onHandleEnd_(vtkObject*, unsigned long, void* self, void*)
{
    auto* view = static_cast<HairView*>(self);
    if (!view->dragging_)
        return;
    view->dragging_ = false;
    // The drag is one undo step: close it, so that the next drag of this point is a step of its own.
    view->session_->finishDrag();
    view->session_->setPreviewing(false);
    view->updateAxesAndHandle_();
    view->render();
}

vtkHairStylingAxes* HairView::stylingAxes() const
{
    return axes_;
}

vtkRenderer* HairView::renderer() const
{
    return renderer_;
}
