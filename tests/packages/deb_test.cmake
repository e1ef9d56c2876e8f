# The Debian package, end to end (ctest packages.deb, label client; docs/building.md,
# *Packages*): `cpack -G DEB` on this build tree; the package's metadata (`dpkg-deb -f`): its
# name, version, architecture and a Depends of Debian's runtime library packages found by
# dpkg-shlibdeps; its contents (`dpkg-deb -c`): the programs, libhair's headers (not the private
# ones), libraries and CMake package, the data, the desktop entry, the icon and the MIME type, and
# nothing outside /usr; then the package unpacked into a scratch root (`dpkg-deb -x`): the desktop
# entry valid (desktop-file-validate), naming the packaged program and icon, and registered for
# the style's MIME type (update-desktop-database), the MIME type read by update-mime-database, and the unpacked hairgen, with HAIR_STUDIO_DATA unset,
# finding the packaged data and generating what the build tree's hairgen generates.
# Run by ctest with -DBINARY_DIR -DSOURCE_DIR -DWORK -DHAIRGEN (the build tree's) -DVERSION
# -DWITH_APP=ON|OFF.

cmake_policy(VERSION 3.22)
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
include("${CMAKE_CURRENT_LIST_DIR}/../scripts/checks.cmake")

# Runs any command; LAST holds its standard output, LAST_ERR its standard error.
function(run_cmd)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY "${WORK}" RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "`${command}`: exit ${rc}\n${out}\n${err}")
  endif()
  set(LAST "${out}" PARENT_SCOPE)
  set(LAST_ERR "${err}" PARENT_SCOPE)
endfunction()

foreach(tool dpkg-deb dpkg-shlibdeps desktop-file-validate update-desktop-database
             update-mime-database)
  find_program(path_${tool} ${tool})
  if(NOT path_${tool})
    message(FATAL_ERROR "${tool} not found: the package test needs dpkg-dev, desktop-file-utils "
                        "and shared-mime-info (scripts/setup.sh installs them)")
  endif()
endforeach()

# The package.
get_filename_component(cmake_dir "${CMAKE_COMMAND}" DIRECTORY)
find_program(CPACK cpack HINTS "${cmake_dir}" NO_DEFAULT_PATH)
if(NOT CPACK)
  find_program(CPACK cpack REQUIRED)
endif()
string(TIMESTAMP t0 "%s")
run_cmd("${CPACK}" -G DEB --config "${BINARY_DIR}/CPackConfig.cmake" -B "${WORK}")
string(TIMESTAMP t1 "%s")
file(GLOB debs "${WORK}/hairstudio_*.deb")
list(LENGTH debs n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "cpack made ${n} packages hairstudio_*.deb in ${WORK}: ${debs}\n${LAST}")
endif()
set(deb "${debs}")
file(SIZE "${deb}" deb_size)
math(EXPR seconds "${t1} - ${t0}")
message("cpack: ${deb}, ${deb_size} bytes, ${seconds} s")

# Metadata.
run_cmd("${path_dpkg-deb}" -I "${deb}")
message("${LAST}")
function(field name expected)
  execute_process(COMMAND "${path_dpkg-deb}" -f "${deb}" ${name} OUTPUT_VARIABLE value
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT value MATCHES "${expected}")
    message(FATAL_ERROR "the package's ${name} is '${value}', expected to match '${expected}'")
  endif()
  set(FIELD "${value}" PARENT_SCOPE)
endfunction()
execute_process(COMMAND dpkg --print-architecture OUTPUT_VARIABLE arch
                OUTPUT_STRIP_TRAILING_WHITESPACE)
field(Package "^hairstudio$")
string(REPLACE "." "\\." version_re "${VERSION}")
field(Version "^${version_re}$")
field(Architecture "^${arch}$")
field(Maintainer "^.+ <[^ >]+@[^ >]+>$")
field(Section "^graphics$")
field(Description "^interactive styling of virtual hair\n .*hairgen")
# Depends: the runtime packages of the shared libraries the programs link, with versions
# (dpkg-shlibdeps), not a hand-written list.
field(Depends ".")
set(depends "${FIELD}")
set(runtime libc6 libstdc\\+\\+6 libtbb12 libssl3 libgmp10)
if(WITH_APP)
  list(APPEND runtime libqt5core5a libqt5widgets5 libvtk9\\.1)
endif()
foreach(p ${runtime})
  if(NOT depends MATCHES "(^|, )${p} \\(>= [^)]+\\)")
    message(FATAL_ERROR "Depends does not name ${p} with a version: ${depends}")
  endif()
endforeach()
if(depends MATCHES "-dev")
  message(FATAL_ERROR "Depends names development packages: ${depends}")
endif()

# Contents.
run_cmd("${path_dpkg-deb}" -c "${deb}")
string(REPLACE "\n" ";" lines "${LAST}")
set(contents)
foreach(line ${lines})
  if(line MATCHES " \\./(.*[^/])$")
    list(APPEND contents "${CMAKE_MATCH_1}")
  elseif(line MATCHES " \\./(.*)/$")
    # folders
  elseif(NOT line STREQUAL "")
    message(FATAL_ERROR "unexpected line of dpkg-deb -c: ${line}")
  endif()
endforeach()
set(expected usr/bin/hairgen usr/include/hair/head/head.h usr/include/hair/base/data_folder.h
    usr/include/hair/generation/wisp_generator.h usr/lib/libhair.a usr/lib/libhair_build_info.a
    usr/lib/cmake/HairStudio/HairStudioConfig.cmake
    usr/lib/cmake/HairStudio/HairStudioConfigVersion.cmake
    usr/lib/cmake/HairStudio/HairStudioTargets.cmake
    usr/share/hairstudio/data/mannequin_head.obj usr/share/hairstudio/data/mannequin_head.scalp.txt
    usr/share/hairstudio/data/styles/smooth_medium.json
    usr/share/hairstudio/data/styles/curly_short.json)
if(WITH_APP)
  list(APPEND expected usr/bin/hairstudio usr/share/applications/hairstudio.desktop
       usr/share/icons/hicolor/scalable/apps/hairstudio.svg usr/share/mime/packages/hairstudio.xml)
endif()
foreach(f ${expected})
  if(NOT f IN_LIST contents)
    message(FATAL_ERROR "not in the package: /${f}\ncontents: ${contents}")
  endif()
endforeach()
file(GLOB_RECURSE private_headers RELATIVE "${SOURCE_DIR}/libhair/src" "${SOURCE_DIR}/libhair/src/*.h")
foreach(f ${contents})
  if(NOT f MATCHES "^usr/")
    message(FATAL_ERROR "packaged outside /usr: /${f}")
  endif()
  get_filename_component(name "${f}" NAME)
  foreach(h ${private_headers})
    get_filename_component(private "${h}" NAME)
    if(name STREQUAL private AND f MATCHES "^usr/include/")
      message(FATAL_ERROR "private header libhair/src/${h} packaged as /${f}")
    endif()
  endforeach()
endforeach()
list(LENGTH contents count)
message("contents: ${count} files")

# Unpacked into a scratch root.
set(root "${WORK}/root")
run_cmd("${path_dpkg-deb}" -x "${deb}" "${root}")
if(WITH_APP)
  set(desktop "${root}/usr/share/applications/hairstudio.desktop")
  run_cmd("${path_desktop-file-validate}" "${desktop}")
  if(NOT LAST STREQUAL "" OR NOT LAST_ERR STREQUAL "")
    message(FATAL_ERROR "desktop-file-validate ${desktop}:\n${LAST}${LAST_ERR}")
  endif()
  file(READ "${desktop}" entry)
  expect_contains("${entry}" "\nExec=hairstudio %f\n")
  expect_contains("${entry}" "\nIcon=hairstudio\n")
  expect_contains("${entry}" "\nMimeType=application/x-hairstudio-style+json;\n")
  # The entry opens style files: update-desktop-database's MIME cache of the root lists it.
  run_cmd("${path_update-desktop-database}" "${root}/usr/share/applications")
  file(READ "${root}/usr/share/applications/mimeinfo.cache" mimeinfo)
  expect_contains("${mimeinfo}" "\napplication/x-hairstudio-style+json=hairstudio.desktop;\n")
  # The MIME type as desktops read it: update-mime-database builds the database of the root.
  run_cmd("${path_update-mime-database}" -V "${root}/usr/share/mime")
  if(LAST_ERR MATCHES "[Ee]rror|[Ww]arning|[Ii]nvalid")
    message(FATAL_ERROR "update-mime-database on the packaged MIME type:\n${LAST}${LAST_ERR}")
  endif()
  file(READ "${root}/usr/share/mime/globs2" globs)
  expect_contains("${globs}" ":application/x-hairstudio-style+json:*.style.json\n")
  file(READ "${root}/usr/share/mime/subclasses" subclasses)
  expect_contains("${subclasses}" "application/x-hairstudio-style+json application/json\n")
  file(READ "${root}/usr/share/mime/magic" magic)
  expect_contains("${magic}" "application/x-hairstudio-style+json]")
  expect_contains("${magic}" "\"hair-studio-style\"")
  file(READ "${root}/usr/share/mime/application/x-hairstudio-style+json.xml" type)
  expect_contains("${type}" "<comment>Hair Studio style</comment>")
  # The application starts from the package (the version needs no display).
  run_cmd(${CMAKE_COMMAND} -E env QT_QPA_PLATFORM=offscreen --unset=HAIR_STUDIO_DATA
          "${root}/usr/bin/hairstudio" --version)
  expect_contains("${LAST}${LAST_ERR}" "Hair Studio ${VERSION}")
endif()

# The packaged hairgen on the packaged data. libhair is static, so the programs need only the
# shared libraries of Depends.
set(hairgen "${root}/usr/bin/hairgen")
run_cmd("${hairgen}" --version)
expect_contains("${LAST}" "hairgen ${VERSION}")
run_cmd(${CMAKE_COMMAND} -E env --unset=HAIR_STUDIO_DATA "${hairgen}" info)
expect_contains("${LAST}" "path: \"${root}/usr/share/hairstudio/data/mannequin_head.obj\"")
expect_contains("${LAST}" "triangles: 20480")
run_cmd(${CMAKE_COMMAND} -E env --unset=HAIR_STUDIO_DATA "${hairgen}" generate --preview 0.01
        --out packaged.hair --stats packaged.json)
set(packaged "${LAST}${LAST_ERR}")
message("packaged hairgen: ${packaged}")
if(NOT packaged MATCHES "wrote packaged.hair: ([0-9]+ wisps, [0-9]+ strands, [0-9]+ points)")
  message(FATAL_ERROR "the packaged hairgen generated nothing:\n${packaged}")
endif()
set(packaged_counts "${CMAKE_MATCH_1}")
file(READ "${WORK}/packaged.json" summary)
expect_contains("${summary}" "\"--style\", \"${root}/usr/share/hairstudio/data/styles/smooth_medium.json\"")
run_cmd(${CMAKE_COMMAND} -E env --unset=HAIR_STUDIO_DATA "${HAIRGEN}" generate --preview 0.01
        --out build_tree.hair)
if(NOT "${LAST}${LAST_ERR}" MATCHES "wrote build_tree.hair: ([0-9]+ wisps, [0-9]+ strands, [0-9]+ points)")
  message(FATAL_ERROR "the build tree's hairgen generated nothing:\n${LAST}${LAST_ERR}")
endif()
if(NOT packaged_counts STREQUAL CMAKE_MATCH_1)
  message(FATAL_ERROR "the packaged hairgen made ${packaged_counts}, the build tree's ${CMAKE_MATCH_1}")
endif()
run_cmd("${hairgen}" hair-info --hair packaged.hair)
message("${LAST}")
string(REGEX MATCH "[0-9]+ strands" strands "${packaged_counts}")
string(REGEX REPLACE " strands" "" strands "${strands}")
if(NOT LAST MATCHES "strands: ${strands}\n")
  message(FATAL_ERROR "hair-info of packaged.hair does not report ${strands} strands:\n${LAST}")
endif()
