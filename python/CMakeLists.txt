# The microcomp Python module (pybind11): built into build/python, so
# `PYTHONPATH=build/python python3 -c "import microcomp"` works after the build,
# and installed into the interpreter's site path by the CMake install.
pybind11_add_module(microcomp_python MODULE NO_EXTRAS
  src/module.cpp src/device_bindings.cpp src/stage_bindings.cpp src/lumped_bindings.cpp
  src/fit_bindings.cpp src/study_bindings.cpp)
set_target_properties(microcomp_python PROPERTIES
  OUTPUT_NAME microcomp
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(microcomp_python PRIVATE microcomp::pipeline yaml-cpp fmt::fmt)
target_compile_options(microcomp_python PRIVATE -Wall -Wextra)
# Relative to the install prefix: /usr/local/lib/python3.11/dist-packages by
# default, on the path of Debian's interpreter.
set(MICROCOMP_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where the Python module is installed, relative to the install prefix")
install(TARGETS microcomp_python LIBRARY DESTINATION ${MICROCOMP_PYTHON_INSTALL_DIR})
