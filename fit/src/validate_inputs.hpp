// Private: checks of the plain inputs shared by several fits.
#pragma once

#include <cmath>
#include <string>

#include "microcomp/core/errors.hpp"
#include "microcomp/fit/loss_factors.hpp"

namespace microcomp::fit::detail {

inline void validate_geometry(const RadialGapGeometry& g) {
  require(std::isfinite(g.inner_radius) && g.inner_radius > 0.0, "geometry.inner_radius",
          "must be > 0, got " + std::to_string(g.inner_radius));
  require(std::isfinite(g.outer_radius) && g.outer_radius > g.inner_radius, "geometry.outer_radius",
          "must be > inner_radius (" + std::to_string(g.inner_radius) + " m), got " +
              std::to_string(g.outer_radius));
}

inline void validate_gas(const GasProperties& gas) {
  require(std::isfinite(gas.viscosity) && gas.viscosity > 0.0, "gas.viscosity",
          "must be > 0, got " + std::to_string(gas.viscosity));
  require(std::isfinite(gas.density) && gas.density > 0.0, "gas.density",
          "must be > 0, got " + std::to_string(gas.density));
}

}  // namespace microcomp::fit::detail
