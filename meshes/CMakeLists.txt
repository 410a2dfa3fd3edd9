microcomp_add_module(NAME meshes PUBLIC_DEPS microcomp::core)
