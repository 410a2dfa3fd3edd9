// Lumped calibration through `microcomp fit performance` (slow: each fit
// iteration runs 2p + 1 lumped performance curves at 5.8 kHz).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "microcomp/pipeline/fit_command.hpp"

namespace mp = microcomp::pipeline;

namespace {

mp::FitCommandArgs args(const std::string& kind, const std::string& data) {
  mp::FitCommandArgs a;
  a.kind = kind;
  a.data = data;
  return a;
}

std::string example(const std::string& name) {
  return std::string(MICROCOMP_SOURCE_DIR) + "/validation/examples/fit/" + name;
}

// Lumped calibration to the measured end points of the fabricated single stage
// (Section 6.2: 9.5 kPa at zero flow, 32 sccm at zero back pressure; sigma 1.6
// sccm = 5% each), starting from the model extract builds (every input the
// solvers derive). free = stroke, k_v: the two quantities genuinely uncertain at
// 5.8 kHz under load (the diaphragm model's stroke at a drive above its clamped
// f1 of 4.7 kHz, where the mounted device resonates at 5.8 kHz, and the valve's
// k_v, the arms' geometry being assumed); beta stays at the device's 2.45
// sccm/kPa (Section 5.3.3). The two-stage device as built (configuration B,
// interconnect volume estimated as one chamber's dead volume, see
// le-two-stage-interconnect.yaml) is then predicted with the same values: a
// prediction, printed beside the measured 18 kPa, not asserted.
void print_fit(const mp::NamedFit& f, double seconds) {
  std::printf("[measured] calibration %s: %s, %d iterations, %.1f s: %s\n", f.model.c_str(),
              f.result.converged ? "converged" : "NOT converged", f.result.iterations, seconds,
              f.result.message.c_str());
  for (const auto& e : f.result.parameters)
    std::printf("[measured]   %s = %.6g +- %.3g %s\n", e.name.c_str(), e.value, e.sigma,
                e.unit.c_str());
  for (const auto& e : f.cross_checks)
    std::printf("[measured]   %s = %.6g %s\n", e.name.c_str(), e.value, e.unit.c_str());
  if (f.result.parameters.size() > 1)
    std::printf("[measured]   correlation %s/%s = %.3f\n", f.result.parameters[0].name.c_str(),
                f.result.parameters[1].name.c_str(), f.result.correlation[0][1]);
}

}  // namespace

TEST(FitPerformance, CalibrationOfSingleStageAndTwoStagePrediction) {
  auto a = args("performance", example("performance_le_single_stage.csv"));
  a.free = "stroke,k_v";
  a.predict_device =
      std::string(MICROCOMP_SOURCE_DIR) + "/validation/devices/le-two-stage-interconnect.yaml";
  const auto t0 = std::chrono::steady_clock::now();
  const auto out = mp::run_fit(a);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(out.fits.size(), 1u);
  const auto& f = out.fits.front();
  print_fit(f, seconds);
  for (const auto& note : f.notes) std::printf("[measured]   note: %s\n", note.c_str());
  // The derived model pumps forward at 5.8 kHz but well short of the measured
  // 32 sccm (the first cross-check is its flow at zero back pressure, before the
  // calibration): the reason a calibration is needed.
  ASSERT_GE(f.cross_checks.size(), 4u);
  EXPECT_GT(f.cross_checks[0].value, 0.0);
  EXPECT_LT(f.cross_checks[0].value, (32.0 - 3 * 1.6) * 2.15483e-8);  // > 3 sigma short
  ASSERT_TRUE(f.result.converged) << f.result.message;
  EXPECT_TRUE(f.result.at_bound.empty()) << f.result.message;
  // Each measured end point reproduced within its 1.6 sccm sigma (2 data, 2 parameters).
  for (const auto& row : out.curve.rows)
    EXPECT_LT(std::abs(row.back() - row[1]), 1.6 * 2.15483e-8) << "bp = " << row[0];
  // Independent check: the Brent max-pressure search on the calibrated model finds
  // the measured 9.5 kPa within 0.5 kPa (the 1.6 sccm flow sigma at the curve's slope).
  EXPECT_EQ(f.cross_checks[2].name, "max_pressure_rise_fitted");
  EXPECT_NEAR(f.cross_checks[2].value, 9.5e3, 500.0);
}
