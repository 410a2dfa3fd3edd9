include(GoogleTest)

# microcomp_add_test(NAME <name> SOURCES ... LIBS ... [LABELS unit|validation|slow ...])
# One GoogleTest executable; every TEST in it becomes a ctest case with the labels.
function(microcomp_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  set(target test_${ARG_NAME})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    MICROCOMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MICROCOMP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  microcomp_set_warnings(${target})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  # A list property must reach set_tests_properties as one escaped argument.
  string(REPLACE ";" "\\;" labels "${ARG_LABELS}")
  gtest_discover_tests(${target} DISCOVERY_MODE PRE_TEST
                       PROPERTIES LABELS "${labels}" TIMEOUT 600)
endfunction()

# microcomp_add_benchmark(NAME <name> SOURCES ... LIBS ...): a Google Benchmark
# program bench_<name>; not run by ctest (run it by hand or `microcomp bench`).
function(microcomp_add_benchmark)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS" ${ARGN})
  if(NOT MICROCOMP_BUILD_BENCHMARKS)
    return()
  endif()
  set(target bench_${ARG_NAME})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} benchmark::benchmark benchmark::benchmark_main)
  microcomp_set_warnings(${target})
endfunction()
