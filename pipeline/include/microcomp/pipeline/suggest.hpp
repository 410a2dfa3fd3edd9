// "Did you mean": the nearest of the names a reader knows to one it does not,
// for misspelt device keys and CSV columns.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace microcomp::pipeline {

/// Levenshtein distance: the fewest single-character insertions, deletions and
/// substitutions that turn a into b.
std::size_t edit_distance(const std::string& a, const std::string& b);

/// The candidate nearest to typed by edit_distance (the first of equals), or
/// nothing if candidates is empty or the nearest needs more than max_edits.
std::optional<std::string> nearest_name(const std::string& typed,
                                        const std::vector<std::string>& candidates,
                                        std::size_t max_edits);

}  // namespace microcomp::pipeline
