cmake_minimum_required(VERSION 3.22)
# C is enabled because Debian's VTK config (used by app/ and widgets/) refers to MPI::MPI_C.
project(HairStudio VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# A compiler cache when the machine has one (developers' rebuilds across worktrees and presets);
# a fresh machine (CI) builds without it.
find_program(HAIR_CCACHE ccache)
if(HAIR_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${HAIR_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${HAIR_CCACHE})
endif()

# A wheel (`pip install .`, scikit-build-core sets SKBUILD; pyproject.toml) builds libhair and the
# Python module only: no programs, no Qt or VTK, no tests. Any of these can still be turned on.
if(SKBUILD)
  set(HAIR_BUILD_DEFAULT OFF)
else()
  set(HAIR_BUILD_DEFAULT ON)
endif()
option(HAIR_STRICT_BUILD "Treat warnings as errors" OFF)
option(HAIR_BUILD_TESTS "Build the GoogleTest suite" ${HAIR_BUILD_DEFAULT})
option(HAIR_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${HAIR_BUILD_DEFAULT})
option(HAIR_BUILD_PROGRAMS "Build hairgen and the data tools (tools/)" ${HAIR_BUILD_DEFAULT})
option(HAIR_BUILD_APP "Build the VTK widgets and the Qt application" ${HAIR_BUILD_DEFAULT})
option(HAIR_BUILD_PYTHON "Build the Python module hairstudio (pybind11) and its tests" ON)
if(HAIR_BUILD_TESTS AND NOT HAIR_BUILD_PROGRAMS)
  message(FATAL_ERROR "HAIR_BUILD_TESTS needs HAIR_BUILD_PROGRAMS (the tests run hairgen and the tools)")
endif()
option(HAIR_BUILD_FUZZERS
  "Build the libFuzzer targets of tests/fuzz (clang only; every target with ASan and UBSan)" OFF)
option(HAIR_SANITIZE
  "Build every target with AddressSanitizer (LeakSanitizer included) and UndefinedBehaviorSanitizer"
  OFF)

set(HAIR_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "The project's shared/ folder (real heads for tests); tests skip when it is absent")

find_package(glm REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL REQUIRED)
# Boost comes with CGAL; libhair uses Boost.Math (header-only) for chi-square p-values.
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(nanoflann REQUIRED)

# GCC 12's SLP vectoriser drops double -> float -> double round trips on neighbouring fields
# (glm::dvec3(float(p.x), float(p.y), float(p.z)) keeps x and y unrounded at -O2 and -O3), which
# silently breaks exact float32 results. Off for everything we build; the member loop is
# vectorised by the loop vectoriser, which is unaffected.
add_compile_options($<$<CXX_COMPILER_ID:GNU>:-fno-tree-slp-vectorize>)

# Fuzzing (the fuzz preset, scripts/fuzz.sh; docs/reliability.md): everything built with
# coverage instrumentation for libFuzzer, AddressSanitizer and UBSan (undefined behaviour stops
# the run: a finding); the fuzz targets add libFuzzer's main (tests/fuzz/CMakeLists.txt).
if(HAIR_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HAIR_BUILD_FUZZERS needs clang (libFuzzer): configure with the fuzz preset")
  endif()
  set(HAIR_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_compile_options(${HAIR_FUZZ_FLAGS})
  add_link_options(-fsanitize=address,undefined)
endif()

# Sanitizers (the asan preset, scripts/sanitize.sh; docs/reliability.md): for every target, tests,
# tools and the Python module included. Any undefined behaviour stops the program (no recovery),
# so a test that meets one fails. The Python module is a shared object loaded by an
# uninstrumented interpreter: its tests preload the runtime (tests/CMakeLists.txt).
if(HAIR_SANITIZE)
  set(HAIR_SANITIZER_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer
                           -fno-sanitize-recover=undefined)
  add_compile_options(${HAIR_SANITIZER_FLAGS})
  add_link_options(${HAIR_SANITIZER_FLAGS})
endif()

# Warnings for our own targets only.
function(hair_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wshadow -Wpedantic -Wconversion
                                           -Wno-sign-conversion)
  # GCC 12 reports -Wrestrict inside libstdc++'s std::string at -O3 (GCC bug 105329): a false
  # positive in the standard library, not in our code.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  # GCC 12 with -fsanitize=address at -O1 (the asan preset) reports -Wmaybe-uninitialized inside
  # libstdc++'s std::regex and std::function: the instrumentation hides the initialisation from
  # the warning's analysis (GCC's manual warns of such false positives under sanitizers). The
  # other builds keep the warning, and the sanitizers themselves check what it would.
  if(HAIR_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
  if(HAIR_STRICT_BUILD)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# The build tree has the install layout's data folder (hair/base/data_folder.h): programs find
# build/<preset>/share/hairstudio/data, a link to the sources' data/, as installed programs find
# <prefix>/share/hairstudio/data. No source path is compiled into a program.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/hairstudio)
file(CREATE_LINK ${CMAKE_SOURCE_DIR}/data ${CMAKE_BINARY_DIR}/share/hairstudio/data SYMBOLIC)

include(GNUInstallDirs)

add_subdirectory(libhair)
if(HAIR_BUILD_PROGRAMS)
  find_package(CLI11 REQUIRED)
  add_subdirectory(hairgen)
  add_subdirectory(tools)
endif()

if(HAIR_BUILD_PYTHON)
  # Debian's interpreter, which has python3-numpy and python3-pytest; the module only imports in
  # the interpreter it was built for. (A `python3` earlier on the PATH, e.g. pyenv's, is not it.)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
      "Python interpreter the hairstudio module is built for and tested with")
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG REQUIRED)
  add_subdirectory(python)
endif()

if(HAIR_BUILD_APP)
  # VTK modules of the widgets layer (no Qt) and of the application (adds the Qt bridge).
  set(HAIR_VTK_WIDGET_MODULES
    VTK::CommonCore VTK::CommonDataModel VTK::CommonTransforms VTK::FiltersCore
    VTK::FiltersSources VTK::FiltersGeneral VTK::RenderingCore VTK::RenderingOpenGL2
    VTK::RenderingFreeType VTK::RenderingAnnotation VTK::InteractionStyle
    VTK::InteractionWidgets VTK::IOImage)
  # The statistics dock's charts (app only). RenderingContextOpenGL2 is the one that draws them:
  # without it in vtk_module_autoinit a chart silently draws nothing.
  set(HAIR_VTK_CHART_MODULES
    VTK::ChartsCore VTK::ViewsContext2D VTK::RenderingContext2D VTK::RenderingContextOpenGL2)
  find_package(VTK 9.1 REQUIRED COMPONENTS
    CommonCore CommonDataModel CommonTransforms FiltersCore FiltersSources FiltersGeneral
    RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation InteractionStyle
    InteractionWidgets IOImage GUISupportQt
    ChartsCore ViewsContext2D RenderingContext2D RenderingContextOpenGL2)
  find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets Concurrent Test)
  add_subdirectory(widgets)
  add_subdirectory(app)
endif()

# Installation (`cmake --install build/<preset> --prefix P`): the programs in P/bin, libhair's
# public headers, static libraries and CMake package (find_package(HairStudio), target
# HairStudio::hair; libhair/CMakeLists.txt), and the default head and demo styles in
# P/share/hairstudio/data, where the installed programs find them (hair/base/data_folder.h).
install(DIRECTORY data/ DESTINATION share/hairstudio/data)
# The Debian package of that installation (cpack -G DEB; cmake/Packaging.cmake).
if(NOT SKBUILD)
  include(cmake/Packaging.cmake)
endif()

if(HAIR_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()
  add_subdirectory(tests)
endif()

if(HAIR_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

if(HAIR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
