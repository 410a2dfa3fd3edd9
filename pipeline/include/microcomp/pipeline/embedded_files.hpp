// Files compiled into the program (validation/devices/*.yaml, validation/data/*.csv),
// so that `microcomp extract` and `microcomp validate` run from any folder and an
// installed binary needs nothing beside it. Generated at build time by
// cmake/EmbedFiles.cmake from the files in the source tree.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

namespace microcomp::pipeline {

/// The contents of an embedded file by its path relative to the source root
/// ("validation/data/lumped_pressure_ratio.csv"), or nullopt.
std::optional<std::string_view> embedded_file(std::string_view relative_path);

/// Every embedded path, sorted.
std::vector<std::string_view> embedded_file_names();

}  // namespace microcomp::pipeline
