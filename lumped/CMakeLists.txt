# lumped: the N-stage compressor model. Depends on core only (plain structs in).
microcomp_add_module(NAME lumped
  SOURCES src/theory.cpp
  PUBLIC_DEPS microcomp::core)
