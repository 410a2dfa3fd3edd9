// Test helpers: the validation device files as text, mutated one value at a
// time, and the file:line:column where a piece of text sits.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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

}  // namespace microcomp::test
