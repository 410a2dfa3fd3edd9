cmake_minimum_required(VERSION 3.25)
project(microcomp VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Piezo micro gas compressor: geometry to performance curve")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MICROCOMP_WERROR "Treat compiler warnings as errors" ON)
option(MICROCOMP_BUILD_TESTS "Build the test suite" ON)
option(MICROCOMP_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

# Instrumented builds (tests/fuzz/run_sanitized.sh makes one in build/sanitize).
option(MICROCOMP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MICROCOMP_FUZZ "Build the libFuzzer targets of the input readers (clang only)" OFF)
if(MICROCOMP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MICROCOMP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MICROCOMP_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(MicrocompDependencies)
option(MICROCOMP_MPI "Build microcomp sweep with MPI (mpirun -np N), if MPI is found" ON)
set(MICROCOMP_HAVE_MPI OFF)
if(MICROCOMP_MPI AND MPI_CXX_FOUND)
  set(MICROCOMP_HAVE_MPI ON)
endif()
message(STATUS "microcomp sweep across MPI ranks: ${MICROCOMP_HAVE_MPI}")
include(MicrocompModule)
include(MicrocompTesting)

# Modules, in dependency order (docs/architecture.md): core <- physics <- meshes
# <- fem, cfd; fit and lumped depend on physics (and core) only; pipeline on all.
add_subdirectory(core)
add_subdirectory(physics)
add_subdirectory(meshes)
add_subdirectory(fem)
add_subdirectory(cfd)
add_subdirectory(fit)
add_subdirectory(lumped)
add_subdirectory(pipeline)

if(MICROCOMP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(MicrocompPackage)
