#include "microcomp/pipeline/design.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <nlopt.hpp>
#include <span>
#include <sstream>

#include "extract/lumped_inputs.hpp"
#include "microcomp/core/errors.hpp"
#include "microcomp/core/interrupt.hpp"
#include "microcomp/lumped/performance.hpp"
#include "microcomp/lumped/theory.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/input_file.hpp"
#include "microcomp/pipeline/output.hpp"
#include "microcomp/pipeline/results.hpp"
#include "microcomp/pipeline/suggest.hpp"
#include "microcomp/pipeline/units.hpp"
#include "sweep_internal.hpp"
#include "yaml_location.hpp"

namespace microcomp::pipeline {
namespace {

constexpr int kMaxStages = 16;         // the device file's own bound
constexpr int kMaxEvaluations = 5000;  // per start: beyond it the search is not converging
/// A candidate that failed (geometry the chain refuses, no periodic state): a
/// margin below any a working design has, so the search moves away from it.
constexpr double kFailedMargin = -1e3;

constexpr std::array<const char*, 2> kTargetKeys = {"pressure_ratio", "flow"};
constexpr std::array<const char*, 3> kSearchKeys = {"starts", "evaluations", "seed"};

std::string unknown(const std::string& key, std::span<const char* const> allowed,
                    const YAML::Node& block) {
  return unknown_key(key, allowed, [&](const char* a) { return static_cast<bool>(block[a]); })
      .message;
}

/// target: {pressure_ratio, flow}; stages: [...]; search: {starts, evaluations, seed}.
void read_design_keys(const YAML::Node& root, const std::string& file, Design& d,
                      std::vector<InputError>& problems) {
  auto attempt = [&](auto&& read) {
    try {
      read();
    } catch (const InputError& e) {
      problems.push_back(e);
    }
  };
  auto whole = [&](const YAML::Node& n, const std::string& field, int lo, int hi) {
    int v = 0;
    try {
      v = n.as<int>();
    } catch (const YAML::Exception&) {
      throw InputError(field, "expected a whole number", where(file, n));
    }
    if (v < lo || v > hi)
      throw InputError(field, fmt::format("must be in {}..{}", lo, hi), where(file, n));
    return v;
  };
  attempt([&] {
    const YAML::Node t = root["target"];
    if (!t || !t.IsMap())
      throw InputError("target", "expected {pressure_ratio, flow}", where(file, t ? t : root));
    for (const auto& e : t)
      if (const std::string k = e.first.as<std::string>(); k != "pressure_ratio" && k != "flow")
        throw InputError("target." + k, unknown(k, kTargetKeys, t), where(file, e.first));
    if (!t["pressure_ratio"])
      throw InputError("target.pressure_ratio", "missing (P_out / P_in, e.g. 4)", where(file, t));
    const Quantity r = parse_quantity(t["pressure_ratio"].Scalar());
    if (!(r.dimension == Dimension::none()) || !(r.value > 1.0) || r.value > 1e3)
      throw InputError("target.pressure_ratio", "must be a ratio in (1, 1000]",
                       where(file, t["pressure_ratio"]));
    d.target.pressure_ratio = r.value;
    if (t["flow"]) {
      const Quantity q = parse_quantity(t["flow"].Scalar());
      if (!(q.dimension == Dimension::mass_flow()) || q.value < 0.0)
        throw InputError("target.flow", "expected a mass flow >= 0 (e.g. '5 sccm', '1e-7 kg/s')",
                         where(file, t["flow"]));
      d.target.mass_flow = q.value;
    }
  });
  attempt([&] {
    const YAML::Node s = root["stages"];
    if (!s) return;
    if (!s.IsSequence() || s.size() == 0)
      throw InputError("stages", "expected a list of stage counts, e.g. [1, 2, 3]", where(file, s));
    for (std::size_t k = 0; k < s.size(); ++k) {
      const int n = whole(s[k], fmt::format("stages[{}]", k), 1, kMaxStages);
      if (std::find(d.stage_counts.begin(), d.stage_counts.end(), n) != d.stage_counts.end())
        throw InputError(fmt::format("stages[{}]", k), "is listed twice", where(file, s[k]));
      d.stage_counts.push_back(n);
    }
  });
  attempt([&] {
    const YAML::Node s = root["search"];
    if (!s) return;
    if (!s.IsMap())
      throw InputError("search", "expected {starts, evaluations, seed}", where(file, s));
    for (const auto& e : s) {
      const std::string k = e.first.as<std::string>();
      if (k == "starts")
        d.search.starts = whole(e.second, "search.starts", 1, 64);
      else if (k == "evaluations")
        d.search.evaluations = whole(e.second, "search.evaluations", 2, kMaxEvaluations);
      else if (k == "seed")
        d.search.seed = static_cast<std::uint64_t>(whole(e.second, "search.seed", 0, 1 << 30));
      else
        throw InputError("search." + k, unknown(k, kSearchKeys, s), where(file, e.first));
    }
  });
}

// ---- the search -------------------------------------------------------------

/// Inputs mapped to [0, 1]: logarithmically for a positive range over a decade
/// or more (a thickness from 10 um to 1 mm), else linearly.
struct InputScale {
  double lo = 0.0, hi = 1.0;
  bool log = false;
  double to_si(double u) const { return log ? lo * std::pow(hi / lo, u) : lo + (hi - lo) * u; }
  double to_unit(double x) const {
    const double u = log ? std::log(x / lo) / std::log(hi / lo) : (x - lo) / (hi - lo);
    return std::clamp(u, 0.0, 1.0);
  }
};

std::vector<InputScale> scales_of(const Study& space) {
  std::vector<InputScale> s;
  for (const StudyInput& in : space.inputs) {
    const double lo = in.distribution->a, hi = in.distribution->b;
    s.push_back({lo, hi, lo > 0.0 && hi >= 10.0 * lo});
  }
  return s;
}

/// The quasi-static volume swing and compliances of a lumped stage.
struct StageCompliances {
  double stroke = 0.0;        // m^3 peak to peak
  double per_pascal = 0.0;    // m^3/Pa, C_P
  double drive_volume = 0.0;  // m^3, C_E U_a
};

StageCompliances compliances_of(const lumped::Stage& s) {
  switch (s.stroke_model) {
    case lumped::StrokeModel::constant:
      return {s.stroke_volume, 0.0, 0.0};
    case lumped::StrokeModel::diaphragm:
      return {2.0 * s.electrical_compliance * s.drive_amplitude, s.pressure_compliance,
              s.electrical_compliance * s.drive_amplitude};
    case lumped::StrokeModel::dynamic:
      return {2.0 * s.modal_electrical_compliance() * s.drive_amplitude,
              s.modal_pressure_compliance(), s.modal_electrical_compliance() * s.drive_amplitude};
  }
  return {};
}

DesignLimits limits_of(const lumped::Compressor& c) {
  DesignLimits l;
  std::vector<lumped::ChamberVolumes> chambers;
  double blocking_sum = 0.0;
  for (const lumped::Stage& s : c.stages) {
    const StageCompliances q = compliances_of(s);
    // The rise at which the chamber pressure's bulge C_P dP cancels the drive's C_E U_a.
    const double pb = q.per_pascal > 0.0 ? q.drive_volume / q.per_pascal : 0.0;
    l.blocking_pressure.push_back(pb);
    blocking_sum += pb;
    chambers.push_back({q.stroke, s.dead_volume});
    l.stroke_volume.push_back(q.stroke);
  }
  std::vector<double> interconnects = c.interconnect_volumes;
  interconnects.resize(c.stages.size() > 0 ? c.stages.size() - 1 : 0, 0.0);
  l.dead_volume_ratio = lumped::stage_pressure_ratios_with_interconnects(chambers, interconnects,
                                                                         c.gas.polytropic_index);
  l.polytropic_index = c.gas.polytropic_index;
  l.ambient_pressure = c.gas.ambient_pressure;
  l.dead_volume_ceiling = 1.0;
  for (double r : l.dead_volume_ratio) l.dead_volume_ceiling *= r;
  const bool every_stage_blocks = std::all_of(
      l.blocking_pressure.begin(), l.blocking_pressure.end(), [](double p) { return p > 0.0; });
  l.blocking_ceiling = every_stage_blocks ? 1.0 + blocking_sum / c.gas.ambient_pressure : 0.0;
  return l;
}

/// Runs one candidate: its device through the chain into the lumped model, then
/// the zero-flow pressure search or one periodic solve at the target ratio.
struct Evaluator {
  const Design& design;
  int stage_count;
  std::vector<InputScale> scales;

  std::string device_text(const std::vector<double>& si) const {
    return candidate_device(design, stage_count, si);
  }

  DesignEvaluation evaluate(const std::vector<double>& si) const {
    DesignEvaluation e;
    e.inputs = si;
    try {
      const Device device =
          parse_device(device_text(si), "design candidate", design.space.base_dir);
      Progress quiet(false);
      const LumpedModel lm = derive_lumped_model(device, design.space.extract, quiet);
      e.stages = static_cast<int>(lm.compressor.stages.size());
      const double p0 = lm.compressor.gas.ambient_pressure;
      if (design.target.mass_flow == 0.0) {
        const lumped::MaxPressureResult r = lumped::max_pressure_rise(lm.compressor);
        if (!r.converged) throw SolverError("zero-flow pressure search", r.message);
        e.pressure_ratio = r.pumps_forward ? r.max_pressure_ratio : 1.0;
        e.margin = e.pressure_ratio / design.target.pressure_ratio - 1.0;
      } else {
        const double back = (design.target.pressure_ratio - 1.0) * p0;
        const lumped::OperatingPoint op = lumped::solve_periodic(lm.compressor, back);
        if (!op.converged) throw SolverError("periodic solve at the target ratio", op.message);
        e.pressure_ratio = op.pressure_ratio;
        e.mass_flow = op.outlet_mass_flow;
        e.margin = e.mass_flow / design.target.mass_flow - 1.0;
      }
      e.ok = true;
      e.limits = limits_of(lm.compressor);
    } catch (const InputErrors& many) {
      e.error = many.what();
    } catch (const Interrupted&) {
      throw;  // the user stops the search, not this candidate
    } catch (const std::exception& ex) {
      e.error = ex.what();
    }
    if (!e.ok) e.margin = kFailedMargin;
    return e;
  }
};

/// The largest stage count the design searches (at least the base device's).
int most_stages(const Design& d) {
  const int listed = *std::max_element(d.stage_counts.begin(), d.stage_counts.end());
  const YAML::Node base = YAML::Load(d.space.base_device_text);
  return std::max(listed, static_cast<int>(base["stages"].size()));
}

/// The starts of one stage count: the base device's values (a later stage's
/// from its copy of the last, clamped into the bounds), then a Latin hypercube
/// over the bounds.
std::vector<std::vector<double>> start_points(const Design& d,
                                              const std::vector<InputScale>& scales) {
  std::vector<std::vector<double>> starts;
  std::vector<double> base;
  const std::string most = with_stage_count(d.space.base_device_text, most_stages(d));
  for (std::size_t j = 0; j < d.space.inputs.size(); ++j) {
    double x = parse_quantity(device_value(most, d.space.inputs[j].path)).value;
    base.push_back(scales[j].to_unit(x));
  }
  starts.push_back(base);
  if (d.search.starts > 1) {
    Study lhs = d.space;
    lhs.base_device_text = most;  // every input's path reaches a value there
    lhs.sampling = Sampling::latin_hypercube;
    lhs.samples = d.search.starts - 1;
    lhs.seed = d.search.seed;
    // Unit-cube coordinates, mapped to the inputs by their scales.
    for (StudyInput& in : lhs.inputs) {
      in.distribution = InputDistribution{InputDistribution::Kind::uniform, 0.0, 1.0};
      in.unit.clear();
      in.unit_scale = 1.0;
    }
    for (const StudyPoint& p : study_points(lhs)) starts.push_back(p.input_values);
  }
  return starts;
}

/// One start's local search (NLopt subplex on the unit cube), every evaluation kept.
std::vector<DesignEvaluation> search_from(const Evaluator& ev, const std::vector<double>& start,
                                          int start_index, const std::function<void()>& evaluated) {
  std::vector<DesignEvaluation> trail;
  auto to_si = [&](const std::vector<double>& u) {
    std::vector<double> si;
    for (std::size_t j = 0; j < u.size(); ++j) si.push_back(ev.scales[j].to_si(u[j]));
    return si;
  };
  auto record = [&](const std::vector<double>& u) {
    DesignEvaluation e = ev.evaluate(to_si(u));
    e.start = start_index;
    trail.push_back(e);
    evaluated();
    return e.margin;
  };
  const std::size_t n = start.size();
  if (n == 0) {  // only the stage count varies
    record(start);
    return trail;
  }
  nlopt::opt opt(nlopt::LN_SBPLX, static_cast<unsigned>(n));
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_initial_step(std::vector<double>(n, 0.15));
  opt.set_maxeval(ev.design.search.evaluations);
  // The lumped model's periodic state is converged to ~1e-5: margins closer
  // than that are noise, and inputs within 1e-3 of the range are one design.
  opt.set_ftol_abs(1e-4);
  opt.set_xtol_abs(1e-3);
  // NLopt turns an exception in the objective into a bare failure: a stop the
  // user asked for is kept here, the search told to stop, and it is rethrown.
  std::exception_ptr stopped;
  using Objective = std::function<double(const std::vector<double>&)>;
  Objective objective = [&](const std::vector<double>& u) {
    try {
      return record(u);
    } catch (const Interrupted&) {
      stopped = std::current_exception();
      opt.force_stop();
      return kFailedMargin;
    }
  };
  opt.set_max_objective([](const std::vector<double>& u, std::vector<double>&,
                           void* data) { return (*static_cast<Objective*>(data))(u); },
                        &objective);
  std::vector<double> u = start;
  double best = 0.0;
  try {
    opt.optimize(u, best);
  } catch (const nlopt::roundoff_limited&) {
    // converged as far as the objective's noise allows: the trail holds the best
  } catch (const nlopt::forced_stop&) {
    if (!stopped) throw;
  }
  if (stopped) std::rethrow_exception(stopped);
  return trail;
}

const DesignEvaluation& best_of(const std::vector<DesignEvaluation>& es) {
  return *std::max_element(es.begin(), es.end(),
                           [](const auto& a, const auto& b) { return a.margin < b.margin; });
}

void diagnose(const Design& d, DesignResult& r) {
  const std::vector<InputScale> scales = scales_of(d.space);
  for (std::size_t j = 0; j < d.space.inputs.size(); ++j) {
    const double u = scales[j].to_unit(r.best.inputs[j]);
    if (u <= 1e-3 || u >= 1.0 - 1e-3)
      r.inputs_at_bounds.push_back(
          fmt::format("{} at its {} bound", d.space.inputs[j].path, u <= 1e-3 ? "lower" : "upper"));
  }
  const DesignLimits& l = r.best.limits;
  const double achieved = r.best.pressure_ratio;
  const int n = r.best.stages;
  const bool blocking_binds =
      l.blocking_ceiling > 0.0 && l.blocking_ceiling < l.dead_volume_ceiling;
  const double ceiling = blocking_binds ? l.blocking_ceiling : l.dead_volume_ceiling;
  if (blocking_binds)
    r.active_limit = fmt::format(
        "the diaphragms' blocking pressure: {:.3g} kPa over {} stage{} puts the quasi-static "
        "zero-flow ratio near {:.4g}, below the dead volume's {:.4g}",
        (l.blocking_ceiling - 1.0) * l.ambient_pressure / 1e3, n, n > 1 ? "s" : "",
        l.blocking_ceiling, l.dead_volume_ceiling);
  else
    r.active_limit = fmt::format(
        "the dead volume: ((V_s + V_d)/V_d)^n over {} stage{} caps the zero-flow ratio at "
        "{:.4g}{}",
        n, n > 1 ? "s" : "", l.dead_volume_ceiling,
        l.blocking_ceiling > 0.0
            ? fmt::format(", below the blocking pressure's {:.4g}", l.blocking_ceiling)
            : std::string());
  r.active_limit += fmt::format(
      "; the design reaches {:.4g}{}", achieved,
      achieved > ceiling ? std::string(" (above this quasi-static limit: the diaphragm's "
                                       "resonance raises its stroke at the drive)")
                         : fmt::format(", {:.0f} % of the rise it allows",
                                       100.0 * (achieved - 1.0) / (ceiling - 1.0)));
  if (r.feasible) return;
  const double target = d.target.pressure_ratio;
  const double per_stage = std::pow(std::max(achieved, 1.0), 1.0 / std::max(n, 1));
  if (per_stage > 1.0 + 1e-9)
    r.what_it_would_take.push_back(
        fmt::format("at the {:.4g} per stage this design reaches, {} stages in series", per_stage,
                    static_cast<int>(std::ceil(std::log(target) / std::log(per_stage)))));
  r.what_it_would_take.push_back(fmt::format(
      "a blocking pressure of at least {:.3g} kPa per stage over {} stage{} (now {:.3g} kPa "
      "in all): a stiffer or thicker piezo, a higher drive voltage",
      (target - 1.0) * l.ambient_pressure / n / 1e3, n, n > 1 ? "s" : "",
      l.blocking_ceiling > 0.0 ? (l.blocking_ceiling - 1.0) * l.ambient_pressure / 1e3 : 0.0));
  // Per stage by Eq. 4-1, ((V_s + V_d)/V_d)^n = target^(1/N): V_d = V_s / (r^(1/n) - 1).
  const double needed = std::pow(target, 1.0 / n);
  const double stroke = *std::min_element(l.stroke_volume.begin(), l.stroke_volume.end());
  r.what_it_would_take.push_back(fmt::format(
      "a dead volume of at most {:.3g} m^3 per stage for {:.4g} per stage at the stroke {:.3g} "
      "m^3 (Eq. 4-1, the full stroke kept against the rise)",
      stroke / (std::pow(needed, 1.0 / l.polytropic_index) - 1.0), needed, stroke));
  if (d.target.mass_flow > 0.0)
    r.what_it_would_take.push_back(fmt::format(
        "it delivers {:.4g} kg/s at the target ratio, {:.3g} % of the {:.4g} kg/s required",
        r.best.mass_flow, 100.0 * r.best.mass_flow / d.target.mass_flow, d.target.mass_flow));
}

/// How many candidates failed, and the most frequent reason (in design_evaluations.csv).
std::pair<int, std::string> failures_of(const std::vector<DesignEvaluation>& es) {
  std::map<std::string, int> reasons;
  int failed = 0;
  for (const DesignEvaluation& e : es)
    if (!e.ok) ++failed, ++reasons[e.error];
  const auto most =
      std::max_element(reasons.begin(), reasons.end(),
                       [](const auto& a, const auto& b) { return a.second < b.second; });
  return {failed, most == reasons.end() ? std::string() : most->first};
}

}  // namespace

std::string with_stage_count(const std::string& device_text, int stages) {
  YAML::Node root = YAML::Load(device_text);
  YAML::Node list = root["stages"];
  if (!list || !list.IsSequence() || list.size() == 0)
    throw InputError("stages", "the base device has no stages to copy");
  YAML::Node out(YAML::NodeType::Sequence);
  for (int k = 0; k < stages; ++k) {
    if (static_cast<std::size_t>(k) < list.size()) {
      out.push_back(YAML::Clone(list[k]));
      continue;
    }
    YAML::Node copy = YAML::Clone(list[list.size() - 1]);
    copy.remove("inlet_valve");  // the stage before feeds it through its outlet valve
    copy["name"] = fmt::format("stage{}", k + 1);
    out.push_back(copy);
  }
  root["stages"] = out;
  if (YAML::Node ic = root["interconnects"]; ic && ic.IsSequence()) {
    YAML::Node gaps(YAML::NodeType::Sequence);
    for (int k = 0; k + 1 < stages; ++k) {
      if (static_cast<std::size_t>(k) < ic.size())
        gaps.push_back(YAML::Clone(ic[k]));
      else if (ic.size() > 0)
        gaps.push_back(YAML::Clone(ic[ic.size() - 1]));
    }
    if (stages > 1 && gaps.size() > 0)
      root["interconnects"] = gaps;
    else
      root.remove("interconnects");
  }
  YAML::Emitter e;
  e << root;
  return std::string(e.c_str()) + "\n";
}

std::string candidate_device(const Design& d, int stages, const std::vector<double>& si) {
  MICROCOMP_ASSERT(si.size() == d.space.inputs.size());
  std::string text = with_stage_count(d.space.base_device_text, stages);
  const std::string base = text;
  for (std::size_t j = 0; j < si.size(); ++j) {
    const StudyInput& in = d.space.inputs[j];
    try {
      if (device_value(base, in.path).empty()) continue;
    } catch (const InputError&) {
      continue;  // a stage this count does not have: the input changes nothing here
    }
    text = set_device_value(text, in.path, written_value(si[j], in.unit, in.unit_scale));
  }
  return text;
}

namespace {

/// The largest whole number of a design file's `stages` list, read leniently before
/// the design's own reader (which reports any problem of the list): 0 if none.
int largest_listed_stage_count(std::string_view yaml_text) {
  int most = 0;
  try {
    const YAML::Node s = YAML::Load(std::string(yaml_text))["stages"];
    if (s && s.IsSequence())
      for (const auto& n : s)
        if (n.IsScalar()) most = std::max(most, std::clamp(n.as<int>(0), 0, kMaxStages));
  } catch (const YAML::Exception&) {
  }
  return most;
}

}  // namespace

Design parse_design(std::string_view yaml_text, const std::string& display_name,
                    const std::filesystem::path& base_dir) {
  Design d;
  std::vector<InputError> problems;
  try {
    d.space = parse_design_space(yaml_text, display_name, base_dir, {"target", "stages", "search"},
                                 largest_listed_stage_count(yaml_text));
  } catch (const InputErrors& many) {
    problems = many.problems();
  } catch (const InputError& one) {
    problems.push_back(one);
  }
  // The design's own keys: read even when the space had problems, so all are reported.
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception&) {
    if (problems.empty()) throw;
  }
  if (root && root.IsMap()) read_design_keys(root, display_name, d, problems);
  if (problems.size() == 1) throw problems.front();
  if (!problems.empty()) throw InputErrors(std::move(problems));
  d.name = d.space.name;
  if (d.stage_counts.empty()) {
    const YAML::Node base = YAML::Load(d.space.base_device_text);
    d.stage_counts.push_back(static_cast<int>(base["stages"].size()));
  }
  return d;
}

Design read_design(const std::filesystem::path& path) {
  return parse_design(read_input_file(path, "design file"), path.string(),
                      path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path());
}

DesignResult run_design(const Design& d, const DesignOptions& options) {
  MICROCOMP_REQUIRE(options.threads >= 1, "--threads", "must be >= 1");
  const std::vector<InputScale> scales = scales_of(d.space);
  const std::vector<std::vector<double>> starts = start_points(d, scales);
  struct Task {
    std::size_t count, start;
  };
  std::vector<Task> tasks;
  for (std::size_t c = 0; c < d.stage_counts.size(); ++c)
    for (std::size_t s = 0; s < starts.size(); ++s) tasks.push_back({c, s});
  std::vector<Evaluator> evaluators;
  for (int n : d.stage_counts) evaluators.push_back({d, n, scales});

  std::vector<std::vector<DesignEvaluation>> trails(tasks.size());
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  const int total = static_cast<int>(tasks.size()) * std::max(1, d.search.evaluations);
  auto evaluated = [&] {
    std::lock_guard<std::mutex> lock(progress_mutex);
    if (options.on_evaluation) options.on_evaluation(++done, total);
  };
  // Starts in parallel, each on one core: a start's trail does not depend on
  // how many run beside it.
  auto worker = [&] {
    for (std::size_t i = next++; i < tasks.size(); i = next++)
      trails[i] = search_from(evaluators[tasks[i].count], starts[tasks[i].start],
                              static_cast<int>(tasks[i].start), evaluated);
  };
  sweep_internal::run_on_threads(options.threads, worker);

  DesignResult r;
  for (std::size_t c = 0; c < d.stage_counts.size(); ++c) {
    std::vector<DesignEvaluation> of_count;
    for (std::size_t i = 0; i < tasks.size(); ++i)
      if (tasks[i].count == c)
        for (DesignEvaluation e : trails[i]) {
          e.stages = d.stage_counts[c];
          of_count.push_back(e);
        }
    r.evaluations.insert(r.evaluations.end(), of_count.begin(), of_count.end());
    r.best_by_stages.push_back(best_of(of_count));
  }
  // The fewest stages that meet the target; else the best margin of all.
  const auto feasible =
      std::find_if(r.best_by_stages.begin(), r.best_by_stages.end(),
                   [](const DesignEvaluation& e) { return e.ok && e.margin >= 0; });
  r.feasible = feasible != r.best_by_stages.end();
  r.best = r.feasible ? *feasible : best_of(r.best_by_stages);
  if (!r.best.ok)
    throw SolverError("design search",
                      "every candidate failed, most often: " + failures_of(r.evaluations).second);
  const auto c = static_cast<std::size_t>(
      std::find(d.stage_counts.begin(), d.stage_counts.end(), r.best.stages) -
      d.stage_counts.begin());
  r.best_device = evaluators[c].device_text(r.best.inputs);
  diagnose(d, r);
  return r;
}

void write_design_results(const Design& d, const DesignResult& r,
                          const std::filesystem::path& folder) {
  std::string csv = "stages,start";
  for (const StudyInput& in : d.space.inputs)
    csv += "," + csv_field(in.path + " [" + named_si_unit(in.dimension) + "]");
  csv += ",pressure_ratio [-],mass_flow [kg/s],margin [-],ok,error\n";
  for (const DesignEvaluation& e : r.evaluations) {
    csv += fmt::format("{},{}", e.stages, e.start);
    for (double x : e.inputs) csv += fmt::format(",{:.10g}", x);
    csv += e.ok ? fmt::format(",{:.10g},{:.10g},{:.6g},1,", e.pressure_ratio, e.mass_flow, e.margin)
                : ",,,,0," + csv_field(e.error);
    csv += "\n";
  }
  write_file(folder / "design_evaluations.csv", csv);
  write_file(folder / "best_device.yaml", r.best_device);
  auto point = [&](const DesignEvaluation& e) {
    nlohmann::ordered_json inputs = nlohmann::ordered_json::object();
    for (std::size_t j = 0; j < e.inputs.size(); ++j)
      inputs[d.space.inputs[j].path] = {{"value", e.inputs[j]},
                                        {"unit", named_si_unit(d.space.inputs[j].dimension)}};
    return nlohmann::ordered_json{
        {"stages", e.stages},       {"inputs", inputs},   {"pressure_ratio", e.pressure_ratio},
        {"mass_flow", e.mass_flow}, {"margin", e.margin}, {"ok", e.ok}};
  };
  nlohmann::ordered_json by_stages = nlohmann::ordered_json::array();
  for (const DesignEvaluation& e : r.best_by_stages) by_stages.push_back(point(e));
  const nlohmann::ordered_json j = {
      {"design", d.name},
      {"target", {{"pressure_ratio", d.target.pressure_ratio}, {"mass_flow", d.target.mass_flow}}},
      {"feasible", r.feasible},
      {"best", point(r.best)},
      {"limits",
       {{"blocking_pressure", r.best.limits.blocking_pressure},
        {"dead_volume_ratio", r.best.limits.dead_volume_ratio},
        {"blocking_ceiling", r.best.limits.blocking_ceiling},
        {"dead_volume_ceiling", r.best.limits.dead_volume_ceiling}}},
      {"active_limit", r.active_limit},
      {"inputs_at_bounds", r.inputs_at_bounds},
      {"what_it_would_take", r.what_it_would_take},
      {"best_by_stage_count", by_stages},
      {"evaluations", r.evaluations.size()},
      {"failed_evaluations", failures_of(r.evaluations).first},
      {"units", "SI"}};
  write_file(folder / "design.json", j.dump(2) + "\n");
}

std::string format_design_summary(const Design& d, const DesignResult& r) {
  std::string t = fmt::format("design {}: pressure ratio {:.4g}", d.name, d.target.pressure_ratio);
  t += d.target.mass_flow > 0.0 ? fmt::format(" at {:.4g} kg/s", d.target.mass_flow)
                                : std::string(" at zero flow");
  t += fmt::format(", {} evaluations\n", r.evaluations.size());
  if (const auto [failed, why] = failures_of(r.evaluations); failed > 0)
    t += fmt::format("  {} candidates failed, most often: {}\n", failed, why);
  for (const DesignEvaluation& e : r.best_by_stages)
    t += fmt::format("  {} stage{}: best ratio {:.5g}{}, margin {:+.3g} %{}\n", e.stages,
                     e.stages > 1 ? "s" : "", e.pressure_ratio,
                     d.target.mass_flow > 0.0 ? fmt::format(", flow {:.4g} kg/s", e.mass_flow) : "",
                     100.0 * e.margin, e.ok ? "" : " (failed: " + e.error + ")");
  t += r.feasible ? fmt::format("feasible: {} stage{}, margin {:+.3g} %\n", r.best.stages,
                                r.best.stages > 1 ? "s" : "", 100.0 * r.best.margin)
                  : fmt::format("out of reach: the best design falls {:.3g} % short\n",
                                -100.0 * r.best.margin);
  for (std::size_t j = 0; j < d.space.inputs.size(); ++j) {
    const StudyInput& in = d.space.inputs[j];
    t += fmt::format("  {} = {:.6g} {}\n", in.path, r.best.inputs[j] / in.unit_scale, in.unit);
  }
  t += "active constraint: " + r.active_limit + "\n";
  for (const std::string& b : r.inputs_at_bounds) t += "  " + b + "\n";
  if (!r.what_it_would_take.empty()) {
    t += "what it would take (any one of):\n";
    for (const std::string& w : r.what_it_would_take) t += "  " + w + "\n";
  }
  return t;
}

}  // namespace microcomp::pipeline
