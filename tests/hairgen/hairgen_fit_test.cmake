# hairgen fit end to end: a reference generated from the three-wisp fixture on the default head,
# fitted with K = 3 and with K = 2,3: valid styles that generate hair, each with its fit record
# (the reference's SHA-256, K, seed, tolerances), and the table of figures; the same bytes for the
# same run, the same style for any thread count; roots off the scalp left out or snapped; bad
# options refused with a message, the usage / bad-input exit codes and no file written.
# Run by ctest with -DHAIRGEN=<binary> -DWORK=<scratch dir> -DDATA=<data dir> -DFIXTURES=<dir>.

cmake_policy(VERSION 3.22)

file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

include("${CMAKE_CURRENT_LIST_DIR}/../scripts/checks.cmake")

set(HEAD "${DATA}/mannequin_head.obj")
run(0 generate --style "${FIXTURES}/sweep_style.json" --head "${HEAD}" --out ref.hair)
string(REGEX MATCH "([0-9]+) strands" strands "${LAST_OUT}")
set(strands "${CMAKE_MATCH_1}")

# One K: the style, valid on the head it names, generating hair; its record; the table.
run(0 fit --hair ref.hair --head "${HEAD}" --wisps 3 --out fit.json)
expect_contains("${LAST_OUT}" "wrote fit.json: 3 wisps from ${strands} of ${strands} reference strands")
expect_contains("${LAST_OUT}" "0 off the scalp by more than 0.1 cm")
expect_contains("${LAST_OUT}" "key strands: RMS")
expect_contains("${LAST_OUT}" "regenerated: mean nearest-strand distance")
file(READ "${WORK}/fit.json" style)
string(JSON wisp_count LENGTH "${style}" wisps)
if(NOT wisp_count EQUAL 3)
  message(FATAL_ERROR "hairgen fit --wisps 3 wrote ${wisp_count} wisps")
endif()
string(JSON record_format GET "${style}" x-fit format)
string(JSON record_sha GET "${style}" x-fit reference sha256)
string(JSON record_k GET "${style}" x-fit parameters wisps)
file(SHA256 "${WORK}/ref.hair" ref_sha)
if(NOT record_format STREQUAL "hair-studio-fit" OR NOT record_sha STREQUAL ref_sha
   OR NOT record_k EQUAL 3)
  message(FATAL_ERROR "the fit record is not the run's: ${record_format} ${record_sha} ${record_k} "
                      "(reference ${ref_sha})")
endif()
expect_contains("${style}" "\"root_tolerance_cm\": 0.1,")
expect_contains("${style}" "\"key_tolerance_cm\": 0.02,")
expect_contains("${style}" "\"seed\": 1,")
run(0 validate --style fit.json)
run(0 generate --style fit.json --out fit.hair --preview 0.5)
file(STRINGS "${WORK}/fit.csv" table)
list(LENGTH table rows)
if(NOT rows EQUAL 2)
  message(FATAL_ERROR "fit.csv has ${rows} lines, expected a header and one row")
endif()
list(GET table 1 row)
string(FIND "${row}" "3,fit.json,1,${strands},${strands},${strands}," at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "fit.csv's row is not the fit's: ${row}")
endif()
# The point precision, recall and F1 of the regenerated hair against the reference, last: at
# (4 mm, 40 deg) the fitted style's hair matches most of its own reference.
list(GET table 0 header)
string(FIND "${header}" ",point_precision_2mm_20deg,point_recall_2mm_20deg,point_f1_2mm_20deg,"
       at)
if(at LESS 0 OR NOT header MATCHES ",point_f1_4mm_40deg$")
  message(FATAL_ERROR "fit.csv's header has no point match columns: ${header}")
endif()
if(NOT row MATCHES ",([0-9.e-]+),([0-9.e-]+),([0-9.e-]+)$")
  message(FATAL_ERROR "fit.csv's row ends without point match figures: ${row}")
endif()
if(CMAKE_MATCH_3 LESS 0.5 OR CMAKE_MATCH_3 GREATER 1)
  message(FATAL_ERROR "F1 at (4 mm, 40 deg) of the refitted hair is ${CMAKE_MATCH_3}, below 0.5")
endif()
message(STATUS "fit: point P, R, F1 at (4 mm, 40 deg): ${CMAKE_MATCH_1}, ${CMAKE_MATCH_2}, ${CMAKE_MATCH_3}")

# Several K: one style each, <stem>_K<k>.json, and one table.
run(0 fit --hair ref.hair --head "${HEAD}" --wisps 2,3 --out multi.json --key medoid --threads 1)
expect_contains("${LAST_OUT}" "wrote multi_K2.json: 2 wisps")
expect_contains("${LAST_OUT}" "wrote multi_K3.json: 3 wisps")
expect_contains("${LAST_OUT}" "wrote multi.csv: figures of 2 fits")
file(STRINGS "${WORK}/multi.csv" table)
list(LENGTH table rows)
if(NOT rows EQUAL 3)
  message(FATAL_ERROR "multi.csv has ${rows} lines, expected a header and two rows")
endif()
run(0 validate --style multi_K2.json)

# Deterministic: the same run writes the same bytes; another thread count the same style (its
# record says how many threads were asked for).
file(RENAME "${WORK}/multi_K3.json" "${WORK}/first_K3.json")
run(0 fit --hair ref.hair --head "${HEAD}" --wisps 2,3 --out multi.json --key medoid --threads 1)
expect_same("${WORK}/first_K3.json" "${WORK}/multi_K3.json")
file(READ "${WORK}/multi_K3.json" one_thread)
run(0 fit --hair ref.hair --head "${HEAD}" --wisps 2,3 --out multi.json --key medoid --threads 2)
file(READ "${WORK}/multi_K3.json" two_threads)
string(JSON one_thread REMOVE "${one_thread}" x-fit)
string(JSON two_threads REMOVE "${two_threads}" x-fit)
if(NOT one_thread STREQUAL two_threads)
  message(FATAL_ERROR "hairgen fit --threads 1 and --threads 2 fitted different styles")
endif()

# Roots off the scalp: the hair scaled by 1.3 about the head's origin (inside it), every root off
# the scalp; left out there is nothing to fit, snapped it fits.
run(3 fit --hair ref.hair --head "${HEAD}" --wisps 3 --out lifted.json
    --hair-transform 1.3 1 0 0 0 0 0 0)
expect_contains("${LAST_ERR}" "no usable reference strand")
expect_contains("${LAST_ERR}" "${strands} with the root off the scalp by more than 0.1 cm")
run(0 fit --hair ref.hair --head "${HEAD}" --wisps 3 --out lifted.json
    --hair-transform 1.3 1 0 0 0 0 0 0 --snap-roots)
expect_contains("${LAST_OUT}" "${strands} off the scalp by more than 0.1 cm")
expect_contains("${LAST_OUT}" "snapped onto it")
run(0 validate --style lifted.json)

# Bad input: a clear message, no file.
run(3 fit --hair ref.hair --head "${HEAD}" --wisps 100000 --out bad.json)
expect_contains("${LAST_ERR}" "a wisp needs a strand")
run(3 fit --hair ref.hair --head "${HEAD}" --wisps 3,3 --out bad.json)
expect_contains("${LAST_ERR}" "given twice")
run(3 fit --hair ref.hair --head "${HEAD}" --wisps 3 --out bad.txt)
expect_contains("${LAST_ERR}" ".json")
run(3 fit --hair ref.hair --head "${HEAD}" --wisps 3 --out bad.json --table bad.txt)
expect_contains("${LAST_ERR}" ".csv")
run(3 fit --hair missing.hair --head "${HEAD}" --wisps 3 --out bad.json)
run(3 fit --hair ref.hair --head "${HEAD}" --wisps 3 --out ref.hair.json --table ref.hair)
run(2 fit --hair ref.hair --head "${HEAD}" --wisps 0 --out bad.json)
run(2 fit --hair ref.hair --head "${HEAD}" --wisps 3 --key median --out bad.json)
run(2 fit --hair ref.hair --head "${HEAD}" --wisps 3)
foreach(f bad.json bad.csv bad.txt ref.hair.json)
  if(EXISTS "${WORK}/${f}")
    message(FATAL_ERROR "a refused hairgen fit wrote ${f}")
  endif()
endforeach()
