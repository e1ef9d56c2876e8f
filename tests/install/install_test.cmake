# The installation and its CMake package, end to end: `cmake --install` into a scratch prefix;
# the programs, the public headers (not the private ones), the package files and the data are
# there, and no installed program names the sources' or the build tree's data folder; a
# downstream project (tests/install/downstream) finds the package, builds against HairStudio::hair,
# installs into the prefix and runs: it loads the installed default head and demo style and
# generates a wisp; the installed hairgen finds the installed data folder.
# Run by ctest with -DBINARY_DIR -DSOURCE_DIR -DWORK -DGENERATOR -DMAKE_PROGRAM -DCXX_COMPILER
# -DBUILD_TYPE [-DLAUNCHER] -DWITH_APP=ON|OFF.

cmake_policy(VERSION 3.22)
set(prefix "${WORK}/prefix")
file(REMOVE_RECURSE "${WORK}")

include("${CMAKE_CURRENT_LIST_DIR}/../scripts/checks.cmake")
# Runs any command (not hairgen: checks.cmake's run() is replaced here); LAST holds its output.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "`${ARGN}`: exit ${rc}\n${out}\n${err}")
  endif()
  set(LAST "${out}${err}" PARENT_SCOPE)
endfunction()
run(${CMAKE_COMMAND} --install "${BINARY_DIR}" --prefix "${prefix}")

set(expected bin/hairgen include/hair/head/head.h include/hair/base/data_folder.h
    include/hair/generation/wisp_generator.h lib/cmake/HairStudio/HairStudioConfig.cmake
    lib/cmake/HairStudio/HairStudioConfigVersion.cmake lib/cmake/HairStudio/HairStudioTargets.cmake
    share/hairstudio/data/mannequin_head.obj share/hairstudio/data/mannequin_head.scalp.txt
    share/hairstudio/data/styles/smooth_medium.json share/hairstudio/data/styles/curly_short.json)
if(WITH_APP)
  list(APPEND expected bin/hairstudio)
endif()
foreach(f ${expected})
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "not installed: ${prefix}/${f}")
  endif()
endforeach()
# Only include/hair: libhair's private headers (libhair/src) stay in the sources.
file(GLOB_RECURSE private_headers RELATIVE "${SOURCE_DIR}/libhair/src" "${SOURCE_DIR}/libhair/src/*.h")
file(GLOB_RECURSE installed RELATIVE "${prefix}/include" "${prefix}/include/*")
foreach(h ${private_headers})
  get_filename_component(name "${h}" NAME)
  foreach(i ${installed})
    if(i MATCHES "(^|/)${name}$")
      message(FATAL_ERROR "private header ${h} installed as include/${i}")
    endif()
  endforeach()
endforeach()
# No data folder path of this machine compiled into an installed program (the debug information
# names the build folder, which is no path the program opens).
foreach(program hairgen hairstudio)
  if(EXISTS "${prefix}/bin/${program}")
    file(STRINGS "${prefix}/bin/${program}" paths REGEX "/data")
    foreach(p ${paths})
      foreach(data "${SOURCE_DIR}/data" "${BINARY_DIR}/share/hairstudio/data")
        string(FIND "${p}" "${data}" pos)
        if(NOT pos EQUAL -1)
          message(FATAL_ERROR "${prefix}/bin/${program} names ${data}: \"${p}\"")
        endif()
      endforeach()
    endforeach()
  endif()
endforeach()

# The downstream project, configured with the same compiler and build type.
set(launcher)
if(LAUNCHER)
  set(launcher "-DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER}")
endif()
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/tests/install/downstream" -B "${WORK}/downstream"
    -G "${GENERATOR}" "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
    "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}" ${launcher} "-DCMAKE_PREFIX_PATH=${prefix}"
    "-DCMAKE_INSTALL_PREFIX=${prefix}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
expect_contains("${LAST}" "HairStudio_DIR: ${prefix}/lib/cmake/HairStudio")
run(${CMAKE_COMMAND} --build "${WORK}/downstream")
run(${CMAKE_COMMAND} --install "${WORK}/downstream")

# Installed programs, run with HAIR_STUDIO_DATA unset, find the installed data folder.
run(${CMAKE_COMMAND} -E env --unset=HAIR_STUDIO_DATA "${prefix}/bin/downstream")
message("${LAST}")
expect_contains("${LAST}" "data folder: ${prefix}/share/hairstudio/data\n")
if(NOT LAST MATCHES "wisp [0-9]+: [1-9][0-9]* strands")
  message(FATAL_ERROR "no strands generated:\n${LAST}")
endif()
run(${CMAKE_COMMAND} -E env --unset=HAIR_STUDIO_DATA "${prefix}/bin/hairgen" info)
expect_contains("${LAST}" "path: \"${prefix}/share/hairstudio/data/mannequin_head.obj\"")
run("${prefix}/bin/hairgen" --version)
message("installed hairgen: ${LAST}")
