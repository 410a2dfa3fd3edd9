# fit: Ceres least-squares problems over pressure-flow points, ring-downs, leak
# points and valve curves, each value with its 1-sigma from the covariance.
# Depends on core only; Ceres and Eigen stay private (behind the .cpp files).
microcomp_add_module(NAME fit
  SOURCES
    src/solve.cpp
    src/least_squares.cpp
    src/loss_factors.cpp
    src/ring_down.cpp
    src/leak.cpp
    src/valve_curve.cpp
  PUBLIC_DEPS microcomp::physics microcomp::core
  PRIVATE_DEPS Ceres::ceres Eigen3::Eigen)
