add_executable(bench_generation bench_generation.cpp)
target_link_libraries(bench_generation PRIVATE libhair benchmark::benchmark)
target_compile_definitions(bench_generation PRIVATE HAIR_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
hair_target_warnings(bench_generation)
