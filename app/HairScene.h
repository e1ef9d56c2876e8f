#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include <vtkSmartPointer.h>

namespace hair {
struct HairStrands;
struct RootDensityMap;
} // namespace hair

class StyleSession;
class vtkActor;
class vtkColorTransferFunction;
class vtkPolyData;
class vtkRenderer;
class vtkScalarBarActor;
class vtkScalarsToColors;

//! What the 3D view draws of the session, and nothing of how the user acts on it: the head (the
//! scalp brown, each visible wisp's triangles in its colour, the highlighted wisp's lighter, the
//! selected triangles orange; or the root density map with its legend), each wisp's key strand
//! (its sampled curve, and its control points as squares) and generated hair at the level of
//! detail, and the reference hair with its interactive level of detail. HairView owns the
//! interaction (tools, picking, the handle and arrows, the camera), forwards the session's
//! changes here and tells the scene what is selected. No call renders: the view does.
class HairScene
{
public:
    static constexpr double referenceColour[3] = {0.20, 0.90, 0.95};
    static constexpr std::size_t referenceInteractivePoints = 100000;

    //! One wisp's key strand (HairView picks its actors).
    struct KeyActors
    {
        vtkSmartPointer<vtkPolyData> lines, points;
        vtkSmartPointer<vtkActor> linesActor, pointsActor;
    };

    //! Adds the density legend and the reference hair's actors to `renderer` (the view's, which
    //! outlives the scene); rebuild() adds the rest.
    HairScene(StyleSession* session, vtkRenderer* renderer);
    ~HairScene();
    HairScene(const HairScene&) = delete;
    HairScene& operator=(const HairScene&) = delete;

    //! An actor drawing `data` through a mapper of its own.
    static vtkSmartPointer<vtkActor> makeActor(vtkPolyData* data);

    //! Everything anew for the session's document and head (a new document): the head, every
    //! wisp's key strand and hair. Clears the highlight and the root density map (of the previous
    //! head).
    void rebuild();
    //! A wisp added, changed, shown or hidden: its key strand, its hair and the head's tints.
    void updateWisp(std::uint32_t id);
    //! A wisp's strands changed.
    void updateHair(std::uint32_t id);
    void removeWisp(std::uint32_t id);

    //! Drawn as selected: these scalp triangles in the selection colour, this wisp's tint lighter
    //! and its key strand red.
    void setSelectedTriangles(const std::vector<std::uint32_t>& triangles);
    void setHighlightedWisp(std::optional<std::uint32_t> id);

    // Layers.
    void setScalpVisible(bool on);
    void setKeyStrandsVisible(bool on);
    void setHairVisible(bool on);
    bool isHairVisible() const { return showHair_; }
    void setReferenceVisible(bool on);
    bool isReferenceVisible() const { return showReference_; }

    //! As HairView::setDensityMapVisible and HairView::setRootDensityMap.
    void setDensityMapVisible(bool on);
    bool isDensityMapVisible() const { return densityMapOn_; }
    void setRootDensityMap(std::shared_ptr<const hair::RootDensityMap> map);
    const hair::RootDensityMap* rootDensityMap() const { return densityMap_.get(); }
    vtkScalarsToColors* densityColourMap() const;
    //! The fraction of the rooted scalp area whose density the density map's scale reaches.
    static constexpr double kDensityScaleAreaFraction = 0.95;
    //! The top of the density map's colour scale (and legend) for `map`: the round number (1,
    //! 1.2, 1.5, 2, 2.5, 3, 4, 5, 6 or 8 times a power of ten) at or above the density that
    //! kDensityScaleAreaFraction of the area of the triangles with roots is under; denser
    //! triangles clamp to the top colour. 1 for a map without roots.
    static double densityScaleTop(const hair::RootDensityMap& map);
    vtkScalarBarActor* densityLegend() const;

    //! As HairView::setDisplayFraction.
    void setDisplayFraction(double fraction);
    double displayFraction() const { return displayFraction_; }

    //! As HairView::setReferenceStrands.
    void setReferenceStrands(std::shared_ptr<const hair::HairStrands> strands);
    vtkPolyData* referenceData() const;
    vtkPolyData* referenceInteractiveData() const;
    vtkActor* referenceActor() const;
    //! Draws the reference at its interactive level of detail (on) or at rest; returns whether
    //! that changed.
    bool setInteracting(bool on);
    bool isInteracting() const { return interacting_; }

    //! The head's polydata (one cell per head triangle) and actor; null before rebuild().
    vtkPolyData* headData() const;
    vtkActor* headActor() const;
    const std::map<std::uint32_t, KeyActors>& keys() const { return keys_; }

private:
    void updateHeadColours_();
    void updateKey_(std::uint32_t id);
    void updateReference_();
    void showReferenceLevel_();

    StyleSession* session_;
    vtkRenderer* renderer_;
    vtkSmartPointer<vtkPolyData> headData_;
    vtkSmartPointer<vtkActor> headActor_;
    std::map<std::uint32_t, KeyActors> keys_;
    struct HairActor
    {
        vtkSmartPointer<vtkPolyData> data;
        vtkSmartPointer<vtkActor> actor;
    };
    std::map<std::uint32_t, HairActor> hair_;
    std::vector<std::uint32_t> selectedTriangles_;
    std::optional<std::uint32_t> highlightedWisp_;
    bool densityMapOn_{false};
    std::shared_ptr<const hair::RootDensityMap> densityMap_;
    vtkSmartPointer<vtkColorTransferFunction> densityColours_;
    vtkSmartPointer<vtkScalarBarActor> densityLegend_;
    double displayFraction_{1.0};
    bool showScalp_{true}, showKeys_{true}, showHair_{true};
    std::shared_ptr<const hair::HairStrands> reference_;
    vtkSmartPointer<vtkPolyData> referenceData_, referenceCoarseData_;
    vtkSmartPointer<vtkActor> referenceActor_, referenceCoarseActor_;
    bool showReference_{true};
    bool interacting_{false};
};
