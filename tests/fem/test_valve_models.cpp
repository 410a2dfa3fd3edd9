// The valve's structural models on folded arms (Z and U shapes, three and four
// arms, arm width over thickness 0.3..3): the production mesh of the 3-D solid
// (coarse_solid) against the solid on its reference mesh, and the plate FE with
// Saint-Venant torsion between the solid and the Kirchhoff plate.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "microcomp/fem/valve_plate.hpp"
#include "microcomp/meshes/planform.hpp"

namespace mf = microcomp::fem;
namespace mm = microcomp::meshes;

namespace {

constexpr double kE = 4.02e9, kNu = 0.22, kRho = 1145.0, kT = 100e-6;

struct Design {
  std::string name;
  int arms;
  double width;
  std::vector<mm::BeamSegment> segments;
};

// Z: out, along the rim, out again (the built-in device's fold); U: out, along the
// rim, back in towards the plate.
std::vector<mm::BeamSegment> z_arm(double w, double along) {
  return {{0.25e-3, w, 0.0}, {along, w, 90.0}, {0.25e-3, w, -90.0}};
}
std::vector<mm::BeamSegment> u_arm(double w, double along) {
  return {{0.35e-3, w, 0.0}, {along, w, 90.0}, {0.2e-3, w, 90.0}};
}

mf::ValvePlateCharacterization characterize(const Design& d, mf::ValveStructureModel model) {
  const mm::TetheredValvePlanform valve =
      mm::TetheredValvePlanform::symmetric(0.8e-3, 0.5e-3, d.arms, d.segments);
  mf::ValvePlateOptions o;
  o.model = model;  // on the model's own mesh (structure_mesh_options)
  return mf::characterize_valve_plate(valve, {kE, kNu, kRho}, kT, o);
}

// Narrow, square-ish and wide arms, the three shapes.
std::vector<Design> designs() {
  return {{"Z3", 3, 0.6 * kT, z_arm(0.6 * kT, 1.2e-3)},
          {"U3", 3, 1.27 * kT, u_arm(1.27 * kT, 1.0e-3)},
          {"Z4", 4, 3.0 * kT, z_arm(3.0 * kT, 0.8e-3)}};
}

double deviation(double a, double b) { return a / b - 1.0; }

}  // namespace

// The production mesh has 2.5x the reference's element size across the arm and 4x
// on the disc. Halving the reference's arm elements moves k_v by 0.3 %; at the
// second-order rate that the corner singularities leave, 2.5x coarser is a
// discretisation error of about 2 % on k_v. A frequency ~ sqrt(k / m) carries half
// of it, and the piston's modal mass (the disc's, integrated exactly on both
// meshes) only the mode shape's second-order share.
TEST(ValveModels, ProductionMeshMatchesTheReferenceSolidFromNarrowToWideArms) {
  std::vector<Design> cases = designs();
  cases.insert(cases.begin(), {"U3", 3, 0.3 * kT, u_arm(0.3 * kT, 1.0e-3)});
  for (const Design& d : cases) {
    SCOPED_TRACE(d.name + " w/t " + std::to_string(d.width / kT));
    const auto s = characterize(d, mf::ValveStructureModel::solid);
    const auto c = characterize(d, mf::ValveStructureModel::coarse_solid);
    std::printf(
        "%-4s %5.2f | k %9.2f %+.2f %% | piston %8.0f %+.2f %% | tilt %8.0f %+.2f %% | "
        "m_eff %9.3e %+.2f %% | dofs %d / %d\n",
        d.name.c_str(), d.width / kT, s.stiffness, 100 * deviation(c.stiffness, s.stiffness),
        s.piston_mode_frequency, 100 * deviation(c.piston_mode_frequency, s.piston_mode_frequency),
        s.tilt_mode_frequency, 100 * deviation(c.tilt_mode_frequency, s.tilt_mode_frequency),
        s.effective_mass, 100 * deviation(c.effective_mass, s.effective_mass), c.dof_count,
        s.dof_count);
    EXPECT_EQ(c.model, mf::ValveStructureModel::coarse_solid);
    EXPECT_LT(c.dof_count, s.dof_count);
    EXPECT_NEAR(c.stiffness / s.stiffness, 1.0, 0.02);
    EXPECT_NEAR(c.piston_mode_frequency / s.piston_mode_frequency, 1.0, 0.01);
    EXPECT_NEAR(c.tilt_mode_frequency / s.tilt_mode_frequency, 1.0, 0.01);
    EXPECT_NEAR(c.effective_mass / s.effective_mass, 1.0, 0.005);
  }
}

TEST(ValveModels, ProductionPlateLiesBetweenTheSolidAndTheKirchhoffPlate) {
  std::printf("%-4s %5s | %9s %9s %9s | %8s %8s | %8s %8s | %9s %9s\n", "arm", "w/t", "k solid",
              "k plate", "k kirch", "fp solid", "fp plate", "ft solid", "ft plate", "m solid",
              "m plate");
  for (const Design& d : designs()) {
    SCOPED_TRACE(d.name + " w/t " + std::to_string(d.width / kT));
    const auto s = characterize(d, mf::ValveStructureModel::solid);
    const auto p = characterize(d, mf::ValveStructureModel::plate);
    const auto k = characterize(d, mf::ValveStructureModel::kirchhoff_plate);
    std::printf("%-4s %5.2f | %9.2f %9.2f %9.2f | %8.0f %8.0f | %8.0f %8.0f | %9.3e %9.3e\n",
                d.name.c_str(), d.width / kT, s.stiffness, p.stiffness, k.stiffness,
                s.piston_mode_frequency, p.piston_mode_frequency, s.tilt_mode_frequency,
                p.tilt_mode_frequency, s.effective_mass, p.effective_mass);
    // The Kirchhoff plate twists a strip with w t^3 / 3 and has no transverse shear:
    // stiffer than 3-D elasticity. The production plate removes the torsion excess
    // (Saint-Venant J) but keeps the Kirchhoff constraint: between the two.
    EXPECT_GT(k.stiffness, p.stiffness);
    EXPECT_GT(p.stiffness, s.stiffness);
    // What the production plate still omits (transverse shear, the joints' and
    // anchors' through-thickness flexibility) measured 8-18 % of k_v on folded arms
    // with w / t 0.6..3; the Kirchhoff plate is 30-140 % stiff here.
    EXPECT_LT(deviation(p.stiffness, s.stiffness), 0.2);
    // The piston mode is the disc translating on the arms: its modal mass is the disc's
    // plus a share of the arms' (a quarter of the mass), which both models carry
    // identically; the stiffness distribution moves that share by a few percent.
    EXPECT_NEAR(p.effective_mass / s.effective_mass, 1.0, 0.02);
    // The lumped coordinate's mode: nearly all the static disc compliance.
    EXPECT_GT(s.piston_compliance_share, 0.99);
    for (const mf::ValveMode& m : s.modes)
      if (m.kind == mf::ValveModeKind::in_plane) {
        EXPECT_LT(m.out_of_plane_fraction, 0.01);
      }
  }
}

// Where Kirchhoff holds: long, thin, wide arms (three straight radial arms 1.5 mm
// long, t = 30 um, w / t = 5, L / t = 50). The transverse shear a Kirchhoff element
// omits is 2.93 (t / L)^2 = 0.1 % of the bending compliance and the root's 3-D
// flexibility about t / L = 2 %; J / (w t^3 / 3) = 0.87 matters little for arms that
// bend without twisting. The production solid agrees with the Kirchhoff plate to
// that 2 % (measured -1.0 %; at w / t = 10 -0.04 %, at L / t = 25 and w / t = 3
// -2.3 %, where the root's share doubles).
TEST(ValveModels, ThinLongArmsAgreeWithTheKirchhoffPlate) {
  const double t = 30e-6, w = 5.0 * t;
  const mm::TetheredValvePlanform valve =
      mm::TetheredValvePlanform::symmetric(0.8e-3, 0.5e-3, 3, {{1.5e-3, w, 0.0}});
  mf::ValvePlateOptions o;
  o.model = mf::ValveStructureModel::coarse_solid;
  const auto c = mf::characterize_valve_plate(valve, {kE, kNu, kRho}, t, o);
  o.model = mf::ValveStructureModel::kirchhoff_plate;
  const auto k = mf::characterize_valve_plate(valve, {kE, kNu, kRho}, t, o);
  std::printf("thin long arms: k_v coarse_solid %.3f N/m, Kirchhoff plate %.3f N/m (%+.2f %%)\n",
              c.stiffness, k.stiffness, 100 * deviation(c.stiffness, k.stiffness));
  EXPECT_NEAR(c.stiffness / k.stiffness, 1.0, 0.02);
  EXPECT_LT(c.stiffness, k.stiffness);  // 3-D elasticity is the softer
}
