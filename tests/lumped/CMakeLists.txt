# Lumped compressor solver (issue 4). Labels: unit (fast closed forms and
# invariants), validation (against theory / the dissertation's setups), slow.
microcomp_add_test(NAME lumped_theory SOURCES test_theory.cpp LIBS microcomp::lumped LABELS unit)
microcomp_add_test(NAME lumped_valve SOURCES test_valve.cpp LIBS microcomp::lumped LABELS unit)
microcomp_add_test(NAME lumped_flow_table SOURCES test_flow_table.cpp LIBS microcomp::lumped
                   LABELS unit)
microcomp_add_test(NAME lumped_input SOURCES test_input.cpp LIBS microcomp::lumped LABELS unit)
microcomp_add_test(NAME lumped_compressor SOURCES test_compressor.cpp LIBS microcomp::lumped
                   LABELS validation)
microcomp_add_test(NAME lumped_multistage SOURCES test_multistage.cpp LIBS microcomp::lumped
                   LABELS validation)
microcomp_add_test(NAME lumped_studies SOURCES test_studies.cpp LIBS microcomp::lumped
                   LABELS validation slow)

microcomp_add_test(NAME lumped_dynamic_diaphragm SOURCES test_dynamic_diaphragm.cpp
                   LIBS microcomp::lumped Eigen3::Eigen LABELS validation)
microcomp_add_test(NAME lumped_performance_search SOURCES test_performance_search.cpp
                   LIBS microcomp::lumped LABELS unit)
