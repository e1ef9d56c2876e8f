# widgets: VTK interaction for hair styling (picking, constrained handles, styling arrows).
# Depends on libhair and VTK only: no Qt, nothing from app/.
add_library(widgets
  vtkHairAxisPointPlacer.cpp
  vtkHairConversions.cpp
  vtkHairDepthOffset.cpp
  vtkHairStrandShading.cpp
  vtkHairScalpPicker.cpp
  vtkHairStylingAxes.cpp
)
target_include_directories(widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(widgets PUBLIC libhair ${HAIR_VTK_WIDGET_MODULES})
vtk_module_autoinit(TARGETS widgets MODULES ${HAIR_VTK_WIDGET_MODULES})
hair_target_warnings(widgets)
