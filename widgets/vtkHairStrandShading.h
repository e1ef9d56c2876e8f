#pragma once
// Lit hair: the strands' polylines drawn with an anisotropic strand model through VTK's shader
// replacements on the polydata mapper, instead of flat lines in each wisp's colour.

#include <array>
#include <string>

class vtkActor;

namespace hairvtk {

//! How strands are drawn, as the user sets it (View > Hair Shading).
struct HairShadingSettings
{
    enum class Mode
    {
        PerWispColour, //!< flat unlit lines in each wisp's colour
        Lit            //!< lit as hair (HairStrandShading)
    };
    //! One specular lobe of the strand model: its strength (0 = none), its shift along the strand
    //! in degrees (positive moves the highlight towards the tips) and its exponent (larger is
    //! narrower and sharper).
    struct Lobe
    {
        float strength{0.0f};
        float shiftDegrees{0.0f};
        float exponent{1.0f};
        bool operator==(const Lobe& o) const
        {
            return strength == o.strength && shiftDegrees == o.shiftDegrees &&
                   exponent == o.exponent;
        }
        bool operator!=(const Lobe& o) const { return !(*this == o); }
    };

    Mode mode{Mode::Lit};
    //! Hair colour at the root and at the tip, RGB in [0, 1]; it goes from one to the other along
    //! each strand.
    std::array<float, 3> rootColour{0.24f, 0.15f, 0.08f};
    std::array<float, 3> tipColour{0.50f, 0.34f, 0.19f};
    //! The primary highlight (white, reflection off the surface), shifted towards the tips.
    Lobe primary{0.5f, 6.0f, 60.0f};
    //! The secondary highlight (in the hair's colour, light through the strand), shifted towards
    //! the roots, wider.
    Lobe secondary{0.35f, -8.0f, 16.0f};

    //! Limits of the values (what the controls offer; Clamped() keeps to them).
    static constexpr float maxStrength = 2.0f;
    static constexpr float maxShiftDegrees = 30.0f;
    static constexpr float minExponent = 1.0f;
    static constexpr float maxExponent = 1000.0f;

    //! The settings with colours in [0, 1], strengths in [0, maxStrength], shifts in
    //! [-maxShiftDegrees, maxShiftDegrees] and exponents in [minExponent, maxExponent]; a value
    //! that is not a number takes the default's.
    HairShadingSettings Clamped() const;

    bool operator==(const HairShadingSettings& o) const
    {
        return mode == o.mode && rootColour == o.rootColour && tipColour == o.tipColour &&
               primary == o.primary && secondary == o.secondary;
    }
    bool operator!=(const HairShadingSettings& o) const { return !(*this == o); }
};

//! The hair's volume, for the darkening with depth into the hair: a sphere in model coordinates
//! (HairScene takes the head's bounding sphere). Strands at its front, as the camera sees it, are
//! drawn at full brightness, those towards its back darker.
struct HairVolume
{
    std::array<double, 3> centre{0.0, 0.0, 0.0};
    double radius{1.0};
};

//! Installs and removes the lit hair shading on a strand actor (an actor whose mapper is a
//! vtkOpenGLPolyDataMapper, the vtkPolyDataMapper of VTK's OpenGL2 backend, drawing polydata of
//! MakeStrandsPolyData). Lit needs the per-point arrays of AddStrandShadingAttributes on that
//! polydata; PerWispColour draws the cell colours unlit, as before.
//!
//! The model, evaluated per point in the vertex shader (interpolated along each segment; per
//! fragment it cost 40% more processor time on llvmpipe, per point 6%, for the same picture) in
//! view coordinates with a key light above the camera to its
//! left and a weaker headlight:
//! - colour: the root colour blended into the tip colour along the strand ("HairRootToTip"),
//!   each strand a little lighter or darker ("HairStrandTone");
//! - diffuse (Kajiya-Kay): sin(T, L), the strand lit by how square it stands to the light;
//! - specular: two lobes of sin(T, H)^exponent (H the half vector), their peaks moved along the
//!   strand by the lobe's shift (Marschner's R and TRT as Scheuermann approximates them): the
//!   primary white, the secondary in the tip colour; each strand's a little moved by its tone;
//! - self-shadowing: darker towards the roots (the inner layers) and with depth into the hair
//!   volume as the camera sees it;
//! - taper: the last quarter of each strand loses coverage towards the tip (a fixed screen
//!   pattern of dropped fragments, cheaper on software OpenGL than blending), so tips look finer.
class HairStrandShading
{
public:
    //! The vertex attributes of the root-to-tip parameter and the strand tone
    //! (AddStrandShadingAttributes' "HairRootToTip", "HairStrandTone"); the tangents come in as the
    //! point normals.
    static constexpr const char* RootToTipAttribute = "hairRootToTipMC";
    static constexpr const char* ToneAttribute = "hairToneMC";

    //! Puts `actor` in `settings.mode` (Clamped) and sets the uniforms. Cheap when the mode does
    //! not change: the shaders are replaced (and rebuilt by VTK at the next render) only when
    //! switching modes; otherwise only uniform values change. Does nothing to an actor without a
    //! vtkOpenGLPolyDataMapper.
    static void Apply(vtkActor* actor, const HairShadingSettings& settings,
                      const HairVolume& volume);
    //! Whether `actor` has the lit shading installed.
    static bool IsLit(vtkActor* actor);

    //! The GLSL pieces (for tests and for a reader).
    static const std::string& VertexDeclarations();
    static const std::string& VertexImplementation();
    static const std::string& FragmentDeclarations();
    static const std::string& FragmentLighting();
};

} // namespace hairvtk
