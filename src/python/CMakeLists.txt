# The Python module `sotbench` (pybind11): the package of sotbench/ with its extension _sotbench,
# laid out in <build>/python so that PYTHONPATH=<build>/python imports it from the build tree; the
# last folder of the data flow (it calls src/app's `run` and `eval` as functions). src/python/README.md.
pybind11_add_module(_sotbench MODULE NO_EXTRAS module.cpp data.cpp cues.cpp eval_run.cpp)
target_link_libraries(_sotbench PRIVATE sotbench_app sotbench_warnings)
set_target_properties(_sotbench PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/sotbench)
if(TARGET sotbench_learned)
  add_dependencies(_sotbench sotbench_learned)  # found in the build tree (src/core/modules.hpp)
endif()
file(GLOB SOTBENCH_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sotbench/*.py)
foreach(f ${SOTBENCH_PYTHON_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${CMAKE_BINARY_DIR}/python/sotbench/${name} COPYONLY)
endforeach()
