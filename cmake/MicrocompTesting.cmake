include(GoogleTest)

# microcomp_add_test(NAME <name> SOURCES ... LIBS ... [LABELS unit|validation|slow ...])
# One GoogleTest executable; every TEST in it becomes a ctest case with the labels.
function(microcomp_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  set(target test_${ARG_NAME})
  add_executable(${target} ${ARG_SOURCES} ${PROJECT_SOURCE_DIR}/tests/support/freed_memory_kept.cpp)
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} microcomp::core GTest::gtest GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    MICROCOMP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MICROCOMP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  microcomp_set_warnings(${target})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  # Labels are set by a file ctest includes after the discovered tests: CMake
  # 3.25's gtest_discover_tests drops list-valued PROPERTIES ("validation;slow").
  gtest_discover_tests(${target} DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 600
                       TEST_LIST ${target}_TESTS)
  set(label_file ${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake)
  file(WRITE ${label_file}
       "foreach(t IN LISTS ${target}_TESTS)\n"
       "  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${ARG_LABELS}\")\n"
       "endforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${label_file})
endfunction()

# microcomp_add_benchmark(NAME <name> SOURCES ... LIBS ...): a Google Benchmark
# program bench_<name>; not run by ctest (run it by hand: build/tests/benchmarks/bench_<name>).
function(microcomp_add_benchmark)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS" ${ARGN})
  if(NOT MICROCOMP_BUILD_BENCHMARKS)
    return()
  endif()
  set(target bench_${ARG_NAME})
  add_executable(${target} ${ARG_SOURCES} ${PROJECT_SOURCE_DIR}/tests/support/freed_memory_kept.cpp)
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} microcomp::core benchmark::benchmark
                                          benchmark::benchmark_main)
  microcomp_set_warnings(${target})
endfunction()
