microcomp_add_test(NAME meshes_radial_mesh SOURCES test_radial_mesh.cpp
                   LIBS microcomp::meshes LABELS unit)
microcomp_add_test(NAME meshes_triangle_mesh SOURCES test_triangle_mesh.cpp
                   LIBS microcomp::meshes LABELS unit)
microcomp_add_test(NAME meshes_planform SOURCES test_planform.cpp
                   LIBS microcomp::meshes LABELS unit)
microcomp_add_test(NAME meshes_planform_polygon_valve SOURCES test_planform_polygon_valve.cpp
                   LIBS microcomp::meshes LABELS unit)
