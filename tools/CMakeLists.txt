# Generators of the files in data/ (run by scripts/make_data.sh; their output is committed).
find_package(ZLIB REQUIRED)
add_executable(make_default_head make_default_head.cpp)
# CGAL for the exact self-intersection check, zlib for the PNG preview.
target_link_libraries(make_default_head PRIVATE libhair CGAL::CGAL ZLIB::ZLIB)
hair_target_warnings(make_default_head)

add_executable(make_demo_styles make_demo_styles.cpp)
target_link_libraries(make_demo_styles PRIVATE libhair)
hair_target_warnings(make_demo_styles)
