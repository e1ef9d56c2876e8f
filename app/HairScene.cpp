#include "HairScene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include <vtkActor.h>
#include <vtkColorTransferFunction.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextProperty.h>

#include "StyleSession.h"
#include "hair/analysis/hair_statistics.h"
#include "hair/base/errors.h"
#include "hair/geometry/catmull_rom.h"
#include "hair/generation/wisp_generator.h"
#include "vtkHairConversions.h"

namespace {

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

// The smallest of 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 times a power of ten at or above `v`
// (v > 0): a legend's top, at most a third above `v`, whose quarters read well.
double niceCeiling(double v)
{
    if (!(v > 0.0) || !std::isfinite(v))
        return 1.0;
    const double decade = std::pow(10.0, std::floor(std::log10(v)));
    for (double m : {1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0})
        if (m * decade >= v * (1.0 - 1e-12))
            return m * decade;
    return 10.0 * decade;
}

} // namespace

double HairScene::densityScaleTop(const hair::RootDensityMap& map)
{
    // The density 95% of the rooted area is under: per-triangle densities of small triangles
    // are noisy (one root more on 0.01 cm² is 100 strands/cm² more), and a scale to their
    // maximum would leave everything else in the dark end.
    std::vector<std::pair<double, double>> rooted; // density, area
    double area = 0.0, top = 0.0;
    for (const hair::TriangleRoots& t : map.triangles)
        if (t.roots > 0 && t.area_cm2 > 0.0 && std::isfinite(t.density))
        {
            rooted.emplace_back(t.density, t.area_cm2);
            area += t.area_cm2;
            top = std::max(top, t.density);
        }
    if (rooted.empty())
        return 1.0;
    std::sort(rooted.begin(), rooted.end());
    double below = 0.0, percentile = top;
    for (const auto& [density, a] : rooted)
    {
        below += a;
        if (below >= kDensityScaleAreaFraction * area)
        {
            percentile = density;
            break;
        }
    }
    return niceCeiling(percentile);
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

vtkSmartPointer<vtkActor> HairScene::makeActor(vtkPolyData* data)
{
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(data);
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    return actor;
}

HairScene::HairScene(StyleSession* session, vtkRenderer* renderer)
    : session_(session), renderer_(renderer)
{
    densityColours_ = hairvtk::MakeDensityColourMap(1.0);
    densityLegend_ = vtkSmartPointer<vtkScalarBarActor>::New();
    densityLegend_->SetLookupTable(densityColours_);
    densityLegend_->SetTitle("strands/cm\xC2\xB2");
    densityLegend_->SetNumberOfLabels(5);
    densityLegend_->SetLabelFormat("%.4g"); // 62.5 on a 0-250 scale, 0.5 on 0-2
    // Its title is centred over the actor: 0.82 + 0.14 / 2 leaves it room inside a narrow view.
    densityLegend_->SetPosition(0.82, 0.08);
    densityLegend_->SetWidth(0.14);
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

    referenceData_ = vtkSmartPointer<vtkPolyData>::New();
    referenceCoarseData_ = vtkSmartPointer<vtkPolyData>::New();
    referenceActor_ = makeActor(referenceData_);
    referenceCoarseActor_ = makeActor(referenceCoarseData_);
    for (vtkActor* a : {referenceActor_.Get(), referenceCoarseActor_.Get()})
    {
        a->PickableOff();
        a->GetMapper()->ScalarVisibilityOff(); // its own colour, not the file's wisp colours
        a->GetProperty()->SetLighting(false);
        a->GetProperty()->SetColor(referenceColour[0], referenceColour[1], referenceColour[2]);
        a->SetVisibility(false);
        renderer_->AddActor(a);
    }
}

HairScene::~HairScene() = default;

void HairScene::rebuild()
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
    selectedTriangles_.clear();
    highlightedWisp_.reset();
    densityMap_.reset(); // of the previous document's head

    headData_ = hairvtk::MakeHeadPolyData(session_->head());
    headActor_ = makeActor(headData_);
    headActor_->GetProperty()->SetInterpolationToPhong();
    renderer_->AddActor(headActor_);
    for (const hair::Wisp& w : session_->document().wisps)
    {
        updateKey_(w.id);
        updateHair(w.id);
    }
    updateHeadColours_();
}

void HairScene::updateHeadColours_()
{
    const bool density = densityMapOn_ && densityMap_;
    densityLegend_->SetVisibility(density);
    if (density)
    {
        hairvtk::SetHeadDensityColours(headData_, session_->head(), *densityMap_, densityColours_,
                                       selectedTriangles_);
        return;
    }
    std::vector<hairvtk::TriangleTint> tints;
    if (showScalp_)
        for (const hair::Wisp& w : session_->document().wisps)
            if (session_->isWispVisible(w.id))
            {
                std::array<float, 3> c = w.colour;
                if (highlightedWisp_ && *highlightedWisp_ == w.id)
                    c = {std::min(1.0f, c[0] * 1.6f + 0.15f), std::min(1.0f, c[1] * 1.6f + 0.15f),
                         std::min(1.0f, c[2] * 1.6f + 0.15f)};
                tints.push_back({&w.triangles, c});
            }
    hairvtk::SetHeadColours(headData_, session_->head(), tints, selectedTriangles_);
}

void HairScene::updateWisp(std::uint32_t id)
{
    updateKey_(id);
    updateHair(id);
    updateHeadColours_();
}

void HairScene::updateKey_(std::uint32_t id)
{
    const hair::Wisp* w = session_->wisp(id);
    if (!w)
        return;
    auto it = keys_.find(id);
    if (it == keys_.end())
    {
        KeyActors k;
        k.lines = vtkSmartPointer<vtkPolyData>::New();
        k.points = vtkSmartPointer<vtkPolyData>::New();
        k.linesActor = makeActor(k.lines);
        k.linesActor->GetProperty()->SetLineWidth(2.0);
        k.pointsActor = makeActor(k.points);
        // Squares, as the paper draws control points.
        k.pointsActor->GetProperty()->SetPointSize(7);
        k.pointsActor->GetProperty()->SetRenderPointsAsSpheres(false);
        renderer_->AddActor(k.linesActor);
        renderer_->AddActor(k.pointsActor);
        it = keys_.emplace(id, k).first;
    }
    KeyActors& k = it->second;
    k.lines->ShallowCopy(hairvtk::MakePolyline(key_polyline(*w)));
    std::vector<glm::dvec3> cps;
    for (const auto& c : w->control_points)
        cps.push_back(c.position);
    k.points->ShallowCopy(hairvtk::MakeVertices(cps));
    const bool selected = highlightedWisp_ && *highlightedWisp_ == id;
    k.linesActor->GetProperty()->SetColor(selected ? 1.0 : 0.3, selected ? 0.3 : 0.5,
                                          selected ? 0.3 : 1.0);
    k.pointsActor->GetProperty()->SetColor(0.2, 0.35, 1.0);
    const bool visible = showKeys_ && session_->isWispVisible(id);
    k.linesActor->SetVisibility(visible);
    k.pointsActor->SetVisibility(visible);
}

void HairScene::updateHair(std::uint32_t id)
{
    if (!session_->wisp(id))
        return;
    auto it = hair_.find(id);
    if (it == hair_.end())
    {
        HairActor h;
        h.data = vtkSmartPointer<vtkPolyData>::New();
        h.actor = makeActor(h.data);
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

void HairScene::removeWisp(std::uint32_t id)
{
    if (auto it = keys_.find(id); it != keys_.end())
    {
        renderer_->RemoveActor(it->second.linesActor);
        renderer_->RemoveActor(it->second.pointsActor);
        keys_.erase(it);
    }
    if (auto it = hair_.find(id); it != hair_.end())
    {
        renderer_->RemoveActor(it->second.actor);
        hair_.erase(it);
    }
    if (highlightedWisp_ && *highlightedWisp_ == id)
        highlightedWisp_.reset();
    updateHeadColours_();
}

void HairScene::setSelectedTriangles(const std::vector<std::uint32_t>& triangles)
{
    selectedTriangles_ = triangles;
    updateHeadColours_();
}

void HairScene::setHighlightedWisp(std::optional<std::uint32_t> id)
{
    const auto previous = highlightedWisp_;
    highlightedWisp_ = id;
    if (previous)
        updateKey_(*previous);
    if (id)
        updateKey_(*id);
    updateHeadColours_();
}

void HairScene::setScalpVisible(bool on)
{
    showScalp_ = on;
    updateHeadColours_();
}

void HairScene::setKeyStrandsVisible(bool on)
{
    showKeys_ = on;
    for (auto& [id, k] : keys_)
    {
        const bool v = on && session_->isWispVisible(id);
        k.linesActor->SetVisibility(v);
        k.pointsActor->SetVisibility(v);
    }
}

void HairScene::setHairVisible(bool on)
{
    showHair_ = on;
    for (auto& [id, h] : hair_)
        h.actor->SetVisibility(on && session_->isWispVisible(id));
}

void HairScene::setDensityMapVisible(bool on)
{
    densityMapOn_ = on;
    updateHeadColours_();
}

void HairScene::setRootDensityMap(std::shared_ptr<const hair::RootDensityMap> map)
{
    densityMap_ = std::move(map);
    if (densityMap_)
        densityColours_->DeepCopy(hairvtk::MakeDensityColourMap(densityScaleTop(*densityMap_)));
    updateHeadColours_();
}

vtkScalarsToColors* HairScene::densityColourMap() const
{
    return densityColours_;
}

vtkScalarBarActor* HairScene::densityLegend() const
{
    return densityLegend_;
}

vtkPolyData* HairScene::headData() const
{
    return headData_;
}

vtkActor* HairScene::headActor() const
{
    return headActor_;
}

void HairScene::setDisplayFraction(double fraction)
{
    displayFraction_ = std::clamp(fraction, 1e-3, 1.0);
    for (const hair::Wisp& w : session_->document().wisps)
        updateHair(w.id);
    updateReference_();
}

void HairScene::setReferenceStrands(std::shared_ptr<const hair::HairStrands> strands)
{
    reference_ = std::move(strands);
    updateReference_();
}

vtkPolyData* HairScene::referenceData() const
{
    return referenceData_;
}

vtkPolyData* HairScene::referenceInteractiveData() const
{
    return referenceCoarseData_;
}

vtkActor* HairScene::referenceActor() const
{
    return referenceActor_;
}

void HairScene::setReferenceVisible(bool on)
{
    showReference_ = on;
    updateReference_();
}

void HairScene::updateReference_()
{
    if (reference_ && reference_->strand_count() > 0)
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
    showReferenceLevel_();
}

void HairScene::showReferenceLevel_()
{
    const bool have = reference_ && reference_->strand_count() > 0;
    referenceActor_->SetVisibility(have && showReference_ && !interacting_);
    referenceCoarseActor_->SetVisibility(have && showReference_ && interacting_);
}

bool HairScene::setInteracting(bool on)
{
    if (on == interacting_)
        return false;
    interacting_ = on;
    showReferenceLevel_();
    return true;
}
