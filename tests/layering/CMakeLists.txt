# The layering, enforced by the build: probe targets compiled with the usage requirements of a
# layer, each a wrong include that must fail ("not found") beside a positive control that must
# compile (so a wrong include fails for the layering, not for a broken probe). The probes are
# outside `all`; each test builds its probe in this build tree. The tests share the build tree,
# so they never run at the same time (RESOURCE_LOCK). scripts/check_layering.sh checks the
# includes that no include path can stop (`../`, and headers a system include root reaches).

set(HAIR_LAYERING_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# A probe with the compile environment of `layer`: libhair_own (libhair's own sources), consumer
# (a program linking libhair and libhair_build_info), widgets_own (widgets' own sources) or app.
function(hair_layering_environment target layer)
  if(layer STREQUAL "libhair_own" OR layer STREQUAL "widgets_own")
    string(REPLACE "_own" "" library ${layer})
    # The library's own include path and link list, as its sources are compiled (PRIVATE part
    # included): a Qt or VTK dependency added to it makes the wrong include compile.
    get_target_property(includes ${library} INCLUDE_DIRECTORIES)
    get_target_property(links ${library} LINK_LIBRARIES)
    target_include_directories(${target} PRIVATE ${includes})
    target_link_libraries(${target} PRIVATE ${links})
  elseif(layer STREQUAL "consumer")
    target_link_libraries(${target} PRIVATE libhair libhair_build_info)
  elseif(layer STREQUAL "app")
    target_link_libraries(${target} PRIVATE hairstudio_core)
  else()
    message(FATAL_ERROR "unknown layer ${layer}")
  endif()
endfunction()

# hair_layering_sees(<layer> <source>): the positive control, test layering.<layer>.sees_its_headers.
function(hair_layering_sees layer source)
  set(target layering_${layer}_sees)
  add_library(${target} OBJECT EXCLUDE_FROM_ALL ${HAIR_LAYERING_DIR}/${source})
  hair_layering_environment(${target} ${layer})
  add_test(NAME layering.${layer}.sees_its_headers
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target ${target})
  set_tests_properties(layering.${layer}.sees_its_headers PROPERTIES RESOURCE_LOCK hair_build_tree)
endfunction()

# hair_layering_refuses(<layer> <name> <header>): `#include header` must fail to compile in the
# layer, with the compiler naming that header as not found; test layering.<layer>.refuses_<name>.
function(hair_layering_refuses layer name header)
  set(target layering_${layer}_refuses_${name})
  add_library(${target} OBJECT EXCLUDE_FROM_ALL ${HAIR_LAYERING_DIR}/wrong_include.cpp)
  hair_layering_environment(${target} ${layer})
  target_compile_definitions(${target} PRIVATE "WRONG_INCLUDE=${header}")
  # GCC: "fatal error: StyleSession.h: No such file or directory"; clang: "'StyleSession.h' file
  # not found". The brackets or quotes of the include are not part of the name.
  string(REGEX REPLACE "^[<\"](.*)[>\"]$" "\\1" bare "${header}")
  string(REGEX REPLACE "([.+])" "\\\\\\1" bare "${bare}")
  add_test(NAME layering.${layer}.refuses_${name} COMMAND ${CMAKE_COMMAND}
    "-DCOMMAND=${CMAKE_COMMAND};--build;${CMAKE_BINARY_DIR};--target;${target}"
    "-DEXPECT=${bare}: No such file or directory|'${bare}' file not found"
    -P ${CMAKE_SOURCE_DIR}/tests/scripts/expect_failure.cmake)
  set_tests_properties(layering.${layer}.refuses_${name} PROPERTIES RESOURCE_LOCK hair_build_tree)
endfunction()

hair_layering_sees(libhair_own libhair_sees.cpp)
hair_layering_refuses(libhair_own qt "<QString>")
hair_layering_refuses(libhair_own vtk "<vtkObject.h>")

hair_layering_sees(consumer consumer_sees.cpp)
hair_layering_refuses(consumer private_header "\"base/json_reader.h\"")
hair_layering_refuses(consumer widgets_header "\"vtkHairScalpPicker.h\"")

if(HAIR_BUILD_APP)
  hair_layering_refuses(consumer app_header "\"StyleSession.h\"")
  hair_layering_sees(widgets_own widgets_sees.cpp)
  hair_layering_refuses(widgets_own app_header "\"StyleSession.h\"")
  hair_layering_refuses(widgets_own qt "<QWidget>")
  hair_layering_sees(app app_sees.cpp)
endif()

# The include lines no include path can stop, and a test of that check with planted violations.
add_test(NAME layering.script COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_layering.sh
                                      ${CMAKE_SOURCE_DIR})
add_test(NAME layering.script_catches_violations
  COMMAND ${CMAKE_SOURCE_DIR}/tests/scripts/test_check_layering.sh ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/check_layering_scratch)
