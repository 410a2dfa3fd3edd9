#include "microcomp/pipeline/study.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <numbers>
#include <regex>
#include <set>
#include <span>
#include <sstream>

#include "microcomp/core/errors.hpp"
#include "microcomp/pipeline/design.hpp"
#include "microcomp/pipeline/device.hpp"
#include "microcomp/pipeline/embedded_files.hpp"
#include "microcomp/pipeline/input_file.hpp"
#include "microcomp/pipeline/suggest.hpp"
#include "yaml_location.hpp"

namespace microcomp::pipeline {
namespace {

/// Points a study may have: each is a full extract (seconds), so beyond this a
/// study is cluster work that should be split.
constexpr int kMaxStudyPoints = 100000;

/// The problems of one study file, kept so all are reported together.
struct StudyReader {
  std::string file;
  std::vector<InputError> problems;

  void fail(const std::string& field, const std::string& message, const YAML::Node& at) {
    problems.emplace_back(field, message, where(file, at));
  }
  template <class Read>
  void attempt(Read&& read) {
    try {
      read();
    } catch (const InputError& e) {
      problems.push_back(e);
    }
  }
  [[noreturn]] void raise(const std::string& field, const std::string& message,
                          const YAML::Node& at) const {
    throw InputError(field, message, where(file, at));
  }
  std::string scalar(const YAML::Node& node, const std::string& field) const {
    if (!node || !node.IsScalar()) raise(field, "expected a single value", node);
    return node.Scalar();
  }
  Quantity quantity(const YAML::Node& node, const std::string& field) const {
    const std::string text = scalar(node, field);
    try {
      return parse_quantity(text);
    } catch (const InputError& e) {
      raise(field, e.message(), node);
    }
  }
  /// Keeps a problem for each key not allowed; false if there was one.
  bool check_keys(const YAML::Node& node, const std::string& field,
                  std::initializer_list<const char*> allowed) {
    return check_keys(node, field, std::span<const char* const>(allowed.begin(), allowed.size()));
  }
  bool check_keys(const YAML::Node& node, const std::string& field,
                  std::span<const char* const> allowed) {
    if (!node.IsMap()) raise(field, "expected a mapping of keys to values", node);
    const std::size_t before = problems.size();
    for (const auto& entry : node) {
      const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "";
      if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }))
        fail(field.empty() ? key : field + "." + key,
             unknown_key(key, allowed, [&](const char* a) { return static_cast<bool>(node[a]); })
                 .message,
             entry.first);
    }
    return problems.size() == before;
  }
};

}  // namespace

std::pair<std::string, double> written_unit(const std::string& text) {
  const std::string buffer(text);
  char* end = nullptr;
  std::strtod(buffer.c_str(), &end);
  std::string unit(end);
  unit.erase(0, unit.find_first_not_of(' '));
  unit.erase(unit.find_last_not_of(' ') + 1);
  return {unit, parse_unit(unit).value};
}

std::string written_value(double si, const std::string& unit, double unit_scale) {
  return fmt::format("{:.15g}{}{}", si / unit_scale, unit.empty() ? "" : " ", unit);
}

namespace {

/// A value in the input's unit, as written in a point's device file.
std::string written_value(const StudyInput& input, double si) {
  return pipeline::written_value(si, input.unit, input.unit_scale);
}

void read_values(StudyReader& r, const YAML::Node& node, const std::string& field, StudyInput& in) {
  if (!node.IsSequence() || node.size() == 0)
    r.raise(field, "expected a non-empty list of values with units", node);
  for (std::size_t k = 0; k < node.size(); ++k) {
    const std::string f = field + "[" + std::to_string(k) + "]";
    const Quantity q = r.quantity(node[k], f);
    if (k == 0) {
      in.dimension = q.dimension;
      std::tie(in.unit, in.unit_scale) = written_unit(node[k].Scalar());
    } else if (!(q.dimension == in.dimension)) {
      r.raise(f,
              "is a " + q.dimension.describe() + ", the first value a " + in.dimension.describe(),
              node[k]);
    }
    in.values.push_back(node[k].Scalar());
  }
}

/// range: {from, to, count} (grid: count values, linear; sampled: uniform).
void read_range(StudyReader& r, const YAML::Node& node, const std::string& field, StudyInput& in,
                bool grid) {
  r.check_keys(node, field, {"from", "to", "count"});
  if (!node["from"] || !node["to"]) r.raise(field, "needs from and to", node);
  const Quantity from = r.quantity(node["from"], field + ".from");
  const Quantity to = r.quantity(node["to"], field + ".to");
  if (!(from.dimension == to.dimension))
    r.raise(field + ".to",
            "is a " + to.dimension.describe() + ", from a " + from.dimension.describe(),
            node["to"]);
  if (!(to.value > from.value)) r.raise(field + ".to", "must be larger than from", node["to"]);
  in.dimension = from.dimension;
  std::tie(in.unit, in.unit_scale) = written_unit(node["from"].Scalar());
  if (!grid) {
    if (node["count"]) r.raise(field + ".count", "is read only with sampling: grid", node["count"]);
    in.distribution = InputDistribution{InputDistribution::Kind::uniform, from.value, to.value};
    return;
  }
  if (!node["count"]) r.raise(field, "needs count (the number of values, >= 2)", node);
  int count = 0;
  try {
    count = node["count"].as<int>();
  } catch (const YAML::Exception&) {
    r.raise(field + ".count", "expected a whole number", node["count"]);
  }
  if (count < 2 || count > kMaxStudyPoints)
    r.raise(field + ".count", fmt::format("must be in 2..{}", kMaxStudyPoints), node["count"]);
  for (int k = 0; k < count; ++k)
    in.values.push_back(
        written_value(in, from.value + (to.value - from.value) * k / double(count - 1)));
}

/// distribution: {kind: uniform, low, high} | {kind: normal, mean, sd} |
/// {kind: log_normal, median, sigma_ln}.
void read_distribution(StudyReader& r, const YAML::Node& node, const std::string& field,
                       StudyInput& in) {
  r.check_keys(node, field, {"kind", "low", "high", "mean", "sd", "median", "sigma_ln"});
  const std::string kind = r.scalar(node["kind"], field + ".kind");
  auto need = [&](const char* a, const char* b) {
    if (!node[a] || !node[b])
      r.raise(field, fmt::format("a {} distribution needs {} and {}", kind, a, b), node);
    const Quantity qa = r.quantity(node[a], field + "." + a);
    in.dimension = qa.dimension;
    std::tie(in.unit, in.unit_scale) = written_unit(node[a].Scalar());
    return std::pair{qa, r.quantity(node[b], field + "." + b)};
  };
  InputDistribution d;
  if (kind == "uniform") {
    const auto [lo, hi] = need("low", "high");
    if (!(lo.dimension == hi.dimension) || !(hi.value > lo.value))
      r.raise(field + ".high", "must be larger than low, in the same unit dimension", node["high"]);
    d = {InputDistribution::Kind::uniform, lo.value, hi.value};
  } else if (kind == "normal") {
    const auto [mean, sd] = need("mean", "sd");
    if (!(mean.dimension == sd.dimension) || !(sd.value > 0.0))
      r.raise(field + ".sd", "must be > 0, in the unit dimension of mean", node["sd"]);
    d = {InputDistribution::Kind::normal, mean.value, sd.value};
  } else if (kind == "log_normal") {
    const auto [median, sigma] = need("median", "sigma_ln");
    if (!(median.value > 0.0)) r.raise(field + ".median", "must be > 0", node["median"]);
    if (!(sigma.dimension == Dimension::none()) || !(sigma.value > 0.0))
      r.raise(field + ".sigma_ln", "must be a number > 0 (the sigma of ln x)", node["sigma_ln"]);
    d = {InputDistribution::Kind::log_normal, median.value, sigma.value};
  } else {
    r.raise(field + ".kind", "expected uniform, normal or log_normal, got '" + kind + "'",
            node["kind"]);
  }
  in.distribution = d;
}

StudyInput read_input(StudyReader& r, const YAML::Node& node, const std::string& field,
                      Sampling sampling) {
  const bool keys_known = r.check_keys(node, field, {"path", "values", "range", "distribution"});
  StudyInput in;
  in.path = r.scalar(node["path"], field + ".path");
  const int given =
      int(bool(node["values"])) + int(bool(node["range"])) + int(bool(node["distribution"]));
  // None given because one is misspelt: the misspelling is the one problem.
  if (given == 0 && !keys_known) {
    const InputError misspelt = r.problems.back();
    r.problems.pop_back();
    throw misspelt;
  }
  if (given != 1) r.raise(field, "give exactly one of values, range or distribution", node);
  const bool grid = sampling == Sampling::grid;
  if (node["values"]) {
    if (!grid) r.raise(field + ".values", "a value list is read only with sampling: grid", node);
    read_values(r, node["values"], field + ".values", in);
  } else if (node["range"]) {
    read_range(r, node["range"], field + ".range", in, grid);
  } else {
    if (grid)
      r.raise(field + ".distribution",
              "a distribution is sampled: use sampling: latin_hypercube or monte_carlo",
              node["distribution"]);
    read_distribution(r, node["distribution"], field + ".distribution", in);
  }
  return in;
}

/// The base device: a path relative to the study file, or "built-in".
void read_base_device(StudyReader& r, const YAML::Node& node, const std::filesystem::path& dir,
                      Study& s) {
  const std::string name = r.scalar(node, "device");
  if (name == "built-in") {
    s.base_device_text = std::string(*embedded_file("validation/devices/le-single-stage.yaml"));
    s.base_device_name = "built-in";
    s.base_dir = dir;
    return;
  }
  std::filesystem::path p = name;
  if (p.is_relative()) p = dir / p;
  try {
    s.base_device_text = read_input_file(p, "base device file");
  } catch (const InputError& e) {
    r.raise("device", e.message() + ": " + p.string(), node);
  }
  s.base_device_name = p.string();
  s.base_dir = p.parent_path();
}

/// The lower Cholesky factor of a covariance matrix; a direction of zero variance
/// (a parameter with sigma 0, or two correlated exactly) gets a zero column.
std::vector<std::vector<double>> cholesky_of(const std::vector<std::vector<double>>& c) {
  const std::size_t n = c.size();
  std::vector<std::vector<double>> l(n, std::vector<double>(n, 0.0));
  for (std::size_t j = 0; j < n; ++j) {
    double d = c[j][j];
    for (std::size_t k = 0; k < j; ++k) d -= l[j][k] * l[j][k];
    if (d < -1e-12 * std::max(c[j][j], 0.0) || !std::isfinite(d))
      throw InputError("", "the covariance is not positive semi-definite");
    if (d <= 1e-14 * c[j][j]) continue;  // no variance left in this direction
    l[j][j] = std::sqrt(d);
    for (std::size_t i = j + 1; i < n; ++i) {
      double s = c[i][j];
      for (std::size_t k = 0; k < j; ++k) s -= l[i][k] * l[j][k];
      l[i][j] = s / l[j][j];
    }
  }
  return l;
}

/// The fit of a fit.json the study samples: the one named by `model` (the start
/// of its model text), or the file's only fit.
const nlohmann::json& chosen_fit(StudyReader& r, const nlohmann::json& doc,
                                 const YAML::Node& node) {
  if (!doc.is_object() || !doc.contains("fits") || !doc["fits"].is_array() || doc["fits"].empty())
    r.raise("fitted.file", "is not the fit.json of microcomp fit (no fits)", node["file"]);
  std::string models;
  for (const auto& f : doc["fits"])
    models += (models.empty() ? "'" : ", '") + f.value("model", std::string()) + "'";
  if (!node["model"]) {
    if (doc["fits"].size() > 1)
      r.raise("fitted", "the file holds several fits: name one with model (" + models + ")", node);
    return doc["fits"][0];
  }
  const std::string wanted = r.scalar(node["model"], "fitted.model");
  for (const auto& f : doc["fits"])
    if (f.value("model", std::string()).starts_with(wanted)) return f;
  r.raise("fitted.model",
          "no fit of the file has a model starting '" + wanted + "' (" + models + ")",
          node["model"]);
}

/// `fitted: {file, model, parameters: {NAME: device path}}`: the named fit
/// parameters become inputs sampled from the fit's covariance.
void read_fitted(StudyReader& r, const YAML::Node& node, const std::filesystem::path& dir,
                 Study& s) {
  r.check_keys(node, "fitted", {"file", "model", "parameters"});
  if (s.sampling == Sampling::grid)
    r.raise("fitted", "fitted parameters are sampled: use sampling: monte_carlo or latin_hypercube",
            node);
  FittedInputs f;
  f.file = r.scalar(node["file"], "fitted.file");
  std::filesystem::path p = f.file;
  if (p.is_relative()) p = dir / p;
  try {
    f.text = read_input_file(p, "fit result");
  } catch (const InputError& e) {
    r.raise("fitted.file", e.message() + ": " + p.string(), node["file"]);
  }
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(f.text);
  } catch (const nlohmann::json::exception& e) {
    r.raise("fitted.file", "is not JSON (" + std::string(e.what()) + ")", node["file"]);
  }
  const nlohmann::json& fit = chosen_fit(r, doc, node);
  f.model = fit.value("model", std::string());
  // Only a fit that converged and has a covariance says how uncertain it is.
  if (!fit.value("converged", false) || !fit.value("covariance_ok", false))
    r.raise("fitted",
            "the fit '" + f.model + "' has no covariance to sample (status " +
                fit.value("status", std::string("?")) + ")",
            node);
  const YAML::Node params = node["parameters"];
  if (!params || !params.IsMap() || params.size() == 0)
    r.raise("fitted.parameters", "expected a mapping of fit parameters to device paths", node);
  const auto& names = fit.at("correlation").at("names");
  const auto& corr = fit.at("correlation").at("matrix");
  std::vector<std::string> fitted_names;
  for (const auto& n : names) fitted_names.push_back(n.get<std::string>());
  std::vector<std::size_t> index;
  for (const auto& entry : params) {
    const std::string name = r.scalar(entry.first, "fitted.parameters");
    const std::string field = "fitted.parameters." + name;
    const auto it = std::find(fitted_names.begin(), fitted_names.end(), name);
    if (it == fitted_names.end()) {
      const auto near = nearest_name(name, fitted_names, std::max<std::size_t>(1, name.size() / 3));
      std::string list;
      for (const auto& n : fitted_names) list += (list.empty() ? "" : ", ") + n;
      r.raise(field,
              "is not a parameter of the fit (" + (near ? "did you mean '" + *near + "'? " : "") +
                  "its parameters: " + list + ")",
              entry.first);
    }
    for (const auto& b : fit.value("at_bound", nlohmann::json::array()))
      if (b.is_string() && b.get<std::string>() == name)
        r.raise(field, "is at a bound of its fit: its sigma is only indicative", entry.first);
    const auto& est = fit.at("parameters").at(name);
    StudyInput input;
    input.path = r.scalar(entry.second, field);
    input.dimension = parse_unit(est.at("unit").get<std::string>()).dimension;
    // Sampled values are written in the unit of the base device's value.
    input.unit = named_si_unit(input.dimension);
    try {
      std::tie(input.unit, input.unit_scale) =
          written_unit(device_value(s.base_device_text, input.path));
    } catch (const InputError&) {
      // A path the base device lacks: check_paths names it.
    }
    const double mean = est.at("value").get<double>(), sigma = est.at("sigma").get<double>();
    input.distribution = InputDistribution{InputDistribution::Kind::normal, mean, sigma};
    f.parameters.push_back(name);
    f.mean.push_back(mean);
    index.push_back(static_cast<std::size_t>(it - fitted_names.begin()));
    f.inputs.push_back(s.inputs.size());
    s.inputs.push_back(std::move(input));
  }
  std::vector<std::vector<double>> cov(index.size(), std::vector<double>(index.size()));
  for (std::size_t a = 0; a < index.size(); ++a)
    for (std::size_t b = 0; b < index.size(); ++b)
      cov[a][b] = s.inputs[f.inputs[a]].distribution->b * s.inputs[f.inputs[b]].distribution->b *
                  corr.at(index[a]).at(index[b]).get<double>();
  try {
    f.cholesky = cholesky_of(cov);
  } catch (const InputError& e) {
    r.raise("fitted.file", "the fit's " + e.message(), node["file"]);
  }
  s.fitted = std::move(f);
}

ExtractOptions read_skip(StudyReader& r, const YAML::Node& node) {
  ExtractOptions o;
  o.plots = false;
  if (!node) return o;
  if (!node.IsSequence()) r.raise("skip", "expected a list of stages", node);
  for (std::size_t k = 0; k < node.size(); ++k) {
    const std::string stage = r.scalar(node[k], "skip[" + std::to_string(k) + "]");
    if (stage == "navier-stokes")
      o.navier_stokes = false;
    else if (stage == "valve-fluid-structure")
      o.fluid_structure = false;
    else if (stage == "lumped")
      o.lumped = false;
    else
      r.fail("skip[" + std::to_string(k) + "]",
             "expected navier-stokes, valve-fluid-structure or lumped, got '" + stage + "'",
             node[k]);
  }
  return o;
}

/// Whether the report names every one of `outputs` (parameters.json names).
bool every_output_reported(const std::vector<std::string>& outputs, const ParameterSet& reported) {
  std::size_t found = 0;
  for (const auto& entry : reported.entries())
    found += std::count(outputs.begin(), outputs.end(), entry.first) > 0 ? 1 : 0;
  return found == outputs.size();
}

/// `stages: needed` (the default): each point runs the stages in order until
/// every output is reported; `stages: all`: every stage `skip` leaves in.
void read_stages(StudyReader& r, const YAML::Node& node, Study& s) {
  const std::string stages = node ? r.scalar(node, "stages") : "needed";
  if (stages == "needed")
    s.extract.reported_enough = [outputs = s.outputs](const ParameterSet& reported) {
      return every_output_reported(outputs, reported);
    };
  else if (stages != "all")
    r.raise("stages", "expected needed or all, got '" + stages + "'", node);
}

void read_sampling(StudyReader& r, const YAML::Node& root, Study& s) {
  const std::string sampling = root["sampling"] ? r.scalar(root["sampling"], "sampling") : "grid";
  if (sampling == "grid")
    s.sampling = Sampling::grid;
  else if (sampling == "latin_hypercube")
    s.sampling = Sampling::latin_hypercube;
  else if (sampling == "monte_carlo")
    s.sampling = Sampling::monte_carlo;
  else
    r.raise("sampling", "expected grid, latin_hypercube or monte_carlo, got '" + sampling + "'",
            root["sampling"]);
  if (s.sampling == Sampling::grid) {
    if (root["samples"]) r.raise("samples", "is read only with a sampled study", root["samples"]);
    return;
  }
  if (!root["samples"]) r.raise("samples", "a sampled study needs samples (the point count)", root);
  try {
    s.samples = root["samples"].as<int>();
  } catch (const YAML::Exception&) {
    r.raise("samples", "expected a whole number", root["samples"]);
  }
  if (s.samples < 1 || s.samples > kMaxStudyPoints)
    r.raise("samples", fmt::format("must be in 1..{}", kMaxStudyPoints), root["samples"]);
  if (root["seed"]) {
    try {
      s.seed = root["seed"].as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      r.raise("seed", "expected a whole number >= 0", root["seed"]);
    }
  }
}

void read_outputs(StudyReader& r, const YAML::Node& node, Study& s) {
  if (!node || !node.IsSequence() || node.size() == 0)
    r.raise("outputs", "expected a list of parameters.json names to keep", node);
  std::set<std::string> seen;
  for (std::size_t k = 0; k < node.size(); ++k) {
    const std::string name = r.scalar(node[k], "outputs[" + std::to_string(k) + "]");
    if (!seen.insert(name).second)
      r.raise("outputs[" + std::to_string(k) + "]", "'" + name + "' is listed twice", node[k]);
    s.outputs.push_back(name);
  }
}

// ------------------------------------------------------------- device paths

/// "valves[0].tether.segments[*].width" -> {"valves", "[0]", "tether", "segments", "[*]", "width"}.
std::vector<std::string> path_tokens(const std::string& path) {
  std::vector<std::string> tokens;
  std::string key;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const char c = path[i];
    if (c == '.' || c == '[') {
      if (!key.empty()) tokens.push_back(key);
      key.clear();
      if (c == '[') {
        const std::size_t close = path.find(']', i);
        if (close == std::string::npos) throw InputError(path, "an index '[' has no closing ']'");
        tokens.push_back(path.substr(i, close - i + 1));
        i = close;
      }
    } else {
      key += c;
    }
  }
  if (!key.empty()) tokens.push_back(key);
  if (tokens.empty()) throw InputError(path, "an empty path");
  return tokens;
}

/// What is done at each value a path reaches: the scalar node and its full path.
using LeafVisitor = std::function<void(YAML::Node, const std::string&)>;

/// Calls leaf on every scalar that tokens[k..] reach below node ("[*]": every
/// element). Throws InputError(path, ...) naming the first step that fails.
void visit_at(YAML::Node node, const std::vector<std::string>& tokens, std::size_t k,
              const std::string& done, const std::string& path, const LeafVisitor& leaf) {
  const std::string& t = tokens[k];
  const bool last = k + 1 == tokens.size();
  auto descend = [&](YAML::Node child, const std::string& at) {
    if (last) {
      if (!child.IsScalar())
        throw InputError(path, at + " is a block, not a value: the path must end at a value");
      leaf(child, at);
    } else {
      visit_at(child, tokens, k + 1, at, path, leaf);
    }
  };
  if (t.front() == '[') {
    if (!node.IsSequence())
      throw InputError(path, (done.empty() ? "the device" : done) + " is not a list");
    const std::string index = t.substr(1, t.size() - 2);
    if (index == "*") {
      for (std::size_t i = 0; i < node.size(); ++i)
        descend(node[i], done + "[" + std::to_string(i) + "]");
      return;
    }
    std::size_t i = 0;
    try {
      i = std::stoul(index);
    } catch (const std::exception&) {
      throw InputError(path, "index '" + index + "' is not a whole number or *");
    }
    if (i >= node.size())
      throw InputError(path, fmt::format("{} has {} entries, no [{}]", done, node.size(), i));
    descend(node[i], done + t);
    return;
  }
  const std::string at = done.empty() ? t : done + "." + t;
  if (!node.IsMap())
    throw InputError(path, (done.empty() ? "the device" : done) +
                               " is a single value, not a block with keys (e.g. a built-in "
                               "material name: give the material inline to vary it)");
  if (!node[t]) throw InputError(path, "the base device has no " + at);
  descend(node[t], at);
}

/// Counter-based 64-bit generator (splitmix64): the same stream on every
/// platform and library, unlike the std distributions.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return (double(next() >> 11) + 0.5) * 0x1.0p-53; }  // in (0, 1)
};

/// Standard normal quantile: Acklam's rational approximation (relative error
/// 1.15e-9) refined by one Halley step on erfc, to about 1e-15.
double standard_normal_quantile(double u) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double lo = 0.02425;
  double x = 0.0;
  if (u < lo) {
    const double q = std::sqrt(-2.0 * std::log(u));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (u <= 1.0 - lo) {
    const double q = u - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log(1.0 - u));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  const double e = 0.5 * std::erfc(-x / std::numbers::sqrt2) - u;
  const double step = e * std::sqrt(2.0 * std::numbers::pi) * std::exp(x * x / 2.0);
  return x - step / (1.0 + x * step / 2.0);
}

/// Unit-cube samples, one row per point: stratified per column with a random
/// permutation of the strata (Latin hypercube) or independent.
std::vector<std::vector<double>> unit_samples(const Study& s) {
  SplitMix64 rng{s.seed};
  const std::size_t n = static_cast<std::size_t>(s.samples), m = s.inputs.size();
  std::vector<std::vector<double>> u(n, std::vector<double>(m));
  for (std::size_t j = 0; j < m; ++j) {
    std::vector<std::size_t> strata(n);
    for (std::size_t i = 0; i < n; ++i) strata[i] = i;
    if (s.sampling == Sampling::latin_hypercube)
      for (std::size_t i = n; i > 1; --i) std::swap(strata[i - 1], strata[rng.next() % i]);
    for (std::size_t i = 0; i < n; ++i)
      u[i][j] = s.sampling == Sampling::latin_hypercube ? (double(strata[i]) + rng.uniform()) / n
                                                        : rng.uniform();
  }
  return u;
}

/// A value the solvers derive (a valve's lumped stiffness, a stage's stroke
/// volume) is used only where the device pins it with `use`: varying it
/// unpinned would give every point the same result.
void check_value_is_used(const YAML::Node& base, const std::string& path) {
  static const std::regex derived(R"(^(valves|stages)\[(\d+|\*)\]\.(lumped\.)?(\w+)$)");
  std::smatch m;
  if (!std::regex_match(path, m, derived)) return;
  const bool valve = m[1] == "valves";
  if (valve != m[3].matched) return;  // valves[i].lumped.KEY or stages[i].KEY
  const std::string key = m[4];
  const auto pinnable = [&](const auto& keys) {
    return std::any_of(keys.begin(), keys.end(), [&](const char* k) { return key == k; });
  };
  if (!(valve ? pinnable(ValveLumped::kPinnable) : pinnable(Stage::kPinnable))) return;
  const YAML::Node list = base[std::string(m[1])];
  for (std::size_t i = 0; list && list.IsSequence() && i < list.size(); ++i) {
    if (m[2] != "*" && std::to_string(i) != m[2]) continue;
    const YAML::Node block = valve ? list[i]["lumped"] : list[i];
    bool pinned = false;
    if (block && block["use"] && block["use"].IsSequence())
      for (const auto& u : block["use"]) pinned |= u.IsScalar() && u.Scalar() == key;
    if (!pinned)
      throw InputError(path,
                       fmt::format("{}[{}] derives its {} by the solvers, so a value set here "
                                   "is not used: pin it in the base device (use: [{}])",
                                   std::string(m[1]), i, key, key));
  }
}

/// The fitted parameters of one point: x = mean + L z with z_k the standard
/// normal quantiles of the point's unit samples, so x has the fit's covariance.
void sample_fitted(const FittedInputs& f, const std::vector<double>& u, std::vector<double>& si) {
  std::vector<double> z;
  for (std::size_t input : f.inputs) z.push_back(standard_normal_quantile(u[input]));
  for (std::size_t a = 0; a < f.inputs.size(); ++a) {
    double x = f.mean[a];
    for (std::size_t b = 0; b <= a; ++b) x += f.cholesky[a][b] * z[b];
    si[f.inputs[a]] = x;
  }
}

/// Every varied path reaches at least one value of the base device (a design's at
/// its largest stage count, whose later stages are copies of the last), and that
/// value has the dimension the study gives it.
void check_paths(StudyReader& r, const YAML::Node& root, const Study& s, int path_stages) {
  YAML::Node base = YAML::Load(s.base_device_text);
  if (path_stages > 0 && base["stages"] && base["stages"].IsSequence() &&
      static_cast<int>(base["stages"].size()) < path_stages)
    base = YAML::Load(with_stage_count(s.base_device_text, path_stages));
  const std::size_t varied = root["vary"] ? root["vary"].size() : 0;
  for (std::size_t k = 0; k < s.inputs.size(); ++k) {
    const StudyInput& in = s.inputs[k];
    // `vary` entries, then the fitted parameters.
    const bool fitted = k >= varied;
    const std::string field = fitted ? "fitted.parameters." + s.fitted->parameters[k - varied]
                                     : "vary[" + std::to_string(k) + "].path";
    const YAML::Node path_node =
        fitted ? root["fitted"]["parameters"][s.fitted->parameters[k - varied]]
               : root["vary"][k]["path"];
    r.attempt([&] {
      try {
        int reached = 0;
        visit_at(YAML::Clone(base), path_tokens(in.path), 0, "", in.path,
                 [&](YAML::Node leaf, const std::string& at) {
                   ++reached;
                   Quantity q;
                   try {
                     q = parse_quantity(leaf.Scalar());
                   } catch (const InputError&) {
                     throw InputError(in.path, at + " is '" + leaf.Scalar() +
                                                   "' in the base device, not a number");
                   }
                   if (!(q.dimension == in.dimension))
                     throw InputError(in.path, at + " is a " + q.dimension.describe() +
                                                   " in the base device; the study gives a " +
                                                   in.dimension.describe());
                 });
        if (reached == 0) throw InputError(in.path, "reaches no value (an empty list)");
        check_value_is_used(base, in.path);
      } catch (const InputError& e) {
        r.raise(field, e.message(), path_node);
      }
    });
  }
}

}  // namespace

double InputDistribution::quantile(double u) const {
  switch (kind) {
    case Kind::uniform:
      return a + (b - a) * u;
    case Kind::normal:
      return a + b * standard_normal_quantile(u);
    case Kind::log_normal:
      return a * std::exp(b * standard_normal_quantile(u));
  }
  return a;
}

std::string set_device_value(const std::string& device_text, const std::string& path,
                             const std::string& value) {
  YAML::Node root = YAML::Load(device_text);
  visit_at(root, path_tokens(path), 0, "", path,
           [&](YAML::Node leaf, const std::string&) { leaf = value; });
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

std::string device_value(const std::string& device_text, const std::string& path) {
  std::string value;
  visit_at(YAML::Load(device_text), path_tokens(path), 0, "", path,
           [&](YAML::Node leaf, const std::string&) {
             if (value.empty()) value = leaf.Scalar();
           });
  return value;
}

namespace {

/// A study file, or the design space of a design file: its base device, skipped
/// stages and bounded inputs, the rest (`own_keys`) the design reader's.
struct FileKind {
  bool design = false;
  std::vector<const char*> own_keys;
  int path_stages = 0;  // a design's largest stage count: its paths may reach those stages
};

Study parse_study_file(std::string_view yaml_text, const std::string& display_name,
                       const std::filesystem::path& base_dir, const FileKind& kind) {
  StudyReader r{display_name, {}};
  Study s;
  s.text = std::string(yaml_text);
  YAML::Node root;
  try {
    root = YAML::Load(s.text);
  } catch (const YAML::ParserException& e) {
    throw InputError("", "YAML syntax error: " + e.msg,
                     display_name + ":" + std::to_string(e.mark.line + 1) + ":" +
                         std::to_string(e.mark.column + 1));
  }
  const char* version_key = kind.design ? "design" : "study";
  if (!root || !root.IsMap())
    throw InputError("", std::string("expected a ") + version_key + " (a YAML mapping)",
                     display_name);
  std::vector<const char*> keys = {"name", "device", "skip", "vary"};
  if (kind.design)
    keys.insert(keys.end(), kind.own_keys.begin(), kind.own_keys.end());
  else
    keys.insert(keys.end(), {"sampling", "samples", "seed", "fitted", "outputs", "stages"});
  keys.insert(keys.begin(), version_key);
  r.attempt([&] { r.check_keys(root, "", std::span<const char* const>(keys)); });
  r.attempt([&] {
    if (!root[version_key] || r.scalar(root[version_key], version_key) != "1")
      r.raise(version_key,
              fmt::format("this microcomp reads {0} files of version 1 ({0}: 1)", version_key),
              root);
  });
  s.name = root["name"] && root["name"].IsScalar()
               ? root["name"].Scalar()
               : std::filesystem::path(display_name).stem().string();
  r.attempt([&] { read_base_device(r, root["device"], base_dir, s); });
  r.attempt([&] { s.extract = read_skip(r, root["skip"]); });
  if (kind.design) {
    // Bounds are sampled for the search's starts: a range without count.
    s.sampling = Sampling::latin_hypercube;
    s.samples = 1;
  } else {
    r.attempt([&] { read_sampling(r, root, s); });
  }
  r.attempt([&] {
    const YAML::Node vary = root["vary"];
    if (!vary && root["fitted"]) return;  // only fitted parameters vary
    if (!vary || !vary.IsSequence() || vary.size() == 0)
      r.raise("vary", "expected a list of inputs to vary ({path, values|range|distribution})",
              vary ? vary : root);
    for (std::size_t k = 0; k < vary.size(); ++k)
      r.attempt([&] {
        const std::string field = "vary[" + std::to_string(k) + "]";
        if (kind.design && vary[k].IsMap() && !vary[k]["range"])
          r.raise(field, "a design input is bounded: give range: {from, to}", vary[k]);
        s.inputs.push_back(read_input(r, vary[k], field, s.sampling));
      });
  });
  if (!kind.design) {
    if (root["fitted"] && r.problems.empty())
      r.attempt([&] { read_fitted(r, root["fitted"], base_dir, s); });
    r.attempt([&] { read_outputs(r, root["outputs"], s); });
    r.attempt([&] { read_stages(r, root["stages"], s); });
  }
  if (r.problems.empty()) {
    r.attempt([&] {
      std::size_t points = 1;
      if (s.sampling == Sampling::grid)
        for (const StudyInput& in : s.inputs) points *= std::max<std::size_t>(in.values.size(), 1);
      else
        points = static_cast<std::size_t>(s.samples);
      if (points > std::size_t(kMaxStudyPoints))
        r.raise("vary",
                fmt::format("the grid has {} points, more than {}: split the study", points,
                            kMaxStudyPoints),
                root["vary"]);
    });
    // The base device is read as a device file: its problems are the study's.
    r.attempt([&] { (void)parse_device(s.base_device_text, s.base_device_name, s.base_dir); });
    if (r.problems.empty()) check_paths(r, root, s, kind.path_stages);
  }
  if (r.problems.size() == 1) throw r.problems.front();
  if (!r.problems.empty()) throw InputErrors(std::move(r.problems));
  return s;
}

}  // namespace

Study parse_study(std::string_view yaml_text, const std::string& display_name,
                  const std::filesystem::path& base_dir) {
  return parse_study_file(yaml_text, display_name, base_dir, {});
}

Study parse_design_space(std::string_view yaml_text, const std::string& display_name,
                         const std::filesystem::path& base_dir,
                         std::initializer_list<const char*> own_keys, int path_stages) {
  return parse_study_file(yaml_text, display_name, base_dir, {true, own_keys, path_stages});
}

Study read_study(const std::filesystem::path& path) {
  const std::string text = read_input_file(path, "study file");
  Study s =
      parse_study(text, path.string(),
                  path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path());
  s.file = path;
  return s;
}

std::vector<StudyPoint> study_points(const Study& study) {
  // The value of every input at every point, SI and as written.
  std::vector<std::vector<std::pair<double, std::string>>> rows;
  if (study.sampling == Sampling::grid) {
    rows.emplace_back();
    for (const StudyInput& in : study.inputs) {
      std::vector<std::vector<std::pair<double, std::string>>> next;
      for (const auto& row : rows)
        for (const std::string& v : in.values) {
          auto r = row;
          r.emplace_back(parse_quantity(v).value, v);
          next.push_back(std::move(r));
        }
      rows = std::move(next);
    }
  } else {
    for (const auto& u : unit_samples(study)) {
      std::vector<double> si(study.inputs.size());
      for (std::size_t j = 0; j < study.inputs.size(); ++j)
        si[j] = study.inputs[j].distribution->quantile(u[j]);
      if (study.fitted) sample_fitted(*study.fitted, u, si);
      std::vector<std::pair<double, std::string>> row;
      for (std::size_t j = 0; j < study.inputs.size(); ++j) {
        // Written to 15 digits in the input's unit, and used as written.
        const std::string text = written_value(study.inputs[j], si[j]);
        row.emplace_back(parse_quantity(text).value, text);
      }
      rows.push_back(std::move(row));
    }
  }
  const YAML::Node base = YAML::Load(study.base_device_text);
  std::vector<StudyPoint> points;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    YAML::Node device = YAML::Clone(base);
    StudyPoint p;
    p.id = static_cast<int>(i);
    for (std::size_t j = 0; j < study.inputs.size(); ++j) {
      visit_at(device, path_tokens(study.inputs[j].path), 0, "", study.inputs[j].path,
               [&](YAML::Node leaf, const std::string&) { leaf = rows[i][j].second; });
      p.input_values.push_back(rows[i][j].first);
    }
    YAML::Emitter out;
    out << device;
    p.device_text = std::string(out.c_str()) + "\n";
    points.push_back(std::move(p));
  }
  return points;
}

}  // namespace microcomp::pipeline
