# cfd: valve-gap flow (lubrication closed forms, discretised radial Reynolds).
microcomp_add_module(NAME cfd
  SOURCES src/radial_gap.cpp src/radial_reynolds.cpp
  PUBLIC_DEPS microcomp::meshes microcomp::core)
