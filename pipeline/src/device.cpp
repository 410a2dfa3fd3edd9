#include "microcomp/pipeline/device.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <set>
#include <span>
#include <sstream>

#include "microcomp/core/errors.hpp"
#include "microcomp/core/format.hpp"
#include "microcomp/meshes/planform.hpp"
#include "microcomp/pipeline/csv.hpp"
#include "microcomp/pipeline/embedded_files.hpp"
#include "microcomp/pipeline/input_file.hpp"
#include "microcomp/pipeline/suggest.hpp"
#include "microcomp/pipeline/units.hpp"

namespace microcomp::pipeline {
namespace {

std::string format_si(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// The problems found so far in one file. A reader that hits a problem throws
/// InputError; the item it was reading (a layer, a valve, a stage, a top-level
/// block) is dropped, the problem kept, and reading goes on with the next item,
/// so independent problems are all reported together.
struct Problems {
  std::vector<InputError> found;
  /// Valves named in the file, read or not: a stage referring to a valve whose
  /// own block failed is not a second problem.
  std::set<std::string> valve_names;
  /// False if the valves block itself failed: valve names are then unknown.
  bool valve_list_read = true;

  void add(const InputError& e) {
    for (const InputError& p : found)
      if (std::string_view(p.what()) == e.what()) return;  // the same block read twice
    found.push_back(e);
  }
};

/// What every reader needs: the file's display name, the device whose
/// location map it fills and the problems found so far.
struct Context {
  std::string file;
  std::filesystem::path base_dir;
  Device* device = nullptr;
  Problems* problems = nullptr;

  /// Runs read(); an InputError it throws is kept as a problem. True if read()
  /// completed.
  template <class Read>
  bool attempt(Read&& read) const {
    try {
      read();
      return true;
    } catch (const InputErrors& many) {
      for (const InputError& e : many.problems()) problems->add(e);
    } catch (const InputError& e) {
      problems->add(e);
    }
    return false;
  }

  std::string where(const YAML::Mark& mark) const {
    if (mark.is_null()) return file;
    return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
  }
};

/// Resource bounds of a device (docs/device-schema.md): beyond them the solvers'
/// cost grows past a design tool's (each arm a mesh refinement; each solid layer
/// two node levels of the 3-D valve; each stage a chamber and two valves).
constexpr int kMaxArms = 32;
constexpr int kMaxSolidLayers = 16;
constexpr std::size_t kMaxStages = 16;

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

/// A YAML mapping with a fixed set of allowed keys. Construction rejects unknown
/// and duplicate keys; accessors throw InputError naming the field and its
/// file:line:column.
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string path, const Context& ctx,
            std::initializer_list<const char*> allowed)
      : node_(node), path_(std::move(path)), ctx_(ctx) {
    if (!node_.IsMap())
      throw InputError(path_.empty() ? "device" : path_, "expected a mapping of keys to values",
                       ctx_.where(node_.Mark()));
    // A block's own location, for problems found later in the block as a whole
    // ("valves[0].tether": its mesh would be too large).
    if (!path_.empty()) ctx_.device->locations.emplace(path_, ctx_.where(node_.Mark()));
    std::set<std::string> seen;
    for (const auto& entry : node_) {
      // A bad key is a problem of its own; the rest of the mapping is still read.
      if (!entry.first.IsScalar()) {
        ctx_.problems->add(InputError(path_.empty() ? "device" : path_,
                                      "a key must be a plain name, not a list or a mapping",
                                      ctx_.where(entry.first.Mark())));
        continue;
      }
      const std::string key = entry.first.Scalar();
      if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }) ==
          allowed.end()) {
        report_unknown_key(key, allowed, entry.first.Mark());
      } else if (!seen.insert(key).second) {
        ctx_.problems->add(
            InputError(join(path_, key), "duplicate key", ctx_.where(entry.first.Mark())));
      }
    }
  }

  bool has(const char* key) const { return static_cast<bool>(node_[key]); }
  const std::string& path() const { return path_; }
  std::string field(const char* key) const { return join(path_, key); }

  YAML::Node required(const char* key) const {
    YAML::Node v = node_[key];
    if (!v || v.IsNull()) {
      // Missing because misspelt: the misspelling is the one problem.
      if (const auto typo = misspelt_.find(key); typo != misspelt_.end()) throw typo->second;
      throw InputError(field(key), "missing required key", ctx_.where(node_.Mark()));
    }
    return v;
  }
  YAML::Node optional(const char* key) const { return node_[key]; }

  std::string where(const char* key) const {
    const YAML::Node v = node_[key];
    return ctx_.where(v ? v.Mark() : node_.Mark());
  }
  [[noreturn]] void fail(const char* key, const std::string& message) const {
    throw InputError(field(key), message, where(key));
  }

  std::string text(const char* key) const { return scalar(required(key), key); }
  std::string text_or(const char* key, const std::string& fallback) const {
    return has(key) ? scalar(node_[key], key) : fallback;
  }

  /// A quantity with a unit, converted to SI, within the plausible range of its
  /// dimension (plausible_magnitude); its location is recorded.
  double quantity(const char* key, const Dimension& dimension) const {
    const YAML::Node v = required(key);
    const std::string s = scalar(v, key);
    double value = 0.0;
    try {
      value = parse_quantity_as(s, dimension);
    } catch (const InputError& e) {
      throw InputError(field(key), e.message(), ctx_.where(v.Mark()));
    }
    const PlausibleMagnitude range = plausible_magnitude(dimension);
    if (value != 0.0 && (std::abs(value) < range.min || std::abs(value) > range.max))
      throw InputError(
          field(key),
          fmt::format("'{}' is outside the plausible range of a {}: {:g} to {:g} {} "
                      "in magnitude (docs/device-schema.md)",
                      s, dimension.describe(), range.min, range.max, named_si_unit(dimension)),
          ctx_.where(v.Mark()));
    ctx_.device->locations[field(key)] = ctx_.where(v.Mark());
    return value;
  }
  std::optional<double> optional_quantity(const char* key, const Dimension& dimension) const {
    if (!has(key)) return std::nullopt;
    return quantity(key, dimension);
  }

  double positive(const char* key, const Dimension& dimension) const {
    const double v = quantity(key, dimension);
    if (!(v > 0.0)) fail(key, "must be > 0, got '" + scalar(node_[key], key) + "'");
    return v;
  }
  double non_negative(const char* key, const Dimension& dimension) const {
    const double v = quantity(key, dimension);
    if (!(v >= 0.0)) fail(key, "must be >= 0, got '" + scalar(node_[key], key) + "'");
    return v;
  }
  std::optional<double> optional_positive(const char* key, const Dimension& dimension) const {
    if (!has(key)) return std::nullopt;
    return positive(key, dimension);
  }
  std::optional<double> optional_in_range(const char* key, double lo, double hi) const {
    if (!has(key)) return std::nullopt;
    const double v = quantity(key, Dimension::none());
    if (!(v >= lo && v <= hi))
      fail(key, "must be in [" + format_si(lo) + ", " + format_si(hi) + "], got " + format_si(v));
    return v;
  }

  int integer(const char* key, int lo, int hi) const {
    const YAML::Node v = required(key);
    int value = 0;
    try {
      value = v.as<int>();
    } catch (const YAML::Exception&) {
      fail(key, "expected a whole number, got '" + scalar(v, key) + "'");
    }
    if (value < lo || value > hi)
      fail(key, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " +
                    std::to_string(value));
    return value;
  }

  bool boolean_or(const char* key, bool fallback) const {
    if (!has(key)) return fallback;
    try {
      return node_[key].as<bool>();
    } catch (const YAML::Exception&) {
      fail(key, "expected true or false, got '" + scalar(node_[key], key) + "'");
    }
  }

  /// A list of keys of this same mapping, each one of `allowed` and given here
  /// ("use: [stiffness, effective_mass]"); absent = empty.
  std::vector<std::string> key_list(const char* key, std::span<const char* const> allowed) const {
    std::vector<std::string> keys;
    if (!has(key)) return keys;
    const YAML::Node list = node_[key];
    if (!list.IsSequence()) fail(key, "expected a list of keys, e.g. [stiffness, effective_mass]");
    for (const YAML::Node& item : list) {
      const std::string name = scalar(item, key);
      const bool known =
          std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return name == a; });
      std::string options;
      for (const char* a : allowed) options += std::string(options.empty() ? "" : ", ") + a;
      if (!known)
        throw InputError(field(key), "'" + name + "' cannot be pinned (one of: " + options + ")",
                         ctx_.where(item.Mark()));
      if (!has(name.c_str()))
        throw InputError(field(key), "pins '" + name + "', which this block does not give",
                         ctx_.where(item.Mark()));
      keys.push_back(name);
    }
    return keys;
  }

  YAML::Node sequence(const char* key) const {
    const YAML::Node v = required(key);
    if (!v.IsSequence()) fail(key, "expected a list ('- ...' entries)");
    return v;
  }

 private:
  std::string scalar(const YAML::Node& v, const char* key) const {
    if (!v.IsScalar())
      throw InputError(field(key), "expected a single value", ctx_.where(v.Mark()));
    if (!valid_utf8(v.Scalar()))
      throw InputError(field(key), "is not valid UTF-8 text", ctx_.where(v.Mark()));
    return v.Scalar();
  }

  /// An unknown key is kept as a problem, with the nearest allowed key this
  /// mapping lacks as a suggestion (at most a third of its letters changed).
  void report_unknown_key(const std::string& key, std::initializer_list<const char*> allowed,
                          const YAML::Mark& mark) {
    const UnknownKey unknown =
        pipeline::unknown_key(key, std::span<const char* const>(allowed.begin(), allowed.size()),
                              [&](const char* a) { return has(a); });
    const InputError problem(join(path_, key), unknown.message, ctx_.where(mark));
    if (unknown.meant) misspelt_.emplace(*unknown.meant, problem);
    ctx_.problems->add(problem);
  }

  YAML::Node node_;
  std::string path_;
  const Context& ctx_;
  std::map<std::string, InputError> misspelt_;  // allowed key -> the unknown key near it
};

std::string indexed(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

Material read_material(const MapReader& parent, const char* key, const Context& ctx) {
  const YAML::Node node = parent.required(key);
  if (node.IsScalar()) {
    auto m = find_material(node.Scalar());
    if (!m) {
      std::string names;
      for (const Material& b : builtin_materials())
        names += std::string(names.empty() ? "" : ", ") + b.name;
      parent.fail(key, "unknown material '" + node.Scalar() + "' (built-in: " + names +
                           "; or give youngs_modulus, poisson_ratio, density inline)");
    }
    return *m;
  }
  const MapReader r(node, parent.field(key), ctx,
                    {"base", "name", "youngs_modulus", "poisson_ratio", "density", "d31",
                     "permittivity", "loss_tangent", "source"});
  Material m;
  if (r.has("base")) {
    auto base = find_material(r.text("base"));
    if (!base) r.fail("base", "unknown built-in material '" + r.text("base") + "'");
    m = *base;
  }
  const bool inline_full = !r.has("base");
  m.name = r.text_or("name", inline_full ? std::string("inline") : m.name);
  if (inline_full || r.has("youngs_modulus"))
    m.youngs_modulus = r.positive("youngs_modulus", Dimension::pressure());
  if (inline_full || r.has("poisson_ratio")) {
    m.poisson_ratio = r.quantity("poisson_ratio", Dimension::none());
    if (!(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5))
      r.fail("poisson_ratio", "must be in (-1, 0.5), got " + format_si(m.poisson_ratio));
  }
  if (inline_full || r.has("density")) m.density = r.positive("density", Dimension::density());
  if (r.has("d31")) m.d31 = r.quantity("d31", Dimension::piezo_coefficient());
  if (r.has("permittivity")) m.permittivity = r.positive("permittivity", Dimension::permittivity());
  if (r.has("loss_tangent")) m.loss_tangent = r.optional_in_range("loss_tangent", 0.0, 1.0);
  m.source = r.text_or("source", inline_full ? std::string("given inline in the device file")
                                             : m.source + "; overridden in the device file");
  return m;
}

Diaphragm read_diaphragm(const MapReader& top, const Context& ctx) {
  const MapReader r(
      top.required("diaphragm"), "diaphragm", ctx,
      {"edge", "edge_rotational_stiffness", "chamber_face", "layers", "damping_ratio", "modes"});
  Diaphragm d;
  const std::string edge = r.text_or("edge", "clamped");
  if (edge == "clamped")
    d.edge = EdgeCondition::clamped;
  else if (edge == "simply_supported")
    d.edge = EdgeCondition::simply_supported;
  else if (edge == "elastic")
    d.edge = EdgeCondition::elastic;
  else
    r.fail("edge", "expected 'clamped', 'simply_supported' or 'elastic', got '" + edge + "'");
  if (d.edge == EdgeCondition::elastic)
    d.edge_rotational_stiffness =
        r.positive("edge_rotational_stiffness", Dimension::edge_rotational_stiffness());
  else if (r.has("edge_rotational_stiffness"))
    r.fail("edge_rotational_stiffness", "only an elastic edge (edge: elastic) takes it");
  const std::string face = r.text_or("chamber_face", "bottom");
  if (face == "bottom")
    d.chamber_face = Face::bottom;
  else if (face == "top")
    d.chamber_face = Face::top;
  else
    r.fail("chamber_face", "expected 'bottom' or 'top', got '" + face + "'");
  d.damping_ratio = r.optional_in_range("damping_ratio", 0.0, 1.0);
  if (r.has("modes")) {
    d.modes = r.integer("modes", 1, 3);
  }

  const YAML::Node layers = r.sequence("layers");
  if (layers.size() == 0) r.fail("layers", "needs at least one layer");
  std::vector<std::string> radius_where;
  bool all_layers_read = true;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    all_layers_read &= ctx.attempt([&] {
      const MapReader l(layers[i], indexed("diaphragm.layers", i), ctx,
                        {"name", "material", "thickness", "radius", "piezo"});
      Layer layer;
      layer.name = l.text_or("name", "layer" + std::to_string(i));
      layer.material = read_material(l, "material", ctx);
      layer.thickness = l.positive("thickness", Dimension::length());
      layer.radius = l.positive("radius", Dimension::length());
      layer.piezo = l.boolean_or("piezo", false);
      if (layer.piezo && !layer.material.d31)
        l.fail("material", "a piezo layer needs a material with d31 (material '" +
                               layer.material.name + "' has none)");
      radius_where.push_back(l.where("radius"));
      d.layers.push_back(std::move(layer));
    });
  }
  // The checks across layers need every layer; a missing one is reported already.
  if (!all_layers_read) return d;
  const auto passive =
      std::count_if(d.layers.begin(), d.layers.end(), [](const Layer& l) { return !l.piezo; });
  const auto active = static_cast<long>(d.layers.size()) - passive;
  if (passive == 0) r.fail("layers", "needs a passive (non-piezo) plate layer");
  // A plate without a piezo layer is passive: statics and modes only (the lumped
  // stage, which needs a drive, refuses it).
  (void)active;
  double plate_radius = 0.0;
  for (const Layer& l : d.layers)
    if (!l.piezo) plate_radius = std::max(plate_radius, l.radius);
  for (std::size_t i = 0; i < d.layers.size(); ++i) {
    if (d.layers[i].piezo && d.layers[i].radius > plate_radius)
      throw InputError(indexed("diaphragm.layers", i) + ".radius",
                       "piezo layer radius " + format_si(d.layers[i].radius * 1e3) +
                           " mm is larger than the plate radius " + format_si(plate_radius * 1e3) +
                           " mm",
                       radius_where[i]);
  }
  return d;
}

// One beam segment of a tether arm: {length, width, turn}.
meshes::BeamSegment read_segment(const YAML::Node& node, const std::string& path,
                                 const Context& ctx) {
  const MapReader s(node, path, ctx, {"length", "width", "turn"});
  meshes::BeamSegment b;
  b.length = s.positive("length", Dimension::length());
  b.width = s.positive("width", Dimension::length());
  b.turn_degrees =
      s.optional_quantity("turn", Dimension::angle()).value_or(0.0) * 180.0 / std::numbers::pi;
  return b;
}

std::vector<meshes::BeamSegment> read_segments(const MapReader& r, const Context& ctx) {
  std::vector<meshes::BeamSegment> segments;
  const YAML::Node list = r.sequence("segments");
  if (list.size() == 0) r.fail("segments", "needs at least one beam segment");
  for (std::size_t k = 0; k < list.size(); ++k)
    segments.push_back(read_segment(list[k], indexed(r.field("segments"), k), ctx));
  return segments;
}

// The tether planform (Section 3.2.5): `arms: N` identical arms at equal angles
// with one `segments` list, or `arms:` as a list of {root_angle, root_radius,
// segments}. The geometry is checked here, so a bad arm is reported with the
// tether's file location.
meshes::TetheredValvePlanform read_tether(const MapReader& valve, const Valve& v,
                                          const Context& ctx) {
  const MapReader t(valve.required("tether"), valve.field("tether"), ctx,
                    {"arms", "first_arm_angle", "segments", "mesh_size"});
  meshes::TetheredValvePlanform planform;
  const YAML::Node arms = t.required("arms");
  if (arms.IsSequence()) {
    if (t.has("segments") || t.has("first_arm_angle"))
      t.fail("arms", "a list of arms carries its own segments and angles");
    planform.plate_radius = v.plate_radius;
    planform.seat_hole_radius = v.seat_hole_radius;
    for (std::size_t k = 0; k < arms.size(); ++k) {
      const MapReader a(arms[k], indexed(t.field("arms"), k), ctx,
                        {"root_angle", "root_radius", "segments"});
      meshes::TetherArm arm;
      arm.root_angle_degrees =
          a.quantity("root_angle", Dimension::angle()) * 180.0 / std::numbers::pi;
      arm.root_radius = a.optional_positive("root_radius", Dimension::length()).value_or(0.0);
      arm.segments = read_segments(a, ctx);
      planform.arms.push_back(std::move(arm));
    }
    if (planform.arms.empty()) t.fail("arms", "needs at least one arm");
  } else {
    const int count = t.integer("arms", 1, kMaxArms);
    const double first =
        t.optional_quantity("first_arm_angle", Dimension::angle()).value_or(std::numbers::pi / 2);
    planform = meshes::TetheredValvePlanform::symmetric(v.plate_radius, v.seat_hole_radius, count,
                                                        read_segments(t, ctx),
                                                        first * 180.0 / std::numbers::pi);
  }
  try {
    planform.validate(t.path());
  } catch (const InputError& e) {
    const auto at = ctx.device->locations.find(e.field());
    throw e.located(at != ctx.device->locations.end() ? at->second : t.where("arms"));
  }
  return planform;
}

// A vertex list [[x, y], ...] in `scale` metres per number.
std::vector<meshes::Point2> read_ring(const YAML::Node& node, const std::string& path, double scale,
                                      const Context& ctx) {
  if (!node.IsSequence())
    throw InputError(path, "expected a list of [x, y] vertices", ctx.where(node.Mark()));
  std::vector<meshes::Point2> ring;
  for (std::size_t k = 0; k < node.size(); ++k) {
    const YAML::Node v = node[k];
    const std::string f = indexed(path, k);
    if (!v.IsSequence() || v.size() != 2)
      throw InputError(f, "expected [x, y]", ctx.where(v.Mark()));
    try {
      ring.push_back({v[0].as<double>() * scale, v[1].as<double>() * scale});
    } catch (const YAML::Exception&) {
      throw InputError(f, "expected two numbers [x, y] (in the planform's unit)",
                       ctx.where(v.Mark()));
    }
  }
  return ring;
}

// A valve outline from CAD: plate disc and arms as one polygon with holes, the
// anchored outer edges listed by index (edge k joins vertex k and k+1).
meshes::PolygonValvePlanform read_outline(const MapReader& valve, const Valve& v,
                                          const Context& ctx) {
  const MapReader o(valve.required("planform"), valve.field("planform"), ctx,
                    {"unit", "outer", "holes", "anchored_edges", "mesh_size"});
  const double scale = o.positive("unit", Dimension::length());
  meshes::PolygonValvePlanform planform;
  planform.plate_radius = v.plate_radius;
  planform.seat_hole_radius = v.seat_hole_radius;
  planform.outline.outer = read_ring(o.required("outer"), o.field("outer"), scale, ctx);
  if (o.has("holes")) {
    const YAML::Node holes = o.sequence("holes");
    for (std::size_t h = 0; h < holes.size(); ++h)
      planform.outline.holes.push_back(
          read_ring(holes[h], indexed(o.field("holes"), h), scale, ctx));
  }
  const YAML::Node anchors = o.sequence("anchored_edges");
  for (std::size_t k = 0; k < anchors.size(); ++k) {
    try {
      planform.anchored_edges.push_back(anchors[k].as<int>());
    } catch (const YAML::Exception&) {
      throw InputError(indexed(o.field("anchored_edges"), k), "expected an outer-edge index",
                       ctx.where(anchors[k].Mark()));
    }
  }
  try {
    planform.validate(o.path());
  } catch (const InputError& e) {
    throw e.located(o.where("outer"));
  }
  return planform;
}

/// The CSV a table valve names under `key` (relative to the device file), with
/// its path; a missing or empty file is an error at the key.
std::pair<CsvTable, std::string> load_valve_table(const MapReader& m, const Context& ctx,
                                                  const char* key) {
  std::filesystem::path path = m.text(key);
  if (path.is_relative()) path = ctx.base_dir / path;
  if (!std::filesystem::exists(path)) m.fail(key, "file not found: " + path.string());
  CsvTable t = CsvTable::load(path.string());
  if (t.rows() == 0) m.fail(key, path.string() + " has no rows");
  return {std::move(t), path.string()};
}

/// The loss-factor table a `loss_table` valve interpolates: a CSV with the
/// columns gap_height [length], xi1 and xi2 (what `microcomp loss-factors`
/// writes), gaps increasing, every row with a fitted xi1 > 0 and a finite xi2.
void read_loss_table(const MapReader& m, const Context& ctx, ValveLumped& p) {
  if (!m.has("loss_table"))
    m.fail("flow_model",
           "'loss_table' needs the key loss_table: the loss-factor CSV "
           "(gap_height, xi1, xi2), e.g. the loss_factors.csv of "
           "`microcomp loss-factors`");
  const auto [t, path] = load_valve_table(m, ctx, "loss_table");
  for (std::size_t i = 0; i < t.rows(); ++i) {
    lumped::LossFactorPoint row{t.number_as(i, "gap_height", Dimension::length()),
                                t.number(i, "xi1"), t.number(i, "xi2")};
    if (!(std::isfinite(row.gap) && row.gap > 0.0) ||
        (!p.loss_table.empty() && row.gap <= p.loss_table.back().gap))
      throw InputError("gap_height", "must be > 0 and increase row by row", t.where(i));
    if (!(std::isfinite(row.xi1) && row.xi1 > 0.0) || !std::isfinite(row.xi2))
      throw InputError("xi1",
                       "needs a fitted xi1 > 0 and a finite xi2 (a height whose fit "
                       "failed has none: drop the row or regenerate the table)",
                       t.where(i));
    p.loss_table.push_back(row);
  }
  p.loss_table_source = path;
}

/// The Navier-Stokes flows a `flow_table` valve interpolates: the
/// valve_pressure_flow_navier_stokes.csv of `microcomp loss-factors` (columns
/// gap_height, pressure_drop, volume_flow, converged, accurate and the geometry
/// and gas of the table). Failed points are left out; the geometry must be this
/// valve's (the flow of another r1, r2 or t_v does not apply).
void read_flow_table(const MapReader& m, const Context& ctx, const Valve& v, ValveLumped& p) {
  if (!m.has("flow_table"))
    m.fail("flow_model",
           "'flow_table' needs the key flow_table: the Navier-Stokes points "
           "(valve_pressure_flow_navier_stokes.csv of `microcomp loss-factors`)");
  const auto [t, path] = load_valve_table(m, ctx, "flow_table");
  const auto same = [](double a, double b) { return std::abs(a - b) <= 1e-8 * std::abs(b); };
  const std::array<std::pair<const char*, double>, 3> geometry = {
      {{"hole_radius", v.seat_hole_radius},
       {"plate_radius", v.plate_radius},
       {"plate_thickness", v.plate_thickness}}};
  lumped::FlowTable& table = p.flow_table;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    for (const auto& [column, value] : geometry)
      if (!same(t.number_as(i, column, Dimension::length()), value))
        throw InputError(column,
                         fmt::format("the table is for {} = {} m, this valve has {} m", column,
                                     t.number_as(i, column, Dimension::length()), value),
                         t.where(i));
    table.density = t.number_as(i, "density", Dimension::density());
    table.viscosity = t.number_as(i, "viscosity", Dimension::viscosity());
    if (t.number(i, "converged") == 0.0) continue;
    if (t.number(i, "accurate") == 0.0) ++p.flow_table_inaccurate_points;
    const double h = t.number_as(i, "gap_height", Dimension::length());
    if (table.rows.empty() || !same(table.rows.back().gap, h)) table.rows.push_back({h, {}, {}});
    table.rows.back().pressure_drop.push_back(
        t.number_as(i, "pressure_drop", Dimension::pressure()));
    table.rows.back().volume_flow.push_back(
        t.number_as(i, "volume_flow", Dimension::volume() / Dimension::time()));
  }
  try {
    table.validate("flow_table");
  } catch (const InputError& e) {
    // Rows are counted per gap height and points per row, failed points left out.
    throw InputError(m.field("flow_table"), fmt::format("{}: {} {}", path, e.field(), e.message()),
                     m.where("flow_table"));
  }
  p.flow_table_source = path;
}

Valve read_valve(const YAML::Node& node, const std::string& path, const std::vector<Valve>& valves,
                 const Context& ctx);

/// Every valve of the list; one that fails is reported and left out.
std::vector<Valve> read_valves(const MapReader& top, const Context& ctx) {
  std::vector<Valve> valves;
  const YAML::Node list = top.sequence("valves");
  for (std::size_t i = 0; i < list.size(); ++i) {
    ctx.attempt([&] { valves.push_back(read_valve(list[i], indexed("valves", i), valves, ctx)); });
  }
  return valves;
}

Valve read_valve(const YAML::Node& node, const std::string& path, const std::vector<Valve>& valves,
                 const Context& ctx) {
  const MapReader r(node, path, ctx,
                    {"name", "seat_hole_radius", "plate_radius", "plate_thickness", "material",
                     "initial_gap", "tether", "planform", "model", "solid_layers", "lumped"});
  Valve v;
  v.name = r.text("name");
  ctx.problems->valve_names.insert(v.name);
  for (const Valve& other : valves)
    if (other.name == v.name) r.fail("name", "a valve named '" + v.name + "' exists already");
  v.seat_hole_radius = r.positive("seat_hole_radius", Dimension::length());
  v.plate_radius = r.positive("plate_radius", Dimension::length());
  if (v.plate_radius <= v.seat_hole_radius)
    r.fail("plate_radius", "must be larger than seat_hole_radius (the plate covers the hole)");
  v.plate_thickness = r.positive("plate_thickness", Dimension::length());
  v.material = read_material(r, "material", ctx);
  v.initial_gap = r.non_negative("initial_gap", Dimension::length());
  if (r.has("tether")) {
    v.tether = read_tether(r, v, ctx);
    const MapReader t(r.required("tether"), r.field("tether"), ctx,
                      {"arms", "first_arm_angle", "segments", "mesh_size"});
    v.tether_mesh_size = t.optional_positive("mesh_size", Dimension::length()).value_or(0.0);
  }
  if (r.has("planform")) {
    if (v.tether) r.fail("planform", "give either tether (arm chains) or planform (outline)");
    v.outline = read_outline(r, v, ctx);
    const MapReader o(r.required("planform"), r.field("planform"), ctx,
                      {"unit", "outer", "holes", "anchored_edges", "mesh_size"});
    v.tether_mesh_size = o.optional_positive("mesh_size", Dimension::length()).value_or(0.0);
  }
  const std::string model = r.text_or("model", "coarse_solid");
  if (model == "coarse_solid")
    v.structure_model = fem::ValveStructureModel::coarse_solid;
  else if (model == "plate")
    v.structure_model = fem::ValveStructureModel::plate;
  else if (model == "kirchhoff_plate")
    v.structure_model = fem::ValveStructureModel::kirchhoff_plate;
  else if (model == "solid")
    v.structure_model = fem::ValveStructureModel::solid;
  else
    r.fail("model",
           "expected 'coarse_solid', 'plate', 'kirchhoff_plate' or 'solid', got '" + model + "'");
  if (r.has("solid_layers")) v.solid_layers = r.integer("solid_layers", 1, kMaxSolidLayers);
  if (r.has("lumped")) {
    const MapReader m(
        r.required("lumped"), r.field("lumped"), ctx,
        {"stiffness", "effective_mass", "damping_ratio", "restitution", "discharge_coefficient",
         "flow_coefficient", "face_area", "orifice_diameter", "reverse_leak_coefficient",
         "flow_model", "loss_factor_viscous", "loss_factor_inertial", "loss_table", "flow_table",
         "rest_gap", "lift_stop", "use"});
    ValveLumped& p = v.lumped;
    p.stiffness = m.optional_positive("stiffness", Dimension::stiffness());
    p.effective_mass = m.optional_positive("effective_mass", Dimension::mass());
    p.damping_ratio = m.optional_in_range("damping_ratio", 0.0, 10.0);
    p.restitution = m.optional_in_range("restitution", 0.0, 1.0);
    p.discharge_coefficient = m.optional_in_range("discharge_coefficient", 1e-6, 10.0);
    p.flow_coefficient = m.optional_in_range("flow_coefficient", 1e-6, 10.0);
    p.face_area = m.optional_positive("face_area", Dimension::area());
    p.orifice_diameter = m.optional_positive("orifice_diameter", Dimension::length());
    const std::string flow = m.text_or("flow_model", "bernoulli");
    if (flow == "bernoulli")
      p.flow_model = ValveFlowModel::bernoulli;
    else if (flow == "lubrication")
      p.flow_model = ValveFlowModel::lubrication;
    else if (flow == "navier_stokes")
      p.flow_model = ValveFlowModel::navier_stokes;
    else if (flow == "loss_table")
      p.flow_model = ValveFlowModel::loss_table;
    else if (flow == "flow_table")
      p.flow_model = ValveFlowModel::flow_table;
    else
      m.fail("flow_model",
             "expected 'bernoulli', 'lubrication', 'navier_stokes', 'loss_table' or "
             "'flow_table', got '" +
                 flow + "'");
    if (p.flow_model == ValveFlowModel::loss_table)
      read_loss_table(m, ctx, p);
    else if (m.has("loss_table"))
      m.fail("loss_table", "is read only with flow_model: loss_table");
    if (p.flow_model == ValveFlowModel::flow_table)
      read_flow_table(m, ctx, v, p);
    else if (m.has("flow_table"))
      m.fail("flow_table", "is read only with flow_model: flow_table");
    p.loss_factor_viscous = m.optional_positive("loss_factor_viscous", Dimension::none());
    if (m.has("loss_factor_inertial"))
      p.loss_factor_inertial = m.quantity("loss_factor_inertial", Dimension::none());
    if (m.has("reverse_leak_coefficient"))
      p.reverse_leak_coefficient =
          m.non_negative("reverse_leak_coefficient", Dimension::leak_coefficient());
    if (m.has("rest_gap")) p.rest_gap = m.non_negative("rest_gap", Dimension::length());
    p.lift_stop = m.optional_positive("lift_stop", Dimension::length());
    if (p.lift_stop && *p.lift_stop <= p.rest_gap.value_or(v.initial_gap))
      m.fail("lift_stop", "must lie above the gap the plate rests at (" +
                              format_si(p.rest_gap.value_or(v.initial_gap)) + " m)");
    p.use = m.key_list("use", ValveLumped::kPinnable);
    if (p.pinned("discharge_coefficient") && !m.has("face_area"))
      m.fail("use", "pins 'discharge_coefficient' (the force C_d A_v): give face_area too");
  }
  return v;
}

Drive read_drive(const MapReader& stage, const Context& ctx) {
  const MapReader r(stage.required("drive"), stage.field("drive"), ctx,
                    {"voltage_amplitude", "frequency", "phase"});
  Drive d;
  d.voltage_amplitude = r.non_negative("voltage_amplitude", Dimension::voltage());
  d.frequency = r.positive("frequency", Dimension::frequency());
  d.phase = r.optional_quantity("phase", Dimension::angle()).value_or(0.0);
  return d;
}

double read_dead_volume(const MapReader& r, const Context& ctx) {
  if (r.has("dead_volume") && r.has("dead_volume_parts"))
    r.fail("dead_volume_parts", "give dead_volume or dead_volume_parts, not both");
  if (!r.has("dead_volume_parts")) return r.positive("dead_volume", Dimension::volume());
  // Dead volume from geometry: cylindrical holes and recesses, V = sum pi r^2 L.
  const YAML::Node parts = r.sequence("dead_volume_parts");
  double total = 0.0;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const MapReader p(parts[i], indexed(r.field("dead_volume_parts"), i), ctx,
                      {"name", "radius", "length"});
    const double radius = p.positive("radius", Dimension::length());
    const double length = p.positive("length", Dimension::length());
    total += std::numbers::pi * radius * radius * length;
  }
  if (!(total > 0.0)) r.fail("dead_volume_parts", "needs at least one part");
  return total;
}

void read_stages(const MapReader& top, const Context& ctx, Device& device) {
  const YAML::Node list = top.sequence("stages");
  if (list.size() == 0) top.fail("stages", "needs at least one stage");
  if (list.size() > kMaxStages)
    top.fail("stages", fmt::format("{} stages: at most {} (each adds a chamber and two valves "
                                   "to every periodic solve)",
                                   list.size(), kMaxStages));
  std::vector<std::string> inlet_where(list.size());
  bool all_stages_read = true;
  for (std::size_t i = 0; i < list.size(); ++i) {
    all_stages_read &= ctx.attempt([&] {
      const MapReader r(list[i], indexed("stages", i), ctx,
                        {"name", "stroke_volume", "dead_volume", "dead_volume_parts", "inlet_valve",
                         "outlet_valve", "drive", "stroke_model", "use"});
      Stage s;
      s.name = r.text_or("name", "stage" + std::to_string(i + 1));
      s.stroke_volume = r.optional_positive("stroke_volume", Dimension::volume());
      s.dead_volume = read_dead_volume(r, ctx);
      s.use = r.key_list("use", Stage::kPinnable);
      // A pinned stroke is a kinematic stroke: without a stroke_model it selects the
      // constant one; the diaphragm models make their own stroke.
      const bool pinned_stroke = s.pinned("stroke_volume");
      const std::string stroke = r.text_or("stroke_model", pinned_stroke ? "constant" : "dynamic");
      if (stroke == "constant")
        s.stroke_model = StrokeModel::constant;
      else if (stroke == "diaphragm")
        s.stroke_model = StrokeModel::diaphragm;
      else if (stroke == "dynamic")
        s.stroke_model = StrokeModel::dynamic;
      else
        r.fail("stroke_model",
               "expected 'constant', 'diaphragm' or 'dynamic', got '" + stroke + "'");
      if (pinned_stroke && s.stroke_model != StrokeModel::constant)
        r.fail("use", "stroke_volume can be pinned only with stroke_model: constant (the " +
                          stroke + " model makes its own stroke)");
      auto valve_ref = [&](const char* key) {
        const std::string name = r.text(key);
        if (!device.find_valve(name) && ctx.problems->valve_list_read &&
            !ctx.problems->valve_names.contains(name))
          r.fail(key, "no valve named '" + name + "' under valves");
        return name;
      };
      if (r.has("inlet_valve")) s.inlet_valve = valve_ref("inlet_valve");
      s.outlet_valve = valve_ref("outlet_valve");
      inlet_where[i] = r.where("inlet_valve");
      s.drive = read_drive(r, ctx);
      device.stages.push_back(std::move(s));
    });
  }
  // The wiring checks pair stage i with interconnect i: they need every stage.
  if (!all_stages_read) return;

  const std::size_t gaps = device.stages.size() - 1;
  device.interconnects.assign(gaps, Interconnect{});
  if (top.has("interconnects")) {
    const YAML::Node ic = top.sequence("interconnects");
    if (ic.size() != gaps)
      top.fail("interconnects", "needs one entry per gap between stages (" + std::to_string(gaps) +
                                    "), got " + std::to_string(ic.size()));
    for (std::size_t j = 0; j < gaps; ++j) {
      const MapReader r(ic[j], indexed("interconnects", j), ctx, {"config", "volume"});
      const std::string config = r.text("config");
      if (config == "A") {
        device.interconnects[j].config = InterconnectConfig::A;
        if (r.has("volume")) r.fail("volume", "configuration A has no interconnect volume");
      } else if (config == "B") {
        device.interconnects[j].config = InterconnectConfig::B;
        device.interconnects[j].volume = r.positive("volume", Dimension::volume());
      } else {
        r.fail("config", "expected 'A' (one valve) or 'B' (plenum with a valve each side)");
      }
    }
  }
  // Valve wiring: stage 1 needs an inlet valve; in config A the upstream stage's
  // outlet valve feeds the next stage directly, in config B each side has one.
  for (std::size_t i = 0; i < device.stages.size(); ++i) {
    const bool fed_directly = i > 0 && device.interconnects[i - 1].config == InterconnectConfig::A;
    const std::string field = indexed("stages", i) + ".inlet_valve";
    if (fed_directly && !device.stages[i].inlet_valve.empty())
      throw InputError(field,
                       "in configuration A the previous stage's outlet valve feeds this stage; "
                       "remove inlet_valve or make the interconnect config B",
                       inlet_where[i]);
    if (!fed_directly && device.stages[i].inlet_valve.empty())
      throw InputError(field, "missing required key", inlet_where[i]);
  }
}

physics::Gas read_gas(const MapReader& top, const Context& ctx, std::string& name) {
  const MapReader r(top.required("gas"), "gas", ctx,
                    {"name", "viscosity", "density", "polytropic_index", "ambient_pressure"});
  physics::Gas g;
  name = r.text_or("name", "air");
  g.viscosity = r.positive("viscosity", Dimension::viscosity());
  g.density = r.positive("density", Dimension::density());
  g.polytropic_index = r.quantity("polytropic_index", Dimension::none());
  if (!(g.polytropic_index >= 1.0 && g.polytropic_index <= 2.0))
    r.fail("polytropic_index", "must be in [1, 2] (1 isothermal, 1.4 adiabatic air), got " +
                                   format_si(g.polytropic_index));
  g.ambient_pressure = r.positive("ambient_pressure", Dimension::pressure());
  return g;
}

Measured read_measured(const MapReader& top, const Context& ctx) {
  Measured m;
  if (!top.has("measured")) return m;
  const MapReader r(top.required("measured"), "measured", ctx,
                    {"max_pressure_rise", "max_flow", "frequency_at_max_pressure", "curves"});
  m.max_pressure_rise = r.optional_positive("max_pressure_rise", Dimension::pressure());
  m.frequency_at_max_pressure =
      r.optional_positive("frequency_at_max_pressure", Dimension::frequency());
  m.max_flow = r.optional_positive("max_flow", Dimension::mass_flow());
  if (r.has("curves")) {
    const YAML::Node list = r.sequence("curves");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const MapReader c(list[i], indexed("measured.curves", i), ctx, {"kind", "path"});
      MeasuredCurve curve;
      curve.kind = c.text("kind");
      if (curve.kind != "performance")
        c.fail("kind", "expected 'performance' (flow vs back pressure), got '" + curve.kind + "'");
      curve.path = c.text("path");
      if (curve.path.is_relative()) curve.path = ctx.base_dir / curve.path;
      if (!ctx.base_dir.empty() || curve.path.is_absolute()) {
        if (!std::filesystem::exists(curve.path))
          c.fail("path", "file not found: " + curve.path.string());
      }
      m.curves.push_back(std::move(curve));
    }
  }
  return m;
}

FrequencySweep read_frequency_sweep(const MapReader& top, const Context& ctx) {
  FrequencySweep sweep;
  if (!top.has("frequency_sweep")) return sweep;
  const MapReader r(top.required("frequency_sweep"), "frequency_sweep", ctx,
                    {"from", "to", "points", "refine_rounds"});
  sweep.from = r.optional_positive("from", Dimension::frequency());
  sweep.to = r.optional_positive("to", Dimension::frequency());
  if (sweep.from && sweep.to && !(*sweep.from < *sweep.to))
    r.fail("to", "must be above from (" + format_si(*sweep.from) + " Hz), got " +
                     format_si(*sweep.to) + " Hz");
  if (r.has("points")) sweep.points = r.integer("points", 2, 200);
  if (r.has("refine_rounds")) sweep.refine_rounds = r.integer("refine_rounds", 0, 6);
  return sweep;
}

/// Why `name` cannot name a device, or "" if it can. The name becomes the
/// default results folder (results/<name>), so it is a plain file name: letters,
/// digits and "-_.", not starting with a dot, at most 128 characters.
std::string device_name_problem(const std::string& name) {
  if (name.empty()) return "the device name is empty";
  if (name.size() > 128)
    return "the name is " + std::to_string(name.size()) + " characters long (at most 128)";
  if (name.front() == '.') return "'" + name + "' starts with a dot (a hidden name)";
  for (char c : name) {
    const bool allowed = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                         (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.';
    if (allowed) continue;
    const std::string shown =
        (c > ' ' && c < 127) ? std::string("'") + c + "'"
                             : "character code " + std::to_string(static_cast<unsigned char>(c));
    return "holds " + shown +
           "; a device name uses letters, digits and -_. only (it names "
           "the results folder)";
  }
  return "";
}

/// The top-level blocks, each read on its own: a problem in one does not hide
/// those of the others.
void read_blocks(const YAML::Node& root, const Context& ctx, Device& device) {
  const MapReader top(root, "", ctx,
                      {"schema", "name", "description", "diaphragm", "valves", "stages",
                       "interconnects", "gas", "measured", "frequency_sweep"});
  ctx.attempt([&] {
    device.schema = top.integer("schema", 1, 1);
    if (device.schema != 1)
      top.fail("schema", "this microcomp reads schema 1, got " + std::to_string(device.schema));
  });
  ctx.attempt([&] {
    device.name = top.text("name");
    if (const std::string problem = device_name_problem(device.name); !problem.empty())
      top.fail("name", problem);
  });
  ctx.attempt([&] { device.description = top.text_or("description", ""); });
  ctx.attempt([&] { device.diaphragm = read_diaphragm(top, ctx); });
  ctx.problems->valve_list_read = ctx.attempt([&] { device.valves = read_valves(top, ctx); });
  ctx.attempt([&] { read_stages(top, ctx, device); });
  ctx.attempt([&] { device.gas = read_gas(top, ctx, device.gas_name); });
  ctx.attempt([&] { device.measured = read_measured(top, ctx); });
  ctx.attempt([&] { device.frequency_sweep = read_frequency_sweep(top, ctx); });
}

}  // namespace

double Diaphragm::plate_radius() const {
  double r = 0.0;
  for (const Layer& l : layers) r = std::max(r, l.radius);
  return r;
}

bool Diaphragm::has_piezo_layer() const {
  return std::any_of(layers.begin(), layers.end(), [](const Layer& l) { return l.piezo; });
}

bool ValveLumped::pinned(std::string_view key) const {
  return std::find(use.begin(), use.end(), key) != use.end();
}

bool Stage::pinned(std::string_view key) const {
  return std::find(use.begin(), use.end(), key) != use.end();
}

const Valve* Device::find_valve(std::string_view valve_name) const {
  for (const Valve& v : valves)
    if (v.name == valve_name) return &v;
  return nullptr;
}

std::string Device::location_of(const std::string& field) const {
  // A solver names a field without the device prefix ("layers[1].thickness");
  // try the exact path, then any recorded path ending in it.
  if (auto it = locations.find(field); it != locations.end()) return it->second;
  for (const auto& [path, where] : locations)
    if (path.size() > field.size() && path.ends_with("." + field)) return where;
  return source;
}

Device parse_device(std::string_view yaml_text, const std::string& display_name,
                    const std::filesystem::path& base_dir) {
  Device device;
  device.source = display_name;
  device.text = std::string(yaml_text);
  Problems problems;
  const Context ctx{display_name, base_dir, &device, &problems};
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::ParserException& e) {
    throw InputError("", "YAML syntax error: " + e.msg, ctx.where(e.mark));
  }
  if (!root || root.IsNull()) throw InputError("", "the device file is empty", display_name);
  read_blocks(root, ctx, device);
  if (problems.found.size() == 1) throw problems.found.front();
  if (!problems.found.empty()) {
    // A file that is not a device file at all can have thousands of problems;
    // the first ones tell the user what to fix.
    constexpr std::size_t kMaxReported = 20;
    if (problems.found.size() > kMaxReported) {
      const std::size_t more = problems.found.size() - kMaxReported;
      problems.found.erase(problems.found.begin() + kMaxReported, problems.found.end());
      problems.found.emplace_back("", fmt::format("and {} more problems not shown", more),
                                  display_name);
    }
    throw InputErrors(std::move(problems.found));
  }
  return device;
}

Device load_device(const std::filesystem::path& path) {
  return parse_device(read_input_file(path, "device file"), path.string(),
                      path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path());
}

Device default_device() {
  const auto text = embedded_file("validation/devices/le-single-stage.yaml");
  // Built into the binary by CMake: its absence is a build error, not user input.
  if (!text) throw std::logic_error("built-in device file missing from the build");
  Device d = parse_device(*text, "<built-in le-single-stage.yaml>", {});
  return d;
}

}  // namespace microcomp::pipeline
