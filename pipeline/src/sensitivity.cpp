#include "microcomp/pipeline/sensitivity.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "microcomp/core/errors.hpp"
#include "microcomp/pipeline/materials.hpp"
#include "microcomp/pipeline/output.hpp"
#include "microcomp/pipeline/plot.hpp"
#include "microcomp/pipeline/results.hpp"
#include "microcomp/pipeline/units.hpp"

namespace microcomp::pipeline {
namespace {

/// Keys whose values are not physical inputs of the design: names and
/// choices, counts, the mesh (a numerical setting), angles (a turn of 90 deg
/// is a topology, and 0 has no logarithm), pinned lumped values (overrides)
/// and the vertices of a planform outline (coordinates, not sizes).
const std::set<std::string>& skipped_keys() {
  static const std::set<std::string> keys = {
      "name",         "material",    "edge",         "chamber_face",    "model",
      "piezo",        "arms",        "solid_layers", "modes",           "use",
      "mesh_size",    "turn",        "phase",        "first_arm_angle", "lumped",
      "stroke_model", "inlet_valve", "outlet_valve", "planform"};
  return keys;
}

void collect(const YAML::Node& node, const std::string& path, std::vector<std::string>& out) {
  if (node.IsMap()) {
    for (const auto& entry : node) {
      const std::string key = entry.first.Scalar();
      const bool material_block = key == "material" && entry.second.IsMap();
      if (skipped_keys().contains(key) && !material_block) continue;
      collect(entry.second, path.empty() ? key : path + "." + key, out);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      collect(node[i], path + "[" + std::to_string(i) + "]", out);
  } else if (node.IsScalar()) {
    try {
      const Quantity q = parse_quantity(node.Scalar());
      const bool ratio = path.ends_with("poisson_ratio") || path.ends_with("loss_tangent");
      if (q.value != 0.0 && (!(q.dimension == Dimension::none()) || ratio)) out.push_back(path);
    } catch (const InputError&) {
      // text, not a quantity
    }
  }
}

/// The study of a sensitivity: every input a column, the outputs kept, and a
/// fingerprint text that changes with the device, the step and the outputs.
Study sensitivity_study(const std::string& device_text, const std::string& device_name,
                        const std::filesystem::path& base_dir, const SensitivityOptions& o,
                        const std::vector<std::string>& inputs) {
  Study s;
  s.name = "sensitivity";
  s.base_device_text = device_text;
  s.base_device_name = device_name;
  s.base_dir = base_dir;
  s.extract = o.extract;
  s.extract.plots = false;
  s.outputs = o.outputs;
  s.text = fmt::format(
      "sensitivity\nstep: {}\noutputs: {}\nnavier_stokes: {} fluid_structure: {} "
      "lumped: {}\ninputs:\n",
      o.step, fmt::join(o.outputs, ", "), o.extract.navier_stokes, o.extract.fluid_structure,
      o.extract.lumped);
  for (const std::string& path : inputs) {
    StudyInput in;
    in.path = path;
    in.dimension = parse_quantity(device_value(device_text, path)).dimension;
    s.text += path + "\n";
    s.inputs.push_back(in);
  }
  return s;
}

/// Perturbed points: 0 the base, then for each input x(1+h), x(1-h),
/// x(1+h/2), x(1-h/2), each written in the unit of the base value.
std::vector<StudyPoint> sensitivity_points(const Study& s, double h) {
  std::vector<double> base;
  std::vector<std::pair<std::string, double>> units;  // unit as written, SI per unit
  for (const StudyInput& in : s.inputs) {
    const std::string text = device_value(s.base_device_text, in.path);
    base.push_back(parse_quantity(text).value);
    units.push_back(written_unit(text));
  }
  std::vector<StudyPoint> points;
  auto add = [&](std::size_t j, double factor) {
    StudyPoint p;
    p.id = static_cast<int>(points.size());
    p.input_values = base;
    p.device_text = s.base_device_text;
    if (factor != 1.0) {
      const double si = base[j] * factor;
      const std::string written = written_value(si, units[j].first, units[j].second);
      p.input_values[j] = parse_quantity(written).value;
      p.device_text = set_device_value(s.base_device_text, s.inputs[j].path, written);
    }
    points.push_back(std::move(p));
  };
  add(0, 1.0);
  for (std::size_t j = 0; j < s.inputs.size(); ++j)
    for (double f : {1.0 + h, 1.0 - h, 1.0 + h / 2, 1.0 - h / 2}) add(j, f);
  return points;
}

/// S(h) and S(h/2) of one output and input from the stored points (point 0 the
/// base, then four per input), and whether the two steps agree.
Sensitivity coefficient(const Study& s, const std::vector<StudyPoint>& points,
                        const std::vector<StoredPoint>& stored, std::size_t input,
                        std::size_t output) {
  Sensitivity c;
  c.input = s.inputs[input].path;
  c.output = s.outputs[output];
  c.input_value = points[0].input_values[input];
  auto y = [&](std::size_t id) -> std::optional<double> {
    if (id >= stored.size() || stored[id].status != "ok") return std::nullopt;
    return stored[id].outputs[output];
  };
  const std::size_t first = 1 + 4 * input;
  const auto y0 = y(0), yp = y(first), ym = y(first + 1), yp2 = y(first + 2), ym2 = y(first + 3);
  if (!y0 || !yp || !ym || !yp2 || !ym2) {
    c.note = "a perturbed point failed or lacks the output (see study.csv)";
    return c;
  }
  c.output_value = *y0;
  if (*y0 == 0.0 || *yp * *ym <= 0.0 || *yp2 * *ym2 <= 0.0) {
    c.note = "the output is zero or changes sign: no logarithmic sensitivity";
    return c;
  }
  // The steps as the point files wrote them (15 digits in the base value's unit).
  auto ln_x = [&](std::size_t id) { return std::log(std::abs(points[id].input_values[input])); };
  c.coefficient =
      (std::log(std::abs(*yp)) - std::log(std::abs(*ym))) / (ln_x(first) - ln_x(first + 1));
  c.coefficient_half_step =
      (std::log(std::abs(*yp2)) - std::log(std::abs(*ym2))) / (ln_x(first + 2) - ln_x(first + 3));
  c.steps_agree = std::abs(c.coefficient - c.coefficient_half_step) <=
                  std::max(0.01 * std::abs(c.coefficient_half_step), 1e-3);
  return c;
}

}  // namespace

const std::vector<std::string>& default_sensitivity_outputs() {
  static const std::vector<std::string> names = {
      "performance.max_pressure_rise", "performance.max_mass_flow", "performance.efficiency_max",
      "performance.best_frequency_pressure"};
  return names;
}

std::string with_inline_materials(const std::string& device_text) {
  YAML::Node root = YAML::Load(device_text);
  auto inline_material = [](YAML::Node holder) {
    if (!holder["material"] || !holder["material"].IsScalar()) return;
    const auto m = find_material(holder["material"].Scalar());
    if (!m) return;  // the device reader names the problem
    YAML::Node block;
    block["name"] = m->name;
    block["youngs_modulus"] = fmt::format("{:.15g} Pa", m->youngs_modulus);
    block["poisson_ratio"] = fmt::format("{:.15g}", m->poisson_ratio);
    block["density"] = fmt::format("{:.15g} kg/m^3", m->density);
    if (m->d31) block["d31"] = fmt::format("{:.15g} m/V", *m->d31);
    if (m->permittivity) block["permittivity"] = fmt::format("{:.15g} F/m", *m->permittivity);
    if (m->loss_tangent) block["loss_tangent"] = fmt::format("{:.15g}", *m->loss_tangent);
    holder["material"] = block;
  };
  if (root["diaphragm"] && root["diaphragm"]["layers"])
    for (std::size_t i = 0; i < root["diaphragm"]["layers"].size(); ++i)
      inline_material(root["diaphragm"]["layers"][i]);
  if (root["valves"])
    for (std::size_t i = 0; i < root["valves"].size(); ++i) inline_material(root["valves"][i]);
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

std::vector<std::string> sensitivity_inputs(const std::string& device_text) {
  const YAML::Node root = YAML::Load(device_text);
  std::vector<std::string> inputs;
  for (const char* block : {"diaphragm", "valves", "stages"})
    if (root[block]) collect(root[block], block, inputs);
  return inputs;
}

SensitivityResult run_sensitivity(const std::string& device_text, const std::string& device_name,
                                  const std::filesystem::path& base_dir,
                                  const SensitivityOptions& options) {
  MICROCOMP_REQUIRE(options.step > 0.0 && options.step <= 0.2, "--step",
                    "must be in (0, 0.2] (a relative step), got " + format_number(options.step));
  MICROCOMP_REQUIRE(!options.outputs.empty(), "--outputs", "needs at least one output name");
  const std::string text = with_inline_materials(device_text);
  (void)parse_device(text, device_name, base_dir);  // the device's own problems first
  std::vector<std::string> inputs;
  for (const std::string& path : sensitivity_inputs(text))
    if (options.only.empty() ||
        std::any_of(options.only.begin(), options.only.end(),
                    [&](const std::string& p) { return path.starts_with(p); }))
      inputs.push_back(path);
  if (inputs.empty())
    throw InputError("--inputs", "selects none of the device's inputs (" +
                                     std::to_string(sensitivity_inputs(text).size()) + " in all)");
  const Study study = sensitivity_study(text, device_name, base_dir, options, inputs);
  const std::vector<StudyPoint> points = sensitivity_points(study, options.step);
  SensitivityResult result;
  result.sweep = run_sweep(study, points, options.sweep);
  if (options.sweep.mpi && options.sweep.mpi->rank() > 0) return result;
  const std::vector<StoredPoint> stored = read_stored_points(study, result.sweep.database);
  for (std::size_t k = 0; k < study.outputs.size(); ++k) {
    std::vector<Sensitivity> rows;
    for (std::size_t j = 0; j < inputs.size(); ++j)
      rows.push_back(coefficient(study, points, stored, j, k));
    std::stable_sort(rows.begin(), rows.end(), [](const Sensitivity& a, const Sensitivity& b) {
      return std::abs(a.coefficient) > std::abs(b.coefficient);
    });
    result.coefficients.insert(result.coefficients.end(), rows.begin(), rows.end());
  }
  return result;
}

void write_sensitivity_results(const SensitivityResult& result,
                               const std::filesystem::path& folder) {
  std::string csv =
      "output,rank,input,input_value,output_value,coefficient,coefficient_half_step,"
      "steps_agree,note\n";
  std::vector<std::string> outputs;
  for (const Sensitivity& c : result.coefficients)
    if (std::find(outputs.begin(), outputs.end(), c.output) == outputs.end())
      outputs.push_back(c.output);
  for (const std::string& output : outputs) {
    Table tornado{"tornado_" + file_stem(output) + ".csv",
                  {"bar", "coefficient", "coefficient_half_step"},
                  {}};
    int rank = 0;
    std::vector<std::string> names;
    for (const Sensitivity& c : result.coefficients) {
      if (c.output != output) continue;
      ++rank;
      const bool have = c.note.empty();
      csv += fmt::format("{},{},{},{:.10g},{},{},{},{},{}\n", csv_field(c.output), rank,
                         csv_field(c.input), c.input_value,
                         have ? fmt::format("{:.10g}", c.output_value) : "",
                         have ? fmt::format("{:.6g}", c.coefficient) : "",
                         have ? fmt::format("{:.6g}", c.coefficient_half_step) : "",
                         have ? (c.steps_agree ? "yes" : "no") : "", csv_field(c.note));
      if (have) {
        tornado.rows.push_back(
            {double(tornado.rows.size() + 1), c.coefficient, c.coefficient_half_step});
        names.push_back(c.input);
      }
    }
    write_csv(tornado, folder / tornado.file_name);
    PlotSpec plot;
    plot.name = "tornado_" + file_stem(output);
    plot.csv_file = tornado.file_name;
    plot.title = "d ln y / d ln x of " + output + " (inputs by |S|: sensitivity.csv)";
    plot.x_label = "normalised sensitivity d ln y / d ln x";
    plot.y_label = "";
    // A tornado: one horizontal bar per input from 0 to S(h), S(h/2) as a point.
    plot.series = {{"step h", 2, 1, "boxxyerror fs solid 0.5", "", "($2/2):1:(abs($2)/2):(0.35)"},
                   {"step h/2", 3, 1, "points pt 7", "", "3:1"}};
    plot.y_categories = names;
    render_plot(plot, folder);
  }
  write_file(folder / "sensitivity.csv", csv);
}

std::string format_sensitivity_summary(const SensitivityResult& result) {
  std::string text;
  std::string output;
  int shown = 0;
  for (const Sensitivity& c : result.coefficients) {
    if (c.output != output) {
      output = c.output;
      shown = 0;
      text += "\nd ln y / d ln x of " + output + " (step h; h/2 in brackets):\n";
    }
    if (++shown > 10) continue;
    if (!c.note.empty())
      text += fmt::format("  {:>9}  {}: {}\n", "-", c.input, c.note);
    else
      text += fmt::format("  {:>+9.4f}  {} ({:+.4f}{})\n", c.coefficient, c.input,
                          c.coefficient_half_step, c.steps_agree ? "" : ", steps disagree");
  }
  return text + fmt::format("\n{} points: {} ok, {} with an error\n", result.sweep.points,
                            result.sweep.ok, result.sweep.failed);
}

}  // namespace microcomp::pipeline
