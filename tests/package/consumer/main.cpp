// Links the installed libraries and checks one number: Table 4-1's single stage.
#include <cmath>
#include <cstdio>

#include "microcomp/lumped/theory.hpp"
#include "microcomp/pipeline/units.hpp"

int main() {
  const double vs =
      microcomp::pipeline::parse_quantity_as("3 mm^3", microcomp::pipeline::Dimension::volume());
  const double ratio = microcomp::lumped::stage_pressure_ratio({vs, 1e-8}, 1.401);
  std::printf("ratio %.4f\n", ratio);
  return std::abs(ratio - 1.4442) < 1e-4 ? 0 : 1;  // ((3+10)/10)^1.401 = 1.444224, 4 decimals
}
