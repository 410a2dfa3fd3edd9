# meshes: 1-D radial meshes, planform triangle meshes (CGAL, private) and their builders.
microcomp_add_module(NAME meshes
  SOURCES src/planform.cpp src/planform_polygon_valve.cpp src/radial_mesh.cpp src/triangle_mesh.cpp src/triangle_mesh_cgal.cpp src/vtu.cpp
  PUBLIC_DEPS microcomp::core
  PRIVATE_DEPS CGAL::CGAL)
