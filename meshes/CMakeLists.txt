# meshes: 1-D radial meshes (and, later, planform triangle meshes).
microcomp_add_module(NAME meshes
  SOURCES src/radial_mesh.cpp
  PUBLIC_DEPS microcomp::core)
