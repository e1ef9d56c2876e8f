# VTK widget tests: scenes built in code, events synthesized on a real interactor. Every test that
# opens a render window skips when DISPLAY is unset (the project's test script runs ctest under
# xvfb-run), and fails instead on CI (CI=true).
add_executable(widgets_tests
  scene.h
  test_axis_point_placer.cpp
  test_conversions.cpp
  test_head_rendering.cpp
  test_scalp_picker.cpp
  test_strand_shading.cpp
  test_styling_axes.cpp
)
target_link_libraries(widgets_tests PRIVATE widgets GTest::gtest_main ${HAIR_VTK_WIDGET_MODULES})
# tests/ for libhair/helpers.h (the icosphere and sphere head fixtures).
target_include_directories(widgets_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests)
# Images a person can look at (the rendering test writes its PNG here).
target_compile_definitions(widgets_tests PRIVATE
  HAIR_WIDGETS_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
vtk_module_autoinit(TARGETS widgets_tests MODULES ${HAIR_VTK_WIDGET_MODULES})
hair_target_warnings(widgets_tests)
if(HAIR_SANITIZE)
  gtest_discover_tests(widgets_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT_MODIFICATION "${HAIR_GL_TEST_PRELOAD}")
else()
  gtest_discover_tests(widgets_tests DISCOVERY_TIMEOUT 60)
endif()

# On CI (CI=true) a test that needs a render window fails without DISPLAY instead of skipping.
add_test(NAME widgets.render_tests_fail_on_ci_without_display COMMAND ${CMAKE_COMMAND}
  "-DCOMMAND=${CMAKE_COMMAND};-E;env;--unset=DISPLAY;CI=true;$<TARGET_FILE:widgets_tests>;--gtest_filter=ScalpPickerTest.*"
  "-DEXPECT=CI=true, so the window tests must run, but DISPLAY is unset"
  -P ${CMAKE_SOURCE_DIR}/tests/scripts/expect_failure.cmake)
