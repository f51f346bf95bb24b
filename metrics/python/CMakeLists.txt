# rall_metrics_python: the Python module `rall_metrics` (pybind11), built into build/python/.
# The system interpreter (Debian's python3-dev and python3-numpy), not one first on a PATH.
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(rall_metrics_python MODULE NO_EXTRAS rall_metrics_module.cpp)
set_target_properties(rall_metrics_python PROPERTIES OUTPUT_NAME rall_metrics
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(rall_metrics_python PRIVATE rall_metrics)
set(RALL_PYTHON ${Python_EXECUTABLE} CACHE INTERNAL "The interpreter the module is built for")
