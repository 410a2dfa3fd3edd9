// "Did you mean": the nearest of the names a reader knows to one it does not,
// for misspelt device keys and CSV columns.
#pragma once

#include <functional>
#include <optional>
#include <span>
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

/// A key a mapping does not allow: the message that says so ("unknown key (did
/// you mean 'thickness'? allowed here: ...)") and the allowed key it likely
/// misspells, if one the mapping lacks is within a third of its length in edits.
struct UnknownKey {
  std::string message;
  std::optional<std::string> meant;
};
UnknownKey unknown_key(const std::string& key, std::span<const char* const> allowed,
                       const std::function<bool(const char*)>& present);

}  // namespace microcomp::pipeline
