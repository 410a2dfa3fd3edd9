// Sealed-reverse leak coefficient of a closed valve (Section 3.2.4.2, Table 3-8):
//   M_l = beta dP  (+ M_0 with the optional offset)          (Eq. 3-28, 5-1)
// fitted to reverse-leak points (back pressure dP, leak mass flow M_l).
// beta >= 0 is enforced; the offset is free (a flow meter zero error).
#pragma once

#include <vector>

#include "microcomp/fit/fit_result.hpp"

namespace microcomp::fit {

struct LeakPoint {
  double back_pressure = 0.0;  // dP, Pa (gauge, across the closed valve)
  double mass_flow = 0.0;      // M_l, kg/s
  double sigma = 0.0;          // 1-sigma of M_l, kg/s; 0 = unknown
};

struct LeakOptions {
  FitOptions fit;
  bool offset = false;  // also fit M_0
};

struct LeakFit {
  FitResult fit;  // parameters beta [kg/(s Pa)] and, with offset, M_0 [kg/s]
  Estimate beta;
  Estimate offset;  // 0 +- 0 without the offset option
};

/// Throws InputError for fewer points than parameters, non-finite values
/// ("points[i].back_pressure"), or all back pressures equal.
LeakFit fit_leak(const std::vector<LeakPoint>& points, const LeakOptions& options = {});

}  // namespace microcomp::fit
