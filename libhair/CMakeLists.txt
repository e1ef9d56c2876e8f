# libhair: the core library. Links GLM, Eigen, CGAL and small libraries; never Qt or VTK.

# The translation units that use CGAL, apart: CGAL's interface target adds -frounding-math,
# which CGAL's interval arithmetic needs but which stops GCC from vectorising float loops, so it
# must not reach the generator. The mesh readers of our own (src/head/read_*.cpp) are free of
# CGAL and stay out of this target.
add_library(libhair_cgal OBJECT
  src/geometry/scalp_query.cpp
  src/head/head_volume.cpp
  src/head/mesh_io.cpp
  src/head/mesh_repair.cpp
)
target_include_directories(libhair_cgal PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(libhair_cgal PRIVATE glm::glm CGAL::CGAL)
target_compile_definitions(libhair_cgal PRIVATE GLM_ENABLE_EXPERIMENTAL)
set_target_properties(libhair_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The head's distance queries (head_volume.cpp: keeping hair out of the head, on in every new
# style) run once for each member point near the head. Unoptimised, CGAL's AABB tree takes about
# 50 us a query instead of 2, which made Debug and sanitizer test runs of ordinary styles several
# times slower; so these two files are optimised, without CGAL's internal assertions, in every
# configuration (still debuggable, as -O2 code is).
set(HAIR_CGAL_QUERY_OPTIONS $<$<CONFIG:Debug>:-O2> $<$<CONFIG:Debug>:-DCGAL_NDEBUG>)
# Under the sanitizers (scripts/sanitize.sh) the same two files keep AddressSanitizer's heap checks
# and UBSan's arithmetic checks but not the checks of every stack temporary and every reference
# (stack redzones, use-after-scope and use-after-return, alignment, null, object-size, vptr,
# pointer-overflow): CGAL's closest-point traversal makes a few dozen small temporaries per
# triangle it tests, and those checks made a query about 7 times slower (the smooth demo's
# statistics 38.7 s instead of 5.9 s), which put the sanitizer suite past CI's time limit. The code
# of ours in these files only indexes heap arrays, which stay checked (docs/reliability.md).
if(HAIR_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND HAIR_CGAL_QUERY_OPTIONS -fno-sanitize-address-use-after-scope --param=asan-stack=0
       --param=asan-use-after-return=0
       -fno-sanitize=alignment,null,object-size,vptr,pointer-overflow,nonnull-attribute,returns-nonnull-attribute)
endif()
set_source_files_properties(src/head/head_volume.cpp src/geometry/scalp_query.cpp PROPERTIES
  COMPILE_OPTIONS "${HAIR_CGAL_QUERY_OPTIONS}")
hair_target_warnings(libhair_cgal)

add_library(libhair
  src/analysis/comparison_export.cpp
  src/analysis/hair_compare.cpp
  src/analysis/head_penetration.cpp
  src/analysis/hair_statistics.cpp
  src/analysis/reference_statistics.cpp
  src/analysis/statistics_export.cpp
  src/base/atomic_file.cpp
  src/base/file_transaction.cpp
  src/base/data_folder.cpp
  src/base/input_file.cpp
  src/base/deterministic_math.cpp
  src/base/json_reader.cpp
  src/base/text.cpp
  src/base/units.cpp
  src/experiments/parameter_sweep.cpp
  src/experiments/provenance.cpp
  src/experiments/provenance_embedding.cpp
  src/experiments/sweep_definition.cpp
  src/experiments/sweep_row.cpp
  src/fit/fit_export.cpp
  src/fit/style_fit.cpp
  src/generation/hair_strands.cpp
  src/generation/key_strand.cpp
  src/generation/memory_budget.cpp
  src/generation/wisp_generator.cpp
  src/geometry/catmull_rom.cpp
  src/geometry/mesh.cpp
  src/geometry/root_sampling.cpp
  src/geometry/rotation_minimizing_frames.cpp
  src/geometry/triangle_graph.cpp
  src/head/head.cpp
  src/head/scalp_refine.cpp
  src/head/mesh_soup.cpp
  src/head/read_obj.cpp
  src/head/read_off.cpp
  src/head/read_ply.cpp
  src/head/read_stl.cpp
  src/head/symmetry_plane.cpp
  src/io/hair_export.cpp
  src/io/hair_import.cpp
  src/io/hair_transform.cpp
  src/io/usda_import.cpp
  src/style/open_style.cpp
  src/style/scalp_fill.cpp
  src/style/style_document.cpp
  src/style/brushes.cpp
  src/style/style_editing.cpp
  src/style/style_json.cpp
  src/style/styling_frame.cpp
  $<TARGET_OBJECTS:libhair_cgal>
)
set_target_properties(libhair PROPERTIES OUTPUT_NAME hair)
# The include root exposes libhair's public headers only (`#include "hair/generation/..."`);
# the implementation's own headers (src/<folder>/*.h) are private to libhair's sources.
target_include_directories(libhair
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# CGAL is header-only; libhair_cgal's objects need only CGAL's link libraries (GMP, MPFR, ...),
# not its compile options.
get_target_property(HAIR_CGAL_LINK_LIBRARIES CGAL::CGAL INTERFACE_LINK_LIBRARIES)
target_link_libraries(libhair
  PUBLIC glm::glm
  PRIVATE Eigen3::Eigen Boost::headers nlohmann_json::nlohmann_json TBB::tbb OpenSSL::Crypto
          nanoflann::nanoflann ${HAIR_CGAL_LINK_LIBRARIES})
# Bit-identical strands on every machine: no contraction of a*b+c into an FMA, whatever -march.
# -fno-math-errno: lets sqrt vectorise (errno is never read); results are unchanged.
target_compile_options(libhair PRIVATE -ffp-contract=off -fno-math-errno)
target_compile_options(libhair_cgal PRIVATE -ffp-contract=off)
target_compile_definitions(libhair PUBLIC GLM_ENABLE_EXPERIMENTAL)
hair_target_warnings(libhair)
# The Python module (python/) links this static library into a shared object.
if(HAIR_BUILD_PYTHON)
  set_target_properties(libhair PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

# build_info.h: the version and `git describe` of the sources, in a file generated at every build
# and rewritten only when it changes (cmake/write_build_info.cmake), in a library of its own that
# libhair does not link: a new commit recompiles one file and relinks the programs that use it.
find_package(Git QUIET)
set(HAIR_BUILD_INFO_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.cpp)
set(HAIR_BUILD_INFO_COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
    -DOUTPUT=${HAIR_BUILD_INFO_CPP} -DVERSION=${PROJECT_VERSION} -DGIT_EXECUTABLE=${GIT_EXECUTABLE}
    -P ${CMAKE_SOURCE_DIR}/cmake/write_build_info.cmake)
execute_process(COMMAND ${HAIR_BUILD_INFO_COMMAND})
add_custom_target(libhair_build_info_update
  COMMAND ${HAIR_BUILD_INFO_COMMAND}
  BYPRODUCTS ${HAIR_BUILD_INFO_CPP}
  COMMENT "Checking the git commit for build_info.h"
  VERBATIM)
add_library(libhair_build_info STATIC ${HAIR_BUILD_INFO_CPP})
add_dependencies(libhair_build_info libhair_build_info_update)
target_include_directories(libhair_build_info PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
if(HAIR_BUILD_PYTHON)
  set_target_properties(libhair_build_info PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
hair_target_warnings(libhair_build_info)

# The CMake package of an installation: targets HairStudio::hair (libhair) and
# HairStudio::build_info, the public headers (include/hair only; src/ stays private) and
# HairStudioConfig.cmake, which finds what the static library needs at link time
# (cmake/HairStudioConfig.cmake.in). The same names work inside this build.
set_target_properties(libhair PROPERTIES EXPORT_NAME hair)
set_target_properties(libhair_build_info PROPERTIES EXPORT_NAME build_info OUTPUT_NAME hair_build_info)
add_library(HairStudio::hair ALIAS libhair)
add_library(HairStudio::build_info ALIAS libhair_build_info)
# An instrumented libhair (sanitizers, fuzzing) needs the sanitizer runtimes in every program
# that links it: installed consumers get the link flags with the target.
if(HAIR_SANITIZE OR HAIR_BUILD_FUZZERS)
  target_link_options(libhair INTERFACE $<INSTALL_INTERFACE:-fsanitize=address,undefined>)
endif()
install(TARGETS libhair libhair_build_info EXPORT HairStudioTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
# A stripped installation (`cmake --install --strip`, the Debian package: CPACK_STRIP_FILES)
# strips the programs and also the debug information of the static libraries, as Debian's
# dh_strip does (a Debug libhair.a is 144 MB, 48 MB without its debug information).
install(CODE "
  if(CMAKE_INSTALL_DO_STRIP)
    foreach(lib $<TARGET_FILE_NAME:libhair> $<TARGET_FILE_NAME:libhair_build_info>)
      execute_process(COMMAND \"${CMAKE_STRIP}\" --strip-debug
        \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/\${lib}\"
        RESULT_VARIABLE rc)
      if(NOT rc EQUAL 0)
        message(FATAL_ERROR \"${CMAKE_STRIP} --strip-debug \${lib}: exit \${rc}\")
      endif()
    endforeach()
  endif()")
install(DIRECTORY include/hair DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(HAIR_PACKAGE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/HairStudio)
install(EXPORT HairStudioTargets NAMESPACE HairStudio:: DESTINATION ${HAIR_PACKAGE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/HairStudioConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/HairStudioConfig.cmake INSTALL_DESTINATION ${HAIR_PACKAGE_DIR})
# 0.x: a new minor version may change the API.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/HairStudioConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/HairStudioConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/HairStudioConfigVersion.cmake
        DESTINATION ${HAIR_PACKAGE_DIR})
