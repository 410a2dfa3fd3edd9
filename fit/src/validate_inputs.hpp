// Private: checks of the plain inputs shared by several fits.
#pragma once

#include <cmath>
#include <string>

#include "microcomp/core/errors.hpp"
#include "microcomp/fit/loss_factors.hpp"

namespace microcomp::fit::detail {

inline void validate_geometry(const physics::RadialGapGeometry& g) {
  MICROCOMP_REQUIRE(std::isfinite(g.inner_radius) && g.inner_radius > 0.0, "geometry.inner_radius",
                    "must be > 0, got " + std::to_string(g.inner_radius));
  MICROCOMP_REQUIRE(std::isfinite(g.outer_radius) && g.outer_radius > g.inner_radius,
                    "geometry.outer_radius",
                    "must be > inner_radius (" + std::to_string(g.inner_radius) + " m), got " +
                        std::to_string(g.outer_radius));
}

}  // namespace microcomp::fit::detail
