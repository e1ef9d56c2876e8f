#include "vtkHairDepthOffset.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkProperty.h>
#include <vtkShaderProperty.h>
#include <vtkUniforms.h>

namespace hairvtk {

void DrawInFrontOfAll(vtkActor* actor)
{
    // After VTK's own position (the tag is kept so VTK still expands it): NDC depth z in [-1, 1]
    // becomes -1 + (z + 1) / 2000.
    actor->GetShaderProperty()->AddVertexShaderReplacement(
        "//VTK::PositionVC::Impl", true,
        "//VTK::PositionVC::Impl\n"
        "  gl_Position.z = (-1.0 + 0.0005 * (gl_Position.z / gl_Position.w + 1.0)) * "
        "gl_Position.w;\n",
        false);
}

void InstallEyeBias(vtkActor* actor)
{
    // Unlit lines and points: VTK then declares no MCVCMatrix of its own (it sets the uniform
    // whenever a shader uses it), and the custom uniforms it declares itself.
    actor->GetProperty()->SetLighting(false);
    vtkShaderProperty* shaders = actor->GetShaderProperty();
    shaders->AddVertexShaderReplacement("//VTK::Camera::Dec", true,
                                        "//VTK::Camera::Dec\n"
                                        "uniform mat4 MCVCMatrix;\n",
                                        false);
    // The eye-space depth moved towards the eye, projected as the camera does (z_clip =
    // A z_eye + B), divided by w and multiplied by the vertex's own w: x and y stay.
    shaders->AddVertexShaderReplacement(
        "//VTK::PositionVC::Impl", true,
        "//VTK::PositionVC::Impl\n"
        "  {\n"
        "    vec4 hairVC = MCVCMatrix * vertexMC;\n"
        "    float hairZ = hairVC.z + min(hairEyeBias, -0.5 * hairVC.z);\n"
        "    gl_Position.z = (hairDepthAB.x * hairZ + hairDepthAB.y) / (-hairZ) * gl_Position.w;\n"
        "  }\n",
        false);
    shaders->GetVertexCustomUniforms()->SetUniformf("hairEyeBias", 0.0f);
    const float ab[2] = {-1.0f, 0.0f};
    shaders->GetVertexCustomUniforms()->SetUniform2f("hairDepthAB", ab);
}

void SetEyeBias(vtkActor* actor, vtkCamera* camera, double distance)
{
    const double* range = camera->GetClippingRange();
    const double n = range[0], f = range[1];
    if (!(f > n) || !(n > 0.0))
        return;
    // OpenGL's perspective projection, as vtkCamera builds it for the depth range [-1, 1].
    const float ab[2] = {static_cast<float>(-(f + n) / (f - n)),
                         static_cast<float>(-2.0 * f * n / (f - n))};
    vtkUniforms* u = actor->GetShaderProperty()->GetVertexCustomUniforms();
    u->SetUniform2f("hairDepthAB", ab);
    u->SetUniformf("hairEyeBias", static_cast<float>(distance));
}

} // namespace hairvtk
