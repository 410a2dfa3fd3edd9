// A compressor device as read from a device file (schema v1, docs/device-schema.md).
// Everything is in SI units; each value remembers where it came from so that a
// later check (or a solver's InputError) can point at file:line:column.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "microcomp/fem/valve_plate.hpp"
#include "microcomp/lumped/compressor.hpp"
#include "microcomp/meshes/planform.hpp"
#include "microcomp/physics/gas.hpp"
#include "microcomp/pipeline/materials.hpp"

namespace microcomp::pipeline {

using fem::EdgeCondition;
using fem::Face;                         // the chamber face: bottom = free face of the first layer
enum class InterconnectConfig { A, B };  // A: one valve; B: plenum, a valve each side

/// How the lumped valve's flow follows its gap and drop: "bernoulli" (the orifice
/// law, Eq. 4-12..4-17, C_f and pi D z), "lubrication" (Eq. 3-14 with the
/// device's xi1, xi2), "navier_stokes" (Eq. 3-14 with the Navier-Stokes xi1, xi2
/// at the working gap), "loss_table" (xi1(h), xi2(h) interpolated in the
/// loss_factors.csv of `microcomp loss-factors`) or "flow_table" (the volume flow
/// Q(h, dp) itself interpolated in its valve_pressure_flow_navier_stokes.csv,
/// where one quadratic law does not hold over the operating range).
enum class ValveFlowModel { bernoulli, lubrication, navier_stokes, loss_table, flow_table };
/// How a stage's chamber volume follows the drive in the lumped model:
/// "constant" (Eq. 4-11, a fixed stroke), "diaphragm" (C_E U(t) + C_P (P_c -
/// P_ref): the stroke falls with back pressure) or "dynamic" (the diaphragm's
/// lowest axisymmetric modes as oscillators driven by the piezo and loaded by
/// the chamber pressure, integrated with the gas and the valves).
enum class StrokeModel { constant, diaphragm, dynamic };

struct Layer {
  std::string name;
  Material material;
  double thickness = 0.0;  // m
  double radius = 0.0;     // m, the layer covers 0..radius
  bool piezo = false;
};

struct Diaphragm {
  EdgeCondition edge = EdgeCondition::clamped;
  double edge_rotational_stiffness = 0.0;  // N m/(rad m), k_theta of an elastic edge
  Face chamber_face = Face::bottom;
  std::vector<Layer> layers;            // bottom to top; no piezo layer = a passive plate
  std::optional<double> damping_ratio;  // -, modal; fitted later if absent
  int modes = 1;                        // axisymmetric modes of the dynamic stroke model, 1..3
  double plate_radius() const;          // m, Ro: the largest layer radius
  bool has_piezo_layer() const;         // false: a passive plate (statics and modes only)
};

/// Lumped valve parameters a device may give. Where a solver derives one (k_v,
/// m_eff, zeta, the force C_d A_v, C_f or the loss factors) the solver's value is
/// used, unless the key is listed in `use`: then the device's value is pinned.
struct ValveLumped {
  std::optional<double> stiffness;                 // N/m, k_v
  std::optional<double> effective_mass;            // kg, m_eff
  std::optional<double> damping_ratio;             // -, zeta
  std::optional<double> restitution;               // -, r at seat impact (Eq. 4-20)
  std::optional<double> discharge_coefficient;     // -, C_d on the face force
  std::optional<double> flow_coefficient;          // -, C_f of the orifice flow
  std::optional<double> face_area;                 // m^2, A_v the pressure acts on
  std::optional<double> orifice_diameter;          // m, D of the curtain area pi*D*z
  std::optional<double> reverse_leak_coefficient;  // kg/(s Pa), beta (Eq. 5-1)
  std::optional<double> rest_gap;   // m, the gap the plate rests at; default: initial_gap
  std::optional<double> lift_stop;  // m, gap at which the plate hits a stop; default: none
  ValveFlowModel flow_model = ValveFlowModel::bernoulli;
  std::optional<double> loss_factor_viscous;        // -, xi1 (lubrication model; default 1)
  std::optional<double> loss_factor_inertial;       // -, xi2 > 0 a loss (lubrication; default 0)
  std::vector<lumped::LossFactorPoint> loss_table;  // loss_table model: xi1, xi2 by gap
  std::string loss_table_source;                    // the table's file
  lumped::FlowTable flow_table;          // flow_table model: Q(h, dp) of this valve's geometry
  std::string flow_table_source;         // its file
  int flow_table_inaccurate_points = 0;  // points kept above their flow tolerance
  /// Keys of this block whose device value overrides the derived one ("stiffness",
  /// "effective_mass", "damping_ratio", "discharge_coefficient" (with face_area:
  /// the force C_d A_v), "flow_coefficient").
  std::vector<std::string> use;
  bool pinned(std::string_view key) const;
  /// The keys `use` may list: values a solver derives.
  static constexpr std::array<const char*, 5> kPinnable = {
      "stiffness", "effective_mass", "damping_ratio", "discharge_coefficient", "flow_coefficient"};
};

struct Valve {
  std::string name;
  double seat_hole_radius = 0.0;  // m, r1
  double plate_radius = 0.0;      // m, r2
  double plate_thickness = 0.0;   // m, t_v
  Material material;
  double initial_gap = 0.0;  // m, h at rest
  /// Planform of the plate and its tether arms (Section 3.2.5); the plate FE
  /// derives k_v, m_eff and the modes from it.
  std::optional<meshes::TetheredValvePlanform> tether;
  /// Or the plate and arms as one outline polygon (from CAD), anchored edges by index.
  std::optional<meshes::PolygonValvePlanform> outline;
  double tether_mesh_size = 0.0;  // m, element size of the planform mesh; 0 = automatic
  /// Structural model of the plate and arms for k_v, m_eff and the modes (valve_plate.hpp);
  /// the fluid-structure coupling runs on the same model.
  fem::ValveStructureModel structure_model = fem::ValveStructureModel::coarse_solid;
  int solid_layers = 2;  // quadratic layers through the thickness (the solid models)
  bool has_planform() const { return tether.has_value() || outline.has_value(); }
  ValveLumped lumped;
};

struct Drive {
  double voltage_amplitude = 0.0;  // V (a 60 Vpp sine has amplitude 30 V)
  double frequency = 0.0;          // Hz
  double phase = 0.0;              // rad
};

struct Stage {
  std::string name;
  /// m^3, peak to peak. The lumped model takes the diaphragm model's stroke at the
  /// drive unless `use` lists "stroke_volume"; the zero-flow theory takes this one.
  std::optional<double> stroke_volume;
  StrokeModel stroke_model = StrokeModel::dynamic;
  std::vector<std::string> use;  // "stroke_volume": pin it for the lumped model
  bool pinned(std::string_view key) const;
  /// The keys `use` may list: the stroke the diaphragm's response derives.
  static constexpr std::array<const char*, 1> kPinnable = {"stroke_volume"};
  double dead_volume = 0.0;  // m^3
  std::string inlet_valve;   // valve name; empty where config A feeds it
  std::string outlet_valve;
  Drive drive;
};

struct Interconnect {
  InterconnectConfig config = InterconnectConfig::A;
  double volume = 0.0;  // m^3, config B plenum
};

struct MeasuredCurve {
  std::string kind;            // "performance" (flow vs back pressure)
  std::filesystem::path path;  // resolved against the device file's folder
};

struct Measured {
  std::optional<double> max_pressure_rise;          // Pa, gauge, at zero flow
  std::optional<double> max_flow;                   // kg/s, at zero back pressure
  std::optional<double> frequency_at_max_pressure;  // Hz, drive of the largest pressure rise
  std::vector<MeasuredCurve> curves;
};

/// The frequency survey of `extract` (stage 1's drive; the other stages keep
/// their frequency ratios). Bounds left out: 0.5 and 1.5 x stage 1's
/// sealed-chamber resonance for the dynamic diaphragm; for the kinematic stroke
/// models without bounds a fixed list from 100 Hz to 10 kHz.
struct FrequencySweep {
  std::optional<double> from;  // Hz
  std::optional<double> to;    // Hz
  int points = 9;              // evenly spaced from .. to (the drive is added)
  int refine_rounds = 2;       // dynamic diaphragm: rounds of 4 points at each peak
};

struct Device {
  int schema = 1;
  std::string name;
  std::string description;
  std::string source;  // the file it was read from ("<built-in>" for the default)
  std::string text;    // the YAML it was parsed from, byte for byte (kept with the results)
  Diaphragm diaphragm;
  std::vector<Valve> valves;
  std::vector<Stage> stages;
  std::vector<Interconnect> interconnects;  // stages.size() - 1 entries
  std::string gas_name = "air";
  physics::Gas gas;  // mean free path and sound speed: the air defaults (not in the schema)
  Measured measured;
  FrequencySweep frequency_sweep;

  const Valve* find_valve(std::string_view valve_name) const;
  /// Where each field was read, by dotted path ("stages[0].dead_volume" -> "f.yaml:12:18").
  std::map<std::string, std::string> locations;
  /// "file:line:col" for a dotted path, or the file name if unknown.
  std::string location_of(const std::string& field) const;
};

/// Reads and checks a device file. Throws InputError with file:line:column and
/// the field for every problem: YAML syntax, unknown or missing keys, a value
/// with a wrong or missing unit, out-of-range values, inconsistent geometry.
Device load_device(const std::filesystem::path& path);

/// Same, from text. display_name appears in error locations; relative paths of
/// measured curves resolve against base_dir.
Device parse_device(std::string_view yaml_text, const std::string& display_name,
                    const std::filesystem::path& base_dir = {});

/// The built-in default device: validation/devices/le-single-stage.yaml,
/// compiled into the program.
Device default_device();

}  // namespace microcomp::pipeline
