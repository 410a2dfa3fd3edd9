microcomp_add_test(NAME physics_radial_gap SOURCES test_radial_gap.cpp test_gas.cpp
                   LIBS microcomp::physics LABELS unit)
