// Design studies: a base device, the inputs to vary (addressed by their path in
// the device file, with units), how to sample them, and the outputs to keep.
// read_study() checks a study file (docs/studies.md) as strictly as a device
// file; study_points() turns it into the list of points, each a complete device
// file text that `microcomp sweep` runs through extract.
#pragma once

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "microcomp/pipeline/extract.hpp"
#include "microcomp/pipeline/units.hpp"

namespace microcomp::pipeline {

/// How the values of the varied inputs are combined into points.
enum class Sampling {
  grid,             // every combination of the inputs' value lists (first input slowest)
  latin_hypercube,  // `samples` points, each input's range cut in `samples` strata, one per point
  monte_carlo       // `samples` independent draws from each input's distribution
};

/// The distribution of a varied input (latin_hypercube and monte_carlo).
struct InputDistribution {
  enum class Kind { uniform, normal, log_normal } kind = Kind::uniform;
  double a = 0.0;  // SI: uniform low | normal mean | log-normal median
  double b = 0.0;  // SI: uniform high | normal standard deviation | log-normal sigma of ln x (-)
  /// The inverse cumulative distribution: the value below which a fraction u of draws lie.
  double quantile(double u) const;
};

/// One varied input.
struct StudyInput {
  std::string path;                 // in the device file: "stages[*].drive.frequency"
  Dimension dimension;              // of its values
  std::string unit;                 // the unit its generated values are written in ("kHz")
  double unit_scale = 1.0;          // SI per unit
  std::vector<std::string> values;  // grid: the values as written in the point files
  std::optional<InputDistribution> distribution;  // latin_hypercube / monte_carlo
};

/// Fitted parameters sampled together from a `microcomp fit` result (its
/// fit.json): the multivariate normal of their values and covariance, or its
/// marginal over the parameters the study names, each set at a device path.
struct FittedInputs {
  std::string file;                           // the fit.json as read (its path)
  std::string text;                           // its contents, for the store's fingerprint
  std::string model;                          // the fit's model ("leak M = beta dP ...")
  std::vector<std::string> parameters;        // fit parameter names, one per input
  std::vector<std::size_t> inputs;            // their indices in Study::inputs
  std::vector<double> mean;                   // SI
  std::vector<std::vector<double>> cholesky;  // lower L with L L^T = covariance (SI)
};

struct Study {
  std::string name;
  std::filesystem::path file;      // the study file ("" if parsed from text)
  std::string text;                // as read, for the results store's fingerprint
  std::string base_device_text;    // the base device file
  std::string base_device_name;    // where it came from (a path, or "built-in")
  std::filesystem::path base_dir;  // relative paths inside the device resolve here
  ExtractOptions extract;          // the stages each point runs (plots off)
  Sampling sampling = Sampling::grid;
  int samples = 0;  // latin_hypercube, monte_carlo
  std::uint64_t seed = 1;
  std::vector<StudyInput> inputs;  // `vary`, then the fitted parameters
  std::optional<FittedInputs> fitted;
  std::vector<std::string> outputs;  // parameters.json names
};

/// One point of a study: its number, the value of each input (SI, in the order
/// of Study::inputs) and the device file text it runs.
struct StudyPoint {
  int id = 0;
  std::vector<double> input_values;
  std::string device_text;
};

/// Reads and checks a study file: every problem with its file:line:column, all
/// at once; the base device is read too (its problems are the study's).
Study read_study(const std::filesystem::path& path);
Study parse_study(std::string_view yaml_text, const std::string& display_name,
                  const std::filesystem::path& base_dir);

/// The design space of a `microcomp design` file (docs/design.md), read and
/// checked as a study is: `design: 1`, the base device, `skip`, and the inputs,
/// each bounded by `range: {from, to}` (as uniform distributions). `own_keys`
/// are the design file's other top-level keys, left to its reader. A path may
/// reach a stage up to `path_stages` (the design's largest stage count) that the
/// base device lacks (its copy of the last stage, with_stage_count).
Study parse_design_space(std::string_view yaml_text, const std::string& display_name,
                         const std::filesystem::path& base_dir,
                         std::initializer_list<const char*> own_keys, int path_stages = 0);

/// The study's points, deterministic for its seed. Throws InputError when a
/// path does not exist in the base device (naming the path and the missing key).
std::vector<StudyPoint> study_points(const Study& study);

/// The value at `path` in the device text as written ("0.21 mm"); with "[*]", the first.
std::string device_value(const std::string& device_text, const std::string& path);

/// The unit of a written value ("kHz" of "3 kHz", "" of "1.4") and its SI scale.
std::pair<std::string, double> written_unit(const std::string& value_text);

/// An SI value as a device file holds it, in `unit` (SI per unit: unit_scale):
/// 15 significant digits, so it reads back to within 1e-15 relative.
std::string written_value(double si, const std::string& unit, double unit_scale);

/// The device text with the value at `path` ("valves[0].tether.segments[*].width")
/// replaced by `value`; "[*]" sets every element. Throws InputError(path, ...).
std::string set_device_value(const std::string& device_text, const std::string& path,
                             const std::string& value);

}  // namespace microcomp::pipeline
