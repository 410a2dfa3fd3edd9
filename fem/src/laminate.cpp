#include "microcomp/fem/laminate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"

namespace microcomp::fem {
namespace {

std::string layer_field(std::size_t k, const char* what) {
  return "laminate.layers[" + std::to_string(k) + "]." + what;
}

/// Sum of a per-layer capacitance over the piezo layers.
double sum_over_piezo_layers(const Laminate& lam, double (*per_layer)(const Laminate&, int)) {
  double c = 0.0;
  for (std::size_t k = 0; k < lam.layers.size(); ++k)
    if (lam.layers[k].piezoelectric) c += per_layer(lam, static_cast<int>(k));
  return c;
}
}  // namespace

std::vector<double> layer_bottoms(const Laminate& lam) {
  std::vector<double> z(lam.layers.size(), 0.0);
  for (std::size_t k = 0; k < lam.layers.size(); ++k) {
    const AnnularLayer& L = lam.layers[k];
    z[k] = L.z_bottom ? *L.z_bottom : (k == 0 ? 0.0 : z[k - 1] + lam.layers[k - 1].thickness);
  }
  return z;
}

void validate(const Laminate& lam) {
  MICROCOMP_REQUIRE(std::isfinite(lam.outer_radius) && lam.outer_radius > 0.0,
                    "laminate.outer_radius",
                    "must be > 0 m, got " + format_number(lam.outer_radius));
  if (lam.edge == EdgeCondition::elastic)
    MICROCOMP_REQUIRE(
        std::isfinite(lam.edge_rotational_stiffness) && lam.edge_rotational_stiffness > 0.0,
        "laminate.edge_rotational_stiffness",
        "must be > 0 N m/rad per m for an elastic edge, got " +
            format_number(lam.edge_rotational_stiffness));
  MICROCOMP_REQUIRE(!lam.layers.empty(), "laminate.layers", "need at least one layer");
  for (std::size_t k = 0; k < lam.layers.size(); ++k) {
    const AnnularLayer& L = lam.layers[k];
    MICROCOMP_REQUIRE(std::isfinite(L.youngs_modulus) && L.youngs_modulus > 0.0,
                      layer_field(k, "youngs_modulus"),
                      "must be > 0 Pa, got " + format_number(L.youngs_modulus));
    MICROCOMP_REQUIRE(
        std::isfinite(L.poisson_ratio) && L.poisson_ratio > -1.0 && L.poisson_ratio < 0.5,
        layer_field(k, "poisson_ratio"),
        "must satisfy -1 < nu < 0.5, got " + format_number(L.poisson_ratio));
    MICROCOMP_REQUIRE(std::isfinite(L.density) && L.density >= 0.0, layer_field(k, "density"),
                      "must be >= 0 kg/m^3, got " + format_number(L.density));
    MICROCOMP_REQUIRE(std::isfinite(L.thickness) && L.thickness > 0.0, layer_field(k, "thickness"),
                      "must be > 0 m, got " + format_number(L.thickness));
    MICROCOMP_REQUIRE(std::isfinite(L.r_inner) && L.r_inner >= 0.0, layer_field(k, "r_inner"),
                      "must be >= 0 m, got " + format_number(L.r_inner));
    MICROCOMP_REQUIRE(std::isfinite(L.r_outer) && L.r_outer > L.r_inner, layer_field(k, "r_inner"),
                      "inner radius " + format_number(L.r_inner) +
                          " m must be below the outer radius " + format_number(L.r_outer) + " m");
    MICROCOMP_REQUIRE(L.r_outer <= lam.outer_radius * (1.0 + 1e-12), layer_field(k, "r_outer"),
                      "layer radius " + format_number(L.r_outer) +
                          " m exceeds the plate edge Ro = " + format_number(lam.outer_radius) +
                          " m");
    if (L.piezoelectric) {
      MICROCOMP_REQUIRE(L.d31.has_value(), layer_field(k, "d31"),
                        "piezoelectric layer needs d31 (m/V)");
      MICROCOMP_REQUIRE(std::isfinite(*L.d31), layer_field(k, "d31"), "must be finite");
    } else {
      MICROCOMP_REQUIRE(!L.d31.has_value(), layer_field(k, "d31"),
                        "d31 given on a layer not marked piezoelectric");
    }
    if (L.permittivity) {
      MICROCOMP_REQUIRE(std::isfinite(*L.permittivity) && *L.permittivity > 0.0,
                        layer_field(k, "permittivity"), "must be > 0 F/m");
    }
    if (L.z_bottom) {
      MICROCOMP_REQUIRE(std::isfinite(*L.z_bottom), layer_field(k, "z_bottom"), "must be finite");
    }
  }
  // No two layers may fill the same volume.
  const std::vector<double> z = layer_bottoms(lam);
  for (std::size_t j = 1; j < lam.layers.size(); ++j) {
    const AnnularLayer& B = lam.layers[j];
    for (std::size_t i = 0; i < j; ++i) {
      const AnnularLayer& A = lam.layers[i];
      const double tol_r = 1e-12 * lam.outer_radius;
      const double tol_z = 1e-9 * std::min(A.thickness, B.thickness);
      const bool r_overlap = A.r_inner < B.r_outer - tol_r && B.r_inner < A.r_outer - tol_r;
      const bool z_overlap = z[i] < z[j] + B.thickness - tol_z && z[j] < z[i] + A.thickness - tol_z;
      MICROCOMP_REQUIRE(
          !(r_overlap && z_overlap), layer_field(j, "z_bottom"),
          "layer '" + B.name + "' overlaps layer " + std::to_string(i) + " ('" + A.name + "')");
    }
  }
}

void validate(const Laminate& lam, const PlateLoad& load) {
  MICROCOMP_REQUIRE(load.layer_voltage.empty() || load.layer_voltage.size() == lam.layers.size(),
                    "load.layer_voltage",
                    "needs one entry per layer (" + std::to_string(lam.layers.size()) +
                        ") or none, got " + std::to_string(load.layer_voltage.size()));
  for (std::size_t k = 0; k < load.layer_voltage.size(); ++k) {
    const std::string f = "load.layer_voltage[" + std::to_string(k) + "]";
    MICROCOMP_REQUIRE(std::isfinite(load.layer_voltage[k]), f, "must be finite");
    MICROCOMP_REQUIRE(load.layer_voltage[k] == 0.0 || lam.layers[k].piezoelectric, f,
                      "voltage " + format_number(load.layer_voltage[k]) + " V on passive layer '" +
                          lam.layers[k].name + "'");
  }
  MICROCOMP_REQUIRE(std::isfinite(load.pressure), "load.pressure", "must be finite");
}

std::vector<double> region_breakpoints(const Laminate& lam) {
  std::vector<double> b{0.0, lam.outer_radius};
  for (const AnnularLayer& L : lam.layers) {
    b.push_back(L.r_inner);
    b.push_back(std::min(L.r_outer, lam.outer_radius));
  }
  std::sort(b.begin(), b.end());
  // Merge radii closer than 1e-12 Ro: they are the same edge written twice.
  const double tol = 1e-12 * lam.outer_radius;
  std::vector<double> out;
  for (double r : b) {
    if (out.empty() || r - out.back() > tol) out.push_back(r);
  }
  out.front() = 0.0;
  out.back() = lam.outer_radius;
  return out;
}

std::vector<LaminateRegion> laminate_regions(const Laminate& lam) {
  validate(lam);
  const std::vector<double> b = region_breakpoints(lam);
  const std::vector<double> zb = layer_bottoms(lam);
  std::vector<LaminateRegion> regions;
  for (std::size_t j = 0; j + 1 < b.size(); ++j) {
    LaminateRegion R;
    R.r_inner = b[j];
    R.r_outer = b[j + 1];
    const double mid = 0.5 * (R.r_inner + R.r_outer);
    for (std::size_t k = 0; k < lam.layers.size(); ++k) {
      const AnnularLayer& L = lam.layers[k];
      if (!(L.r_inner < mid && mid < L.r_outer)) continue;
      const double q11 = L.youngs_modulus / (1.0 - L.poisson_ratio * L.poisson_ratio);
      const double q12 = L.poisson_ratio * q11;
      const double z0 = zb[k], z1 = zb[k] + L.thickness;
      const double d1 = z1 - z0, d2 = (z1 * z1 - z0 * z0) / 2.0,
                   d3 = (z1 * z1 * z1 - z0 * z0 * z0) / 3.0;
      R.A11 += q11 * d1;
      R.A12 += q12 * d1;
      R.B11 += q11 * d2;
      R.B12 += q12 * d2;
      R.D11 += q11 * d3;
      R.D12 += q12 * d3;
      R.I0 += L.density * d1;
      R.I1 += L.density * d2;
      R.I2 += L.density * d3;
      R.layers.push_back(static_cast<int>(k));
    }
    MICROCOMP_REQUIRE(!R.layers.empty(), "laminate.layers",
                      "no layer covers " + format_number(R.r_inner) + " m < r < " +
                          format_number(R.r_outer) + " m");
    regions.push_back(std::move(R));
  }
  return regions;
}

PiezoResultants piezo_resultants(const Laminate& lam, const LaminateRegion& region,
                                 const PlateLoad& load) {
  PiezoResultants p;
  if (load.layer_voltage.empty()) return p;
  const std::vector<double> zb = layer_bottoms(lam);
  for (int k : region.layers) {
    const AnnularLayer& L = lam.layers[k];
    const double V = load.layer_voltage[k];
    if (!L.piezoelectric || V == 0.0) continue;
    const double lambda = *L.d31 * V / L.thickness;                        // free in-plane strain
    const double e = L.youngs_modulus / (1.0 - L.poisson_ratio) * lambda;  // (Q11+Q12) Lambda
    const double z0 = zb[k], z1 = zb[k] + L.thickness;
    p.N += e * (z1 - z0);
    p.M += e * (z1 * z1 - z0 * z0) / 2.0;
  }
  return p;
}

double transverse_load(const PlateLoad& load) {
  return load.pressure_face == Face::top ? -load.pressure : load.pressure;
}

PlateLoad voltage_load(const Laminate& lam, double volts) {
  PlateLoad load;
  load.layer_voltage.assign(lam.layers.size(), 0.0);
  for (std::size_t k = 0; k < lam.layers.size(); ++k) {
    if (lam.layers[k].piezoelectric) load.layer_voltage[k] = volts;
  }
  return load;
}

PlateLoad pressure_load(double pressure, Face face) {
  PlateLoad load;
  load.pressure = pressure;
  load.pressure_face = face;
  return load;
}

double piezo_free_capacitance(const Laminate& lam, int layer) {
  validate(lam);
  MICROCOMP_REQUIRE(layer >= 0 && layer < static_cast<int>(lam.layers.size()), "layer",
                    "index " + std::to_string(layer) + " out of range");
  const AnnularLayer& L = lam.layers[layer];
  MICROCOMP_REQUIRE(L.piezoelectric, layer_field(layer, "piezoelectric"), "not a piezo layer");
  MICROCOMP_REQUIRE(L.permittivity.has_value(), layer_field(layer, "permittivity"),
                    "needed for the capacitance");
  const double area = std::numbers::pi * (L.r_outer * L.r_outer - L.r_inner * L.r_inner);
  return *L.permittivity * area / L.thickness;
}

double piezo_clamped_capacitance(const Laminate& lam, int layer) {
  const double free = piezo_free_capacitance(lam, layer);
  const AnnularLayer& L = lam.layers[layer];
  const double d31 = *L.d31;
  // e31 d31 with e31 = d31 E / (1 - nu): the permittivity lost to the blocked strain
  const double blocked = 2.0 * d31 * d31 * L.youngs_modulus / (1.0 - L.poisson_ratio);
  MICROCOMP_REQUIRE(blocked < *L.permittivity, layer_field(layer, "permittivity"),
                    "eps33^T must exceed 2 d31^2 E / (1 - nu) (planar coupling k_p < 1)");
  return free * (1.0 - blocked / *L.permittivity);
}

double free_capacitance(const Laminate& lam) {
  return sum_over_piezo_layers(lam, piezo_free_capacitance);
}

double clamped_capacitance(const Laminate& lam) {
  return sum_over_piezo_layers(lam, piezo_clamped_capacitance);
}

Laminate seed_piezo_disc() {
  constexpr double eps0 = 8.8541878128e-12;  // F/m
  Laminate lam;
  lam.outer_radius = 10e-3;
  lam.edge = EdgeCondition::clamped;
  AnnularLayer brass;
  brass.name = "brass";
  brass.youngs_modulus = 110e9;
  brass.poisson_ratio = 0.27;
  brass.density = 8500.0;
  brass.thickness = 0.21e-3;
  brass.r_outer = 10e-3;
  AnnularLayer pzt;
  pzt.name = "PZT-5A";
  pzt.youngs_modulus = 63e9;
  pzt.poisson_ratio = 0.3;
  pzt.density = 7750.0;
  pzt.thickness = 0.21e-3;
  pzt.r_outer = 7.5e-3;
  pzt.piezoelectric = true;
  pzt.d31 = 175e-12;
  pzt.permittivity = 1700.0 * eps0;
  lam.layers = {brass, pzt};
  return lam;
}

}  // namespace microcomp::fem
