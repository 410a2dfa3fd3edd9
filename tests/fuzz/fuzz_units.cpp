// libFuzzer target: the unit parser ("0.21 mm", "kg/(m s^2)") on arbitrary text.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "fuzz_target.hpp"
#include "microcomp/pipeline/units.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  microcomp::fuzz::expect_input_error_or_success(text, [](std::string_view t) {
    const auto q = microcomp::pipeline::parse_quantity(t);
    // A parsed quantity is finite and its SI value is what users get.
    if (!std::isfinite(q.value)) {
      std::fprintf(stderr, "fuzz: parse_quantity accepted a non-finite value\n");
      std::abort();
    }
    (void)q.dimension.describe();
  });
  microcomp::fuzz::expect_input_error_or_success(
      text, [](std::string_view t) { (void)microcomp::pipeline::parse_unit(t); });
  return 0;
}
