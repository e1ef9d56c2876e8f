# hairgen fill end to end: a style that fills the default head's scalp, valid on that head,
# generating hair, the same bytes for the same seed and other wisps for another; bad options
# refused with a message and the usage / bad-input exit codes.
# A parting drawn as a strip of triangles (--part-along) combs the hair from it.
# Run by ctest with -DHAIRGEN=<binary> -DWORK=<scratch dir> -DFIXTURES=<tests/hairgen>.

cmake_policy(VERSION 3.22)

file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

include("${CMAKE_CURRENT_LIST_DIR}/../scripts/checks.cmake")

run(0 fill --wisps 60 --length 6 --part left --flow back --seed 3 --out filled.json)
expect_contains("${LAST_OUT}" "60 wisps of 6 cm")
file(READ "${WORK}/filled.json" style)
expect_contains("${style}" "\"fill 60\"")
expect_contains("${style}" "\"new_wisp_length\": 6")
string(JSON wisp_count LENGTH "${style}" wisps)
if(NOT wisp_count EQUAL 60)
  message(FATAL_ERROR "hairgen fill --wisps 60 wrote ${wisp_count} wisps")
endif()
run(0 validate --style filled.json)
run(0 generate --style filled.json --out filled.hair --preview 0.05)

# Deterministic: the same options give the same file; another seed other wisps.
run(0 fill --wisps 60 --length 6 --part left --flow back --seed 3 --name filled --out again.json)
expect_same("${WORK}/filled.json" "${WORK}/again.json")
run(0 fill --wisps 60 --length 6 --part left --flow back --seed 4 --out other.json)
file(SHA256 "${WORK}/filled.json" h3)
file(SHA256 "${WORK}/other.json" h4)
if(h3 STREQUAL h4)
  message(FATAL_ERROR "hairgen fill --seed did not change the wisps")
endif()
run(0 fill --wisps 20 --length 4 --part none --flow 0.2,-1,0 --out vector.json)

# A drawn parting: the strip of side_parting.txt (3 cm to the left) instead of a preset. The
# same partition (same seed and wisps), other key strands than the left preset's and no parting's.
run(0 fill --wisps 60 --length 6 --part-along "${FIXTURES}/side_parting.txt" --flow back --seed 3
    --out drawn.json)
run(0 validate --style drawn.json)
run(0 fill --wisps 60 --length 6 --part none --flow back --seed 3 --out unparted.json)
file(READ "${WORK}/drawn.json" drawn)
file(READ "${WORK}/unparted.json" unparted)
string(JSON drawn_tris GET "${drawn}" wisps 7 triangles)
string(JSON filled_tris GET "${style}" wisps 7 triangles)
string(JSON drawn_keys GET "${drawn}" wisps 7 control_points)
string(JSON filled_keys GET "${style}" wisps 7 control_points)
string(JSON unparted_keys GET "${unparted}" wisps 7 control_points)
if(NOT drawn_tris STREQUAL filled_tris)
  message(FATAL_ERROR "--part-along changed the partition")
endif()
if(drawn_keys STREQUAL filled_keys OR drawn_keys STREQUAL unparted_keys)
  message(FATAL_ERROR "--part-along combed wisp 7 as the left preset or no parting does")
endif()
# A refined scalp (--refine-scalp): the head is written beside the style with its scalp
# sidecar, four times the scalp triangles a level, and the style names it and validates on it.
run(0 fill --wisps 30 --length 4 --refine-scalp 1 --out refined.json)
expect_contains("${LAST_OUT}" "wrote refined_head.obj: the scalp refined 1 time(s), 6176 to 24704 triangles")
if(NOT EXISTS "${WORK}/refined_head.obj" OR NOT EXISTS "${WORK}/refined_head.scalp.txt")
  message(FATAL_ERROR "hairgen fill --refine-scalp did not write the refined head and its scalp")
endif()
file(READ "${WORK}/refined.json" refined)
string(JSON refined_head GET "${refined}" head path)
if(NOT refined_head STREQUAL "refined_head.obj")
  message(FATAL_ERROR "the refined style names ${refined_head}, not refined_head.obj")
endif()
run(0 validate --style refined.json)
expect_contains("${LAST_OUT}" "on 24704 scalp triangles")
# auto: enough levels for 16 triangles a wisp (6,176 already hold 30 wisps: no refinement).
run(0 fill --wisps 30 --length 4 --refine-scalp auto --out unrefined.json)
if(EXISTS "${WORK}/unrefined_head.obj")
  message(FATAL_ERROR "--refine-scalp auto refined a scalp fine enough already")
endif()
run(3 fill --wisps 30 --length 4 --refine-scalp 9 --out bad.json)
expect_contains("${LAST_ERR}" "--refine-scalp: auto or a level count 0 to 4, got '9'")
run(3 fill --wisps 30 --length 4 --refine-scalp 1 --head-out head.ply --out bad.json)
expect_contains("${LAST_ERR}" "--head-out: the refined head is written as .obj")
file(WRITE "${WORK}/strip_out_of_range.txt" "12\n13\n999999\n")
run(3 fill --wisps 20 --length 4 --part-along strip_out_of_range.txt --out bad.json)
expect_contains("${LAST_ERR}" "--part-along strip_out_of_range.txt: parting line: triangle 999999 is out of range")
file(WRITE "${WORK}/strip_one.txt" "12\n12\n")
run(3 fill --wisps 20 --length 4 --part-along strip_one.txt --out bad.json)
expect_contains("${LAST_ERR}" "at least 2 distinct triangles, got 1")

# Bad input: a clear message, no file.
run(3 fill --wisps 20 --length 4 --part middle --out bad.json)
expect_contains("${LAST_ERR}" "centre, left, right, none")
run(3 fill --wisps 20 --length 4 --flow sideways --out bad.json)
expect_contains("${LAST_ERR}" "back, forward, down or a vector")
run(3 fill --wisps 100000 --length 4 --out bad.json)
expect_contains("${LAST_ERR}" "a wisp needs at least one triangle")
run(3 fill --wisps 20 --length 4 --out bad.txt)
expect_contains("${LAST_ERR}" ".json")
run(2 fill --wisps 0 --length 4 --out bad.json)
run(2 fill --wisps 20 --length -1 --out bad.json)
run(2 fill --wisps 20 --length 4)
if(EXISTS "${WORK}/bad.json" OR EXISTS "${WORK}/bad.txt")
  message(FATAL_ERROR "a refused hairgen fill wrote its output")
endif()
