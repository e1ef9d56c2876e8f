# End-to-end test of the hairgen binary: subcommands, exit codes, outputs, determinism.
# Run by ctest with -DHAIRGEN=<binary> -DWORK=<scratch dir> -DDATA=<repository data/>.

file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

function(run expected_rc)
  execute_process(COMMAND ${HAIRGEN} ${ARGN} WORKING_DIRECTORY "${WORK}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expected_rc)
    message(FATAL_ERROR "hairgen ${ARGN}: exit ${rc}, expected ${expected_rc}\n${out}\n${err}")
  endif()
  set(LAST_OUT "${out}" PARENT_SCOPE)
  set(LAST_ERR "${err}" PARENT_SCOPE)
endfunction()

function(expect_contains text what)
  string(FIND "${text}" "${what}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "expected to find '${what}' in:\n${text}")
  endif()
endfunction()

function(expect_same a b)
  file(SHA256 "${a}" ha)
  file(SHA256 "${b}" hb)
  if(NOT ha STREQUAL hb)
    message(FATAL_ERROR "${a} and ${b} differ")
  endif()
endfunction()

# No arguments: the demo style on the default head, as a HAIR file, identical on a rerun.
run(0)
expect_contains("${LAST_OUT}" "smooth_medium.hair")
if(NOT EXISTS "${WORK}/smooth_medium.hair")
  message(FATAL_ERROR "hairgen with no arguments wrote no smooth_medium.hair")
endif()
file(RENAME "${WORK}/smooth_medium.hair" "${WORK}/first.hair")
run(0)
expect_same("${WORK}/first.hair" "${WORK}/smooth_medium.hair")
file(READ "${WORK}/first.hair" magic LIMIT 4 HEX)
if(NOT magic STREQUAL "48414952")
  message(FATAL_ERROR "output does not start with the HAIR signature")
endif()

# Every format, stats and keys; 1 and 2 threads give the same bytes.
set(curly "${DATA}/styles/curly_short.json")
run(0 generate --style ${curly} --out curly1.hair --threads 1 --stats curly.json --keys keys.obj)
run(0 generate --style ${curly} --out curly2.hair --threads 2)
expect_same("${WORK}/curly1.hair" "${WORK}/curly2.hair")
run(0 generate --style ${curly} --out curly.obj --stats curly.csv)
run(0 generate --style ${curly} --out curly.usda --preview 0.1)
file(READ "${WORK}/curly.usda" usda LIMIT 400)
expect_contains("${usda}" "upAxis = \"Y\"")
file(READ "${WORK}/curly.json" stats)
expect_contains("${stats}" "\"achieved_density\"")
file(READ "${WORK}/curly.csv" csv)
expect_contains("${csv}" "strand_count")
run(0 generate --style ${curly} --out seeded.hair --seed 7)
file(SHA256 "${WORK}/seeded.hair" h_seed)
file(SHA256 "${WORK}/curly1.hair" h_style)
if(h_seed STREQUAL h_style)
  message(FATAL_ERROR "--seed did not change the strands")
endif()

# validate and info.
run(0 validate --style ${DATA}/styles/smooth_medium.json)
expect_contains("${LAST_OUT}" "valid")
run(0 validate --style ${curly})
run(0 info --json)
expect_contains("${LAST_OUT}" "\"scalp_area_cm2\"")

# Help for every subcommand.
foreach(sub "" generate validate info)
  if(sub STREQUAL "")
    run(0 --help)
  else()
    run(0 ${sub} --help)
  endif()
endforeach()

# Usage errors exit 2.
run(2 --no-such-option)
run(2 generate --threads -3)
run(2 validate)

# Bad input exits 3 and names the file.
run(3 generate --style "${WORK}/missing.json")
expect_contains("${LAST_ERR}" "missing.json")
file(WRITE "${WORK}/broken.json" "{ \"format\": \"hair-studio-style\", ")
run(3 validate --style "${WORK}/broken.json")
expect_contains("${LAST_ERR}" "broken.json")
file(WRITE "${WORK}/empty.obj" "")
run(3 info --head "${WORK}/empty.obj")
expect_contains("${LAST_ERR}" "empty.obj")
run(3 generate --out "${WORK}/hair.png")
expect_contains("${LAST_ERR}" "hair.png")
run(3 generate --out "${WORK}/no/such/dir/x.hair")
message(STATUS "hairgen CLI: all checks passed")
