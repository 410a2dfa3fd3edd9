# fem tests. One label per executable (unit: closed forms and invariants;
# validation: dissertation tables and CLPT-vs-FE cross-checks).
microcomp_add_test(NAME fem_laminate SOURCES test_laminate.cpp LIBS microcomp::fem LABELS unit)
microcomp_add_test(NAME fem_clpt SOURCES test_clpt.cpp LIBS microcomp::fem LABELS unit)
microcomp_add_test(NAME fem_clpt_tables SOURCES test_clpt_tables.cpp LIBS microcomp::fem
                   LABELS validation)
microcomp_add_test(NAME fem_plate_fe SOURCES test_plate_fe.cpp LIBS microcomp::fem LABELS unit)
microcomp_add_test(NAME fem_plate_fe_validation SOURCES test_plate_fe_validation.cpp
                   LIBS microcomp::fem LABELS validation)
microcomp_add_test(NAME fem_dynamics SOURCES test_dynamics.cpp LIBS microcomp::fem LABELS unit)
microcomp_add_test(NAME fem_dynamics_validation SOURCES test_dynamics_validation.cpp
                   LIBS microcomp::fem LABELS validation)
microcomp_add_test(NAME fem_planform_plate SOURCES test_planform_plate.cpp LIBS microcomp::fem
                   LABELS unit)
microcomp_add_test(NAME fem_planform_plate_validation SOURCES test_planform_plate_validation.cpp
                   LIBS microcomp::fem LABELS validation)
microcomp_add_test(NAME fem_valve_plate SOURCES test_valve_plate.cpp LIBS microcomp::fem
                   LABELS slow)
microcomp_add_test(NAME fem_valve_plate_polygon SOURCES test_valve_plate_polygon.cpp
                   LIBS microcomp::fem LABELS validation)
microcomp_add_test(NAME fem_extruded_solid SOURCES test_extruded_solid.cpp LIBS microcomp::fem
                   LABELS unit)
microcomp_add_test(NAME fem_valve_models SOURCES test_valve_models.cpp LIBS microcomp::fem
                   LABELS slow)
