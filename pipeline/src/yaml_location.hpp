// Where a YAML node is in its file, as input errors name it: "file:line:col".
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace microcomp::pipeline {

inline std::string where(const std::string& file, const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  if (m.is_null()) return file;
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

}  // namespace microcomp::pipeline
