// Test helper: the ring-down fit of a valve transient's plate lift (fit module).
#pragma once

#include "microcomp/cfd/valve_fsi.hpp"
#include "microcomp/fit/ring_down.hpp"

namespace microcomp::test {

inline fit::RingDownFit fit_lift(const cfd::ValveTransient& transient) {
  fit::RingDownRecord record;
  for (const auto& s : transient.samples) {
    record.time.push_back(s.time);
    record.displacement.push_back(s.lift);
  }
  return fit::fit_ring_down(record);
}

}  // namespace microcomp::test
