// Internal (fem/src only): numbering of the free DOFs once the supported ones
// are marked, shared by the axisymmetric and the planform plate.
#pragma once

#include <vector>

namespace microcomp::fem::detail {

/// From fixed[i] != 0 (DOF i supported): free_index maps every full DOF to its
/// free DOF (or -1), full_index every free DOF back to its full DOF, in order.
inline void number_free_dofs(const std::vector<char>& fixed, std::vector<int>& free_index,
                             std::vector<int>& full_index) {
  free_index.assign(fixed.size(), -1);
  full_index.clear();
  for (std::size_t i = 0; i < fixed.size(); ++i) {
    if (!fixed[i]) {
      free_index[i] = static_cast<int>(full_index.size());
      full_index.push_back(static_cast<int>(i));
    }
  }
}

}  // namespace microcomp::fem::detail
