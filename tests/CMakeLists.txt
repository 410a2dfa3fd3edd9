# Tests are organised by module and, inside, by what they verify. Labels:
#   unit        fast checks of one function against a closed form or invariant
#   validation  a solver against published/reference data or a converged solution
#   slow        anything over a few seconds (still in the suite; keep it lean)
set(MICROCOMP_TEST_MODULES "core;physics;meshes;fem;cfd;fit;lumped;pipeline" CACHE STRING
    "Modules whose tests are built (all by default)")
foreach(mod IN LISTS MICROCOMP_TEST_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${mod}/CMakeLists.txt)
    add_subdirectory(${mod})
  endif()
endforeach()
add_subdirectory(benchmarks)
if(MICROCOMP_HAVE_PYTHON)
  # The Python module against the program (pytest, Debian python3-pytest).
  add_test(NAME python.pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES LABELS "slow"
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PROJECT_BINARY_DIR}/python;MICROCOMP_SOURCE_DIR=${PROJECT_SOURCE_DIR};MICROCOMP_EXE=$<TARGET_FILE:microcomp>")
endif()
add_subdirectory(style)
if(MICROCOMP_FUZZ)
  add_subdirectory(fuzz)
else()
  # The input readers and the fast unit tests rebuilt with clang under ASan +
  # UBSan and run; then each reader fuzzed for a bounded time. Its own build
  # tree (build/sanitize), so it needs nothing of this one.
  add_test(NAME sanitize.asan_ubsan_and_fuzz
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_sanitized.sh ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR}/sanitize 15)
  set_tests_properties(sanitize.asan_ubsan_and_fuzz PROPERTIES LABELS "slow;sanitize" TIMEOUT 1500)
endif()

# The exported package works for a project outside the tree.
add_test(NAME package.find_package_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/package-check -P
                 ${CMAKE_CURRENT_SOURCE_DIR}/package/check_package.cmake)
set_tests_properties(package.find_package_consumer PROPERTIES LABELS "slow" TIMEOUT 600)
