# A program outside Hair Studio built against an installation of it (tests/install/install_test.cmake):
# find_package(HairStudio) and HairStudio::hair are all it needs.
cmake_minimum_required(VERSION 3.22)
project(HairStudioDownstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(HairStudio 0.1 REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE HairStudio::hair HairStudio::build_info)
message(STATUS "HairStudio_DIR: ${HairStudio_DIR}")
# Installed beside hairgen, it finds the installed data folder as hairgen does.
install(TARGETS downstream RUNTIME DESTINATION bin)
