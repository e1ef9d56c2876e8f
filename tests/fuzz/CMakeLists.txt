# libFuzzer targets (HAIR_BUILD_FUZZERS, preset fuzz, scripts/fuzz.sh; docs/reliability.md):
# one per loader. libhair is built with coverage instrumentation (-fsanitize=fuzzer-no-link) and
# AddressSanitizer + UBSan for the whole build (top-level CMakeLists.txt); the targets link
# libFuzzer's main.

function(hair_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE libhair)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  hair_target_warnings(${name})
  foreach(definition ${ARGN})
    target_compile_definitions(${name} PRIVATE ${definition})
  endforeach()
endfunction()

hair_fuzzer(fuzz_mesh_obj fuzz_mesh.cpp HAIR_FUZZ_EXTENSION=".obj")
hair_fuzzer(fuzz_mesh_ply fuzz_mesh.cpp HAIR_FUZZ_EXTENSION=".ply")
hair_fuzzer(fuzz_mesh_stl fuzz_mesh.cpp HAIR_FUZZ_EXTENSION=".stl")
hair_fuzzer(fuzz_mesh_off fuzz_mesh.cpp HAIR_FUZZ_EXTENSION=".off")
hair_fuzzer(fuzz_style fuzz_style.cpp)
hair_fuzzer(fuzz_hair_hair fuzz_hair.cpp HAIR_FUZZ_EXTENSION=".hair")
hair_fuzzer(fuzz_hair_data fuzz_hair.cpp HAIR_FUZZ_EXTENSION=".data")
hair_fuzzer(fuzz_hair_tfx fuzz_hair.cpp HAIR_FUZZ_EXTENSION=".tfx")
hair_fuzzer(fuzz_hair_obj fuzz_hair.cpp HAIR_FUZZ_EXTENSION=".obj")
hair_fuzzer(fuzz_hair_usda fuzz_hair.cpp HAIR_FUZZ_EXTENSION=".usda")
