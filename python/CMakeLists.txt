# python/: the Python module `hairstudio` over libhair (pybind11). A layer beside hairgen: it
# depends on libhair only. The module is built into this folder of the build tree
# (build/<preset>/python/hairstudio.cpython-*.so); put that folder on PYTHONPATH to import it.

pybind11_add_module(hairstudio MODULE
  module.cpp
  bind_errors.cpp
  bind_head.cpp
  bind_style.cpp
  bind_generation.cpp
)
target_link_libraries(hairstudio PRIVATE libhair)
target_compile_definitions(hairstudio PRIVATE
  HAIR_DATA_DIR="${CMAKE_SOURCE_DIR}/data" HAIR_VERSION="${PROJECT_VERSION}")
hair_target_warnings(hairstudio)
