add_executable(hairgen main.cpp cli_common.cpp compare_command.cpp hair_info_command.cpp stats_command.cpp)
target_link_libraries(hairgen PRIVATE libhair CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(hairgen PRIVATE
  HAIR_DATA_DIR="${CMAKE_SOURCE_DIR}/data" HAIR_VERSION="${PROJECT_VERSION}")
hair_target_warnings(hairgen)
