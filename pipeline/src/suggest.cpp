#include "microcomp/pipeline/suggest.hpp"

#include <algorithm>

namespace microcomp::pipeline {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  // One row of the dynamic-programming table at a time.
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::optional<std::string> nearest_name(const std::string& typed,
                                        const std::vector<std::string>& candidates,
                                        std::size_t max_edits) {
  std::optional<std::string> best;
  std::size_t best_distance = max_edits + 1;
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(typed, c);
    if (d < best_distance) {
      best = c;
      best_distance = d;
    }
  }
  return best;
}

UnknownKey unknown_key(const std::string& key, std::span<const char* const> allowed,
                       const std::function<bool(const char*)>& present) {
  std::string list;
  std::vector<std::string> absent;
  for (const char* a : allowed) {
    list += std::string(list.empty() ? "" : ", ") + a;
    if (!present(a)) absent.emplace_back(a);
  }
  UnknownKey u;
  u.meant = nearest_name(key, absent, std::max<std::size_t>(1, key.size() / 3));
  u.message = "unknown key (" + (u.meant ? "did you mean '" + *u.meant + "'? " : std::string()) +
              "allowed here: " + list + ")";
  return u;
}

}  // namespace microcomp::pipeline
