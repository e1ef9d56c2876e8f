# python/: the Python module `hairstudio` over libhair (pybind11). A layer beside hairgen: it
# depends on libhair only. The module is built into this folder of the build tree
# (build/<preset>/python/hairstudio.cpython-*.so); put that folder on PYTHONPATH to import it.

# NO_EXTRAS: no link-time optimisation (the work is in libhair, which is not built for LTO, and
# GCC's LTO notes would clutter every release build) and no stripping; symbols stay hidden.
pybind11_add_module(hairstudio_python MODULE NO_EXTRAS
  module.cpp
  bind_errors.cpp
  bind_head.cpp
  bind_style.cpp
  bind_generation.cpp
  bind_import.cpp
  bind_statistics.cpp
  bind_compare.cpp
  bind_sweep.cpp
  bind_fit.cpp
  records.cpp
)
# The target is not called hairstudio, the application's name; the file is.
set_target_properties(hairstudio_python PROPERTIES OUTPUT_NAME hairstudio)
# libhair_build_info: the records the module builds (hairgen_stats_record) name this build.
# dladdr (the data folder is found from the module's own file: hair/base/data_folder.h).
target_link_libraries(hairstudio_python PRIVATE libhair libhair_build_info ${CMAKE_DL_LIBS})
target_compile_definitions(hairstudio_python PRIVATE HAIR_VERSION="${PROJECT_VERSION}")
hair_target_warnings(hairstudio_python)

# The wheel (`pip install .`, pyproject.toml, scikit-build-core installs the component `python`
# only): the module at the top of site-packages and the default head and demo styles in the
# wheel's data tree, which pip puts at <prefix>/share/hairstudio/data (the venv's or the user's
# prefix, the parent of lib/pythonX.Y/site-packages), where the module finds them walking up
# from its own file (hair/base/data_folder.h). A plain `cmake --install` installs neither.
if(SKBUILD)
  install(TARGETS hairstudio_python LIBRARY DESTINATION . COMPONENT python)
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/data/
          DESTINATION ${SKBUILD_DATA_DIR}/share/hairstudio/data COMPONENT python)
endif()
