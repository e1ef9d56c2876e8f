#include "vtkHairStrandShading.h"

#include <algorithm>
#include <cmath>

#include <vtkActor.h>
#include <vtkDataObject.h>
#include <vtkOpenGLPolyDataMapper.h>
#include <vtkOpenGLVertexBufferObject.h>
#include <vtkProperty.h>
#include <vtkShaderProperty.h>
#include <vtkUniforms.h>

#include "vtkHairConversions.h"

namespace hairvtk {
namespace {

constexpr double pi = 3.14159265358979323846;

float clampOr(float v, float lo, float hi, float fallback)
{
    return std::isfinite(v) ? std::clamp(v, lo, hi) : fallback;
}

HairShadingSettings::Lobe clampLobe(const HairShadingSettings::Lobe& l,
                                    const HairShadingSettings::Lobe& fallback)
{
    using S = HairShadingSettings;
    return {clampOr(l.strength, 0.0f, S::maxStrength, fallback.strength),
            clampOr(l.shiftDegrees, -S::maxShiftDegrees, S::maxShiftDegrees, fallback.shiftDegrees),
            clampOr(l.exponent, S::minExponent, S::maxExponent, fallback.exponent)};
}

std::array<float, 3> clampColour(const std::array<float, 3>& c,
                                 const std::array<float, 3>& fallback)
{
    return {clampOr(c[0], 0.0f, 1.0f, fallback[0]), clampOr(c[1], 0.0f, 1.0f, fallback[1]),
            clampOr(c[2], 0.0f, 1.0f, fallback[2])};
}

// Where the pieces go. The declaration tags are kept (replace-first, the tag at the end of the
// replacement), so VTK's own declarations still follow; the vertex shader's light tag (empty
// there, after VTK's view position and normal) takes the model; in the fragment shader VTK's
// normal (the tangent here, not needed per fragment), its derivatives and its lighting are
// replaced whole.
constexpr const char* declarationTag = "//VTK::Normal::Dec";
constexpr const char* vertexImplTag = "//VTK::Light::Impl";
constexpr const char* uniformFlowTag = "//VTK::UniformFlow::Impl";
constexpr const char* fragmentNormalTag = "//VTK::Normal::Impl";
constexpr const char* fragmentLightTag = "//VTK::Light::Impl";

} // namespace

HairShadingSettings HairShadingSettings::Clamped() const
{
    const HairShadingSettings d;
    HairShadingSettings s = *this;
    s.mode = mode == Mode::PerWispColour ? Mode::PerWispColour : Mode::Lit;
    s.rootColour = clampColour(rootColour, d.rootColour);
    s.tipColour = clampColour(tipColour, d.tipColour);
    s.primary = clampLobe(primary, d.primary);
    s.secondary = clampLobe(secondary, d.secondary);
    return s;
}

const std::string& HairStrandShading::VertexDeclarations()
{
    static const std::string s =
        R"(// hair: per-point data of AddStrandShadingAttributes, the lighting
in float hairRootToTipMC;
in float hairToneMC;
out float hairRootToTip;
out float hairLight;
out float hairSpecular1;
out float hairSpecular2;
//VTK::Normal::Dec
)";
    return s;
}

const std::string& HairStrandShading::VertexImplementation()
{
    // The strand model is evaluated per point, here, and interpolated along the segments: a strand
    // is sampled densely enough for its light to change smoothly, and software OpenGL pays far
    // more per fragment of a thin line than per vertex. The strand tangents come in as the point
    // normals (AddStrandShadingAttributes sets them so): VTK's lit drawing of lines with normals
    // moves them into view coordinates (normalVCVSOutput) and computes the view position
    // (vertexVCVSOutput) before this tag.
    static const std::string s = R"(//VTK::Light::Impl
  // hair: Kajiya-Kay diffuse, two shifted specular lobes, self-shadowing
  {
    vec3 hairT = normalVCVSOutput / max(length(normalVCVSOutput), 1e-6); // the tangent
    vec3 hairV = normalize(-vertexVCVSOutput.xyz);
    const vec3 hairL = vec3(-0.4016, 0.6225, 0.6717); // key light, up and to the left
    float hairTL = dot(hairT, hairL);
    float hairTV = hairT.z; // the headlight
    float hairDiffuse = 0.75 * sqrt(max(0.0, 1.0 - hairTL * hairTL)) +
                        0.25 * sqrt(max(0.0, 1.0 - hairTV * hairTV));
    float hairTH = dot(hairT, normalize(hairL + hairV));
    // Each strand its own: the highlights a little moved, the shade a little lighter or darker.
    float hairJitter = 0.06 * (hairToneMC - 0.5);
    float hairA = hairTH + hairPrimary.y + hairJitter;
    float hairB = hairTH + hairSecondary.y + hairJitter;
    // Darker over the first third (the inner layers) and with depth into the hair volume (0 at
    // its front as the camera sees it, 1 at its back).
    float hairDepth = clamp(((MCVCMatrix * vec4(hairVolume.xyz, 1.0)).z + hairVolume.w -
                             vertexVCVSOutput.z) / (2.0 * hairVolume.w), 0.0, 1.0);
    float hairShadow = mix(0.55, 1.0, smoothstep(0.0, 0.35, hairRootToTipMC)) *
                       mix(1.0, 0.55, hairDepth);
    hairRootToTip = hairRootToTipMC;
    hairLight = hairShadow * (0.8 + 0.4 * hairToneMC) * (0.25 + 0.95 * hairDiffuse);
    hairSpecular1 =
        hairShadow * hairPrimary.x * pow(max(0.0, 1.0 - hairA * hairA), 0.5 * hairPrimary.z);
    hairSpecular2 =
        hairShadow * hairSecondary.x * pow(max(0.0, 1.0 - hairB * hairB), 0.5 * hairSecondary.z);
  }
)";
    return s;
}

const std::string& HairStrandShading::FragmentDeclarations()
{
    static const std::string s = R"(// hair: from the vertex shader
in float hairRootToTip;
in float hairLight;
in float hairSpecular1;
in float hairSpecular2;
//VTK::Normal::Dec
)";
    return s;
}

const std::string& HairStrandShading::FragmentLighting()
{
    static const std::string s = R"(// hair: the colour along the strand, lit; the taper
  {
    // Taper: fewer fragments over the last quarter of the strand (a fixed screen pattern).
    float hairCover = 1.0 - 0.6 * smoothstep(0.75, 1.0, hairRootToTip);
    if (fract(52.9829189 * fract(dot(gl_FragCoord.xy, vec2(0.06711056, 0.00583715)))) > hairCover)
    {
      discard;
    }
    vec3 hairBase = mix(hairRootColour, hairTipColour, hairRootToTip);
    vec3 hairColour = hairBase * hairLight + vec3(hairSpecular1) +
                      hairSpecular2 * 1.5 * hairTipColour;
    gl_FragData[0] = vec4(clamp(hairColour, 0.0, 1.0), opacity);
  }
)";
    return s;
}

bool HairStrandShading::IsLit(vtkActor* actor)
{
    if (!actor || !actor->GetShaderProperty())
        return false;
    vtkShaderProperty* sp = actor->GetShaderProperty();
    for (vtkIdType i = 0; i < sp->GetNumberOfShaderReplacements(); ++i)
    {
        std::string name, value;
        bool first = false, all = false;
        sp->GetNthShaderReplacement(i, name, first, value, all);
        if (name == fragmentLightTag && value == FragmentLighting())
            return true;
    }
    return false;
}

void HairStrandShading::Apply(vtkActor* actor, const HairShadingSettings& settings,
                              const HairVolume& volume)
{
    auto* mapper = vtkOpenGLPolyDataMapper::SafeDownCast(actor ? actor->GetMapper() : nullptr);
    if (!mapper)
        return;
    const HairShadingSettings s = settings.Clamped();
    const bool lit = s.mode == HairShadingSettings::Mode::Lit;
    vtkShaderProperty* sp = actor->GetShaderProperty();
    if (lit != IsLit(actor))
    {
        sp->ClearAllShaderReplacements();
        sp->GetVertexCustomUniforms()->RemoveAllUniforms();
        sp->GetFragmentCustomUniforms()->RemoveAllUniforms();
        mapper->RemoveVertexAttributeMapping(RootToTipAttribute);
        mapper->RemoveVertexAttributeMapping(ToneAttribute);
        if (lit)
        {
            sp->AddVertexShaderReplacement(declarationTag, true, VertexDeclarations(), false);
            sp->AddVertexShaderReplacement(vertexImplTag, true, VertexImplementation(), false);
            sp->AddFragmentShaderReplacement(declarationTag, true, FragmentDeclarations(), false);
            sp->AddFragmentShaderReplacement(uniformFlowTag, true, "", false);
            sp->AddFragmentShaderReplacement(fragmentNormalTag, true, "", false);
            sp->AddFragmentShaderReplacement(fragmentLightTag, true, FragmentLighting(), false);
            mapper->MapDataArrayToVertexAttribute(RootToTipAttribute, StrandRootToTipArrayName,
                                                  vtkDataObject::FIELD_ASSOCIATION_POINTS, -1);
            mapper->MapDataArrayToVertexAttribute(ToneAttribute, StrandToneArrayName,
                                                  vtkDataObject::FIELD_ASSOCIATION_POINTS, -1);
            mapper->SetVBOShiftScaleMethod(vtkOpenGLVertexBufferObject::DISABLE_SHIFT_SCALE);
        }
        else
        {
            mapper->SetVBOShiftScaleMethod(vtkOpenGLVertexBufferObject::AUTO_SHIFT_SCALE);
        }
        // Lit: VTK lights lines that have normals and a smooth interpolation; that path declares
        // what the pieces use (MCVCMatrix, normalVCVSOutput, vertexVC). The colour is this
        // shader's, not the wisps' cell colours.
        mapper->SetScalarVisibility(!lit);
        actor->GetProperty()->SetLighting(lit);
        if (lit)
            actor->GetProperty()->SetInterpolationToGouraud();
    }
    if (!lit)
        return;
    const double r = volume.radius > 0.0 && std::isfinite(volume.radius) ? volume.radius : 1.0;
    const float hairVolume[4] = {static_cast<float>(volume.centre[0]),
                                 static_cast<float>(volume.centre[1]),
                                 static_cast<float>(volume.centre[2]), static_cast<float>(r)};
    sp->GetVertexCustomUniforms()->SetUniform4f("hairVolume", hairVolume);
    vtkUniforms* fu = sp->GetFragmentCustomUniforms();
    fu->SetUniform3f("hairRootColour", s.rootColour.data());
    fu->SetUniform3f("hairTipColour", s.tipColour.data());
    vtkUniforms* vu = sp->GetVertexCustomUniforms();
    auto lobe = [](const HairShadingSettings::Lobe& l) {
        // x strength, y the sine of the shift (the peak moves to dot(T, H) = -y), z exponent.
        return std::array<float, 3>{
            l.strength, static_cast<float>(std::sin(l.shiftDegrees * pi / 180.0)), l.exponent};
    };
    vu->SetUniform3f("hairPrimary", lobe(s.primary).data());
    vu->SetUniform3f("hairSecondary", lobe(s.secondary).data());
}

} // namespace hairvtk
