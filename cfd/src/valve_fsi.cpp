// Valve plate - gas film coupling: quasi-steady fixed point and modal transient
// (see valve_fsi.hpp for the equations).
#include "microcomp/cfd/valve_fsi.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "microcomp/cfd/reynolds_2d.hpp"
#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"

namespace microcomp::cfd {

namespace {

using std::numbers::pi;

bool has_boundary_tag(const meshes::TriangleMesh& m, int tag) {
  for (const auto& e : m.edges)
    if (e.boundary && e.tag == tag) return true;
  return false;
}

std::vector<meshes::Point2> circle(double r, int n) {
  std::vector<meshes::Point2> v(n);
  for (int k = 0; k < n; ++k) v[k] = {r * std::cos(2 * pi * k / n), r * std::sin(2 * pi * k / n)};
  return v;
}

// The film operator with the film's pressure boundaries: {inlet, outlet} or {outlet}.
PlanformReynoldsOperator make_operator(const ValveFilm& film, const physics::Gas& gas) {
  std::vector<int> tags;
  if (film.inlet_tag) tags.push_back(*film.inlet_tag);
  tags.push_back(film.outlet_tag);
  return PlanformReynoldsOperator(film.mesh, tags, gas);
}

std::vector<double> boundary_pressures(const ValveFilm& film, double inlet_pressure) {
  if (film.inlet_tag) return {inlet_pressure, 0.0};
  return {0.0};
}

double inflow(const ValveFilm& film, const PlanformReynoldsSolution& s) {
  return film.inlet_tag ? s.boundary_inflow.front() : 0.0;
}

double norm2(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s);
}

// Least-squares plane w ~ a + b x + c y with weights wt: returns (b, c).
std::pair<double, double> plane_slopes(const meshes::TriangleMesh& m, const std::vector<double>& w,
                                       const std::vector<double>& wt) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (int i = 0; i < m.vertex_count(); ++i) {
    const Eigen::Vector3d phi(1.0, m.vertices[i].x, m.vertices[i].y);
    A += wt[i] * phi * phi.transpose();
    b += wt[i] * w[i] * phi;
  }
  const Eigen::Vector3d c = A.ldlt().solve(b);
  return {c[1], c[2]};
}

}  // namespace

// ---------------------------------------------------------------------------
// Film
// ---------------------------------------------------------------------------

void ValveFilm::validate() const {
  MICROCOMP_REQUIRE(mesh.triangle_count() > 0, "valve_film.mesh", "is empty");
  MICROCOMP_REQUIRE(has_boundary_tag(mesh, outlet_tag), "valve_film.outlet_tag",
                    "no boundary edge has tag " + std::to_string(outlet_tag));
  if (inlet_tag) {
    MICROCOMP_REQUIRE(*inlet_tag != outlet_tag, "valve_film.inlet_tag", "equals the outlet tag");
    MICROCOMP_REQUIRE(has_boundary_tag(mesh, *inlet_tag), "valve_film.inlet_tag",
                      "no boundary edge has tag " + std::to_string(*inlet_tag));
  }
  MICROCOMP_REQUIRE(hole_area >= 0.0 && std::isfinite(hole_area), "valve_film.hole_area",
                    "must be >= 0 m^2, got " + format_number(hole_area));
  MICROCOMP_REQUIRE(inlet_tag || hole_area == 0.0, "valve_film.hole_area",
                    "must be 0 without an inlet boundary, got " + format_number(hole_area));
  MICROCOMP_REQUIRE(initial_gap > 0.0 && std::isfinite(initial_gap), "valve_film.initial_gap",
                    "must be > 0 m, got " + format_number(initial_gap));
}

ValveFilm annular_valve_film(double inner_radius, double outer_radius, double initial_gap,
                             int outer_segments) {
  MICROCOMP_REQUIRE(inner_radius > 0.0 && outer_radius > inner_radius, "valve_film.radii",
                    "need 0 < r1 < r2, got r1 = " + format_number(inner_radius) +
                        " m, r2 = " + format_number(outer_radius) + " m");
  MICROCOMP_REQUIRE(outer_segments >= 12, "valve_film.outer_segments",
                    "must be >= 12, got " + std::to_string(outer_segments));
  const int inner_segments =
      std::max(6, static_cast<int>(outer_segments * inner_radius / outer_radius));
  meshes::PlanarDomain d;
  const auto outer = circle(outer_radius, outer_segments);
  const auto inner = circle(inner_radius, inner_segments);
  d.add_polygon(outer, std::vector<int>(outer.size(), 2));
  d.add_polygon(inner, std::vector<int>(inner.size(), 1));
  d.regions = {{{0.5 * (inner_radius + outer_radius), 0.0}, 0}};
  meshes::MeshSizeCriteria c;
  c.max_size = 2 * pi * outer_radius / outer_segments;
  ValveFilm film;
  film.mesh = meshes::triangulate(d, c);
  film.inlet_tag = 1;
  film.outlet_tag = 2;
  film.hole_area = pi * inner_radius * inner_radius;
  film.initial_gap = initial_gap;
  film.validate();
  return film;
}

ValveFilm disc_film(double radius, double initial_gap, int outer_segments) {
  MICROCOMP_REQUIRE(radius > 0.0, "valve_film.radius",
                    "must be > 0 m, got " + format_number(radius));
  MICROCOMP_REQUIRE(outer_segments >= 12, "valve_film.outer_segments",
                    "must be >= 12, got " + std::to_string(outer_segments));
  meshes::PlanarDomain d;
  const auto rim = circle(radius, outer_segments);
  d.add_polygon(rim, std::vector<int>(rim.size(), 2));
  d.regions = {{{0.0, 0.0}, 0}};
  meshes::MeshSizeCriteria c;
  c.max_size = 2 * pi * radius / outer_segments;
  ValveFilm film;
  film.mesh = meshes::triangulate(d, c);
  film.outlet_tag = 2;
  film.initial_gap = initial_gap;
  film.validate();
  return film;
}

std::vector<double> film_vertex_areas(const ValveFilm& film) {
  std::vector<double> a(film.mesh.vertex_count(), 0.0);
  for (const auto& t : film.mesh.triangles) {
    const auto &p0 = film.mesh.vertices[t[0]], &p1 = film.mesh.vertices[t[1]],
               &p2 = film.mesh.vertices[t[2]];
    const double area = 0.5 * ((p1.x - p0.x) * (p2.y - p0.y) - (p2.x - p0.x) * (p1.y - p0.y));
    for (int v : t) a[v] += area / 3.0;  // int N_i dA = area / 3 per triangle
  }
  return a;
}

// ---------------------------------------------------------------------------
// Quasi-steady coupling
// ---------------------------------------------------------------------------

StaticDeflection rigid_plate_deflection(const ValveFilm& film, double stiffness) {
  MICROCOMP_REQUIRE(stiffness > 0.0 && std::isfinite(stiffness), "rigid_plate.stiffness",
                    "must be > 0 N/m, got " + format_number(stiffness));
  return [areas = film_vertex_areas(film), hole = film.hole_area, stiffness](
             const std::vector<double>& p, double p_in) {
    double w = hole * p_in;                                           // hole load
    for (std::size_t i = 0; i < p.size(); ++i) w += areas[i] * p[i];  // consistent P1 film load
    return std::vector<double>(p.size(), w / stiffness);              // k w = W
  };
}

void ValveCouplingOptions::validate(int film_vertices) const {
  MICROCOMP_REQUIRE(max_iterations >= 1, "valve_coupling.max_iterations",
                    "must be >= 1, got " + std::to_string(max_iterations));
  MICROCOMP_REQUIRE(rel_tol > 0.0, "valve_coupling.rel_tol",
                    "must be > 0, got " + format_number(rel_tol));
  MICROCOMP_REQUIRE(relaxation > 0.0 && relaxation < 2.0, "valve_coupling.relaxation",
                    "must be in (0, 2), got " + format_number(relaxation));
  MICROCOMP_REQUIRE(lift_weights.empty() || static_cast<int>(lift_weights.size()) == film_vertices,
                    "valve_coupling.lift_weights",
                    std::to_string(lift_weights.size()) + " weights for " +
                        std::to_string(film_vertices) + " film vertices");
  double s = 0.0;
  for (double w : lift_weights) {
    MICROCOMP_REQUIRE(std::isfinite(w), "valve_coupling.lift_weights", "must be finite");
    s += w;
  }
  MICROCOMP_REQUIRE(lift_weights.empty() || s > 0.0, "valve_coupling.lift_weights",
                    "must have a positive sum, got " + format_number(s));
}

namespace {

SolverError coupling_error(double p_in, int iteration, double change, const std::string& extra) {
  return SolverError("valve fluid-structure coupling",
                     "at inlet pressure " + format_number(p_in / 1e3) + " kPa, iteration " +
                         std::to_string(iteration) + ", relative change " + format_number(change) +
                         extra);
}

// The point's outputs from the state w and its film solution.
void fill_point(const ValveFilm& film, const physics::Gas& gas, const ValveCouplingOptions& o,
                const std::vector<double>& areas, const std::vector<double>& w,
                const PlanformReynoldsSolution& s, double p_in, ValveOperatingPoint& pt) {
  const auto& wt = o.lift_weights.empty() ? areas : o.lift_weights;
  double sw = 0.0, swx = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    sw += wt[i];
    swx += wt[i] * w[i];
  }
  pt.inlet_pressure = p_in;
  pt.lift = swx / sw;
  pt.min_gap = film.initial_gap + *std::min_element(w.begin(), w.end());
  const auto [b, c] = plane_slopes(film.mesh, w, areas);
  pt.tilt_angle = std::atan(std::hypot(b, c));
  pt.tilt_direction = std::atan2(c, b);
  pt.volume_flow = inflow(film, s);
  pt.mass_flow = gas.density * pt.volume_flow;
  pt.film_load = s.load;
  pt.hole_load = p_in * film.hole_area;
  pt.load = pt.film_load + pt.hole_load;
  pt.deflection = w;
  pt.pressure = s.pressure;
}

}  // namespace

ValveOperatingPoint solve_valve_point(const ValveFilm& film, const physics::Gas& gas,
                                      const StaticDeflection& deflection, double inlet_pressure,
                                      const ValveCouplingOptions& options,
                                      const std::vector<double>& initial_deflection) {
  film.validate();
  gas.validate();
  const int nv = film.mesh.vertex_count();
  options.validate(nv);
  MICROCOMP_REQUIRE(static_cast<bool>(deflection), "valve_coupling.deflection", "is not set");
  MICROCOMP_REQUIRE(std::isfinite(inlet_pressure), "valve_coupling.inlet_pressure",
                    "must be finite");
  MICROCOMP_REQUIRE(initial_deflection.empty() || static_cast<int>(initial_deflection.size()) == nv,
                    "valve_coupling.initial_deflection",
                    std::to_string(initial_deflection.size()) + " values for " +
                        std::to_string(nv) + " film vertices");
  PlanformReynoldsOperator op = make_operator(film, gas);
  const std::vector<double> areas = op.vertex_areas();
  const std::vector<double> bp = boundary_pressures(film, inlet_pressure);
  const double h0 = film.initial_gap;

  std::vector<double> w =
      initial_deflection.empty() ? std::vector<double>(nv, 0.0) : initial_deflection;
  std::vector<double> h(nv), r(nv), r_prev;
  double omega = options.relaxation;
  double load_prev = 0.0, dw = 1.0, dload = 1.0;
  for (int it = 1; it <= options.max_iterations; ++it) {
    for (int i = 0; i < nv; ++i) h[i] = h0 + w[i];
    op.set_gap(h);
    const PlanformReynoldsSolution s = op.solve(bp);
    const double load = s.load + inlet_pressure * film.hole_area;
    const std::vector<double> g = deflection(s.pressure, inlet_pressure);  // G(w)
    MICROCOMP_REQUIRE(static_cast<int>(g.size()) == nv, "valve_coupling.deflection",
                      "returned " + std::to_string(g.size()) + " values for " + std::to_string(nv) +
                          " film vertices");
    for (int i = 0; i < nv; ++i) {
      if (!std::isfinite(g[i]))
        throw coupling_error(inlet_pressure, it, dw, ": the deflection is not finite");
      r[i] = g[i] - w[i];
    }
    const double gn = norm2(g);
    dw = norm2(r) / std::max(gn, 1e-300);
    dload = it == 1 ? 1.0 : std::abs(load - load_prev) / std::max(std::abs(load), 1e-300);
    if (gn == 0.0 && norm2(w) == 0.0) dw = 0.0;  // no load, no deflection (p_in = 0)
    load_prev = load;
    // Converged: G(w) = w to rel_tol and the load settled (or w is exactly the fixed point).
    if (dw < options.rel_tol && (dload < options.rel_tol || dw == 0.0)) {
      ValveOperatingPoint pt;
      fill_point(film, gas, options, areas, w, s, inlet_pressure, pt);
      pt.iterations = it;
      pt.deflection_change = dw;
      pt.load_change = dload;
      pt.converged = true;
      pt.message = "converged in " + std::to_string(it) + " iterations (relative change " +
                   format_number(dw) + ")";
      return pt;
    }
    if (it == options.max_iterations) break;
    // Aitken (Irons-Tuck): omega_k = -omega_(k-1) r_(k-1).(r_k - r_(k-1)) / |r_k - r_(k-1)|^2
    if (options.aitken && !r_prev.empty()) {
      double num = 0.0, den = 0.0;
      for (int i = 0; i < nv; ++i) {
        const double d = r[i] - r_prev[i];
        num += r_prev[i] * d;
        den += d * d;
      }
      if (den > 0.0) omega = -omega * num / den;
    }
    r_prev = r;
    // Update, halving the step while it would close the gap somewhere.
    double step = omega;
    bool open = false;
    std::vector<double> w_new(nv);
    for (int halving = 0; halving <= 30 && !open; ++halving, step *= 0.5) {
      open = true;
      for (int i = 0; i < nv && open; ++i) {
        w_new[i] = w[i] + step * r[i];
        open = h0 + w_new[i] > 0.0;
      }
    }
    if (!open)
      throw coupling_error(inlet_pressure, it, dw, ": every relaxed update closes the gap");
    w = std::move(w_new);
  }
  throw coupling_error(inlet_pressure, options.max_iterations, dw,
                       " (load change " + format_number(dload) +
                           ") after max_iterations = " + std::to_string(options.max_iterations));
}

ValveCurve sweep_valve_curve(const ValveFilm& film, const physics::Gas& gas,
                             const StaticDeflection& deflection,
                             const std::vector<double>& inlet_pressures,
                             const ValveCouplingOptions& options, bool continuation) {
  ValveCurve curve;
  std::vector<double> start;  // continuation: the last converged deflection
  for (double p_in : inlet_pressures) {
    try {
      curve.points.push_back(solve_valve_point(film, gas, deflection, p_in, options, start));
      if (continuation) start = curve.points.back().deflection;
    } catch (const SolverError& e) {
      curve.failures.push_back({p_in, e.what()});
    }
  }
  return curve;
}

// ---------------------------------------------------------------------------
// Modal basis
// ---------------------------------------------------------------------------

void ModalBasis::validate(int film_vertices) const {
  const std::size_t n = omega_squared.size(), nv = static_cast<std::size_t>(film_vertices);
  MICROCOMP_REQUIRE(n >= 1, "modal_basis.omega_squared", "needs at least one mode");
  for (double w2 : omega_squared)
    MICROCOMP_REQUIRE(w2 > 0.0 && std::isfinite(w2), "modal_basis.omega_squared",
                      "must be > 0 (rad/s)^2, got " + format_number(w2));
  MICROCOMP_REQUIRE(shapes.size() == n * nv, "modal_basis.shapes",
                    std::to_string(shapes.size()) + " values for " + std::to_string(n) +
                        " modes x " + std::to_string(nv) + " film vertices");
  MICROCOMP_REQUIRE(film_load.size() == n * nv, "modal_basis.film_load",
                    std::to_string(film_load.size()) + " values for " + std::to_string(n) +
                        " modes x " + std::to_string(nv) + " film vertices");
  MICROCOMP_REQUIRE(
      inlet_load.size() == n, "modal_basis.inlet_load",
      std::to_string(inlet_load.size()) + " values for " + std::to_string(n) + " modes");
  MICROCOMP_REQUIRE(
      lift_per_mode.size() == n, "modal_basis.lift_per_mode",
      std::to_string(lift_per_mode.size()) + " values for " + std::to_string(n) + " modes");
  MICROCOMP_REQUIRE(
      damping_ratio.empty() || damping_ratio.size() == n, "modal_basis.damping_ratio",
      std::to_string(damping_ratio.size()) + " values for " + std::to_string(n) + " modes");
  for (double z : damping_ratio)
    MICROCOMP_REQUIRE(z >= 0.0 && std::isfinite(z), "modal_basis.damping_ratio",
                      "must be >= 0, got " + format_number(z));
  for (const auto* v : {&shapes, &film_load, &inlet_load, &lift_per_mode})
    for (double x : *v) MICROCOMP_REQUIRE(std::isfinite(x), "modal_basis", "values must be finite");
}

ModalBasis ModalBasis::truncated(int n) const {
  MICROCOMP_REQUIRE(n >= 1 && n <= mode_count(), "modal_basis.mode_count",
                    "must be in 1.." + std::to_string(mode_count()) + ", got " + std::to_string(n));
  const std::size_t nv = shapes.size() / omega_squared.size();
  ModalBasis b;
  b.omega_squared.assign(omega_squared.begin(), omega_squared.begin() + n);
  b.shapes.assign(shapes.begin(), shapes.begin() + n * nv);
  b.film_load.assign(film_load.begin(), film_load.begin() + n * nv);
  b.inlet_load.assign(inlet_load.begin(), inlet_load.begin() + n);
  b.lift_per_mode.assign(lift_per_mode.begin(), lift_per_mode.begin() + n);
  if (!damping_ratio.empty())
    b.damping_ratio.assign(damping_ratio.begin(), damping_ratio.begin() + n);
  return b;
}

ModalBasis rigid_piston_basis(const ValveFilm& film, double mass, double stiffness,
                              double damping_ratio) {
  MICROCOMP_REQUIRE(mass > 0.0 && std::isfinite(mass), "rigid_plate.mass",
                    "must be > 0 kg, got " + format_number(mass));
  MICROCOMP_REQUIRE(stiffness > 0.0 && std::isfinite(stiffness), "rigid_plate.stiffness",
                    "must be > 0 N/m, got " + format_number(stiffness));
  MICROCOMP_REQUIRE(damping_ratio >= 0.0, "rigid_plate.damping_ratio",
                    "must be >= 0, got " + format_number(damping_ratio));
  const double s = 1.0 / std::sqrt(mass);  // mass-normalised: m phi^2 = 1
  const std::vector<double> areas = film_vertex_areas(film);
  ModalBasis b;
  b.omega_squared = {stiffness / mass};
  b.shapes.assign(areas.size(), s);
  b.film_load.resize(areas.size());
  for (std::size_t i = 0; i < areas.size(); ++i) b.film_load[i] = s * areas[i];  // int phi N_i
  b.inlet_load = {s * film.hole_area};
  b.lift_per_mode = {s};
  b.damping_ratio = {damping_ratio};
  return b;
}

ModalBasis modal_basis_from_shapes(const ValveFilm& film, const std::vector<AnalyticMode>& modes) {
  MICROCOMP_REQUIRE(!modes.empty(), "modal_basis.modes", "needs at least one mode");
  const int nv = film.mesh.vertex_count();
  // Only the P1 mass matrix is needed here; a one-boundary operator provides it.
  const PlanformReynoldsOperator op(film.mesh, {film.outlet_tag}, physics::Gas{});
  ModalBasis b;
  for (std::size_t k = 0; k < modes.size(); ++k) {
    const AnalyticMode& m = modes[k];
    MICROCOMP_REQUIRE(m.frequency > 0.0, "modal_basis.modes[" + std::to_string(k) + "].frequency",
                      "must be > 0 Hz, got " + format_number(m.frequency));
    MICROCOMP_REQUIRE(static_cast<bool>(m.shape),
                      "modal_basis.modes[" + std::to_string(k) + "].shape", "is not set");
    std::vector<double> phi(nv);
    for (int i = 0; i < nv; ++i) phi[i] = m.shape(film.mesh.vertices[i].x, film.mesh.vertices[i].y);
    const std::vector<double> load = op.mass_times(phi);  // int N_i phi_h dA
    const double w = 2 * pi * m.frequency;
    b.omega_squared.push_back(w * w);
    b.shapes.insert(b.shapes.end(), phi.begin(), phi.end());
    b.film_load.insert(b.film_load.end(), load.begin(), load.end());
    b.inlet_load.push_back(m.inlet_load);
    b.lift_per_mode.push_back(m.lift);
    b.damping_ratio.push_back(m.damping_ratio);
  }
  b.validate(nv);
  return b;
}

// ---------------------------------------------------------------------------
// Transient
// ---------------------------------------------------------------------------

namespace {

// Modal quantities as Eigen matrices (n x V).
struct Modal {
  int n = 0, nv = 0;
  Eigen::MatrixXd phi, load;  // n x V
  Eigen::VectorXd w2, d, f_in, lift;
  explicit Modal(const ModalBasis& b, int vertices) : n(b.mode_count()), nv(vertices) {
    phi = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        b.shapes.data(), n, nv);
    load = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        b.film_load.data(), n, nv);
    w2 = Eigen::Map<const Eigen::VectorXd>(b.omega_squared.data(), n);
    d = Eigen::VectorXd::Zero(n);  // 2 zeta omega
    for (int k = 0; k < n; ++k)
      if (!b.damping_ratio.empty()) d[k] = 2 * b.damping_ratio[k] * std::sqrt(w2[k]);
    f_in = Eigen::Map<const Eigen::VectorXd>(b.inlet_load.data(), n);
    lift = Eigen::Map<const Eigen::VectorXd>(b.lift_per_mode.data(), n);
  }
  // h = h0 + phi^T q at the vertices; throws if it closes.
  std::vector<double> gap(const ValveFilm& film, const Eigen::VectorXd& q, double t) const {
    const Eigen::VectorXd h = (phi.transpose() * q).array() + film.initial_gap;
    Eigen::Index imin = 0;
    const double hmin = h.minCoeff(&imin);
    if (!(hmin > 0.0))
      throw SolverError("valve transient: the gap closed",
                        "t = " + format_number(t) + " s, min gap " + format_number(hmin) +
                            " m at vertex " + std::to_string(imin) + " (" +
                            format_number(film.mesh.vertices[imin].x) + ", " +
                            format_number(film.mesh.vertices[imin].y) + ") m");
    return {h.data(), h.data() + h.size()};
  }
  std::vector<double> vertex_rate(const Eigen::VectorXd& v) const {
    const Eigen::VectorXd r = phi.transpose() * v;
    return {r.data(), r.data() + r.size()};
  }
};

// C = -L S at the gap set in op (S_k: film pressure for dh/dt = phi_k, zero boundary p).
Eigen::MatrixXd damping(const PlanformReynoldsOperator& op, const ValveFilm& film,
                        const Modal& md) {
  Eigen::MatrixXd C(md.n, md.n);
  const std::vector<double> zero_p = boundary_pressures(film, 0.0);
  for (int k = 0; k < md.n; ++k) {
    const Eigen::VectorXd phik = md.phi.row(k).transpose();
    const std::vector<double> rate(phik.data(), phik.data() + md.nv);
    const PlanformReynoldsSolution s = op.solve(zero_p, rate);
    C.col(k) = -md.load * Eigen::Map<const Eigen::VectorXd>(s.pressure.data(), md.nv);
  }
  return C;
}

}  // namespace

std::vector<double> film_damping_matrix(const ValveFilm& film, const physics::Gas& gas,
                                        const ModalBasis& basis,
                                        const std::vector<double>& modal_displacement) {
  film.validate();
  gas.validate();
  const int nv = film.mesh.vertex_count();
  basis.validate(nv);
  MICROCOMP_REQUIRE(modal_displacement.empty() ||
                        static_cast<int>(modal_displacement.size()) == basis.mode_count(),
                    "film_damping.modal_displacement",
                    std::to_string(modal_displacement.size()) + " values for " +
                        std::to_string(basis.mode_count()) + " modes");
  const Modal md(basis, nv);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(md.n);
  if (!modal_displacement.empty())
    q = Eigen::Map<const Eigen::VectorXd>(modal_displacement.data(), md.n);
  PlanformReynoldsOperator op = make_operator(film, gas);
  op.set_gap(md.gap(film, q, 0.0));
  const Eigen::MatrixXd C = damping(op, film, md);
  std::vector<double> out(md.n * md.n);
  for (int j = 0; j < md.n; ++j)
    for (int k = 0; k < md.n; ++k) out[j * md.n + k] = C(j, k);
  return out;
}

void ValveTransientOptions::validate(int modes) const {
  MICROCOMP_REQUIRE(time_step > 0.0 && std::isfinite(time_step), "valve_transient.time_step",
                    "must be > 0 s, got " + format_number(time_step));
  MICROCOMP_REQUIRE(end_time > time_step && std::isfinite(end_time), "valve_transient.end_time",
                    "must be > time_step, got " + format_number(end_time) + " s");
  MICROCOMP_REQUIRE(output_every >= 1, "valve_transient.output_every",
                    "must be >= 1, got " + std::to_string(output_every));
  MICROCOMP_REQUIRE(
      initial_displacement.empty() || static_cast<int>(initial_displacement.size()) == modes,
      "valve_transient.initial_displacement",
      std::to_string(initial_displacement.size()) + " values for " + std::to_string(modes) +
          " modes");
  MICROCOMP_REQUIRE(
      initial_velocity.empty() || static_cast<int>(initial_velocity.size()) == modes,
      "valve_transient.initial_velocity",
      std::to_string(initial_velocity.size()) + " values for " + std::to_string(modes) + " modes");
  MICROCOMP_REQUIRE(inlet_pressure || std::isfinite(step_pressure), "valve_transient.step_pressure",
                    "must be finite");
}

ValveTransient simulate_valve_transient(const ValveFilm& film, const physics::Gas& gas,
                                        const ModalBasis& basis,
                                        const ValveTransientOptions& options) {
  film.validate();
  gas.validate();
  const int nv = film.mesh.vertex_count();
  basis.validate(nv);
  options.validate(basis.mode_count());
  const Modal md(basis, nv);
  const int n = md.n;
  auto p_in = [&](double t) {
    return options.inlet_pressure ? options.inlet_pressure(t) : options.step_pressure;
  };
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n), v = Eigen::VectorXd::Zero(n);
  if (!options.initial_displacement.empty())
    q = Eigen::Map<const Eigen::VectorXd>(options.initial_displacement.data(), n);
  if (!options.initial_velocity.empty())
    v = Eigen::Map<const Eigen::VectorXd>(options.initial_velocity.data(), n);

  PlanformReynoldsOperator op = make_operator(film, gas);
  ValveTransient out;
  // Film at the state (q, v): pressure with the squeeze of dh/dt = phi^T v.
  auto sample = [&](double t) {
    const std::vector<double> h = md.gap(film, q, t);
    op.set_gap(h);
    ++out.factorisations;
    const double pin = p_in(t);
    const PlanformReynoldsSolution s = op.solve(boundary_pressures(film, pin), md.vertex_rate(v));
    ValveTransientSample smp;
    smp.time = t;
    smp.lift = md.lift.dot(q);
    smp.min_gap = *std::min_element(h.begin(), h.end());
    smp.inlet_pressure = pin;
    smp.volume_flow = inflow(film, s);
    smp.mass_flow = gas.density * smp.volume_flow;
    smp.outflow = -s.boundary_inflow.back();
    smp.film_load = s.load;
    smp.load = s.load + pin * film.hole_area;
    smp.q.assign(q.data(), q.data() + n);
    smp.q_dot.assign(v.data(), v.data() + n);
    out.samples.push_back(std::move(smp));
  };
  sample(0.0);

  const double dt = options.time_step;
  const int steps = static_cast<int>(std::ceil(options.end_time / dt - 1e-9));
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd W2 = md.w2.asDiagonal(), D = md.d.asDiagonal();
  for (int step = 0; step < steps; ++step) {
    const double t = step * dt, t_mid = t + 0.5 * dt;
    // Film frozen at the predicted midpoint q* = q + dt/2 v (O(dt^2), keeps order 2).
    const Eigen::VectorXd q_mid = q + 0.5 * dt * v;
    op.set_gap(md.gap(film, q_mid, t_mid));
    ++out.factorisations;
    const double pin = p_in(t_mid);
    const PlanformReynoldsSolution s = op.solve(boundary_pressures(film, pin));
    const Eigen::VectorXd f =
        md.load * Eigen::Map<const Eigen::VectorXd>(s.pressure.data(), nv) + md.f_in * pin;
    const Eigen::MatrixXd C = damping(op, film, md);
    // Crank-Nicolson on q' = v, v' = f - (D + C) v - Omega^2 q with q_(n+1) eliminated.
    const Eigen::MatrixXd Dt = D + C;
    const Eigen::MatrixXd A = I + 0.5 * dt * Dt + 0.25 * dt * dt * W2;
    const Eigen::VectorXd rhs =
        (I - 0.5 * dt * Dt - 0.25 * dt * dt * W2) * v - dt * (W2 * q) + dt * f;
    const Eigen::VectorXd v_new = A.partialPivLu().solve(rhs);
    if (!v_new.allFinite())
      throw SolverError(
          "valve transient: modal step",
          "t = " + format_number(t) + " s, step " + std::to_string(step) + ": non-finite velocity");
    q += 0.5 * dt * (v + v_new);
    v = v_new;
    ++out.steps;
    const double t_new = (step + 1) * dt;
    if ((step + 1) % options.output_every == 0 || step + 1 == steps)
      sample(t_new);
    else
      md.gap(film, q, t_new);  // the gap check at every step end
  }
  out.completed = true;
  out.message = "integrated " + std::to_string(out.steps) + " steps of " + format_number(dt) +
                " s to " + format_number(out.samples.back().time) + " s";
  return out;
}

}  // namespace microcomp::cfd
