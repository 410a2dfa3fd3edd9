// Numbers in error messages: short, locale-free, and the same everywhere.
#pragma once

#include <cstdio>
#include <string>

namespace microcomp {

/// v with 6 significant digits ("0.00021", "1.5e+09"), for messages only.
inline std::string format_number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

}  // namespace microcomp
