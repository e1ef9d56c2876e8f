# Qt application tests (QtTest). Plain widgets only: they run on the offscreen platform, no X
# server or OpenGL needed.
function(hair_app_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE hairstudio_core Qt5::Test)
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  hair_target_warnings(${name})
  add_test(NAME app.${name} COMMAND ${name})
  set_tests_properties(app.${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 300)
endfunction()

hair_app_test(test_style_session)
hair_app_test(test_docks)
