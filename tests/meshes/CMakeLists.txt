# Unit tests, one executable each: test_meshes_<name> from test_<name>.cpp.
foreach(name radial_mesh triangle_mesh triangle_kernel planform planform_polygon_valve)
  microcomp_add_test(NAME meshes_${name} SOURCES test_${name}.cpp LIBS microcomp::meshes
                     LABELS unit)
endforeach()
