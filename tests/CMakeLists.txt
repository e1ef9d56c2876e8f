# The sanitizer build (HAIR_SANITIZE, docs/reliability.md): the runtimes' paths, for processes
# that must preload them, and a library that keeps dlopen'ed libraries loaded until exit, for the
# tests that draw with Mesa (keep_libraries_loaded.c says why). Slow tests get more time.
set(HAIR_TEST_TIMEOUT_SCALE 1)
if(HAIR_SANITIZE)
  foreach(runtime asan ubsan)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=lib${runtime}.so
                    OUTPUT_VARIABLE HAIR_${runtime}_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
  endforeach()
  add_library(hair_keep_libraries_loaded SHARED sanitizers/keep_libraries_loaded.c)
  # The runtime's options of scripts/sanitize.sh keep LeakSanitizer alive over a dynamic TLS block
  # 16 bytes into a page (the program says why); skipped where the block lands elsewhere.
  add_library(hair_dynamic_tls_block MODULE sanitizers/dynamic_tls_block.c)
  add_executable(dynamic_tls_at_page_offset_16 sanitizers/dynamic_tls_at_page_offset_16.c)
  target_link_libraries(dynamic_tls_at_page_offset_16 PRIVATE ${CMAKE_DL_LIBS})
  add_test(NAME sanitizers.dynamic_tls_at_page_offset_16
           COMMAND dynamic_tls_at_page_offset_16 $<TARGET_FILE:hair_dynamic_tls_block>)
  set_tests_properties(sanitizers.dynamic_tls_at_page_offset_16 PROPERTIES SKIP_RETURN_CODE 77)
  set(HAIR_GL_TEST_PRELOAD
      "LD_PRELOAD=set:${HAIR_asan_RUNTIME}:$<TARGET_FILE:hair_keep_libraries_loaded>")
  set(HAIR_TEST_TIMEOUT_SCALE 5)
endif()

add_executable(libhair_tests
  libhair/analysis/test_hair_compare.cpp
  libhair/analysis/test_hair_statistics.cpp
  libhair/analysis/test_reference_statistics.cpp
  libhair/analysis/test_statistics_export.cpp
  libhair/base/test_atomic_file.cpp
  libhair/base/test_data_folder.cpp
  libhair/base/test_file_transaction.cpp
  libhair/base/test_input_file.cpp
  libhair/base/test_random.cpp
  libhair/experiments/test_parameter_sweep.cpp
  libhair/fit/test_style_fit.cpp
  libhair/experiments/test_provenance.cpp
  libhair/experiments/test_sweep_row.cpp
  libhair/generation/test_head_collision.cpp
  libhair/generation/test_length_model.cpp
  libhair/generation/test_wisp_generator.cpp
  libhair/generation/test_shape_operators.cpp
  libhair/geometry/test_catmull_rom.cpp
  libhair/geometry/test_root_sampling.cpp
  libhair/geometry/test_rotation_minimizing_frames.cpp
  libhair/head/test_head.cpp
  libhair/head/test_head_volume.cpp
  libhair/head/test_mesh_io.cpp
  libhair/head/test_real_heads.cpp
  libhair/head/test_scalp_refine.cpp
  libhair/head/test_symmetry_plane.cpp
  libhair/io/test_hair_export.cpp
  libhair/io/test_hair_import.cpp
  libhair/style/test_open_style.cpp
  libhair/style/test_scalp_fill.cpp
  libhair/style/test_style_document.cpp
  libhair/style/test_style_editing.cpp
  libhair/style/test_live_symmetry.cpp
  libhair/style/test_brushes.cpp
  libhair/test_catalogue.cpp
  libhair/test_default_data.cpp
)
target_link_libraries(libhair_tests PRIVATE libhair GTest::gtest_main nlohmann_json::nlohmann_json TBB::tbb)
target_include_directories(libhair_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(libhair_tests PRIVATE
  HAIR_TEST_SHARED_HEADS="${HAIR_SHARED_DIR}/data/heads"
  HAIR_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
  HAIR_TEST_CATALOGUE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/catalogue")
hair_target_warnings(libhair_tests)
gtest_discover_tests(libhair_tests DISCOVERY_TIMEOUT 60)

# hairgen end to end: the real binary, its exit codes and its files.
set(HAIRGEN_TEST_DIR ${CMAKE_CURRENT_BINARY_DIR}/hairgen)
add_test(NAME hairgen.cli COMMAND ${CMAKE_COMMAND}
  -DHAIRGEN=$<TARGET_FILE:hairgen> -DWORK=${HAIRGEN_TEST_DIR} -DDATA=${CMAKE_SOURCE_DIR}/data
  -DFIXTURES=${CMAKE_CURRENT_SOURCE_DIR}/hairgen
  -P ${CMAKE_CURRENT_SOURCE_DIR}/hairgen/hairgen_cli_test.cmake)
# hairgen's outputs: one file under two options refused; all of a command's outputs or none.
add_test(NAME hairgen.outputs COMMAND ${CMAKE_COMMAND}
  -DHAIRGEN=$<TARGET_FILE:hairgen> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/hairgen_outputs
  -DDATA=${CMAKE_SOURCE_DIR}/data
  -P ${CMAKE_CURRENT_SOURCE_DIR}/hairgen/hairgen_outputs_test.cmake)
# hairgen fill: a style that fills the scalp, valid, deterministic; bad options refused.
add_test(NAME hairgen.fill COMMAND ${CMAKE_COMMAND}
  -DHAIRGEN=$<TARGET_FILE:hairgen> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/hairgen_fill
  -DFIXTURES=${CMAKE_CURRENT_SOURCE_DIR}/hairgen
  -P ${CMAKE_CURRENT_SOURCE_DIR}/hairgen/hairgen_fill_test.cmake)
# hairgen fit: styles fitted to a generated reference, valid, deterministic; bad options refused.
add_test(NAME hairgen.fit COMMAND ${CMAKE_COMMAND}
  -DHAIRGEN=$<TARGET_FILE:hairgen> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/hairgen_fit
  -DDATA=${CMAKE_SOURCE_DIR}/data -DFIXTURES=${CMAKE_CURRENT_SOURCE_DIR}/hairgen
  -P ${CMAKE_CURRENT_SOURCE_DIR}/hairgen/hairgen_fit_test.cmake)
# hairgen's data folder: HAIR_STUDIO_DATA, else the build tree's share/hairstudio/data.
add_test(NAME hairgen.data_folder COMMAND ${CMAKE_COMMAND}
  -DHAIRGEN=$<TARGET_FILE:hairgen> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/hairgen_data_folder
  -DDATA=${CMAKE_SOURCE_DIR}/data -DBUILD_DATA=${CMAKE_BINARY_DIR}/share/hairstudio/data
  -P ${CMAKE_CURRENT_SOURCE_DIR}/hairgen/hairgen_data_folder_test.cmake)
# hairgen sweep end to end: the 3 parameters x 5 values x 3 seeds sweep of the issue, reruns,
# job counts, resuming, shards, --list, --merge, reproducing a run.
add_test(NAME hairgen.sweep COMMAND ${CMAKE_COMMAND}
  -DHAIRGEN=$<TARGET_FILE:hairgen> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/hairgen_sweep
  -DFIXTURES=${CMAKE_CURRENT_SOURCE_DIR}/hairgen
  -P ${CMAKE_CURRENT_SOURCE_DIR}/hairgen/hairgen_sweep_test.cmake)

# The Python module (pytest, Debian's interpreter), imported from the build tree.
if(HAIR_BUILD_PYTHON)
  add_test(NAME python.pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  add_test(NAME python.density_sweep
    COMMAND ${Python_EXECUTABLE} ${CMAKE_SOURCE_DIR}/docs/examples/density_sweep.py --fraction 0.05
            --no-plot)
  # A 4-run hairgen sweep of the three-wisp fixture, reproduced through the module value for value.
  add_test(NAME python.reproduce_sweep
    COMMAND ${Python_EXECUTABLE} ${CMAKE_SOURCE_DIR}/docs/examples/reproduce_sweep.py
            --hairgen $<TARGET_FILE:hairgen> --style ${CMAKE_CURRENT_SOURCE_DIR}/hairgen/sweep_style.json
            --vary 100.density=80:160:80 --vary all.length_sd=0.01:0.03:0.02 --seeds 1:2 --no-plot)
  # The Dask sweep example against hairgen (labelled below, with the Snakemake one).
  add_test(NAME sweeps.dask
    COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/sweeps/sweep_engines_test.py dask
            --hairgen $<TARGET_FILE:hairgen> --script ${CMAKE_SOURCE_DIR}/docs/examples/dask_sweep.py
            --style ${CMAKE_CURRENT_SOURCE_DIR}/hairgen/sweep_style.json
            --work ${CMAKE_CURRENT_BINARY_DIR}/sweeps_dask)
  set_tests_properties(python.pytest python.density_sweep python.reproduce_sweep sweeps.dask
    PROPERTIES ENVIRONMENT
    "PYTHONPATH=$<TARGET_FILE_DIR:hairstudio_python>;HAIRGEN=$<TARGET_FILE:hairgen>;PYTHONDONTWRITEBYTECODE=1")
  if(HAIR_SANITIZE)
    # The interpreter is not instrumented, so the sanitizer runtimes must come first in its
    # library list: preload them. Leak detection is off in these processes only: CPython does not
    # free its own heap at exit, by design, so LeakSanitizer would report the interpreter's
    # objects (docs/reliability.md); address and undefined-behaviour checks stay on.
    set_tests_properties(python.pytest python.density_sweep python.reproduce_sweep sweeps.dask
      PROPERTIES ENVIRONMENT_MODIFICATION
      "LD_PRELOAD=set:${HAIR_asan_RUNTIME}:${HAIR_ubsan_RUNTIME};ASAN_OPTIONS=string_append::detect_leaks=0")
  endif()
endif()

# Sweeps on the engines labs already run (docs/experiments.md, "Sweeps with Snakemake and Dask"):
# the Snakefile of docs/examples/sweep (3 shards on 2 cores, resumed after a deleted row) and
# docs/examples/dask_sweep.py (LocalClusters) give one hairgen sweep's bytes. Each exits 77, a skip
# with its reason, when Debian's snakemake / python3-distributed is not installed.
if(NOT HAIR_BUILD_PYTHON)
  find_package(Python 3.9 COMPONENTS Interpreter)
endif()
if(Python_EXECUTABLE)
  add_test(NAME sweeps.snakemake
    COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/sweeps/sweep_engines_test.py snakemake
            --hairgen $<TARGET_FILE:hairgen> --snakefile ${CMAKE_SOURCE_DIR}/docs/examples/sweep/Snakefile
            --style ${CMAKE_CURRENT_SOURCE_DIR}/hairgen/sweep_style.json
            --work ${CMAKE_CURRENT_BINARY_DIR}/sweeps_snakemake)
  set_tests_properties(sweeps.snakemake PROPERTIES LABELS client SKIP_RETURN_CODE 77
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
  # scripts/plot_fit.py (the PNG of a fit's figures against K) on a real hairgen fit table, and
  # the tables it refuses; exits 77, a skip, without Debian's python3-matplotlib.
  add_test(NAME scripts.plot_fit
    COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/plot_fit_test.py
            $<TARGET_FILE:hairgen> ${CMAKE_SOURCE_DIR}/data ${CMAKE_CURRENT_SOURCE_DIR}/hairgen
            ${CMAKE_CURRENT_BINARY_DIR}/plot_fit)
  set_tests_properties(scripts.plot_fit PROPERTIES SKIP_RETURN_CODE 77
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
endif()
if(HAIR_BUILD_PYTHON)
  # (registered with the python.* tests above, whose PYTHONPATH and sanitizer runtimes it takes)
  set_tests_properties(sweeps.dask PROPERTIES LABELS client SKIP_RETURN_CODE 77)
endif()

# USD validity: hairgen's .usda export opened and validated by the reference USD library
# (usd-core, in the venv scripts/setup.sh makes), and a usd-core-written stage read by hairgen.
set(HAIR_USD_PYTHON "${CMAKE_SOURCE_DIR}/build/venv/bin/python" CACHE FILEPATH
    "Python interpreter with usd-core (pxr) for the USD validity test")
add_test(NAME usd.validate_usda COMMAND ${CMAKE_COMMAND}
  -DPYTHON=${HAIR_USD_PYTHON} -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/usd/validate_usda.py
  -DHAIRGEN=$<TARGET_FILE:hairgen> -DDATA=${CMAKE_SOURCE_DIR}/data
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/usd
  -P ${CMAKE_CURRENT_SOURCE_DIR}/usd/run_usd_test.cmake)

# Blender reading our exports: the whole smooth demo through its OBJ importer (every segment),
# HAIR and USDA through tools/blender/import_hair_curves.py. Label `client` (CI runs these in the
# Debug stage only); skipped (77) with a message where there is no blender.
if(Python_EXECUTABLE)
  set(HAIR_CLIENT_PYTHON ${Python_EXECUTABLE})
else()
  find_program(HAIR_CLIENT_PYTHON NAMES python3 REQUIRED)
endif()
foreach(kind obj curves)
  add_test(NAME client.blender_${kind}_import
    COMMAND ${HAIR_CLIENT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/blender/run_blender_test.py ${kind}
            --hairgen $<TARGET_FILE:hairgen> --data ${CMAKE_SOURCE_DIR}/data
            --work ${CMAKE_CURRENT_BINARY_DIR}/blender_${kind})
  set_tests_properties(client.blender_${kind}_import PROPERTIES LABELS client SKIP_RETURN_CODE 77
    TIMEOUT 300 ENVIRONMENT PYTHONDONTWRITEBYTECODE=1)
endforeach()

if(HAIR_BUILD_APP)
  add_subdirectory(widgets)
  add_subdirectory(app)
endif()

add_subdirectory(layering)

# The tree's formatting: every tracked C/C++ file as .clang-format says (clang-format-14), and a
# test of that check on a scratch copy with a planted violation.
add_test(NAME format.clang_format COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_format.sh
                                          ${CMAKE_SOURCE_DIR})
add_test(NAME format.check_catches_violation
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_check_format.sh ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/check_format_scratch)

# The installation: cmake --install into a scratch prefix, a downstream project built and run
# against find_package(HairStudio), the installed hairgen on the installed data.
set(HAIR_INSTALL_TEST_LAUNCHER "${CMAKE_CXX_COMPILER_LAUNCHER}")
add_test(NAME install.downstream COMMAND ${CMAKE_COMMAND}
  -DBINARY_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install -DGENERATOR=${CMAKE_GENERATOR}
  -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
  -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -DLAUNCHER=${HAIR_INSTALL_TEST_LAUNCHER}
  -DWITH_APP=${HAIR_BUILD_APP}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.cmake)
math(EXPR HAIR_INSTALL_TEST_TIMEOUT "300 * ${HAIR_TEST_TIMEOUT_SCALE}")
set_tests_properties(install.downstream PROPERTIES TIMEOUT ${HAIR_INSTALL_TEST_TIMEOUT})

# The packages (docs/building.md, *Packages*), each read by an outside program (label client: CI
# runs them in the Debug stage only). packages.deb: `cpack -G DEB` on this build tree, the
# package read by dpkg-deb, unpacked into a scratch root and its hairgen run there.
# packages.wheel: the wheel built from the repository by pip with the backend of pyproject.toml
# (scikit-build-core, pybind11 from PyPI; skipped without network), installed into a fresh venv
# with numpy, then `import hairstudio` from another folder with numpy 2.x and 1.x. Its build
# folder and backend venv stay in tests/packages/wheel/: a rerun compiles only what changed.
add_test(NAME packages.deb COMMAND ${CMAKE_COMMAND}
  -DBINARY_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/packages/deb -DHAIRGEN=$<TARGET_FILE:hairgen>
  -DVERSION=${PROJECT_VERSION} -DWITH_APP=${HAIR_BUILD_APP}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/packages/deb_test.cmake)
math(EXPR HAIR_DEB_TEST_TIMEOUT "300 * ${HAIR_TEST_TIMEOUT_SCALE}")
set_tests_properties(packages.deb PROPERTIES LABELS client TIMEOUT ${HAIR_DEB_TEST_TIMEOUT})
if(HAIR_BUILD_PYTHON)
  add_test(NAME packages.wheel
    COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/packages/wheel_test.py
            --source ${CMAKE_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/packages/wheel
            --python ${Python_EXECUTABLE})
  # A cold build compiles libhair and the module in Release (minutes on two cores).
  set_tests_properties(packages.wheel PROPERTIES LABELS client SKIP_RETURN_CODE 77 TIMEOUT 1800)
endif()
