// Valve plates given as an outline polygon: characterize_valve_plate on a
// PolygonValvePlanform against the tethered builder on the same valve and mesh
// size (the default valve and four straight radial arms), the mesh-level FE
// characterize_valve_plate_mesh against the tethered entry point, and its input checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "../meshes/polygon_valve_outline.hpp"
#include "microcomp/core/errors.hpp"
#include "microcomp/fem/valve_plate.hpp"
#include "microcomp/meshes/planform.hpp"

namespace mf = microcomp::fem;
namespace mm = microcomp::meshes;
using polygon_valve_test::union_outline;

namespace {

// SU-8 (docs/device-schema.md): E = 4.02 GPa, nu = 0.22, rho = 1145 kg/m^3, t = 100 um.
constexpr double kE = 4.02e9, kNu = 0.22, kRho = 1145.0, kT = 100e-6;
constexpr double kR2 = 0.8e-3, kR1 = 0.5e-3;

// The builders' angular step on r2: edges of about h, at least 48 per full circle.
double circle_step(double r, double h) { return std::min(2.0 * std::acos(-1.0) / 48.0, h / r); }

// Characterises the tethered valve and its union outline on the same element size with
// the Kirchhoff plate (an outline has no arm axes for the Saint-Venant torsion); k_v, f1
// and m_eff agree within 1 %: the geometry is the same, only the triangulation of the
// outline differs, and the plate converges to 0.4 % at this size.
void expect_same_valve(const char* name, const mm::TetheredValvePlanform& tv, double width,
                       double h) {
  mf::ValvePlateOptions o;
  o.mesh.element_size = h;
  o.mode_count = 3;
  o.model = mf::ValveStructureModel::kirchhoff_plate;
  const auto t = mf::characterize_valve_plate(tv, {kE, kNu, kRho}, kT, o);
  const auto p = mf::characterize_valve_plate(union_outline(tv, width, circle_step(kR2, h)),
                                              {kE, kNu, kRho}, kT, o);
  std::printf(
      "%s, h = %.0f um:\n  tethered: k_v = %.3f N/m, f1 = %.2f Hz, m_eff = %.5e kg (%d DOFs)\n"
      "  outline:  k_v = %.3f N/m, f1 = %.2f Hz, m_eff = %.5e kg (%d DOFs)\n"
      "  outline/tethered - 1: k_v %.2e, f1 %.2e, m_eff %.2e, k_point %.2e, tilt %.2e\n",
      name, h * 1e6, t.stiffness, t.f1, t.effective_mass, t.dof_count, p.stiffness, p.f1,
      p.effective_mass, p.dof_count, p.stiffness / t.stiffness - 1, p.f1 / t.f1 - 1,
      p.effective_mass / t.effective_mass - 1, p.stiffness_point_load / t.stiffness_point_load - 1,
      p.tilt_mode_frequency / t.tilt_mode_frequency - 1);
  EXPECT_NEAR(p.stiffness / t.stiffness, 1.0, 0.01);
  EXPECT_NEAR(p.f1 / t.f1, 1.0, 0.01);
  EXPECT_NEAR(p.effective_mass / t.effective_mass, 1.0, 0.01);
  // Same region areas (same geometry; round-off only), so the same plate and total mass.
  EXPECT_NEAR(p.plate_mass / t.plate_mass, 1.0, 1e-9);
  EXPECT_NEAR(p.total_mass / t.total_mass, 1.0, 1e-9);
  EXPECT_EQ(p.modes[0].kind, t.modes[0].kind);
  // The outline's arms are chains of straight beams: the same formula from the chains
  // recovered off the outline (line intersections: round-off only).
  EXPECT_GT(t.beam_formula_stiffness, 0.0);
  EXPECT_NEAR(p.beam_formula_stiffness / t.beam_formula_stiffness, 1.0, 1e-9);
}

}  // namespace

// The default valve: r2 0.8 mm, r1 0.5 mm, three arms of 0.25 mm radial, +90 deg
// 1.2 mm, -90 deg 0.25 mm, 0.127 mm wide.
TEST(ValvePlatePolygon, DefaultValveAsOutlineMatchesTheTetheredBuilder) {
  const double w = 0.127e-3;
  const auto tv = mm::TetheredValvePlanform::symmetric(
      kR2, kR1, 3, {{0.25e-3, w, 0.0}, {1.2e-3, w, 90.0}, {0.25e-3, w, -90.0}});
  expect_same_valve("default valve", tv, w, 40e-6);
}

// The production plate on the outline reads the arms' axes and widths off the mesh;
// on the tether it takes them from the segments. They differ only in the joints'
// miter squares (about w^2 of 0.17 mm^2 per arm), so k_v and f1 agree closely.
TEST(ValvePlatePolygon, OutlineArmsGetTheSaintVenantTorsionOfTheirSegments) {
  const double w = 0.127e-3, h = 40e-6;
  const auto tv = mm::TetheredValvePlanform::symmetric(
      kR2, kR1, 3, {{0.25e-3, w, 0.0}, {1.2e-3, w, 90.0}, {0.25e-3, w, -90.0}});
  mf::ValvePlateOptions o;
  o.model = mf::ValveStructureModel::plate;
  o.mesh.element_size = h;
  o.mode_count = 3;
  const auto t = mf::characterize_valve_plate(tv, {kE, kNu, kRho}, kT, o);
  const auto p = mf::characterize_valve_plate(union_outline(tv, w, circle_step(kR2, h)),
                                              {kE, kNu, kRho}, kT, o);
  int arm_triangles = 0;
  for (int r : p.mesh.triangle_region) arm_triangles += r >= mm::valve_regions::arm_base;
  std::printf(
      "production plate: tethered k_v %.3f N/m, outline %.3f N/m (%+.2e), f1 %+.2e; "
      "%d of %d outline arm triangles with torsion\n",
      t.stiffness, p.stiffness, p.stiffness / t.stiffness - 1, p.f1 / t.f1 - 1,
      p.torsion_corrected_triangles, arm_triangles);
  EXPECT_NEAR(p.stiffness / t.stiffness, 1.0, 0.01);
  EXPECT_NEAR(p.f1 / t.f1, 1.0, 0.01);
  EXPECT_GT(p.torsion_corrected_triangles, arm_triangles * 9 / 10);
}

// A square-symmetric cross: four straight radial arms (0.4 mm x 0.15 mm) at 0, 90,
// 180, 270 deg, which the arm-chain builder makes as well.
TEST(ValvePlatePolygon, FourRadialArmsAsOutlineMatchTheTetheredBuilder) {
  const double w = 0.15e-3;
  const auto tv = mm::TetheredValvePlanform::symmetric(kR2, kR1, 4, {{0.4e-3, w, 0.0}}, 0.0);
  expect_same_valve("four radial arms", tv, w, 40e-6);
}

// characterize_valve_plate(tethered) is meshing + characterize_valve_plate_mesh + the
// beam formula: on the same mesh the FE results are identical (same operations).
TEST(ValvePlatePolygon, MeshLevelCharacterizationIsTheTetheredOneWithoutTheBeamFormula) {
  const double w = 0.127e-3;
  const auto tv = mm::TetheredValvePlanform::symmetric(
      kR2, kR1, 3, {{0.25e-3, w, 0.0}, {1.2e-3, w, 90.0}, {0.25e-3, w, -90.0}});
  mf::ValvePlateOptions o;
  o.model = mf::ValveStructureModel::plate;
  o.mesh.element_size = 100e-6;
  o.mode_count = 3;
  const auto a = mf::characterize_valve_plate(tv, {kE, kNu, kRho}, kT, o);
  const auto b = mf::characterize_valve_plate_mesh(mm::mesh_tethered_valve(tv, o.mesh),
                                                   {kE, kNu, kRho}, kT, o, mf::arm_strips(tv));
  EXPECT_EQ(a.stiffness, b.stiffness);  // bitwise: deterministic mesh, same operations
  EXPECT_EQ(a.f1, b.f1);
  EXPECT_EQ(a.effective_mass, b.effective_mass);
  EXPECT_EQ(a.dof_count, b.dof_count);
  EXPECT_EQ(b.beam_formula_stiffness, 0.0);
  EXPECT_EQ(a.beam_formula_stiffness, mf::beam_formula_stiffness(tv, kE, kT));  // added on top
}

TEST(ValvePlatePolygon, BadInputNamesTheField) {
  const double w = 0.127e-3;
  const auto tv = mm::TetheredValvePlanform::symmetric(kR2, kR1, 3, {{0.3e-3, w, 0.0}});
  mf::ValvePlateOptions o;
  o.model = mf::ValveStructureModel::plate;
  o.mesh.element_size = 100e-6;
  mm::TriangleMesh m = mm::mesh_tethered_valve(tv, o.mesh);
  auto field_of = [](auto f) -> std::string {
    try {
      f();
    } catch (const microcomp::InputError& e) {
      return e.field();
    }
    return "<no InputError>";
  };
  mm::TriangleMesh free = m;
  for (auto& e : free.edges)
    if (e.tag >= mm::valve_edges::anchor_base) e.tag = mm::valve_edges::arm_side;
  EXPECT_EQ(field_of([&] {
              mf::characterize_valve_plate_mesh(free, {kE, kNu, kRho}, kT, o);
            }),
            "mesh.edges");
  mm::TriangleMesh no_plate = m;
  for (int& r : no_plate.triangle_region) r = mm::valve_regions::arm_base;
  EXPECT_EQ(field_of([&] {
              mf::characterize_valve_plate_mesh(no_plate, {kE, kNu, kRho}, kT, o);
            }),
            "mesh.triangle_region");
  EXPECT_EQ(field_of([&] {
              mf::characterize_valve_plate_mesh(m, {kE, kNu, kRho}, -1.0, o);
            }),
            "thickness");
  auto pv = union_outline(tv, w, circle_step(kR2, 100e-6));
  pv.anchored_edges = {999};
  EXPECT_EQ(field_of([&] {
              mf::characterize_valve_plate(pv, {kE, kNu, kRho}, kT, o);
            }),
            "valve.planform.anchored_edges[0]");
  // Material checks come before the geometry, as for the tethered valve.
  EXPECT_EQ(field_of([&] {
              mf::characterize_valve_plate(pv, {kE, kNu, 0.0}, kT, o);
            }),
            "material.density");
}
