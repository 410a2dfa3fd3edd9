# Unit tests, one executable each: test_cfd_<name> from test_<name>.cpp.
foreach(name radial_reynolds navier_stokes loss_factors reynolds_2d valve_fsi)
  microcomp_add_test(NAME cfd_${name} SOURCES test_${name}.cpp LIBS microcomp::cfd LABELS unit)
endforeach()
microcomp_add_test(NAME cfd_navier_stokes_valve SOURCES test_navier_stokes_valve.cpp
                   LIBS microcomp::cfd LABELS validation)
microcomp_add_test(NAME cfd_navier_stokes_convergence SOURCES test_navier_stokes_convergence.cpp
                   LIBS microcomp::cfd LABELS validation slow)
microcomp_add_test(NAME cfd_valve_fsi_transient SOURCES test_valve_fsi_transient.cpp
                   LIBS microcomp::cfd microcomp::fit LABELS unit)
microcomp_add_test(NAME cfd_valve_fsi_convergence SOURCES test_valve_fsi_convergence.cpp
                   LIBS microcomp::cfd microcomp::fit LABELS validation slow)
