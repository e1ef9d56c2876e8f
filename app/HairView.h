#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include <QWidget>

#include <vtkSmartPointer.h>

#include "HairScene.h"
#include "hair/style/brushes.h"
#include "hair/style/styling_frame.h"

namespace hair {
struct HairStrands;
struct RootDensityMap;
} // namespace hair

class QTimer;
class QVTKOpenGLNativeWidget;
class StyleSession;
class ViewRefresh;
class vtkActor;
class vtkCallbackCommand;
class vtkGenericOpenGLRenderWindow;
class vtkHandleWidget;
class vtkHairAxisPointPlacer;
class vtkHairScalpPicker;
class vtkHairStylingAxes;
class vtkObject;
class vtkPointHandleRepresentation3D;
class vtkPolyData;
class vtkRenderer;
class vtkPointPicker;
class vtkCellPicker;
class vtkScalarBarActor;
class vtkScalarsToColors;

//! The 3D view: the head (scalp brown, selection darker, wisps tinted), key strands with their
//! control points as squares, generated hair in each wisp's colour, the styling arrows and the
//! axis-constrained handle at the selected control point. Mouse: left drag rotates, middle pans,
//! wheel zooms (VTK trackball camera); in the triangle tool a click selects a scalp triangle
//! (shift adds, ctrl removes, alt-drag paints with the brush); in the key strand tool a click
//! selects a wisp by its key strand or triangles, a control point by its square, a yellow arrow
//! makes it active, a drag of the red arrow turns it about the other arrow that points most
//! nearly at the viewer (Shift: in 15 degree steps), and the handle drags the point along the
//! active arrow (Ctrl held when the drag starts: freely in the plane through the point facing
//! the camera, under the cursor). A drag keeps the active arrow where it is: the point's frame
//! is carried over each move (StyleSession::moveControlPoint's keepAxis), so from drag to drag
//! the arrows stay continuous instead of being recomputed from the moved key strand. With
//! proportional editing on (setProportionalEditing) a drag moves the point's neighbours along
//! the key strand with it, by hair::edit::proportional_move of the positions at the drag's start
//! within the radius; every drag is one undo step.
//!
//! What is drawn (the actors and their data) is the view's HairScene; the view itself is the
//! interaction: tools, picking, the handle and arrows, the camera and the mouse and keys.
class HairView : public QWidget
{
    Q_OBJECT

public:
    enum class Tool
    {
        SelectTriangles,
        EditKeyStrand,
        Brush //!< grooming brushes: a drag combs, lengthens or smooths the key strands under it
    };
    enum class CameraView
    {
        Front,
        Side,
        Top,
        Back
    };

    explicit HairView(StyleSession* session, QWidget* parent = nullptr);
    ~HairView() override;

    //! Whether the default OpenGL context is Mesa's software rasterizer (llvmpipe, softpipe,
    //! swrast: a VM, a remote desktop, Xvfb); checked once. The view then draws without
    //! multisampling.
    static bool isSoftwareOpenGL();

    void setTool(Tool tool);
    Tool tool() const { return tool_; }

    // Selection.
    const std::vector<std::uint32_t>& selectedTriangles() const { return selection_; }
    void setSelectedTriangles(std::vector<std::uint32_t> triangles);
    std::optional<std::uint32_t> selectedWisp() const { return selectedWisp_; }
    void selectWisp(std::optional<std::uint32_t> id);
    std::optional<std::size_t> selectedControlPoint() const { return selectedPoint_; }
    void selectControlPoint(std::optional<std::size_t> index);
    hair::StylingAxis activeAxis() const { return activeAxis_; }
    void setActiveAxis(hair::StylingAxis axis);
    //! Proportional editing (Blender's): a handle drag moves the control points within
    //! proportionalRadius (cm of arc length along the key strand) with the dragged one, by a
    //! smooth falloff. Off by default.
    void setProportionalEditing(bool on);
    bool isProportionalEditing() const { return proportional_; }
    //! The radius in cm on every head (converted to head units at each drag); at least 0.01.
    void setProportionalRadius(double radius);
    double proportionalRadius() const { return proportionalRadius_; }
    //! The triangle brush's radius in cm on every head (converted to head units when it picks).
    double brushRadius() const { return brushRadius_; }
    void setBrushRadius(double radius);

    // Grooming brushes (the Brush tool, issue 13). A drag is one stroke and one undo step: each
    // mouse move is a hair::edit::brush_step over the visible wisps, through this view's camera
    // (screen radius: brushRadius() cm at the depth of the head under the cursor), the moved
    // control points kept StyleSession::brushHeadMargin() outside the head (HeadVolume::push_out), points
    // on the far side of the head out of reach; linked twins follow (live symmetry).
    void setBrushKind(hair::edit::BrushKind kind);
    hair::edit::BrushKind brushKind() const { return brushKind_; }
    //! In (0, 1]: the weight at the brush's centre.
    void setBrushStrength(double strength);
    double brushStrength() const { return brushStrength_; }
    //! One brush step from display position `from` to `to` (VTK display pixels), as a mouse move
    //! of a stroke does (`invert`: Ctrl held, Length shrinks); returns whether it changed
    //! anything. Tests and benchmarks drive it directly.
    bool brushStep(const double from[2], const double to[2], bool invert, bool dragging);
    //! The brush's radius in display pixels at display position (x, y).
    double brushRadiusPixels(int x, int y);

    //! Figure 6 of the paper: the next left click on a wisp (a control point, its key strand or
    //! one of its triangles), in either tool, is reported through wispPicked instead of selecting
    //! anything. A click that hits no wisp, or Esc, cancels.
    void armWispPick();
    bool isWispPickArmed() const { return pickArmed_; }
    //! The wisp under a display position (control point, key strand line or triangle), if any.
    std::optional<std::uint32_t> wispAt(int displayX, int displayY);

    // Layers.
    void setScalpVisible(bool on);
    void setKeyStrandsVisible(bool on);
    void setHairVisible(bool on);
    bool isHairVisible() const { return scene_->isHairVisible(); }

    //! Colour the scalp by root density (View > Colour Scalp by Root Density): each triangle of
    //! the map set by setRootDensityMap in the colour of its strands per cm^2
    //! (hairvtk::MakeDensityColourMap over [0, a round number at or above the map's largest
    //! density]), with a colour legend; wisp tints and the scalp brown give way to it.
    void setDensityMapVisible(bool on);
    bool isDensityMapVisible() const { return scene_->isDensityMapVisible(); }
    //! The root density map to show (hair::style_root_density_map of the strands drawn, from the
    //! statistics); null clears it. A new document clears it too.
    void setRootDensityMap(std::shared_ptr<const hair::RootDensityMap> map);
    const hair::RootDensityMap* rootDensityMap() const { return scene_->rootDensityMap(); }
    //! The colour map and legend of the density map (tests read colours through them).
    vtkScalarsToColors* densityColourMap() const;
    vtkScalarBarActor* densityLegend() const;
    //! The head's polydata: one cell per head triangle, colours in hairvtk::ColoursArrayName.
    vtkPolyData* headData() const;

    //! Reference hair (File > Import Reference Hair...): polylines in their own colour
    //! (referenceColour, not a wisp's), drawn over the head in the head's unit and frame; null
    //! removes them. At the preview level of detail (setDisplayFraction f < 1) every
    //! round(1 / f)-th strand is drawn (a file's strand order may follow the scalp, so a prefix
    //! would cover part of the head); while the camera moves (a drag or the wheel) every k-th of those,
    //! k = ceil(points drawn / referenceInteractivePoints) (so about that many points for strands of
    //! similar size), and all again when it stops.
    void setReferenceStrands(std::shared_ptr<const hair::HairStrands> strands);
    void setReferenceVisible(bool on);
    bool isReferenceVisible() const { return scene_->isReferenceVisible(); }
    //! The reference's polylines as drawn at rest, and while the camera moves (tests count them).
    vtkPolyData* referenceData() const;
    vtkPolyData* referenceInteractiveData() const;
    vtkActor* referenceActor() const;
    //! Whether the camera is being moved now (the interactive level of detail is drawn).
    bool isInteracting() const { return scene_->isInteracting(); }
    //! Switches to (or from) the interactive level of detail, as a camera drag does.
    void setInteracting(bool on);
    static constexpr auto& referenceColour = HairScene::referenceColour;
    static constexpr std::size_t referenceInteractivePoints = HairScene::referenceInteractivePoints;

    //! How the generated hair is drawn (HairScene::setShading), then redraws.
    void setHairShading(const hairvtk::HairShadingSettings& settings);
    const hairvtk::HairShadingSettings& hairShading() const { return scene_->shading(); }

    //! Draw only the first `fraction` of each wisp's strands (the preview level of detail: a
    //! generated preview is exactly such a prefix, so nothing is regenerated). 1 = all.
    void setDisplayFraction(double fraction);
    double displayFraction() const { return scene_->displayFraction(); }

    // Camera.
    void setCameraView(CameraView view);
    void resetCamera();
    //! Moves the camera, keeping its direction, to frame what is selected: the selected control
    //! point with its arrows (close up), else the selected wisp's key strand and triangles, else
    //! the selected triangles. Returns false (camera unchanged) when nothing is selected.
    bool frameSelection();

    //! Grabs the rendered frame.
    QImage grabImage();
    //! The widget VTK renders into (tests convert positions through it).
    QVTKOpenGLNativeWidget* vtkWidget() const { return vtkWidget_; }
    vtkRenderer* renderer() const;
    //! Where the drag handle is (world coordinates; tests and benchmarks aim at it).
    void handlePosition(double world[3]) const;
    //! The styling arrows at the selected control point (tests aim clicks at them).
    vtkHairStylingAxes* stylingAxes() const;
    //! Draws what changed: one frame now while interacting, else the full detail over a few
    //! frames (ViewRefresh), the first now.
    void render();
    //! Draws everything in full now, in one frame (screenshots, tests).
    void finishDrawing();
    //! What is drawn (tests look at its levels of detail).
    HairScene* scene() const { return scene_.get(); }
    //! How frames are drawn: the level of detail's budget, frame times, the full-detail signal.
    ViewRefresh* refresh() const;

signals:
    void selectionChanged();
    void wispSelected(std::optional<std::uint32_t> id);
    void controlPointSelected(std::optional<std::size_t> index);
    void activeAxisChanged(hair::StylingAxis axis);
    void wispPicked(std::uint32_t id);
    void wispPickCancelled();
    //! A short description of what the current tool expects next, for the status bar.
    void hint(const QString& text);

protected:
    //! Tab and Shift+Tab in the view cycle the active arrow and keep the keyboard focus in the
    //! view (Qt would move it on to the next widget, so that the next Tab missed the view).
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    void rebuildAll_();
    //! One frame once the current event is handled, however many changes ask for it.
    void requestRender_();
    //! The camera's clipping range around everything drawn, built or not.
    void resetClippingRange_();
    QTimer* frameTimer_{nullptr};
    //! Back to rest once the event that ends an interaction has been handled.
    void endInteractionSoon_();
    void updateWisp_(std::uint32_t id);
    void removeWisp_(std::uint32_t id);
    void updateAxesAndHandle_();
    void emitHint_();
    void placeCamera_(CameraView view);
    void placeDefaultCamera_();
    //! The wisp and control point whose square is under a display position, if any.
    std::optional<std::pair<std::uint32_t, std::size_t>> pickControlPoint_(int x, int y);
    //! The wisp whose key strand line is under a display position, if any.
    std::optional<std::uint32_t> pickKeyLine_(int x, int y);
    static void onCameraInteraction_(vtkObject*, unsigned long event, void* self, void*);

    static void onLeftPress_(vtkObject*, unsigned long, void* self, void*);
    static void onMouseMove_(vtkObject*, unsigned long, void* self, void*);
    static void onLeftRelease_(vtkObject*, unsigned long, void* self, void*);
    static void onKeyPress_(vtkObject*, unsigned long, void* self, void*);
    static void onHandleStart_(vtkObject*, unsigned long, void* self, void*);
    static void onHandleInteraction_(vtkObject*, unsigned long, void* self, void*);
    static void onHandleEnd_(vtkObject*, unsigned long, void* self, void*);
    bool handleLeftPress_(int x, int y, bool shift, bool ctrl, bool alt);

    StyleSession* session_;
    QVTKOpenGLNativeWidget* vtkWidget_;
    vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
    vtkSmartPointer<vtkRenderer> renderer_;
    std::unique_ptr<HairScene> scene_;
    ViewRefresh* refresh_{nullptr}; //!< how frames are drawn (level of detail, refinement)
    vtkSmartPointer<vtkPolyData> selectedPointData_;
    vtkSmartPointer<vtkActor> selectedPointActor_;
    vtkSmartPointer<vtkHairScalpPicker> scalpPicker_;
    vtkSmartPointer<vtkPointPicker> keyPicker_;
    vtkSmartPointer<vtkCellPicker> keyLinePicker_;
    vtkSmartPointer<vtkHairStylingAxes> axes_;
    vtkSmartPointer<vtkHairAxisPointPlacer> placer_;
    vtkSmartPointer<vtkPointHandleRepresentation3D> handleRep_;
    vtkSmartPointer<vtkHandleWidget> handle_;
    std::vector<vtkSmartPointer<vtkCallbackCommand>> callbacks_;

    Tool tool_{Tool::EditKeyStrand};
    std::vector<std::uint32_t> selection_;
    std::optional<std::uint32_t> selectedWisp_;
    std::optional<std::size_t> selectedPoint_;
    hair::StylingAxis activeAxis_{hair::StylingAxis::Normal};
    double brushRadius_{1.0}; // cm
    double brushRadiusInHeadUnits_() const;
    bool painting_{false};
    bool pickArmed_{false};
    bool painterRemoves_{false};
    bool dragging_{false};
    bool handleMoving_{false}; //!< inside the handle's move event: the widget draws the frame
    bool proportional_{false};
    double proportionalRadius_{2.0}; // cm
    //! The key strand's control points when the handle drag started (proportional editing
    //! moves from them, so the falloff does not compound over the drag's steps).
    std::vector<glm::dvec3> dragStart_;
    //! A drag of the red arrow (figure 5): it turns about turnAxis_, by the angle swept from
    //! turnFrom_ (display coordinates); turnApplied_ is what the document has been given so far.
    bool turning_{false};
    hair::StylingAxis turnAxis_{hair::StylingAxis::Tangent};
    double turnFrom_[2]{0.0, 0.0};
    double turnApplied_{0.0};
    QTimer* wheelTimer_{nullptr};
    hair::edit::BrushKind brushKind_{hair::edit::BrushKind::Comb};
    double brushStrength_{0.5};
    bool brushing_{false}; //!< a brush stroke is under way
    double strokeLast_[2]{0.0, 0.0};
    double strokeRadius_{50.0}; //!< pixels, fixed at the stroke's start
};
