# core: the error types every module throws. Header-only, no dependencies.
microcomp_add_module(NAME core)
