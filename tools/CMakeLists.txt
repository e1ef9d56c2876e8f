# Generators of the files in data/ (run by scripts/make_data.sh; their output is committed), and
# render_style for looking at styles.
find_package(ZLIB REQUIRED)

# The software rasterizer behind the preview pictures; zlib for PNG.
add_library(preview_render STATIC preview_render.cpp preview_render.h)
target_include_directories(preview_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(preview_render PUBLIC libhair PRIVATE ZLIB::ZLIB)
hair_target_warnings(preview_render)

add_executable(make_default_head make_default_head.cpp)
# CGAL for the exact self-intersection check.
target_link_libraries(make_default_head PRIVATE libhair CGAL::CGAL preview_render)
hair_target_warnings(make_default_head)

add_executable(make_demo_styles make_demo_styles.cpp)
target_link_libraries(make_demo_styles PRIVATE libhair)
hair_target_warnings(make_demo_styles)

add_executable(render_style render_style.cpp)
target_link_libraries(render_style PRIVATE libhair preview_render CLI11::CLI11)
hair_target_warnings(render_style)
