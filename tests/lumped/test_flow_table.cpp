// The lumped valve's flow table Q(h, dp) (flow_table.hpp) against the laws it
// must reproduce exactly (one quadratic loss law along a height, the viscous
// h^3 law across heights, Reynolds similarity in the gas) and against the
// order of its interpolation where it is not exact.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "microcomp/core/errors.hpp"
#include "microcomp/lumped/flow_table.hpp"
#include "microcomp/physics/radial_gap.hpp"

namespace ml = microcomp::lumped;
namespace ph = microcomp::physics;

namespace {

constexpr double kRho = 1.225, kMu = 1.983e-5;  // Appendix B air
const ph::RadialGapGeometry kGap{0.5e-3, 0.8e-3};

/// Eq. 3-14 with constant loss factors, solved for Q.
double quadratic_law_flow(double h, double dp, double xi1, double xi2, double rho = kRho,
                          double mu = kMu) {
  return ph::quadratic_loss_flow(xi1 * ph::viscous_coefficient(kGap, mu, h),
                                 xi2 * ph::inertial_coefficient(kGap, rho, h), dp);
}

/// A table of that law at the given heights and drops, computed for air.
ml::FlowTable table_of(const std::vector<double>& gaps, double xi1, double xi2) {
  ml::FlowTable t;
  t.density = kRho;
  t.viscosity = kMu;
  for (double h : gaps) {
    ml::FlowTableRow row{h, {}, {}};
    for (double dp : {500.0, 2000.0, 5000.0, 10000.0, 15000.0}) {
      row.pressure_drop.push_back(dp);
      row.volume_flow.push_back(quadratic_law_flow(h, dp, xi1, xi2));
    }
    t.rows.push_back(row);
  }
  t.validate();
  return t;
}

// Round-off: R = dp/Q and its slope between points lose a few digits where the
// quadratic term is small (R nearly constant along a row).
constexpr double kRoundOff = 1e-11;

}  // namespace

TEST(FlowTable, OneQuadraticLossLawIsReproducedBetweenAndBeyondItsDrops) {
  const ml::FlowTable t = table_of({10e-6, 40e-6}, 1.05, 1.4);
  for (double h : {10e-6, 40e-6})
    for (double dp : {120.0, 500.0, 1300.0, 7777.0, 15000.0, 40000.0}) {
      const double q = quadratic_law_flow(h, dp, 1.05, 1.4);
      EXPECT_NEAR(t.volume_flow(h, dp, kRho, kMu), q, kRoundOff * q) << h << " m, " << dp << " Pa";
    }
  // the quadratic term is not negligible there, so the check is one of the law
  const double h = 40e-6, dp = 15000.0, q = quadratic_law_flow(h, dp, 1.05, 1.4);
  EXPECT_GT(1.4 * ph::inertial_coefficient(kGap, kRho, h) * q * q, 0.3 * dp);
}

TEST(FlowTable, OneLossLawIsReproducedBetweenBelowAndAboveItsHeights) {
  // Constant xi1, xi2 over heights: the scaled resistance is linear in h at fixed
  // Q, which the interpolation holds exactly, and the held end loss factors
  // continue it outside; the viscous law (xi2 = 0, Q ~ h^3) is the special case.
  for (double xi2 : {0.0, 1.4}) {
    const ml::FlowTable t = table_of({5e-6, 10e-6, 20e-6, 40e-6}, 1.2, xi2);
    for (double h : {1e-6, 4.9e-6, 7e-6, 13.3e-6, 25e-6, 39e-6, 65e-6})
      for (double dp : {300.0, 3000.0, 12000.0, 30000.0}) {
        const double q = quadratic_law_flow(h, dp, 1.2, xi2);
        EXPECT_NEAR(t.volume_flow(h, dp, kRho, kMu), q, kRoundOff * q)
            << "xi2 " << xi2 << ", " << h << " m, " << dp << " Pa";
      }
  }
  const ml::FlowTable t = table_of({5e-6, 40e-6}, 1.2, 1.4);
  EXPECT_EQ(t.volume_flow(0.0, 3000.0, kRho, kMu), 0.0);
  EXPECT_EQ(t.volume_flow(10e-6, 0.0, kRho, kMu), 0.0);
}

TEST(FlowTable, ReynoldsSimilarityCarriesTheTableToAnotherGas) {
  // Compressed (denser) and hotter (more viscous) gas: the viscous coefficient
  // follows mu, the inertial one rho; the table of air must give both.
  const ml::FlowTable t = table_of({10e-6, 40e-6}, 1.05, 1.4);
  const double rho = 2.3 * kRho, mu = 1.3 * kMu;
  for (double h : {10e-6, 27e-6, 40e-6})
    for (double dp : {800.0, 6000.0, 14000.0}) {
      const double q = quadratic_law_flow(h, dp, 1.05, 1.4, rho, mu);
      EXPECT_NEAR(t.volume_flow(h, dp, rho, mu), q, kRoundOff * q) << h << " m, " << dp << " Pa";
      // and the gas matters at this point: the flow of air differs by far more
      EXPECT_GT(std::abs(t.volume_flow(h, dp, kRho, kMu) / q - 1.0), 0.05);
    }
}

TEST(FlowTable, LossFactorsThatVaryWithTheGapAreInterpolatedToSecondOrder) {
  // xi2 ~ sqrt(h) makes f = xi1 A + xi2(h) B Q h go as h^1.5 at fixed Q: linear
  // interpolation in h has the midpoint error d^2/8 |f''| + O(d^3) for an
  // interval of width d, so halving d divides it by 4 (1 + O(d/h)). d = 20 and
  // 10 um above 20 um: the O(d/h) part is about a tenth, hence the 10 % band.
  const double h0 = 20e-6, dp = 10000.0, xi1 = 1.05;
  const auto xi2 = [&](double h) { return 1.4 * std::sqrt(h / h0); };
  const auto midpoint_error = [&](double width) {
    ml::FlowTable t = table_of({h0, h0 + width}, xi1, 0.0);
    for (ml::FlowTableRow& row : t.rows)
      for (std::size_t j = 0; j < row.pressure_drop.size(); ++j)
        row.volume_flow[j] = quadratic_law_flow(row.gap, row.pressure_drop[j], xi1, xi2(row.gap));
    t.validate();
    const double h = h0 + 0.5 * width;
    return std::abs(t.volume_flow(h, dp, kRho, kMu) / quadratic_law_flow(h, dp, xi1, xi2(h)) - 1.0);
  };
  const double coarse = midpoint_error(20e-6), fine = midpoint_error(10e-6);
  EXPECT_GT(coarse, 1e3 * kRoundOff);  // a real interpolation error, not round-off
  EXPECT_NEAR(coarse / fine, 4.0, 0.4);
}

TEST(FlowTable, RefusesRowsWhoseFlowWouldJump) {
  ml::FlowTable t = table_of({10e-6, 40e-6}, 1.05, 1.4);
  ml::FlowTable one = t;
  one.rows.pop_back();
  try {
    one.validate();
    ADD_FAILURE() << "one height accepted";
  } catch (const microcomp::InputError& e) {
    EXPECT_EQ(e.field(), "flow_table.rows");
  }
  // A resistance that falls steeply from point 2 to 3 (the flows from point 3 on
  // five times larger): the loss law through the two points turns back before
  // point 3 (d dp/dQ < 0), so dp would not fix Q.
  for (std::size_t j = 2; j < t.rows[1].volume_flow.size(); ++j) t.rows[1].volume_flow[j] *= 5.0;
  try {
    t.validate();
    ADD_FAILURE() << "a non-monotonic segment accepted";
  } catch (const microcomp::InputError& e) {
    EXPECT_EQ(e.field(), "flow_table.rows[1].volume_flow[2]");
  }
  t = table_of({10e-6, 40e-6}, 1.05, 1.4);
  t.rows[0].pressure_drop[3] = t.rows[0].pressure_drop[2];
  EXPECT_THROW(t.validate(), microcomp::InputError);
}
