microcomp_add_test(NAME fit
  SOURCES test_loss_factors.cpp test_ring_down.cpp test_leak.cpp test_valve_curve.cpp
          test_least_squares.cpp
  LIBS microcomp::fit
  LABELS unit)

