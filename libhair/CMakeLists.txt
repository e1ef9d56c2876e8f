# libhair: the core library. Links GLM, Eigen, CGAL and small libraries; never Qt or VTK.
add_library(libhair
  catmull_rom.cpp
  deterministic_math.cpp
  hair_export.cpp
  head.cpp
  mesh.cpp
  mesh_io.cpp
  root_sampling.cpp
  rotation_minimizing_frames.cpp
  scalp_query.cpp
  style_document.cpp
  style_editing.cpp
  symmetry_plane.cpp
  styling_frame.cpp
  units.cpp
  wisp_generator.cpp
)
set_target_properties(libhair PROPERTIES OUTPUT_NAME hair)
target_include_directories(libhair PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(libhair
  PUBLIC glm::glm
  PRIVATE Eigen3::Eigen CGAL::CGAL nlohmann_json::nlohmann_json TBB::tbb OpenSSL::Crypto
          nanoflann::nanoflann)
# Bit-identical strands on every machine: no contraction of a*b+c into an FMA, whatever -march.
target_compile_options(libhair PRIVATE -ffp-contract=off)
target_compile_definitions(libhair PUBLIC GLM_ENABLE_EXPERIMENTAL)
hair_target_warnings(libhair)
