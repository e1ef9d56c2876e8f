add_executable(bench_generation bench_generation.cpp)
target_link_libraries(bench_generation PRIVATE libhair benchmark::benchmark)
target_compile_definitions(bench_generation PRIVATE HAIR_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
hair_target_warnings(bench_generation)

# Comparison figures (issue 14): the point match and compare_hair on 100,000 strands.
add_executable(bench_compare bench_compare.cpp)
target_link_libraries(bench_compare PRIVATE libhair benchmark::benchmark)
target_compile_definitions(bench_compare PRIVATE HAIR_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
hair_target_warnings(bench_compare)

# Fill the scalp (issue 13): N = 400 on the default head and the three real heads.
add_executable(bench_fill bench_fill.cpp)
target_link_libraries(bench_fill PRIVATE libhair benchmark::benchmark)
target_compile_definitions(bench_fill PRIVATE HAIR_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
                                              HAIR_SHARED_HEADS="${HAIR_SHARED_DIR}/data/heads")
hair_target_warnings(bench_fill)

# Fit wisps to captured hair (issue 14): 100,000 strands of 32 points into 256 wisps.
add_executable(bench_fit bench_fit.cpp)
target_link_libraries(bench_fit PRIVATE libhair benchmark::benchmark)
target_compile_definitions(bench_fit PRIVATE HAIR_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
hair_target_warnings(bench_fit)

if(HAIR_BUILD_APP)
  add_executable(bench_app bench_app.cpp)
  target_link_libraries(bench_app PRIVATE hairstudio_core benchmark::benchmark)
  vtk_module_autoinit(TARGETS bench_app MODULES ${HAIR_VTK_WIDGET_MODULES})
  hair_target_warnings(bench_app)

  # Frame rates of the real window under the mouse (issue 12): a timed command, not a Google
  # Benchmark (it drives one window through a scripted orbit and drag).
  add_executable(bench_view bench_view.cpp)
  target_link_libraries(bench_view PRIVATE hairstudio_core Qt5::Test)
  set_target_properties(bench_view PROPERTIES AUTOMOC ON)
  vtk_module_autoinit(TARGETS bench_view MODULES VTK::GUISupportQt ${HAIR_VTK_WIDGET_MODULES}
                                                  ${HAIR_VTK_CHART_MODULES})
  hair_target_warnings(bench_view)
endif()
