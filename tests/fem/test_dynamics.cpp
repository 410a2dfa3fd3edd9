// Plate FE dynamics: modes against Bessel frequency equations, orthonormality,
// harmonic response against a direct frequency-domain solve, preload, bad input, the
// characterization bundle.
#include <gtest/gtest.h>

#include <Eigen/SparseLU>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <vector>

#include "microcomp/core/errors.hpp"
#include "microcomp/fem/axisymmetric_plate.hpp"
#include "microcomp/fem/clpt.hpp"
#include "plate_references.hpp"

namespace mf = microcomp::fem;
using mf::testing::HomogeneousPlate;

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

// lambda^2 = 2 pi f a^2 sqrt(rho t / D)  (Eq. 3-3 with alpha = lambda^2)
double lambda2(const HomogeneousPlate& p, double f_hz) {
  return kTwoPi * f_hz * p.a * p.a * std::sqrt(p.rho * p.t / p.D());
}

// Direct solve of (K (1 + i eta) - omega^2 M) x = f: structural damping with loss
// factor eta = 2 zeta omega / omega_1 gives mode 1 exactly the modal damping zeta.
std::complex<double> direct_center_deflection(const mf::AxisymmetricPlate& fe,
                                              const Eigen::VectorXd& f, double omega,
                                              std::complex<double> k_factor) {
  using CSp = Eigen::SparseMatrix<std::complex<double>>;
  const CSp A = fe.stiffness().cast<std::complex<double>>() * k_factor -
                fe.mass().cast<std::complex<double>>() * std::complex<double>(omega * omega);
  Eigen::SparseLU<CSp> lu(A);
  const Eigen::VectorXcd x = lu.solve(f.cast<std::complex<double>>());
  // w(0): the free DOF where a unit static "probe" e_i gives center_deflection 1.
  Eigen::VectorXd probe = Eigen::VectorXd::Zero(fe.dof_count());
  for (int i = 0; i < fe.dof_count(); ++i) {
    probe(i) = 1.0;
    if (fe.center_deflection(probe) == 1.0) return x(i);
    probe(i) = 0.0;
  }
  return {};
}

}  // namespace

TEST(FemDynamics, ClampedPlateModesMatchBesselRoots) {
  const HomogeneousPlate p;
  const auto m = mf::AxisymmetricPlate(p.laminate(mf::EdgeCondition::clamped)).solve_modes();
  ASSERT_EQ(m.frequency.size(), 5u);
  // 0.1% against (10.2158/a^2) sqrt(D/(rho t)), well above the FE's rotary inertia
  // (t/a = 0.01 lowers f1 by ~3e-5), which the classical formula omits.
  EXPECT_NEAR(lambda2(p, m.frequency[0]) / 10.2158, 1.0, 1e-3);
  EXPECT_NEAR(lambda2(p, m.frequency[0]) / mf::testing::clamped_lambda2(2.5, 3.5), 1.0, 1e-3);
  // Second axisymmetric mode (root near 6.306): same bar.
  EXPECT_NEAR(lambda2(p, m.frequency[1]) / mf::testing::clamped_lambda2(5.5, 6.7), 1.0, 1e-3);
}

TEST(FemDynamics, SimplySupportedFirstModeMatchesBesselRoot) {
  const HomogeneousPlate p;
  const auto m =
      mf::AxisymmetricPlate(p.laminate(mf::EdgeCondition::simply_supported)).solve_modes();
  const double ref = mf::testing::simply_supported_lambda2(p.nu, 1.5, 2.8);  // 4.935 at nu = 0.3
  EXPECT_NEAR(lambda2(p, m.frequency[0]) / ref, 1.0, 1e-3);                  // same bar as clamped
}

TEST(FemDynamics, ModesAreMassOrthonormalAndSatisfyTheEigenproblem) {
  const mf::AxisymmetricPlate fe(mf::seed_piezo_disc());
  const auto m = fe.solve_modes();
  const Eigen::MatrixXd& X = m.shapes;
  const Eigen::MatrixXd MtM = X.transpose() * (fe.mass() * X);
  const Eigen::MatrixXd KtK = X.transpose() * (fe.stiffness() * X);
  // Spectra tolerance 1e-10 on Ritz values; orthogonality holds to ~1e-9.
  EXPECT_LT((MtM - Eigen::MatrixXd::Identity(5, 5)).norm(), 1e-8);
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(KtK(k, k) / m.omega_squared[k], 1.0, 1e-9);
    const Eigen::VectorXd r =
        fe.stiffness() * X.col(k) - m.omega_squared[k] * (fe.mass() * X.col(k));
    EXPECT_LT(r.norm(), 1e-7 * (fe.stiffness() * X.col(k)).norm());
  }
  for (int k = 1; k < 5; ++k) EXPECT_GT(m.frequency[k], m.frequency[k - 1]);
}

TEST(FemDynamics, ShiftedSolveFindsInteriorModes) {
  // Shift between modes 2 and 3: the LDL^T factor of the indefinite K - sigma M.
  const mf::AxisymmetricPlate fe(mf::seed_piezo_disc());
  const auto low = fe.solve_modes();
  mf::ModalOptions o;
  o.count = 2;
  o.shift_hz = 0.5 * (low.frequency[1] + low.frequency[2]);
  const auto mid = fe.solve_modes(o);
  // Same eigenpairs from two factorizations: agree to the Ritz tolerance.
  EXPECT_NEAR(mid.frequency[0] / low.frequency[1], 1.0, 1e-8);
  EXPECT_NEAR(mid.frequency[1] / low.frequency[2], 1.0, 1e-8);
}

TEST(FemDynamics, HarmonicResponseMatchesDirectSolve) {
  const mf::Laminate lam = mf::seed_piezo_disc();
  const mf::AxisymmetricPlate fe(lam);
  const auto modes = fe.solve_modes();
  const mf::PlateLoad drive = mf::voltage_load(lam, 10.0);
  const Eigen::VectorXd f = fe.load_vector(drive);
  const double f1 = modes.frequency[0], w1 = kTwoPi * f1;
  // Undamped, below and between modes 1 and 2: 5 modes + residual flexibility leave
  // only the inertia of modes 6.. (~(f/f6)^2 of their tiny share).
  for (double fr : {0.5 * f1, 1.3 * f1, 2.5 * f1}) {
    mf::HarmonicOptions o;
    o.damping_ratio = 0.0;
    const std::vector<double> fs{fr};
    const auto h = fe.harmonic_response(modes, drive, fs, o);
    const auto d = direct_center_deflection(fe, f, kTwoPi * fr, 1.0);
    EXPECT_NEAR(h.center_deflection[0].real() / d.real(), 1.0, 1e-4) << fr << " Hz";
  }
  // Damped at resonance, zeta = 0.02: the direct solve with loss factor 2 zeta (mode 1
  // gets zeta exactly; the others differ but are far off resonance).
  mf::HarmonicOptions o;
  o.damping_ratio = 0.02;
  const std::vector<double> fs{f1};
  const auto h = fe.harmonic_response(modes, drive, fs, o);
  const auto d = direct_center_deflection(fe, f, w1, std::complex<double>(1.0, 2 * 0.02));
  EXPECT_NEAR(std::abs(h.center_deflection[0]) / std::abs(d), 1.0, 1e-3);  // other modes' damping
  // Near-zero frequency: the static deflection (residual flexibility makes it exact).
  const std::vector<double> low{1e-3 * f1};
  const auto hs = fe.harmonic_response(modes, drive, low, o);
  EXPECT_NEAR(hs.center_deflection[0].real() / fe.solve_static(drive).center_deflection, 1.0,
              1e-5);  // (f/f1)^2 = 1e-6 dynamic amplification
}

TEST(FemDynamics, PressurePreloadOnlySuperposes) {
  const mf::Laminate lam = mf::seed_piezo_disc();
  const mf::AxisymmetricPlate fe(lam);
  const auto modes = fe.solve_modes();
  const std::vector<double> fs{1000.0, 4000.0};
  mf::HarmonicOptions plain, pre;
  pre.preload = mf::pressure_load(5e3, mf::Face::top);
  const auto a = fe.harmonic_response(modes, mf::voltage_load(lam, 10.0), fs, plain);
  const auto b = fe.harmonic_response(modes, mf::voltage_load(lam, 10.0), fs, pre);
  const auto st = fe.solve_static(*pre.preload);
  EXPECT_DOUBLE_EQ(b.preload_center_deflection, st.center_deflection);  // same solve
  EXPECT_DOUBLE_EQ(b.preload_stroke_volume, st.displaced_volume);
  for (std::size_t i = 0; i < fs.size(); ++i) {
    EXPECT_EQ(a.center_deflection[i], b.center_deflection[i]);  // linear: untouched
  }
}

TEST(FemDynamics, BadSweepInputThrows) {
  const mf::Laminate lam = mf::seed_piezo_disc();
  const mf::AxisymmetricPlate fe(lam);
  const auto modes = fe.solve_modes();
  const std::vector<double> fs{1000.0, 0.0};
  try {
    fe.harmonic_response(modes, mf::voltage_load(lam, 1.0), fs);
    FAIL() << "f = 0 accepted";
  } catch (const microcomp::InputError& e) {
    EXPECT_EQ(e.field(), "frequencies[1]");
  }
  const std::vector<double> neg{-5.0};
  EXPECT_THROW(fe.harmonic_response(modes, mf::voltage_load(lam, 1.0), neg), microcomp::InputError);
  mf::HarmonicOptions o;
  o.damping_ratio = 1.5;
  const std::vector<double> ok{1000.0};
  EXPECT_THROW(fe.harmonic_response(modes, mf::voltage_load(lam, 1.0), ok, o),
               microcomp::InputError);
}

TEST(FemDynamics, CharacterizationIsConsistent) {
  const mf::Laminate lam = mf::seed_piezo_disc();
  mf::DiaphragmOptions o;
  o.drive_voltage = 10.0;
  o.pressure = 2e3;
  const auto c = mf::characterize_diaphragm(lam, o);
  ASSERT_EQ(c.response.frequency.size(), 400u);
  ASSERT_EQ(c.modes.frequency.size(), 5u);
  EXPECT_NEAR(c.stroke_volume_at_drive,
              c.fe.stroke_volume_per_volt * 10.0 + c.fe.stroke_volume_per_pascal * 2e3,
              1e-15 * std::abs(c.stroke_volume_at_drive));  // Eq. 3-2, same numbers
  // Peak of |w| within one sweep step of f1 (zeta = 0.02 shifts it by zeta^2).
  std::size_t ipk = 0;
  for (std::size_t i = 0; i < c.response.frequency.size(); ++i) {
    if (std::abs(c.response.center_deflection[i]) > std::abs(c.response.center_deflection[ipk])) {
      ipk = i;
    }
  }
  const double step = c.response.frequency[1] - c.response.frequency[0];
  EXPECT_NEAR(c.response.frequency[ipk], c.modes.frequency[0], step);
  EXPECT_NEAR(c.response.preload_center_deflection, c.fe.center_deflection_per_pascal * 2e3,
              1e-12 * std::abs(c.response.preload_center_deflection));
}
