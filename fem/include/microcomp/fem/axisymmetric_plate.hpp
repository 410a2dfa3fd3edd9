// Axisymmetric laminate plate finite elements (Kirchhoff), statics and dynamics.
//
// Same laminate, conventions and resultants as clpt.hpp. Each radial element
// carries a Hermite cubic w(r) (nodal w and w') and a quadratic (default) or
// linear Lagrange in-plane displacement u(r) at the reference plane z = 0.
// Generalised strains e = [u', u/r, -w'', -w'/r]; with the region's ABD matrix C
// and the piezo free resultants s_p = [N_p, N_p, M_p, M_p]:
//   K  = sum_e 2 pi int B^T C B r dr                              (strain energy)
//   f  = sum_e 2 pi int (B^T s_p + H^T q) r dr                    (piezo + pressure)
//   M  = sum_e 2 pi int [I0 (N^T N + H^T H) - I1 (N^T H' + H'^T N) + I2 H'^T H'] r dr
// (kinetic energy of u - z w' and w: translatory, coupling and rotary inertia).
// Gauss-Legendre quadrature, 6 points per element (exact for the polynomial
// integrands of the axis element; the 1/r terms of the others converge fast).
// The mesh has an element boundary at every region radius (meshes::make_radial_mesh).
// Axis: u(0) = 0 and w'(0) = 0 are imposed. Edge at Ro: clamped w = w' = u = 0;
// simply supported w = 0 (M_r = N_r = 0 are natural).
// K is factorised once by CHOLMOD and reused for every load and for the modes.
//
// Accuracy: the discretisation error falls as h^4 (Hermite cubic, consistent
// quadratic u; tests/fem/test_plate_fe_validation.cpp). The factorised matrix is
// K in slope-increment DOFs (the w DOF of node i replaced by w(i+1) - w(i), exact
// since w(Ro) = 0): element energies then hold no rigid translation whose rounding
// would act as a spurious elastic foundation, so round-off grows like (Ro/h)^2
// instead of the (Ro/h)^4 of nodal w. Seed disc, error against CLPT: 3e-7 at the
// default 16 elements per region, ~1e-12 at 128..256, 5e-11 at 1024, 7e-7 at 5e4
// (1e5 elements). condition_estimate() gives cond of the factorised matrix.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <complex>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "microcomp/core/modal_receptance.hpp"
#include "microcomp/fem/laminate.hpp"
#include "microcomp/fem/stroke.hpp"
#include "microcomp/meshes/radial_mesh.hpp"

namespace microcomp::fem {

struct PlateFeOptions {
  /// Default mesh: 16 uniform elements per region (FE vs CLPT 3e-7 on the seed disc;
  /// grading towards the region ends was measured to be no better for Hermite cubics).
  meshes::RadialMeshOptions mesh{16, 0.0, 1.0};
  /// Quadratic u matches the linear w'' of the Hermite cubic (consistent coupling).
  MembraneInterpolation membrane = MembraneInterpolation::quadratic;
};

/// Nodal solution of one static load case.
struct AxisymmetricStaticSolution {
  std::vector<double> r;           ///< node radii, m
  std::vector<double> w;           ///< deflection, m (+z)
  std::vector<double> slope;       ///< dw/dr, -
  std::vector<double> u;           ///< in-plane displacement at z = 0, m
  double center_deflection = 0.0;  ///< w(0), m
  double displaced_volume = 0.0;   ///< integral 2 pi r w dr, m^3 (exact for the cubic w)
};

struct ModalOptions {
  int count = 5;              ///< number of axisymmetric modes (>= 1)
  double shift_hz = 0.0;      ///< shift-invert target; 0 = lowest modes (reuses K's factor)
  double tolerance = 1e-10;   ///< Spectra relative tolerance on the Ritz values
  int max_iterations = 1000;  ///< Spectra restarts
};

/// Axisymmetric modes, mass normalised (phi^T M phi = 1), ascending frequency.
struct AxisymmetricModes {
  std::vector<double> frequency;          ///< Hz
  std::vector<double> omega_squared;      ///< (rad/s)^2
  Eigen::MatrixXd shapes;                 ///< free-DOF vectors, one column per mode
  std::vector<std::vector<double>> w;     ///< nodal w of each mode (mass normalised)
  std::vector<double> center_deflection;  ///< phi_k at w(0)
  std::vector<double> volume;             ///< displaced volume of phi_k, m^3 per unit q_k
};

struct HarmonicOptions {
  double damping_ratio = 0.02;       ///< modal damping ratio zeta of every mode, 0 <= zeta < 1
  bool residual_flexibility = true;  ///< add the static contribution of the truncated modes
  /// Static preload (e.g. a back pressure). The model is linear, so the preload only
  /// adds a constant offset to w and V; it does not change the dynamic part.
  std::optional<PlateLoad> preload;
};

/// Steady-state response to a drive load * cos(omega t):
/// w(t) = preload + Re(center_deflection[i] * exp(i omega t)), same for the volume.
struct FrequencyResponse {
  std::vector<double> frequency;                        ///< Hz
  std::vector<std::complex<double>> center_deflection;  ///< m (complex amplitude)
  std::vector<std::complex<double>> stroke_volume;      ///< m^3 (complex amplitude)
  double preload_center_deflection = 0.0;               ///< m
  double preload_stroke_volume = 0.0;                   ///< m^3
};

/// The plate's response to one drive load, per unit of it, at any frequency.
struct PlateReceptances {
  ModalReceptance center_deflection;  ///< m per unit load
  ModalReceptance stroke_volume;      ///< m^3 per unit load, along +z
};

/// The plate model of one laminate and mesh. Const member functions reuse the
/// CHOLMOD factor, whose workspace is shared: do not call them concurrently on one
/// object (use one AxisymmetricPlate per thread).
class AxisymmetricPlate {
 public:
  /// Meshes, assembles K and M, factorises K.
  /// @throws InputError on a bad laminate or mesh option; SolverError if K is not SPD.
  explicit AxisymmetricPlate(const Laminate& laminate, const PlateFeOptions& options = {});
  ~AxisymmetricPlate();
  AxisymmetricPlate(AxisymmetricPlate&&) noexcept;
  AxisymmetricPlate& operator=(AxisymmetricPlate&&) noexcept;
  AxisymmetricPlate(const AxisymmetricPlate&) = delete;
  AxisymmetricPlate& operator=(const AxisymmetricPlate&) = delete;

  const Laminate& laminate() const;
  const meshes::RadialMesh& mesh() const;
  int dof_count() const;                                 ///< free DOFs
  const Eigen::SparseMatrix<double>& stiffness() const;  ///< K, free DOFs
  const Eigen::SparseMatrix<double>& mass() const;       ///< M, free DOFs
  /// Load vector f (free DOFs) of a load case (N, N m per DOF).
  Eigen::VectorXd load_vector(const PlateLoad& load) const;
  /// w(0) and the displaced volume of a free-DOF vector.
  double center_deflection(const Eigen::VectorXd& x) const;
  double displaced_volume(const Eigen::VectorXd& x) const;

  /// Estimate of the condition number of the factorised (slope-increment,
  /// Jacobi-scaled) stiffness: power iteration for the largest eigenvalue, inverse
  /// iteration on the CHOLMOD factor for the smallest, 30 steps each.
  /// 2.2e-16 * condition_estimate() bounds the relative round-off of solve_static.
  double condition_estimate() const;

  /// K x = f for one load (reuses the factorisation).
  AxisymmetricStaticSolution solve_static(const PlateLoad& load) const;

  /// Static (low-frequency) capacitance of the drive electrodes, F: the clamped
  /// C0 (clamped_capacitance) plus the charge the plate's own static deflection
  /// under a volt carries back, f^T K^-1 f (f = load_vector of one volt). For a
  /// lone piezo layer free to expand it is eps33^T A/t; held at its edge, C0.
  double static_capacitance() const;

  /// C_P, C_E (Eq. 3-2) and center deflection per volt / per pascal, from two solves.
  StrokeCoefficients stroke_coefficients(Face pressure_face = Face::top) const;
  StrokeCoefficients stroke_coefficients(const PlateLoad& per_volt_drive,
                                         Face pressure_face = Face::top) const;

  /// Lowest axisymmetric modes of K phi = omega^2 M phi: Spectra SymGEigsShiftSolver
  /// in shift-invert mode with CHOLMOD factors of K - sigma M.
  /// @throws InputError (count, shift), SolverError if Spectra does not converge.
  AxisymmetricModes solve_modes(const ModalOptions& options = {}) const;

  /// The centre deflection and displaced volume per unit of `drive` as modal sums
  /// (the equation of harmonic_response below), to evaluate at any frequency.
  PlateReceptances receptances(const AxisymmetricModes& modes, const PlateLoad& drive,
                               const HarmonicOptions& options = {}) const;

  /// Modal superposition with modal damping:
  /// X(omega) = sum_k phi_k (phi_k^T f) / (omega_k^2 - omega^2 + 2 i zeta omega_k omega)
  ///            [+ (K^-1 f - sum_k phi_k (phi_k^T f) / omega_k^2)  residual flexibility].
  /// @param frequencies_hz  > 0 each (InputError "frequencies[i]" otherwise)
  FrequencyResponse harmonic_response(const AxisymmetricModes& modes, const PlateLoad& drive,
                                      std::span<const double> frequencies_hz,
                                      const HarmonicOptions& options = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Everything the extraction derives from one diaphragm.
struct DiaphragmOptions {
  PlateFeOptions fe;
  double drive_voltage = 10.0;  ///< V amplitude on every piezo layer (20 Vpp -> 10)
  double pressure = 0.0;        ///< static back pressure, Pa, on pressure_face
  Face pressure_face = Face::top;
  int mode_count = 5;
  double damping_ratio = 0.02;
  int frequency_points = 400;
  double f_min = 0.0;  ///< Hz; 0 = 0.2 f1
  double f_max = 0.0;  ///< Hz; 0 = 2 f1
};

struct DiaphragmCharacterization {
  int elements = 0;         ///< plate FE mesh
  int dofs = 0;             ///< free DOFs
  StrokeCoefficients fe;    ///< from the plate FE
  StrokeCoefficients clpt;  ///< closed form, same laminate
  AxisymmetricModes modes;
  /// theta_k = phi_k^T f(1 V) per mode, N/(V kg^0.5): the modal force of a unit drive.
  std::vector<double> modal_force_per_volt;
  AxisymmetricStaticSolution per_volt;    ///< static deflection under 1 V on every piezo layer
  AxisymmetricStaticSolution per_pascal;  ///< static deflection under 1 Pa on pressure_face
  /// Centre deflection and displaced volume per volt at any frequency (modal
  /// sums with damping_ratio and residual flexibility).
  PlateReceptances per_volt_receptance;
  /// F; empty when a piezo layer has no permittivity: C0 at zero strain, the
  /// free eps33^T A/t, and the bonded disc's static C0 + f^T K^-1 f.
  std::optional<double> clamped_capacitance, free_capacitance, static_capacitance;
  FrequencyResponse response;  ///< drive_voltage * cos(omega t), with the pressure as preload
  double blocking_pressure_at_drive = 0.0;  ///< Pa, FE, center deflection zero at drive_voltage
  double stroke_cancelling_pressure_at_drive = 0.0;  ///< Pa, FE, Eq. 3-2 stroke zero
  double stroke_volume_at_drive = 0.0;  ///< m^3, FE static, C_P*pressure + C_E*drive_voltage
};

/// Static (unit V, unit P), modes with their drive forces, the per-volt
/// receptances, the capacitances, and a linear frequency sweep (f_min..f_max).
DiaphragmCharacterization characterize_diaphragm(const Laminate& laminate,
                                                 const DiaphragmOptions& options = {});

}  // namespace microcomp::fem
