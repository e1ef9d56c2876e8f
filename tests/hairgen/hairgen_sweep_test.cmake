# End-to-end test of `hairgen sweep`: the issue's acceptance case (3 parameters x 5 values x 3
# seeds from one command, rerun to the same bytes), job counts, resuming, shards merged, --list,
# --merge, refusing another sweep's folder, reproducing one run, bad --vary options.
# Run by ctest with -DHAIRGEN=<binary> -DWORK=<scratch dir> -DFIXTURES=<tests/hairgen>.
# The style is sweep_style.json: three wisps (ids 100-102) of the smooth demo style, about 450
# strands, so that the 375 runs take seconds in a Debug build.

cmake_policy(VERSION 3.22)  # quoted arguments are strings, never variable names

file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

include("${CMAKE_CURRENT_LIST_DIR}/../scripts/checks.cmake")

set(style "${FIXTURES}/sweep_style.json")
set(grid --vary 100.density=80:160:20 --vary 100.max_offset=0.1:0.3:0.05
         --vary all.length_sd=0.01:0.05:0.01 --seeds 1:3)

# The acceptance case: 5 x 5 x 5 values x 3 seeds = 375 runs from one command; a fresh rerun with
# another job count gives the same bytes.
run(0 sweep --style ${style} ${grid} --out a --jobs 2)
expect_contains("${LAST_OUT}" "375 runs")
expect_contains("${LAST_OUT}" "0 already finished (skipped), 375 to run")
expect_contains("${LAST_OUT}" "wrote a/sweep.csv: 375 rows")
run(0 sweep --style ${style} ${grid} --out b --jobs 1)
expect_same("${WORK}/a/sweep.csv" "${WORK}/b/sweep.csv")
expect_same("${WORK}/a/sweep.json" "${WORK}/b/sweep.json")

# The table: a header, then one row per run in run order; the first range is the outermost loop,
# the seeds the innermost; the values are as typed (0.15, not 0.15000000000000002).
file(STRINGS "${WORK}/a/sweep.csv" rows)
list(LENGTH rows n_rows)
list(GET rows 0 header)
list(GET rows 1 row0)
list(GET rows 2 row1)
list(GET rows 4 row3)
list(GET rows 375 row374)
if(NOT n_rows EQUAL 376)
  message(FATAL_ERROR "sweep.csv has ${n_rows} lines, expected 376")
endif()
expect_contains("${header}" "run,seed,100.density,100.max_offset,all.length_sd,strand_count,point_count,")
expect_contains("${header}" ",wisp100_achieved_density,")
expect_contains("${row0}" "0,1,80,0.1,0.01,")
expect_contains("${row1}" "1,2,80,0.1,0.01,")
expect_contains("${row3}" "3,1,80,0.1,0.02,")
expect_contains("${row374}" "374,3,160,0.3,0.05,")
list(GET rows 49 row48)  # i = ((0 * 5 + 3) * 5 + 1) * 3 + 0 = 48: max_offset index 3, length_sd index 1
expect_contains("${row48}" "48,1,80,0.25,0.02,")
# A denser wisp 100 has more strands: the achieved density follows the requested one.
string(REPLACE "," ";" h "${header}")
list(FIND h wisp100_achieved_density col)
string(REPLACE "," ";" first "${row0}")
string(REPLACE "," ";" last "${row374}")
list(GET first ${col} density_low)
list(GET last ${col} density_high)
if(NOT density_low LESS 100 OR NOT density_high GREATER 140)
  message(FATAL_ERROR "wisp 100's achieved density ${density_low} at 80/cm2 and ${density_high} at 160/cm2")
endif()

# Resuming: a rerun skips every finished run and rebuilds the same sweep.csv; runs whose row is gone
# (killed before it was written) run again.
file(REMOVE "${WORK}/a/sweep.csv" "${WORK}/a/runs/00007.csv" "${WORK}/a/runs/00300.csv")
run(0 sweep --style ${style} ${grid} --out a)
expect_contains("${LAST_OUT}" "373 already finished (skipped), 2 to run")
expect_contains("${LAST_OUT}" "hairgen: run 7 ")
expect_same("${WORK}/a/sweep.csv" "${WORK}/b/sweep.csv")
run(0 sweep --style ${style} ${grid} --out a)
expect_contains("${LAST_OUT}" "375 already finished (skipped), 0 to run")

# Each run's record reproduces its row, bit for bit.
run(0 reproduce a/runs/00048.csv --out r48.csv)
expect_same("${WORK}/a/runs/00048.csv" "${WORK}/r48.csv")
expect_same("${WORK}/a/runs/00048.csv.provenance.json" "${WORK}/r48.csv.provenance.json")
file(READ "${WORK}/a/runs/00048.csv.provenance.json" record)
string(JSON record_run GET "${record}" parameters sweep run)
string(JSON record_seed GET "${record}" seeds override)
string(JSON record_value GET "${record}" parameters sweep settings 1 value)
string(JSON record_arg LENGTH "${record}" command)
math(EXPR last_arg "${record_arg} - 1")
string(JSON record_last GET "${record}" command ${last_arg})
if(NOT record_run EQUAL 48 OR NOT record_seed EQUAL 1 OR NOT record_value STREQUAL "0.25"
   OR NOT record_last EQUAL 48)
  message(FATAL_ERROR "runs/00048.csv.provenance.json: run ${record_run}, seed ${record_seed}, "
          "max_offset ${record_value}, last argument ${record_last}")
endif()

# A folder made by another sweep is refused, saying what differs.
run(3 sweep --style ${style} --vary 100.density=80:180:20 --vary 100.max_offset=0.1:0.3:0.05
    --vary all.length_sd=0.01:0.05:0.01 --seeds 1:3 --out a)
expect_contains("${LAST_ERR}" "holds another sweep")
expect_contains("${LAST_ERR}" "100.density=80:180:20")
run(3 sweep --style ${style} ${grid} --out a --bins 10)
expect_contains("${LAST_ERR}" "bins")

# Shards: 1/3, 2/3, 3/3 run separately (the last one merges), and --merge, give the bytes of one
# run, here on a smaller grid with each run's hair written too.
set(small --vary 101.density=100:140:20 --vary 102.offset_growth=0:0.02:0.01 --seeds 4:5 --hair obj)
run(0 sweep --style ${style} ${small} --out whole --jobs 2)
expect_contains("${LAST_OUT}" "18 runs")
run(0 sweep --style ${style} ${small} --out sharded --shard 1/3)
expect_contains("${LAST_OUT}" "shard 1/3: 6 runs")
expect_contains("${LAST_OUT}" "6 of 18 runs finished")
if(EXISTS "${WORK}/sharded/sweep.csv")
  message(FATAL_ERROR "a shard wrote sweep.csv before every run had its row")
endif()
run(3 sweep --style ${style} ${small} --out sharded --merge)
expect_contains("${LAST_ERR}" "12 of 18 runs have no row yet (runs 1, 2, 4, 5,")
run(0 sweep --style ${style} ${small} --out sharded --shard 2/3 --jobs 1)
run(0 sweep --style ${style} ${small} --out sharded --shard 3/3)
expect_contains("${LAST_OUT}" "wrote sharded/sweep.csv: 18 rows")
expect_same("${WORK}/whole/sweep.csv" "${WORK}/sharded/sweep.csv")
file(REMOVE "${WORK}/sharded/sweep.csv")
run(0 sweep --style ${style} ${small} --out sharded --merge)
expect_same("${WORK}/whole/sweep.csv" "${WORK}/sharded/sweep.csv")
expect_same("${WORK}/whole/runs/00011.csv" "${WORK}/sharded/runs/00011.csv")
# (The hair files' records name their own --out folder; reproducing gives the same bytes.)
run(0 reproduce sharded/runs/00011.obj --out r11.obj)
expect_same("${WORK}/sharded/runs/00011.obj" "${WORK}/r11.obj")
file(STRINGS "${WORK}/whole/sweep.csv" small_header LIMIT_COUNT 1)
expect_contains("${small_header}" ",wisp101_strand_count,")
expect_contains("${small_header}" ",wisp102_offset_growth_slope_cm_per_control_point,")
expect_contains("${small_header}" ",length_mean_cm,")

# --list: one command per run (of the shard), each running exactly that run.
run(0 sweep --style ${style} ${small} --out listed --list --shard 2/3)
string(STRIP "${LAST_OUT}" listing)
string(REPLACE "\n" ";" commands "${listing}")
list(LENGTH commands n_commands)
list(GET commands 0 command1)
if(NOT n_commands EQUAL 6)
  message(FATAL_ERROR "--list --shard 2/3 printed ${n_commands} commands:\n${LAST_OUT}")
endif()
expect_contains("${command1}" " sweep --style ")
expect_contains("${command1}" " --seeds 4:5 --out listed --hair obj --bins 20 --run 1")
if(EXISTS "${WORK}/listed")
  message(FATAL_ERROR "--list created the sweep folder")
endif()
run(0 sweep --style ${style} ${small} --out listed --run 1)
expect_contains("${LAST_OUT}" "run 1: 1 runs, 0 already finished (skipped), 1 to run")
expect_same("${WORK}/whole/runs/00001.csv" "${WORK}/listed/runs/00001.csv")

# Bad options: usage errors exit 2, bad values 3 naming the --vary at fault.
run(2 sweep --style ${style} --seeds 1:3 --out x)
run(2 sweep --style ${style} ${small} --out x --jobs -1)
run(2 sweep --style ${style} ${small} --out x --shard 1/2 --run 0)
run(3 sweep --style ${style} --vary 100.density=80:2500:20 --out x)
expect_contains("${LAST_ERR}" "--vary 100.density=80:2500:20")
expect_contains("${LAST_ERR}" "density: must be a number in [0, 2000], got 2020")
run(3 sweep --style ${style} --vary 999.density=80:160:20 --out x)
expect_contains("${LAST_ERR}" "no wisp with id 999")
run(3 sweep --style ${style} --vary 100.thickness=1:2:1 --out x)
expect_contains("${LAST_ERR}" "unknown parameter \"thickness\"")
run(3 sweep --style ${style} --vary 100.density=80:170:20 --out x)
expect_contains("${LAST_ERR}" "STOP must be START + n STEP")
run(3 sweep --style ${style} --vary all.samples_per_segment=2:3:0.5 --out x)
expect_contains("${LAST_ERR}" "samples_per_segment must be a whole number, got 2.5")
run(3 sweep --style ${style} ${small} --out x --shard 4/3)
run(3 sweep --style ${style} ${small} --out x --run 18)
expect_contains("${LAST_ERR}" "out of range")
if(EXISTS "${WORK}/x")
  message(FATAL_ERROR "a refused sweep created its folder")
endif()
message(STATUS "hairgen sweep: all checks passed")
