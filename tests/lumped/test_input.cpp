// Bad input -> InputError naming the field; a failed integration -> SolverError
// with the time, cycle and state.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/interrupt.hpp"
#include "microcomp/lumped/compressor.hpp"
#include "microcomp/lumped/performance.hpp"
#include "microcomp/lumped/valve_response.hpp"

namespace ml = microcomp::lumped;

namespace {

ml::Compressor design() {
  ml::Compressor c;
  c.stages = {ml::Stage{}};
  return c;
}

std::string field_of(const ml::Compressor& c) {
  try {
    ml::solve_periodic(c, 0.0);
  } catch (const microcomp::InputError& e) {
    return e.field();
  }
  return "no InputError";
}

}  // namespace

TEST(LumpedInput, BadValuesNameTheirField) {
  ml::Compressor c = design();
  c.stages[0].stroke_volume = -1e-9;
  EXPECT_EQ(field_of(c), "stages[0].stroke_volume");
  c = design();
  c.stages[0].dead_volume = 0.0;
  EXPECT_EQ(field_of(c), "stages[0].dead_volume");
  c = design();
  c.stages[0].frequency = 0.0;
  EXPECT_EQ(field_of(c), "stages[0].frequency");
  c = design();
  c.valve.restitution = 1.5;
  EXPECT_EQ(field_of(c), "valve.restitution");
  c.valve.restitution = -0.1;
  EXPECT_EQ(field_of(c), "valve.restitution");
  c = design();
  c.valve.damping_ratio = -0.01;
  EXPECT_EQ(field_of(c), "valve.damping_ratio");
  c = design();
  c.valve.stiffness = 0.0;
  EXPECT_EQ(field_of(c), "valve.stiffness");
  c = design();
  c.stages.push_back(c.stages[0]);
  c.interconnect_volumes = {-1e-8};
  EXPECT_EQ(field_of(c), "interconnect_volumes[0]");
  c.interconnect_volumes = {1e-8, 1e-8};
  EXPECT_EQ(field_of(c), "interconnect_volumes");
  c.interconnect_volumes = {1e-8};
  c.valves = {ml::Valve{}, ml::Valve{}};  // config B with 2 stages needs 4
  EXPECT_EQ(field_of(c), "valves");
  c = design();
  c.stages.clear();
  EXPECT_EQ(field_of(c), "stages");
  c = design();
  c.valve.flow_model = ml::ValveFlowModel::loss_table;
  EXPECT_EQ(field_of(c), "valve.loss_table");
  c = design();
  c.stages[0].frequency = 1000;
  c.stages.push_back(c.stages[0]);
  c.stages[1].frequency = 1000 * std::sqrt(2.0);  // no common period: quasi-periodic, no error
  EXPECT_FALSE(ml::find_common_period(c.stages).has_value());
  try {
    ml::common_period(c.stages);  // asked for one, it names the frequencies
    ADD_FAILURE() << "no InputError";
  } catch (const microcomp::InputError& e) {
    EXPECT_EQ(e.field(), "stages.frequency");
  }
}

TEST(LumpedInput, BadOptionsAndArguments) {
  ml::SolverOptions o;
  o.relative_tolerance = 0.0;
  try {
    ml::solve_periodic(design(), 0.0, o);
    ADD_FAILURE() << "no InputError";
  } catch (const microcomp::InputError& e) {
    EXPECT_EQ(e.field(), "solver.relative_tolerance");
  }
  EXPECT_THROW(ml::solve_periodic(design(), -2e5, {}), microcomp::InputError);  // P_out < 0
  EXPECT_THROW(ml::valve_response({}, ml::Gas{}, {}), microcomp::InputError);
  ml::Valve ideal;
  ideal.response = ml::ValveResponse::ideal;
  EXPECT_THROW(ml::valve_response({ideal}, ml::Gas{}, {}), microcomp::InputError);
  EXPECT_THROW(ml::phase_frequency_map(design(), 1000, {1.0}, {0.0}), microcomp::InputError);
}

TEST(LumpedInput, FailedIntegrationReportsTimeCycleAndState) {
  ml::SolverOptions o;
  o.max_steps_per_cycle = 20;  // far too few for one cycle (about 400 are needed)
  try {
    ml::solve_periodic(design(), 0.0, o);
    ADD_FAILURE() << "no SolverError";
  } catch (const microcomp::SolverError& e) {
    const std::string p = e.progress();
    EXPECT_NE(p.find("cycle 1"), std::string::npos) << p;
    EXPECT_NE(p.find("t = "), std::string::npos) << p;
    EXPECT_NE(p.find("P[chamber1]"), std::string::npos) << p;
    EXPECT_NE(p.find("z[valve0]"), std::string::npos) << p;
  }
}

// A user's stop request ends a periodic solve before its next cycle, says where,
// and a parallel curve passes it on instead of keeping it as a point's failure.
TEST(LumpedInput, InterruptStopsTheSolveAndSaysWhere) {
  const ml::Compressor c = design();
  microcomp::request_interrupt();
  try {
    ml::solve_periodic(c, 1500.0);
    ADD_FAILURE() << "no Interrupted";
  } catch (const microcomp::Interrupted& e) {
    EXPECT_EQ(std::string(e.what()),
              "interrupted: periodic solve at back pressure 1500 Pa after 0 cycles");
  }
  EXPECT_THROW(ml::performance_curve(c, {0.0, 1000.0, 2000.0}, {}, 2), microcomp::Interrupted);
  microcomp::clear_interrupt();
  EXPECT_TRUE(ml::solve_periodic(c, 0.0).converged);
}

TEST(LumpedInput, DrivenAtScalesEveryStageAndKeepsTheRatios) {
  ml::Compressor c = design();
  c.stages.push_back(ml::Stage{});
  c.stages[1].frequency = 2000.0;
  c.stages[1].drive_phase = 0.5;
  c.interconnect_volumes = {0.0};
  const ml::Compressor d = ml::driven_at(c, 1500.0);
  EXPECT_EQ(d.stages[0].frequency, 1500.0);
  EXPECT_DOUBLE_EQ(d.stages[1].frequency, 3000.0);
  EXPECT_EQ(d.stages[1].drive_phase, 0.5);
  EXPECT_THROW(ml::driven_at(c, 0.0), microcomp::InputError);
}
