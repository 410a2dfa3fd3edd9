// Tethered valve plate: k_v, m_eff, modes of a three-arm valve like the built-in
// device's (r2 = 0.8 mm, r1 = 0.5 mm, 100 um SU-8, three arms of three segments),
// mesh convergence and the beam formula (Eq. 3-29..3-32). The built-in device's own
// geometry, sized to 473 N/m, is checked in tests/pipeline/test_valve_dynamics.cpp
// and by `microcomp validate`.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "microcomp/core/errors.hpp"
#include "microcomp/fem/valve_plate.hpp"
#include "microcomp/meshes/planform.hpp"

namespace mf = microcomp::fem;
namespace mm = microcomp::meshes;

namespace {

// SU-8 (docs/device-schema.md): E = 4.02 GPa, nu = 0.22, rho = 1145 kg/m^3, t = 100 um.
constexpr double kE = 4.02e9, kNu = 0.22, kRho = 1145.0, kT = 100e-6;

// Three arms, each: radial 150 um, a 90 degree turn, tangential `tangential`, a -90
// degree turn, radial 150 um to the anchor; all segments `width` wide.
mm::TetheredValvePlanform valve(double width, double tangential = 1.0e-3) {
  return mm::TetheredValvePlanform::symmetric(
      0.8e-3, 0.5e-3, 3, {{150e-6, width, 0.0}, {tangential, width, 90.0}, {150e-6, width, -90.0}});
}

mf::ValvePlateCharacterization run(double width, double h, double tangential = 1.0e-3) {
  mf::ValvePlateOptions o;
  o.model = mf::ValveStructureModel::plate;
  o.mesh.element_size = h;
  return mf::characterize_valve_plate(valve(width, tangential), {kE, kNu, kRho}, kT, o);
}

}  // namespace

// Eq. 3-29..3-32 by hand: three arms of (150 um, 1.0 mm, 150 um) x 100 um, t = 100 um.
TEST(ValvePlate, BeamFormulaIsFixedGuidedBeamsInSeriesArmsInParallel) {
  const double Ewt3 = kE * 100e-6 * std::pow(kT, 3);
  const double per_arm = 1.0 / (2 * std::pow(150e-6, 3) / Ewt3 + std::pow(1.0e-3, 3) / Ewt3);
  EXPECT_NEAR(mf::beam_formula_stiffness(valve(100e-6), kE, kT) / (3 * per_arm), 1.0, 1e-14);
  EXPECT_THROW(mf::beam_formula_stiffness(valve(100e-6), kE, -1.0), microcomp::InputError);
  EXPECT_THROW(mf::characterize_valve_plate(valve(100e-6), {kE, kNu, 0.0}, kT),
               microcomp::InputError);
}

// The default-like valve (arm width 100 um, tangential segment 1.0 mm) on three meshes.
TEST(ValvePlate, DefaultLikeValveConvergesAndIsSofterThanTheBeamFormula) {
  std::vector<double> k;
  mf::ValvePlateCharacterization c;
  for (double h : {100e-6, 50e-6, 25e-6}) {
    c = run(100e-6, h);
    k.push_back(c.stiffness);
    std::printf(
        "h = %3.0f um (%6d DOFs, %5d triangles, min angle %.1f deg): k_v = %.2f N/m, "
        "k_point = %.2f N/m, f1 = %.1f Hz\n",
        h * 1e6, c.dof_count, c.mesh_quality.triangles, c.mesh_quality.min_angle_degrees,
        c.stiffness, c.stiffness_point_load, c.f1);
  }
  std::printf(
      "beam formula %.2f N/m, FE/beam %.3f; m_eff %.4e kg (plate %.4e, total %.4e); "
      "tilt %.1f Hz\n",
      c.beam_formula_stiffness, c.stiffness / c.beam_formula_stiffness, c.effective_mass,
      c.plate_mass, c.total_mass, c.tilt_mode_frequency);
  for (const auto& m : c.modes) {
    std::printf("   %9.1f Hz  %-13s piston %.3f tilt %.3f\n", m.frequency, mf::to_string(m.kind),
                m.piston_participation, m.tilt_participation);
  }
  // Mesh convergence: O(h^2) DKT; the last halving changes k_v by < 1 % (measured 0.55 %).
  EXPECT_LT(std::abs(k[2] / k[1] - 1.0), 0.01);
  EXPECT_LT(std::abs(k[2] / k[1] - 1.0), std::abs(k[1] / k[0] - 1.0));
  // Joint torsion (Saint-Venant J of the 100 um square arms, 0.42 of the plate's) and
  // root flexibility make the arms softer than fixed-guided beams: measured 0.49.
  EXPECT_GT(c.stiffness / c.beam_formula_stiffness, 0.3);
  EXPECT_LT(c.stiffness / c.beam_formula_stiffness, 0.8);
  // A point load at the centre also bends the plate: softer than the pressure k_v.
  EXPECT_LT(c.stiffness_point_load, c.stiffness);
  // The plate moves rigidly in mode 1, so m_eff lies between the plate mass and the total.
  EXPECT_GT(c.effective_mass, c.plate_mass);
  EXPECT_LT(c.effective_mass, c.total_mass);
  ASSERT_EQ(c.modes.size(), 6u);
  EXPECT_EQ(c.modes[0].kind, mf::ValveModeKind::piston);
  EXPECT_EQ(c.modes[1].kind, mf::ValveModeKind::tilt);
  EXPECT_EQ(c.modes[2].kind, mf::ValveModeKind::tilt);
  // Three-fold symmetric arms: the tilt pair is degenerate up to the mesh asymmetry (0.1 %).
  EXPECT_NEAR(c.modes[2].frequency / c.modes[1].frequency, 1.0, 1e-3);
  EXPECT_DOUBLE_EQ(c.tilt_mode_frequency, c.modes[1].frequency);
  // The arms swing sideways in modes 4 and 5: nearly all their kinetic energy is in
  // the plane, though the small w they drag along looks like a tilt to the disc's w
  // alone (its tilt cosine is above 0.85).
  for (int k : {3, 4}) {
    EXPECT_EQ(c.modes[k].kind, mf::ValveModeKind::in_plane) << k;
    EXPECT_LT(c.modes[k].out_of_plane_fraction, 0.05) << k;
  }
  EXPECT_EQ(c.piston_mode_frequency, c.modes[0].frequency);
  EXPECT_FALSE(c.in_plane_mode_below_piston);
}

// Arms leaving the rim tangentially (0.8 mm along the rim, then 0.3 mm out): the
// beam formula takes the segments as they are, and every arm triangle gets the
// Saint-Venant torsion of the segment it lies on.
TEST(ValvePlate, TangentialFirstSegmentsHaveTheBeamFormulaAndArmTorsion) {
  const double w = 100e-6;
  const auto tv = mm::TetheredValvePlanform::symmetric(0.8e-3, 0.5e-3, 3,
                                                       {{0.8e-3, w, 90.0}, {0.3e-3, w, -90.0}});
  mf::ValvePlateOptions o;
  o.model = mf::ValveStructureModel::plate;
  const auto c = mf::characterize_valve_plate(tv, {kE, kNu, kRho}, kT, o);
  const double Ewt3 = kE * w * std::pow(kT, 3);
  const double per_arm = 1.0 / ((std::pow(0.8e-3, 3) + std::pow(0.3e-3, 3)) / Ewt3);
  EXPECT_NEAR(c.beam_formula_stiffness / (3 * per_arm), 1.0, 1e-14);
  int arm_triangles = 0;
  for (int r : c.mesh.triangle_region) arm_triangles += r >= mm::valve_regions::arm_base;
  EXPECT_EQ(c.torsion_corrected_triangles, arm_triangles);
  EXPECT_EQ(c.modes[0].kind, mf::ValveModeKind::piston);
  EXPECT_GT(c.stiffness, 0.0);
  EXPECT_LT(c.stiffness, c.beam_formula_stiffness);
}
