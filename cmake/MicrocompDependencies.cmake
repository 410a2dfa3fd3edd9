# Every dependency is a Debian 12 package installed by ./setup.sh; each is found
# by find_package (or find_library where the package ships no CMake config).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
find_package(SUNDIALS 6 REQUIRED COMPONENTS cvodes)
find_package(spectra REQUIRED)
find_package(Ceres 2 REQUIRED)
find_package(CGAL 5 REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
# The results store of design studies (microcomp sweep).
find_package(SQLite3 3.30 REQUIRED)
# The derivative-free bounded search of microcomp design (libnlopt-cxx-dev).
find_package(NLopt 2.7 REQUIRED)
# The Python module (pybind11-dev, python3-dev): optional, on when found. Built
# for Debian's interpreter, the one its python3-numpy and python3-pytest serve,
# unless -DPython_EXECUTABLE names another.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
# Development.Embed: the benchmark that runs the module's loop in an embedded interpreter.
find_package(Python 3.9 COMPONENTS Interpreter Development.Module OPTIONAL_COMPONENTS
             Development.Embed QUIET)
find_package(pybind11 2.6 CONFIG QUIET)
option(MICROCOMP_PYTHON "Build the microcomp Python module" ON)
set(MICROCOMP_HAVE_PYTHON OFF)
if(MICROCOMP_PYTHON AND pybind11_FOUND AND Python_FOUND)
  set(MICROCOMP_HAVE_PYTHON ON)
endif()
# Sweeps across processes and machines (mpirun -np N microcomp sweep): optional,
# on when OpenMPI (libopenmpi-dev) is found.
find_package(MPI COMPONENTS CXX QUIET)

# SuiteSparse 5.12 ships no CMake package: find CHOLMOD and UMFPACK by hand.
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(UMFPACK_LIBRARY umfpack REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
if(NOT TARGET SuiteSparse::cholmod)
  add_library(SuiteSparse::cholmod UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::cholmod PROPERTIES
    IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${SUITESPARSE_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${SUITESPARSECONFIG_LIBRARY}")
  add_library(SuiteSparse::umfpack UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::umfpack PROPERTIES
    IMPORTED_LOCATION "${UMFPACK_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${SUITESPARSE_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${SUITESPARSECONFIG_LIBRARY}")
endif()

if(MICROCOMP_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(MICROCOMP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
