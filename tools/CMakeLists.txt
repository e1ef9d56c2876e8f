# Generators of the files in data/ (run by scripts/make_data.sh; their output is committed).
add_executable(make_default_head make_default_head.cpp)
target_link_libraries(make_default_head PRIVATE libhair)
hair_target_warnings(make_default_head)

add_executable(make_demo_styles make_demo_styles.cpp)
target_link_libraries(make_demo_styles PRIVATE libhair)
hair_target_warnings(make_demo_styles)
