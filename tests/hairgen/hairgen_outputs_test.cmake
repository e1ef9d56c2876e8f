# hairgen's outputs (issue 11, "Inputs that cannot hang, bloat or lie"): two outputs of one
# command that are one file (same path, via .., a symbolic link, a hard link, a sidecar) are
# refused naming both options; a command whose outputs cannot all be written leaves none of its
# new files, the previous ones as they were and no staging folder.
# Run by ctest with -DHAIRGEN=<binary> -DWORK=<scratch dir> -DDATA=<repository data/>.

cmake_policy(VERSION 3.22)

file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(style "${DATA}/styles/smooth_medium.json")
set(small --style ${style} --preview 0.01)

include("${CMAKE_CURRENT_LIST_DIR}/../scripts/checks.cmake")

function(expect_error expected)
  if(NOT LAST_ERR STREQUAL "hairgen: error: ${expected}\n")
    message(FATAL_ERROR "expected the error\n  hairgen: error: ${expected}\ngot\n  ${LAST_ERR}")
  endif()
endfunction()

# The folder holds exactly `names` (sorted), so no new file and no staging folder is left.
function(expect_folder)
  file(GLOB entries RELATIVE "${WORK}" LIST_DIRECTORIES true "${WORK}/*" "${WORK}/.*")
  list(SORT entries)
  set(expected ${ARGN})
  list(SORT expected)
  if(NOT "${entries}" STREQUAL "${expected}")
    message(FATAL_ERROR "the folder holds '${entries}', expected '${expected}'")
  endif()
endfunction()

function(expect_text file text)
  file(READ "${WORK}/${file}" content)
  if(NOT content STREQUAL text)
    message(FATAL_ERROR "${file} changed: '${content}', expected '${text}'")
  endif()
endfunction()

# One file under two options, however it is spelt: nothing is written.
run(3 generate ${small} --out X.hair --keys X.hair)
expect_error("X.hair: --keys names the same file as --out (X.hair); give each output its own file")
file(MAKE_DIRECTORY "${WORK}/sub")
run(3 generate ${small} --out X.hair --keys sub/../X.hair)
expect_error("sub/../X.hair: --keys names the same file as --out (X.hair); give each output its own file")
run(3 generate ${small} --out X.hair --stats X.hair.provenance.json)
expect_error("X.hair.provenance.json: --stats names the same file as the provenance sidecar of --out (X.hair); give each output its own file")
run(3 generate ${small} --out X.obj --stats X.obj)
expect_error("X.obj: --stats must end in .json or .csv")
expect_folder(sub)

file(WRITE "${WORK}/X.hair" "previous X")
file(CREATE_LINK X.hair "${WORK}/link.hair" SYMBOLIC)
run(3 generate ${small} --out X.hair --keys link.hair)
expect_error("link.hair: --keys names the same file as --out (X.hair); give each output its own file")
file(REMOVE "${WORK}/link.hair")
file(CREATE_LINK "${WORK}/X.hair" "${WORK}/hard.hair")
run(3 generate ${small} --out hard.hair --keys X.hair)
expect_error("X.hair: --keys names the same file as --out (hard.hair); give each output its own file")
file(REMOVE "${WORK}/hard.hair")
expect_text(X.hair "previous X")
expect_folder(X.hair sub)

# All or nothing. A missing folder for one output: refused before any work, nothing written.
run(3 generate ${small} --out X.hair --stats S.csv --keys gone/K.hair)
expect_error("gone/K.hair: cannot write into gone: No such file or directory")
expect_text(X.hair "previous X")
expect_folder(X.hair sub)
# An output that is a folder.
file(MAKE_DIRECTORY "${WORK}/K.hair")
run(3 generate ${small} --out X.hair --keys K.hair)
expect_error("K.hair: is a directory")
file(REMOVE_RECURSE "${WORK}/K.hair")
expect_folder(X.hair sub)

# The disk refuses part-way (a file size limit: EFBIG, as a full disk gives ENOSPC): the small
# key strands fit, the strands do not; none of the three outputs nor their sidecars is left,
# and the previous files are kept.
file(WRITE "${WORK}/S.csv" "previous S")
find_program(SH sh REQUIRED)
execute_process(COMMAND ${SH} -c "ulimit -f 64 && exec \"$0\" \"$@\"" ${HAIRGEN} generate
                        --style ${style} --preview 0.2 --keys K.hair --stats S.csv --out X.hair
                WORKING_DIRECTORY "${WORK}" RESULT_VARIABLE rc ERROR_VARIABLE LAST_ERR
                OUTPUT_QUIET)
if(NOT rc EQUAL 3)
  message(FATAL_ERROR "generate under a file size limit: exit ${rc}, expected 3\n${LAST_ERR}")
endif()
expect_error("X.hair: cannot write: File too large")
expect_text(X.hair "previous X")
expect_text(S.csv "previous S")
expect_folder(S.csv X.hair sub)

# Without the limit the same command writes all of them, sidecars included, and no staging.
run(0 generate ${small} --keys K.hair --stats S.csv --out X.hair)
expect_folder(K.hair K.hair.provenance.json S.csv S.csv.provenance.json X.hair
              X.hair.provenance.json sub)

# reproduce: the record it reads is an input, so neither it nor its sidecar is overwritten.
run(3 reproduce X.hair --out X.hair)
expect_error("X.hair: --out would overwrite the input file X.hair")
run(3 reproduce S.csv.provenance.json --out S.csv)
expect_error("S.csv.provenance.json: the provenance sidecar of --out would overwrite the input file S.csv.provenance.json")
run(0 reproduce X.hair --out Y.hair)
expect_folder(K.hair K.hair.provenance.json S.csv S.csv.provenance.json X.hair
              X.hair.provenance.json Y.hair Y.hair.provenance.json sub)
