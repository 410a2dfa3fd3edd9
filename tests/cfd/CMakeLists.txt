microcomp_add_test(NAME cfd_radial_reynolds SOURCES test_radial_reynolds.cpp
                   LIBS microcomp::cfd LABELS unit)
