# lumped: the N-stage compressor model. Depends on core only (plain structs in);
# SUNDIALS, OpenMP and Eigen stay private (not in the public headers).
microcomp_add_module(NAME lumped
  SOURCES src/theory.cpp src/compressor.cpp src/network.cpp src/performance.cpp
          src/valve_response.cpp src/flow_table.cpp
  PUBLIC_DEPS microcomp::physics microcomp::core
  PRIVATE_DEPS SUNDIALS::cvodes OpenMP::OpenMP_CXX Eigen3::Eigen)
