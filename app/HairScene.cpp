#include "HairScene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkPoints.h>
#include <vtkUnsignedCharArray.h>
#include <vtkCamera.h>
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
#include "hair/base/units.h"
#include "hair/geometry/catmull_rom.h"
#include "hair/generation/wisp_generator.h"
#include "vtkHairConversions.h"
#include "vtkHairDepthOffset.h"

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

// How many of a wisp range's strands a display fraction draws: its prefix (a generated preview
// is exactly such a prefix).
std::uint32_t drawnStrands(const hair::HairStrands::WispRange& range, double fraction)
{
    return std::min(range.strand_count, static_cast<std::uint32_t>(std::ceil(
                                            static_cast<double>(range.strand_count) * fraction)));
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

// How far towards the eye the key strands and their control points are drawn (cm): in front of
// the hair of their own wisp, which lies within a few max offsets of the key strand, but still
// behind the head when they are behind it.
constexpr double keyEyeBiasCm = 2.5;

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

    keyLines_ = vtkSmartPointer<vtkPolyData>::New();
    keyPoints_ = vtkSmartPointer<vtkPolyData>::New();
    selectedKeyLine_ = vtkSmartPointer<vtkPolyData>::New();
    selectedKeyPoints_ = vtkSmartPointer<vtkPolyData>::New();
    keyLinesActor_ = makeActor(keyLines_);
    keyLinesActor_->GetProperty()->SetLineWidth(1.0);
    keyLinesActor_->GetProperty()->SetColor(0.3, 0.5, 1.0);
    keyPointsActor_ = makeActor(keyPoints_);
    // Squares, as the paper draws control points: small for every wisp, larger on the selected
    // one, whose key strand is drawn again over the others, thicker and red. Thin for the
    // others: the demo style has 394 key strands, which would otherwise cover its hair.
    keyPointsActor_->GetProperty()->SetPointSize(3);
    keyPointsActor_->GetProperty()->SetColor(0.2, 0.35, 1.0);
    selectedKeyLineActor_ = makeActor(selectedKeyLine_);
    selectedKeyLineActor_->GetProperty()->SetLineWidth(3.0);
    selectedKeyLineActor_->GetProperty()->SetColor(1.0, 0.3, 0.3);
    selectedKeyPointsActor_ = makeActor(selectedKeyPoints_);
    selectedKeyPointsActor_->GetProperty()->SetPointSize(7);
    selectedKeyPointsActor_->GetProperty()->SetColor(0.2, 0.35, 1.0);
    for (vtkActor* a : keyActors_())
    {
        a->GetProperty()->SetRenderPointsAsSpheres(false);
        a->GetMapper()->ScalarVisibilityOff();
        // In front of the hair around them (the hair does not bury them), behind the head.
        hairvtk::InstallEyeBias(a);
        renderer_->AddActor(a); // the selected after the others: drawn over them
    }
    selectedKeyLineActor_->PickableOff();
    selectedKeyPointsActor_->PickableOff();

    interactiveData_ = vtkSmartPointer<vtkPolyData>::New();
    interactiveActor_ = makeActor(interactiveData_);
    interactiveActor_->PickableOff();
    interactiveActor_->GetProperty()->SetLighting(false);
    interactiveActor_->SetVisibility(false);
    renderer_->AddActor(interactiveActor_);
}

HairScene::~HairScene() = default;

void HairScene::rebuild()
{
    keys_.clear();
    tints_.clear();
    keysStale_ = true;
    for (auto& [id, h] : hair_)
        renderer_->RemoveActor(h.actor);
    hair_.clear();
    if (headActor_)
        renderer_->RemoveActor(headActor_);
    selectedTriangles_.clear();
    highlightedWisp_.reset();
    densityMap_.reset(); // of the previous document's head
    interactiveStale_ = true;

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
    showHairLevel_();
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
    // The head's tints change with a wisp's triangles, colour or visibility, not with its key
    // strand: a drag step leaves the head's colours (and their upload) alone.
    const hair::Wisp* w = session_->wisp(id);
    Tint tint;
    if (w)
        tint = {w->triangles, w->colour, session_->isWispVisible(id)};
    auto [it, added] = tints_.try_emplace(id, tint);
    if (added || !(it->second == tint))
    {
        it->second = std::move(tint);
        updateHeadColours_();
    }
}

void HairScene::updateKey_(std::uint32_t id)
{
    const hair::Wisp* w = session_->wisp(id);
    if (!w)
        return;
    KeyStrand& k = keys_[id];
    k.curve = key_polyline(*w);
    k.controlPoints.clear();
    for (const auto& c : w->control_points)
        k.controlPoints.push_back(c.position);
    keysStale_ = true;
}

void HairScene::flushKeys_()
{
    if (!keysStale_)
        return;
    keysStale_ = false;
    auto linePoints = vtkSmartPointer<vtkPoints>::New();
    auto lines = vtkSmartPointer<vtkCellArray>::New();
    std::vector<glm::dvec3> selectedCurve, selectedPoints;
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto verts = vtkSmartPointer<vtkCellArray>::New();
    keyLineOwners_.clear();
    keyPointOwners_.clear();
    for (const hair::Wisp& w : session_->document().wisps)
    {
        const auto it = keys_.find(w.id);
        if (it == keys_.end() || !session_->isWispVisible(w.id))
            continue;
        const KeyStrand& k = it->second;
        if (k.curve.size() >= 2)
        {
            lines->InsertNextCell(static_cast<int>(k.curve.size()));
            for (const glm::dvec3& p : k.curve)
                lines->InsertCellPoint(linePoints->InsertNextPoint(p.x, p.y, p.z));
            keyLineOwners_.push_back(w.id);
        }
        if (highlightedWisp_ && *highlightedWisp_ == w.id)
        {
            selectedCurve = k.curve;
            selectedPoints = k.controlPoints;
        }
        for (std::size_t i = 0; i < k.controlPoints.size(); ++i)
        {
            const glm::dvec3& p = k.controlPoints[i];
            const vtkIdType v = points->InsertNextPoint(p.x, p.y, p.z);
            verts->InsertNextCell(1, &v);
            keyPointOwners_.emplace_back(w.id, static_cast<std::uint32_t>(i));
        }
    }
    keyLines_->Initialize();
    keyLines_->SetPoints(linePoints);
    keyLines_->SetLines(lines);
    keyPoints_->Initialize();
    keyPoints_->SetPoints(points);
    keyPoints_->SetVerts(verts);
    selectedKeyLine_->ShallowCopy(hairvtk::MakePolyline(selectedCurve));
    selectedKeyPoints_->ShallowCopy(hairvtk::MakeVertices(selectedPoints));
    for (vtkActor* a : keyActors_())
        a->SetVisibility(showKeys_);
}

vtkActor* HairScene::keyLinesActor()
{
    flushKeys_();
    return keyLinesActor_;
}

vtkActor* HairScene::keyPointsActor()
{
    flushKeys_();
    return keyPointsActor_;
}

std::optional<std::pair<std::uint32_t, std::size_t>>
HairScene::keyPointOwner(long long pointId) const
{
    if (pointId < 0 || static_cast<std::size_t>(pointId) >= keyPointOwners_.size())
        return std::nullopt;
    const auto& [wisp, index] = keyPointOwners_[static_cast<std::size_t>(pointId)];
    return std::make_pair(wisp, static_cast<std::size_t>(index));
}

std::optional<std::uint32_t> HairScene::keyLineOwner(long long cellId) const
{
    if (cellId < 0 || static_cast<std::size_t>(cellId) >= keyLineOwners_.size())
        return std::nullopt;
    return keyLineOwners_[static_cast<std::size_t>(cellId)];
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
    ++hairVersion_;
    // Built when first drawn (buildHair_): switching the preview off, opening a style or a new
    // seed changes every wisp, and building all of them at once held the window for a second.
    HairActor& h = it->second;
    h.stale = true;
    h.points = 0;
    h.bounds = {1.0f, -1.0f, 1.0f, -1.0f, 1.0f, -1.0f};
    const hair::HairStrands& all = session_->strands(id);
    for (const auto& range : all.wisps)
    {
        const std::uint32_t keep = drawnStrands(range, displayFraction_);
        for (std::uint32_t k = 0; k < keep; ++k)
        {
            const std::size_t s = range.first_strand + k;
            const std::size_t n = all.strand_size(s);
            const float* p = all.strand_points(s);
            for (std::size_t i = 0; i < n; ++i)
                for (int c = 0; c < 3; ++c)
                {
                    const float v = p[3 * i + c];
                    if (h.bounds[2 * c] > h.bounds[2 * c + 1])
                        h.bounds[2 * c] = h.bounds[2 * c + 1] = v;
                    h.bounds[2 * c] = std::min(h.bounds[2 * c], v);
                    h.bounds[2 * c + 1] = std::max(h.bounds[2 * c + 1], v);
                }
            h.points += n;
        }
    }
    // A drag changes only the wisp drawn in full: the interactive level of the others stays.
    if (!(interactiveExcludes_ && *interactiveExcludes_ == id))
        interactiveStale_ = true;
    showHairLevel_();
}

void HairScene::buildHair_(std::uint32_t id, HairActor& h)
{
    if (!h.stale)
        return;
    h.stale = false;
    const hair::HairStrands& all = session_->strands(id);
    if (displayFraction_ >= 1.0)
    {
        hairvtk::MakeStrandsPolyData(all, h.data);
        shadeHair_(all, h.data, h.actor);
    }
    else
    {
        // The prefix of every wisp range: copies only the strands that are drawn.
        hair::HairStrands shown;
        shown.strand_offsets.push_back(0);
        for (const auto& range : all.wisps)
        {
            const std::uint32_t keep = drawnStrands(range, displayFraction_);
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
        hairvtk::MakeStrandsPolyData(shown, h.data);
        shadeHair_(shown, h.data, h.actor);
    }
    h.data->Modified();
}

void HairScene::buildHair(const std::vector<vtkActor*>& actors)
{
    for (auto& [id, h] : hair_)
        if (h.stale && std::find(actors.begin(), actors.end(), h.actor.Get()) != actors.end())
            buildHair_(id, h);
}

void HairScene::buildShownHair_()
{
    for (auto& [id, h] : hair_)
        if (h.actor->GetVisibility())
            buildHair_(id, h);
}

void HairScene::addHairBounds(double bounds[6]) const
{
    for (const auto& [id, h] : hair_)
    {
        if (!isHairShown_(id) || h.bounds[0] > h.bounds[1])
            continue;
        for (int c = 0; c < 3; ++c)
        {
            if (bounds[2 * c] > bounds[2 * c + 1])
            {
                bounds[2 * c] = h.bounds[2 * c];
                bounds[2 * c + 1] = h.bounds[2 * c + 1];
            }
            bounds[2 * c] = std::min(bounds[2 * c], static_cast<double>(h.bounds[2 * c]));
            bounds[2 * c + 1] =
                std::max(bounds[2 * c + 1], static_cast<double>(h.bounds[2 * c + 1]));
        }
    }
}

vtkPolyData* HairScene::hairData(std::uint32_t id)
{
    const auto it = hair_.find(id);
    if (it == hair_.end())
        return nullptr;
    buildHair_(id, it->second);
    return it->second.data;
}

void HairScene::removeWisp(std::uint32_t id)
{
    keys_.erase(id);
    tints_.erase(id);
    ++hairVersion_;
    keysStale_ = true;
    if (auto it = hair_.find(id); it != hair_.end())
    {
        renderer_->RemoveActor(it->second.actor);
        hair_.erase(it);
    }
    if (highlightedWisp_ && *highlightedWisp_ == id)
        highlightedWisp_.reset();
    interactiveStale_ = true;
    updateHeadColours_();
    showHairLevel_();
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
    keysStale_ = true; // its key strand's colour
    if (previous != id)
        interactiveStale_ = true; // the wisp drawn in full is left out of it
    updateHeadColours_();
    showHairLevel_();
}

void HairScene::setScalpVisible(bool on)
{
    showScalp_ = on;
    updateHeadColours_();
}

void HairScene::setKeyStrandsVisible(bool on)
{
    showKeys_ = on;
    keysStale_ = true;
}

void HairScene::setHairVisible(bool on)
{
    showHair_ = on;
    interactiveStale_ = true;
    ++hairVersion_;
    showHairLevel_();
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
    interactiveStale_ = true;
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
    showHairLevel_();
    return true;
}

bool HairScene::isHairShown_(std::uint32_t id) const
{
    return showHair_ && session_->isWispVisible(id);
}

void HairScene::prepareFrame()
{
    flushKeys_();
    updateEyeBias_();
    if (interacting_)
    {
        buildInteractiveHair_();
        showHairLevel_();
    }
    buildShownHair_();
}

void HairScene::updateEyeBias_()
{
    const double bias = session_->hasHead()
                            ? hair::to_head_units(keyEyeBiasCm, session_->head().units())
                            : keyEyeBiasCm;
    for (vtkActor* a : keyActors_())
        hairvtk::SetEyeBias(a, renderer_->GetActiveCamera(), bias);
}

void HairScene::showHairLevel_()
{
    for (auto& [id, h] : hair_)
    {
        const bool inFull = !interacting_ || (highlightedWisp_ && *highlightedWisp_ == id);
        h.actor->SetVisibility(isHairShown_(id) && inFull);
    }
    interactiveActor_->SetVisibility(interacting_ && showHair_ &&
                                     interactiveData_->GetNumberOfPoints() > 0);
}

void HairScene::setInteractivePointBudget(std::size_t points)
{
    interactiveBudget_ = std::max(points, minimumInteractivePoints);
}

vtkPolyData* HairScene::interactiveHairData()
{
    prepareFrame();
    return interactiveData_;
}

std::array<vtkActor*, 4> HairScene::keyActors_() const
{
    return {keyLinesActor_.Get(), keyPointsActor_.Get(), selectedKeyLineActor_.Get(),
            selectedKeyPointsActor_.Get()};
}

std::size_t HairScene::drawnHairPoints() const
{
    std::size_t points = 0;
    if (interacting_)
    {
        if (interactiveActor_->GetVisibility())
            points += static_cast<std::size_t>(interactiveData_->GetNumberOfPoints());
    }
    for (const auto& [id, h] : hair_)
        if (h.actor->GetVisibility())
            points += h.points;
    return points;
}

void HairScene::buildInteractiveHair_()
{
    // Rebuilt when the hair changed or the budget moved by more than a quarter: a steady frame
    // time keeps the same polydata (nothing uploaded again).
    const double ratio =
        interactiveBuiltBudget_ > 0
            ? static_cast<double>(interactiveBudget_) / static_cast<double>(interactiveBuiltBudget_)
            : 0.0;
    if (!interactiveStale_ && ratio > 0.75 && ratio < 1.25)
        return;
    interactiveStale_ = false;
    interactiveBuiltBudget_ = interactiveBudget_;
    interactiveExcludes_ = highlightedWisp_;

    // The strands drawn in full of every shown wisp but the excluded one.
    std::size_t fullPoints = 0;
    for (const auto& [id, h] : hair_)
        if (isHairShown_(id) && !(interactiveExcludes_ && *interactiveExcludes_ == id))
            fullPoints += h.points;
    const double budget = static_cast<double>(interactiveBudget_);
    // Fewer points per strand before fewer strands, down to half: the shape of each wisp reads
    // from more, coarser strands better than from a few exact ones.
    const std::size_t step = fullPoints > 4 * interactiveBudget_ ? 2 : 1;
    const double keep =
        fullPoints == 0
            ? 0.0
            : std::min(1.0, budget * static_cast<double>(step) / static_cast<double>(fullPoints));

    hair::HairStrands subset;
    subset.strand_offsets.push_back(0);
    subset.points.reserve(std::min<std::size_t>(fullPoints, 2 * interactiveBudget_) * 3);
    for (const hair::Wisp& w : session_->document().wisps)
    {
        if (!isHairShown_(w.id) || (interactiveExcludes_ && *interactiveExcludes_ == w.id))
            continue;
        const hair::HairStrands& all = session_->strands(w.id);
        for (const auto& range : all.wisps)
        {
            const auto count = static_cast<std::uint32_t>(std::min<double>(
                range.strand_count,
                std::ceil(static_cast<double>(drawnStrands(range, displayFraction_)) * keep)));
            auto copy = range;
            copy.first_strand = static_cast<std::uint32_t>(subset.lengths.size());
            copy.strand_count = count;
            subset.wisps.push_back(copy);
            for (std::uint32_t k = 0; k < count; ++k)
            {
                const std::size_t s = range.first_strand + k;
                const float* p = all.strand_points(s);
                const std::size_t n = all.strand_size(s);
                for (std::size_t i = 0; i < n; i += step)
                    subset.points.insert(subset.points.end(), p + 3 * i, p + 3 * i + 3);
                if (n > 0 && (n - 1) % step != 0) // the tip always
                    subset.points.insert(subset.points.end(), p + 3 * (n - 1), p + 3 * n);
                subset.strand_offsets.push_back(
                    static_cast<std::uint32_t>(subset.points.size() / 3));
                subset.lengths.push_back(all.lengths[s]);
            }
        }
    }
    hairvtk::MakeStrandsPolyData(subset, interactiveData_);
    shadeHair_(subset, interactiveData_, interactiveActor_);
    interactiveData_->Modified();
}

std::vector<std::vector<vtkActor*>> HairScene::fullDetailGroups(std::size_t points) const
{
    std::vector<std::vector<vtkActor*>> groups;
    std::size_t inGroup = 0;
    for (const hair::Wisp& w : session_->document().wisps)
    {
        const auto it = hair_.find(w.id);
        if (it == hair_.end() || !isHairShown_(w.id))
            continue;
        const std::size_t n = it->second.points;
        if (n == 0)
            continue;
        if (groups.empty() || inGroup + n > points)
        {
            groups.emplace_back();
            inGroup = 0;
        }
        groups.back().push_back(it->second.actor);
        inGroup += n;
    }
    return groups;
}

void HairScene::setShading(const hairvtk::HairShadingSettings& settings)
{
    const hairvtk::HairShadingSettings s = settings.Clamped();
    const bool modeChanged = s.mode != shading_.mode;
    shading_ = s;
    if (modeChanged)
    {
        // The shading arrays are there only while lit: rebuild the hair polydata.
        for (const hair::Wisp& w : session_->document().wisps)
            updateHair(w.id);
        interactiveStale_ = true;
        return;
    }
    const hairvtk::HairVolume volume = hairVolume_();
    for (auto& [id, h] : hair_)
        hairvtk::HairStrandShading::Apply(h.actor, shading_, volume);
    hairvtk::HairStrandShading::Apply(interactiveActor_, shading_, volume);
}

void HairScene::shadeHair_(const hair::HairStrands& drawn, vtkPolyData* data, vtkActor* actor)
{
    if (shading_.mode == hairvtk::HairShadingSettings::Mode::Lit)
        hairvtk::AddStrandShadingAttributes(drawn, data);
    else
        hairvtk::RemoveStrandShadingAttributes(data);
    hairvtk::HairStrandShading::Apply(actor, shading_, hairVolume_());
}

hairvtk::HairVolume HairScene::hairVolume_() const
{
    // The head's bounding sphere, a little larger for the hair over it.
    hairvtk::HairVolume volume;
    if (!headData_ || headData_->GetNumberOfPoints() == 0)
        return volume;
    double b[6];
    headData_->GetBounds(b);
    volume.centre = {0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])};
    volume.radius = 0.6 * std::max({b[1] - b[0], b[3] - b[2], b[5] - b[4]});
    return volume;
}
