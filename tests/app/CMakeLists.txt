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
# so these suites run under an X server (scripts/test.sh runs ctest under xvfb-run) and skip, as
# ctest reports, when DISPLAY is unset, except on CI (CI=true), where they fail. They share one X
# server without a window manager, where the window that asks last is the active one: some need
# theirs active (window shortcuts such as O and Ctrl+Z), so they take turns (RESOURCE_LOCK; the
# other tests still run beside them). hair_window_test(<name> <QtTest class>) makes one.
math(EXPR HAIR_MAIN_WINDOW_TIMEOUT "300 * ${HAIR_TEST_TIMEOUT_SCALE}")
function(hair_window_test name suite)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE hairstudio_core Qt5::Test)
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  target_compile_definitions(${name} PRIVATE HAIR_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
  vtk_module_autoinit(TARGETS ${name} MODULES VTK::GUISupportQt ${HAIR_VTK_WIDGET_MODULES}
                                              ${HAIR_VTK_CHART_MODULES})
  hair_target_warnings(${name})
  add_test(NAME app.${name} COMMAND ${name})
  set_tests_properties(app.${name} PROPERTIES TIMEOUT ${HAIR_MAIN_WINDOW_TIMEOUT}
    SKIP_REGULAR_EXPRESSION "SKIP   : ${suite}::initTestCase" RESOURCE_LOCK hair_x_display)
  if(HAIR_SANITIZE)
    set_tests_properties(app.${name} PROPERTIES ENVIRONMENT_MODIFICATION "${HAIR_GL_TEST_PRELOAD}")
  endif()
endfunction()

# The main window itself. Baselines of its screenshot tests live in baselines/; failing
# screenshots and their diffs are written next to the binary.
hair_window_test(test_main_window TestMainWindow)
target_compile_definitions(test_main_window PRIVATE
  HAIR_APP_BASELINE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/baselines")
# Shaping a key strand in the real window (continuous arrows, free drag, proportional editing).
hair_window_test(test_shaping TestShaping)
# Hair shading (lit and flat) in the real window.
hair_window_test(test_hair_shading TestHairShading)
# The statistics dock (VTK charts) and the density map in the real window.
hair_window_test(test_statistics_dock TestStatisticsDock)
# Reference hair (import, alignment, drawing, statistics, comparison) in the real window, against
# libhair and the real hairgen binary.
hair_window_test(test_reference_hair TestReferenceHair)
target_compile_definitions(test_reference_hair PRIVATE HAIRGEN_PATH="$<TARGET_FILE:hairgen>")
add_dependencies(test_reference_hair hairgen)
# How the view draws to keep up with the hand (levels of detail, full detail over several frames,
# overlays).
hair_window_test(test_view_refresh TestViewRefresh)
# Live symmetry and the grooming brushes in the real window.
hair_window_test(test_symmetry_brushes TestSymmetryBrushes)
# Tools > Fill Scalp... in the real window (issue 13).
hair_window_test(test_fill_scalp TestFillScalp)
# Tools > Fit Wisps to Reference... in the real window (issue 14).
hair_window_test(test_fit_wisps TestFitWisps)
# A full style on the ICT FaceKit head in at most 15 user actions (issue 13):
# it skips when ../shared has no ICT head. HAIR_WRITE_SCREENSHOT=<png> saves its lit view.
hair_window_test(test_full_style TestFullStyle)
target_compile_definitions(test_full_style PRIVATE
  HAIR_TEST_SHARED_HEADS="${HAIR_SHARED_DIR}/data/heads")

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
