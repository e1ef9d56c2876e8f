add_executable(hairgen main.cpp cli_common.cpp compare_command.cpp fill_command.cpp fit_command.cpp
                       hair_info_command.cpp
                       reproduce_command.cpp stats_command.cpp sweep_command.cpp)
target_link_libraries(hairgen PRIVATE libhair libhair_build_info CLI11::CLI11
                                      nlohmann_json::nlohmann_json TBB::tbb)
target_compile_definitions(hairgen PRIVATE HAIR_VERSION="${PROJECT_VERSION}")
hair_target_warnings(hairgen)
install(TARGETS hairgen RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
