microcomp_add_module(NAME fem PUBLIC_DEPS microcomp::meshes microcomp::core)
