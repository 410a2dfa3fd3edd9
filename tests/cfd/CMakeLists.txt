microcomp_add_test(NAME cfd_radial_reynolds SOURCES test_radial_reynolds.cpp
                   LIBS microcomp::cfd LABELS unit)
microcomp_add_test(NAME cfd_navier_stokes SOURCES test_navier_stokes.cpp
                   LIBS microcomp::cfd LABELS unit)
microcomp_add_test(NAME cfd_navier_stokes_valve SOURCES test_navier_stokes_valve.cpp
                   LIBS microcomp::cfd LABELS validation)
microcomp_add_test(NAME cfd_navier_stokes_convergence SOURCES test_navier_stokes_convergence.cpp
                   LIBS microcomp::cfd LABELS validation slow)
microcomp_add_test(NAME cfd_loss_factors SOURCES test_loss_factors.cpp
                   LIBS microcomp::cfd LABELS unit)
microcomp_add_test(NAME cfd_reynolds_2d SOURCES test_reynolds_2d.cpp
                   LIBS microcomp::cfd LABELS unit)
microcomp_add_test(NAME cfd_valve_fsi SOURCES test_valve_fsi.cpp
                   LIBS microcomp::cfd LABELS unit)
microcomp_add_test(NAME cfd_valve_fsi_transient SOURCES test_valve_fsi_transient.cpp
                   LIBS microcomp::cfd microcomp::fit LABELS unit)
microcomp_add_test(NAME cfd_valve_fsi_convergence SOURCES test_valve_fsi_convergence.cpp
                   LIBS microcomp::cfd microcomp::fit LABELS validation slow)
