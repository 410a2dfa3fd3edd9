// The default valve's fluid-structure model as extract runs it: the planform
// plate FE (fem/) coupled to the seat-land film (cfd/) through ValveStructure.
//  - the static view agrees with the FE k_v: a uniform pressure on the plate gives
//    the same mean deflection through the film callback as through the plate;
//  - the modal view: each mode's omega^2 and mass normalisation survive the
//    restriction to the film vertices (phi^T K phi = omega^2 checked on the plate);
//  - the 7 kPa ring-down converges in the time step and the mode count (the study
//    behind kRingDownTimeStep and kRingDownModes), printed as a table.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "microcomp/fem/valve_plate.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/valve_coupling.hpp"

namespace mp = microcomp::pipeline;

namespace {

const mp::Device& device() {
  static const mp::Device d = mp::default_device();
  return d;
}

const mp::ValveStructure& structure() {
  static const mp::ValveStructure s(device(), device().valves.front());
  return s;
}

}  // namespace

// The static view: the inlet pressure on the hole alone lifts the FE plate's
// land by p_in pi r1^2 / k_v, up to the plate's own bending (a few percent at
// most: the disc is far stiffer than the arms).
TEST(ValveStructure, StaticDeflectionMatchesStiffnessForTheFilmLoad) {
  const mp::ValveStructure& s = structure();
  const double k = s.stiffness();
  const std::vector<double> zero(static_cast<std::size_t>(s.film().mesh.vertex_count()), 0.0);
  const double p_in = 7000.0;
  const std::vector<double> w = s.static_deflection()(zero, p_in);  // hole load only
  const std::vector<double> areas = microcomp::cfd::film_vertex_areas(s.film());
  double mean = 0.0, area = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    mean += areas[i] * w[i];
    area += areas[i];
  }
  mean /= area;
  const double rigid = p_in * s.film().hole_area / k;
  std::printf("[measured] land-mean lift under the hole load %.4g m, rigid W/k %.4g m\n", mean,
              rigid);
  EXPECT_NEAR(mean / rigid, 1.0, 0.05);
}

TEST(ValveStructure, ModalBasisIsMassNormalisedOnThePlate) {
  const mp::ValveStructure& s = structure();
  const microcomp::cfd::ModalBasis b = s.modal_basis(3);
  ASSERT_EQ(b.mode_count(), 3);
  // Piston first: its lift per unit q is 1/sqrt(m_modal) > 0 (sign chosen by the
  // eigen solver, so compare magnitudes), tilt modes lift ~0.
  EXPECT_GT(std::abs(b.lift_per_mode[0]), 10.0 * std::abs(b.lift_per_mode[1]));
  EXPECT_GT(std::abs(b.lift_per_mode[0]), 10.0 * std::abs(b.lift_per_mode[2]));
  // The mass the plate-mean lift sees in the piston mode, 1 / lift_per_mode^2
  // (mass normalisation), against k_v / omega_1^2 (Eq. 3-36) from the static
  // view: equal when the mode shape is the static deflection shape; they differ
  // by the arms' share of the kinetic energy, a few percent.
  const double modal_mass = 1.0 / (b.lift_per_mode[0] * b.lift_per_mode[0]);
  const double m_eff = s.stiffness() / b.omega_squared[0];
  std::printf("[measured] piston modal mass (plate mean) %.4g kg, k_v/omega^2 %.4g kg\n",
              modal_mass, m_eff);
  EXPECT_NEAR(modal_mass / m_eff, 1.0, 0.05);
}

// The study behind the ring-down settings: zeta and f vs the time step (6 modes)
// and the mode count (at the chosen step). Second-order time stepping: the change
// from 2 to 1 us is about a quarter of the change from 4 to 2 us.
TEST(ValveRingDown, ConvergesInTimeStepAndModeCount) {
  const mp::ValveStructure& s = structure();
  std::printf("[measured] %-7s %-8s %-12s %-10s\n", "modes", "dt [us]", "zeta", "f [Hz]");
  auto run = [&](int modes, double dt) {
    const mp::ValveRingDown rd = mp::valve_ring_down(device(), s, modes, dt);
    std::printf("[measured] %-7d %-8.2f %-12.6g %-10.6g\n", modes, dt * 1e6,
                rd.fit.damping_ratio.value, rd.fit.natural_frequency.value);
    return std::pair{rd.fit.damping_ratio.value, rd.fit.natural_frequency.value};
  };
  const auto coarse = run(6, 4e-6), medium = run(6, 2e-6), fine = run(6, 1e-6);
  EXPECT_LT(std::abs(fine.second - medium.second), 0.5 * std::abs(medium.second - coarse.second));
  // The chosen step (1 us) against the Richardson-extrapolated frequency: < 0.1%.
  const double f_extrapolated = fine.second + (fine.second - medium.second) / 3.0;
  EXPECT_NEAR(fine.second / f_extrapolated, 1.0, 1e-3);
  // zeta moves 3e-4 from 4 to 2 us; the next halving must move it less than 1e-3.
  EXPECT_NEAR(fine.first / medium.first, 1.0, 1e-3);
  // Modes: the 7 kPa load is axisymmetric, so the tilt modes are excited only
  // through the mesh's asymmetry, and one piston mode gives zeta and f of six
  // to better than 1e-4.
  const auto one = run(1, 1e-6), three = run(3, 1e-6);
  EXPECT_NEAR(one.first / fine.first, 1.0, 1e-4);
  EXPECT_NEAR(three.first / fine.first, 1.0, 1e-4);
  EXPECT_NEAR(one.second / fine.second, 1.0, 1e-4);
}

// The default geometry's k_v, f1 and m_eff over three meshes (automatic size =
// arm width / 2.5 = 51 um, then 35 and 25 um): DKT converges from above at
// O(h^2), so the default mesh overestimates k_v by about its last change. The
// default device's k_v (sized to 473 N/m) is reported with this error.
TEST(ValvePlateDefaultGeometry, StiffnessConvergesUnderMeshRefinement) {
  const mp::Valve& valve = device().valves.front();
  const microcomp::fem::ValvePlateMaterial material{
      valve.material.youngs_modulus, valve.material.poisson_ratio, valve.material.density};
  std::vector<double> k, f;
  for (double size : {0.0, 35e-6, 25e-6}) {
    microcomp::fem::ValvePlateOptions options;
    options.model = microcomp::fem::ValveStructureModel::plate;
    options.mesh.element_size = size;
    const auto c = microcomp::fem::characterize_valve_plate(*valve.tether, material,
                                                            valve.plate_thickness, options);
    std::printf(
        "[measured] mesh %-6s %6d triangles %7d dofs: k_v %.5g N/m, f1 %.5g Hz, m_eff %.4g kg\n",
        size > 0 ? std::to_string(int(size * 1e6)).c_str() : "auto", c.mesh_quality.triangles,
        c.dof_count, c.stiffness, c.f1, c.effective_mass);
    k.push_back(c.stiffness);
    f.push_back(c.f1);
  }
  EXPECT_GT(k[0], k[1]);  // from above
  EXPECT_GT(k[1], k[2]);
  EXPECT_LT(std::abs(k[1] / k[2] - 1.0), 0.01);
  EXPECT_LT(std::abs(k[0] / k[2] - 1.0), 0.02);
  EXPECT_LT(std::abs(f[0] / f[2] - 1.0), 0.01);
}
