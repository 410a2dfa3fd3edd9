// Test helpers: the validation device files as text, mutated one value at a
// time, and the file:line:column where a piece of text sits.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace microcomp::test {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string single_stage_text() {
  return slurp(std::filesystem::path(MICROCOMP_SOURCE_DIR) /
               "validation/devices/le-single-stage.yaml");
}

/// Replaces the first occurrence of `from` (which must exist) by `to`.
inline std::string mutate(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "test setup: '" << from << "' not in the device file";
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

/// "name:L:C" of the first occurrence of `needle` in text (1-based, as editors count).
inline std::string location_of(const std::string& text, const std::string& needle,
                               const std::string& name) {
  const auto pos = text.find(needle);
  const auto line = std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n') + 1;
  const auto line_start = text.rfind('\n', pos);
  const auto col = pos - (line_start == std::string::npos ? 0 : line_start + 1) + 1;
  return name + ":" + std::to_string(line) + ":" + std::to_string(col);
}

// The built-in device with its tether replaced by an outline planform: the plate
// rim as a 48-gon with its vertices on r2 (as the tethered builder meshes it) and
// three straight radial arms of width w out to r_end, anchored at their ends.
struct OutlineDevice {
  std::string text;
  std::vector<int> anchored_edges;
};

inline OutlineDevice outline_device(double w_mm, double r_end_mm) {
  const double r2 = 0.8, big_r = r2, pi = std::acos(-1.0);
  const double delta = std::asin(0.5 * w_mm / big_r);  // half the arm's root angle
  const double arms[3] = {pi / 2, pi / 2 + 2 * pi / 3, pi / 2 + 4 * pi / 3};
  // Counter-clockwise: plate vertices every 7.5 deg except within the arm roots,
  // and at each arm its right root, right end, left end (anchor edge), left root.
  std::vector<std::pair<double, bool>> events;  // angle, is an arm
  for (int i = 0; i < 48; ++i) {
    const double a = 2 * pi * i / 48;
    bool clear = true;
    for (double t : arms) clear &= std::abs(std::remainder(a - t, 2 * pi)) > delta + 0.02;
    if (clear) events.emplace_back(a, false);
  }
  for (double t : arms) events.emplace_back(t, true);
  std::sort(events.begin(), events.end());
  std::vector<std::pair<double, double>> ring;
  std::vector<int> anchors;
  const double s_root = std::sqrt(big_r * big_r - 0.25 * w_mm * w_mm);
  for (const auto& [a, arm] : events) {
    if (!arm) {
      ring.emplace_back(big_r * std::cos(a), big_r * std::sin(a));
      continue;
    }
    const double er[2] = {std::cos(a), std::sin(a)}, et[2] = {-std::sin(a), std::cos(a)};
    auto at = [&](double s, double side) {
      return std::pair{s * er[0] + side * 0.5 * w_mm * et[0],
                       s * er[1] + side * 0.5 * w_mm * et[1]};
    };
    ring.push_back(at(s_root, -1));
    ring.push_back(at(r_end_mm, -1));
    anchors.push_back(static_cast<int>(ring.size()) - 1);  // right end -> left end
    ring.push_back(at(r_end_mm, 1));
    ring.push_back(at(s_root, 1));
  }
  std::string yaml = "    planform:\n      unit: 1 mm\n      outer: [";
  for (std::size_t k = 0; k < ring.size(); ++k)
    yaml += (k ? ", [" : "[") + std::to_string(ring[k].first) + ", " +
            std::to_string(ring[k].second) + "]";
  yaml += "]\n      anchored_edges: [";
  for (std::size_t k = 0; k < anchors.size(); ++k)
    yaml += (k ? ", " : "") + std::to_string(anchors[k]);
  yaml += "]\n";
  std::string text = single_stage_text();
  const auto from = text.find("    tether:");
  const auto to = text.find("    lumped:");
  EXPECT_NE(from, std::string::npos);
  text.replace(from, to - from, yaml);
  return {text, anchors};
}

/// The built-in device with a plate-model valve, an inline SU-8 and a coarse
/// valve mesh: about a second a point without the lumped stage.
inline std::string fast_device_text() {
  std::string t = mutate(single_stage_text(), "    model: solid ", "    model: plate ");
  t = mutate(t, "    material: SU-8 ",
             "    material: {name: SU-8, youngs_modulus: 4.02 GPa, poisson_ratio: 0.22, "
             "density: 1145 kg/m^3} ");
  return mutate(t, "      arms: 3  ", "      mesh_size: 80 um\n      arms: 3  ");
}

}  // namespace microcomp::test
