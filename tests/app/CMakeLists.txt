# Qt application tests (QtTest). The session and dock suites use plain widgets only: they run on
# the offscreen platform, no X server or OpenGL needed. HAIR_DATA_DIR: the sources' data/, for
# the tests' own fixtures (the application finds its data with hair::data_folder()).
function(hair_app_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE hairstudio_core Qt5::Test)
  target_compile_definitions(${name} PRIVATE HAIR_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  hair_target_warnings(${name})
  add_test(NAME app.${name} COMMAND ${name})
  math(EXPR timeout "300 * ${HAIR_TEST_TIMEOUT_SCALE}")
  set_tests_properties(app.${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT ${timeout})
endfunction()

hair_app_test(test_style_session)
hair_app_test(test_autosave)
# The data folder policy (hair::data_folder) as the application uses it.
hair_app_test(test_data_folder_app)
hair_app_test(test_docks)
# The statistics model on the demo style, against libhair and the real hairgen binary.
hair_app_test(test_statistics_model)
target_compile_definitions(test_statistics_model PRIVATE HAIRGEN_PATH="$<TARGET_FILE:hairgen>")
add_dependencies(test_statistics_model hairgen)
# The catalogue of broken inputs (tests/catalogue/) through StyleSession's loading code.
hair_app_test(test_catalogue_app)
target_compile_definitions(test_catalogue_app PRIVATE
  HAIR_TEST_CATALOGUE_DIR="${CMAKE_SOURCE_DIR}/tests/catalogue")
target_include_directories(test_catalogue_app PRIVATE ${CMAKE_SOURCE_DIR}/tests/libhair)
hair_app_test(test_failing_edits)
hair_app_test(test_long_session)
hair_app_test(test_live_symmetry)

# The real main window with its VTK view: QVTKOpenGLNativeWidget draws only on the xcb platform,
# so this one runs under an X server (scripts/test.sh runs ctest under xvfb-run) and skips, as
# ctest reports, when DISPLAY is unset, except on CI (CI=true), where it fails. Baselines of its screenshot tests live in baselines/;
# failing screenshots and their diffs are written next to the binary.
add_executable(test_main_window test_main_window.cpp)
target_link_libraries(test_main_window PRIVATE hairstudio_core Qt5::Test)
set_target_properties(test_main_window PROPERTIES AUTOMOC ON)
target_compile_definitions(test_main_window PRIVATE
  HAIR_APP_BASELINE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/baselines" HAIR_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
vtk_module_autoinit(TARGETS test_main_window MODULES VTK::GUISupportQt ${HAIR_VTK_WIDGET_MODULES}
                                                       ${HAIR_VTK_CHART_MODULES})
hair_target_warnings(test_main_window)
add_test(NAME app.test_main_window COMMAND test_main_window)
math(EXPR HAIR_MAIN_WINDOW_TIMEOUT "300 * ${HAIR_TEST_TIMEOUT_SCALE}")
set_tests_properties(app.test_main_window PROPERTIES TIMEOUT ${HAIR_MAIN_WINDOW_TIMEOUT}
  SKIP_REGULAR_EXPRESSION "SKIP   : TestMainWindow::initTestCase")

# Shaping a key strand in the real window (continuous arrows, free drag, proportional editing):
# xcb under Xvfb, as above.
add_executable(test_shaping test_shaping.cpp)
target_link_libraries(test_shaping PRIVATE hairstudio_core Qt5::Test)
set_target_properties(test_shaping PROPERTIES AUTOMOC ON)
vtk_module_autoinit(TARGETS test_shaping MODULES VTK::GUISupportQt ${HAIR_VTK_WIDGET_MODULES}
                                                   ${HAIR_VTK_CHART_MODULES})
hair_target_warnings(test_shaping)
add_test(NAME app.test_shaping COMMAND test_shaping)
set_tests_properties(app.test_shaping PROPERTIES TIMEOUT ${HAIR_MAIN_WINDOW_TIMEOUT}
  SKIP_REGULAR_EXPRESSION "SKIP   : TestShaping::initTestCase")
# Hair shading (lit and flat) in the real window: xcb under Xvfb, as above.
add_executable(test_hair_shading test_hair_shading.cpp)
target_link_libraries(test_hair_shading PRIVATE hairstudio_core Qt5::Test)
set_target_properties(test_hair_shading PROPERTIES AUTOMOC ON)
vtk_module_autoinit(TARGETS test_hair_shading MODULES VTK::GUISupportQt ${HAIR_VTK_WIDGET_MODULES}
                                                        ${HAIR_VTK_CHART_MODULES})
hair_target_warnings(test_hair_shading)
add_test(NAME app.test_hair_shading COMMAND test_hair_shading)
set_tests_properties(app.test_hair_shading PROPERTIES TIMEOUT ${HAIR_MAIN_WINDOW_TIMEOUT}
  SKIP_REGULAR_EXPRESSION "SKIP   : TestHairShading::initTestCase")

# The statistics dock (VTK charts) and the density map in the real window: xcb under Xvfb, as above.
add_executable(test_statistics_dock test_statistics_dock.cpp)
target_link_libraries(test_statistics_dock PRIVATE hairstudio_core Qt5::Test)
set_target_properties(test_statistics_dock PROPERTIES AUTOMOC ON)
vtk_module_autoinit(TARGETS test_statistics_dock MODULES VTK::GUISupportQt ${HAIR_VTK_WIDGET_MODULES}
                                                           ${HAIR_VTK_CHART_MODULES})
hair_target_warnings(test_statistics_dock)
add_test(NAME app.test_statistics_dock COMMAND test_statistics_dock)
set_tests_properties(app.test_statistics_dock PROPERTIES TIMEOUT ${HAIR_MAIN_WINDOW_TIMEOUT}
  SKIP_REGULAR_EXPRESSION "SKIP   : TestStatisticsDock::initTestCase")
# Reference hair (import, alignment, drawing, statistics, comparison) in the real window, against
# libhair and the real hairgen binary: xcb under Xvfb, as above.
add_executable(test_reference_hair test_reference_hair.cpp)
target_link_libraries(test_reference_hair PRIVATE hairstudio_core Qt5::Test)
set_target_properties(test_reference_hair PROPERTIES AUTOMOC ON)
target_compile_definitions(test_reference_hair PRIVATE HAIRGEN_PATH="$<TARGET_FILE:hairgen>"
                                                       HAIR_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
add_dependencies(test_reference_hair hairgen)
vtk_module_autoinit(TARGETS test_reference_hair MODULES VTK::GUISupportQt ${HAIR_VTK_WIDGET_MODULES}
                                                          ${HAIR_VTK_CHART_MODULES})
hair_target_warnings(test_reference_hair)
add_test(NAME app.test_reference_hair COMMAND test_reference_hair)
set_tests_properties(app.test_reference_hair PROPERTIES TIMEOUT ${HAIR_MAIN_WINDOW_TIMEOUT}
  SKIP_REGULAR_EXPRESSION "SKIP   : TestReferenceHair::initTestCase")
# How the view draws to keep up with the hand (levels of detail, full detail over several frames,
# overlays): xcb under Xvfb, as above.
add_executable(test_view_refresh test_view_refresh.cpp)
target_link_libraries(test_view_refresh PRIVATE hairstudio_core Qt5::Test)
set_target_properties(test_view_refresh PROPERTIES AUTOMOC ON)
vtk_module_autoinit(TARGETS test_view_refresh MODULES VTK::GUISupportQt ${HAIR_VTK_WIDGET_MODULES}
                                                        ${HAIR_VTK_CHART_MODULES})
hair_target_warnings(test_view_refresh)
add_test(NAME app.test_view_refresh COMMAND test_view_refresh)
set_tests_properties(app.test_view_refresh PROPERTIES TIMEOUT ${HAIR_MAIN_WINDOW_TIMEOUT}
  SKIP_REGULAR_EXPRESSION "SKIP   : TestViewRefresh::initTestCase")
# Live symmetry and the grooming brushes in the real window: xcb under Xvfb, as above.
add_executable(test_symmetry_brushes test_symmetry_brushes.cpp)
target_link_libraries(test_symmetry_brushes PRIVATE hairstudio_core Qt5::Test)
set_target_properties(test_symmetry_brushes PROPERTIES AUTOMOC ON)
vtk_module_autoinit(TARGETS test_symmetry_brushes MODULES VTK::GUISupportQt ${HAIR_VTK_WIDGET_MODULES}
                                                            ${HAIR_VTK_CHART_MODULES})
hair_target_warnings(test_symmetry_brushes)
add_test(NAME app.test_symmetry_brushes COMMAND test_symmetry_brushes)
set_tests_properties(app.test_symmetry_brushes PROPERTIES TIMEOUT ${HAIR_MAIN_WINDOW_TIMEOUT}
  SKIP_REGULAR_EXPRESSION "SKIP   : TestSymmetryBrushes::initTestCase")
# Tools > Fill Scalp... in the real window (issue 13): xcb under Xvfb, as above.
add_executable(test_fill_scalp test_fill_scalp.cpp)
target_link_libraries(test_fill_scalp PRIVATE hairstudio_core Qt5::Test)
set_target_properties(test_fill_scalp PROPERTIES AUTOMOC ON)
vtk_module_autoinit(TARGETS test_fill_scalp MODULES VTK::GUISupportQt ${HAIR_VTK_WIDGET_MODULES}
                                                      ${HAIR_VTK_CHART_MODULES})
hair_target_warnings(test_fill_scalp)
add_test(NAME app.test_fill_scalp COMMAND test_fill_scalp)
set_tests_properties(app.test_fill_scalp PROPERTIES TIMEOUT ${HAIR_MAIN_WINDOW_TIMEOUT}
  SKIP_REGULAR_EXPRESSION "SKIP   : TestFillScalp::initTestCase")
# Tools > Fit Wisps to Reference... in the real window (issue 14): xcb under Xvfb, as above.
add_executable(test_fit_wisps test_fit_wisps.cpp)
target_link_libraries(test_fit_wisps PRIVATE hairstudio_core Qt5::Test)
set_target_properties(test_fit_wisps PROPERTIES AUTOMOC ON)
vtk_module_autoinit(TARGETS test_fit_wisps MODULES VTK::GUISupportQt ${HAIR_VTK_WIDGET_MODULES}
                                                     ${HAIR_VTK_CHART_MODULES})
hair_target_warnings(test_fit_wisps)
add_test(NAME app.test_fit_wisps COMMAND test_fit_wisps)
set_tests_properties(app.test_fit_wisps PROPERTIES TIMEOUT ${HAIR_MAIN_WINDOW_TIMEOUT}
  SKIP_REGULAR_EXPRESSION "SKIP   : TestFitWisps::initTestCase")
# A full style on the ICT FaceKit head in at most 15 user actions (issue 13): xcb under Xvfb, as
# above; it skips when ../shared has no ICT head. HAIR_WRITE_SCREENSHOT=<png> saves its lit view.
add_executable(test_full_style test_full_style.cpp)
target_link_libraries(test_full_style PRIVATE hairstudio_core Qt5::Test)
set_target_properties(test_full_style PROPERTIES AUTOMOC ON)
target_compile_definitions(test_full_style PRIVATE
  HAIR_TEST_SHARED_HEADS="${HAIR_SHARED_DIR}/data/heads")
vtk_module_autoinit(TARGETS test_full_style MODULES VTK::GUISupportQt ${HAIR_VTK_WIDGET_MODULES}
                                                      ${HAIR_VTK_CHART_MODULES})
hair_target_warnings(test_full_style)
add_test(NAME app.test_full_style COMMAND test_full_style)
set_tests_properties(app.test_full_style PROPERTIES TIMEOUT ${HAIR_MAIN_WINDOW_TIMEOUT}
  SKIP_REGULAR_EXPRESSION "SKIP   : TestFullStyle::initTestCase")
# The window suites share one X server without a window manager, where the window that asks last
# is the active one: some of them need theirs active (window shortcuts such as O and Ctrl+Z), so
# they take turns (the other tests still run beside them).
set_tests_properties(app.test_main_window app.test_statistics_dock app.test_reference_hair
                     app.test_view_refresh app.test_shaping app.test_hair_shading
                     app.test_symmetry_brushes
                     app.test_fill_scalp
                     app.test_full_style
  PROPERTIES RESOURCE_LOCK hair_x_display)
if(HAIR_SANITIZE)
  set_tests_properties(app.test_main_window app.test_statistics_dock app.test_reference_hair
                       app.test_view_refresh app.test_shaping app.test_hair_shading
                       app.test_symmetry_brushes
                       app.test_fill_scalp
                       app.test_full_style
    PROPERTIES ENVIRONMENT_MODIFICATION "${HAIR_GL_TEST_PRELOAD}")
endif()

# On CI (CI=true) a window suite that cannot open its window fails, naming the reason, instead of
# skipping: one suite run without DISPLAY.
add_test(NAME app.window_suite_fails_on_ci_without_display COMMAND ${CMAKE_COMMAND}
  "-DCOMMAND=${CMAKE_COMMAND};-E;env;--unset=DISPLAY;CI=true;$<TARGET_FILE:test_statistics_dock>"
  "-DEXPECT=FAIL!  : TestStatisticsDock::initTestCase\\(\\) CI=true, so the window tests must run, but DISPLAY is unset"
  -P ${CMAKE_SOURCE_DIR}/tests/scripts/expect_failure.cmake)

# The real hairstudio binary: a head or a style named on the command line that is not there stops
# it with a message naming the file and a non-zero exit code, before any window (it must not open
# the built-in head instead). The offscreen platform: no display is needed to get there.
add_test(NAME app.hairstudio_refuses_a_missing_head COMMAND ${CMAKE_COMMAND}
  "-DCOMMAND=${CMAKE_COMMAND};-E;env;QT_QPA_PLATFORM=offscreen;$<TARGET_FILE:hairstudio>;--head;/nonexistent/head.obj"
  "-DEXPECT=hairstudio: --head /nonexistent/head.obj: no such file"
  -P ${CMAKE_SOURCE_DIR}/tests/scripts/expect_failure.cmake)
add_test(NAME app.hairstudio_refuses_a_missing_head_of_a_style COMMAND ${CMAKE_COMMAND}
  "-DCOMMAND=${CMAKE_COMMAND};-E;env;QT_QPA_PLATFORM=offscreen;$<TARGET_FILE:hairstudio>;${CMAKE_SOURCE_DIR}/data/styles/smooth_medium.json;--head;/nonexistent/other_head.obj"
  "-DEXPECT=hairstudio: --head /nonexistent/other_head.obj: no such file"
  -P ${CMAKE_SOURCE_DIR}/tests/scripts/expect_failure.cmake)
add_test(NAME app.hairstudio_refuses_a_missing_style COMMAND ${CMAKE_COMMAND}
  "-DCOMMAND=${CMAKE_COMMAND};-E;env;QT_QPA_PLATFORM=offscreen;$<TARGET_FILE:hairstudio>;/nonexistent/style.json"
  "-DEXPECT=hairstudio: style /nonexistent/style.json: no such file"
  -P ${CMAKE_SOURCE_DIR}/tests/scripts/expect_failure.cmake)
# Before the fix the binary showed a message box and waited: a minute is plenty for a refusal.
set_tests_properties(app.hairstudio_refuses_a_missing_head
  app.hairstudio_refuses_a_missing_head_of_a_style app.hairstudio_refuses_a_missing_style
  PROPERTIES TIMEOUT 60)
