# Lumped compressor solver (issue 4). Labels: unit (fast closed forms and
# invariants), validation (against theory / the dissertation's setups), slow.
microcomp_add_test(NAME lumped_theory SOURCES test_theory.cpp LIBS microcomp::lumped LABELS unit)
microcomp_add_test(NAME lumped_valve SOURCES test_valve.cpp LIBS microcomp::lumped LABELS unit)
microcomp_add_test(NAME lumped_input SOURCES test_input.cpp LIBS microcomp::lumped LABELS unit)
microcomp_add_test(NAME lumped_compressor SOURCES test_compressor.cpp LIBS microcomp::lumped
                   LABELS validation)
microcomp_add_test(NAME lumped_multistage SOURCES test_multistage.cpp LIBS microcomp::lumped
                   LABELS validation)
microcomp_add_test(NAME lumped_studies SOURCES test_studies.cpp LIBS microcomp::lumped
                   LABELS validation slow)

# The parameter studies behind the numbers reported on issue 4 (tables beside
# the dissertation's); run by hand: tests/lumped/lumped_report
add_executable(lumped_report lumped_report.cpp)
target_link_libraries(lumped_report PRIVATE microcomp::lumped)
microcomp_set_warnings(lumped_report)
microcomp_add_test(NAME lumped_dynamic_diaphragm SOURCES test_dynamic_diaphragm.cpp
                   LIBS microcomp::lumped LABELS validation)
microcomp_add_test(NAME lumped_performance_search SOURCES test_performance_search.cpp
                   LIBS microcomp::lumped LABELS unit)
