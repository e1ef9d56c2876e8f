#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>
#include <vtkSmartPointer.h>

#include "vtkHairStrandShading.h"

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

    //! How the generated hair is drawn (View > Hair Shading; hairvtk::HairStrandShading): applied
    //! to every wisp's hair actor now and to those made later. Lit fills the strands' shading
    //! arrays (hairvtk::AddStrandShadingAttributes) as each wisp's polydata is built; switching
    //! the mode rebuilds the hair polydata, other changes only set uniforms.
    void setShading(const hairvtk::HairShadingSettings& settings);
    const hairvtk::HairShadingSettings& shading() const { return shading_; }

    //! As HairView::setReferenceStrands.
    void setReferenceStrands(std::shared_ptr<const hair::HairStrands> strands);
    vtkPolyData* referenceData() const;
    vtkPolyData* referenceInteractiveData() const;
    vtkActor* referenceActor() const;
    //! Draws at the interactive level of detail (on) or in full (off); returns whether that
    //! changed. Interactive: the generated hair of every wisp but the highlighted one is one
    //! polydata of about interactivePointBudget() points (a prefix of each wisp's drawn strands,
    //! every second point of each strand when that alone would leave fewer than a quarter of
    //! them), the highlighted wisp is drawn in full, and the reference hair at its own coarse
    //! level. In full: every wisp's strands at the display fraction.
    bool setInteracting(bool on);
    bool isInteracting() const { return interacting_; }
    //! Points the interactive level of detail may draw (the view sets it from the measured frame
    //! time); at least minimumInteractivePoints.
    void setInteractivePointBudget(std::size_t points);
    std::size_t interactivePointBudget() const { return interactiveBudget_; }
    static constexpr std::size_t minimumInteractivePoints = 2000;
    //! Brings the interactive level of detail up to date before a frame (the view calls it as
    //! each frame starts, whoever asked for the frame); nothing to do in full.
    void prepareFrame();
    //! The interactive level of detail's polydata (built when first drawn after a change).
    vtkPolyData* interactiveHairData();
    //! Generated-hair points the last prepared frame draws in the current mode.
    std::size_t drawnHairPoints() const;
    //! Counts the changes of the full level's hair (a wisp's strands, removed, hidden): the
    //! view's refinement goes on across frames while it stays.
    std::uint64_t hairVersion() const { return hairVersion_; }
    //! Builds the polydata of these hair actors where it is stale (before a group is drawn;
    //! a frame builds what it shows itself, prepareFrame).
    void buildHair(const std::vector<vtkActor*>& actors);
    //! Grows `bounds` (xmin, xmax, ymin, ymax, zmin, zmax; empty when xmin > xmax) by the hair
    //! shown in full, whether or not its polydata is built yet.
    void addHairBounds(double bounds[6]) const;
    //! A wisp's full-level hair polydata, built first (tests).
    vtkPolyData* hairData(std::uint32_t id);
    //! The visible hair actors of the full level, in groups of about `points` points each (a
    //! wisp is never split): the view draws them one group a frame, so that drawing everything
    //! never holds the window for longer than a frame.
    std::vector<std::vector<vtkActor*>> fullDetailGroups(std::size_t points) const;

    //! The head's polydata (one cell per head triangle) and actor; null before rebuild().
    vtkPolyData* headData() const;
    vtkActor* headActor() const;
    //! Every shown wisp's key strand, as one actor of thin blue lines and one of small control
    //! points (HairView picks them), the highlighted wisp's drawn again over them, thick and red
    //! with larger points; brought up to date first.
    vtkActor* keyLinesActor();
    vtkActor* keyPointsActor();
    //! The wisp and control point of a point of keyPointsActor(), the wisp of a line of
    //! keyLinesActor(); nothing for an id out of range.
    std::optional<std::pair<std::uint32_t, std::size_t>> keyPointOwner(long long pointId) const;
    std::optional<std::uint32_t> keyLineOwner(long long cellId) const;

private:
    void updateHeadColours_();
    void updateKey_(std::uint32_t id);
    void updateReference_();
    void showReferenceLevel_();
    //! Every hair actor's visibility for the mode, the layers and the wisps shown.
    void showHairLevel_();
    bool isHairShown_(std::uint32_t id) const;
    void buildInteractiveHair_();
    //! The key strands' depth offset towards the eye, for this frame's clipping range.
    void updateEyeBias_();
    //! After a wisp's hair polydata is built from `drawn`: its shading arrays and shaders.
    void shadeHair_(const hair::HairStrands& drawn, vtkPolyData* data, vtkActor* actor);
    hairvtk::HairVolume hairVolume_() const;

    StyleSession* session_;
    vtkRenderer* renderer_;
    vtkSmartPointer<vtkPolyData> headData_;
    vtkSmartPointer<vtkActor> headActor_;
    //! One wisp's key strand as drawn: its sampled curve and its control points.
    struct KeyStrand
    {
        std::vector<glm::dvec3> curve, controlPoints;
    };
    std::map<std::uint32_t, KeyStrand> keys_;
    //! One polydata of lines and one of points for all key strands: one draw call each, where
    //! one actor per wisp cost a draw call per wisp (on software OpenGL 150 ms a frame for the
    //! demo style's 394 wisps).
    vtkSmartPointer<vtkPolyData> keyLines_, keyPoints_;
    vtkSmartPointer<vtkActor> keyLinesActor_, keyPointsActor_;
    vtkSmartPointer<vtkPolyData> selectedKeyLine_, selectedKeyPoints_;
    vtkSmartPointer<vtkActor> selectedKeyLineActor_, selectedKeyPointsActor_;
    std::vector<std::uint32_t> keyLineOwners_;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> keyPointOwners_;
    bool keysStale_{true};
    //! What of a wisp tints the head, as last drawn.
    struct Tint
    {
        std::vector<std::uint32_t> triangles;
        std::array<float, 3> colour{};
        bool visible{false};
        bool operator==(const Tint&) const = default;
    };
    std::map<std::uint32_t, Tint> tints_;
    std::uint64_t hairVersion_{0};
    void flushKeys_();
    struct HairActor
    {
        vtkSmartPointer<vtkPolyData> data;
        vtkSmartPointer<vtkActor> actor;
        std::size_t points{0}; //!< points drawn in full (known before the polydata is built)
        bool stale{true};      //!< the polydata is to be built before it is drawn
        std::array<float, 6> bounds{1.0f, -1.0f, 1.0f, -1.0f, 1.0f, -1.0f}; //!< of those points
    };
    void buildHair_(std::uint32_t id, HairActor& h);
    //! The four key strand actors (all wisps' lines and points, the selected wisp's).
    std::array<vtkActor*, 4> keyActors_() const;
    //! Builds every visible hair actor's polydata that is stale (before a frame draws them).
    void buildShownHair_();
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
    std::size_t interactiveBudget_{40000};
    vtkSmartPointer<vtkPolyData> interactiveData_;
    vtkSmartPointer<vtkActor> interactiveActor_;
    bool interactiveStale_{true};
    std::optional<std::uint32_t> interactiveExcludes_; //!< the wisp drawn in full when built
    std::size_t interactiveBuiltBudget_{0};
    hairvtk::HairShadingSettings shading_;
};
