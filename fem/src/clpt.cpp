#include "microcomp/fem/clpt.hpp"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

#include "microcomp/core/errors.hpp"

namespace microcomp::fem {
namespace {

using Vec5 = std::array<double, 5>;  // coefficients of (a, b, c, d, e)

// Linear functional "value = coef . (a,b,c,d,e) + constant" of one field at r.
struct Functional {
  Vec5 coef{};
  double constant = 0.0;
};

Functional combine(double s1, const Functional& f1, double s2, const Functional& f2) {
  Functional out;
  for (int i = 0; i < 5; ++i) out.coef[i] = s1 * f1.coef[i] + s2 * f2.coef[i];
  out.constant = s1 * f1.constant + s2 * f2.constant;
  return out;
}

// Fields of region R at radius r > 0 (or r = 0 in the axis region, where b = e = 0).
struct Fields {
  Functional w, phi, dphi, u, du, u_over_r, Nr, Mr, Nt, Mt;
};

Fields fields(const LaminateRegion& R, const PiezoResultants& p, double q, double r) {
  const double Ds = R.reduced_bending_stiffness();
  const double beta = R.B11 / (R.A11 * Ds);
  const bool axis = r == 0.0;
  const double lnr = axis ? 0.0 : std::log(r);
  const double inv = axis ? 0.0 : 1.0 / r, inv2 = inv * inv;
  Fields f;
  f.w = {{r * r, lnr, 1, 0, 0}, q * r * r * r * r / (64 * Ds)};
  f.phi = {{2 * r, inv, 0, 0, 0}, q * r * r * r / (16 * Ds)};
  f.dphi = {{2, -inv2, 0, 0, 0}, 3 * q * r * r / (16 * Ds)};
  f.u = {{0, 0, 0, r, inv}, beta * q * r * r * r / 16};
  f.du = {{0, 0, 0, 1, -inv2}, 3 * beta * q * r * r / 16};
  f.u_over_r = {{0, 0, 0, 1, inv2}, beta * q * r * r / 16};
  // phi / r: at the axis phi/r -> 2a (+ q r^2/(16 D*) -> 0).
  Functional phi_r = axis ? Functional{{2, 0, 0, 0, 0}, 0.0}
                          : Functional{{2, inv2, 0, 0, 0}, q * r * r / (16 * Ds)};
  auto resultant = [&](double a_du, double a_ur, double b_dphi, double b_phir, double piezo) {
    Functional out = combine(a_du, f.du, a_ur, f.u_over_r);
    out = combine(1.0, out, -b_dphi, f.dphi);
    out = combine(1.0, out, -b_phir, phi_r);
    out.constant -= piezo;
    return out;
  };
  f.Nr = resultant(R.A11, R.A12, R.B11, R.B12, p.N);
  f.Nt = resultant(R.A12, R.A11, R.B12, R.B11, p.N);
  f.Mr = resultant(R.B11, R.B12, R.D11, R.D12, p.M);
  f.Mt = resultant(R.B12, R.B11, R.D12, R.D11, p.M);
  return f;
}

double eval(const Functional& f, const ClptRegion& g) {
  return f.coef[0] * g.a + f.coef[1] * g.b + f.coef[2] * g.c + f.coef[3] * g.d + f.coef[4] * g.e +
         f.constant;
}

}  // namespace

ClptSolution::ClptSolution(std::vector<ClptRegion> regions, double relative_residual)
    : regions_(std::move(regions)), relative_residual_(relative_residual) {}

const ClptRegion& ClptSolution::region_at(double r) const {
  for (const ClptRegion& g : regions_) {
    if (r <= g.stiffness.r_outer) return g;
  }
  return regions_.back();
}

double ClptSolution::deflection(double r) const {
  const ClptRegion& g = region_at(r);
  return eval(fields(g.stiffness, g.piezo, g.q, r).w, g);
}

double ClptSolution::slope(double r) const {
  const ClptRegion& g = region_at(r);
  return eval(fields(g.stiffness, g.piezo, g.q, r).phi, g);
}

double ClptSolution::radial_displacement(double r) const {
  const ClptRegion& g = region_at(r);
  return eval(fields(g.stiffness, g.piezo, g.q, r).u, g);
}

PlateResultants ClptSolution::resultants(double r) const {
  const ClptRegion& g = region_at(r);
  const double rr = r > 0.0 ? r : 1e-9 * regions_.back().stiffness.r_outer;
  const Fields f = fields(g.stiffness, g.piezo, g.q, rr);
  return {eval(f.Nr, g), eval(f.Nt, g), eval(f.Mr, g), eval(f.Mt, g)};
}

double ClptSolution::displaced_volume() const {
  double v = 0.0;
  for (const ClptRegion& g : regions_) {
    const double r1 = g.stiffness.r_inner, r2 = g.stiffness.r_outer;
    const double Ds = g.stiffness.reduced_bending_stiffness();
    auto p2 = [](double x) { return x * x; };
    auto p4 = [](double x) { return x * x * x * x; };
    auto p6 = [](double x) { return x * x * x * x * x * x; };
    // integral of r ln r dr = r^2 (ln r - 1/2) / 2; its limit at r = 0 is 0.
    auto rlnr = [](double x) { return x > 0.0 ? x * x * (std::log(x) - 0.5) / 2.0 : 0.0; };
    v += g.q * (p6(r2) - p6(r1)) / (384.0 * Ds) + g.a * (p4(r2) - p4(r1)) / 4.0 +
         g.b * (rlnr(r2) - rlnr(r1)) + g.c * (p2(r2) - p2(r1)) / 2.0;
  }
  return 2.0 * std::numbers::pi * v;
}

ClptSolution solve_clpt(const Laminate& laminate, const PlateLoad& load) {
  std::vector<LaminateRegion> regs = laminate_regions(laminate);  // validates the laminate
  validate(laminate, load);
  const int n = static_cast<int>(regs.size());
  const double q = transverse_load(load);
  std::vector<PiezoResultants> piezo(n);
  for (int j = 0; j < n; ++j) piezo[j] = piezo_resultants(laminate, regs[j], load);

  // Unknown index of constant k (0..4 = a,b,c,d,e) of region j; -1 where it is 0.
  auto unknown = [](int j, int k) -> int {
    if (j == 0) return k == 0 ? 0 : k == 2 ? 1 : k == 3 ? 2 : -1;
    return 3 + 5 * (j - 1) + k;
  };
  const int m = 5 * n - 2;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, m);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(m);
  int row = 0;
  // Adds "s * f(region j)" to the current row.
  auto add = [&](int j, double s, const Functional& f) {
    for (int k = 0; k < 5; ++k) {
      const int col = unknown(j, k);
      if (col >= 0) A(row, col) += s * f.coef[k];
    }
    rhs(row) -= s * f.constant;
  };
  // Continuity of w, w', u, N_r, M_r at each interior boundary.
  for (int j = 0; j + 1 < n; ++j) {
    const double r = regs[j].r_outer;
    const Fields fl = fields(regs[j], piezo[j], q, r);
    const Fields fr = fields(regs[j + 1], piezo[j + 1], q, r);
    for (auto member : {&Fields::w, &Fields::phi, &Fields::u, &Fields::Nr, &Fields::Mr}) {
      add(j, 1.0, fl.*member);
      add(j + 1, -1.0, fr.*member);
      ++row;
    }
  }
  // Edge conditions at Ro.
  {
    const Fields fe = fields(regs[n - 1], piezo[n - 1], q, laminate.outer_radius);
    if (laminate.edge == EdgeCondition::elastic) {
      // w = 0, u = 0, M_r - k_theta w' = 0 (the spring's moment balances the plate's)
      for (auto member : {&Fields::w, &Fields::u}) {
        add(n - 1, 1.0, fe.*member);
        ++row;
      }
      add(n - 1, 1.0, fe.Mr);
      add(n - 1, -laminate.edge_rotational_stiffness, fe.phi);
      ++row;
    } else {
      std::array<Functional Fields::*, 3> edge_rows =
          laminate.edge == EdgeCondition::clamped
              ? std::array<Functional Fields::*, 3>{&Fields::w, &Fields::phi, &Fields::u}
              : std::array<Functional Fields::*, 3>{&Fields::w, &Fields::Mr, &Fields::Nr};
      for (auto member : edge_rows) {
        add(n - 1, 1.0, fe.*member);
        ++row;
      }
    }
  }

  // Equilibrate: columns to unit max norm, then rows; full-pivot LU.
  Eigen::VectorXd cs(m), rs(m);
  for (int c = 0; c < m; ++c) {
    const double s = A.col(c).cwiseAbs().maxCoeff();
    cs(c) = s > 0.0 ? 1.0 / s : 1.0;
  }
  A = A * cs.asDiagonal();
  for (int r = 0; r < m; ++r) {
    const double s = A.row(r).cwiseAbs().maxCoeff();
    rs(r) = s > 0.0 ? 1.0 / s : 1.0;
  }
  A = rs.asDiagonal() * A;
  rhs = rs.asDiagonal() * rhs;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
  if (!lu.isInvertible()) {
    std::ostringstream s;
    s << n << " regions, rank " << lu.rank() << " of " << m;
    throw SolverError("CLPT constant system is singular", s.str());
  }
  const Eigen::VectorXd y = lu.solve(rhs);
  const double bnorm = rhs.norm();
  const double residual = bnorm > 0.0 ? (A * y - rhs).norm() / bnorm : (A * y).norm();
  const Eigen::VectorXd x = cs.asDiagonal() * y;

  std::vector<ClptRegion> out(n);
  for (int j = 0; j < n; ++j) {
    ClptRegion& g = out[j];
    g.stiffness = regs[j];
    g.piezo = piezo[j];
    g.q = q;
    double* dst[5] = {&g.a, &g.b, &g.c, &g.d, &g.e};
    for (int k = 0; k < 5; ++k) {
      const int col = unknown(j, k);
      *dst[k] = col >= 0 ? x(col) : 0.0;
    }
  }
  return ClptSolution(std::move(out), residual);
}

StrokeCoefficients clpt_stroke_coefficients(const Laminate& laminate, Face pressure_face) {
  return clpt_stroke_coefficients(laminate, voltage_load(laminate, 1.0), pressure_face);
}

StrokeCoefficients clpt_stroke_coefficients(const Laminate& laminate,
                                            const PlateLoad& per_volt_drive, Face pressure_face) {
  PlateLoad drive = per_volt_drive;
  drive.pressure = 0.0;
  const ClptSolution sv = solve_clpt(laminate, drive);
  const ClptSolution sp = solve_clpt(laminate, pressure_load(1.0, pressure_face));
  StrokeCoefficients c;
  c.pressure_face = pressure_face;
  c.center_deflection_per_volt = sv.center_deflection();
  c.stroke_volume_per_volt = sv.displaced_volume();
  c.center_deflection_per_pascal = sp.center_deflection();
  c.stroke_volume_per_pascal = sp.displaced_volume();
  return c;
}

}  // namespace microcomp::fem
