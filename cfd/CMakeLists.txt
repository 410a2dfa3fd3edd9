microcomp_add_module(NAME cfd PUBLIC_DEPS microcomp::core)
