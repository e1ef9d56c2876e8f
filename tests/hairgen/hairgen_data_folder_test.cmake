# hairgen's data folder (hair/base/data_folder.h): without HAIR_STUDIO_DATA the build tree's
# share/hairstudio/data; with it, that folder; set to something that is not a folder, an error
# naming it (exit 3). `hairgen info` prints the path of the default head it loaded.
# Run by ctest with -DHAIRGEN=<binary> -DWORK=<scratch dir> -DDATA=<repository data/>
# -DBUILD_DATA=<build tree's share/hairstudio/data>.

cmake_policy(VERSION 3.22)

file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/data")
file(COPY "${DATA}/mannequin_head.obj" "${DATA}/mannequin_head.scalp.txt" DESTINATION "${WORK}/data")

# info <expected rc> <environment setting>...: `hairgen info` under that environment.
function(info expected_rc)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env ${ARGN} ${HAIRGEN} info
                  WORKING_DIRECTORY "${WORK}" RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL expected_rc)
    message(FATAL_ERROR "hairgen info (${ARGN}): exit ${rc}, expected ${expected_rc}\n${out}\n${err}")
  endif()
  set(LAST "${out}${err}" PARENT_SCOPE)
endfunction()

include("${CMAKE_CURRENT_LIST_DIR}/../scripts/checks.cmake")

info(0 --unset=HAIR_STUDIO_DATA)
expect_contains("${LAST}" "path: \"${BUILD_DATA}/mannequin_head.obj\"")

info(0 "HAIR_STUDIO_DATA=${WORK}/data")
expect_contains("${LAST}" "path: \"${WORK}/data/mannequin_head.obj\"")
expect_contains("${LAST}" "triangles: 20480")

info(3 "HAIR_STUDIO_DATA=${WORK}/missing")
expect_contains("${LAST}" "HAIR_STUDIO_DATA=${WORK}/missing is not a folder")

# A folder without the head: the variable's folder is the only one looked in.
file(MAKE_DIRECTORY "${WORK}/empty")
info(3 "HAIR_STUDIO_DATA=${WORK}/empty")
expect_contains("${LAST}" "${WORK}/empty/mannequin_head.obj")
