microcomp_add_module(NAME fit PUBLIC_DEPS microcomp::core)
