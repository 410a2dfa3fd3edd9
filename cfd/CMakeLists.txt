# cfd: valve-gap flow (lubrication closed forms, discretised radial Reynolds).
microcomp_add_module(NAME cfd
  SOURCES src/radial_gap.cpp src/radial_reynolds.cpp src/navier_stokes.cpp src/navier_stokes_valve.cpp
          src/loss_factors.cpp src/reynolds_2d.cpp src/valve_fsi.cpp
  PUBLIC_DEPS microcomp::physics microcomp::meshes microcomp::core
  PRIVATE_DEPS Eigen3::Eigen SuiteSparse::umfpack OpenMP::OpenMP_CXX)
